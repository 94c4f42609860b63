//! Driven motions: one input freedom moved from one value to another along a motion profile,
//! sampled at equal time steps, with the full position, velocity and acceleration state at
//! every sample.
//!
//! A [`Profile`] maps normalised time τ = t/T ∈ [0, 1] to the fraction s(τ) of the travel, with
//! s(0) = 0 and s(1) = 1. A [`Trajectory`] drives input J as
//! q_J(t) = V0 + (V1 − V0)·s(t/T), q̇_J = (V1 − V0)·ṡ, q̈_J = (V1 − V0)·s̈ (time derivatives), and
//! solves the mechanism at t_k = kT/N, k = 0…N. Each sample's position is continued from the
//! previous sample's configuration — never from the reference — so the motion stays on the
//! assembly branch it started on. Before the first sample the input is driven from the
//! reference configuration (value 0) to V0.
//!
//! A run that cannot proceed (no assembly, a singular configuration, inputs that do not fix the
//! motion, a non-finite number anywhere in a state) stops with a [`SimulationError`] that says
//! at which time and why, and keeps the samples computed before it. No sample ever holds a NaN
//! or an infinity.
//!
//! No I/O happens here: progress goes to a callback ([`Trajectory::run`]) or is read off the
//! iterator ([`Trajectory::samples`]); the command line draws the bar.

use crate::error::KinematicsError;
use crate::motion::MotionState;
use crate::position::Configuration;
use crate::solve::Kinematics;
use crate::step::{Earlier, StepFrom, StepWorkspace};
use screwkit_graph::FreedomId;
use std::borrow::Cow;

mod profile;
pub use profile::{Profile, ProfileValue, UnknownProfile, profile_names, trapezoidal};

/// A trajectory that cannot be set up: the message says which setting is wrong.
#[derive(Debug, thiserror::Error)]
pub enum InvalidTrajectory {
    #[error("the number of steps must be at least 1 (got 0)")]
    /// Zero steps.
    NoSteps,
    #[error("the duration must be a positive number of seconds (got {0})")]
    /// A duration that is not positive.
    Duration(f64),
    /// A start or end value that is not finite.
    #[error("the {which} value must be a finite number (got {value})")]
    Value {
        /// `start` or `end`.
        which: &'static str,
        /// The value.
        value: f64,
    },
    /// The input is not a freedom of the mechanism.
    #[error(transparent)]
    Input(KinematicsError),
}

/// What a trajectory does: drive `input` from `from` to `to` over `duration` seconds in
/// `steps` equal time steps along `profile`.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectorySpec {
    /// The input freedom's label (`O2`, `S.2`).
    pub input: String,
    /// Start value V0 (displacement from the reference; radians or metres).
    pub from: f64,
    /// End value V1.
    pub to: f64,
    /// Duration T in seconds.
    pub duration: f64,
    /// Number of steps N: N + 1 samples.
    pub steps: usize,
    /// How the input moves between the end values.
    pub profile: Profile,
}

/// One sample of a driven motion.
#[derive(Debug, Clone)]
pub struct Sample {
    /// k in t_k = kT/N.
    pub index: usize,
    /// Time in seconds.
    pub t: f64,
    /// The profile (time derivatives) at t.
    pub profile: ProfileValue,
    /// The input's value, rate and acceleration at t.
    pub input: [f64; 3],
    /// Joint values, rates, accelerations; body and point motion.
    pub state: MotionState,
    /// Closure residual of the configuration (largest raw component).
    pub residual: f64,
    /// Continuation steps taken from the previous sample.
    pub steps: usize,
}

/// Why a sample could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum StepFailure {
    /// The position, velocity or acceleration solve failed.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// A number of the state came out infinite or NaN.
    #[error(
        "the {what} is not finite ({value}); the mechanism is at or near a singular configuration"
    )]
    NonFinite {
        /// Which number.
        what: String,
        /// Its value.
        value: f64,
    },
}

