//! Position kinematics: Newton's method on the loop-closure residual, continued from the
//! reference configuration along the input path.
//!
//! Overconstrained mechanisms have more closure equations than unknowns and a rank-deficient
//! Jacobian at every point, so each Newton step is a truncated-SVD minimum-norm least-squares
//! step. The path is followed by a predictor (the velocity solution) and a corrector (Newton);
//! a step is refused — and halved — when the corrector wanders far from the prediction or the
//! tangent turns back, which is how a jump to another assembly branch shows itself; the dense
//! solver also refuses a step across which the passive Jacobian changes orientation (the sign of
//! det(U_rᵀ J V_r) against the start's singular vectors): a long step past a near-change point
//! can land on the crossed assembly close to its prediction, with a tangent that agrees, and
//! only the mirrored Jacobian there shows it. A step that cannot be made small enough to pass is
//! a failure with a named cause.
//!
//! A dense solve also reports how well the passive freedoms are determined where it ended
//! ([`Conditioning`]), and refuses a configuration whose passive Jacobian is so close to losing
//! rank ([`CONDITIONING_CUTOFF`]) that its rates would be roundoff: near a dead centre the
//! position is known to about σ_max/σ_min times the closure tolerance, and the rates depend on
//! it with the same factor again.

use crate::closure::{residual_and_jacobian, residual_norm};
use crate::error::{Failure, KinematicsError};
use crate::lsq::LeastSquares;
use crate::model::{Geometry, KinematicModel};
use crate::motion::{JACOBIAN_TOLERANCE, VelocityProblem};
use faer::Par;
use screwkit_graph::FreedomId;

/// Settings of the position solver.
#[derive(Debug, Clone, Copy)]
pub struct SolverOptions {
    /// Converged when every conditioned residual component is below this (radians; metres over
    /// the length scale).
    pub tolerance: f64,
    /// Newton iterations per corrector before giving up.
    pub max_iterations: usize,
    /// Largest input increment per continuation step (radians, or length-scale units).
    pub max_step: f64,
    /// Give up when the step must shrink below this.
    pub min_step: f64,
    /// The threads of every factorisation (faer's [`Par`]). [`Par::Seq`] by default: the solves
    /// here are small enough that threads within one do not pay, parallelism belongs across
    /// configurations (`screwkit sweep`), and faer's parallel SVD changes the last digits with
    /// the number of cores: one thread makes a run's numbers the same on every machine.
    pub par: Par,
}

impl Default for SolverOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-12,
            max_iterations: 25,
            max_step: 0.05,
            min_step: 1e-7,
            par: Par::Seq,
        }
    }
}

/// Below this σ_min/σ_max of the passive Jacobian (the value `describe` already names
/// singular) a converged dense solve is refused as a singular configuration: rates there carry
/// relative errors of order (σ_max/σ_min)² · 1e-16, 1e-4 and worse.
pub const CONDITIONING_CUTOFF: f64 = 1e-6;

/// How well the passive freedoms are determined at a configuration: the singular values of the
/// loop-closure Jacobian with respect to them (rows conditioned as the solver's). Singular values
/// at or below [`JACOBIAN_TOLERANCE`] of the largest count as lost rank (an idle spin, a
/// configuration singular by construction) and are not the minimum: `rank` says how many are
/// kept.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Conditioning {
    /// Smallest kept singular value (0 when none is kept).
    pub sigma_min: f64,
    /// Largest singular value.
    pub sigma_max: f64,
    /// σ_min/σ_max: 1 for a perfectly conditioned solve, towards 0 at a dead centre; 1 when
    /// there are no passive freedoms.
    pub ratio: f64,
    /// Kept singular values (the rank of the passive Jacobian).
    pub rank: usize,
}

