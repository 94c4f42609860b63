//! The time step of a driven motion: from one sample's full state to the next sample's.
//!
//! Path following ([`crate::position`]) knows only the previous configuration: it closes it
//! again, takes the tangent, predicts linearly and corrects with full Newton (a factorisation
//! per iteration). A time step knows more — the previous sample's exact rates q̇ and
//! accelerations q̈, and from the third sample on the q̈ of the sample before ([`Earlier`]) —
//! so its predictor is the Taylor expansion q(t + h) ≈ q + h q̇ + h²/2 q̈ + h³/6 q⃛ with
//! q⃛ ≈ (q̈ − q̈_earlier)/h_earlier (inputs set to their targets exactly), whose error is
//! O(h⁴) (O(h³) without the earlier sample): about 1e-11 rad at a millisecond step against a
//! few 1e-9. From so close, chord iterations on a factorisation O(h) away converge at once,
//! and the step is:
//! 1. chord iterations from the prediction on the factorisation at the step's start — the one
//!    the previous step made at its own end, so a step inside a motion makes no factorisation
//!    for them — each a residual-only evaluation of the loops (products and logarithms) and a
//!    pair of triangular solves, to the closure tolerance and on towards roundoff while each
//!    correction halves the residual; every evaluation after a correction is a full one, so
//!    the last is also the converged configuration's (columns, local screws), not repeated;
//! 2. one factorisation there, exact for this step's velocity and acceleration solves and the
//!    next step's chord matrix; each rate is the normal-equations solve and one correction of
//!    the corrected semi-normal equations measured on the exact rows, and a further correction
//!    only when the contraction of the two predicts one above roundoff
//!    ([`next_is_roundoff`]);
//! 3. body and point motion from the same joint exponentials.
//!
//! Everything lives in a [`StepWorkspace`] made once per motion (`crate::step_workspace`): an
//! interior step allocates only the vectors it returns (`tests/step.rs` counts them), and
//! records what it did ([`StepCounts`]).
//! Keeping one factorisation across many steps (modified Newton) was weighed and not taken:
//! the rate solves would then need refinement against the stale factor, each correction
//! contracting only by the distance travelled since, and two extra correction pairs for q̇ and
//! q̈ cost more than the factorisation they save (see the bound below).
//!
//! **The bound** (the TSDAM ring at 20 units, `graphs/tsdam-ring.toml`: 500 freedoms, 181
//! loops of 920 terms in all, 553 unknowns with the long loop's running sums, nnz(L) = 4,037
//! with fill, simplicial; counted as multiplications plus additions):
//! - joint exponentials, 500 × ≈ 90 (one sin/cos, Rodrigues) ≈ 45k; loop products,
//!   920 × 66 ≈ 61k; logarithms and conditioning ≈ 10k: a residual evaluation ≈ 115k;
//! - a full evaluation adds the local screws and columns, 920 × ≈ 100 ≈ 90k: ≈ 205k;
//! - the factorisation: assembly ≈ 3,161 entries × 11 ≈ 35k, numeric Cholesky Σ c_j² ≈ 35k;
//! - a solve pair 4 nnz(L) ≈ 16k plus Aᵀb ≈ 12k; a rate residual on the exact rows ≈ 11k;
//!   the Lie-bracket bias ≈ 41k;
//! - body and point motion: 320 poses, 500 world screws, twists and accelerations, 340
//!   points ≈ 95k.
//!
//! Before this round (issue 15, first pass) an interior step of the 1,000-step motion took two
//! residual evaluations and one full one at the same configuration as the last (≈ 435k), one
//! factorisation (≈ 70k), 8–10 solve pairs with 10–12 rate residuals (≈ 370k), the bias and
//! the motion: about 10⁶ flops. This code path removes, per step: the residual evaluation
//! repeated by the full one (−115k), about one chord iteration through the third-order
//! predictor (−115k − 28k where it applies), the rate residual computed twice at x = 0
//! (−2 × 11k), and the rate corrections past the first that [`next_is_roundoff`] predicts
//! below roundoff. Where one chord and one correction per rate suffice, a step is one
//! residual evaluation, one chord pair, one full evaluation (≈ 348k), one factorisation
//! (≈ 70k), 4 solve pairs with 6 rate residuals (≈ 178k), the bias (≈ 41k) and the motion
//! (≈ 95k): **≈ 7.3 × 10⁵ flops**, 0.15–0.25 ms a step at 3–5 GFlop/s. What each step did is in
//! [`StepWorkspace::last_step_counts`]; benches/README.md ("The trajectory step: bound and
//! measurement") puts the measurement beside it. The issue's 3 × 10⁵ counts the factorisation
//! and solves only: the evaluations and the motion alone are ≈ 4.4 × 10⁵.
//!
//! The step is taken only where it is safe, and otherwise handed back to path following
//! (which then decides and explains): on the sparse solver only, an input increment within one
//! continuation step (`max_step`), chord iterations that contract (each residual at most half
//! the previous one), a correction small against the step (the branch test of path following,
//! `|q − q_pred| ≤ ½|q_pred − q_prev|`), a factorisation at the converged configuration whose
//! pivot ratio min L_jj / max L_jj is at least [`CONDITIONING_CUTOFF`] (σ_min/σ_max is at most
//! that ratio: an idle spin or a singular configuration is path following's to handle), and
//! velocities that do not turn back against the previous sample's while the input keeps its
//! direction. Every number it returns satisfies the same tolerances as path following's;
//! `tests/step.rs` compares the two at every sample on every graph of `graphs/` a motion
//! drives, to 1e-9.

