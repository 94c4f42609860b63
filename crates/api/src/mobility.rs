//! `mobility`: the analysis at the reference configuration and its JSON (`mobility --json`).
//!
//! Owns which analyses run at which size (the finite mobility and the self-stress basis only
//! where the loop-closure matrix is within the dense limit, whichever method decided the rank)
//! and the JSON object of the CLI contract. Not: the
//! text the CLI prints (crates/cli), the analyses themselves (crates/kinematics).

use crate::Error;
use crate::load::kinematics_error;
use screwkit_graph::{Mechanism, Source, Topology};
use screwkit_kinematics::ConstraintMatrix;
use screwkit_kinematics::{FiniteMobility, Mobility, SelfStress};
use serde::Serialize;
use serde_json::Value;

/// Everything `screwkit mobility` reports.
#[derive(Debug, Clone)]
pub struct MobilityAnalysis {
    /// The rank decision at the reference and its counts.
    pub mobility: Mobility,
    /// None above the dense limit (see [`finite_not_analysed`]).
    pub finite: Option<FiniteMobility>,
    /// Which joints carry the redundant constraints; None above the dense limit.
    pub stress: Option<SelfStress>,
    /// Whether the rank was decided by dense SVD on request (`--spectrum`): the text then lists
    /// every singular value, as the JSON's `singular_values` does.
    pub spectrum: bool,
}

impl MobilityAnalysis {
    /// The mobility of `m` at its reference configuration, with `tolerance` relative to the
    /// largest singular value.
    pub fn at_reference(m: &Mechanism, tolerance: f64, source: &Source) -> Result<Self, Error> {
        Self::at_reference_with(m, tolerance, source, false)
    }

    /// As [`MobilityAnalysis::at_reference`]; with `spectrum`, the rank is decided by dense
    /// SVD whatever the size, so that `singular_values` holds every singular value
    /// (`mobility --spectrum`; above the dense limit that is an error).
    pub fn at_reference_with(
        m: &Mechanism,
        tolerance: f64,
        source: &Source,
        spectrum: bool,
    ) -> Result<Self, Error> {
        let topology = Topology::new(m);
        let par = screwkit_kinematics::Par::Seq;
        let mob = if spectrum {
            Mobility::dense_at_reference(m, &topology, tolerance, par)
        } else {
            Mobility::at_reference(m, &topology, tolerance, par)
        }
        .map_err(|e| kinematics_error(e, source))?;
        let dense = mob.within_dense_limit();
        // The finite-mobility analysis steps the dense solver; above the dense limit it would
        // take minutes, so it is reported as not analysed.
        let finite = if dense {
            Some(
                screwkit_kinematics::singular::at_reference(m, &topology, tolerance)
                    .map_err(|e| kinematics_error(e, source))?,
            )
        } else {
            None
        };
        // Which joints carry the redundant constraints: a full SVD of the same matrix, so only
        // within the dense limit (its rank is the decision's, fast or dense: the same one).
        let stress = if dense {
            let c = ConstraintMatrix::reference(m, &topology)
                .map_err(|e| kinematics_error(e, source))?;
            Some(
                SelfStress::from_matrix(m, &topology, &c, mob.rank, screwkit_kinematics::Par::Seq)
                    .map_err(|e| kinematics_error(e, source))?,
            )
        } else {
            None
        };
        Ok(MobilityAnalysis {
            mobility: mob,
            finite,
            stress,
            spectrum,
        })
    }

    /// The document `screwkit mobility --json` prints.
    pub fn document(&self) -> MobilityDocument<'_> {
        MobilityDocument::new(&self.mobility, self.finite.as_ref(), self.stress.as_ref())
    }

    /// The text `screwkit mobility` prints ([`mobility_text`]), with every singular value
    /// after it when they were asked for ([`spectrum_text`]).
    pub fn to_text(&self) -> String {
        let mut out = mobility_text(&self.mobility, self.finite.as_ref(), self.stress.as_ref());
        if self.spectrum {
            out.push_str(&spectrum_text(&self.mobility));
        }
        out
    }

    /// The object `screwkit mobility --json` prints.
    pub fn to_json(&self) -> Value {
        mobility_json(&self.mobility, self.finite.as_ref(), self.stress.as_ref())
    }
}