/// The [`Conditioning`] of the passive freedoms (every freedom but `inputs`) at `q`.
pub fn passive_conditioning(
    model: &KinematicModel,
    geo: &Geometry<f64>,
    q: &[f64],
    inputs: &[FreedomId],
    par: Par,
) -> Result<Conditioning, KinematicsError> {
    let passive: Vec<usize> = (0..model.freedom_count())
        .filter(|&f| !inputs.contains(&FreedomId::new(f)))
        .collect();
    let (_, jac) = residual_and_jacobian(model, geo, q, &passive);
    let ls = LeastSquares::new(&jac, JACOBIAN_TOLERANCE, par)?;
    let s = ls.singular_values();
    let sigma_max = s.first().copied().unwrap_or(0.0);
    let sigma_min = ls.rank.checked_sub(1).map_or(0.0, |i| s[i]);
    Ok(Conditioning {
        sigma_min,
        sigma_max,
        ratio: if sigma_max > 0.0 {
            sigma_min / sigma_max
        } else {
            1.0
        },
        rank: ls.rank,
    })
}

/// A converged configuration.
#[derive(Debug, Clone)]
pub struct Configuration {
    /// Every freedom's value (rad or m).
    pub q: Vec<f64>,
    /// Largest raw residual component (radians and metres).
    pub residual: f64,
    /// Newton iterations of the last corrector.
    pub iterations: usize,
    /// Continuation steps taken.
    pub steps: usize,
    /// Whether the sparse solver found it (else the dense one).
    pub sparse: bool,
    /// Of the passive freedoms here; computed by the dense solver only (an SVD per solve would
    /// cost the sparse one its linear scaling: see [`crate::Kinematics::passive_conditioning`]).
    pub conditioning: Option<Conditioning>,
}

/// Newton corrector with the inputs held. Returns the configuration and iterations, or why not.
pub fn newton(
    model: &KinematicModel,
    geo: &Geometry<f64>,
    mut q: Vec<f64>,
    passive: &[usize],
    opts: &SolverOptions,
) -> Result<(Vec<f64>, usize), (Vec<f64>, Failure)> {
    let mut last = f64::INFINITY;
    let mut polished = false;
    for it in 0..=opts.max_iterations {
        let (r, jac) = residual_and_jacobian(model, geo, &q, passive);
        let norm = r.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        if !norm.is_finite() {
            return Err((q, Failure::NoAssembly { residual: norm }));
        }
        // Within tolerance, one more (quadratically converging) step is nearly free and takes
        // the residual to roundoff, which is what finite differences and long runs need.
        let last_iteration = it == opts.max_iterations;
        if norm <= opts.tolerance && (polished || norm <= 1e-15 || last_iteration) {
            return Ok((q, it));
        }
        if norm <= opts.tolerance {
            polished = true;
        }
        if last_iteration {
            return Err((
                q,
                Failure::IterationLimit {
                    residual: norm,
                    iterations: it,
                },
            ));
        }
        // Newton converges quadratically here; a residual that stops shrinking means the
        // inputs ask for a configuration that does not exist (or sits on a singularity).
        if it >= 4 && norm > 0.5 * last {
            return Err((q, Failure::NoAssembly { residual: norm }));
        }
        last = norm;
        let ls = match LeastSquares::new(&jac, JACOBIAN_TOLERANCE, opts.par) {
            Ok(ls) => ls,
            Err(_) => return Err((q, Failure::NoAssembly { residual: norm })),
        };
        let minus_r: Vec<f64> = r.iter().map(|x| -x).collect();
        let delta = ls.solve(&minus_r);
        for (k, &f) in passive.iter().enumerate() {
            q[f] += delta[k];
        }
    }
    unreachable!("the loop returns at max_iterations")
}

/// What path following needs from a solver: a corrector that closes the loops with the inputs
/// held, and the tangent (joint rates for the input increments) at a corrected configuration.
pub(crate) trait Corrector {
    /// Why the corrector stopped.
    type Fail;
    /// Why a tangent could not be had.
    type TangentError;
    /// The corrected configuration and Newton iterations, or where and why it stopped.
    #[allow(clippy::type_complexity)]
    fn correct(&mut self, q: Vec<f64>) -> Result<(Vec<f64>, usize), (Vec<f64>, Self::Fail)>;
    fn tangent(&mut self, q: &[f64]) -> Result<Vec<f64>, Self::TangentError>;
    /// Whether the passive Jacobian at `to` has the orientation it has at `from` (see the module
    /// documentation); a corrector that cannot tell says yes.
    fn keeps_orientation(&mut self, _from: &[f64], _to: &[f64]) -> bool {
        true
    }
}

