//! Velocity and acceleration at an assembled configuration, and the motion of bodies and
//! points.
//!
//! Velocity: per loop Σ ±S_f q̇_f = 0 with S_f the freedoms' current world screws; the inputs'
//! rates are given, the passive rates solved (minimum norm, so idle freedoms stay still).
//! Acceleration, two independent ways:
//! (a) Lie brackets (the paper's eqs. 25–29): per loop J q̈ = −Σ_{i<j} [q̇_i S_i, q̇_j S_j] over
//!     the loop's factors in product order;
//! (b) num-dual ([`dual_motion`]): the loop residual log P differentiated along the motion with
//!     dual numbers, once for the Jacobian that gives the passive rates and twice
//!     (`Dual2_64`, log P(q + t q̇) at t = 0) for the bias, without world screws or brackets;
//!     it solves its own rates, so it checks (a)'s velocity as well as its acceleration.
//! Body twists and accelerations come from the tree; point velocities and accelerations are the
//! time derivatives of ground-frame positions.

use crate::closure::{condition, loop_residuals};
use crate::error::KinematicsError;
use crate::lsq::{LeastSquares, relative_residual};
use crate::model::{Geometry, KinematicModel, body_poses, world_screws};
use faer::{Mat, Par};
use nalgebra::Vector3;
use num_dual::{Dual2_64, Dual64};
use screwkit_graph::FreedomId;
use screwkit_screw::{Transform, Twist};
use std::sync::atomic::{AtomicU64, Ordering};

/// Relative SVD threshold for the kinematic Jacobians.
pub const JACOBIAN_TOLERANCE: f64 = 1e-9;

/// A consistent right-hand side leaves a relative residual at roundoff; an input set that the
/// mechanism cannot follow leaves one of order 1.
const CONSISTENCY_TOLERANCE: f64 = 1e-7;

/// Which solve a right-hand side belongs to.
#[derive(Clone, Copy, PartialEq)]
enum Rhs {
    Velocity,
    Acceleration,
}

/// The world-frame constraint matrix at an assembled configuration, conditioned, split into
/// passive and input columns.
pub struct VelocityProblem {
    /// Every freedom's screw in the world frame at `q`.
    pub screws: Vec<Twist<f64>>,
    /// Every body's displacement from its reference pose.
    pub poses: Vec<Transform<f64>>,
    /// The passive freedoms, in order.
    pub passive: Vec<usize>,
    /// The input freedoms, in order.
    pub inputs: Vec<FreedomId>,
    /// The conditioned constraint matrix's passive columns.
    pub j_passive: Mat<f64>,
    /// Its input columns.
    pub j_inputs: Mat<f64>,
    /// The truncated SVD of `j_passive`.
    pub factor: LeastSquares,
    /// (Σ_f |J_f| |q̇_f|)² of the last velocity solve (f64 bits): the size of the Lie-bracket
    /// terms that make up the acceleration bias, so the scale of its roundoff. The bias itself
    /// may cancel to roundoff (the Bennett linkage at its folded pose), and measured against
    /// itself that roundoff would look like an inconsistent right-hand side.
    bias_scale: AtomicU64,
    /// The threads of the factorisations made for it.
    par: Par,
}

/// What the velocity solve found out about the inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct VelocityInfo {
    /// Dimension of the passive motions left free by the inputs.
    pub free_passive: usize,
    /// Of those, freedoms that move only one body (an RSSR coupler's spin): their rates are 0.
    pub idle: usize,
}

impl VelocityProblem {
    /// The problem at `q` with the input freedoms `inputs`.
    pub fn new(
        model: &KinematicModel,
        geo: &Geometry<f64>,
        q: &[f64],
        inputs: &[FreedomId],
        par: Par,
    ) -> Result<Self, KinematicsError> {
        crate::constraint::check_dense_model(model)?;
        let poses = body_poses(model, geo, q);
        let screws = world_screws(model, geo, &poses, q);
        let passive: Vec<usize> = (0..model.freedom_count())
            .filter(|&f| !inputs.contains(&FreedomId::new(f)))
            .collect();
        let (j_passive, j_inputs) = split_world_jacobian(model, &screws, &passive, inputs);
        let factor = LeastSquares::new(&j_passive, JACOBIAN_TOLERANCE, par)?;
        Ok(Self {
            screws,
            poses,
            passive,
            inputs: inputs.to_vec(),
            j_passive,
            j_inputs,
            factor,
            bias_scale: AtomicU64::new(0f64.to_bits()),
            par,
        })
    }

