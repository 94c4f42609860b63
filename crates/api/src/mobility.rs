//! `mobility`: the analysis at the reference configuration and its JSON (`mobility --json`).
//!
//! Owns which analyses run at which size (the finite mobility and the self-stress basis only
//! where the rank is decided by dense SVD) and the JSON object of the CLI contract. Not: the
//! text the CLI prints (crates/cli), the analyses themselves (crates/kinematics).

use crate::Error;
use crate::load::kinematics_error;
use screwkit_graph::{Mechanism, Source, Topology};
use screwkit_kinematics::constraint::ConstraintMatrix;
use screwkit_kinematics::{FiniteMobility, Mobility, RankMethod, SelfStress};
use serde::Serialize;
use serde_json::Value;

/// Everything `screwkit mobility` reports.
#[derive(Debug, Clone)]
pub struct MobilityAnalysis {
    /// The rank decision at the reference and its counts.
    pub mobility: Mobility,
    /// None where the rank was decided sparse (see [`finite_not_analysed`]).
    pub finite: Option<FiniteMobility>,
    /// Which joints carry the redundant constraints; None where the rank was decided sparse.
    pub stress: Option<SelfStress>,
}

impl MobilityAnalysis {
    /// The mobility of `m` at its reference configuration, with `tolerance` relative to the
    /// largest singular value.
    pub fn at_reference(m: &Mechanism, tolerance: f64, source: &Source) -> Result<Self, Error> {
        let topology = Topology::new(m);
        let mob = Mobility::at_reference(m, &topology, tolerance)
            .map_err(|e| kinematics_error(e, source))?;
        let dense = mob.method == RankMethod::DenseSvd;
        // The finite-mobility analysis steps the dense solver; above the size where the rank
        // itself is decided sparse it would take minutes, so it is reported as not analysed.
        let finite = if dense {
            Some(
                screwkit_kinematics::singular::at_reference(m, &topology, tolerance)
                    .map_err(|e| kinematics_error(e, source))?,
            )
        } else {
            None
        };
        // Which joints carry the redundant constraints: a full SVD of the same matrix, so only
        // where the rank itself was decided dense.
        let stress = if dense {
            let c = ConstraintMatrix::reference(m, &topology)
                .map_err(|e| kinematics_error(e, source))?;
            Some(
                SelfStress::from_matrix(m, &topology, &c, mob.rank)
                    .map_err(|e| kinematics_error(e, source))?,
            )
        } else {
            None
        };
        Ok(MobilityAnalysis {
            mobility: mob,
            finite,
            stress,
        })
    }

    /// The document `screwkit mobility --json` prints.
    pub fn document(&self) -> MobilityDocument<'_> {
        MobilityDocument::new(&self.mobility, self.finite.as_ref(), self.stress.as_ref())
    }

    /// The object `screwkit mobility --json` prints.
    pub fn to_json(&self) -> Value {
        mobility_json(&self.mobility, self.finite.as_ref(), self.stress.as_ref())
    }
}

/// Why the finite mobility was not analysed.
pub fn finite_not_analysed(m: &Mobility) -> String {
    format!(
        "not analysed: the {}×{} loop-closure matrix is above the {:.0e} entries up to which the rank is decided by dense SVD, and the finite-mobility test steps the dense solver",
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
    bodies: usize,
    joints: usize,
    freedoms: usize,
    loops: usize,
    rank: usize,
    mobility: usize,
    redundant_constraints: usize,
    gruebler_kutzbach: i64,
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

const SELF_STRESS_NOT_ANALYSED: &str = "not analysed: the rank was decided by the sparse iteration, which finds no basis of the states";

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
            bodies: m.bodies,
            joints: m.joints,
            freedoms: m.freedoms,
            loops: m.loops,
            rank: m.rank,
            mobility: m.mobility,
            redundant_constraints: m.redundant_constraints,
            gruebler_kutzbach: m.gruebler_kutzbach,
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