/// A sample that failed: when, and why.
#[derive(Debug, thiserror::Error)]
#[error("{}", self.describe())]
pub struct SampleError {
    /// k of the sample that failed.
    pub index: usize,
    /// Its time in seconds (0 for the approach to the start value).
    pub t: f64,
    /// Whether it failed while moving from the reference to the start value, before t = 0.
    pub approach: bool,
    /// The input label and the value it was being driven to.
    pub input: String,
    /// The value it was being driven to.
    pub value: f64,
    /// Boxed to keep `Result`s small. (The message includes it; it is not repeated as the
    /// error's `source()`.)
    pub cause: Box<StepFailure>,
}

impl SampleError {
    fn describe(&self) -> String {
        if self.approach {
            format!(
                "before t = 0, driving {} from the reference to its start value {}: {}",
                self.input,
                short(self.value),
                self.cause
            )
        } else {
            format!(
                "at t = {} s (sample {}, {} = {}): {}",
                short(self.t),
                self.index,
                self.input,
                short(self.value),
                self.cause
            )
        }
    }
}

/// A number for a message: seven significant digits, trailing zeros dropped (`0.3`, not
/// `0.30000000000000004`).
pub fn short(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() {
        return format!("{}", if x == 0.0 { 0.0 } else { x });
    }
    if !(1e-4..1e7).contains(&a) {
        let t = format!("{x:.6e}");
        let (m, e) = t.split_once('e').unwrap_or((&t, "0"));
        let m = m.trim_end_matches('0').trim_end_matches('.');
        return format!("{m}e{e}");
    }
    let decimals = (6 - a.log10().floor() as i32).max(0) as usize;
    let t = format!("{x:.decimals$}");
    if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    }
}

/// A run that stopped: the failure, and the samples computed before it.
#[derive(Debug, thiserror::Error)]
#[error("{failure}")]
pub struct SimulationError {
    /// The message is this one's.
    pub failure: SampleError,
    /// The samples before the failure, in order (possibly none).
    pub samples: Vec<Sample>,
}

impl SimulationError {
    /// Time of the failing sample.
    pub fn t(&self) -> f64 {
        self.failure.t
    }

    /// The kinematics error behind the failure, when there is one.
    pub fn kinematics(&self) -> Option<&KinematicsError> {
        match &*self.failure.cause {
            StepFailure::Kinematics(e) => Some(e),
            StepFailure::NonFinite { .. } => None,
        }
    }
}

/// A validated trajectory: the driven freedom first among the mechanism's inputs, any others
/// held at their reference values (rate and acceleration zero).
///
/// This is the toolkit's one driven-motion engine: `screwkit simulate`, the validation's
/// `simulate` studies, the TSDAM deployment and the generic report's input sweep
/// ([`crate::input_sweep`]) all step through it.
#[derive(Debug, Clone)]
pub struct Trajectory<'k> {
    kinematics: Cow<'k, Kinematics>,
    spec: TrajectorySpec,
    freedom: FreedomId,
    /// Reference values of the held inputs, in the order of `kinematics.inputs[1..]`.
    held: Vec<f64>,
}

impl<'k> Trajectory<'k> {
    /// Check the settings and make `spec.input` the mechanism's single input (whatever the
    /// file's `[input]` says; `k` itself is not changed).
    pub fn new(k: &'k Kinematics, spec: TrajectorySpec) -> Result<Self, InvalidTrajectory> {
        Self::build(k, spec, false)
    }

    /// Drive `spec.input` and hold every other input of `k` at its reference value, so a
    /// mechanism of several inputs moves along one of them (the generic report's sweep).
    /// `spec.input` need not be one of `k`'s inputs; when it is, it is driven, not held.
    pub fn holding_other_inputs(
        k: &'k Kinematics,
        spec: TrajectorySpec,
    ) -> Result<Self, InvalidTrajectory> {
        Self::build(k, spec, true)
    }

