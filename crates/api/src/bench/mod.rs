//! `bench`: the user's own benchmark — mobility, position, motion and a trajectory step of a
//! graph file timed at each value of one varied param, with the peers beside it when asked.
//!
//! Every configuration is loaded and prepared outside the clock, then each task is timed with
//! one warm-up and up to `repeats` runs within a time budget ([`timing`]); the tasks are those
//! of `benches/solver.rs` ([`tasks`], the one definition). The configurations run one after the
//! other on one thread: a benchmark shares the machine with nothing of its own. A configuration
//! or task that fails is a row with its message, and the run goes on. The peers (the NumPy
//! implementation of `benches/peers/numpy_peer.py`) are run by the caller's function on the
//! model this module exports for them ([`peer`]), and their times and agreement join the rows.
//!
//! Owns the request and its checks (before anything is timed), the runs, and the outputs
//! ([`output`]: table, CSV, JSON, and the chart data of the report). Not: reading the file,
//! starting processes, progress bars, where the output is written, drawing.

pub mod output;
pub mod peer;
pub mod tasks;
pub mod timing;

pub use output::Bench;
pub use peer::{PeerCall, PeerTiming};
pub use tasks::Task;
pub use timing::{Policy, Runs};

use crate::Error;
use crate::load::{kinematics_error, resolve};
use crate::simulate::number;
use crate::sweep::grid::{self, Axis, parse_vary};
use screwkit_graph::{ParamOverride, Source, Topology};
use screwkit_kinematics::Kinematics;

/// Default timed runs per configuration and task.
pub const DEFAULT_REPEATS: usize = 5;
/// Default budget (s) per configuration and task.
pub const DEFAULT_BUDGET_S: f64 = 10.0;
/// Default steps of the step task's motion.
pub const DEFAULT_STEPS: usize = 10;

/// A benchmark as the command line asks for it.
#[derive(Debug, Clone)]
pub struct Request {
    /// `NAME=RANGE` of the one varied param (sweep's syntax), or none: the file as it is.
    pub vary: Option<String>,
    /// `NAME=VALUE` params held fixed.
    pub params: Vec<String>,
    /// Task names, each possibly a comma-separated list (empty: all four).
    pub tasks: Vec<String>,
    /// Timed runs after the warm-up, at most.
    pub repeats: usize,
    /// Seconds per configuration and task after which no new run starts.
    pub budget_s: f64,
    /// The inputs (empty: the file's `[input]`).
    pub input: Vec<String>,
    /// Steps of the step task's quintic (its time is per step).
    pub steps: usize,
    /// `--increment V`: the input increment of position and motion (and the step's travel,
    /// 30 of them over 1000 steps); None: 0.01 rad or 1 mm by the input's kind.
    pub increment: Option<String>,
}

/// A checked benchmark: the file, the configurations and how each is timed.
pub struct Plan {
    /// The mechanism's name (with the fixed params).
    pub mechanism: String,
    /// The file as read.
    pub source: Source,
    /// `--param` values.
    pub fixed: Vec<ParamOverride>,
    /// The varied param and its values, when one is varied.
    pub axis: Option<Axis>,
    /// The tasks, in [`tasks::ALL`]'s order.
    pub tasks: Vec<Task>,
    /// Repeats and budget.
    pub policy: Policy,
    /// Steps of the step task.
    pub steps: usize,
    /// The inputs (empty: the file's).
    pub input: Vec<String>,
    /// The input increment (None: by the input's kind).
    pub increment: Option<f64>,
}

