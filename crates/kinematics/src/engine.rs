//! Position, velocity and acceleration on the sparse loop system (`crate::sparse`).
//!
//! The same equations as `crate::position` and [`crate::motion`] — Newton on log Π exp with
//! the exact Jacobian, velocity from the screw columns, acceleration with the Lie-bracket bias
//! Σ_{i<j}[q̇_i S_i, q̇_j S_j] — but every column and bias is formed loop by loop in the loop's
//! own frame (the products P_<i that Newton needs anyway) and every solve is sparse. Rows of a
//! loop in its own frame are the world rows premultiplied by the adjoint of the loop's base
//! pose, an automorphism of se(3) that the bracket respects, so the solutions are the world
//! ones exactly. One factorisation at the converged configuration serves velocity and
//! acceleration.

use crate::closure::condition;
use crate::error::Failure;
use crate::model::{Geometry, KinematicModel, factor_transform};
use crate::position::SolverOptions;
use crate::sparse::{SparseFactor, SparseFailure, SparseStructure};
use screwkit_screw::{Transform, Twist, dexp_inv};

/// A consistent right-hand side leaves a relative residual at roundoff; anything above this is
/// an inconsistent system (as in [`crate::motion`]).
pub const CONSISTENCY_TOLERANCE: f64 = 1e-7;

/// The loops evaluated at a configuration.
#[derive(Debug, Clone)]
pub struct LoopState {
    /// Conditioned residual log P of every loop.
    pub residual: Vec<[f64; 6]>,
    /// Conditioned Jacobian column of every flat term: dexp⁻¹(log P)·Ad(P_<i)(±ξ_i).
    pub columns: Vec<[f64; 6]>,
    /// Every flat term's current screw in its loop's frame, Ad(P_<i)(±ξ_i), unconditioned.
    pub local: Vec<Twist<f64>>,
    /// Largest conditioned residual component.
    pub norm: f64,
    /// Largest raw residual component (radians and metres), what a configuration reports:
    /// [`crate::closure::residual_norm`] at the same `q`, from the same products.
    pub raw_norm: f64,
}

/// Evaluate every loop's product of exponentials, residual and columns at `q`.
pub fn evaluate(model: &KinematicModel, geo: &Geometry<f64>, q: &[f64]) -> LoopState {
    let terms: usize = model.loops.iter().map(Vec::len).sum();
    let mut residual = Vec::with_capacity(model.loops.len());
    let mut columns = Vec::with_capacity(terms);
    let mut local = Vec::with_capacity(terms);
    let mut norm = 0.0f64;
    let mut raw_norm = 0.0f64;
    for factors in &model.loops {
        let start = local.len();
        let mut p = Transform::identity();
        for &f in factors {
            local.push(p.act_twist(&geo.screws[f.freedom].scale(f.sign)));
            p = p.compose(&factor_transform(geo, q, f));
        }
        let r = p.log();
        raw_norm =
            r.w.iter()
                .chain(r.v.iter())
                .fold(raw_norm, |a, x| a.max(x.abs()));
        let dinv = dexp_inv(&r);
        for t in &local[start..] {
            let mapped = Twist::from_vector(&(dinv * t.to_vector()));
            columns.push(condition(&mapped, &model.center, model.length_scale));
        }
        let rc = condition(&r, &model.center, model.length_scale);
        norm = rc.iter().fold(norm, |a, x| a.max(x.abs()));
        residual.push(rc);
    }
    LoopState {
        residual,
        columns,
        local,
        norm,
        raw_norm,
    }
}

/// Why a sparse solve stopped: a numerical failure of the solve itself (the dense solver can
/// say more), or a failure of the position problem.
#[derive(Debug, Clone, PartialEq)]
pub enum SparseStop {
    /// The sparse solve itself failed.
    Sparse(SparseFailure),
    /// The position problem failed (no convergence, a singular configuration).
    Position(Failure),
}

/// A converged configuration with a factorisation near it.
pub struct Converged<'s> {
    /// The joint values.
    pub q: Vec<f64>,
    /// Newton iterations to converge.
    pub iterations: usize,
    /// The loops evaluated at `q`.
    pub state: LoopState,
    /// The factorisation of the last Newton iterate: at `q` itself when `chord` is false, one
    /// polishing step before it when true (then rate solves take one chord correction against
    /// `state`, see [`refine`]).
    pub factor: SparseFactor<'s>,
    /// Whether `factor` is one step before `q` (see there).
    pub chord: bool,
}

