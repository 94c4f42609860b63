//! `screwkit structure`'s output: the document of `--json` (contract: structure.md, with the
//! additive `buckling` of docs/structure.md) and the text, from one analysis of the latched
//! mechanism's frame. The analysis itself is `screwkit_structure::analyse_with`.

use screwkit_structure::equilibrium::{DENSE_LIMIT, EquilibriumAnalysis};
use screwkit_structure::from_mechanism::MechanismStructure;
use screwkit_structure::results::{CaseSummary, case_summary, max_stress, node_name};
use screwkit_structure::{BucklingSolution, StructureAnalysis};
use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};

/// `structure --json`: the model's size, its mass, the equilibrium counts, every load case's
/// anchors and reactions, the natural frequencies and, when asked, the buckling of one case.
/// Its fields are private: their shape is the JSON contract.
#[derive(Debug, Serialize)]
pub struct StructureDocument {
    mechanism: String,
    nodes: usize,
    elements: usize,
    dofs: usize,
    mass: f64,
    rigid_bodies: Vec<String>,
    mechanism_modes: Option<usize>,
    self_stress_states: Option<usize>,
    cases: Vec<CaseDocument>,
    modes: Vec<FrequencyDocument>,
    links: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    buckling: Option<BucklingDocument>,
    equilibrium: EquilibriumDocument,
}

impl StructureDocument {
    /// The document of `result`, the analysis of `s` (the structure of the mechanism `name`).
    pub fn new(name: &str, s: &MechanismStructure, result: &StructureAnalysis) -> Self {
        let eq = result.equilibrium.as_ref();
        StructureDocument {
            mechanism: name.to_string(),
            nodes: s.model.nodes.len(),
            elements: s.model.elements.len(),
            dofs: 6 * s.model.nodes.len(),
            mass: result.mass,
            rigid_bodies: s.rigid_bodies.clone(),
            mechanism_modes: eq.map(|e| e.mechanisms),
            self_stress_states: eq.map(|e| e.self_stress_states),
            cases: result
                .statics
                .iter()
                .map(|c| CaseDocument::new(case_summary(s, c)))
                .collect(),
            modes: result
                .frequencies
                .iter()
                .map(|&frequency| FrequencyDocument { frequency })
                .collect(),
            links: s.model.links.len(),
            buckling: result
                .buckling
                .as_ref()
                .map(|b| BucklingDocument::new(s, b)),
            equilibrium: match eq {
                Some(eq) => EquilibriumDocument::Counts {
                    rows: eq.rows,
                    unknowns: eq.unknowns,
                    rank: eq.rank,
                    tolerance: eq.tolerance,
                    smallest_kept: eq.smallest_kept,
                    largest_dropped: eq.largest_dropped,
                },
                None => EquilibriumDocument::NotAnalysed {
                    note: format!(
                        "not analysed: the equilibrium matrix is above the dense limit of {DENSE_LIMIT} rows or columns"
                    ),
                },
            },
        }
    }

    /// The document as JSON.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self)
            .expect("a structure document has string keys and serialisable values")
    }
}

/// A map written in the order of its entries (anchor ids in file order), not sorted.
#[derive(Debug)]
struct Ordered<T>(Vec<(String, T)>);

impl<T: Serialize> Serialize for Ordered<T> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (key, value) in &self.0 {
            map.serialize_entry(key, value)?;
        }
        map.end()
    }
}

/// One load case: the largest displacement, each anchor's motion, each support's reaction.
#[derive(Debug, Serialize)]
struct CaseDocument {
    case: String,
    max_displacement: f64,
    max_displacement_at: String,
    anchors: Ordered<AnchorMotion>,
    reactions: Ordered<Reaction>,
    max_von_mises: Option<f64>,
    max_von_mises_member: Option<String>,
    max_node_displacement: f64,
    residual: f64,
}

impl CaseDocument {
    fn new(c: CaseSummary) -> Self {
        CaseDocument {
            case: c.case,
            max_displacement: c.max_displacement,
            max_displacement_at: c.max_displacement_at,
            anchors: Ordered(
                c.anchors
                    .into_iter()
                    .map(|(id, u, r)| {
                        (
                            id,
                            AnchorMotion {
                                displacement: u.to_vec(),
                                rotation: r.to_vec(),
                            },
                        )
                    })
                    .collect(),
            ),
            reactions: Ordered(
                c.reactions
                    .into_iter()
                    .map(|(id, force, moment)| (id, Reaction { force, moment }))
                    .collect(),
            ),
            max_von_mises: c.max_von_mises,
            max_von_mises_member: c.max_von_mises_member,
            max_node_displacement: c.max_node_displacement,
            residual: c.residual,
        }
    }
}

