//! Everything a time step ([`crate::step`]) works in, allocated once per motion: the joint
//! exponentials, the loops' residuals and columns, the reusable factorisation and the
//! buffers of its solves, and the tree walk of body and point motion.
//!
//! The evaluation here is [`crate::engine::evaluate`] re-arranged for speed, not a different
//! computation:
//! - each freedom's exponential exp(q_f ξ_f) is formed once per configuration and shared by
//!   every loop that crosses the joint and by the tree walk (a loop crossing against the
//!   joint's sense uses its inverse (Rᵀ, −Rᵀp) instead of a second exponential);
//! - a unit rotation axis (revolute and helical freedoms: |ω| = 1) takes Rodrigues' formula
//!   with one sine and cosine, R = cos θ I + sin θ [ω] + (1 − cos θ) ω ωᵀ and
//!   p = (I − R)(ω × v) + θ (ω·v) ω, and a pure translation p = θ v; any other screw the
//!   general series of `screwkit_screw::exp_se3`;
//! - the chord iterations need only the residuals (products and logarithms), not the columns,
//!   dexp⁻¹ or the local screws: those are formed once, at the converged configuration.
//!
//! The results equal `engine::evaluate`'s to roundoff (`tests/step.rs` checks the step
//! against path following, and this module's tests the exponentials against `exp_se3`).

use crate::closure::condition;
use crate::model::{Factor, Geometry, KinematicModel};
use crate::motion::{BodyMotion, MotionState, VelocityInfo, cross_freedom, point_motion};
use crate::sparse::{NumericFactor, SparseFailure, SparseStructure};
use nalgebra::{Matrix3, Vector3};
use screwkit_screw::{Transform, Twist, dexp_inv, exp_se3};
use std::ops::Range;
use std::sync::Arc;

/// How a freedom's exponential is formed (see the module doc).
#[derive(Debug, Clone, Copy)]
enum ScrewExp {
    /// |ω| = 1: Rodrigues with ω ωᵀ, [ω], ω × v and ω·v precomputed.
    Unit {
        w: Vector3<f64>,
        ww: Matrix3<f64>,
        k: Matrix3<f64>,
        u: Vector3<f64>,
        pitch: f64,
    },
    /// ω = 0: a translation along v.
    Translation { v: Vector3<f64> },
    /// Anything else: the general series.
    General { xi: Twist<f64> },
}

impl ScrewExp {
    fn new(xi: &Twist<f64>) -> Self {
        let n2 = xi.w.norm_squared();
        if n2 == 0.0 {
            ScrewExp::Translation { v: xi.v }
        } else if (n2 - 1.0).abs() <= 4.0 * f64::EPSILON {
            let w = xi.w;
            ScrewExp::Unit {
                w,
                ww: w * w.transpose(),
                k: screwkit_screw::so3::hat(&w),
                u: w.cross(&xi.v),
                pitch: w.dot(&xi.v),
            }
        } else {
            ScrewExp::General { xi: *xi }
        }
    }

    /// exp(θ ξ).
    fn exp(&self, theta: f64) -> Transform<f64> {
        match self {
            ScrewExp::Unit { w, ww, k, u, pitch } => {
                let (s, c) = theta.sin_cos();
                let r = Matrix3::from_diagonal_element(c) + k * s + ww * (1.0 - c);
                let p = u - r * u + w * (theta * pitch);
                Transform::new(r, p)
            }
            ScrewExp::Translation { v } => Transform::from_translation(v * theta),
            ScrewExp::General { xi } => exp_se3(&xi.scale(theta)),
        }
    }
}

