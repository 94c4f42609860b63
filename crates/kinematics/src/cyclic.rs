//! The rank decision of a cyclically symmetric ring by its Fourier blocks.
//!
//! Symmetry-adapted analysis (Kangwai and Guest's symmetry-adapted equilibrium matrices, here
//! for the compatibility side): a ring of N copies with the symmetry C_N ([`CyclicRing`]) is
//! analysed free-floating — unknowns every body's twist V and every joint's rates θ, one
//! equation V_b − V_a − Σ s θ = 0 (six rows) per joint. Written in each copy's own frame (copy
//! k's twists moved back by S^−(k−1)) copy k's equations are copy 1's, and a link joint couples
//! copy k to copy k + 1 through the constant Ad(S): the system is block-circulant, and the
//! discrete Fourier transform splits it into N blocks A_m = A_0 + ω_m A_1, ω_m = e^(2πi m/N).
//! Its null space is the sum of the blocks' null spaces: the first-order motions of the ring and
//! its six rigid motions, which lie in the blocks where conj(ω_m) is an eigenvalue of Ad(S)
//! (m = 0 and m = ±N·α/2π: counted exactly, [`FourierBlocks::rigid_motions`]).
//!
//! Inside a block the body twists are eliminated along a spanning tree of copy 1's own joints
//! (real, the same for every m): the unknowns left are one body's twist and the copy's joint
//! rates, and the rows the copy's own loops and its link joints. The twist columns' range is
//! then projected out of the rate columns, by the known count of rigid motions rather than by a
//! threshold, and the rank decided on what is left (M_m, see [`FourierBlocks::singular_values`]):
//! mobility = Σ_m nullity(M_m). Without that projection the smallest kept singular value is the
//! ring's bending as a slender hoop, σ ~ (2π/N)² (1.1e-9 at N = 40 000, at the tolerance); with
//! it, the smallest is a deployment modulated around the ring, σ ~ 2π/N (2.7e-6 at N = 40 000,
//! TSDAM ring), so the decision stays trusted up to the largest count. Blocks N − m and m are
//! complex conjugates (A_0, A_1 real), so ⌊N/2⌋ + 1 blocks are decided.
//!
//! Conditioning: each copy's frame is centred on copy 1's joints and linear parts are divided
//! by their spread ([`crate::constraint::conditioning`]), so the blocks do not see the ring's
//! radius.

use crate::error::KinematicsError;
use crate::mobility::{Mobility, RankMethod};
use faer::c64;
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::svd::{self as faer_svd, ComputeSvdVectors};
use faer::{Mat, Par};
use nalgebra::{DMatrix, Matrix3, Matrix6, Rotation3, Unit, Vector3, Vector6};
use screwkit_graph::CyclicRing;
use std::collections::VecDeque;

/// How many of the smallest singular values (over all blocks, relative to the largest) the
/// cyclic decision reports: all of them would be N times a block's.
pub const REPORTED_SINGULAR_VALUES: usize = 64;

/// The Fourier blocks of a ring, before their SVDs.
#[derive(Debug, Clone)]
pub struct FourierBlocks {
    /// N, the number of copies.
    pub copies: usize,
    /// The rows of copy 1's own loops (the same in every block), 6 per loop.
    own: DMatrix<f64>,
    /// The link joints' rows: the part on copy 1's bodies.
    link_this: DMatrix<f64>,
    /// The link joints' rows: the part on copy 2's bodies, through Ad(S) (times ω_m).
    link_next: DMatrix<f64>,
    /// The length (m) linear parts were divided by.
    pub length_scale: f64,
    /// α, the turn from copy k to copy k + 1 (rad).
    step_angle: f64,
}

/// What the cyclic decision adds to its [`Mobility`]: the blocks it decided on.
#[derive(Debug, Clone, PartialEq)]
pub struct CyclicSummary {
    /// The module whose copies make the ring.
    pub module: String,
    /// N, the number of copies (and of Fourier blocks).
    pub copies: usize,
    /// The blocks whose SVD was computed (the others are their complex conjugates).
    pub blocks_computed: usize,
    /// Rows of every block (the copy's own loops and its link joints, six each).
    pub rows: usize,
    /// Columns of every block (one body's twist and the copy's joint freedoms).
    pub cols: usize,
    /// Σ_m nullity(A_m): the ring's first-order motions plus its six rigid motions.
    pub nullity: usize,
}