    fn build(
        k: &'k Kinematics,
        spec: TrajectorySpec,
        hold: bool,
    ) -> Result<Self, InvalidTrajectory> {
        if spec.steps == 0 {
            return Err(InvalidTrajectory::NoSteps);
        }
        if !(spec.duration.is_finite() && spec.duration > 0.0) {
            return Err(InvalidTrajectory::Duration(spec.duration));
        }
        for (which, value) in [("start", spec.from), ("end", spec.to)] {
            if !value.is_finite() {
                return Err(InvalidTrajectory::Value { which, value });
            }
        }
        let freedom = k.freedom(&spec.input).map_err(InvalidTrajectory::Input)?;
        let mut inputs = vec![freedom];
        if hold {
            inputs.extend(k.inputs.iter().copied().filter(|&f| f != freedom));
        }
        let reference = k.reference();
        let held = inputs[1..].iter().map(|&f| reference[f]).collect();
        let kinematics = if k.inputs == inputs {
            Cow::Borrowed(k)
        } else {
            let mut owned = k.clone();
            owned.inputs = inputs;
            Cow::Owned(owned)
        };
        Ok(Self {
            kinematics,
            spec,
            freedom,
            held,
        })
    }

    /// Labels of the inputs held at their reference values (none for [`Trajectory::new`]).
    pub fn held(&self) -> Vec<String> {
        let k = self.kinematics();
        k.inputs[1..]
            .iter()
            .map(|&f| k.model.freedoms[f].label.clone())
            .collect()
    }

    /// What it does.
    pub fn spec(&self) -> &TrajectorySpec {
        &self.spec
    }

    /// The mechanism as driven (its only input is the driven freedom).
    pub fn kinematics(&self) -> &Kinematics {
        &self.kinematics
    }

    /// The driven freedom's index.
    pub fn freedom(&self) -> FreedomId {
        self.freedom
    }

    /// Number of samples, N + 1.
    pub fn len(&self) -> usize {
        self.spec.steps + 1
    }

    /// Never empty (N ≥ 1); here for clippy's `len_without_is_empty`.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Time of sample k, kT/N (exactly T at k = N).
    pub fn time(&self, k: usize) -> f64 {
        if k == self.spec.steps {
            self.spec.duration
        } else {
            self.spec.duration * k as f64 / self.spec.steps as f64
        }
    }

    /// The profile (time derivatives) and the input's value, rate and acceleration at sample k.
    pub fn input_at(&self, k: usize) -> (ProfileValue, [f64; 3]) {
        if k == self.spec.steps {
            return self.input_at_fraction(1.0);
        }
        self.input_at_fraction(k as f64 / self.spec.steps as f64)
    }

    /// The same at normalised time τ = t/T ∈ [0, 1] between samples (τ = 1 gives the end
    /// value exactly).
    pub fn input_at_fraction(&self, tau: f64) -> (ProfileValue, [f64; 3]) {
        let p = self.spec.profile.eval(tau).over(self.spec.duration);
        let travel = self.spec.to - self.spec.from;
        let value = if tau >= 1.0 {
            self.spec.to
        } else {
            self.spec.from + travel * p.s
        };
        (p, [value, travel * p.ds, travel * p.dds])
    }

    /// The samples, computed lazily in order; after the first error the iterator ends.
    pub fn samples(&self) -> Samples<'_, 'k> {
        Samples {
            trajectory: self,
            next: 0,
            previous: None,
            workspace: None,
            done: false,
        }
    }

    /// Compute every sample, calling `progress` after each one (its `index` runs 0…N; there
    /// are [`Trajectory::len`] in all). Stops at the first failure.
    pub fn run(&self, mut progress: impl FnMut(&Sample)) -> Result<Vec<Sample>, SimulationError> {
        let mut out = Vec::with_capacity(self.len());
        for s in self.samples() {
            match s {
                Ok(s) => {
                    progress(&s);
                    out.push(s);
                }
                Err(failure) => {
                    return Err(SimulationError {
                        failure,
                        samples: out,
                    });
                }
            }
        }
        Ok(out)
    }

    fn fail(&self, index: usize, value: f64, approach: bool, cause: StepFailure) -> SampleError {
        SampleError {
            index,
            t: if approach { 0.0 } else { self.time(index) },
            approach,
            input: self.spec.input.clone(),
            value,
            cause: Box::new(cause),
        }
    }

