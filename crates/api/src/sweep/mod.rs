//! `sweep`: one task (mobility or a position solve) over a grid of param values.
//!
//! The configurations are computed in parallel on workers (each a one-thread rayon pool, see
//! [`run::run_all`]), one configuration per worker at a time; the rows are collected in sweep
//! order, so the output does not depend on which worker finishes first. A configuration that
//! fails becomes a row with its message, and the sweep goes on. Everything the user gave is
//! checked before anything is computed ([`Plan::new`]).
//!
//! Owns the grid ([`grid`]), the runner ([`run`]) and the outputs ([`output`]). Not: reading
//! the file (the caller gives its text), progress bars, where the output is written.

pub mod grid;
pub mod output;
pub mod run;

pub use grid::{Axis, MAX_CONFIGURATIONS, Values, Vary, parse_vary};
pub use output::Sweep;
pub use run::{Job, Outcome, Row, Task, run_all};

use crate::Error;
use crate::load::resolve;
use screwkit_graph::{ParamOverride, Source};
use std::sync::Arc;

/// A sweep as the command line (and the Python package, with the same texts) asks for it.
#[derive(Debug, Clone)]
pub struct Request {
    /// `NAME=FROM..TO[:COUNT|/STEP]` or `NAME=V1,V2,…` per varied param.
    pub vary: Vec<String>,
    /// What each configuration computes.
    pub task: Task,
    /// `NAME=VALUE` params held fixed.
    pub params: Vec<String>,
    /// Task solve: `J=V` per input.
    pub set: Vec<String>,
    /// Task solve: the inputs (empty: the file's `[input]`).
    pub input: Vec<String>,
    /// Task mobility: the relative rank tolerance (None: the default).
    pub tolerance: Option<f64>,
    /// Task mobility: also the finite mobility.
    pub finite: bool,
}

impl Request {
    /// Check everything given, in the order the user reads it (the ranges, the options of
    /// the task, the values), then read the file with `source` and plan the sweep.
    pub fn plan(&self, source: impl FnOnce() -> Result<Source, Error>) -> Result<Plan, Error> {
        let varies = self
            .vary
            .iter()
            .map(|v| parse_vary(v))
            .collect::<Result<Vec<_>, _>>()?;
        check_task_options(
            self.task,
            !self.set.is_empty(),
            !self.input.is_empty(),
            self.tolerance.is_some(),
            self.finite,
        )?;
        let tolerance = self
            .tolerance
            .unwrap_or(screwkit_kinematics::DEFAULT_RANK_TOLERANCE);
        crate::load::check_tolerance(tolerance)?;
        let sets = self
            .set
            .iter()
            .map(|s| crate::solve::assignment(s, "--set"))
            .collect::<Result<Vec<_>, _>>()?;
        let fixed = crate::load::param_overrides(&self.params)?;
        let settings = Settings {
            task: self.task,
            tolerance,
            finite: self.finite,
            sets,
            input: self.input.clone(),
        };
        Plan::new(source()?, fixed, &varies, settings)
    }
}

/// The options that belong to the other task, refused rather than ignored.
pub fn check_task_options(
    task: Task,
    set: bool,
    input: bool,
    tolerance: bool,
    finite: bool,
) -> Result<(), Error> {
    let misplaced = match task {
        Task::Mobility if set => Some("--set"),
        Task::Mobility if input => Some("--input"),
        Task::Solve if tolerance => Some("--tolerance"),
        Task::Solve if finite => Some("--finite"),
        _ => None,
    };
    match misplaced {
        Some(flag) => {
            let (belongs, task) = match flag {
                "--set" | "--input" => ("--task solve", "mobility"),
                _ => ("--task mobility", "solve"),
            };
            Err(Error::input(
                format!("{flag} belongs to {belongs}, not to --task {task}"),
                "see `screwkit sweep --help` for what each task takes",
            ))
        }
        None => Ok(()),
    }
}

/// A checked sweep: the job every configuration shares, the axes and the configurations.
pub struct Plan {
    /// The mechanism's name (of the file with the fixed params).
    pub mechanism: String,
    /// What every configuration shares.
    pub job: Arc<Job>,
    /// The varied params and their values.
    pub axes: Vec<Axis>,
    /// Every configuration's values, in sweep order (the first axis changing slowest).
    pub configs: Vec<Vec<f64>>,
}

/// What a sweep computes besides its grid.
#[derive(Debug, Clone)]
pub struct Settings {
    /// What each configuration computes.
    pub task: Task,
    /// Task mobility: the relative rank tolerance (checked by the caller).
    pub tolerance: f64,
    /// Task mobility: also the finite mobility.
    pub finite: bool,
    /// Task solve: the inputs' values, and the inputs (empty: the file's `[input]`).
    pub sets: Vec<(String, f64)>,
    /// Task solve: the inputs (empty: the file's `[input]`).
    pub input: Vec<String>,
}

impl Plan {
    /// Check the varied params against the file with its `fixed` params (which must load: it
    /// names the params that can be varied) and build every configuration.
    pub fn new(
        source: Source,
        fixed: Vec<ParamOverride>,
        varies: &[Vary],
        settings: Settings,
    ) -> Result<Plan, Error> {
        let base = resolve(&source, &fixed)?;
        let axes = grid::axes(varies, &base, &fixed, &source)?;
        let configs = grid::configurations(&axes);
        let job = Job {
            source,
            fixed,
            names: axes.iter().map(|x| x.name.clone()).collect(),
            task: settings.task,
            tolerance: settings.tolerance,
            finite: settings.finite,
            sets: settings.sets,
            input: settings.input,
        };
        Ok(Plan {
            mechanism: base.name.clone(),
            job: Arc::new(job),
            axes,
            configs,
        })
    }

    /// The workers to use for at most `jobs` (None: one per core), one at least, no more than
    /// there are configurations.
    pub fn workers(&self, jobs: Option<usize>) -> usize {
        jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
            .min(self.configs.len())
            .max(1)
    }

    /// Compute every configuration on `workers` threads; `done` is called with the number of
    /// rows finished after each one.
    pub fn run(&self, workers: usize, done: impl FnMut(usize)) -> Result<Vec<Row>, Error> {
        run_all(&self.job, self.configs.clone(), workers, done)
    }

    /// The outputs of these rows.
    pub fn output<'a>(&'a self, rows: &'a [Row]) -> Sweep<'a> {
        Sweep {
            mechanism: &self.mechanism,
            job: &self.job,
            axes: &self.axes,
            rows,
        }
    }
}