/// How path following stopped.
pub(crate) enum Stopped<F, T> {
    /// The start did not close (at the configuration reached).
    Start(Vec<f64>, F),
    /// No tangent at the start.
    Tangent(T),
    /// No step could be made small enough to pass, from the last good configuration; the
    /// corrector's failure at the smallest step, or `None` when it converged onto another
    /// branch.
    Step(Vec<f64>, Option<F>),
}

/// A converged end of a path: configuration, Newton iterations of the last corrector, steps.
pub(crate) type PathEnd = (Vec<f64>, usize, usize);

/// Predictor–corrector path following from `start` to the input `targets` (see the module
/// documentation), with any corrector.
pub(crate) fn follow<C: Corrector>(
    c: &mut C,
    start: &[f64],
    inputs: &[FreedomId],
    targets: &[f64],
    opts: &SolverOptions,
) -> Result<PathEnd, Stopped<C::Fail, C::TangentError>> {
    let from: Vec<f64> = inputs.iter().map(|&f| start[f]).collect();
    let delta: Vec<f64> = targets.iter().zip(&from).map(|(t, s)| t - s).collect();
    let span = delta.iter().fold(0.0f64, |a, d| a.max(d.abs()));

    // Close the start exactly first (the reference closes by construction; a resumed start may
    // carry roundoff).
    let (mut q, mut iterations) = c
        .correct(start.to_vec())
        .map_err(|(q, f)| Stopped::Start(q, f))?;
    if span == 0.0 {
        return Ok((q, iterations, 0));
    }
    let mut tangent = c.tangent(&q).map_err(Stopped::Tangent)?;
    let mut s = 0.0f64;
    let mut h = (opts.max_step / span).min(1.0);
    let h_min = opts.min_step / span;
    let mut steps = 0;
    let mut previous: Option<(Vec<f64>, Vec<f64>, f64)> = None;
    while s < 1.0 {
        let s_new = (s + h).min(1.0);
        let ds = s_new - s;
        let mut pred = q.clone();
        for (f, t) in pred.iter_mut().zip(&tangent) {
            *f += ds * t;
        }
        for (k, &f) in inputs.iter().enumerate() {
            // The last step lands on the targets exactly, not on from + 1·Δ.
            pred[f] = if s_new >= 1.0 {
                targets[k]
            } else {
                from[k] + s_new * delta[k]
            };
        }
        let accepted = match c.correct(pred.clone()) {
            Ok((q_new, its)) => {
                let moved: f64 = dist(&pred, &q);
                let correction = dist(&q_new, &pred);
                // A corrector much larger than the predictor's own step has left the branch.
                let near = correction <= 0.5 * moved + 1e-9;
                if near {
                    match c.tangent(&q_new) {
                        Ok(t_new)
                            if dot(&t_new, &tangent) > 0.0 && c.keeps_orientation(&q, &q_new) =>
                        {
                            Some((q_new, its, t_new))
                        }
                        _ => None,
                    }
                } else {
                    None
                }
            }
            Err(_) => None,
        };
        match accepted {
            Some((q_new, its, t_new)) => {
                previous = Some((q.clone(), tangent.clone(), s));
                q = q_new;
                tangent = t_new;
                s = s_new;
                steps += 1;
                iterations = its;
                if its <= 3 {
                    h = (h * 1.5).min(opts.max_step / span);
                }
            }
            None => {
                h *= 0.5;
                if h < h_min {
                    // From the last configuration, else from the one before it: a step may
                    // have landed so near the crossing that the tangent there is roundoff.
                    let path = Path {
                        inputs,
                        from: &from,
                        delta: &delta,
                        targets,
                        h_min,
                    };
                    let crossed = cross(c, &q, &tangent, s, s, &path).or_else(|| {
                        let (qp, tp, sp) = previous.as_ref()?;
                        cross(c, qp, tp, *sp, s, &path)
                    });
                    if let Some((q_new, its, t_new, s_new)) = crossed {
                        previous = None;
                        q = q_new;
                        tangent = t_new;
                        s = s_new;
                        steps += 1;
                        iterations = its;
                        h = h_min;
                        continue;
                    }
                    // Find out why from one more corrector at the failing prediction.
                    let failure = c.correct(pred).err().map(|(_, f)| f);
                    return Err(Stopped::Step(q, failure));
                }
            }
        }
    }
    Ok((q, iterations, steps))
}