use crate::engine::{CONSISTENCY_TOLERANCE, MAX_CHORD_REFINEMENTS};
use crate::model::KinematicModel;
use crate::motion::MotionState;
use crate::position::{CONDITIONING_CUTOFF, Configuration, dist};
use crate::solve::Kinematics;
use crate::sparse::SparseStructure;
use crate::step_workspace::{LoopTerms, Norms};
pub use crate::step_workspace::{StepCounts, StepWorkspace};
use std::sync::Arc;

/// Chord iterations a step may take before it is handed back to path following.
pub const MAX_CHORD_ITERATIONS: usize = 8;

/// Chord corrections after the loops close to the tolerance, while each halves the residual:
/// the polish to roundoff.
pub const MAX_POLISH_CHORDS: usize = 4;

/// The state a time step starts from: the previous sample's joint values, rates and
/// accelerations (every freedom), and the time since it.
#[derive(Debug, Clone, Copy)]
pub struct StepFrom<'a> {
    /// Joint values.
    pub q: &'a [f64],
    /// Joint rates.
    pub qd: &'a [f64],
    /// Joint accelerations.
    pub qdd: &'a [f64],
    /// Seconds from the previous sample to this one (> 0).
    pub dt: f64,
    /// The sample before the previous one, when there is one: the third-order term of the
    /// predictor (see `crate::step`).
    pub earlier: Option<Earlier<'a>>,
}

/// The accelerations of the sample before a step's start, and the seconds from it to the
/// start: q⃛ ≈ (q̈ − q̈_earlier)/dt, the predictor's third-order term.
#[derive(Debug, Clone, Copy)]
pub struct Earlier<'a> {
    /// Joint accelerations (every freedom).
    pub qdd: &'a [f64],
    /// Seconds from that sample to the step's start (> 0).
    pub dt: f64,
}

impl Kinematics {
    /// A workspace for time steps with the current inputs, or None off the sparse solver (or
    /// where its structure cannot be built: path following then says why).
    pub fn step_workspace(&self) -> Option<StepWorkspace> {
        if !self.wants_sparse() {
            return None;
        }
        StepWorkspace::new(
            &self.model,
            &self.geometry,
            self.sparse_structure(),
            self.inputs.clone(),
        )
        .ok()
    }

    /// Position, velocity and acceleration at the input `targets`, `rates`, `accels`, one time
    /// step after the state `from`: a Taylor-predicted chord step where it is safe (see
    /// `crate::step`), else [`Kinematics::position_and_motion`] from `from.q`.
    pub fn time_step(
        &self,
        from: StepFrom<'_>,
        targets: &[f64],
        rates: &[f64],
        accels: &[f64],
    ) -> Result<(Configuration, MotionState), crate::KinematicsError> {
        self.time_step_in(&mut None, from, targets, rates, accels)
    }

