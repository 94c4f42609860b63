//! `screwkit.load` and `Mechanism`: a resolved graph file and the commands on it.
//!
//! Owns the Python signatures of `load`, `mobility`, `solve`, `simulate` and `loops_text`, and
//! the summary table for Jupyter. Each call goes through `screwkit_api` exactly as the CLI's
//! command does, with the GIL released while it computes.

use crate::convert::{assignments, guarded, py_err, to_python, value_text};
use crate::results::{Solution, Trajectory};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use screwkit_api::Error;
use screwkit_api::load::{
    check_tolerance, graph_source, kinematics_error, param_overrides, resolve,
};
use screwkit_api::solve::{assignment, choose_inputs, per_input};
use screwkit_graph::{LoopClosure, Source, Topology};
use screwkit_kinematics::{DEFAULT_RANK_TOLERANCE, Kinematics, TrajectorySpec};
use std::sync::{Arc, OnceLock};

/// A mechanism read from a graph file with its params resolved.
#[pyclass(module = "screwkit", frozen)]
pub struct Mechanism {
    source: Source,
    /// What the import of a URDF or MJCF model left out or merged.
    notes: Vec<String>,
    mechanism: screwkit_graph::Mechanism,
    /// Built on first use: mobility needs none.
    kinematics: OnceLock<Result<Arc<Kinematics>, Error>>,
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
        guarded(|| {
            let model = graph_source(&path, closures.as_deref())?;
            let overrides = param_overrides(&overrides)?;
            let mechanism = resolve(&model.source, &overrides)?;
            Ok((model, mechanism))
        })
    })
    .map(|(model, mechanism)| Mechanism {
        source: model.source,
        notes: model.notes,
        mechanism,
        kinematics: OnceLock::new(),
    })
    .map_err(|e| py_err(py, &e, Some(&file)))
}

impl Mechanism {
    fn err(&self, py: Python<'_>, e: &Error) -> PyErr {
        py_err(py, e, Some(&self.source.name))
    }

    fn kinematics(&self) -> Result<Arc<Kinematics>, Error> {
        self.kinematics
            .get_or_init(|| {
                guarded(|| {
                    let topology = Topology::new(&self.mechanism);
                    Kinematics::new(&self.mechanism, &topology)
                        .map(Arc::new)
                        .map_err(|e| kinematics_error(e, &self.source))
                })
            })
            .clone()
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
        self.mechanism.name.clone()
    }

    /// The file it was read from, as given.
    #[getter]
    fn path(&self) -> String {
        self.source.name.clone()
    }

    /// What the import of a URDF or MJCF model left out or merged (the CLI's `note:` lines);
    /// empty for a graph file.
    #[getter]
    fn notes(&self) -> Vec<String> {
        self.notes.clone()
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
        self.mechanism.points.iter().map(|p| p.id.clone()).collect()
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
        self.mechanism
            .params
            .iter()
            .map(|p| (p.name.clone(), p.value))
            .collect()
    }

    /// The loop-closure equations, as `screwkit loops` prints them.
    fn loops_text(&self) -> String {
        let topology = Topology::new(&self.mechanism);
        LoopClosure::new(&self.mechanism, &topology).to_text()
    }

    /// The mobility at the reference configuration: the dict of `screwkit mobility --json`.
    #[pyo3(signature = (tolerance=DEFAULT_RANK_TOLERANCE))]
    fn mobility<'py>(&self, py: Python<'py>, tolerance: f64) -> PyResult<Bound<'py, PyAny>> {
        let doc = py
            .detach(|| {
                guarded(|| {
                    check_tolerance(tolerance)?;
                    let a = screwkit_api::MobilityAnalysis::at_reference(
                        &self.mechanism,
                        tolerance,
                        &self.source,
                    )?;
                    Ok(a.to_json())
                })
            })
            .map_err(|e| self.err(py, &e))?;
        to_python(py, &doc)
    }

    /// Position, velocity and acceleration: `set`, `rate`, `accel` map input joints to values
    /// (numbers in SI units or expressions, `"90 deg"`); `input` names the inputs (default: the
    /// file's `[input]`, else the joints set).
    #[pyo3(signature = (set=None, rate=None, accel=None, input=None))]
    fn solve(
        &self,
        py: Python<'_>,
        set: Option<&Bound<'_, PyDict>>,
        rate: Option<&Bound<'_, PyDict>>,
        accel: Option<&Bound<'_, PyDict>>,
        input: Option<Vec<String>>,
    ) -> PyResult<Solution> {
        let sets = values(set, "--set")?;
        let rates = values(rate, "--rate")?;
        let accels = values(accel, "--accel")?;
        let input = input.unwrap_or_default();
        py.detach(|| {
            guarded(|| {
                let (sets, rates, accels) = (sets?, rates?, accels?);
                let mut k = self.kinematics()?;
                if !input.is_empty() || k.inputs.is_empty() {
                    let mut chosen = (*k).clone();
                    choose_inputs(&mut chosen, &input, &sets, &self.source)?;
                    k = Arc::new(chosen);
                }
                let targets = per_input(&k, &sets, "--set", &self.source)?;
                let input_rates = per_input(&k, &rates, "--rate", &self.source)?;
                let input_accels = per_input(&k, &accels, "--accel", &self.source)?;
                let start = std::time::Instant::now();
                let solved = screwkit_api::solve::solve(
                    &k,
                    &targets,
                    &input_rates,
                    &input_accels,
                    &self.source,
                )?;
                let elapsed = start.elapsed().as_secs_f64();
                Ok(Solution::new(k, solved, elapsed))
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
                let k = self.kinematics()?;
                let spec = TrajectorySpec {
                    input: input.clone(),
                    from,
                    to,
                    duration,
                    steps,
                    profile,
                };
                let traj = screwkit_kinematics::Trajectory::new(&k, spec)
                    .map_err(|e| sim::invalid(e, &self.source, &input))?;
                let samples = traj.run(|_| {}).map_err(|e| {
                    sim::stopped(&e, &traj, &self.source, "no trajectory was returned")
                })?;
                Ok(Trajectory::new(&traj.kinematics().model, &samples))
            })
        })
        .map_err(|e| self.err(py, &e))
    }

    fn __repr__(&self) -> String {
        format!(
            "<screwkit.Mechanism {:?} from {:?}: {} bodies, {} joints>",
            self.mechanism.name,
            self.source.name,
            self.mechanism.bodies.len(),
            self.mechanism.joints.len()
        )
    }

    /// A summary table in Jupyter.
    fn _repr_html_(&self, py: Python<'_>) -> PyResult<String> {
        let freedoms = self.freedoms(py).unwrap_or_default();
        let inputs = self.inputs(py).unwrap_or_default();
        let rows = [
            ("file", self.source.name.clone()),
            ("bodies", self.mechanism.bodies.len().to_string()),
            ("joints", self.mechanism.joints.len().to_string()),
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
        Ok(crate::results::html_table(&self.mechanism.name, &rows))
    }
}