/// An anchor's translation (m) and rotation (rad).
#[derive(Debug, Serialize)]
struct AnchorMotion {
    displacement: Vec<f64>,
    rotation: Vec<f64>,
}

/// A support's reaction force (N) and moment (N m).
#[derive(Debug, Serialize)]
struct Reaction {
    force: [f64; 3],
    moment: [f64; 3],
}

/// One natural frequency (Hz).
#[derive(Debug, Serialize)]
struct FrequencyDocument {
    frequency: f64,
}

/// The equilibrium-matrix counts' basis, or why there are none.
#[derive(Debug, Serialize)]
#[serde(untagged)]
enum EquilibriumDocument {
    Counts {
        rows: usize,
        unknowns: usize,
        rank: usize,
        tolerance: f64,
        smallest_kept: Option<f64>,
        largest_dropped: Option<f64>,
    },
    NotAnalysed {
        note: String,
    },
}

/// The load factors of one case and, per mode, the anchors' motion (largest node translation 1).
#[derive(Debug, Serialize)]
struct BucklingDocument {
    case: String,
    compressed_elements: usize,
    load_factors: Vec<f64>,
    modes: Vec<BucklingModeDocument>,
    #[serde(skip_serializing_if = "Option::is_none")]
    note: Option<String>,
}

#[derive(Debug, Serialize)]
struct BucklingModeDocument {
    load_factor: f64,
    residual: f64,
    anchors: Ordered<AnchorMotion>,
}

impl BucklingDocument {
    fn new(s: &MechanismStructure, b: &BucklingSolution) -> Self {
        BucklingDocument {
            case: b.case.clone(),
            compressed_elements: b.compressed,
            load_factors: b.modes.iter().map(|m| m.load_factor).collect(),
            modes: b
                .modes
                .iter()
                .map(|m| BucklingModeDocument {
                    load_factor: m.load_factor,
                    residual: m.residual,
                    anchors: Ordered(
                        s.anchors
                            .iter()
                            .map(|(_, id, n)| {
                                let d = m.shape[n.0];
                                (
                                    id.clone(),
                                    AnchorMotion {
                                        displacement: d[..3].to_vec(),
                                        rotation: d[3..].to_vec(),
                                    },
                                )
                            })
                            .collect(),
                    ),
                })
                .collect(),
            note: b.modes.is_empty().then(|| no_buckling_note(b)),
        }
    }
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

/// `structure`'s text: the model, the equilibrium counts, each case's anchors and reactions,
/// the frequencies and, when asked, the buckling.
pub fn structure_text(name: &str, s: &MechanismStructure, result: &StructureAnalysis) -> String {
    let mut out = format!("{name}: structure\n");
    out.push_str(&format!(
        "  nodes {}, elements {}, links {} (joints and rigid ties), mass {:.4} kg\n",
        s.model.nodes.len(),
        s.model.elements.len(),
        s.model.links.len(),
        result.mass
    ));
    if !s.rigid_bodies.is_empty() {
        out.push_str(&format!("  rigid bodies: {}\n", s.rigid_bodies.join(", ")));
    }
    out.push_str(&equilibrium_line(result.equilibrium.as_ref()));
    for c in &result.statics {
        out.push_str(&format!(
            "\ncase `{}` (residual {:.1e})\n",
            c.case, c.residual
        ));
        out.push_str("  anchor        ux (m)        uy (m)        uz (m)        rx (rad)      ry (rad)      rz (rad)\n");
        for (_, id, n) in &s.anchors {
            out.push_str(&format!("  {id:<12}"));
            for x in c.displacements[n.0] {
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
    if !result.frequencies.is_empty() {
        out.push_str("\nnatural frequencies (Hz):");
        for f in &result.frequencies {
            out.push_str(&format!(" {f:.5}"));
        }
        out.push('\n');
    }
    if let Some(b) = &result.buckling {
        out.push_str(&buckling_text(s, b));
    }
    out
}

fn equilibrium_line(eq: Option<&EquilibriumAnalysis>) -> String {
    match eq {
        Some(eq) => format!(
            "  equilibrium matrix {}×{}, rank {}: mechanisms {}, states of self-stress {}\n",
            eq.rows, eq.unknowns, eq.rank, eq.mechanisms, eq.self_stress_states
        ),
        None => "  equilibrium matrix: above the dense limit, not analysed\n".to_string(),
    }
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