/// Newton with the structure's unknowns (the passive freedoms) free and the rest held.
pub fn newton<'s>(
    structure: &'s SparseStructure,
    model: &KinematicModel,
    geo: &Geometry<f64>,
    mut q: Vec<f64>,
    opts: &SolverOptions,
) -> Result<Converged<'s>, (Vec<f64>, SparseStop)> {
    let zeros = vec![0.0; q.len()];
    let mut last = f64::INFINITY;
    for it in 0..=opts.max_iterations {
        let state = evaluate(model, geo, &q);
        let norm = state.norm;
        if !norm.is_finite() {
            return Err((
                q,
                SparseStop::Position(Failure::NoAssembly { residual: norm }),
            ));
        }
        let factor = match structure.factor(&state.columns) {
            Ok(f) => f,
            Err(e) => return Err((q, SparseStop::Sparse(e))),
        };
        let minus_r: Vec<[f64; 6]> = state.residual.iter().map(|r| r.map(|x| -x)).collect();
        let step = |q: &mut Vec<f64>| {
            let rhs = factor.rhs(Some(&minus_r), &zeros);
            let (x, _) = factor.solve(&rhs, 1e-300);
            for (u, &f) in structure.unknown_freedoms.iter().enumerate() {
                q[f] += x[u];
            }
        };
        if norm <= opts.tolerance {
            // Within tolerance one more step with the factorisation in hand takes the residual
            // to roundoff. The rate solves then need the loops at the polished configuration:
            // they are evaluated again (products only, no factorisation), and the factorisation
            // of this iterate serves as a chord (see `refine`).
            if norm > 1e-15 {
                step(&mut q);
                let state = evaluate(model, geo, &q);
                return Ok(Converged {
                    q,
                    iterations: it,
                    state,
                    factor,
                    chord: true,
                });
            }
            return Ok(Converged {
                q,
                iterations: it,
                state,
                factor,
                chord: false,
            });
        }
        if it == opts.max_iterations {
            return Err((
                q,
                SparseStop::Position(Failure::IterationLimit {
                    residual: norm,
                    iterations: it,
                }),
            ));
        }
        if it >= 4 && norm > 0.5 * last {
            return Err((
                q,
                SparseStop::Position(Failure::NoAssembly { residual: norm }),
            ));
        }
        last = norm;
        step(&mut q);
    }
    unreachable!("the loop returns at max_iterations")
}

/// Solve for the unknown freedoms given the known ones (`known`, full length, zero where
/// unknown) and a loop-level right-hand side; the full vector back.
fn rate_solve(
    structure: &SparseStructure,
    factor: &SparseFactor<'_>,
    per_loop: Option<&[[f64; 6]]>,
    known: &[f64],
    floor: f64,
) -> Result<Vec<f64>, SparseFailure> {
    let rhs = factor.rhs(per_loop, known);
    let floor = known
        .iter()
        .map(|v| v.abs())
        .fold(floor, f64::max)
        .max(1e-300);
    let (x, rel) = factor.solve_with(&rhs, floor, true);
    if rel > CONSISTENCY_TOLERANCE && rhs.iter().flatten().any(|v| *v != 0.0) {
        return Err(if factor.qr_refused() {
            SparseFailure::IllConditioned {
                residual: rel,
                qr_memory: structure.qr_memory(),
            }
        } else {
            SparseFailure::Inconsistent { residual: rel }
        });
    }
    let mut out = known.to_vec();
    for (u, &f) in structure.unknown_freedoms.iter().enumerate() {
        out[f] = x[u];
    }
    Ok(out)
}