    /// The configuration at the start value V0, from the reference.
    fn approach(&self) -> Result<Vec<f64>, SampleError> {
        let k = self.kinematics();
        let reference = k.reference();
        if self.spec.from == 0.0 {
            return Ok(reference);
        }
        let mut targets = vec![self.spec.from];
        targets.extend(&self.held);
        let c = k
            .position(&reference, &targets)
            .map_err(|e| self.fail(0, self.spec.from, true, e.into()))?;
        finite_slice(&c.q, "joint value", k, "q")
            .map_err(|e| self.fail(0, self.spec.from, true, e))?;
        Ok(c.q)
    }

    fn sample(
        &self,
        index: usize,
        from: &Previous,
        workspace: &mut Option<StepWorkspace>,
    ) -> Result<Sample, SampleError> {
        let (profile, input) = self.input_at(index);
        let t = self.time(index);
        let step = from.motion.as_ref().map(|(t0, qd, qdd)| {
            let from = StepFrom {
                q: &from.q,
                qd,
                qdd,
                dt: t - t0,
                earlier: from
                    .earlier
                    .as_ref()
                    .map(|(t1, qdd)| Earlier { qdd, dt: t0 - t1 }),
            };
            (from, &mut *workspace)
        });
        self.solve(index, t, profile, input, &from.q, step)
            .map_err(|cause| self.fail(index, input[0], false, cause))
    }

    /// The state at normalised time τ ∈ [0, 1], continued from configuration `from_q`: for
    /// instants between samples, such as a bisection towards where a motion stops (the
    /// TSDAM's lock). The sample's `index` is the step that τ falls in.
    pub fn solve_at_fraction(&self, tau: f64, from_q: &[f64]) -> Result<Sample, StepFailure> {
        let (profile, input) = self.input_at_fraction(tau);
        let index = ((tau * self.spec.steps as f64).floor().max(0.0) as usize).min(self.spec.steps);
        self.solve(
            index,
            tau * self.spec.duration,
            profile,
            input,
            from_q,
            None,
        )
    }

    fn solve(
        &self,
        index: usize,
        t: f64,
        profile: ProfileValue,
        input: [f64; 3],
        from_q: &[f64],
        step: Option<(StepFrom<'_>, &mut Option<StepWorkspace>)>,
    ) -> Result<Sample, StepFailure> {
        let k = self.kinematics();
        let n = k.inputs.len();
        let (mut targets, mut rates, mut accels) = (vec![input[0]], vec![input[1]], vec![input[2]]);
        targets.extend(&self.held);
        rates.resize(n, 0.0);
        accels.resize(n, 0.0);
        // From a previous sample's full state, a time step (which hands back to path
        // following from `from_q` wherever it does not apply).
        let solved = match step {
            Some((from, workspace)) => k.time_step_in(workspace, from, &targets, &rates, &accels),
            None => k.position_and_motion(from_q, &targets, &rates, &accels),
        };
        let (config, state) = match solved {
            Ok(r) => r,
            Err(e) => match self.at_singular_start(from_q, &targets, &rates, &accels)? {
                Some(r) => r,
                None => return Err(e.into()),
            },
        };
        check_state(k, &state)?;
        if !config.residual.is_finite() {
            return Err(StepFailure::NonFinite {
                what: "closure residual".to_string(),
                value: config.residual,
            });
        }
        Ok(Sample {
            index,
            t,
            profile,
            input,
            state,
            residual: config.residual,
            steps: config.steps,
        })
    }
}

impl Trajectory<'_> {
    /// A sample at the singular reference configuration the motion starts from (its input at
    /// the start value, which the reference has): the state there along the branch the motion
    /// leaves on ([`crate::branch`]), or None when `from_q` is not such a start.
    fn at_singular_start(
        &self,
        from_q: &[f64],
        targets: &[f64],
        rates: &[f64],
        accels: &[f64],
    ) -> Result<Option<(Configuration, MotionState)>, KinematicsError> {
        let k = self.kinematics();
        let here: Vec<f64> = k.inputs.iter().map(|&f| from_q[f]).collect();
        if here != targets {
            return Ok(None);
        }
        let mut delta = vec![0.0; k.inputs.len()];
        delta[0] = self.spec.to - targets[0];
        let Some(d) = k.departure(from_q, &delta)? else {
            return Ok(None);
        };
        let state = k.state_at_rest(from_q, &d.direction, &delta, rates, accels)?;
        let config = Configuration {
            q: from_q.to_vec(),
            residual: crate::closure::residual_norm(&k.model, &k.geometry, from_q),
            iterations: 0,
            steps: 0,
            sparse: false,
            conditioning: None,
        };
        Ok(Some((config, state)))
    }
}

