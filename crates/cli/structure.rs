//! `screwkit structure`: the latched mechanism as a 3D frame — statics of every load case, the
//! lowest natural frequencies, and the equilibrium-matrix counts (contract: structure.md).

use crate::args::{GraphArgs, StructureArgs};
use crate::commands::{kinematics_error, load};
use crate::diagnostics::CliError;
use crate::solve::{assignment, choose_inputs, per_input};
use screwkit_graph::{Mechanism, Source, Topology};
use screwkit_kinematics::Kinematics;
use screwkit_structure::equilibrium::EquilibriumAnalysis;
use screwkit_structure::from_mechanism::{BuildError, LinkRole, MechanismStructure, build};
use screwkit_structure::{
    EquilibriumOptions, Freedom, ModalOptions, NodeId, StaticSolution, StructureError, equilibrium,
    modal, solve_static,
};
use serde_json::{Map, Value, json};

/// The structure of a graph file at the configuration `solve` reaches with `set` (shared with
/// `export --opensees`, which must write the very model analysed here).
pub fn analysed_structure(
    graph: &GraphArgs,
    set: &[String],
) -> Result<(Source, Mechanism, MechanismStructure), CliError> {
    let (source, m) = load(graph)?;
    let spec = m.structure.clone().unwrap_or_default();
    let topology = Topology::new(&m);
    let mut k = Kinematics::new(&m, &topology).map_err(|e| kinematics_error(e, &source))?;
    let sets = set
        .iter()
        .map(|s| assignment(s, "--set"))
        .collect::<Result<Vec<_>, _>>()?;
    let q = if sets.is_empty() {
        k.reference()
    } else {
        choose_inputs(&mut k, &[], &sets, &source)?;
        let targets = per_input(&k, &sets, "--set", &source)?;
        k.position(&k.reference(), &targets)
            .map_err(|e| kinematics_error(e, &source))?
            .q
    };
    let s = build(&m, &k, &q, &spec).map_err(|e| match e {
        BuildError::Input(g) => CliError::graph(g, Some(&source)),
        BuildError::Kinematics(e) => kinematics_error(e, &source),
        BuildError::Structure(e) => CliError::compute(format!("{}: {e}", source.name)),
    })?;
    Ok((source, m, s))
}

pub fn structure(a: StructureArgs) -> Result<(), CliError> {
    let (source, m, s) = analysed_structure(&a.graph, &a.set)?;
    let compute = |e: StructureError| CliError::compute(format!("{}: {e}", source.name));
    let eq = match equilibrium(&s.model, &EquilibriumOptions::default()) {
        Ok(eq) => Some(eq),
        Err(StructureError::TooLarge { .. }) => None,
        Err(e) => return Err(compute(e)),
    };
    if let Some(eq) = &eq
        && eq.mechanisms > 0
    {
        return Err(CliError::compute(mechanism_message(&source.name, &s, eq)));
    }
    let statics = if s.model.cases.is_empty() {
        Vec::new()
    } else {
        solve_static(&s.model).map_err(|e| mechanism_or(e, &source.name, &s))?
    };
    let modes = if a.modes == 0 {
        None
    } else {
        let options = ModalOptions {
            modes: a.modes,
            ..ModalOptions::default()
        };
        Some(modal(&s.model, &options).map_err(|e| mechanism_or(e, &source.name, &s))?)
    };
    let mass = s.model.mass().map_err(compute)?;
    let cases: Vec<Value> = statics.iter().map(|c| case_json(&s, c)).collect();
    let frequencies: Vec<f64> = modes
        .as_ref()
        .map(|ms| ms.modes.iter().map(|x| x.frequency).collect())
        .unwrap_or_default();
    if a.json {
        let mut v = json!({
            "mechanism": m.name,
            "nodes": s.model.nodes.len(),
            "elements": s.model.elements.len(),
            "dofs": 6 * s.model.nodes.len(),
            "mass": mass,
            "rigid_bodies": s.rigid_bodies,
            "mechanism_modes": eq.as_ref().map(|e| e.mechanisms),
            "self_stress_states": eq.as_ref().map(|e| e.self_stress_states),
            "cases": cases,
            "modes": frequencies.iter().map(|f| json!({"frequency": f})).collect::<Vec<_>>(),
        });
        let o = v.as_object_mut().expect("object");
        o.insert("links".into(), s.model.links.len().into());
        if let Some(eq) = &eq {
            o.insert(
                "equilibrium".into(),
                json!({"rows": eq.rows, "unknowns": eq.unknowns, "rank": eq.rank,
                       "tolerance": eq.tolerance, "smallest_kept": eq.smallest_kept,
                       "largest_dropped": eq.largest_dropped}),
            );
        } else {
            o.insert(
                "equilibrium".into(),
                json!({"note": format!("not analysed: the equilibrium matrix is above the dense limit of {} rows or columns", screwkit_structure::equilibrium::DENSE_LIMIT)}),
            );
        }
        println!("{v}");
    } else {
        print!(
            "{}",
            text(&m.name, &s, mass, eq.as_ref(), &statics, &frequencies)
        );
    }
    Ok(())
}