/// What a crossing step needs of the path: its inputs, their start values, increments and
/// targets, and the smallest step (in path parameter).
#[derive(Clone, Copy)]
struct Path<'a> {
    inputs: &'a [FreedomId],
    from: &'a [f64],
    delta: &'a [f64],
    targets: &'a [f64],
    h_min: f64,
}

/// Cosine between the tangents on either side of a bifurcation above which the motion counts as
/// continuing on its branch (a smooth branch's tangents a few smallest steps apart agree to
/// ~1e-6; the other branch of a crossing, or a fold turning back, is far below).
const CONTINUITY: f64 = 0.99;

/// Passing through a bifurcation on the branch the path is on, where no ordinary step can be
/// made small enough: at the crossing the passive Jacobian loses rank and changes orientation
/// along the branch itself, so every step across it is refused, and the last good configuration
/// is within a smallest step of it. A step of 8, 64, 512 or 4096 smallest steps along the
/// current tangent is taken instead, corrected with the inputs held, and accepted only if the
/// correction is small against the step and the tangent there continues the current one
/// (cosine ≥ [`CONTINUITY`]). A dead centre fails this (the tangent turns back, or nothing
/// closes beyond it), and so does landing on the other branch of a crossing (its tangent
/// differs); a near-change point never gets here (its own branch stays regular, so the ordinary
/// steps pass once they are small). None when no such step passes.
/// The step is taken from the configuration `q` at path parameter `s` (with its `tangent`) to
/// beyond `beyond` (≥ s: the last good configuration's).
fn cross<C: Corrector>(
    c: &mut C,
    q: &[f64],
    tangent: &[f64],
    s: f64,
    beyond: f64,
    path: &Path<'_>,
) -> Option<(Vec<f64>, usize, Vec<f64>, f64)> {
    let Path {
        inputs,
        from,
        delta,
        targets,
        h_min,
    } = *path;
    let norm = |v: &[f64]| dot(v, v).sqrt();
    for factor in [8.0, 64.0, 512.0, 4096.0] {
        let s_new = (beyond + factor * h_min).min(1.0);
        let ds = s_new - s;
        // The target itself within the smallest step: the crossing cannot be passed to it.
        if s_new - beyond <= 2.0 * h_min {
            return None;
        }
        let mut pred: Vec<f64> = q.iter().zip(tangent).map(|(a, t)| a + ds * t).collect();
        for (k, &f) in inputs.iter().enumerate() {
            pred[f] = if s_new >= 1.0 {
                targets[k]
            } else {
                from[k] + s_new * delta[k]
            };
        }
        let Ok((q_new, its)) = c.correct(pred.clone()) else {
            continue;
        };
        if dist(&q_new, &pred) > 0.1 * dist(&pred, q) {
            continue;
        }
        let Ok(t_new) = c.tangent(&q_new) else {
            continue;
        };
        let cosine = dot(&t_new, tangent) / (norm(&t_new) * norm(tangent)).max(1e-300);
        if cosine >= CONTINUITY {
            return Some((q_new, its, t_new, s_new));
        }
        if s_new >= 1.0 {
            return None;
        }
    }
    None
}