    /// Solve J_P x_P = rhs − J_I x_I for the passive part; full vector back.
    fn solve(&self, x_inputs: &[f64], rhs: &[f64], kind: Rhs) -> Result<Vec<f64>, KinematicsError> {
        let n = self.passive.len() + self.inputs.len();
        let mut b = rhs.to_vec();
        for (c, xi) in x_inputs.iter().enumerate() {
            for (r, br) in b.iter_mut().enumerate() {
                *br -= self.j_inputs[(r, c)] * xi;
            }
        }
        let xp = self.factor.solve(&b);
        let mut scale: f64 = x_inputs
            .iter()
            .map(|v| v.abs())
            .fold(0.0, f64::max)
            .max(1e-300);
        if kind == Rhs::Acceleration {
            scale = scale.max(f64::from_bits(self.bias_scale.load(Ordering::Relaxed)));
        }
        // A zero right-hand side solves to exactly zero, with residual 0: no test of b needed.
        let rel = relative_residual(&self.j_passive, &xp, &b, scale);
        if rel > CONSISTENCY_TOLERANCE {
            return Err(self.inconsistent(kind, rel));
        }
        let mut x = vec![0.0; n];
        for (k, &f) in self.passive.iter().enumerate() {
            x[f] = xp[k];
        }
        for (k, &f) in self.inputs.iter().enumerate() {
            x[f] = x_inputs[k];
        }
        Ok(x)
    }

    /// Why a right-hand side has no solution. The input rates can only fail when the inputs
    /// are not independent (an input column outside the passive columns' range). The
    /// accelerations can fail that way too; but with independent inputs it is the bias, the
    /// second-order terms of the motion with these rates, that leaves the range: the
    /// configuration is singular to second order.
    fn inconsistent(&self, kind: Rhs, residual: f64) -> KinematicsError {
        let inputs_independent = (0..self.j_inputs.ncols()).all(|c| {
            let col: Vec<f64> = (0..self.j_inputs.nrows())
                .map(|r| self.j_inputs[(r, c)])
                .collect();
            // Relative to the column's own norm; a zero column solves to 0 with residual 0.
            let x = self.factor.solve(&col);
            relative_residual(&self.j_passive, &x, &col, f64::MIN_POSITIVE) <= CONSISTENCY_TOLERANCE
        });
        match kind {
            Rhs::Acceleration if inputs_independent => KinematicsError::SecondOrderSingular {
                rank: self.factor.rank,
                sigma: self.factor.smallest_kept().unwrap_or(0.0),
                residual,
            },
            Rhs::Acceleration => KinematicsError::InconsistentInputs {
                what: "the input accelerations".to_string(),
                residual,
            },
            Rhs::Velocity => KinematicsError::InconsistentInputs {
                what: "the input rates".to_string(),
                residual,
            },
        }
    }

    /// Joint rates from input rates.
    pub fn velocity(&self, input_rates: &[f64]) -> Result<Vec<f64>, KinematicsError> {
        let rows = self.j_passive.nrows();
        let qd = self.solve(input_rates, &vec![0.0; rows], Rhs::Velocity)?;
        let column = |m: &Mat<f64>, c: usize| -> f64 {
            (0..m.nrows())
                .map(|r| m[(r, c)] * m[(r, c)])
                .sum::<f64>()
                .sqrt()
        };
        let size: f64 = (self.passive.iter().enumerate())
            .map(|(c, &f)| column(&self.j_passive, c) * qd[f].abs())
            .chain(
                (self.inputs.iter().enumerate())
                    .map(|(c, &f)| column(&self.j_inputs, c) * qd[f].abs()),
            )
            .sum();
        self.bias_scale
            .store((size * size).to_bits(), Ordering::Relaxed);
        Ok(qd)
    }

    /// Joint accelerations from input accelerations and the bias term (conditioned rows).
    pub fn acceleration(
        &self,
        input_accels: &[f64],
        bias: &[f64],
    ) -> Result<Vec<f64>, KinematicsError> {
        let rhs: Vec<f64> = bias.iter().map(|b| -b).collect();
        self.solve(input_accels, &rhs, Rhs::Acceleration)
    }