fn v3(x: &[f64]) -> Value {
    json!([x[0], x[1], x[2]])
}

/// Per anchor: translation and rotation; per supported node: the reaction.
fn case_json(s: &MechanismStructure, c: &StaticSolution) -> Value {
    let mut anchors = Map::new();
    let (mut max, mut max_at) = (0.0f64, String::new());
    for (_, id, n) in &s.anchors {
        let d = c.displacements[n.0];
        let t = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        if t > max || max_at.is_empty() {
            (max, max_at) = (t, id.clone());
        }
        anchors.insert(
            id.clone(),
            json!({"displacement": v3(&d[..3]), "rotation": v3(&d[3..])}),
        );
    }
    let mut reactions = Map::new();
    for (n, r) in &c.reactions {
        reactions.insert(
            node_name(s, *n),
            json!({"force": v3(&r[..3]), "moment": v3(&r[3..])}),
        );
    }
    let (vm, vm_member) = max_stress(s, c);
    let node_max = c
        .displacements
        .iter()
        .map(|d| (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt())
        .fold(0.0, f64::max);
    json!({"case": c.case, "max_displacement": max, "max_displacement_at": max_at,
           "anchors": anchors, "reactions": reactions,
           "max_von_mises": vm, "max_von_mises_member": vm_member,
           "max_node_displacement": node_max, "residual": c.residual})
}

fn max_stress(s: &MechanismStructure, c: &StaticSolution) -> (Option<f64>, Option<String>) {
    let mut best: Option<(f64, usize)> = None;
    for (e, st) in c.stresses.iter().enumerate() {
        if let Some(st) = st
            && best.is_none_or(|(v, _)| st.von_mises > v)
        {
            best = Some((st.von_mises, e));
        }
    }
    match best {
        Some((v, e)) => (Some(v), Some(s.body_names[s.element_body[e]].clone())),
        None => (None, None),
    }
}

/// A node by the first anchor at it (an interior node of a member by its body).
fn node_name(s: &MechanismStructure, n: NodeId) -> String {
    s.body_anchors
        .iter()
        .find(|x| x.2 == n)
        .map(|x| s.anchor_id(x.1).to_string())
        .unwrap_or_else(|| format!("node {}", n.0))
}

fn describe_freedom(s: &MechanismStructure, f: &Freedom) -> Option<String> {
    match f {
        Freedom::Link { link, .. } => match s.link_role[link.0] {
            LinkRole::Joint(j) => Some(s.joint_ids[j].clone()),
            LinkRole::Rigid(_) => None,
        },
        Freedom::Node { node, .. } => s
            .body_anchors
            .iter()
            .find(|x| x.2 == *node)
            .map(|x| format!("{} ({})", s.anchor_id(x.1), s.body_names[x.0])),
    }
}

fn mechanism_message(file: &str, s: &MechanismStructure, eq: &EquilibriumAnalysis) -> String {
    let n = eq.mechanisms;
    let mut out = format!(
        "{file}: the structure is a mechanism: {n} independent motion{} remain{}, so it cannot carry load",
        if n == 1 { "" } else { "s" },
        if n == 1 { "s" } else { "" }
    );
    for (i, mode) in eq.mechanism_modes.iter().enumerate().take(6) {
        let mut names: Vec<String> = Vec::new();
        for (r, v) in mode.iter().enumerate() {
            if v.abs() > 1e-6
                && let Some(name) = describe_freedom(s, &eq.row_names[r])
                && !names.contains(&name)
            {
                names.push(name);
            }
        }
        out.push_str(&format!(
            "\n  motion {}: moves {}",
            i + 1,
            if names.is_empty() {
                "no joint (a free member)".to_string()
            } else {
                names.join(", ")
            }
        ));
    }
    if n > 6 {
        out.push_str(&format!("\n  … and {} more", n - 6));
    }
    out.push_str(
        "\n  fix it: latch joints that move (`latched = [\"J1\"]` or `latched = \"all\"` in [structure]), or hold an anchor with [[structure.support]] at = \"P\", fix = [\"x\", \"y\", \"z\"]",
    );
    out
}

/// A mechanism found by the solvers (when the equilibrium analysis was too large to run).
fn mechanism_or(e: StructureError, file: &str, s: &MechanismStructure) -> CliError {
    match &e {
        StructureError::Mechanism { count, motions } => {
            let mut out = format!(
                "{file}: the structure is a mechanism: its stiffness is singular with {count} independent motion{} left",
                if *count == 1 { "" } else { "s" }
            );
            for (i, m) in motions.iter().enumerate().take(6) {
                let joints = s.joints_in(m);
                out.push_str(&format!(
                    "\n  motion {}: moves {}",
                    i + 1,
                    if joints.is_empty() {
                        "no joint".into()
                    } else {
                        joints.join(", ")
                    }
                ));
            }
            out.push_str("\n  fix it: latch joints that move (`latched = [...]` in [structure]) or add a [[structure.support]]");
            CliError::compute(out)
        }
        _ => CliError::compute(format!("{file}: {e}")),
    }
}

fn text(
    name: &str,
    s: &MechanismStructure,
    mass: f64,
    eq: Option<&EquilibriumAnalysis>,
    statics: &[StaticSolution],
    frequencies: &[f64],
) -> String {
    let mut out = format!("{name}: structure\n");
    out.push_str(&format!(
        "  nodes {}, elements {}, links {} (joints and rigid ties), mass {:.4} kg\n",
        s.model.nodes.len(),
        s.model.elements.len(),
        s.model.links.len(),
        mass
    ));
    if !s.rigid_bodies.is_empty() {
        out.push_str(&format!("  rigid bodies: {}\n", s.rigid_bodies.join(", ")));
    }
    match eq {
        Some(eq) => out.push_str(&format!(
            "  equilibrium matrix {}×{}, rank {}: mechanisms {}, states of self-stress {}\n",
            eq.rows, eq.unknowns, eq.rank, eq.mechanisms, eq.self_stress_states
        )),
        None => out.push_str("  equilibrium matrix: above the dense limit, not analysed\n"),
    }
    for c in statics {
        out.push_str(&format!(
            "\ncase `{}` (residual {:.1e})\n",
            c.case, c.residual
        ));
        out.push_str("  anchor        ux (m)        uy (m)        uz (m)        rx (rad)      ry (rad)      rz (rad)\n");
        for (_, id, n) in &s.anchors {
            let d = c.displacements[n.0];
            out.push_str(&format!("  {id:<12}"));
            for x in d {
                out.push_str(&format!(" {x:>13.5e}"));
            }
            out.push('\n');
        }
        out.push_str("  reaction      Fx (N)        Fy (N)        Fz (N)        Mx (N m)      My (N m)      Mz (N m)\n");
        for (n, r) in &c.reactions {
            out.push_str(&format!("  {:<12}", node_name(s, *n)));
            for x in r {
                out.push_str(&format!(" {x:>13.5e}"));
            }
            out.push('\n');
        }
        if let (Some(v), Some(b)) = max_stress(s, c) {
            out.push_str(&format!(
                "  largest von Mises stress {v:.4e} Pa, in `{b}`\n"
            ));
        }
    }
    if !frequencies.is_empty() {
        out.push_str("\nnatural frequencies (Hz):");
        for f in frequencies {
            out.push_str(&format!(" {f:.5}"));
        }
        out.push('\n');
    }
    out
}