impl CyclicSummary {
    /// One line for the text output.
    pub fn text(&self) -> String {
        format!(
            "cyclic symmetry of module `{}`: {} Fourier blocks of {}×{} (complex; {} SVDs, the rest conjugate), total nullity {} = mobility + 6 rigid motions",
            self.module, self.copies, self.rows, self.cols, self.blocks_computed, self.nullity
        )
    }
}

impl FourierBlocks {
    /// The blocks of `ring` at its reference configuration.
    pub fn new(ring: &CyclicRing) -> Result<Self, KinematicsError> {
        let t = &ring.template;
        let params = t.param_values_f64();
        let twists = t.joint_twists(&params)?;
        let at = t.joint_positions(&params)?;
        let (origin, length_scale) = crate::constraint::conditioning(&at);
        let offsets = t.freedom_offsets();
        let cols = 6 + t.freedoms();
        // Screw columns in copy 1's frame: origin moved to the copy's centre, linear parts
        // divided by the length scale.
        let mut screws: Vec<Vec<Vector6<f64>>> = Vec::with_capacity(twists.len());
        for (j, joint) in twists.iter().enumerate() {
            let mut cols = Vec::with_capacity(joint.len());
            for s in joint {
                let v = (s.v - origin.cross(&s.w)) / length_scale;
                let x = Vector6::new(s.w.x, s.w.y, s.w.z, v.x, v.y, v.z);
                if !x.iter().all(|c| c.is_finite()) {
                    return Err(KinematicsError::NonFinite {
                        joint: t.joints[j].id.clone(),
                    });
                }
                cols.push(x);
            }
            screws.push(cols);
        }
        let ad =
            DMatrix::from_column_slice(6, 6, step_adjoint(ring, &origin, length_scale).as_slice());
        let shift = |b: screwkit_graph::BodyId| ring.body_copy[b.index()];
        let tree = body_tree(ring)?;
        // P_b: body b's twist (copy 1's frame) as a map of (root twist, joint rates).
        let mut twist_of: Vec<Option<DMatrix<f64>>> = vec![None; ring.template_bodies.len()];
        let mut root = DMatrix::zeros(6, cols);
        root.view_mut((0, 0), (6, 6)).fill_with_identity();
        twist_of[0] = Some(root);
        let joint_rows = |j: usize| -> DMatrix<f64> {
            let mut m = DMatrix::zeros(6, cols);
            for (i, s) in screws[j].iter().enumerate() {
                m.set_column(6 + offsets[j] + i, s);
            }
            m
        };
        for &(j, from_a) in &tree.order {
            let [a, b] = t.joints[j].bodies.map(|x| shift(x).0);
            let s = joint_rows(j);
            if from_a {
                let pa = twist_of[a].clone().expect("the tree visits parents first");
                twist_of[b] = Some(pa + s);
            } else {
                let pb = twist_of[b].clone().expect("the tree visits parents first");
                twist_of[a] = Some(pb - s);
            }
        }
        let twist_of: Vec<DMatrix<f64>> = twist_of
            .into_iter()
            .map(|p| p.expect("copy 1's own joints join its bodies (checked by the loader)"))
            .collect();
        let chords: Vec<usize> = (0..ring.own_joints).filter(|j| !tree.in_tree[*j]).collect();
        let mut own = DMatrix::zeros(6 * chords.len(), cols);
        for (r, &j) in chords.iter().enumerate() {
            let [a, b] = t.joints[j].bodies.map(|x| shift(x).0);
            let rows = &twist_of[b] - &twist_of[a] - joint_rows(j);
            own.view_mut((6 * r, 0), (6, cols)).copy_from(&rows);
        }
        let links = t.joints.len() - ring.own_joints;
        let mut link_this = DMatrix::zeros(6 * links, cols);
        let mut link_next = DMatrix::zeros(6 * links, cols);
        for r in 0..links {
            let j = ring.own_joints + r;
            let [(a, sa), (b, sb)] = t.joints[j].bodies.map(shift);
            let mut this = -joint_rows(j);
            let mut next = DMatrix::zeros(6, cols);
            for (body, copy, sign) in [(b, sb, 1.0), (a, sa, -1.0)] {
                if copy == 0 {
                    this += &twist_of[body] * sign;
                } else {
                    next += &ad * &twist_of[body] * sign;
                }
            }
            link_this.view_mut((6 * r, 0), (6, cols)).copy_from(&this);
            link_next.view_mut((6 * r, 0), (6, cols)).copy_from(&next);
        }
        Ok(Self {
            copies: ring.copies,
            own,
            link_this,
            link_next,
            length_scale,
            step_angle: if ring.axis.is_some() {
                ring.step_angle
            } else {
                0.0
            },
        })
    }