/// The dense corrector: truncated-SVD Newton and the velocity problem.
struct Dense<'a> {
    model: &'a KinematicModel,
    geo: &'a Geometry<f64>,
    inputs: &'a [FreedomId],
    passive: Vec<usize>,
    delta: Vec<f64>,
    opts: &'a SolverOptions,
    /// The passive Jacobian's factorisation at the last `from` of [`Corrector::keeps_orientation`].
    from: Option<(Vec<f64>, LeastSquares)>,
}

impl Corrector for Dense<'_> {
    type Fail = Failure;
    type TangentError = KinematicsError;
    fn correct(&mut self, q: Vec<f64>) -> Result<(Vec<f64>, usize), (Vec<f64>, Failure)> {
        newton(self.model, self.geo, q, &self.passive, self.opts)
    }
    fn tangent(&mut self, q: &[f64]) -> Result<Vec<f64>, KinematicsError> {
        VelocityProblem::new(self.model, self.geo, q, self.inputs, self.opts.par)?
            .velocity(&self.delta)
    }
    fn keeps_orientation(&mut self, from: &[f64], to: &[f64]) -> bool {
        if self.from.as_ref().is_none_or(|(q, _)| q != from) {
            let (_, jac) = residual_and_jacobian(self.model, self.geo, from, &self.passive);
            match LeastSquares::new(&jac, JACOBIAN_TOLERANCE, self.opts.par) {
                Ok(ls) => self.from = Some((from.to_vec(), ls)),
                Err(_) => return true,
            }
        }
        let (_, jac) = residual_and_jacobian(self.model, self.geo, to, &self.passive);
        let (_, ls) = self.from.as_ref().expect("set above");
        ls.orientation_of(&jac) > 0.0
    }
}

/// Drive the inputs from their values in `start` to `targets`, following the assembly branch
/// (dense solver).
pub fn continue_to(
    model: &KinematicModel,
    geo: &Geometry<f64>,
    start: &[f64],
    inputs: &[FreedomId],
    targets: &[f64],
    opts: &SolverOptions,
) -> Result<Configuration, KinematicsError> {
    crate::constraint::check_dense_model(model)?;
    let passive: Vec<usize> = (0..model.freedom_count())
        .filter(|&f| !inputs.contains(&FreedomId::new(f)))
        .collect();
    let delta: Vec<f64> = targets
        .iter()
        .zip(inputs)
        .map(|(t, &f)| t - start[f])
        .collect();
    let mut dense = Dense {
        model,
        geo,
        inputs,
        passive,
        delta,
        opts,
        from: None,
    };
    match follow(&mut dense, start, inputs, targets, opts) {
        Ok((q, iterations, steps)) => {
            let conditioning = passive_conditioning(model, geo, &q, inputs, opts.par)?;
            if conditioning.ratio < CONDITIONING_CUTOFF {
                return Err(describe(
                    model,
                    geo,
                    &q,
                    inputs,
                    Failure::Singular {
                        rank: conditioning.rank,
                        generic_rank: conditioning.rank,
                        sigma: conditioning.ratio,
                    },
                    opts.par,
                ));
            }
            let residual = residual_norm(model, geo, &q);
            Ok(Configuration {
                q,
                residual,
                iterations,
                steps,
                sparse: false,
                conditioning: Some(conditioning),
            })
        }
        Err(Stopped::Start(q, failure)) => Err(describe(model, geo, &q, inputs, failure, opts.par)),
        Err(Stopped::Tangent(e)) => Err(e),
        Err(Stopped::Step(q, failure)) => Err(describe(
            model,
            geo,
            &q,
            inputs,
            failure.unwrap_or(Failure::BranchJump),
            opts.par,
        )),
    }
}

