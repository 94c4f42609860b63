//! The four timed tasks, one definition shared by `screwkit bench` and `benches/solver.rs`:
//! what is prepared outside the clock, and what one timed run does.
//!
//! - [`Task::Mobility`]: the rank decision at the reference ([`Mobility::at_reference`], on
//!   the kinematics' `options.par`: one thread as every command, unless the caller sets more);
//!   loading the file and the topology are outside the clock.
//! - [`Task::Position`]: one Newton corrector from the reference with every input moved by
//!   [`increment`] (0.01 rad, or 1 mm for a slide, unless the user gives one), on the
//!   sparse solver, to the solver's conditioned residual; the sparse structure (symbolic
//!   analysis) is built once outside the clock, as every solve after the first reuses it.
//! - [`Task::Motion`]: velocity and acceleration (input rates 1, accelerations 0.5) at the
//!   configuration `position` reaches, solved outside the clock.
//! - [`Task::Step`]: a quintic motion of the first input (the others held) over [`Step::steps`]
//!   steps of 1 ms, each [`travel`]/1000 on average, through [`Trajectory::run`] (position by a
//!   Taylor-predicted time step, velocity and acceleration of every joint, body and point: what
//!   `screwkit simulate` computes); one run's time is divided by its steps.
//!
//! Owns the definitions of the tasks and their failures' messages. Not: the clock, the
//! repeats and the budget ([`super::timing`]).

use crate::Error;
use crate::load::kinematics_error;
use screwkit_graph::{FreedomId, Mechanism, Source, Topology};
use screwkit_kinematics::engine;
use screwkit_kinematics::{
    DEFAULT_RANK_TOLERANCE, Kinematics, Mobility, Profile, Trajectory, TrajectorySpec,
};
use std::hint::black_box;

/// One of the timed tasks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Task {
    /// The rank decision at the reference.
    Mobility,
    /// One Newton corrector from the reference.
    Position,
    /// Velocity and acceleration at a solved configuration.
    Motion,
    /// One time step of a driven quintic motion.
    Step,
}

/// Every task, in the order runs and outputs take them.
pub const ALL: [Task; 4] = [Task::Mobility, Task::Position, Task::Motion, Task::Step];

impl Task {
    /// The task's name, as `--task` takes it.
    pub fn name(self) -> &'static str {
        match self {
            Task::Mobility => "mobility",
            Task::Position => "position",
            Task::Motion => "motion",
            Task::Step => "step",
        }
    }

    /// Whether the task drives an input (all but mobility).
    pub fn needs_input(self) -> bool {
        self != Task::Mobility
    }

    /// The tasks of a `--task a,b` list (each name once, in [`ALL`]'s order; empty: all).
    pub fn parse_list(names: &[String]) -> Result<Vec<Task>, Error> {
        if names.is_empty() {
            return Ok(ALL.to_vec());
        }
        let mut out = Vec::new();
        for n in names.iter().flat_map(|n| n.split(',')).map(str::trim) {
            let Some(t) = ALL.iter().copied().find(|t| t.name() == n) else {
                return Err(Error::input(
                    format!("`--task {n}`: there is no task `{n}`"),
                    "the tasks are mobility, position, motion and step, comma-separated (`--task mobility,step`)",
                ));
            };
            if !out.contains(&t) {
                out.push(t);
            }
        }
        out.sort();
        Ok(out)
    }
}

/// [`Task::Position`]'s input increment for a rotation (rad), as benches/solver.rs's ring.
pub const ROTATION_INCREMENT: f64 = 0.01;
/// The same for a slide (m), as benches/solver.rs's lazy tongs: a fixed length, since a
/// mechanism's overall size (a chain of a thousand cells) says nothing of its input's stroke.
pub const SLIDE_INCREMENT: f64 = 0.001;

/// The increment [`Task::Position`] moves the inputs by: `given` when the user gave one, else
/// [`ROTATION_INCREMENT`] for a rotation (a screw with an angular part) and
/// [`SLIDE_INCREMENT`] for a slide.
pub fn increment(k: &Kinematics, input: FreedomId, given: Option<f64>) -> f64 {
    given.unwrap_or_else(|| {
        if k.geometry.screws[input].w.norm() > 0.0 {
            ROTATION_INCREMENT
        } else {
            SLIDE_INCREMENT
        }
    })
}

/// The quintic's travel over 1000 steps: 30 increments (0.3 rad for a rotation), as the
/// peers' `trajectory1000`; [`Task::Step`]'s steps move the input by `travel`/1000 on average.
pub fn travel(increment: f64) -> f64 {
    30.0 * increment
}

/// One configuration, ready: the mechanism, its topology and kinematics with the inputs chosen.
pub struct Case<'a> {
    /// The resolved mechanism.
    pub mechanism: &'a Mechanism,
    /// Its topology.
    pub topology: &'a Topology,
    /// Its kinematics, inputs chosen (one thread, as every command).
    pub kinematics: &'a Kinematics,
    /// The file, for messages.
    pub source: &'a Source,
    /// The input increment the user gave (None: by the first input's kind, [`increment`]).
    pub increment: Option<f64>,
}