    /// How many passive motions the inputs leave free, and how many of those are idle.
    pub fn info(&self, model: &KinematicModel) -> VelocityInfo {
        let null = self.factor.null_space();
        if null.is_empty() {
            return VelocityInfo {
                free_passive: 0,
                idle: 0,
            };
        }
        let full: Vec<Vec<f64>> = null
            .iter()
            .map(|n| {
                let mut qd = vec![0.0; model.freedom_count()];
                for (k, &f) in self.passive.iter().enumerate() {
                    qd[f] = n[k];
                }
                qd
            })
            .collect();
        VelocityInfo {
            free_passive: null.len(),
            idle: idle_count(model, &self.screws, &full, self.par),
        }
    }
}

/// Conditioned world constraint matrix columns for `passive` and `inputs`.
fn split_world_jacobian(
    model: &KinematicModel,
    screws: &[Twist<f64>],
    passive: &[usize],
    inputs: &[FreedomId],
) -> (Mat<f64>, Mat<f64>) {
    let rows = 6 * model.loops.len();
    let mut where_: Vec<(bool, usize)> = vec![(false, usize::MAX); model.freedom_count()];
    for (c, &f) in passive.iter().enumerate() {
        where_[f] = (true, c);
    }
    for (c, &f) in inputs.iter().enumerate() {
        where_[f] = (false, c);
    }
    let mut jp = Mat::<f64>::zeros(rows, passive.len());
    let mut ji = Mat::<f64>::zeros(rows, inputs.len());
    for (l, factors) in model.loops.iter().enumerate() {
        for f in factors {
            let e = condition(
                &screws[f.freedom].scale(f.sign),
                &model.center,
                model.length_scale,
            );
            let (is_passive, c) = where_[f.freedom];
            if c == usize::MAX {
                continue;
            }
            for (i, x) in e.into_iter().enumerate() {
                if is_passive {
                    jp[(6 * l + i, c)] += x;
                } else {
                    ji[(6 * l + i, c)] += x;
                }
            }
        }
    }
    (jp, ji)
}

/// Spatial twist of every body for joint rates `qd`.
pub fn body_twists(model: &KinematicModel, screws: &[Twist<f64>], qd: &[f64]) -> Vec<Twist<f64>> {
    let mut v = vec![Twist::zero(); model.body_names.len()];
    for &b in &model.tree_order[1..] {
        let (joint, parent) = model.parent[b].expect("tree parent");
        let mut t = v[parent];
        for f in model.crossing(joint, parent) {
            t += screws[f.freedom].scale(f.sign * qd[f.freedom]);
        }
        v[b] = t;
    }
    v
}

/// Idle freedoms: Σ over bodies of the dimension of the free passive motions that move that
/// body and no other (the spin of an RSSR coupler about its own line).
fn idle_count(model: &KinematicModel, screws: &[Twist<f64>], null: &[Vec<f64>], par: Par) -> usize {
    let per_vector: Vec<Vec<Twist<f64>>> =
        null.iter().map(|n| body_twists(model, screws, n)).collect();
    let k = null.len();
    let bodies = model.body_names.len();
    let moving = |b: usize| per_vector.iter().any(|v| v[b].to_vector().norm() > 1e-9);
    let mut idle = 0;
    for b in (0..bodies).filter(|&b| moving(b)) {
        // Rows: the twists of every other body as linear functions of the null coordinates.
        let others: Vec<usize> = (0..bodies).filter(|&c| c != b && moving(c)).collect();
        let mut m = Mat::<f64>::zeros(6 * others.len(), k);
        for (r, &c) in others.iter().enumerate() {
            for (i, v) in per_vector.iter().enumerate() {
                let e = condition(&v[c], &model.center, model.length_scale);
                for (d, x) in e.into_iter().enumerate() {
                    m[(6 * r + d, i)] = x;
                }
            }
        }
        let rank = LeastSquares::new(&m, JACOBIAN_TOLERANCE, par)
            .map(|l| l.rank)
            .unwrap_or(k);
        idle += k - rank;
    }
    idle
}