/// Name the cause of a failure at the last good configuration `q`: a rank drop of the passive
/// Jacobian is a singular configuration, whatever the corrector said.
pub(crate) fn describe(
    model: &KinematicModel,
    geo: &Geometry<f64>,
    q: &[f64],
    inputs: &[FreedomId],
    failure: Failure,
    par: Par,
) -> KinematicsError {
    let passive: Vec<usize> = (0..model.freedom_count())
        .filter(|&f| !inputs.contains(&FreedomId::new(f)))
        .collect();
    let at = inputs
        .iter()
        .map(|&f| format!("{} = {:.6}", model.freedoms[f].label, q[f]))
        .collect::<Vec<_>>()
        .join(", ");
    let reference = vec![0.0; model.freedom_count()];
    // Where the inputs no longer determine the passive motion (beyond idle spins), the
    // configuration is singular even if the reference was singular too (a linkage that is
    // locked at its reference compares equal to it).
    let info = VelocityProblem::new(model, geo, q, inputs, par)
        .ok()
        .map(|p| p.info(model));
    let evidence = Evidence {
        rank_here: rank_of(model, geo, q, &passive, par),
        rank_reference: rank_of(model, geo, &reference, &passive, par),
        sigma: smallest_sigma(model, geo, q, &passive, par),
        sigma_reference: smallest_sigma(model, geo, &reference, &passive, par),
        passive: passive.len(),
        idle: info.as_ref().map_or(0, |i| i.idle),
        undetermined: info.as_ref().is_some_and(|i| i.free_passive > i.idle),
    };
    let failure = classify(failure, &evidence);
    KinematicsError::Solve { at, failure }
}

/// What the last good configuration of a failed solve shows about its passive Jacobian.
#[derive(Debug, Clone, Copy)]
struct Evidence {
    /// Numerical rank of the passive Jacobian there and at the reference (`None`: no SVD).
    rank_here: Option<usize>,
    rank_reference: Option<usize>,
    /// Smallest kept singular value over the largest, there and at the reference.
    sigma: f64,
    sigma_reference: f64,
    /// Passive freedoms, and idle spins among them (null motions of the passive Jacobian that
    /// are real but move one body only).
    passive: usize,
    idle: usize,
    /// The inputs leave passive motion free beyond the idle spins.
    undetermined: bool,
}

/// Name a failure from its evidence: a rank drop (against the reference, or below the cut-off
/// of σ_min/σ_max, or inputs that no longer determine the motion) is a singular configuration
/// whatever the corrector said; a stall where σ_min has collapsed against the reference is the
/// edge of the workspace (a dead centre), not a configuration that merely fails to exist.
fn classify(failure: Failure, e: &Evidence) -> Failure {
    let expected_rank = e.passive - e.idle.min(e.passive);
    match (e.rank_here, e.rank_reference) {
        (Some(h), Some(r)) if h < r => Failure::Singular {
            rank: h,
            generic_rank: r,
            sigma: e.sigma,
        },
        _ if e.sigma < 1e-6 => Failure::Singular {
            rank: e.rank_here.unwrap_or(0),
            generic_rank: e.rank_reference.unwrap_or(0),
            sigma: e.sigma,
        },
        (Some(h), _) if e.undetermined => Failure::Singular {
            rank: h,
            generic_rank: expected_rank,
            sigma: e.sigma,
        },
        _ if matches!(failure, Failure::NoAssembly { .. } | Failure::BranchJump)
            && e.sigma < 1e-2 * e.sigma_reference =>
        {
            Failure::Boundary {
                sigma: e.sigma,
                sigma_reference: e.sigma_reference,
            }
        }
        _ => failure,
    }
}

fn rank_of(
    model: &KinematicModel,
    geo: &Geometry<f64>,
    q: &[f64],
    passive: &[usize],
    par: Par,
) -> Option<usize> {
    let (_, jac) = residual_and_jacobian(model, geo, q, passive);
    LeastSquares::new(&jac, 1e-7, par).ok().map(|l| l.rank)
}

fn smallest_sigma(
    model: &KinematicModel,
    geo: &Geometry<f64>,
    q: &[f64],
    passive: &[usize],
    par: Par,
) -> f64 {
    let (_, jac) = residual_and_jacobian(model, geo, q, passive);
    LeastSquares::new(&jac, JACOBIAN_TOLERANCE, par)
        .ok()
        .and_then(|l| l.smallest_kept())
        .unwrap_or(0.0)
}

