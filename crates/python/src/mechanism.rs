//! `screwkit.load` and `Mechanism`: a resolved graph file and the commands on it.
//!
//! Owns the Python signatures of `load`, `mobility`, `solve`, `simulate` and `loops_text`, and
//! the summary table for Jupyter. Each call is a call of `screwkit_api::Mechanism`, the Rust
//! face the CLI's commands use too, with the GIL released while it computes.

use crate::convert::{assignments, guarded, py_err, to_python, value_text};
use crate::results::{Solution, Trajectory};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use screwkit_api::solve::assignment;
use screwkit_api::{Error, SolveRequest};
use screwkit_kinematics::{DEFAULT_RANK_TOLERANCE, Kinematics, TrajectorySpec};
use std::sync::Arc;

/// A mechanism read from a graph file with its params resolved (`screwkit_api::Mechanism`).
#[pyclass(module = "screwkit", frozen)]
pub struct Mechanism {
    inner: screwkit_api::Mechanism,
}

/// `screwkit.load(path, params=None, closures=None)`: read and resolve a graph file, or a URDF
/// (its loops in the `closures` file) or MJCF model imported as `screwkit import` does;
/// `params` overrides its `[params]` (values numbers or expressions with units,
/// `{"theta": "60 deg"}`). What an import leaves out or merges is in `Mechanism.notes`.
#[pyfunction]
#[pyo3(signature = (path, params=None, closures=None))]
pub fn load(
    py: Python<'_>,
    path: std::path::PathBuf,
    params: Option<&Bound<'_, PyDict>>,
    closures: Option<std::path::PathBuf>,
) -> PyResult<Mechanism> {
    let overrides = assignments(params, "params")?;
    let file = path.display().to_string();
    py.detach(|| {
        guarded(|| screwkit_api::Mechanism::load_with(&path, &overrides, closures.as_deref()))
    })
    .map(|inner| Mechanism { inner })
    .map_err(|e| py_err(py, &e, Some(&file)))
}

impl Mechanism {
    fn err(&self, py: Python<'_>, e: &Error) -> PyErr {
        py_err(py, e, Some(&self.inner.source().name))
    }

    fn kinematics(&self) -> Result<Arc<Kinematics>, Error> {
        guarded(|| self.inner.kinematics())
    }

    fn labels(
        &self,
        py: Python<'_>,
        which: impl Fn(&Kinematics) -> Vec<String>,
    ) -> PyResult<Vec<String>> {
        let k = self.kinematics().map_err(|e| self.err(py, &e))?;
        Ok(which(&k))
    }
}

/// `J=V` assignments of a Python dict, parsed as the CLI parses `flag`'s.
fn values(
    d: Option<&Bound<'_, PyDict>>,
    flag: &str,
) -> PyResult<Result<Vec<(String, f64)>, Error>> {
    let texts = assignments(d, flag.trim_start_matches('-'))?;
    Ok(texts.iter().map(|t| assignment(t, flag)).collect())
}

