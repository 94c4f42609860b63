//! States of self-stress of the loop-closure equations: the redundant constraints as the
//! wrenches the joints carry with no load applied.
//!
//! The loop-closure matrix C (6 rows per independent loop, one column per freedom) is the
//! kinematics; its transpose is the statics. A vector y = (y₁ … y_L) of one wrench per loop with
//! Cᵀ y = 0 is reciprocal to every joint screw: applied around each loop these wrenches are in
//! equilibrium and do no work on any joint's motion — a state of self-stress, one for each
//! redundant constraint (6·loops − rank). Joint j then transmits W_j = Σ_{loops l ∋ j} ±y_l and
//! carries the state when W_j ≠ 0. A basis of the states is not unique (the SVD's is orthonormal
//! in the conditioned coordinates); how many independent states a joint carries is: the rank of
//! y ↦ W_j over the whole self-stress space. A joint that carries none can be released without
//! changing the mobility; a joint that carries some is where a fabrication error would load the
//! mechanism.

use crate::constraint::ConstraintMatrix;
use crate::error::KinematicsError;
use faer::{Mat, Par};
use screwkit_graph::{Mechanism, Topology};

/// A joint's transmitted wrench counts as zero below this fraction of the largest one of the
/// same state (basis vectors from an SVD with a trusted gap are accurate to far better).
pub const CARRIED_THRESHOLD: f64 = 1e-8;

/// The states of self-stress of a mechanism at one configuration.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SelfStress {
    /// Independent states: the redundant constraints, 6·loops − rank.
    pub states: usize,
    /// For each state of the SVD basis, the joints that carry it (ids, in file order).
    pub basis: Vec<Vec<String>>,
    /// Every joint (file order) with the number of independent states it carries.
    pub carried: Vec<JointStates>,
    /// Relative threshold under which a transmitted wrench counts as zero.
    pub threshold: f64,
}

/// How many independent states of self-stress one joint carries.
#[derive(Debug, Clone, serde::Serialize)]
pub struct JointStates {
    /// The joint's id.
    pub joint: String,
    /// Independent states that load it.
    pub states: usize,
}

impl SelfStress {
    /// The joints that carry no state of self-stress.
    pub fn unloaded(&self) -> impl Iterator<Item = &str> {
        self.carried
            .iter()
            .filter(|j| j.states == 0)
            .map(|j| j.joint.as_str())
    }

    /// States of self-stress from an assembled loop-closure matrix whose rank the mobility
    /// analysis of the same matrix decided ([`crate::Mobility::rank`]): one rank decision, so
    /// the states are always its redundant constraints.
    pub fn from_matrix(
        m: &Mechanism,
        topology: &Topology,
        c: &ConstraintMatrix,
        rank: usize,
        par: Par,
    ) -> Result<Self, KinematicsError> {
        let (rows, cols) = (c.matrix.nrows(), c.matrix.ncols());
        let null = left_null_space(&c.matrix, rank, par)
            .map_err(|_| KinematicsError::Svd { rows, cols })?;
        // W_j(y) for every joint and basis vector: a 6-vector per (joint, state).
        let joints = m.joints.len();
        let mut transmitted = vec![vec![[0.0f64; 6]; null.len()]; joints];
        for (l, lp) in topology.loops.iter().enumerate() {
            for term in &lp.terms {
                let sign = f64::from(term.sign);
                for (k, y) in null.iter().enumerate() {
                    for (i, w) in transmitted[term.joint][k].iter_mut().enumerate() {
                        *w += sign * y[6 * l + i];
                    }
                }
            }
        }
        let norm = |w: &[f64; 6]| w.iter().map(|x| x * x).sum::<f64>().sqrt();
        let basis = (0..null.len())
            .map(|k| {
                let largest = (0..joints)
                    .map(|j| norm(&transmitted[j][k]))
                    .fold(0.0, f64::max);
                (0..joints)
                    .filter(|&j| norm(&transmitted[j][k]) > CARRIED_THRESHOLD * largest)
                    .map(|j| m.joints[j].id.clone())
                    .collect()
            })
            .collect();
        let largest = transmitted.iter().flatten().map(norm).fold(0.0, f64::max);
        let carried = (0..joints)
            .map(|j| JointStates {
                joint: m.joints[j].id.clone(),
                states: carried_rank(&transmitted[j], CARRIED_THRESHOLD * largest, par),
            })
            .collect();
        Ok(Self {
            states: null.len(),
            basis,
            carried,
            threshold: CARRIED_THRESHOLD,
        })
    }
}

/// Orthonormal basis of {y : Cᵀ y = 0} for C of rank `rank`: the left singular vectors after
/// the first `rank`.
fn left_null_space(
    c: &Mat<f64>,
    rank: usize,
    par: Par,
) -> Result<Vec<Vec<f64>>, faer::linalg::svd::SvdError> {
    let (rows, cols) = (c.nrows(), c.ncols());
    if rows == 0 {
        return Ok(Vec::new());
    }
    if cols == 0 {
        return Ok((0..rows)
            .map(|k| (0..rows).map(|i| if i == k { 1.0 } else { 0.0 }).collect())
            .collect());
    }
    let svd = crate::dense::svd(c.as_ref(), false, par)?;
    let u = &svd.u;
    Ok((rank..rows)
        .map(|k| (0..rows).map(|i| u[(i, k)]).collect())
        .collect())
}

/// Rank of the 6 × states map of one joint, counting singular values above `floor`.
fn carried_rank(w: &[[f64; 6]], floor: f64, par: Par) -> usize {
    if w.is_empty() {
        return 0;
    }
    let m = Mat::from_fn(6, w.len(), |i, k| w[k][i]);
    crate::dense::singular_values(m.as_ref(), par)
        .map(|s| s.iter().filter(|&&x| x > floor).count())
        .unwrap_or(0)
}