impl Request {
    /// Check everything given (range, tasks, numbers), then read the file with `source`, check
    /// the varied param against it and that the tasks have an input to drive.
    pub fn plan(&self, source: impl FnOnce() -> Result<Source, Error>) -> Result<Plan, Error> {
        let vary = self.vary.as_deref().map(parse_vary).transpose()?;
        let tasks = Task::parse_list(&self.tasks)?;
        if self.repeats == 0 {
            return Err(Error::input(
                "`--repeats 0`: at least one timed run is needed",
                "give --repeats 1 or more (default 5)",
            ));
        }
        if !(self.budget_s.is_finite() && self.budget_s >= 0.0) {
            return Err(Error::input(
                format!("`--budget {}`: not a number of seconds", self.budget_s),
                "give the seconds per configuration and task, e.g. --budget 10",
            ));
        }
        if self.steps == 0 {
            return Err(Error::input(
                "`--steps 0`: the step task needs one step at least",
                "give --steps 1 or more (default 10)",
            ));
        }
        let increment = match &self.increment {
            Some(text) => {
                let v = crate::simulate::value(
                    text,
                    "--increment",
                    "give the input's increment in SI units or with a deg suffix, e.g. --increment 0.5deg",
                )?;
                if v == 0.0 {
                    return Err(Error::input(
                        "`--increment 0`: the inputs would not move",
                        "give a small non-zero increment, e.g. --increment 0.01 (rad or m)",
                    ));
                }
                Some(v)
            }
            None => None,
        };
        let fixed = crate::load::param_overrides(&self.params)?;
        let source = source()?;
        let base = resolve(&source, &fixed)?;
        let axis = match &vary {
            Some(v) => grid::axes(std::slice::from_ref(v), &base, &fixed, &source)?
                .into_iter()
                .next(),
            None => None,
        };
        let plan = Plan {
            mechanism: base.name.clone(),
            source,
            fixed,
            axis,
            tasks,
            policy: Policy {
                repeats: self.repeats,
                budget_s: self.budget_s,
            },
            steps: self.steps,
            input: self.input.clone(),
            increment,
        };
        // The inputs, checked once on the file as it is (a varied size keeps its joints' names).
        let topology = Topology::new(&base);
        let mut k =
            Kinematics::new(&base, &topology).map_err(|e| kinematics_error(e, &plan.source))?;
        plan.choose_inputs(&mut k)?;
        Ok(plan)
    }
}

/// A configuration's size.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Size {
    /// Joints.
    pub joints: usize,
    /// Joint freedoms.
    pub freedoms: usize,
    /// Independent loops.
    pub loops: usize,
}

/// One task of one configuration: its runs (per step for the step task) and what it computed,
/// or why it failed.
#[derive(Debug, Clone)]
pub struct Timed {
    /// Which task.
    pub task: Task,
    /// The runs and the outcome, or the failure's message.
    pub result: Result<(Runs, tasks::Outcome), String>,
}

/// One configuration: the varied value, its size, screwkit's tasks and the peer's.
#[derive(Debug, Clone)]
pub struct Config {
    /// The varied param's value (None: nothing varied).
    pub value: Option<f64>,
    /// The size, or why the configuration did not load.
    pub size: Result<Size, String>,
    /// screwkit's tasks, in the plan's order.
    pub timed: Vec<Timed>,
    /// The peer's tasks (empty when no peer ran).
    pub peer: Vec<PeerTiming>,
    /// Why the peer did not run or failed, when it did not give times.
    pub peer_note: Option<String>,
}

/// What the runner says while it runs: the configuration (0-based), its value, and the task.
#[derive(Debug, Clone, Copy)]
pub struct Progress<'a> {
    /// The configuration's index.
    pub index: usize,
    /// How many there are.
    pub total: usize,
    /// The varied value.
    pub value: Option<f64>,
    /// The task about to be timed (None: the peer).
    pub task: Option<Task>,
    /// The size, once loaded.
    pub size: Option<&'a Size>,
}

/// The function that runs a peer: the call in, the peer's standard output or why it failed out.
pub type PeerRunner<'r> = dyn FnMut(&PeerCall) -> Result<String, String> + 'r;

impl Plan {
    /// The varied values in order (one `None` when nothing is varied).
    pub fn values(&self) -> Vec<Option<f64>> {
        match &self.axis {
            Some(a) => a.values.iter().map(|&v| Some(v)).collect(),
            None => vec![None],
        }
    }