    /// Rows of every block.
    pub fn rows(&self) -> usize {
        self.own.nrows() + self.link_this.nrows()
    }

    /// Columns of every block.
    pub fn cols(&self) -> usize {
        self.own.ncols()
    }

    /// Block m: A_0 + ω_m A_1, ω_m = e^(2πi m/N).
    pub fn block(&self, m: usize) -> Mat<c64> {
        let phase = std::f64::consts::TAU * m as f64 / self.copies as f64;
        let omega = c64::new(phase.cos(), phase.sin());
        let (own, cols) = (self.own.nrows(), self.cols());
        Mat::from_fn(self.rows(), cols, |i, j| {
            if i < own {
                c64::new(self.own[(i, j)], 0.0)
            } else {
                let i = i - own;
                c64::new(self.link_this[(i, j)], 0.0) + omega * self.link_next[(i, j)]
            }
        })
    }

    /// How many of the ring's six rigid motions lie in block m: a rigid motion V (world) is
    /// Ad(S)^−(k−1) V in copy k's frame, so block m holds the eigenvectors of Ad(S) with
    /// eigenvalue conj(ω_m). Ad(S) has the eigenvalues of R twice: 1 (twice) and e^(±iα).
    pub fn rigid_motions(&self, m: usize) -> usize {
        let phase = std::f64::consts::TAU * m as f64 / self.copies as f64;
        let omega = c64::new(phase.cos(), phase.sin());
        [0.0, self.step_angle, -self.step_angle]
            .iter()
            .filter(|&&angle| (c64::new(angle.cos(), -angle.sin()) - omega).norm() < 1e-9)
            .count()
            * 2
    }