    /// [`Kinematics::time_step`] in a workspace kept across the steps of a motion (made here
    /// when `workspace` is None or was made for other inputs). The answer is the same as
    /// with a fresh workspace, bit for bit: the factorisation it keeps is used only by the
    /// step that starts from the very configuration it was made at.
    pub fn time_step_in(
        &self,
        workspace: &mut Option<StepWorkspace>,
        from: StepFrom<'_>,
        targets: &[f64],
        rates: &[f64],
        accels: &[f64],
    ) -> Result<(Configuration, MotionState), crate::KinematicsError> {
        if !self.workspace_fits(workspace.as_ref()) {
            *workspace = self.step_workspace();
        }
        if let Some(ws) = workspace.as_mut()
            && let Some(done) = self.chord_step_in(ws, from, targets, rates, accels)
        {
            return Ok(done);
        }
        self.position_and_motion(from.q, targets, rates, accels)
    }

    fn workspace_fits(&self, ws: Option<&StepWorkspace>) -> bool {
        ws.is_some_and(|ws| {
            ws.inputs == self.inputs && Arc::ptr_eq(&ws.structure, &self.sparse_structure())
        })
    }

    /// The chord step alone, in a fresh workspace: None where it does not apply or is not
    /// safe (then [`Kinematics::time_step`] follows the path instead).
    pub fn chord_step(
        &self,
        from: StepFrom<'_>,
        targets: &[f64],
        rates: &[f64],
        accels: &[f64],
    ) -> Option<(Configuration, MotionState)> {
        let mut ws = self.step_workspace()?;
        self.chord_step_in(&mut ws, from, targets, rates, accels)
    }