/// Why the finite mobility was not analysed.
pub fn finite_not_analysed(m: &Mobility) -> String {
    format!(
        "not analysed: the {}×{} loop-closure matrix is above the {:.0e} entries up to which the dense analyses run, and the finite-mobility test steps the dense solver",
        6 * m.loops,
        m.freedoms,
        screwkit_kinematics::mobility::DENSE_RANK_ENTRIES as f64
    )
}

/// The object `screwkit mobility --json` prints (docs/mobility-json.md): the contract's fields
/// in its order, then ours. A typed document, so the JSON's shape is checked by the compiler
/// and `serde` writes it; without a finite-mobility analysis its fields are null and
/// `finite_mobility_note` says why, and without a self-stress basis `self_stress_note` does.
#[derive(Debug, Clone, Serialize)]
pub struct MobilityDocument<'a> {
    mechanism: &'a str,
    #[serde(flatten)]
    counts: Counts,
    singular: Option<bool>,
    finite_mobility: Option<usize>,
    idle_freedoms: Option<usize>,
    tolerance: f64,
    smallest_kept_sigma: Option<f64>,
    largest_dropped_sigma: Option<f64>,
    singular_values: &'a [f64],
    length_scale: f64,
    method: &'static str,
    #[serde(flatten)]
    finite_detail: FiniteDetail<'a>,
    rank_warning: Option<String>,
    self_stress: Option<&'a SelfStress>,
    #[serde(skip_serializing_if = "Option::is_none")]
    self_stress_note: Option<&'static str>,
}

/// The counts every mobility document starts with (`mobility --json`, a sweep's rows).
#[derive(Debug, Clone, Serialize)]
pub(crate) struct Counts {
    bodies: usize,
    joints: usize,
    freedoms: usize,
    loops: usize,
    rank: usize,
    mobility: usize,
    redundant_constraints: usize,
    gruebler_kutzbach: i64,
}

impl Counts {
    pub(crate) fn of(m: &Mobility) -> Self {
        Counts {
            bodies: m.bodies,
            joints: m.joints,
            freedoms: m.freedoms,
            loops: m.loops,
            rank: m.rank,
            mobility: m.mobility,
            redundant_constraints: m.redundant_constraints,
            gruebler_kutzbach: m.gruebler_kutzbach,
        }
    }
}

/// The finite-mobility fields beyond the contract's: the branches when analysed, else why not.
#[derive(Debug, Clone, Serialize)]
#[serde(untagged)]
enum FiniteDetail<'a> {
    Analysed {
        branches: usize,
        rank_nearby: Option<usize>,
        branch_list: Vec<BranchDocument<'a>>,
    },
    NotAnalysed {
        finite_mobility_note: String,
    },
}

/// One branch through the configuration, numbered from 1 as `--branch K` takes it.
#[derive(Debug, Clone, Serialize)]
struct BranchDocument<'a> {
    branch: usize,
    dimension: usize,
    rank_deficient: bool,
    rank_nearby: usize,
    first_order_nearby: usize,
    cone_dimension: usize,
    /// Each tangent as an object of freedom label → component, in the freedoms' order.
    tangents: Vec<TangentDocument<'a>>,
}

/// A tangent's components, written as a JSON object keyed by freedom label.
#[derive(Debug, Clone)]
struct TangentDocument<'a>(&'a [(String, f64)]);

impl Serialize for TangentDocument<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_map(self.0.iter().map(|(label, x)| (label, x)))
    }
}

const SELF_STRESS_NOT_ANALYSED: &str = "not analysed: the loop-closure matrix is above the dense limit, and the sparse iteration that decided the rank finds no basis of the states";