    /// The joint-rate singular values of blocks 0 … ⌊N/2⌋ (largest first), each with how many
    /// blocks share them (1 for m = 0 and m = N/2, else 2: block N − m is block m's conjugate).
    ///
    /// A block's columns are one body's twist (6) and the joint rates. The twist columns alone
    /// have exactly the block's rigid motions as their null space ([`Self::rigid_motions`]:
    /// a twist field compatible with no joint motion is rigid), and their other singular values
    /// shrink like (m/N)² near the rigid blocks: a long ring bends as a slender hoop, its units
    /// moving nearly rigidly. So the decision is on the joint rates with the twist columns'
    /// range projected out, M_m = (I − U Uᴴ) A_θ (U: the range, by the known count of rigid
    /// motions, not by a threshold): nullity(A_m) = nullity(M_m) + rigid motions in block m, and
    /// the mobility is Σ_m nullity(M_m).
    pub fn singular_values(&self) -> Result<Vec<(usize, Vec<f64>)>, KinematicsError> {
        let (rows, cols) = (self.rows(), self.cols());
        let rates = cols - 6;
        let thin = ComputeSvdVectors::Thin;
        let no = ComputeSvdVectors::No;
        let twist_scratch =
            faer_svd::svd_scratch::<c64>(rows, 6, thin, no, Par::Seq, Default::default());
        let rate_scratch =
            faer_svd::svd_scratch::<c64>(rows, rates, no, no, Par::Seq, Default::default());
        let mut buffer = MemBuffer::new(twist_scratch.or(rate_scratch));
        let n = self.copies;
        let mut total_rigid = 0;
        let mut out = Vec::with_capacity(n / 2 + 1);
        for m in 0..=n / 2 {
            let weight = if m == 0 || 2 * m == n { 1 } else { 2 };
            let a = self.block(m);
            let twist = a.as_ref().subcols(0, 6);
            let mut u = Mat::<c64>::zeros(rows, 6.min(rows));
            let mut s = Diag::<c64>::zeros(6.min(rows));
            faer_svd::svd(
                twist,
                s.as_mut(),
                Some(u.as_mut()),
                None,
                Par::Seq,
                MemStack::new(&mut buffer),
                Default::default(),
            )
            .map_err(|_| KinematicsError::Svd { rows, cols: 6 })?;
            let rigid = self.rigid_motions(m);
            total_rigid += weight * rigid;
            let sigma: Vec<f64> = s.column_vector().iter().map(|x| x.re).collect();
            let range = sigma.len().saturating_sub(rigid);
            // The rigid motions are exact: their singular values are rounding, else the
            // template or the symmetry is not what the loader checked.
            let top = sigma.first().copied().unwrap_or(0.0);
            if let Some(bad) = sigma[range..].iter().find(|&&x| x > 1e-8 * top) {
                return Err(KinematicsError::BadInput(format!(
                    "the cyclic decision's block {m} should hold {rigid} rigid motions, but its twist columns have the singular value {:.3e} (relative) there",
                    bad / top
                )));
            }
            let basis = u.as_ref().subcols(0, range);
            let rate_cols = a.as_ref().subcols(6, rates);
            let coefficients = basis.adjoint() * rate_cols;
            let projected = rate_cols - basis * &coefficients;
            let mut s = Diag::<c64>::zeros(rows.min(rates));
            faer_svd::svd(
                projected.as_ref(),
                s.as_mut(),
                None,
                None,
                Par::Seq,
                MemStack::new(&mut buffer),
                Default::default(),
            )
            .map_err(|_| KinematicsError::Svd { rows, cols: rates })?;
            let mut sigma: Vec<f64> = s.column_vector().iter().map(|x| x.re).collect();
            sigma.sort_by(|x, y| y.total_cmp(x));
            out.push((weight, sigma));
        }
        if total_rigid != 6 {
            return Err(KinematicsError::BadInput(format!(
                "the cyclic decision counts {total_rigid} rigid motions over the blocks, not 6 (N·α is not a multiple of 2π?)"
            )));
        }
        Ok(out)
    }
}

