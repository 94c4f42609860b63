//! Mobility from the rank of the loop-closure screw matrix.
//!
//! Instantaneous (first-order) mobility = freedoms − rank. Unlike the Grübler–Kutzbach count it
//! sees the special geometry of overconstrained linkages (Bennett, Sarrus, Bricard), whose
//! screws are linearly dependent. The rank is decided by SVD: a singular value counts when it
//! exceeds `tolerance` times the largest; the smallest kept and the largest dropped singular
//! values are reported so that every rank decision shows its margin.

use crate::constraint::{ConstraintMatrix, conditioning};
use crate::error::KinematicsError;
use crate::model::loop_factors;
use crate::reference_joints::ReferenceJoints;
use crate::sparse_rank::{ReferenceLoops, reference_columns, sparse_rank};
use faer::Par;
use screwkit_graph::{Mechanism, Topology};

/// Relative threshold on singular values (σ / σ_max) below which they count as zero.
/// Geometry written to 15+ significant digits gives dropped values near 1e-15; a real
/// constraint gives values far above 1e-6 at any sane design.
pub const DEFAULT_RANK_TOLERANCE: f64 = 1e-9;

/// A rank decision is trusted when the kept and dropped singular values are at least this far
/// apart (and the kept ones this far above the tolerance); below it the mobility is reported
/// with a warning rather than silently. Exact geometry gives gaps of 1e12 and more.
pub const TRUSTED_GAP: f64 = 1e3;

/// How a rank was decided.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum RankMethod {
    /// A dense SVD: every singular value.
    #[serde(rename = "dense SVD")]
    DenseSvd,
    /// Shift-invert on the sparse normal matrix: the smallest singular values only (see
    /// `crate::sparse_rank`).
    #[serde(rename = "sparse shift-invert")]
    SparseShiftInvert,
    /// The singular values of the Fourier blocks of a cyclically symmetric ring (see
    /// `crate::cyclic`): every block's, so the decision keeps its gap at any number of copies.
    #[serde(rename = "cyclic Fourier blocks")]
    CyclicFourier,
}

impl RankMethod {
    /// The name the CLI prints and the JSON carries.
    pub fn name(self) -> &'static str {
        match self {
            RankMethod::DenseSvd => "dense SVD",
            RankMethod::SparseShiftInvert => "sparse shift-invert",
            RankMethod::CyclicFourier => "cyclic Fourier blocks",
        }
    }
}

impl std::fmt::Display for RankMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The mobility analysis of a mechanism at one configuration.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Mobility {
    /// The mechanism's name.
    pub mechanism: String,
    /// Bodies, the ground among them.
    pub bodies: usize,
    /// Joints.
    pub joints: usize,
    /// Joint freedoms.
    pub freedoms: usize,
    /// Independent loops.
    pub loops: usize,
    /// Rank of the 6·loops × freedoms constraint matrix.
    pub rank: usize,
    /// Instantaneous mobility: freedoms − rank.
    pub mobility: usize,
    /// 6·loops − rank: the constraints that repeat others.
    pub redundant_constraints: usize,
    /// The Grübler–Kutzbach count 6(bodies − 1) − Σ(6 − freedoms of each joint), blind to special geometry.
    pub gruebler_kutzbach: i64,
    /// The relative rank tolerance used.
    pub tolerance: f64,
    /// Smallest singular value counted in the rank, relative to the largest.
    pub smallest_kept_sigma: Option<f64>,
    /// Largest singular value dropped from the rank, relative to the largest.
    pub largest_dropped_sigma: Option<f64>,
    /// All singular values relative to the largest, in decreasing order.
    pub singular_values: Vec<f64>,
    /// The length (m) that linear screw parts were divided by before the rank decision.
    pub length_scale: f64,
    /// How the rank was decided.
    pub method: RankMethod,
    /// For the sparse method: why the smallest singular values may not have converged.
    pub unsettled: Option<String>,
}

/// `Mobility::at_reference` decides by dense SVD up to this many matrix entries (about a
/// second of SVD) and by the sparse shift-invert iteration above it. It is also the size up to
/// which the analyses that need the dense matrix (finite mobility, self-stress) run
/// ([`Mobility::within_dense_limit`]).
pub const DENSE_RANK_ENTRIES: usize = 1_000_000;

/// From this many matrix entries up to [`DENSE_RANK_ENTRIES`], `Mobility::at_reference` tries
/// the sparse shift-invert iteration first and keeps its answer when it is sure (settled, with a
/// trusted gap and margin), falling back to the dense SVD otherwise. Below it the dense SVD is
/// about as fast (CPU time measured on the lazy tongs: at 20 cells, 7 300 entries, 0.5 ms
/// sparse against 0.7 ms dense; at 40 cells, 29 000 entries, 0.85 against 2.6 ms) and gives
/// every singular value: every file in `graphs/` at its own size but the TSDAM rings stays on
/// it.
pub const FAST_RANK_ENTRIES: usize = 20_000;

