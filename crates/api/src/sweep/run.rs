//! Running a sweep: every configuration through the same library calls and error mapping as the
//! single-configuration commands (`load::resolve`, `MobilityAnalysis`'s `Mobility::at_reference`,
//! `solve::choose_inputs`, `Kinematics::position`, …), on worker threads, rows in sweep order.
//!
//! Owns one configuration's computation ([`Job::run`]: a failure becomes a row with its message,
//! a panic a row that says so) and the workers ([`run_all`]). Not: the grid
//! ([`super::grid`]), the output formats ([`super::output`]), progress bars.

use crate::Error;
use crate::load::{kinematics_error, resolve};
use crate::simulate::number;
use screwkit_graph::{ParamOverride, Source, Topology};
use screwkit_kinematics::{FiniteMobility, Kinematics, Mobility};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// What each configuration computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Task {
    /// The mobility at the reference configuration (`screwkit mobility`).
    Mobility,
    /// A position solve from the reference (`screwkit solve`).
    Solve,
}

impl Task {
    /// The task named `name` (`mobility`, `solve`).
    pub fn parse(name: &str) -> Result<Task, Error> {
        match name {
            "mobility" => Ok(Task::Mobility),
            "solve" => Ok(Task::Solve),
            other => Err(Error::input(
                format!("task {other:?} is not a task of sweep"),
                "give task=\"mobility\" or task=\"solve\"",
            )),
        }
    }

    /// The task's name, as `--task` takes it.
    pub fn name(self) -> &'static str {
        match self {
            Task::Mobility => "mobility",
            Task::Solve => "solve",
        }
    }
}

/// What every configuration shares.
pub struct Job {
    /// The graph file, as read.
    pub source: Source,
    /// The params fixed for the whole sweep (`--param`).
    pub fixed: Vec<ParamOverride>,
    /// The varied params, in the order of a configuration's values.
    pub names: Vec<String>,
    /// What each configuration computes.
    pub task: Task,
    /// Task mobility: the relative rank tolerance.
    pub tolerance: f64,
    /// Task mobility: also the finite mobility.
    pub finite: bool,
    /// Task solve: the inputs' values and the inputs (empty: the file's).
    pub sets: Vec<(String, f64)>,
    /// Task solve: the inputs (empty: the file's `[input]`).
    pub input: Vec<String>,
}

/// What a row shows of [`FiniteMobility`] (the rest, probes and tangents, is not kept: a sweep
/// holds every row until the end).
pub struct Finite {
    /// The finite mobility.
    pub finite: usize,
    /// Whether the configuration is singular.
    pub singular: bool,
    /// Freedoms that move without moving any body.
    pub idle_freedoms: usize,
}

/// What one configuration came to.
pub enum Outcome {
    /// Task mobility: the rank decision.
    Mobility {
        /// With its `singular_values` dropped, for the same reason.
        mobility: Box<Mobility>,
        /// With `--finite`: the finite mobility.
        finite: Option<Finite>,
    },
    /// Task solve: the solve converged.
    Solve {
        /// The closure residual at the end.
        residual: f64,
        /// Newton iterations of the last corrector.
        iterations: usize,
        /// Continuation steps.
        steps: usize,
        /// Wall time of the solve alone (s).
        solve_s: f64,
    },
    /// The configuration is refused (a param value the file does not accept, an input it does
    /// not have): what the single command would exit 2 for.
    Invalid(String),
    /// The computation failed: what the single command would exit 1 for.
    Failed(String),
}

/// One configuration's row.
pub struct Row {
    /// The varied params' values.
    pub values: Vec<f64>,
    /// What it came to.
    pub outcome: Outcome,
    /// The configuration's wall time (load, resolve, compute).
    pub time_s: f64,
}

impl Row {
    /// The error message, if the configuration was refused or failed.
    pub fn error(&self) -> Option<&str> {
        match &self.outcome {
            Outcome::Invalid(e) | Outcome::Failed(e) => Some(e),
            _ => None,
        }
    }

    /// `ok`, `invalid` (refused input, exit 2 alone) or `failed` (exit 1 alone).
    pub fn status(&self) -> &'static str {
        match self.outcome {
            Outcome::Invalid(_) => "invalid",
            Outcome::Failed(_) => "failed",
            _ => "ok",
        }
    }
}

