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
use serde_json::{Value, json};

/// Everything `screwkit mobility` reports.
#[derive(Debug, Clone)]
pub struct MobilityAnalysis {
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

/// The contract's fields (in its order), then ours. Without a finite-mobility analysis its
/// fields are null and `finite_mobility_note` says why.
pub fn mobility_json(
    m: &Mobility,
    f: Option<&FiniteMobility>,
    stress: Option<&SelfStress>,
) -> Value {
    let mut v = json!({
        "mechanism": m.mechanism,
        "bodies": m.bodies,
        "joints": m.joints,
        "freedoms": m.freedoms,
        "loops": m.loops,
        "rank": m.rank,
        "mobility": m.mobility,
        "redundant_constraints": m.redundant_constraints,
        "gruebler_kutzbach": m.gruebler_kutzbach,
        "singular": f.map(|f| f.singular),
        "finite_mobility": f.map(|f| f.finite),
        "idle_freedoms": f.map(|f| f.idle_freedoms),
        "tolerance": m.tolerance,
        "smallest_kept_sigma": m.smallest_kept_sigma,
        "largest_dropped_sigma": m.largest_dropped_sigma,
        "singular_values": m.singular_values,
        "length_scale": m.length_scale,
        "method": m.method.name(),
    });
    let fields = v.as_object_mut().expect("an object");
    match f {
        Some(f) => {
            fields.insert("branches".into(), json!(f.branches));
            fields.insert("rank_nearby".into(), json!(f.rank_nearby));
            fields.insert("branch_list".into(), branch_list_json(f));
        }
        None => {
            fields.insert("finite_mobility_note".into(), finite_not_analysed(m).into());
        }
    }
    fields.insert("rank_warning".into(), json!(m.rank_warning()));
    fields.insert("self_stress".into(), json!(stress));
    if stress.is_none() {
        fields.insert(
            "self_stress_note".into(),
            "not analysed: the rank was decided by the sparse iteration, which finds no basis of the states"
                .into(),
        );
    }
    v
}

/// The branches through the configuration, numbered from 1 as `--branch K` takes them.
fn branch_list_json(f: &FiniteMobility) -> Value {
    let list: Vec<Value> = f
        .branch_list
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let tangents: Vec<serde_json::Map<String, Value>> = b
                .tangents
                .iter()
                .map(|t| {
                    t.components
                        .iter()
                        .map(|(l, x)| (l.clone(), json!(x)))
                        .collect()
                })
                .collect();
            json!({
                "branch": i + 1,
                "dimension": b.dimension,
                "rank_deficient": b.rank_deficient,
                "rank_nearby": b.rank_nearby,
                "first_order_nearby": b.first_order_nearby,
                "cone_dimension": b.cone_dimension,
                "tangents": tangents,
            })
        })
        .collect();
    Value::Array(list)
}