impl Mobility {
    /// Ratio of the smallest kept to the largest dropped singular value: the margin of the
    /// rank decision (infinite when nothing was dropped or nothing kept).
    pub fn gap(&self) -> f64 {
        match (self.smallest_kept_sigma, self.largest_dropped_sigma) {
            (Some(k), Some(d)) if d > 0.0 => k / d,
            _ => f64::INFINITY,
        }
    }

    /// Why the rank decision should not be trusted, when it should not: the kept and dropped
    /// singular values are too close to each other or to the tolerance (a long, ill-conditioned
    /// chain; axes nearly parallel or nearly intersecting).
    pub fn rank_warning(&self) -> Option<String> {
        if let Some(why) = &self.unsettled {
            return Some(format!(
                "unsure rank decision: {why}; rank {} and mobility {} may be wrong (a dense SVD of a smaller copy of the mechanism decides exactly)",
                self.rank, self.mobility
            ));
        }
        let kept = self.smallest_kept_sigma?;
        let gap = self.gap();
        let margin = kept / self.tolerance;
        let why = if gap < TRUSTED_GAP {
            format!(
                "the smallest kept singular value ({kept:.2e}) is only {gap:.1e} times the largest dropped one"
            )
        } else if margin < TRUSTED_GAP.sqrt() {
            format!(
                "the smallest kept singular value ({kept:.2e}) is only {margin:.1e} times the tolerance"
            )
        } else {
            return None;
        };
        Some(format!(
            "ill-conditioned rank decision: {why}; rank {} and mobility {} may be wrong (a trusted decision has a gap of {TRUSTED_GAP:.0e} or more)",
            self.rank, self.mobility
        ))
    }

    /// Mobility of a mechanism at its reference configuration, factorising on `par`'s threads
    /// ([`crate::SolverOptions::par`] says why one thread is the default).
    ///
    /// Small matrices (below [`FAST_RANK_ENTRIES`]) by dense SVD; medium ones by the sparse
    /// iteration when it is sure ([`Mobility::is_trusted`]), else by dense SVD, so that within
    /// the dense limit the answer is never less sure than the dense SVD's; large ones (above
    /// [`DENSE_RANK_ENTRIES`]) by the sparse iteration alone. [`Mobility::dense_at_reference`]
    /// gives every singular value at any size the dense SVD takes.
    pub fn at_reference(
        m: &Mechanism,
        topology: &Topology,
        tolerance: f64,
        par: Par,
    ) -> Result<Self, KinematicsError> {
        let entries = Self::entries(m, topology);
        if entries > DENSE_RANK_ENTRIES {
            return Self::sparse_at_reference(m, topology, tolerance, par);
        }
        if entries >= FAST_RANK_ENTRIES {
            // A sparse failure (a freedom in no loop, a factorisation faer refuses) is not the
            // user's error here: the dense SVD decides, and reports what is wrong if anything.
            if let Ok(fast) = Self::sparse_at_reference(m, topology, tolerance, par)
                && fast.is_trusted()
            {
                return Ok(fast);
            }
        }
        Self::dense_at_reference(m, topology, tolerance, par)
    }

    /// Mobility at the reference by dense SVD, whatever the size up to the dense limit
    /// ([`crate::constraint`]'s `MAX_DENSE_ENTRIES`): every singular value (`--spectrum`).
    pub fn dense_at_reference(
        m: &Mechanism,
        topology: &Topology,
        tolerance: f64,
        par: Par,
    ) -> Result<Self, KinematicsError> {
        let joints = ReferenceJoints::evaluate(m)?;
        let c = ConstraintMatrix::assemble(m, topology, &joints.twists, &joints.points)?;
        Self::from_matrix(m, topology, &c, tolerance, par)
    }

    /// Every singular value where the matrix is within [`DENSE_RANK_ENTRIES`] (the dense SVD,
    /// as [`Mobility::at_reference`] decided before the sparse iteration took the medium
    /// sizes), else [`Mobility::at_reference`]: for reports that plot the spectrum or print the
    /// dense SVD's margins.
    pub fn spectrum_at_reference(
        m: &Mechanism,
        topology: &Topology,
        tolerance: f64,
        par: Par,
    ) -> Result<Self, KinematicsError> {
        if Self::entries(m, topology) > DENSE_RANK_ENTRIES {
            Self::sparse_at_reference(m, topology, tolerance, par)
        } else {
            Self::dense_at_reference(m, topology, tolerance, par)
        }
    }

    /// Entries of the 6·loops × freedoms loop-closure matrix.
    fn entries(m: &Mechanism, topology: &Topology) -> usize {
        (6 * topology.loops.len()).saturating_mul(m.freedoms())
    }

    /// Whether the loop-closure matrix is within [`DENSE_RANK_ENTRIES`]: the size up to which
    /// the analyses built on the dense matrix (finite mobility, self-stress) run, whichever
    /// method decided the rank.
    pub fn within_dense_limit(&self) -> bool {
        (6 * self.loops).saturating_mul(self.freedoms) <= DENSE_RANK_ENTRIES
    }

    /// Whether the rank decision is sure: settled, and its gap and margin trusted
    /// ([`Mobility::rank_warning`] has nothing to say).
    pub fn is_trusted(&self) -> bool {
        self.rank_warning().is_none()
    }