/// The buffers and the reusable factorisation of the time steps of one motion (see the module
/// doc). Made by [`crate::Kinematics::step_workspace`] for the inputs it was made with; a
/// [`crate::Trajectory`] keeps one for its run.
#[derive(Debug)]
pub struct StepWorkspace {
    pub(crate) structure: Arc<Result<SparseStructure, SparseFailure>>,
    /// The inputs it was made for.
    pub(crate) inputs: Vec<screwkit_graph::FreedomId>,
    kinds: Vec<ScrewExp>,
    /// exp(q_f ξ_f) of every freedom at the configuration last evaluated.
    exps: Vec<Transform<f64>>,
    /// Conditioned residual of every loop.
    pub(crate) residual: Vec<[f64; 6]>,
    /// Conditioned columns of every flat term (a full evaluation).
    pub(crate) columns: Vec<[f64; 6]>,
    /// Every flat term's screw in its loop's frame (a full evaluation).
    pub(crate) local: Vec<Twist<f64>>,
    /// The factorisation, and the configuration it was made at (`factor_at`).
    pub(crate) factor: NumericFactor,
    pub(crate) factor_at: Vec<f64>,
    /// Block right-hand sides and unknowns of the solves.
    pub(crate) block_rhs: Vec<[f64; 6]>,
    pub(crate) unknowns: Vec<f64>,
    /// Loop-level vectors: a chord's right-hand side, the bias.
    pub(crate) loop_a: Vec<[f64; 6]>,
    /// Aᵀ of a rate residual and of a trial's (unknowns long).
    pub(crate) rhs_a: Vec<f64>,
    pub(crate) rhs_b: Vec<f64>,
    pub(crate) bias: Vec<[f64; 6]>,
    /// Full-length vectors: the iterate, the prediction, a trial.
    pub(crate) q: Vec<f64>,
    pub(crate) predicted: Vec<f64>,
    pub(crate) trial: Vec<f64>,
    /// The loops' factors, flat: one allocation the loop passes stream through (the model's
    /// `Vec` per loop lies wherever the allocator put it, which at 50,000 joints misses the
    /// cache loop after loop).
    pub(crate) loops: LoopTerms,
    /// Tree walk: each non-ground body, its parent and its crossing's factors.
    tree: Vec<(usize, usize, Range<usize>)>,
    tree_factors: Vec<Factor>,
    poses: Vec<Transform<f64>>,
    screws: Vec<Twist<f64>>,
    twists: Vec<Twist<f64>>,
    accels: Vec<Twist<f64>>,
    /// What the last step did.
    pub(crate) counts: StepCounts,
}

/// The work of the last time step in a workspace, for the flop bound and for tests of the
/// decisions it takes (`crate::step`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StepCounts {
    /// Evaluations of the loops' residuals alone (exponentials, products, logarithms).
    pub residual_evaluations: usize,
    /// Evaluations with the columns and local screws too.
    pub full_evaluations: usize,
    /// Numeric factorisations of the normal matrix.
    pub factorisations: usize,
    /// Pairs of triangular solves of the chord iterations.
    pub chord_solves: usize,
    /// Pairs of triangular solves of the velocity and of the acceleration.
    pub rate_solves: [usize; 2],
    /// Residuals of the rate equations on the exact rows.
    pub rate_residuals: usize,
}

/// Largest components of an evaluation: conditioned (the solver's) and raw (what is reported).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Norms {
    pub norm: f64,
    pub raw_norm: f64,
}

/// Every loop's factors in one flat array, loop after loop (the model's loops in order).
#[derive(Debug, Clone)]
pub(crate) struct LoopTerms {
    factors: Vec<Factor>,
    /// Where each loop starts in `factors`; the last entry is the total.
    offsets: Vec<usize>,
}

impl LoopTerms {
    /// Each loop's factors, in order.
    pub(crate) fn iter(&self) -> impl Iterator<Item = &[Factor]> + '_ {
        self.offsets.windows(2).map(|w| &self.factors[w[0]..w[1]])
    }
}