/// The lazily computed samples of a [`Trajectory`].
pub struct Samples<'a, 'k> {
    trajectory: &'a Trajectory<'k>,
    next: usize,
    /// What the next sample continues from (`None` before the approach).
    previous: Option<Previous>,
    /// The time steps' buffers and factorisation, kept from one sample to the next.
    workspace: Option<StepWorkspace>,
    done: bool,
}

/// What a sample continues from: a configuration, and after the first sample that sample's
/// time, rates and accelerations (the time step's predictor), and after the second the time
/// and accelerations of the sample before (its third-order term).
struct Previous {
    q: Vec<f64>,
    motion: Option<(f64, Vec<f64>, Vec<f64>)>,
    earlier: Option<(f64, Vec<f64>)>,
}

impl Iterator for Samples<'_, '_> {
    type Item = Result<Sample, SampleError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.done || self.next >= self.trajectory.len() {
            return None;
        }
        let from = match self.previous.take() {
            Some(p) => p,
            None => match self.trajectory.approach() {
                Ok(q) => Previous {
                    q,
                    motion: None,
                    earlier: None,
                },
                Err(e) => {
                    self.done = true;
                    return Some(Err(e));
                }
            },
        };
        match self
            .trajectory
            .sample(self.next, &from, &mut self.workspace)
        {
            Ok(s) => {
                self.previous = Some(Previous {
                    q: s.state.q.clone(),
                    motion: Some((s.t, s.state.qd.clone(), s.state.qdd.clone())),
                    earlier: from.motion.map(|(t, _, qdd)| (t, qdd)),
                });
                self.next += 1;
                Some(Ok(s))
            }
            Err(e) => {
                self.done = true;
                Some(Err(e))
            }
        }
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        if self.done {
            (0, Some(0))
        } else {
            (0, Some(self.trajectory.len() - self.next))
        }
    }
}

/// Every number of a motion state is finite, or the first one that is not, named.
fn check_state(k: &Kinematics, s: &MotionState) -> Result<(), StepFailure> {
    finite_slice(&s.q, "joint value", k, "q")?;
    finite_slice(&s.qd, "joint rate", k, "qd")?;
    finite_slice(&s.qdd, "joint acceleration", k, "qdd")?;
    let model = &k.model;
    for (i, p) in s.points.iter().enumerate() {
        let id = &model.point_ids[i];
        for (what, v) in [
            ("position", &p.position),
            ("velocity", &p.velocity),
            ("acceleration", &p.acceleration),
        ] {
            finite_vec(v.iter(), || format!("{what} of point `{id}`"))?;
        }
    }
    for (b, m) in s.bodies.iter().enumerate() {
        let name = &model.body_names[b];
        finite_vec(m.pose.rotation.iter(), || {
            format!("rotation of body `{name}`")
        })?;
        finite_vec(m.pose.translation.iter(), || {
            format!("translation of body `{name}`")
        })?;
        finite_vec(m.twist.w.iter().chain(m.twist.v.iter()), || {
            format!("twist of body `{name}`")
        })?;
        finite_vec(
            m.acceleration.w.iter().chain(m.acceleration.v.iter()),
            || format!("acceleration of body `{name}`"),
        )?;
    }
    Ok(())
}

fn finite_slice(x: &[f64], what: &str, k: &Kinematics, short: &str) -> Result<(), StepFailure> {
    match x.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(f) => Err(StepFailure::NonFinite {
            what: format!("{what} {short} of `{}`", k.model.freedoms[f].label),
            value: x[f],
        }),
    }
}

fn finite_vec<'a>(
    mut values: impl Iterator<Item = &'a f64>,
    what: impl FnOnce() -> String,
) -> Result<(), StepFailure> {
    match values.find(|v| !v.is_finite()) {
        None => Ok(()),
        Some(&value) => Err(StepFailure::NonFinite {
            what: what(),
            value,
        }),
    }
}