/// Euclidean distance of two configurations.
pub(crate) fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod follow_tests;

#[cfg(test)]
mod tests {
    //! The naming of a failure, case by case: each evidence is written by hand to sit on one
    //! side of one rule (and on the threshold itself where the rule is a strict inequality).

    use super::*;

    /// A regular configuration of three passive freedoms: full rank here and at the
    /// reference, well conditioned, determined.
    fn regular() -> Evidence {
        Evidence {
            rank_here: Some(3),
            rank_reference: Some(3),
            sigma: 0.3,
            sigma_reference: 0.5,
            passive: 3,
            idle: 0,
            undetermined: false,
        }
    }

    const STALL: Failure = Failure::NoAssembly { residual: 1e-3 };

    fn singular(rank: usize, generic_rank: usize, sigma: f64) -> Failure {
        Failure::Singular {
            rank,
            generic_rank,
            sigma,
        }
    }

    #[test]
    fn a_stall_at_a_regular_configuration_keeps_its_cause() {
        assert_eq!(classify(STALL, &regular()), STALL);
        assert_eq!(
            classify(Failure::BranchJump, &regular()),
            Failure::BranchJump
        );
    }

    #[test]
    fn a_rank_drop_against_the_reference_is_singular() {
        let e = Evidence {
            rank_here: Some(2),
            ..regular()
        };
        assert_eq!(classify(STALL, &e), singular(2, 3, 0.3));
        // A rank above the reference's (a reference that is itself singular) is no drop.
        let e = Evidence {
            rank_here: Some(3),
            rank_reference: Some(2),
            ..regular()
        };
        assert_eq!(classify(STALL, &e), STALL);
    }

    #[test]
    fn sigma_below_the_cut_off_is_singular_at_full_rank() {
        let e = Evidence {
            sigma: 1e-8,
            ..regular()
        };
        assert_eq!(classify(STALL, &e), singular(3, 3, 1e-8));
        // At the cut-off itself it is not (a strict inequality), but far below the reference's
        // σ: the workspace boundary.
        let e = Evidence {
            sigma: 1e-6,
            ..regular()
        };
        assert_eq!(
            classify(STALL, &e),
            Failure::Boundary {
                sigma: 1e-6,
                sigma_reference: 0.5
            }
        );
    }

    #[test]
    fn undetermined_passive_motion_is_singular_against_the_expected_rank() {
        let e = Evidence {
            rank_here: Some(2),
            rank_reference: Some(2),
            undetermined: true,
            ..regular()
        };
        assert_eq!(classify(STALL, &e), singular(2, 3, 0.3));
        // Idle spins do not count towards the rank a determined mechanism has.
        let e = Evidence {
            rank_here: Some(2),
            rank_reference: Some(2),
            passive: 4,
            idle: 1,
            undetermined: true,
            ..regular()
        };
        assert_eq!(classify(STALL, &e), singular(2, 3, 0.3));
    }

    #[test]
    fn a_stall_with_collapsed_sigma_is_the_workspace_boundary() {
        let e = Evidence {
            sigma: 1e-3,
            ..regular()
        };
        let boundary = Failure::Boundary {
            sigma: 1e-3,
            sigma_reference: 0.5,
        };
        assert_eq!(classify(STALL, &e), boundary);
        assert_eq!(classify(Failure::BranchJump, &e), boundary);
        // Only a stall is reinterpreted: an exhausted iteration count is reported as it is.
        let limit = Failure::IterationLimit {
            residual: 1e-3,
            iterations: 50,
        };
        assert_eq!(classify(limit.clone(), &e), limit);
        // The threshold is 1e-2 of the reference's σ, strictly: 0.005 = 1e-2 · 0.5 exactly.
        let e = Evidence {
            sigma: 0.005,
            ..regular()
        };
        assert_eq!(classify(STALL, &e), STALL);
    }
}