/// The Lie-bracket bias Σ_{i<j} [q̇_i S_i, q̇_j S_j] of every loop, conditioned.
pub fn lie_bias(model: &KinematicModel, screws: &[Twist<f64>], qd: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(6 * model.loops.len());
    for factors in &model.loops {
        let mut running = Twist::zero();
        let mut bias = Twist::zero();
        for f in factors {
            let s = screws[f.freedom].scale(f.sign * qd[f.freedom]);
            bias += running.bracket(&s);
            running += s;
        }
        out.extend(condition(&bias, &model.center, model.length_scale));
    }
    out
}

/// The same bias by num-dual: d²/dt² log P(q + t q̇) at t = 0, loop-local frame, conditioned.
pub fn dual_bias(model: &KinematicModel, geo: &Geometry<f64>, q: &[f64], qd: &[f64]) -> Vec<f64> {
    let geo2 = Geometry::<Dual2_64> {
        screws: geo.screws.iter().map(|s| s.map(Dual2_64::from)).collect(),
        points: geo.points.iter().map(|p| p.map(Dual2_64::from)).collect(),
    };
    let q2: Vec<Dual2_64> = q
        .iter()
        .zip(qd)
        .map(|(&x, &v)| Dual2_64::new(x, v, 0.0))
        .collect();
    loop_residuals(model, &geo2, &q2)
        .iter()
        .flat_map(|r| condition(&r.map(|x| x.v2), &model.center, model.length_scale))
        .collect()
}

/// Motion of one named point, ground frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointMotion {
    /// m.
    pub position: Vector3<f64>,
    /// m/s.
    pub velocity: Vector3<f64>,
    /// m/s².
    pub acceleration: Vector3<f64>,
}

/// Motion of one body: its displacement from the reference pose and its spatial twist and
/// spatial acceleration (angular parts are the angular velocity and acceleration).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyMotion {
    /// Displacement from the reference pose.
    pub pose: Transform<f64>,
    /// Spatial twist (rad/s, m/s).
    pub twist: Twist<f64>,
    /// Spatial acceleration (rad/s², m/s²).
    pub acceleration: Twist<f64>,
}

/// Everything about one instant of a motion.
#[derive(Debug, Clone)]
pub struct MotionState {
    /// Every freedom's value (rad or m).
    pub q: Vec<f64>,
    /// Rates.
    pub qd: Vec<f64>,
    /// Accelerations.
    pub qdd: Vec<f64>,
    /// Every body, in file order.
    pub bodies: Vec<BodyMotion>,
    /// Every named point, in file order.
    pub points: Vec<PointMotion>,
    /// What the velocity solve found out about the inputs.
    pub info: VelocityInfo,
}

/// Body and point motion from joint positions, rates and accelerations (twist method).
pub fn motion_of(
    model: &KinematicModel,
    geo: &Geometry<f64>,
    problem: &VelocityProblem,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    info: VelocityInfo,
) -> MotionState {
    motion_from(
        model,
        geo,
        &problem.poses,
        &problem.screws,
        q,
        qd,
        qdd,
        info,
    )
}

/// Body and point motion from the bodies' poses, the freedoms' world screws and the joint
/// motion (twist method).
#[allow(clippy::too_many_arguments)]
pub fn motion_from(
    model: &KinematicModel,
    geo: &Geometry<f64>,
    poses: &[Transform<f64>],
    screws: &[Twist<f64>],
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    info: VelocityInfo,
) -> MotionState {
    let n = model.body_names.len();
    let mut twist = vec![Twist::zero(); n];
    let mut accel = vec![Twist::zero(); n];
    for &b in &model.tree_order[1..] {
        let (joint, parent) = model.parent[b].expect("tree parent");
        let mut v = twist[parent];
        let mut a = accel[parent];
        for f in model.crossing(joint, parent) {
            cross_freedom(&mut v, &mut a, &screws[f.freedom], &f, qd, qdd);
        }
        twist[b] = v;
        accel[b] = a;
    }
    let bodies: Vec<BodyMotion> = (0..n)
        .map(|b| BodyMotion {
            pose: poses[b],
            twist: twist[b],
            acceleration: accel[b],
        })
        .collect();
    let points = model
        .point_body
        .iter()
        .zip(&geo.points)
        .map(|(&b, p_ref)| point_motion(&poses[b], &twist[b], &accel[b], p_ref))
        .collect();
    MotionState {
        q: q.to_vec(),
        qd: qd.to_vec(),
        qdd: qdd.to_vec(),
        bodies,
        points,
        info,
    }
}

