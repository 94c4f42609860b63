//! A mechanism's structure analysed as one result — statics of every load case, the lowest
//! natural frequencies and the equilibrium-matrix counts — with the refusal of a structure
//! that is a mechanism. `screwkit structure` prints it; a paper's `task = "structure"` study
//! answers claims from it. The numbers and the messages are made here, once.

use crate::analysis::buckling::unknown_case;
use crate::analysis::factor::Factor;
use crate::analysis::{
    BucklingOptions, BucklingSolution, ModalOptions, StaticSolution, buckling_on, modal_on,
    solve_static_on,
};
use crate::assembly::{self, DofMap};
use crate::equilibrium::{EquilibriumAnalysis, EquilibriumOptions, equilibrium};
use crate::error::{Freedom, StructureError};
use crate::from_mechanism::{LinkRole, MechanismStructure};
use crate::model::NodeId;
use faer::Par;

/// The analysis of a structure.
#[derive(Debug, Clone)]
pub struct StructureAnalysis {
    /// The equilibrium-matrix analysis; `None` above its dense limit.
    pub equilibrium: Option<EquilibriumAnalysis>,
    /// One solution per load case, in file order.
    pub statics: Vec<StaticSolution>,
    /// The lowest natural frequencies (Hz), as many as asked for.
    pub frequencies: Vec<f64>,
    /// Total mass (kg).
    pub mass: f64,
    /// The linear buckling analysis of the case asked for, if any.
    pub buckling: Option<BucklingSolution>,
}

/// Why a structure could not be analysed.
#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    /// The structure is a mechanism: the message names its motions and how to fix it.
    #[error("{0}")]
    Mechanism(String),
    /// The model or a solve failed otherwise.
    #[error(transparent)]
    Structure(#[from] StructureError),
}

/// Statics of every case, the `modes` lowest frequencies (none for 0) and the equilibrium
/// counts, on one thread. A structure that is a mechanism is refused before anything is solved.
pub fn analyse(s: &MechanismStructure, modes: usize) -> Result<StructureAnalysis, AnalysisError> {
    analyse_with(s, modes, None, Par::Seq)
}

/// [`analyse`], and with `buckling` = (case, k) the `k` lowest positive load factors of that
/// load case, on the same factorisation; `par` drives every factorisation and solve (faer's
/// parallelism: `Par::Seq` gives the same numbers on every machine).
pub fn analyse_with(
    s: &MechanismStructure,
    modes: usize,
    buckling: Option<(&str, usize)>,
    par: Par,
) -> Result<StructureAnalysis, AnalysisError> {
    if let Some((case, _)) = buckling
        && !s.model.cases.iter().any(|c| c.name == case)
    {
        return Err(unknown_case(&s.model, case).into());
    }
    let eq = match equilibrium(
        &s.model,
        &EquilibriumOptions {
            par,
            ..EquilibriumOptions::default()
        },
    ) {
        Ok(eq) => Some(eq),
        Err(StructureError::TooLarge { .. }) => None,
        Err(e) => return Err(e.into()),
    };
    if let Some(eq) = &eq
        && eq.mechanisms > 0
    {
        return Err(AnalysisError::Mechanism(mechanism_message(s, eq)));
    }
    // One assembly and one factorisation of the stiffness for the statics, the modes and the
    // buckling.
    let (statics, frequencies, buckled) = if s.model.cases.is_empty() && modes == 0 {
        (Vec::new(), Vec::new(), None)
    } else {
        let map = DofMap::new(&s.model)?;
        let asm = assembly::stiffness(&s.model, &map)?;
        let factor = Factor::new(&asm.k_ff, &map, par).map_err(|e| mechanism_or(e, s))?;
        let statics = if s.model.cases.is_empty() {
            Vec::new()
        } else {
            solve_static_on(&s.model, &map, &asm, &factor).map_err(|e| mechanism_or(e, s))?
        };
        let frequencies = if modes == 0 {
            Vec::new()
        } else {
            let options = ModalOptions {
                modes,
                par,
                ..ModalOptions::default()
            };
            let m = modal_on(&s.model, &map, &asm, Some(&factor), &options)
                .map_err(|e| mechanism_or(e, s))?;
            m.modes.iter().map(|x| x.frequency).collect()
        };
        let buckled = match buckling {
            None => None,
            Some((case, k)) => {
                let solution = statics
                    .iter()
                    .find(|c| c.case == case)
                    .expect("checked above");
                let options = BucklingOptions {
                    modes: k,
                    par,
                    ..BucklingOptions::default()
                };
                Some(buckling_on(
                    &s.model, &map, &asm, &factor, solution, &options,
                )?)
            }
        };
        (statics, frequencies, buckled)
    };
    let mass = s.model.mass()?;
    Ok(StructureAnalysis {
        equilibrium: eq,
        statics,
        frequencies,
        mass,
        buckling: buckled,
    })
}