impl<'a> MobilityDocument<'a> {
    /// The document of a mobility, its finite-mobility analysis and its states of self-stress.
    pub fn new(
        m: &'a Mobility,
        f: Option<&'a FiniteMobility>,
        stress: Option<&'a SelfStress>,
    ) -> Self {
        let finite_detail = match f {
            Some(f) => FiniteDetail::Analysed {
                branches: f.branches,
                rank_nearby: f.rank_nearby,
                branch_list: f
                    .branch_list
                    .iter()
                    .enumerate()
                    .map(|(i, b)| BranchDocument {
                        branch: i + 1,
                        dimension: b.dimension,
                        rank_deficient: b.rank_deficient,
                        rank_nearby: b.rank_nearby,
                        first_order_nearby: b.first_order_nearby,
                        cone_dimension: b.cone_dimension,
                        tangents: b
                            .tangents
                            .iter()
                            .map(|t| TangentDocument(&t.components))
                            .collect(),
                    })
                    .collect(),
            },
            None => FiniteDetail::NotAnalysed {
                finite_mobility_note: finite_not_analysed(m),
            },
        };
        MobilityDocument {
            mechanism: &m.mechanism,
            counts: Counts::of(m),
            singular: f.map(|f| f.singular),
            finite_mobility: f.map(|f| f.finite),
            idle_freedoms: f.map(|f| f.idle_freedoms),
            tolerance: m.tolerance,
            smallest_kept_sigma: m.smallest_kept_sigma,
            largest_dropped_sigma: m.largest_dropped_sigma,
            singular_values: &m.singular_values,
            length_scale: m.length_scale,
            method: m.method.name(),
            finite_detail,
            rank_warning: m.rank_warning(),
            self_stress: stress,
            self_stress_note: stress.is_none().then_some(SELF_STRESS_NOT_ANALYSED),
        }
    }
}

/// The JSON value of [`MobilityDocument`].
pub fn mobility_json(
    m: &Mobility,
    f: Option<&FiniteMobility>,
    stress: Option<&SelfStress>,
) -> Value {
    serde_json::to_value(MobilityDocument::new(m, f, stress))
        .expect("a mobility document has string keys and serialisable values")
}

/// Freedoms whose rate along a unit tangent counts as zero: a tangent on a degenerate part of the
/// cone (A02: the lines where cells stay flat) is found to about 1e-6 only.
const STILL: f64 = 1e-4;

/// At most this many labels are named in a list; the rest are counted.
const NAMED: usize = 12;

fn label_list(labels: &[&str]) -> String {
    let mut out = labels
        .iter()
        .take(NAMED)
        .copied()
        .collect::<Vec<_>>()
        .join(", ");
    if labels.len() > NAMED {
        out.push_str(&format!(" and {} more", labels.len() - NAMED));
    }
    out
}

/// "    branch 2 (dimension 1, rank deficient along it: first order 2 nearby): O#2, Q#2 … turn;
/// O0, P0, O#1 … stay". The freedoms that stay are read off the branch's first tangent.
fn branch_lines(f: &FiniteMobility) -> String {
    let mut out = String::new();
    for (i, b) in f.branch_list.iter().enumerate() {
        let rank = if b.rank_deficient {
            format!(
                "rank deficient along it: first order {} nearby",
                b.first_order_nearby
            )
        } else {
            "regular nearby".to_string()
        };
        out.push_str(&format!(
            "    branch {} (dimension {}, {rank})",
            i + 1,
            b.dimension
        ));
        if let Some(t) = b.tangents.first() {
            let (turn, stay): (Vec<&str>, Vec<&str>) = (
                t.components
                    .iter()
                    .filter(|(_, x)| x.abs() > STILL)
                    .map(|(l, _)| l.as_str())
                    .collect(),
                t.components
                    .iter()
                    .filter(|(_, x)| x.abs() <= STILL)
                    .map(|(l, _)| l.as_str())
                    .collect(),
            );
            out.push_str(&format!(": {} turn", label_list(&turn)));
            if !stay.is_empty() {
                out.push_str(&format!("; {} stay", label_list(&stay)));
            }
        }
        out.push('\n');
    }
    out
}