/// A body's twist `v` and spatial acceleration `a` carried across one freedom `f` of a tree
/// crossing, with `screw` that freedom's world screw (before the crossing's sign) and the joint
/// rates `qd` and accelerations `qdd`: V += S q̇, A += S q̈ + [V_before, S q̇] (the time
/// derivative of S q̇). Shared by [`motion_from`] and the time step's workspace.
pub(crate) fn cross_freedom(
    v: &mut Twist<f64>,
    a: &mut Twist<f64>,
    screw: &Twist<f64>,
    f: &crate::model::Factor,
    qd: &[f64],
    qdd: &[f64],
) {
    let s = screw.scale(f.sign);
    let sv = s.scale(qd[f.freedom]);
    *a = *a + s.scale(qdd[f.freedom]) + v.bracket(&sv);
    *v += sv;
}

/// The motion of a point fixed at `p_ref` (reference coordinates) on a body with displacement
/// `pose`, spatial twist `twist` and spatial acceleration `accel`: p = g p_ref, ṗ = v + ω × p,
/// p̈ = a + α × p + ω × ṗ. Shared by [`motion_from`] and the time step's workspace.
pub(crate) fn point_motion(
    pose: &Transform<f64>,
    twist: &Twist<f64>,
    accel: &Twist<f64>,
    p_ref: &Vector3<f64>,
) -> PointMotion {
    let p = pose.transform_point(p_ref);
    let velocity = twist.v + twist.w.cross(&p);
    let acceleration = accel.v + accel.w.cross(&p) + twist.w.cross(&velocity);
    PointMotion {
        position: p,
        velocity,
        acceleration,
    }
}