/// Chord corrections of a rate solution `x` (full length; known freedoms as given) whose
/// factorisation `factor` was taken at a nearby configuration: the residual of the rate
/// equations with the columns at the configuration itself (`state`), solved with the same
/// factorisation, is subtracted, until a correction is at roundoff of `x` or stops shrinking
/// (at most [`MAX_CHORD_REFINEMENTS`]). Each correction multiplies the error by about the
/// distance between the two configurations times the conditioning: the polishing step of
/// Newton (O(closure tolerance) away) needs one, a time step's predictor (O(h³) away) two or
/// three, and from x = 0 on the passive freedoms the first correction is the solve itself.
/// Without them the rates inherit that difference times the conditioning (measured 2e-11 of
/// the scale in the TSDAM ring's knees 0.5 s before the lock); with them they are at roundoff.
///
/// Returns the 2-norms of the rate equations' residual on the exact rows after the
/// corrections and of their right-hand side (the loop-level vectors minus the known
/// freedoms' columns times their values): the consistency of the answer.
pub fn refine(
    structure: &SparseStructure,
    factor: &SparseFactor<'_>,
    model: &KinematicModel,
    state: &LoopState,
    per_loop: Option<&[[f64; 6]]>,
    x: &mut [f64],
) -> (f64, f64) {
    let zeros = vec![0.0; x.len()];
    // Loop level: Σ_t c_t x_f = v_loop (the blocks' auxiliary unknowns telescope out of the
    // sum over a loop), so the residual needs no auxiliary values; placed on each loop's last
    // block it is the right-hand side of the correction.
    let residual = |x: &[f64], known_only: bool| -> Vec<[f64; 6]> {
        let mut r = Vec::with_capacity(model.loops.len());
        let mut t = 0;
        for (l, factors) in model.loops.iter().enumerate() {
            let mut out = per_loop.map_or([0.0; 6], |v| v[l]);
            for f in factors {
                if !(known_only && structure.unknown_of(f.freedom).is_some()) {
                    for (o, c) in out.iter_mut().zip(&state.columns[t]) {
                        *o -= c * x[f.freedom];
                    }
                }
                t += 1;
            }
            r.push(out);
        }
        r
    };
    let norm = |r: &[[f64; 6]]| r.iter().flatten().map(|v| v * v).sum::<f64>().sqrt();
    let rhs_norm = norm(&residual(x, true));
    let mut previous = f64::INFINITY;
    let mut r = residual(x, false);
    let mut r_norm = norm(&r);
    let mut trial = x.to_vec();
    for _ in 0..MAX_CHORD_REFINEMENTS {
        // A correction needs only a few digits of its own to contract the error, which the
        // normal equations give (a sparse QR per correction would cost more than the whole
        // step); one that does not lower the residual on the exact rows (roundoff reached, or
        // equations too ill-conditioned for the normal equations) is not taken.
        let (dx, _) = factor.solve_with(&factor.rhs(Some(&r), &zeros), 1e-300, false);
        trial.copy_from_slice(x);
        let mut size = 0.0f64;
        let mut scale = 0.0f64;
        for (u, &f) in structure.unknown_freedoms.iter().enumerate() {
            trial[f] += dx[u];
            size = size.max(dx[u].abs());
            scale = scale.max(trial[f].abs());
        }
        let r_trial = residual(&trial, false);
        let trial_norm = norm(&r_trial);
        // (NaN compares false: not taken either.)
        if trial_norm.partial_cmp(&r_norm) != Some(std::cmp::Ordering::Less) {
            break;
        }
        x.copy_from_slice(&trial);
        (r, r_norm) = (r_trial, trial_norm);
        if size <= 1e-15 * scale || size >= 0.5 * previous {
            break;
        }
        previous = size;
    }
    (r_norm, rhs_norm)
}

/// Chord corrections of a rate solution, at most (see [`refine`]).
pub const MAX_CHORD_REFINEMENTS: usize = 4;

/// Joint rates from the known freedoms' rates (`known`, full length).
pub fn velocity(
    structure: &SparseStructure,
    factor: &SparseFactor<'_>,
    known: &[f64],
) -> Result<Vec<f64>, SparseFailure> {
    rate_solve(structure, factor, None, known, 0.0)
}

/// The Lie-bracket bias Σ_{i<j} [q̇_i S_i, q̇_j S_j] of every loop in its own frame, conditioned.
pub fn local_bias(model: &KinematicModel, local: &[Twist<f64>], qd: &[f64]) -> Vec<[f64; 6]> {
    let mut out = Vec::with_capacity(model.loops.len());
    let mut t = 0;
    for factors in &model.loops {
        let mut running = Twist::zero();
        let mut bias = Twist::zero();
        for f in factors {
            let s = local[t].scale(qd[f.freedom]);
            bias += running.bracket(&s);
            running += s;
            t += 1;
        }
        out.push(condition(&bias, &model.center, model.length_scale));
    }
    out
}

/// Joint accelerations from the rates `qd` and the known freedoms' accelerations.
pub fn acceleration(
    structure: &SparseStructure,
    factor: &SparseFactor<'_>,
    model: &KinematicModel,
    state: &LoopState,
    qd: &[f64],
    known: &[f64],
) -> Result<Vec<f64>, SparseFailure> {
    let minus_bias: Vec<[f64; 6]> = local_bias(model, &state.local, qd)
        .iter()
        .map(|b| b.map(|x| -x))
        .collect();
    rate_solve(
        structure,
        factor,
        Some(&minus_bias),
        known,
        bracket_scale(model, state, qd),
    )
}

/// The size of the Lie-bracket bias, (Σ|c_i||q̇_i|)² of the largest loop: the floor of an
/// acceleration's consistency test. The bias may cancel to its roundoff (a linkage at a
/// symmetric pose); measured against itself that roundoff would look inconsistent.
pub fn bracket_scale(model: &KinematicModel, state: &LoopState, qd: &[f64]) -> f64 {
    let mut t = 0;
    let mut scale = 0.0f64;
    for factors in &model.loops {
        let mut s = 0.0;
        for f in factors {
            s += state.columns[t].iter().map(|x| x * x).sum::<f64>().sqrt() * qd[f.freedom].abs();
            t += 1;
        }
        scale = scale.max(s * s);
    }
    scale
}