    /// Mobility at the reference by the sparse shift-invert iteration, whatever the size.
    pub fn sparse_at_reference(
        m: &Mechanism,
        topology: &Topology,
        tolerance: f64,
        par: Par,
    ) -> Result<Self, KinematicsError> {
        // The rank needs the joints' screws and points (the conditioning), each evaluated
        // once, and the loops' factors: not the named points the solvers follow nor the rest
        // of the kinematic model (its names and labels, and evaluating the points, took as
        // long as the iteration itself on the TSDAM ring).
        let joints = ReferenceJoints::evaluate(m)?;
        for (j, twists) in joints.twists.iter().enumerate() {
            if !twists
                .iter()
                .all(|t| t.to_vector().iter().all(|x| x.is_finite()))
            {
                return Err(KinematicsError::NonFinite {
                    joint: m.joints[j].id.clone(),
                });
            }
        }
        let (center, length_scale) = conditioning(&joints.points);
        let screws: Vec<_> = joints.twists.into_iter().flatten().collect();
        let loops = loop_factors(m, topology);
        let columns = reference_columns(&loops, &screws, &center, length_scale);
        let reference = ReferenceLoops {
            loops: &loops,
            columns: &columns,
            freedoms: m.freedoms(),
        };
        let r = sparse_rank(&reference, tolerance, par).map_err(|e| {
            KinematicsError::BadInput(format!("the sparse rank decision failed: {e}"))
        })?;
        let freedoms = m.freedoms();
        let loops = topology.loops.len();
        Ok(Self {
            mechanism: m.name.clone(),
            bodies: m.bodies.len(),
            joints: m.joints.len(),
            freedoms,
            loops,
            rank: r.rank,
            mobility: freedoms - r.rank,
            redundant_constraints: 6 * loops - r.rank,
            gruebler_kutzbach: m.gruebler_kutzbach(),
            tolerance,
            smallest_kept_sigma: r.smallest_kept,
            // As the dense SVD lists them: min(rows, columns) values, so nothing is dropped when
            // the rank is that; the columns of freedoms in no loop are zero.
            largest_dropped_sigma: if r.rank == (6 * loops).min(freedoms) {
                None
            } else {
                r.largest_dropped.or(Some(0.0))
            },
            singular_values: r.smallest.iter().rev().copied().collect(),
            length_scale,
            method: RankMethod::SparseShiftInvert,
            unsettled: unsettled(&r),
        })
    }

    /// Mobility from an assembled constraint matrix.
    pub fn from_matrix(
        m: &Mechanism,
        topology: &Topology,
        c: &ConstraintMatrix,
        tolerance: f64,
        par: Par,
    ) -> Result<Self, KinematicsError> {
        let (rows, cols) = (c.matrix.nrows(), c.matrix.ncols());
        let sigma = if rows == 0 || cols == 0 {
            Vec::new()
        } else {
            crate::dense::singular_values(c.matrix.as_ref(), par)
                .map_err(|_| KinematicsError::Svd { rows, cols })?
        };
        let largest = sigma.first().copied().unwrap_or(0.0);
        let relative: Vec<f64> = if largest > 0.0 {
            sigma.iter().map(|s| s / largest).collect()
        } else {
            vec![0.0; sigma.len()]
        };
        let rank = relative.iter().take_while(|&&s| s > tolerance).count();
        let freedoms = m.freedoms();
        let loops = topology.loops.len();
        Ok(Self {
            mechanism: m.name.clone(),
            bodies: m.bodies.len(),
            joints: m.joints.len(),
            freedoms,
            loops,
            rank,
            mobility: freedoms - rank,
            redundant_constraints: 6 * loops - rank,
            gruebler_kutzbach: m.gruebler_kutzbach(),
            tolerance,
            smallest_kept_sigma: rank.checked_sub(1).map(|i| relative[i]),
            largest_dropped_sigma: relative.get(rank).copied(),
            singular_values: relative,
            length_scale: c.length_scale,
            method: RankMethod::DenseSvd,
            unsettled: None,
        })
    }
}

/// Why a sparse rank decision is unsure, if it is.
fn unsettled(r: &crate::sparse_rank::SparseRank) -> Option<String> {
    if r.full_block {
        // The block held only null directions (and too few kept ones) and may not widen: more
        // null directions may lie outside it, so the rank is an upper bound.
        return Some(format!(
            "the null space fills the sparse iteration's block of {} vectors, which may not widen at this size: the rank is at most {} (the mobility at least the one printed)",
            r.block, r.rank
        ));
    }
    if !r.settled {
        return Some(format!(
            "the sparse iteration did not settle in {} iterations: the smallest kept singular value is too close to the null space or to its neighbours for the normal equations to separate",
            r.iterations
        ));
    }
    match r.smallest_kept {
        Some(kept) if kept < r.resolution => Some(format!(
            "the smallest kept singular value ({kept:.2e}) is below the {:.0e} the sparse iteration's shift resolves from the null space",
            r.resolution
        )),
        _ => None,
    }
}
