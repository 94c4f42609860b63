//! The loop-closure screw matrix: 6 rows per independent loop, one column per freedom.
//!
//! Differentiating the loop closure Π exp(±q_i $_i) = I gives, per loop, Σ ±q̇_i $_i = 0: the
//! loop's block holds the signed unit screws of its joints. Before stacking, every screw is
//! re-expressed about the centroid of the joints and its linear part divided by a length
//! scale — an invertible change of coordinates per block, so the rank is unchanged, but the
//! singular values no longer depend on where the file puts its origin or on its units. That
//! is what makes one relative tolerance meaningful for a watch mechanism and a 25 m antenna.

use crate::error::KinematicsError;
use faer::Mat;
use nalgebra::Vector3;
use screwkit_graph::{Mechanism, Topology};
use screwkit_screw::Twist;

/// The stacked 6·loops × freedoms constraint matrix of a mechanism at one configuration.
#[derive(Debug, Clone)]
pub struct ConstraintMatrix {
    /// 6·loops rows (each loop's twist rows) by the freedoms.
    pub matrix: Mat<f64>,
    /// Column of each joint's first freedom.
    pub offsets: Vec<usize>,
    /// The point every screw is expressed about.
    pub center: Vector3<f64>,
    /// Linear parts are divided by this (metres).
    pub length_scale: f64,
}

impl ConstraintMatrix {
    /// The matrix at the reference configuration of the file.
    pub fn reference(m: &Mechanism, topology: &Topology) -> Result<Self, KinematicsError> {
        let params = m.param_values_f64();
        let twists = m.joint_twists::<f64>(&params)?;
        let points = m.joint_positions::<f64>(&params)?;
        Self::assemble(m, topology, &twists, &points)
    }

    /// Assemble from the joints' current unit screws (world frame) and their points (used only
    /// for the conditioning centre and scale).
    pub fn assemble(
        m: &Mechanism,
        topology: &Topology,
        twists: &[Vec<Twist<f64>>],
        points: &[Vector3<f64>],
    ) -> Result<Self, KinematicsError> {
        let (center, length_scale) = conditioning(points);
        let offsets = m.freedom_offsets();
        let cols = m.freedoms();
        let rows = 6 * topology.loops.len();
        check_dense_size(rows, cols)?;
        let mut matrix = Mat::<f64>::zeros(rows, cols);
        for (l, lp) in topology.loops.iter().enumerate() {
            for term in &lp.terms {
                let sign = f64::from(term.sign);
                for (f, t) in twists[term.joint].iter().enumerate() {
                    let v = (t.v + t.w.cross(&center)) / length_scale;
                    let col = offsets[term.joint] + f;
                    let entries = [t.w.x, t.w.y, t.w.z, v.x, v.y, v.z];
                    for (r, e) in entries.into_iter().enumerate() {
                        if !e.is_finite() {
                            return Err(KinematicsError::NonFinite {
                                joint: m.joints[term.joint].id.clone(),
                            });
                        }
                        // A joint appears at most once per fundamental loop, so no summing.
                        matrix[(6 * l + r, col)] = sign * e;
                    }
                }
            }
        }
        Ok(Self {
            matrix,
            offsets,
            center,
            length_scale,
        })
    }
}

/// Centroid of the points and their RMS distance from it (1 m when they all coincide).
///
/// Both are computed without overflow for any finite coordinates whose spread fits in an
/// `f64` (a file at 1e300 m is conditioned like one at 1 m): the centroid as a sum of
/// `p / n`, the RMS after dividing by the largest offset.
pub fn conditioning(points: &[Vector3<f64>]) -> (Vector3<f64>, f64) {
    if points.is_empty() {
        return (Vector3::zeros(), 1.0);
    }
    let n = points.len() as f64;
    let center = points.iter().fold(Vector3::zeros(), |a, p| a + p / n);
    let largest = points
        .iter()
        .map(|p| (p - center).amax())
        .fold(0.0f64, f64::max);
    let rms = if largest > 0.0 && largest.is_finite() {
        largest
            * (points
                .iter()
                .map(|p| ((p - center) / largest).norm_squared())
                .sum::<f64>()
                / n)
                .sqrt()
    } else {
        0.0
    };
    let scale = if rms.is_finite() && rms > 0.0 {
        rms
    } else {
        1.0
    };
    (center, scale)
}

/// The largest dense matrix (rows × columns) the rank decision and the solvers will build:
/// 4 000 000 entries, 32 MB per copy. Its SVD takes seconds and the finite-mobility analysis
/// of the same size tens of seconds; the time grows with the cube of the size, so a lazy-tongs
/// chain of 1 000 cells (6 000 × 3 001) would take many minutes and one of 33 333 cells
/// (200 000 × 100 000) 160 GB. Larger mechanisms are refused with
/// [`KinematicsError::TooLarge`] until a sparse solver arrives.
pub const MAX_DENSE_ENTRIES: usize = 4_000_000;

/// Refuse a model whose dense loop-closure matrix (six rows a loop, a column a freedom) is
/// larger than [`MAX_DENSE_ENTRIES`]: the one check every dense solver makes before it allocates.
pub fn check_dense_model(model: &crate::model::KinematicModel) -> Result<(), KinematicsError> {
    check_dense_size(6 * model.loops.len(), model.freedom_count())
}

/// Refuse a dense `rows × cols` matrix larger than [`MAX_DENSE_ENTRIES`].
pub fn check_dense_size(rows: usize, cols: usize) -> Result<(), KinematicsError> {
    if rows.saturating_mul(cols) > MAX_DENSE_ENTRIES {
        return Err(KinematicsError::TooLarge { rows, cols });
    }
    Ok(())
}