/// A task prepared outside the clock: [`Prepared::run`] is one timed run.
pub enum Prepared<'a> {
    /// See [`Task::Mobility`].
    Mobility(&'a Case<'a>),
    /// See [`Task::Position`].
    Position(PositionRun<'a>),
    /// See [`Task::Motion`].
    Motion {
        /// The case.
        case: &'a Case<'a>,
        /// The configuration `position` reaches.
        q: Vec<f64>,
    },
    /// See [`Task::Step`] (boxed: a trajectory is large).
    Step(Box<Step<'a>>),
}

/// [`Task::Position`] prepared: the sparse structure and the starting configuration.
pub struct PositionRun<'a> {
    case: &'a Case<'a>,
    structure: std::sync::Arc<
        Result<screwkit_kinematics::SparseStructure, screwkit_kinematics::SparseFailure>,
    >,
    /// The reference with the inputs moved by [`increment`].
    pub start: Vec<f64>,
}

/// [`Task::Step`] prepared: the trajectory.
pub struct Step<'a> {
    trajectory: Trajectory<'a>,
    /// The steps of one run (≥ 1).
    pub steps: usize,
}

/// What one run computed, for the outputs and the peers' agreement (not timed).
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The mobility and the rank.
    Mobility {
        /// freedoms − rank.
        mobility: usize,
        /// The rank of the screw matrix.
        rank: usize,
    },
    /// The joint values reached.
    Position(Vec<f64>),
    /// Nothing to compare.
    Motion,
    /// The joint values at the last sample.
    Step(Vec<f64>),
}

impl<'a> Case<'a> {
    /// The inputs' increment: that of the first input (all of them are moved by it).
    fn increment(&self) -> Result<f64, Error> {
        let k = self.kinematics;
        let first = k.inputs.first().ok_or_else(|| {
            Error::input(
                format!("{}: the mechanism has no input to drive", self.source.name),
                "name the driven joint with --input J, or time mobility alone with --task mobility",
            )
        })?;
        Ok(increment(k, *first, self.increment))
    }

    /// The reference with every input moved by the increment.
    fn moved(&self) -> Result<Vec<f64>, Error> {
        let k = self.kinematics;
        let d = self.increment()?;
        let mut q = k.reference();
        for &f in &k.inputs {
            q[f] = d;
        }
        Ok(q)
    }

    /// Prepare `task` (outside the clock); `steps` is [`Task::Step`]'s number of steps.
    pub fn prepare(&'a self, task: Task, steps: usize) -> Result<Prepared<'a>, Error> {
        let k = self.kinematics;
        let fail = |e| kinematics_error(e, self.source);
        Ok(match task {
            Task::Mobility => Prepared::Mobility(self),
            Task::Position => Prepared::Position(PositionRun {
                case: self,
                structure: k.sparse_structure(),
                start: self.moved()?,
            }),
            Task::Motion => {
                let d = self.increment()?;
                let targets = vec![d; k.inputs.len()];
                let q = k.position(&k.reference(), &targets).map_err(fail)?.q;
                Prepared::Motion { case: self, q }
            }
            Task::Step => {
                let d = self.increment()?;
                let first = k.inputs[0];
                let steps = steps.max(1);
                let spec = TrajectorySpec {
                    input: k.model.freedoms[first].label.clone(),
                    from: 0.0,
                    to: travel(d) * steps as f64 / 1000.0,
                    duration: steps as f64 / 1000.0,
                    steps,
                    profile: Profile::Quintic,
                };
                let trajectory = Trajectory::holding_other_inputs(k, spec).map_err(|e| {
                    Error::input(format!("{}: {e}", self.source.name), "see --help")
                })?;
                Prepared::Step(Box::new(Step { trajectory, steps }))
            }
        })
    }
}

impl Prepared<'_> {
    /// One timed run. The result is kept out of the optimiser's reach ([`black_box`]).
    pub fn run(&self) -> Result<Outcome, Error> {
        match self {
            Prepared::Mobility(case) => {
                let m = Mobility::at_reference(
                    case.mechanism,
                    case.topology,
                    DEFAULT_RANK_TOLERANCE,
                    case.kinematics.options.par,
                )
                .map_err(|e| kinematics_error(e, case.source))?;
                let m = black_box(m);
                Ok(Outcome::Mobility {
                    mobility: m.mobility,
                    rank: m.rank,
                })
            }
            Prepared::Position(p) => p.run().map(Outcome::Position),
            Prepared::Motion { case, q } => {
                let n = case.kinematics.inputs.len();
                let s = case
                    .kinematics
                    .motion(q, &vec![1.0; n], &vec![0.5; n])
                    .map_err(|e| kinematics_error(e, case.source))?;
                black_box(s);
                Ok(Outcome::Motion)
            }
            Prepared::Step(s) => {
                let samples = s.trajectory.run(|_| {}).map_err(|e| {
                    Error::compute(format!("the quintic motion of the step task stopped: {e}"))
                })?;
                let last = samples
                    .last()
                    .map(|x| x.state.q.clone())
                    .unwrap_or_default();
                Ok(Outcome::Step(black_box(last)))
            }
        }
    }
}

impl PositionRun<'_> {
    /// One Newton corrector from [`PositionRun::start`]: the joint values it converges to.
    pub fn run(&self) -> Result<Vec<f64>, Error> {
        let k = self.case.kinematics;
        let st = self.structure.as_ref().as_ref().map_err(|e| {
            Error::compute(format!(
                "{}: the sparse solver cannot take this mechanism: {e}",
                self.case.source.name
            ))
        })?;
        let c = engine::newton(st, &k.model, &k.geometry, self.start.clone(), &k.options).map_err(
            |(_, stop)| {
                let why = match stop {
                    engine::SparseStop::Sparse(e) => e.to_string(),
                    engine::SparseStop::Position(f) => f.to_string(),
                };
                Error::compute(format!(
                    "{}: the Newton corrector from the reference did not converge: {why}",
                    self.case.source.name
                ))
            },
        )?;
        Ok(black_box(c.q))
    }
}