/// Point motion by num-dual, independently of twists: positions E_b(q(t)) p along
/// q(t) = q + t q̇ + t²/2 q̈, differentiated twice with `Dual2_64`.
pub fn dual_point_motion(
    model: &KinematicModel,
    geo: &Geometry<f64>,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Vec<PointMotion> {
    let geo2 = Geometry::<Dual2_64> {
        screws: geo.screws.iter().map(|s| s.map(Dual2_64::from)).collect(),
        points: geo.points.iter().map(|p| p.map(Dual2_64::from)).collect(),
    };
    let q2: Vec<Dual2_64> = (0..q.len())
        .map(|i| Dual2_64::new(q[i], qd[i], qdd[i]))
        .collect();
    let poses = body_poses(model, &geo2, &q2);
    model
        .point_body
        .iter()
        .zip(&geo2.points)
        .map(|(&b, p)| {
            let x = poses[b].transform_point(p);
            PointMotion {
                position: x.map(|c| c.re),
                velocity: x.map(|c| c.v1),
                acceleration: x.map(|c| c.v2),
            }
        })
        .collect()
}

/// The loop residual's Jacobian with respect to the freedoms in `columns`, by num-dual:
/// column c is d/dt log P(q + t e_f) at t = 0 for f = `columns[c]`, conditioned. Forward
/// differentiation of the closure itself, so neither the world screws of method (a) nor the
/// dexp⁻¹ formula of `crate::closure::residual_and_jacobian` enter.
pub fn dual_jacobian<C: Copy + Into<usize>>(
    model: &KinematicModel,
    geo: &Geometry<f64>,
    q: &[f64],
    columns: &[C],
) -> Mat<f64> {
    let geo1 = Geometry::<Dual64> {
        screws: geo.screws.iter().map(|s| s.map(Dual64::from)).collect(),
        points: geo.points.iter().map(|p| p.map(Dual64::from)).collect(),
    };
    let mut jac = Mat::<f64>::zeros(6 * model.loops.len(), columns.len());
    for (c, f) in columns.iter().map(|&f| f.into()).enumerate() {
        let seeded: Vec<Dual64> = (q.iter().enumerate())
            .map(|(i, &x)| Dual64::new(x, if i == f { 1.0 } else { 0.0 }))
            .collect();
        for (l, r) in loop_residuals(model, &geo1, &seeded).iter().enumerate() {
            let e = condition(&r.map(|x| x.eps), &model.center, model.length_scale);
            for (i, x) in e.into_iter().enumerate() {
                jac[(6 * l + i, c)] = x;
            }
        }
    }
    jac
}

/// Joint rates and accelerations by the num-dual method (b).
#[derive(Debug, Clone, PartialEq)]
pub struct DualMotion {
    /// Joint rates.
    pub qd: Vec<f64>,
    /// Joint accelerations.
    pub qdd: Vec<f64>,
}

/// Joint rates and accelerations by the num-dual method (b), from the input rates and
/// accelerations alone: along a motion the loop residual stays zero, so its first derivative
/// J q̇ = 0 (J by [`dual_jacobian`]) gives the passive rates, and its second,
/// J q̈ + d²/dt² log P(q + t q̇) = 0 (the bias by [`dual_bias`] at those rates), the passive
/// accelerations. Nothing is taken from the Lie-bracket method (a): a wrong q̇ there shows up
/// as a disagreement here instead of being differentiated consistently.
pub fn dual_motion(
    model: &KinematicModel,
    geo: &Geometry<f64>,
    q: &[f64],
    inputs: &[FreedomId],
    input_rates: &[f64],
    input_accels: &[f64],
    par: Par,
) -> Result<DualMotion, KinematicsError> {
    crate::constraint::check_dense_model(model)?;
    let passive: Vec<usize> = (0..model.freedom_count())
        .filter(|&f| !inputs.contains(&FreedomId::new(f)))
        .collect();
    let jp = dual_jacobian(model, geo, q, &passive);
    let ji = dual_jacobian(model, geo, q, inputs);
    let factor = LeastSquares::new(&jp, JACOBIAN_TOLERANCE, par)?;
    // b = extra − J_I x_I; the passive part solves J_P x_P = b (minimum norm, as method (a)).
    let solve = |x_inputs: &[f64], extra: &[f64], floor: f64| {
        let mut b = extra.to_vec();
        for (c, xi) in x_inputs.iter().enumerate() {
            for (r, br) in b.iter_mut().enumerate() {
                *br -= ji[(r, c)] * xi;
            }
        }
        let xp = factor.solve(&b);
        // A zero right-hand side solves to exactly zero, with residual 0: no test of b needed.
        let rel = relative_residual(&jp, &xp, &b, floor.max(1e-300));
        let inconsistent = rel > CONSISTENCY_TOLERANCE;
        let mut x = vec![0.0; model.freedom_count()];
        for (k, &f) in passive.iter().enumerate() {
            x[f] = xp[k];
        }
        for (k, &f) in inputs.iter().enumerate() {
            x[f] = x_inputs[k];
        }
        (x, rel, inconsistent)
    };
    let largest = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let rows = jp.nrows();
    let (qd, residual, inconsistent) = solve(input_rates, &vec![0.0; rows], largest(input_rates));
    if inconsistent {
        return Err(KinematicsError::InconsistentInputs {
            what: "the input rates".to_string(),
            residual,
        });
    }
    let minus_bias: Vec<f64> = dual_bias(model, geo, q, &qd).iter().map(|b| -b).collect();
    // The bias is second order in the rates and may cancel to its roundoff (a linkage at a
    // symmetric pose): its terms' size (Σ_f |J_f| |q̇_f|)² is the floor of the test.
    let column = |m: &Mat<f64>, c: usize| (0..m.nrows()).map(|r| m[(r, c)].powi(2)).sum::<f64>();
    let size: f64 = (passive.iter().enumerate())
        .map(|(c, &f)| column(&jp, c).sqrt() * qd[f].abs())
        .chain((inputs.iter().enumerate()).map(|(c, &f)| column(&ji, c).sqrt() * qd[f].abs()))
        .sum();
    let floor = largest(input_accels).max(size * size);
    let (qdd, residual, inconsistent) = solve(input_accels, &minus_bias, floor);
    if inconsistent {
        // Without the bias the input accelerations alone are consistent exactly when the
        // inputs are independent; then it is the second-order terms that leave the range.
        let (_, _, inputs_inconsistent) = solve(input_accels, &vec![0.0; rows], floor);
        return Err(if inputs_inconsistent {
            KinematicsError::InconsistentInputs {
                what: "the input accelerations".to_string(),
                residual,
            }
        } else {
            KinematicsError::SecondOrderSingular {
                rank: factor.rank,
                sigma: factor.smallest_kept().unwrap_or(0.0),
                residual,
            }
        });
    }
    Ok(DualMotion { qd, qdd })
}