/// One load case, summarised by anchor.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseSummary {
    /// The load case's name.
    pub case: String,
    /// Largest anchor translation (m) and the anchor it is at.
    pub max_displacement: f64,
    /// The id of the anchor with the largest translation.
    pub max_displacement_at: String,
    /// Per anchor (file order): its translation (m) and its body's small rotation (rad).
    pub anchors: Vec<(String, [f64; 3], [f64; 3])>,
    /// Per supported node, by its first anchor: the support's force (N) and moment (N m).
    pub reactions: Vec<(String, [f64; 3], [f64; 3])>,
    /// Largest von Mises stress at the outer fibres (Pa) and the member (body) it is in.
    pub max_von_mises: Option<f64>,
    /// The body whose member carries [`CaseSummary::max_von_mises`].
    pub max_von_mises_member: Option<String>,
    /// Largest translation of any node, interior nodes of members included (m).
    pub max_node_displacement: f64,
    /// ‖f − K u‖ / ‖f‖.
    pub residual: f64,
}

fn split(x: &[f64; 6]) -> ([f64; 3], [f64; 3]) {
    ([x[0], x[1], x[2]], [x[3], x[4], x[5]])
}

fn norm3(d: &[f64; 6]) -> f64 {
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
}

/// The summary of one static solution of `s`.
pub fn case_summary(s: &MechanismStructure, c: &StaticSolution) -> CaseSummary {
    let mut anchors = Vec::with_capacity(s.anchors.len());
    for (_, id, n) in &s.anchors {
        let (u, r) = split(&c.displacements[n.0]);
        anchors.push((id.clone(), u, r));
    }
    // The first anchor within 1e-9 of the largest translation: a symmetric structure has it at
    // several anchors, equal but for roundoff, and the name should not follow the last bits.
    let translations: Vec<f64> = s
        .anchors
        .iter()
        .map(|(_, _, n)| norm3(&c.displacements[n.0]))
        .collect();
    let max = translations.iter().copied().fold(0.0f64, f64::max);
    let max_at = translations
        .iter()
        .position(|&t| t >= max * (1.0 - 1e-9))
        .map(|i| s.anchors[i].1.clone())
        .unwrap_or_default();
    // Each node's first anchor, once: a lookup per reaction would scan every anchor (thousands
    // of supports on a ring of 50,000 joints).
    let mut ids = std::collections::HashMap::new();
    for x in &s.anchors {
        ids.entry(x.0).or_insert(x.1.as_str());
    }
    let mut first = std::collections::HashMap::new();
    for x in &s.body_anchors {
        first.entry(x.2.0).or_insert(x.1);
    }
    let reactions = c
        .reactions
        .iter()
        .map(|(n, r)| {
            let (f, m) = split(r);
            let name = first
                .get(&n.0)
                .map(|a| {
                    ids.get(a)
                        .copied()
                        .unwrap_or_else(|| s.anchor_id(*a))
                        .to_string()
                })
                .unwrap_or_else(|| format!("node {}", n.0));
            (name, f, m)
        })
        .collect();
    let (vm, member) = max_stress(s, c);
    CaseSummary {
        case: c.case.clone(),
        max_displacement: max,
        max_displacement_at: max_at,
        anchors,
        reactions,
        max_von_mises: vm,
        max_von_mises_member: member,
        max_node_displacement: c.displacements.iter().map(norm3).fold(0.0, f64::max),
        residual: c.residual,
    }
}

/// The largest von Mises stress of a case and the body of its element.
pub fn max_stress(s: &MechanismStructure, c: &StaticSolution) -> (Option<f64>, Option<String>) {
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

/// A node by the first anchor at it (an interior node of a member by its number).
pub fn node_name(s: &MechanismStructure, n: NodeId) -> String {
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

/// "the structure is a mechanism: …": the motions the equilibrium analysis found, the joints
/// that move in each, and how to fix it.
pub fn mechanism_message(s: &MechanismStructure, eq: &EquilibriumAnalysis) -> String {
    let n = eq.mechanisms;
    let mut out = format!(
        "the structure is a mechanism: {n} independent motion{} remain{}, so it cannot carry load",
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
fn mechanism_or(e: StructureError, s: &MechanismStructure) -> AnalysisError {
    match &e {
        StructureError::Mechanism { count, motions } => {
            let mut out = format!(
                "the structure is a mechanism: its stiffness is singular with {count} independent motion{} left",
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
            AnalysisError::Mechanism(out)
        }
        _ => AnalysisError::Structure(e),
    }
}