    /// The chord step in `ws` (which must have been made for these inputs: see
    /// [`Kinematics::time_step_in`]).
    pub fn chord_step_in(
        &self,
        ws: &mut StepWorkspace,
        from: StepFrom<'_>,
        targets: &[f64],
        rates: &[f64],
        accels: &[f64],
    ) -> Option<(Configuration, MotionState)> {
        let n = self.model.freedom_count();
        let sizes_fit = from.q.len() == n
            && from.qd.len() == n
            && from.qdd.len() == n
            && targets.len() == self.inputs.len()
            && rates.len() == self.inputs.len()
            && accels.len() == self.inputs.len()
            && ws.inputs == self.inputs;
        if !(sizes_fit && from.dt.is_finite() && from.dt > 0.0 && self.wants_sparse()) {
            return None;
        }
        let span = self
            .inputs
            .iter()
            .zip(targets)
            .fold(0.0f64, |a, (&f, t)| a.max((t - from.q[f]).abs()));
        if span.is_nan() || span > self.options.max_step {
            return None;
        }
        ws.counts = StepCounts::default();
        let structure = ws.structure.clone();
        let st = structure.as_ref().as_ref().ok()?;
        let (model, geo) = (&self.model, &self.geometry);
        // The chord matrix: the factorisation at the step's start, which the previous step
        // made at its own end (or made here when the motion starts or was handed back).
        if !(ws.factor.is_valid() && ws.factor_at == from.q) {
            ws.evaluate(model, geo, from.q, true);
            ws.factor.refactor(st, &mut ws.columns).ok()?;
            ws.counts.factorisations += 1;
            ws.factor_at.clear();
            ws.factor_at.extend_from_slice(from.q);
        }
        let h = from.dt;
        let earlier = from
            .earlier
            .filter(|e| e.qdd.len() == n && e.dt.is_finite() && e.dt > 0.0);
        for (f, q) in ws.q.iter_mut().enumerate() {
            // q + h q̇ + h²/2 q̈ + h³/6 q⃛, q⃛ from the last two samples' q̈.
            let jerk = earlier.map_or(0.0, |e| (from.qdd[f] - e.qdd[f]) / e.dt);
            *q = from.q[f] + h * (from.qd[f] + 0.5 * h * (from.qdd[f] + h / 3.0 * jerk));
        }
        for (k, &f) in self.inputs.iter().enumerate() {
            ws.q[f] = targets[k];
        }
        if !ws.q.iter().all(|x| x.is_finite()) {
            return None;
        }
        ws.predicted.copy_from_slice(&ws.q);
        let (iterations, last) = self.chord_iterations(ws, st)?;
        // The branch test of path following: a correction much larger than the step itself
        // has left the branch the motion is on.
        if dist(&ws.q, &ws.predicted) > 0.5 * dist(&ws.predicted, from.q) + 1e-9 {
            return None;
        }
        // The full evaluation at the converged configuration: the last polish's, else made here.
        let residual = match last {
            Some(norms) => norms.raw_norm,
            None => ws.evaluate_iterate(model, geo, true).raw_norm,
        };
        // The factorisation at the converged configuration: exact for this step's rates, and
        // the next step's chord matrix. A non-positive pivot is a singular configuration.
        ws.factor.invalidate();
        ws.factor.refactor(st, &mut ws.columns).ok()?;
        ws.counts.factorisations += 1;
        ws.factor_at.clear();
        ws.factor_at.extend_from_slice(&ws.q);
        // Nearly dependent passive columns (an idle spin, a singular configuration): the rates
        // are path following's to decide, as the dense solver's conditioning cutoff does.
        if ws
            .factor
            .pivot_ratio()
            .is_some_and(|r| r.is_nan() || r < CONDITIONING_CUTOFF)
        {
            return None;
        }
        let qd = rate_solve(ws, st, model, &self.inputs, None, rates, 0.0)?;
        minus_bias(model, &ws.loops, &ws.local, &qd, &mut ws.bias);
        let floor = bracket_scale(&ws.loops, &ws.factor.columns, &qd);
        let bias = std::mem::take(&mut ws.bias);
        let qdd = rate_solve(ws, st, model, &self.inputs, Some(&bias), accels, floor);
        ws.bias = bias;
        let qdd = qdd?;
        // Rates that turn back while the input keeps its direction: a fold or a crossing that
        // path following must look at.
        let same_direction = (self.inputs.first().zip(rates.first()))
            .is_some_and(|(&input, r)| r * from.qd[input] > 0.0);
        if same_direction && dot(&qd, from.qd) <= 0.0 {
            return None;
        }
        let q = ws.q.clone();
        let motion = ws.motion(model, geo, q.clone(), qd, qdd);
        let config = Configuration {
            q,
            residual,
            iterations,
            steps: 1,
            sparse: true,
            conditioning: None,
        };
        Some((config, motion))
    }

    /// Chord iterations from the prediction in `ws.q` on the factorisation in `ws` until the
    /// loops close to the tolerance, then polishing towards roundoff; the number taken and,
    /// when the last evaluation (at the iterate left in `ws.q`) was a full one, its norms; None
    /// when they do not contract (each residual at most half the previous one).
    fn chord_iterations(
        &self,
        ws: &mut StepWorkspace,
        st: &SparseStructure,
    ) -> Option<(usize, Option<Norms>)> {
        let mut last = f64::INFINITY;
        let mut iterations = 0;
        let mut full = None;
        loop {
            // The prediction's evaluation is the residual's alone; after a correction each
            // one is full, so that the last (at the configuration the step converges to, whose
            // columns the rates need) is not repeated. Most steps take one chord.
            let norms = ws.evaluate_iterate(&self.model, &self.geometry, iterations > 0);
            if iterations > 0 {
                full = Some(norms);
            }
            let norm = norms.norm;
            if !norm.is_finite() || norm > 0.5 * last || iterations > MAX_CHORD_ITERATIONS {
                return None;
            }
            if norm <= self.options.tolerance {
                // Polish towards roundoff, as Newton's polish does. A chord on the previous
                // step's factor contracts by a factor, not to roundoff at once (near the TSDAM
                // lock one correction left 1.5e-12), so correct while the residual halves.
                let mut previous = norm;
                for _ in 0..MAX_POLISH_CHORDS {
                    if previous <= 1e-15 {
                        break;
                    }
                    chord(ws, st);
                    let norms = ws.evaluate_iterate(&self.model, &self.geometry, true);
                    full = Some(norms);
                    if norms.norm.is_nan() || norms.norm >= 0.5 * previous {
                        break;
                    }
                    previous = norms.norm;
                }
                return Some((iterations, full));
            }
            last = norm;
            chord(ws, st);
            iterations += 1;
        }
    }
}