    fn choose_inputs(&self, k: &mut Kinematics) -> Result<(), Error> {
        crate::solve::choose_inputs(k, &self.input, &[], &self.source)?;
        if k.inputs.is_empty()
            && let Some(t) = self.tasks.iter().find(|t| t.needs_input())
        {
            return Err(Error::input(
                format!(
                    "{}: the task `{}` drives an input, and the file has no [input]",
                    self.source.name,
                    t.name()
                ),
                "name the driven joint with --input J (`screwkit loops FILE` lists the joints), or time the mobility alone with --task mobility",
            ));
        }
        Ok(())
    }

    /// Time every configuration in order; `progress` is told before each task; `peer`, when
    /// given, runs the peer on each configuration after screwkit's tasks.
    pub fn run(
        &self,
        mut progress: impl FnMut(Progress<'_>),
        mut peer: Option<&mut PeerRunner<'_>>,
    ) -> Vec<Config> {
        let values = self.values();
        let total = values.len();
        values
            .iter()
            .enumerate()
            .map(|(index, &value)| {
                let at = Progress {
                    index,
                    total,
                    value,
                    task: None,
                    size: None,
                };
                self.run_one(at, &mut progress, peer.as_deref_mut())
            })
            .collect()
    }

    fn run_one(
        &self,
        at: Progress<'_>,
        progress: &mut impl FnMut(Progress<'_>),
        peer: Option<&mut PeerRunner<'_>>,
    ) -> Config {
        let mut config = Config {
            value: at.value,
            size: Err(String::new()),
            timed: Vec::new(),
            peer: Vec::new(),
            peer_note: None,
        };
        let mut overrides = self.fixed.clone();
        if let (Some(axis), Some(v)) = (&self.axis, at.value) {
            overrides.push(ParamOverride {
                name: axis.name.clone(),
                value: number(v),
            });
        }
        let loaded = resolve(&self.source, &overrides).and_then(|m| {
            let topology = Topology::new(&m);
            let mut k =
                Kinematics::new(&m, &topology).map_err(|e| kinematics_error(e, &self.source))?;
            self.choose_inputs(&mut k)?;
            Ok((m, topology, k))
        });
        let (m, topology, k) = match loaded {
            Ok(x) => x,
            Err(e) => {
                config.size = Err(e.to_string());
                return config;
            }
        };
        let size = Size {
            joints: m.joints.len(),
            freedoms: m.freedoms(),
            loops: topology.loops.len(),
        };
        config.size = Ok(size);
        let case = tasks::Case {
            mechanism: &m,
            topology: &topology,
            kinematics: &k,
            source: &self.source,
            increment: self.increment,
        };
        for &task in &self.tasks {
            progress(Progress {
                task: Some(task),
                size: Some(&size),
                ..at
            });
            config.timed.push(Timed {
                task,
                result: self.time(&case, task),
            });
        }
        if let Some(run) = peer {
            progress(Progress {
                task: None,
                size: Some(&size),
                ..at
            });
            match peer::run(&case, &self.tasks, &config.timed, run) {
                Ok(rows) => config.peer = rows,
                Err(why) => config.peer_note = Some(why),
            }
        }
        config
    }

    fn time(&self, case: &tasks::Case<'_>, task: Task) -> Result<(Runs, tasks::Outcome), String> {
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            let prepared = case.prepare(task, self.steps)?;
            let (runs, out) = timing::measure(self.policy, || prepared.run())?;
            let runs = match task {
                Task::Step => runs.per(self.steps),
                _ => runs,
            };
            Ok::<_, Error>((runs, out))
        }));
        match outcome {
            Ok(r) => r.map_err(|e| e.to_string()),
            Err(_) => Err(
                "internal error: the task panicked (a bug in screwkit; please report it with this file and these params)"
                    .to_string(),
            ),
        }
    }
}

#[cfg(test)]
mod tests;