/// "3 states of self-stress, carried by O2 (3), A (3); not by R1, SA (releasing those leaves
/// the mobility unchanged)".
fn self_stress_text(s: &SelfStress) -> String {
    let loaded: Vec<String> = s
        .carried
        .iter()
        .filter(|j| j.states > 0)
        .map(|j| format!("{} ({})", j.joint, j.states))
        .collect();
    let unloaded: Vec<&str> = s.unloaded().collect();
    let mut out = format!(
        "  states of self-stress: {}, carried by {}",
        s.states,
        loaded.join(", ")
    );
    if !unloaded.is_empty() {
        out.push_str(&format!(
            "; not by {} (releasing those leaves the mobility unchanged)",
            unloaded.join(", ")
        ));
    }
    out.push('\n');
    out
}

/// "  singular values / largest (dense SVD, 4): 1.000e0, 6.1e-1, … (kept: the first 3)", every
/// value the decision computed, largest first.
pub fn spectrum_text(m: &Mobility) -> String {
    let values: Vec<String> = m
        .singular_values
        .iter()
        .map(|s| format!("{s:.3e}"))
        .collect();
    format!(
        "  singular values / largest ({}, {}): {} (kept: the first {})\n",
        m.method,
        values.len(),
        values.join(", "),
        m.rank
    )
}

fn sci(x: Option<f64>) -> String {
    x.map_or_else(|| "none".to_string(), |v| format!("{v:.3e}"))
}

/// The text `screwkit mobility` prints: the counts, the rank decision with its singular-value
/// gap, the states of self-stress, the Grübler–Kutzbach count and the finite mobility with its
/// branches.
pub fn mobility_text(
    m: &Mobility,
    f: Option<&FiniteMobility>,
    stress: Option<&SelfStress>,
) -> String {
    let mut out = format!("{}\n", m.mechanism);
    if let Some(w) = m.rank_warning() {
        out.push_str(&format!("  WARNING: {w}\n"));
    }
    out.push_str(&format!(
        "  bodies {}, joints {} ({} freedoms), independent loops {}\n",
        m.bodies, m.joints, m.freedoms, m.loops
    ));
    out.push_str(&format!(
        "  rank of the {}×{} loop-closure screw matrix: {}\n",
        6 * m.loops,
        m.freedoms,
        m.rank
    ));
    out.push_str(&format!(
        "    singular values / largest ({}): smallest kept {}, largest dropped {} (tolerance {:e}",
        m.method,
        sci(m.smallest_kept_sigma),
        sci(m.largest_dropped_sigma),
        m.tolerance
    ));
    let gap = m.gap();
    if gap.is_finite() {
        out.push_str(&format!(", gap {gap:.1e})\n"));
    } else {
        out.push_str(")\n");
    }
    out.push_str(&format!("  mobility (first order): {}\n", m.mobility));
    out.push_str(&format!(
        "  redundant constraints: {}\n",
        m.redundant_constraints
    ));
    if let Some(s) = stress.filter(|s| s.states > 0) {
        out.push_str(&self_stress_text(s));
    }
    let gk = m.gruebler_kutzbach;
    let note = if gk == m.mobility as i64 {
        "agrees"
    } else {
        "differs: the counting formula ignores the special geometry"
    };
    out.push_str(&format!("  Grübler–Kutzbach count: {gk} ({note})\n"));
    match f {
        Some(f) => {
            out.push_str(&format!("  finite mobility: {}\n", f.summary()));
            if f.singular {
                out.push_str(&branch_lines(f));
            }
        }
        None => out.push_str(&format!("  finite mobility: {}\n", finite_not_analysed(m))),
    }
    out
}