/// One chord correction of `ws.q` against the residuals in `ws.residual`.
fn chord(ws: &mut StepWorkspace, st: &SparseStructure) {
    for (b, r) in ws.loop_a.iter_mut().zip(&ws.residual) {
        *b = r.map(|x| -x);
    }
    st.loop_rhs_into(&ws.loop_a, &mut ws.block_rhs);
    ws.factor.normal_solve(st, &ws.block_rhs, &mut ws.unknowns);
    ws.counts.chord_solves += 1;
    for (u, &f) in st.unknown_freedoms.iter().enumerate() {
        ws.q[f] += ws.unknowns[u];
    }
}

/// The rates (or accelerations) with the inputs' `values` and the loop-level right-hand side
/// `per_loop` (zero when None): from x = 0 on the passive freedoms by corrections on the
/// factorisation at this configuration (see [`refine`]), if consistent and finite.
fn rate_solve(
    ws: &mut StepWorkspace,
    st: &SparseStructure,
    model: &KinematicModel,
    inputs: &[screwkit_graph::FreedomId],
    per_loop: Option<&[[f64; 6]]>,
    values: &[f64],
    floor: f64,
) -> Option<Vec<f64>> {
    let mut x = vec![0.0; model.freedom_count()];
    for (k, &f) in inputs.iter().enumerate() {
        x[f] = values[k];
    }
    let floor = values.iter().fold(floor, |a, v| a.max(v.abs())).max(1e-300);
    let (residual, rhs) = refine(ws, st, per_loop, &mut x);
    let consistent = residual <= CONSISTENCY_TOLERANCE * rhs.max(floor);
    (consistent && x.iter().all(|v| v.is_finite())).then_some(x)
}

/// [`crate::engine::refine`] on the workspace's factorisation: corrections of `x` by the
/// residual of the rate equations on the exact rows (the factor's own columns), each one pair
/// of triangular solves, while they lower that residual; the 2-norms of the residual left
/// and of the right-hand side. From x = 0 the first correction is the normal-equations solve
/// and each further one a step of the corrected semi-normal equations, so this is
/// `SparseFactor::solve`'s refinement with the convergence measured on the loop rows.
fn refine(
    ws: &mut StepWorkspace,
    st: &SparseStructure,
    per_loop: Option<&[[f64; 6]]>,
    x: &mut [f64],
) -> (f64, f64) {
    // x is zero on the unknowns: its residual is the right-hand side itself. Each residual
    // comes with Aᵀ of it (`ws.rhs_a`), the next correction's right-hand side.
    let (cols, rhs) = (&ws.factor.columns, &mut ws.rhs_a);
    let mut r_norm = st.loop_residual_transpose_into(cols, per_loop, x, rhs);
    let which = usize::from(per_loop.is_some());
    ws.counts.rate_residuals += 1;
    let rhs_norm = r_norm;
    let mut previous = f64::INFINITY;
    for _ in 0..MAX_RATE_CORRECTIONS {
        ws.unknowns.copy_from_slice(&ws.rhs_a);
        ws.factor.solve_normal_in_place(st, &mut ws.unknowns);
        ws.counts.rate_solves[which] += 1;
        ws.counts.rate_residuals += 1;
        ws.trial.copy_from_slice(x);
        let mut size = 0.0f64;
        let mut scale = 0.0f64;
        for (u, &f) in st.unknown_freedoms.iter().enumerate() {
            ws.trial[f] += ws.unknowns[u];
            size = size.max(ws.unknowns[u].abs());
            scale = scale.max(ws.trial[f].abs());
        }
        let (cols, rhs) = (&ws.factor.columns, &mut ws.rhs_b);
        let trial_norm = st.loop_residual_transpose_into(cols, per_loop, &ws.trial, rhs);
        // (NaN compares false: not taken either.)
        if trial_norm.partial_cmp(&r_norm) != Some(std::cmp::Ordering::Less) {
            break;
        }
        x.copy_from_slice(&ws.trial);
        std::mem::swap(&mut ws.rhs_a, &mut ws.rhs_b);
        r_norm = trial_norm;
        if size <= 1e-15 * scale
            || size >= 0.5 * previous
            || next_is_roundoff(size, previous, scale)
        {
            break;
        }
        previous = size;
    }
    (r_norm, rhs_norm)
}