impl StepWorkspace {
    /// The workspace of `model` on the sparse `structure` (for `inputs`).
    pub(crate) fn new(
        model: &KinematicModel,
        geo: &Geometry<f64>,
        structure: Arc<Result<SparseStructure, SparseFailure>>,
        inputs: Vec<screwkit_graph::FreedomId>,
    ) -> Result<Self, SparseFailure> {
        let st = structure.as_ref().as_ref().map_err(Clone::clone)?;
        let factor = st.numeric_factor()?;
        let n = model.freedom_count();
        let terms: usize = model.loops.iter().map(Vec::len).sum();
        let loops = model.loops.len();
        let mut tree = Vec::with_capacity(model.tree_order.len());
        let mut tree_factors = Vec::new();
        for &b in &model.tree_order[1..] {
            let (joint, parent) =
                model.parent[b.index()].expect("non-ground bodies have a tree parent");
            let start = tree_factors.len();
            tree_factors.extend(model.crossing(joint, parent));
            tree.push((b.index(), parent.index(), start..tree_factors.len()));
        }
        let bodies = model.body_names.len();
        // The structure's flat terms are the model's loops in order: its offsets are theirs.
        let loop_terms = LoopTerms {
            factors: model.loops.iter().flatten().copied().collect(),
            offsets: st.term_offset.clone(),
        };
        debug_assert_eq!(st.term_offset.last(), Some(&terms));
        Ok(Self {
            loops: loop_terms,
            kinds: geo.screws.iter().map(ScrewExp::new).collect(),
            exps: vec![Transform::identity(); n],
            residual: vec![[0.0; 6]; loops],
            columns: vec![[0.0; 6]; terms],
            local: vec![Twist::zero(); terms],
            factor,
            factor_at: Vec::with_capacity(n),
            block_rhs: vec![[0.0; 6]; st.blocks()],
            unknowns: vec![0.0; st.unknowns],
            loop_a: vec![[0.0; 6]; loops],
            rhs_a: vec![0.0; st.unknowns],
            rhs_b: vec![0.0; st.unknowns],
            bias: Vec::with_capacity(loops),
            q: vec![0.0; n],
            predicted: vec![0.0; n],
            trial: vec![0.0; n],
            tree,
            tree_factors,
            poses: vec![Transform::identity(); bodies],
            screws: vec![Twist::zero(); n],
            twists: vec![Twist::zero(); bodies],
            accels: vec![Twist::zero(); bodies],
            counts: StepCounts::default(),
            structure,
            inputs,
        })
    }

    /// Evaluate the loops at `q`: residuals always, columns and local screws when `full`.
    pub(crate) fn evaluate(
        &mut self,
        model: &KinematicModel,
        geo: &Geometry<f64>,
        q: &[f64],
        full: bool,
    ) -> Norms {
        for ((e, kind), &x) in self.exps.iter_mut().zip(&self.kinds).zip(q) {
            *e = kind.exp(x);
        }
        self.evaluate_loops(model, geo, full)
    }

    /// As [`Self::evaluate`] at the workspace's own iterate `q`.
    pub(crate) fn evaluate_iterate(
        &mut self,
        model: &KinematicModel,
        geo: &Geometry<f64>,
        full: bool,
    ) -> Norms {
        for ((e, kind), &x) in self.exps.iter_mut().zip(&self.kinds).zip(&self.q) {
            *e = kind.exp(x);
        }
        self.evaluate_loops(model, geo, full)
    }

    /// What the last time step in this workspace did (see [`StepCounts`]).
    pub fn last_step_counts(&self) -> StepCounts {
        self.counts
    }

    fn evaluate_loops(&mut self, model: &KinematicModel, geo: &Geometry<f64>, full: bool) -> Norms {
        if full {
            self.counts.full_evaluations += 1;
        } else {
            self.counts.residual_evaluations += 1;
        }
        let (mut norm, mut raw_norm) = (0.0f64, 0.0f64);
        let mut t = 0;
        for (l, factors) in self.loops.iter().enumerate() {
            let start = t;
            let mut p: Option<Transform<f64>> = None;
            for f in factors {
                let e = &self.exps[f.freedom];
                if full {
                    let s = geo.screws[f.freedom].scale(f.sign);
                    self.local[t] = p.as_ref().map_or(s, |p| p.act_twist(&s));
                }
                p = Some(match (&p, f.sign < 0.0) {
                    (None, false) => *e,
                    (None, true) => e.inverse(),
                    (Some(p), false) => p.compose(e),
                    (Some(p), true) => compose_inverse(p, e),
                });
                t += 1;
            }
            let r = p.map_or_else(Twist::zero, |p| log_near_identity(&p));
            let size =
                r.w.iter()
                    .chain(r.v.iter())
                    .fold(0.0f64, |a, x| a.max(x.abs()));
            raw_norm = raw_norm.max(size);
            if full {
                let (columns, local) = (&mut self.columns[start..t], &self.local[start..t]);
                map_columns(model, &r, size, columns, local);
            }
            let rc = condition(&r, &model.center, model.length_scale);
            norm = rc.iter().fold(norm, |a, x| a.max(x.abs()));
            self.residual[l] = rc;
        }
        Norms { norm, raw_norm }
    }