/// The mobility of a cyclically symmetric ring at its reference configuration, by its Fourier
/// blocks (see the module docs), with `tolerance` relative to the largest singular value of
/// all blocks.
pub fn cyclic_mobility(
    ring: &CyclicRing,
    tolerance: f64,
) -> Result<(Mobility, CyclicSummary), KinematicsError> {
    let blocks = FourierBlocks::new(ring)?;
    let sigma = blocks.singular_values()?;
    let largest = sigma
        .iter()
        .filter_map(|(_, s)| s.first().copied())
        .fold(0.0f64, f64::max);
    let scale = if largest > 0.0 { largest } else { 1.0 };
    let cols = blocks.cols() - 6;
    let (mut nullity, mut kept_min, mut dropped_max) = (0usize, None::<f64>, None::<f64>);
    let mut all: Vec<f64> = Vec::new();
    for (weight, s) in &sigma {
        let kept = s.iter().filter(|&&x| x / scale > tolerance).count();
        nullity += weight * (cols - kept);
        if let Some(&k) = s.get(kept.wrapping_sub(1)).filter(|_| kept > 0) {
            kept_min = Some(kept_min.map_or(k / scale, |v: f64| v.min(k / scale)));
        }
        if let Some(&d) = s.get(kept) {
            dropped_max = Some(dropped_max.map_or(d / scale, |v: f64| v.max(d / scale)));
        }
        // The smallest few of each block, with their multiplicity, for the report.
        for &x in s.iter().rev().take(REPORTED_SINGULAR_VALUES) {
            for _ in 0..*weight {
                all.push(x / scale);
            }
        }
    }
    all.sort_by(f64::total_cmp);
    all.truncate(REPORTED_SINGULAR_VALUES);
    all.reverse();
    let mobility = nullity;
    let freedoms = ring.freedoms();
    let loops = ring.loops();
    let rank = freedoms.checked_sub(mobility).ok_or_else(|| {
        KinematicsError::BadInput(format!(
            "the cyclic rank decision found mobility {mobility} above the ring's {freedoms} freedoms"
        ))
    })?;
    let summary = CyclicSummary {
        module: ring.module.clone(),
        copies: ring.copies,
        blocks_computed: sigma.len(),
        rows: blocks.rows(),
        cols: blocks.cols(),
        nullity: nullity + 6,
    };
    let m = Mobility {
        mechanism: ring.template.name.clone(),
        bodies: ring.bodies(),
        joints: ring.joints(),
        freedoms,
        loops,
        rank,
        mobility,
        redundant_constraints: (6 * loops).saturating_sub(rank),
        gruebler_kutzbach: ring.gruebler_kutzbach(),
        tolerance,
        smallest_kept_sigma: kept_min,
        largest_dropped_sigma: dropped_max,
        singular_values: all,
        length_scale: blocks.length_scale,
        method: RankMethod::CyclicFourier,
        unsettled: None,
    };
    Ok((m, summary))
}

/// Ad(S) in copy 1's conditioned frame: S turns by α about the ring's axis; in coordinates
/// centred on `origin` it is x ↦ R x + t with t = (I − R)(c − origin).
fn step_adjoint(ring: &CyclicRing, origin: &Vector3<f64>, length_scale: f64) -> Matrix6<f64> {
    let Some(axis) = ring.axis else {
        return Matrix6::identity();
    };
    let axis = Unit::new_normalize(Vector3::from(axis));
    let r: Matrix3<f64> = *Rotation3::from_axis_angle(&axis, ring.step_angle).matrix();
    let d = Vector3::from(ring.center) - origin;
    let t = (Matrix3::identity() - r) * d / length_scale;
    let mut ad = Matrix6::zeros();
    ad.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    ad.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
    ad.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(t.cross_matrix() * r));
    ad
}

/// A spanning tree of copy 1's own joints from template body 0: the tree joints in the order
/// they reach a new body (with whether they reach it from their first body).
struct BodyTree {
    order: Vec<(usize, bool)>,
    in_tree: Vec<bool>,
}

fn body_tree(ring: &CyclicRing) -> Result<BodyTree, KinematicsError> {
    let t = &ring.template;
    let bodies = ring.template_bodies.len();
    let mut incident: Vec<Vec<usize>> = vec![Vec::new(); bodies];
    for j in 0..ring.own_joints {
        for b in t.joints[j].bodies {
            incident[ring.body_copy[b.index()].0].push(j);
        }
    }
    let mut seen = vec![false; bodies];
    let mut in_tree = vec![false; t.joints.len()];
    let mut order = Vec::with_capacity(bodies.saturating_sub(1));
    let mut queue = VecDeque::from([0usize]);
    seen[0] = true;
    while let Some(x) = queue.pop_front() {
        for &j in &incident[x] {
            let [a, b] = t.joints[j].bodies.map(|b| ring.body_copy[b.index()].0);
            let other = if a == x { b } else { a };
            if !seen[other] {
                seen[other] = true;
                in_tree[j] = true;
                order.push((j, a == x));
                queue.push_back(other);
            }
        }
    }
    if let Some(lost) = seen.iter().position(|s| !s) {
        return Err(KinematicsError::BadInput(format!(
            "body `{}` of module `{}` is not joined to the copy's other bodies by the copy's own joints",
            ring.template_bodies[lost], ring.module
        )));
    }
    Ok(BodyTree { order, in_tree })
}