impl Job {
    /// Compute one configuration (the varied params' values in order): never panics, never fails; a failure is a row.
    pub fn run(&self, values: &[f64]) -> Row {
        let start = Instant::now();
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            self.compute(values)
        }))
        .unwrap_or_else(|_| {
            Err(Error::compute(
                "internal error: the computation panicked (a bug in screwkit; please report it with this file and these params)",
            ))
        });
        let outcome = match outcome {
            Ok(o) => o,
            Err(e) if e.is_input() => Outcome::Invalid(e.to_string()),
            Err(e) => Outcome::Failed(e.to_string()),
        };
        Row {
            values: values.to_vec(),
            outcome,
            time_s: start.elapsed().as_secs_f64(),
        }
    }

    /// The same calls, and the same errors, as `screwkit mobility` and `screwkit solve`.
    fn compute(&self, values: &[f64]) -> Result<Outcome, Error> {
        let mut overrides = self.fixed.clone();
        overrides.extend(self.names.iter().zip(values).map(|(n, &v)| ParamOverride {
            name: n.clone(),
            value: number(v),
        }));
        let m = resolve(&self.source, &overrides)?;
        let topology = Topology::new(&m);
        let source = &self.source;
        match self.task {
            Task::Mobility => {
                let mut mobility = Mobility::at_reference(
                    &m,
                    &topology,
                    self.tolerance,
                    screwkit_kinematics::Par::Seq,
                )
                .map_err(|e| kinematics_error(e, source))?;
                mobility.singular_values = Vec::new();
                let finite = if self.finite {
                    let f: FiniteMobility =
                        screwkit_kinematics::singular::at_reference(&m, &topology, self.tolerance)
                            .map_err(|e| kinematics_error(e, source))?;
                    Some(Finite {
                        finite: f.finite,
                        singular: f.singular,
                        idle_freedoms: f.idle_freedoms,
                    })
                } else {
                    None
                };
                Ok(Outcome::Mobility {
                    mobility: Box::new(mobility),
                    finite,
                })
            }
            Task::Solve => {
                let mut k =
                    Kinematics::new(&m, &topology).map_err(|e| kinematics_error(e, source))?;
                crate::solve::choose_inputs(&mut k, &self.input, &self.sets, source)?;
                let targets = crate::solve::per_input(&k, &self.sets, "--set", source)?;
                let start = Instant::now();
                let c = k
                    .position(&k.reference(), &targets)
                    .map_err(|e| kinematics_error(e, source))?;
                Ok(Outcome::Solve {
                    residual: c.residual,
                    iterations: c.iterations,
                    steps: c.steps,
                    solve_s: start.elapsed().as_secs_f64(),
                })
            }
        }
    }
}

/// Compute every configuration on `jobs` workers and return the rows in sweep order.
///
/// Each worker is a one-thread rayon pool that takes the next configuration in sweep order
/// until none is left. One thread per pool, not one pool of `jobs` threads: the solvers run
/// with their options' `par` (`Par::Seq` by default), and a `Par::rayon(0)` there would split a
/// factorisation across the threads of the pool it runs in, making the last digits depend on
/// `--jobs`. This way the parallelism is across configurations only and every configuration's
/// numbers are what `--jobs 1` gives, whatever the options say. The calling
/// thread collects the rows (in whatever order they finish) and calls `done` with the number
/// of rows finished after each one (for a progress bar).
pub fn run_all(
    job: &Arc<Job>,
    configs: Vec<Vec<f64>>,
    jobs: usize,
    mut done: impl FnMut(usize),
) -> Result<Vec<Row>, Error> {
    let total = configs.len();
    let pools = (0..jobs)
        .map(|i| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(1)
                .thread_name(move |_| format!("sweep-{i}"))
                // As much stack as the main thread has: a configuration runs the same code.
                .stack_size(8 << 20)
                .build()
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| Error::compute(format!("cannot start the worker threads: {e}")))?;
    let shared = Arc::new((configs, AtomicUsize::new(0)));
    let (tx, rx) = std::sync::mpsc::channel::<(usize, Row)>();
    for pool in &pools {
        let (job, shared, tx) = (Arc::clone(job), Arc::clone(&shared), tx.clone());
        pool.spawn(move || {
            let (configs, next) = &*shared;
            loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(values) = configs.get(i) else { break };
                if tx.send((i, job.run(values))).is_err() {
                    break;
                }
            }
        });
    }
    drop(tx);
    let mut rows: Vec<Option<Row>> = (0..total).map(|_| None).collect();
    let mut finished = 0;
    for (i, row) in rx {
        rows[i] = Some(row);
        finished += 1;
        done(finished);
    }
    drop(pools);
    rows.into_iter()
        .collect::<Option<Vec<Row>>>()
        .ok_or_else(|| {
            Error::compute("internal error: a worker stopped before its configuration was done")
        })
}

/// `"s"` unless `n` is 1, for messages.
pub fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}