#[pymethods]
impl Mechanism {
    /// The mechanism's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.graph().name.clone()
    }

    /// The file it was read from, as given.
    #[getter]
    fn path(&self) -> String {
        self.inner.source().name.clone()
    }

    /// What the import of a URDF or MJCF model left out or merged (the CLI's `note:` lines);
    /// empty for a graph file.
    #[getter]
    fn notes(&self) -> Vec<String> {
        self.inner.notes().to_vec()
    }

    /// Every freedom's label, in the order of the q/qd/qdd arrays.
    #[getter]
    fn freedoms(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        self.labels(py, |k| {
            k.model.freedoms.iter().map(|f| f.label.clone()).collect()
        })
    }

    /// The named points' ids.
    #[getter]
    fn points(&self) -> Vec<String> {
        self.inner
            .graph()
            .points
            .iter()
            .map(|p| p.id.clone())
            .collect()
    }

    /// The input freedoms of the file's `[input]`.
    #[getter]
    fn inputs(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        self.labels(py, |k| {
            k.inputs
                .iter()
                .map(|&f| k.model.freedoms[f].label.clone())
                .collect()
        })
    }

    /// The params with their resolved values.
    #[getter]
    fn params(&self) -> Vec<(String, f64)> {
        self.inner
            .graph()
            .params
            .iter()
            .map(|p| (p.name.clone(), p.value))
            .collect()
    }

    /// The loop-closure equations, as `screwkit loops` prints them.
    fn loops_text(&self) -> String {
        self.inner.loop_closure().to_text()
    }

    /// The mobility at the reference configuration: the dict of `screwkit mobility --json`.
    #[pyo3(signature = (tolerance=DEFAULT_RANK_TOLERANCE))]
    fn mobility<'py>(&self, py: Python<'py>, tolerance: f64) -> PyResult<Bound<'py, PyAny>> {
        let doc = py
            .detach(|| guarded(|| Ok(self.inner.mobility(tolerance)?.to_json())))
            .map_err(|e| self.err(py, &e))?;
        to_python(py, &doc)
    }

    /// Position, velocity and acceleration: `set`, `rate`, `accel` map input joints to values
    /// (numbers in SI units or expressions, `"90 deg"`); `input` names the inputs (default: the
    /// file's `[input]`, else the joints set).
    ///
    /// `sensitivity` names params to differentiate in (exactly, with dual numbers): the
    /// solution's `sensitivity(param)` and `to_dict()["sensitivities"]`, as `solve
    /// --sensitivity`. At a singular reference, `branch` (numbered from 1 as `mobility()`'s
    /// `branch_list`) is the motion branch to leave along, as `solve --branch`.
    ///
    /// `dynamics=True` adds the inverse dynamics, as `solve --dynamics`: the solution's
    /// `dynamics` (the drive forces `tau`, `kinetic`, `potential`, `power`, every joint's
    /// wrench under `reactions` and the rank decision under `reactions_rank`) and the same
    /// fields in `to_dict()`. A file without mass properties raises `GraphError`.
    #[pyo3(signature = (set=None, rate=None, accel=None, input=None, sensitivity=None, branch=None, dynamics=false))]
    #[allow(clippy::too_many_arguments)]
    fn solve(
        &self,
        py: Python<'_>,
        set: Option<&Bound<'_, PyDict>>,
        rate: Option<&Bound<'_, PyDict>>,
        accel: Option<&Bound<'_, PyDict>>,
        input: Option<Vec<String>>,
        sensitivity: Option<Vec<String>>,
        branch: Option<usize>,
        dynamics: bool,
    ) -> PyResult<Solution> {
        let sets = values(set, "--set")?;
        let rates = values(rate, "--rate")?;
        let accels = values(accel, "--accel")?;
        let input = input.unwrap_or_default();
        py.detach(|| {
            guarded(|| {
                let request = SolveRequest {
                    set: sets?,
                    rate: rates?,
                    accel: accels?,
                    input,
                    sensitivity: sensitivity.unwrap_or_default(),
                    branch,
                    dynamics,
                };
                let start = std::time::Instant::now();
                let solution = self.inner.solve(&request)?;
                let elapsed = start.elapsed().as_secs_f64();
                Ok(Solution::new(solution, elapsed))
            })
        })
        .map_err(|e| self.err(py, &e))
    }

    /// A driven motion of `input` from `start` to `stop` over `duration` seconds in `steps`
    /// steps along `profile`: the numbers of `screwkit simulate`.
    #[pyo3(signature = (input, start, stop, duration, steps, profile="quintic"))]
    #[allow(clippy::too_many_arguments)]
    fn simulate(
        &self,
        py: Python<'_>,
        input: String,
        start: &Bound<'_, PyAny>,
        stop: &Bound<'_, PyAny>,
        duration: &Bound<'_, PyAny>,
        steps: usize,
        profile: &str,
    ) -> PyResult<Trajectory> {
        use screwkit_api::simulate::{self as sim, DURATION_HELP, VALUE_HELP};
        let texts = (
            value_text(start, "start")?,
            value_text(stop, "stop")?,
            value_text(duration, "duration")?,
        );
        py.detach(|| {
            guarded(|| {
                let from = sim::value(&texts.0, "--from", VALUE_HELP)?;
                let to = sim::value(&texts.1, "--to", VALUE_HELP)?;
                let duration = sim::value(&texts.2, "--duration", DURATION_HELP)?;
                let profile = sim::profile(profile)?;
                sim::check_settings(steps, duration)?;
                let spec = TrajectorySpec {
                    input: input.clone(),
                    from,
                    to,
                    duration,
                    steps,
                    profile,
                };
                let (k, samples) = self.inner.simulate(spec)?;
                Ok(Trajectory::new(&k.model, &samples))
            })
        })
        .map_err(|e| self.err(py, &e))
    }

    fn __repr__(&self) -> String {
        format!(
            "<screwkit.Mechanism {:?} from {:?}: {} bodies, {} joints>",
            self.inner.graph().name,
            self.inner.source().name,
            self.inner.graph().bodies.len(),
            self.inner.graph().joints.len()
        )
    }

    /// A summary table in Jupyter.
    fn _repr_html_(&self, py: Python<'_>) -> PyResult<String> {
        let freedoms = self.freedoms(py).unwrap_or_default();
        let inputs = self.inputs(py).unwrap_or_default();
        let rows = [
            ("file", self.inner.source().name.clone()),
            ("bodies", self.inner.graph().bodies.len().to_string()),
            ("joints", self.inner.graph().joints.len().to_string()),
            ("freedoms", freedoms.join(", ")),
            ("inputs", inputs.join(", ")),
            ("points", self.points().join(", ")),
            (
                "params",
                self.params()
                    .iter()
                    .map(|(n, v)| format!("{n} = {}", screwkit_kinematics::trajectory::short(*v)))
                    .collect::<Vec<_>>()
                    .join(", "),
            ),
        ];
        Ok(crate::results::html_table(&self.inner.graph().name, &rows))
    }
}
