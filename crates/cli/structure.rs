//! `screwkit structure`: the latched mechanism as a 3D frame — statics of every load case, the
//! lowest natural frequencies, the equilibrium-matrix counts (contract: structure.md) and,
//! with --buckling, the critical load factors of one case (docs/structure.md).

use crate::args::{GraphArgs, StructureArgs};
use crate::commands::{kinematics_error, load};
use crate::diagnostics::CliError;
use crate::solve::{assignment, choose_inputs, per_input};
use screwkit_graph::{Mechanism, Source, Topology};
use screwkit_kinematics::Kinematics;
use screwkit_structure::equilibrium::EquilibriumAnalysis;
use screwkit_structure::from_mechanism::{BuildError, MechanismStructure, build};
use screwkit_structure::results::{
    AnalysisError, CaseSummary, analyse_with, case_summary, max_stress, node_name,
};
use screwkit_structure::{BucklingSolution, StaticSolution};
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
    if let Some(case) = &a.buckling
        && !s.model.cases.iter().any(|c| &c.name == case)
    {
        let names: Vec<String> = s
            .model
            .cases
            .iter()
            .map(|c| format!("`{}`", c.name))
            .collect();
        return Err(CliError::input(
            format!("{}: --buckling {case}: no such load case", source.name),
            if names.is_empty() {
                "the file has no [[structure.load]]: add a load case to buckle".to_string()
            } else {
                format!("the file's load cases: {}", names.join(", "))
            },
        ));
    }
    let buckling = a.buckling.as_deref().map(|c| (c, a.buckling_modes));
    let result =
        analyse_with(&s, a.modes, buckling, screwkit_structure::Par::Seq).map_err(|e| match e {
            AnalysisError::Mechanism(message) => {
                CliError::compute(format!("{}: {message}", source.name))
            }
            AnalysisError::Structure(e) => CliError::compute(format!("{}: {e}", source.name)),
        })?;
    let eq = result.equilibrium.as_ref();
    if a.json {
        let cases: Vec<Value> = result
            .statics
            .iter()
            .map(|c| case_json(&case_summary(&s, c)))
            .collect();
        let mut v = json!({
            "mechanism": m.name,
            "nodes": s.model.nodes.len(),
            "elements": s.model.elements.len(),
            "dofs": 6 * s.model.nodes.len(),
            "mass": result.mass,
            "rigid_bodies": s.rigid_bodies,
            "mechanism_modes": eq.map(|e| e.mechanisms),
            "self_stress_states": eq.map(|e| e.self_stress_states),
            "cases": cases,
            "modes": result.frequencies.iter().map(|f| json!({"frequency": f})).collect::<Vec<_>>(),
        });
        let o = v.as_object_mut().expect("object");
        o.insert("links".into(), s.model.links.len().into());
        if let Some(b) = &result.buckling {
            o.insert("buckling".into(), buckling_json(&s, b));
        }
        if let Some(eq) = eq {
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
            text(
                &m.name,
                &s,
                result.mass,
                eq,
                &result.statics,
                &result.frequencies
            )
        );
        if let Some(b) = &result.buckling {
            print!("{}", buckling_text(&s, b));
        }
    }
    // The command ends here: freeing the mechanism, the model and the solutions piece by piece
    // (50,000 joints' expressions on the 2,000-unit ring) took 5 % of its time; the OS takes
    // the memory back at exit in one go.
    std::mem::forget((m, s, result));
    Ok(())
}

/// Why a buckling analysis has no load factor.
fn no_buckling_note(b: &BucklingSolution) -> String {
    if b.compressed == 0 {
        format!(
            "no positive load factor: no member is in compression under case `{}`, so it cannot buckle (the loads reversed might)",
            b.case
        )
    } else {
        format!(
            "no positive load factor: the compression of {} elements under case `{}` is outweighed by the tension elsewhere in every mode found",
            b.compressed, b.case
        )
    }
}

/// The load factors and, per mode, the anchors' motion (largest node translation 1).
fn buckling_json(s: &MechanismStructure, b: &BucklingSolution) -> Value {
    let modes: Vec<Value> = b
        .modes
        .iter()
        .map(|m| {
            let mut anchors = Map::new();
            for (_, id, n) in &s.anchors {
                let d = m.shape[n.0];
                anchors.insert(
                    id.clone(),
                    json!({"displacement": &d[..3], "rotation": &d[3..]}),
                );
            }
            json!({"load_factor": m.load_factor, "residual": m.residual, "anchors": anchors})
        })
        .collect();
    let mut v = json!({
        "case": b.case,
        "compressed_elements": b.compressed,
        "load_factors": b.modes.iter().map(|m| m.load_factor).collect::<Vec<_>>(),
        "modes": modes,
    });
    if b.modes.is_empty() {
        v.as_object_mut()
            .expect("object")
            .insert("note".into(), no_buckling_note(b).into());
    }
    v
}

fn buckling_text(s: &MechanismStructure, b: &BucklingSolution) -> String {
    let mut out = format!(
        "\nbuckling of case `{}` ({} elements in compression)\n",
        b.case, b.compressed
    );
    if b.modes.is_empty() {
        out.push_str(&format!("  {}\n", no_buckling_note(b)));
        return out;
    }
    out.push_str("  the case's loads times λ buckle the structure (linear buckling)\n");
    for (i, m) in b.modes.iter().enumerate() {
        // The anchor that moves most in the mode, to say where it buckles.
        let at = s
            .anchors
            .iter()
            .map(|(_, id, n)| (id, m.shape[n.0][..3].iter().map(|x| x * x).sum::<f64>()))
            .max_by(|a, c| a.1.total_cmp(&c.1))
            .map(|(id, _)| id.as_str())
            .unwrap_or("-");
        out.push_str(&format!(
            "  mode {}: λ = {:.6e}  (residual {:.1e}; anchor moving most: {at})\n",
            i + 1,
            m.load_factor,
            m.residual
        ));
    }
    out
}

/// Per anchor: translation and rotation; per supported node: the reaction.
fn case_json(c: &CaseSummary) -> Value {
    let mut anchors = Map::new();
    for (id, u, r) in &c.anchors {
        anchors.insert(id.clone(), json!({"displacement": u, "rotation": r}));
    }
    let mut reactions = Map::new();
    for (id, f, m) in &c.reactions {
        reactions.insert(id.clone(), json!({"force": f, "moment": m}));
    }
    json!({"case": c.case, "max_displacement": c.max_displacement, "max_displacement_at": c.max_displacement_at,
           "anchors": anchors, "reactions": reactions,
           "max_von_mises": c.max_von_mises, "max_von_mises_member": c.max_von_mises_member,
           "max_node_displacement": c.max_node_displacement, "residual": c.residual})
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