    /// Body and point motion at the configuration last evaluated (its exponentials) with
    /// rates `qd` and accelerations `qdd`: [`crate::motion::motion_from`] on the tree, from
    /// the shared exponentials.
    pub(crate) fn motion(
        &mut self,
        model: &KinematicModel,
        geo: &Geometry<f64>,
        q: Vec<f64>,
        qd: Vec<f64>,
        qdd: Vec<f64>,
    ) -> MotionState {
        self.poses[model.ground.index()] = Transform::identity();
        for (b, parent, range) in &self.tree {
            let mut g = self.poses[*parent];
            for f in &self.tree_factors[range.clone()] {
                let e = &self.exps[f.freedom];
                g = if f.sign < 0.0 {
                    g.compose(&e.inverse())
                } else {
                    g.compose(e)
                };
            }
            self.poses[*b] = g;
        }
        for (j, bodies) in model.joint_ids().zip(&model.joint_bodies) {
            let mut g = self.poses[bodies[0].index()];
            let freedoms = model.joint_freedoms(j);
            let last = freedoms.end.saturating_sub(1);
            for f in freedoms {
                self.screws[f] = g.act_twist(&geo.screws[f]);
                // (The pose after the joint's last freedom is not needed.)
                if f < last {
                    g = g.compose(&self.exps[f]);
                }
            }
        }
        self.twists[model.ground.index()] = Twist::zero();
        self.accels[model.ground.index()] = Twist::zero();
        for (b, parent, range) in &self.tree {
            let mut v = self.twists[*parent];
            let mut a = self.accels[*parent];
            for f in &self.tree_factors[range.clone()] {
                cross_freedom(&mut v, &mut a, &self.screws[f.freedom], f, &qd, &qdd);
            }
            self.twists[*b] = v;
            self.accels[*b] = a;
        }
        let bodies = (0..self.poses.len())
            .map(|b| BodyMotion {
                pose: self.poses[b],
                twist: self.twists[b],
                acceleration: self.accels[b],
            })
            .collect();
        let points = model
            .point_body
            .iter()
            .zip(&geo.points)
            .map(|(&b, p_ref)| {
                let b = b.index();
                point_motion(&self.poses[b], &self.twists[b], &self.accels[b], p_ref)
            })
            .collect();
        MotionState {
            q,
            qd,
            qdd,
            bodies,
            points,
            info: VelocityInfo {
                free_passive: 0,
                idle: 0,
            },
        }
    }
}

/// Below this sin²θ of a loop's rotation, [`log_near_identity`] takes the first terms of the
/// series: the next ones are under 1e-20 of the result.
pub const SERIES_SIN2: f64 = 1e-10;

/// log of a transform near the identity, as `Transform::log` computes it: the rotation vector
/// w = a·θ/sin θ with a = vee(R) (|a| = sin θ) and v = J⁻¹(w) p. A closed loop's product is
/// within roundoff of the identity, where θ/sin θ = 1 + s²/6 + O(s⁴) and
/// J⁻¹ = I − ½[w] + [w]²/12 + O(θ²)[w]² are exact in double precision below
/// [`SERIES_SIN2`]; anything farther from the identity takes the general logarithm.
fn log_near_identity(g: &Transform<f64>) -> Twist<f64> {
    let r = &g.rotation;
    let a = Vector3::new(
        0.5 * (r[(2, 1)] - r[(1, 2)]),
        0.5 * (r[(0, 2)] - r[(2, 0)]),
        0.5 * (r[(1, 0)] - r[(0, 1)]),
    );
    let s2 = a.norm_squared();
    if !(s2 < SERIES_SIN2 && r.trace() > 1.0) {
        return g.log();
    }
    let w = a * (1.0 + s2 / 6.0);
    let p = &g.translation;
    let wp = w.cross(p);
    Twist::new(w, p - wp * 0.5 + w.cross(&wp) / 12.0)
}

/// g · h⁻¹ without forming h⁻¹: (R_g R_hᵀ, p_g − R_g R_hᵀ p_h).
fn compose_inverse(g: &Transform<f64>, h: &Transform<f64>) -> Transform<f64> {
    let r = g.rotation * h.rotation.transpose();
    Transform::new(r, g.translation - r * h.translation)
}

