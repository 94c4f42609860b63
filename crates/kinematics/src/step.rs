//! The time step of a driven motion: from one sample's full state to the next sample's.
//!
//! Path following ([`crate::position`]) knows only the previous configuration: it closes it
//! again, takes the tangent, predicts linearly and corrects with full Newton (a factorisation
//! per iteration). A time step knows more — the previous sample's exact rates q̇ and
//! accelerations q̈ — so its predictor is the second-order Taylor expansion
//! q(t + h) ≈ q + h q̇ + h²/2 q̈ (inputs set to their targets exactly), whose error is O(h³):
//! a few 1e-9 rad at a millisecond step. From so close, one factorisation at the prediction
//! serves everything: chord iterations (each a re-evaluation of the loop products and two
//! triangular solves) close the loops to the tolerance and polish to roundoff, and the
//! velocity and acceleration solves use it with chord corrections against the columns at the
//! converged configuration ([`crate::engine::refine`]). One factorisation per step instead of
//! three, and three evaluations of the loops instead of six.
//!
//! The step is taken only where it is safe, and otherwise handed back to path following
//! (which then decides and explains): on the sparse solver only, an input increment within one
//! continuation step (`max_step`), chord iterations that contract (each residual at most half
//! the previous one), a correction small against the step (the branch test of path following,
//! `|q − q_pred| ≤ ½|q_pred − q_prev|`), and velocities that do not turn back against the
//! previous sample's while the input keeps its direction. Every number it returns satisfies
//! the same tolerances as path following's; `tests/step.rs` compares the two on the graphs.

use crate::engine::{self, CONSISTENCY_TOLERANCE};
use crate::motion::MotionState;
use crate::position::{Configuration, dist};
use crate::solve::Kinematics;

/// Chord iterations a step may take before it is handed back to path following.
pub const MAX_CHORD_ITERATIONS: usize = 8;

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
}

impl Kinematics {
    /// Position, velocity and acceleration at the input `targets`, `rates`, `accels`, one time
    /// step after the state `from`: a Taylor-predicted chord step on one factorisation where it
    /// is safe (see `crate::step`), else [`Kinematics::position_and_motion`] from `from.q`.
    pub fn time_step(
        &self,
        from: StepFrom<'_>,
        targets: &[f64],
        rates: &[f64],
        accels: &[f64],
    ) -> Result<(Configuration, MotionState), crate::KinematicsError> {
        if let Some(done) = self.chord_step(from, targets, rates, accels) {
            return Ok(done);
        }
        self.position_and_motion(from.q, targets, rates, accels)
    }

    /// The chord step alone: None where it does not apply or is not safe (then
    /// [`Kinematics::time_step`] follows the path instead).
    pub fn chord_step(
        &self,
        from: StepFrom<'_>,
        targets: &[f64],
        rates: &[f64],
        accels: &[f64],
    ) -> Option<(Configuration, MotionState)> {
        let n = self.model.freedom_count();
        let sizes_fit = from.q.len() == n
            && from.qd.len() == n
            && from.qdd.len() == n
            && targets.len() == self.inputs.len();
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
        let structure = self.sparse_structure();
        let st = structure.as_ref().as_ref().ok()?;
        let h = from.dt;
        let mut q: Vec<f64> = (0..n)
            .map(|f| from.q[f] + h * (from.qd[f] + 0.5 * h * from.qdd[f]))
            .collect();
        for (k, &f) in self.inputs.iter().enumerate() {
            q[f] = targets[k];
        }
        if !q.iter().all(|x| x.is_finite()) {
            return None;
        }
        let predicted = q.clone();
        let mut state = engine::evaluate(&self.model, &self.geometry, &q);
        let factor = st.factor(&state.columns).ok()?;
        let zeros = vec![0.0; n];
        let chord = |q: &mut Vec<f64>, residual: &[[f64; 6]]| {
            let minus_r: Vec<[f64; 6]> = residual.iter().map(|r| r.map(|x| -x)).collect();
            let (x, _) = factor.solve(&factor.rhs(Some(&minus_r), &zeros), 1e-300);
            for (u, &f) in st.unknown_freedoms.iter().enumerate() {
                q[f] += x[u];
            }
        };
        let mut last = f64::INFINITY;
        let mut iterations = 0;
        loop {
            let norm = state.norm;
            if !norm.is_finite() || norm > 0.5 * last || iterations > MAX_CHORD_ITERATIONS {
                return None;
            }
            if norm <= self.options.tolerance {
                // One more correction takes the residual to roundoff, as Newton's polish does.
                if norm > 1e-15 {
                    chord(&mut q, &state.residual);
                    state = engine::evaluate(&self.model, &self.geometry, &q);
                }
                break;
            }
            last = norm;
            chord(&mut q, &state.residual);
            state = engine::evaluate(&self.model, &self.geometry, &q);
            iterations += 1;
        }
        // The branch test of path following: a correction much larger than the step itself
        // has left the branch the motion is on.
        if dist(&q, &predicted) > 0.5 * dist(&predicted, from.q) + 1e-9 {
            return None;
        }
        let residual = state.raw_norm;
        // The rates from x = 0 by chord corrections on the prediction's factorisation against
        // the columns at q: the factorisation's own rows are O(h³) off, which a direct solve
        // with them would carry into the rates.
        let known = |values: &[f64]| {
            let mut v = vec![0.0; n];
            for (k, &f) in self.inputs.iter().enumerate() {
                v[f] = values[k];
            }
            v
        };
        let solve = |per_loop: Option<&[[f64; 6]]>, known: Vec<f64>, floor: f64| {
            let floor = known.iter().fold(floor, |a, v| a.max(v.abs())).max(1e-300);
            let mut x = known;
            let (residual, rhs) =
                engine::refine(st, &factor, &self.model, &state, per_loop, &mut x);
            let consistent = residual <= CONSISTENCY_TOLERANCE * rhs.max(floor);
            (consistent && x.iter().all(|v| v.is_finite())).then_some(x)
        };
        let qd = solve(None, known(rates), 0.0)?;
        let minus_bias: Vec<[f64; 6]> = engine::local_bias(&self.model, &state.local, &qd)
            .iter()
            .map(|b| b.map(|x| -x))
            .collect();
        let floor = engine::bracket_scale(&self.model, &state, &qd);
        let qdd = solve(Some(&minus_bias), known(accels), floor)?;
        // Rates that turn back while the input keeps its direction: a fold or a crossing that
        // path following must look at.
        let same_direction = (self.inputs.first().zip(rates.first()))
            .is_some_and(|(&input, r)| r * from.qd[input] > 0.0);
        if same_direction && dot(&qd, from.qd) <= 0.0 {
            return None;
        }
        let motion = self.bodies_and_points(&q, &qd, &qdd);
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
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