/// Whether a rate correction after one of `size` (the one before it `previous`, the iterate's
/// largest entry `scale`) would be below the iterate's roundoff, so not worth its pair of
/// solves. The corrected semi-normal equations contract the error by about the same factor
/// each time (≈ κ²(A) ε), so the next correction is about `size` · (`size` / `previous`);
/// after the solve alone (`previous` infinite) there is no such estimate, and the first
/// correction is always made. A factor of 10 below ε covers the estimate's own spread.
pub fn next_is_roundoff(size: f64, previous: f64, scale: f64) -> bool {
    previous.is_finite() && size * (size / previous) <= 1e-17 * scale
}

/// Corrections of a rate solve, at most: the first is the solve itself, the rest the
/// refinement of the corrected semi-normal equations and the chord corrections of
/// [`crate::engine::refine`] together.
pub const MAX_RATE_CORRECTIONS: usize = 2 + MAX_CHORD_REFINEMENTS + 2;

/// −(the Lie-bracket bias) of every loop, conditioned, into `out`: [`crate::engine::local_bias`].
fn minus_bias(
    model: &KinematicModel,
    loops: &LoopTerms,
    local: &[screwkit_screw::Twist<f64>],
    qd: &[f64],
    out: &mut Vec<[f64; 6]>,
) {
    out.clear();
    let mut t = 0;
    for factors in loops.iter() {
        let mut running = screwkit_screw::Twist::zero();
        let mut bias = screwkit_screw::Twist::zero();
        for f in factors {
            let s = local[t].scale(qd[f.freedom]);
            bias += running.bracket(&s);
            running += s;
            t += 1;
        }
        let b = crate::closure::condition(&bias, &model.center, model.length_scale);
        out.push(b.map(|x| -x));
    }
}

/// [`crate::engine::bracket_scale`] from the columns alone.
fn bracket_scale(loops: &LoopTerms, columns: &[[f64; 6]], qd: &[f64]) -> f64 {
    let mut t = 0;
    let mut scale = 0.0f64;
    for factors in loops.iter() {
        let mut s = 0.0;
        for f in factors {
            s += columns[t].iter().map(|x| x * x).sum::<f64>().sqrt() * qd[f.freedom].abs();
            t += 1;
        }
        scale = scale.max(s * s);
    }
    scale
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::next_is_roundoff;

    #[test]
    fn a_rate_correction_is_skipped_only_when_it_would_be_roundoff() {
        // After the solve alone there is no contraction to estimate: always correct once.
        assert!(!next_is_roundoff(1e-30, f64::INFINITY, 1.0));
        // A well-conditioned solve (relative error 1e-12): the next correction would be
        // 1e-24 of the iterate.
        assert!(next_is_roundoff(1e-12, 1.0, 1.0));
        // An ill-conditioned one (κ² ε ≈ 1e-6): the next correction, 1e-12, is needed.
        assert!(!next_is_roundoff(1e-6, 1.0, 1.0));
        // At the threshold: size²/previous against 1e-17 of the iterate's scale.
        assert!(next_is_roundoff(5e-10, 1e-1, 1.0));
        assert!(!next_is_roundoff(1e-8, 1e-1, 1.0));
        assert!(!next_is_roundoff(1e-9, 1e-1, 1e-3));
    }
}