/// Below this largest component of a loop's residual, dexp⁻¹(r) = I − ½ ad_r to double
/// precision: the next term of its series, ad_r²/12, is under 1e-17 of a column.
pub const SERIES_RESIDUAL: f64 = 1e-8;

/// The conditioned columns dexp⁻¹(r)·(local screw) of one loop with residual `r` (largest
/// component `size`): at a converged configuration r is at roundoff and the first term of
/// dexp⁻¹'s series is exact (see [`SERIES_RESIDUAL`]); otherwise the closed form.
fn map_columns(
    model: &KinematicModel,
    r: &Twist<f64>,
    size: f64,
    columns: &mut [[f64; 6]],
    local: &[Twist<f64>],
) {
    if size <= SERIES_RESIDUAL {
        let half = r.scale(-0.5);
        for (c, s) in columns.iter_mut().zip(local) {
            let mapped = *s + half.bracket(s);
            *c = condition(&mapped, &model.center, model.length_scale);
        }
    } else {
        let dinv = dexp_inv(r);
        for (c, s) in columns.iter_mut().zip(local) {
            let mapped = Twist::from_vector(&(dinv * s.to_vector()));
            *c = condition(&mapped, &model.center, model.length_scale);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_term_of_dexp_inv_is_exact_below_the_series_limit() {
        let s = Twist::new(Vector3::new(0.3, -0.2, 0.9), Vector3::new(1.0, 2.0, -0.5));
        for size in [SERIES_RESIDUAL, 1e-12, 1e-15] {
            let r =
                Twist::new(Vector3::new(1.0, -0.5, 0.2), Vector3::new(-0.3, 0.8, 1.0)).scale(size);
            let exact = Twist::from_vector(&(dexp_inv(&r) * s.to_vector()));
            let series = s + r.scale(-0.5).bracket(&s);
            let d = (exact - series).to_vector().abs().max();
            assert!(d <= 2e-16 * s.to_vector().abs().max(), "{size:e}: {d:e}");
        }
    }

    #[test]
    fn the_logarithm_near_the_identity_is_the_logarithm() {
        let xi = Twist::new(Vector3::new(0.3, -0.8, 0.5), Vector3::new(-2.0, 1.0, 0.7));
        // From roundoff to beyond the series limit (θ = 1e-5 is sin²θ = SERIES_SIN2).
        for size in [0.0, 1e-16, 1e-12, 1e-9, 9e-6 / 0.99, 1e-5, 1e-3, 0.5] {
            let g = exp_se3(&xi.scale(size));
            let (a, b) = (log_near_identity(&g), g.log());
            let d = (a - b).to_vector().abs().max();
            assert!(
                d <= 1e-15 * b.to_vector().abs().max().max(1e-300),
                "{size:e}: {d:e}"
            );
        }
    }

    #[test]
    fn the_inverse_composition_is_the_composition_with_the_inverse() {
        let g = exp_se3(&Twist::new(
            Vector3::new(0.3, -0.2, 0.9),
            Vector3::new(1.0, 2.0, -0.5),
        ));
        let h = exp_se3(&Twist::new(
            Vector3::new(-1.0, 0.4, 0.1),
            Vector3::new(0.2, -1.0, 3.0),
        ));
        let (a, b) = (compose_inverse(&g, &h), g.compose(&h.inverse()));
        let d = (a.rotation - b.rotation).abs().max() + (a.translation - b.translation).abs().max();
        assert!(d < 1e-15, "{d:e}");
    }

    #[test]
    fn the_special_exponentials_equal_the_series() {
        let axis = Vector3::new(0.36, -0.48, 0.8);
        let at = Vector3::new(1.0, -2.0, 0.5);
        for xi in [
            Twist::revolute(&at, &axis),
            Twist::prismatic(&axis),
            Twist::helical(&at, &axis, 0.3),
            Twist::new(axis * 2.0, at),
        ] {
            let kind = ScrewExp::new(&xi);
            for theta in [0.0, 1e-9, -0.3, 1.0, 3.0, -7.0] {
                let a = kind.exp(theta);
                let b = exp_se3(&xi.scale(theta));
                let d = (a.rotation - b.rotation).abs().max()
                    + (a.translation - b.translation).abs().max();
                assert!(d < 1e-14, "{xi:?} θ={theta}: {d:e}");
            }
        }
    }
}
