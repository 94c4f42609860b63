//! `screwkit.sweep`: the Rust half. The plan of a sweep from Python arguments, the whole
//! document of `screwkit sweep --format json`, and single configurations for the Dask path in
//! `python/screwkit/__init__.py` (each worker computes rows by index with [`sweep_row`]).

use crate::convert::{assignments, guarded, py_err, to_python, value_text};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use screwkit_api::Error;
use screwkit_api::load::graph_source;
use screwkit_api::sweep::{Plan, Request, Task};

/// `{"units": [6, 12, 18]}` or `{"a": "1.0..2.0:11"}` as the CLI's `--vary` texts.
fn vary_texts(vary: &Bound<'_, PyDict>) -> PyResult<Vec<String>> {
    vary.iter()
        .map(|(k, v)| {
            if !k.is_instance_of::<PyString>() {
                return Err(PyTypeError::new_err("vary: the keys are param names (str)"));
            }
            let name: String = k.extract()?;
            let what = format!("vary[{name}]");
            let spec = if let Ok(list) = v.cast::<PyList>() {
                list.iter()
                    .map(|x| value_text(&x, &what))
                    .collect::<PyResult<Vec<_>>>()?
                    .join(",")
            } else if let Ok(t) = v.cast::<pyo3::types::PyTuple>() {
                t.iter()
                    .map(|x| value_text(&x, &what))
                    .collect::<PyResult<Vec<_>>>()?
                    .join(",")
            } else {
                value_text(&v, &what)?
            };
            Ok(format!("{name}={spec}"))
        })
        .collect()
}

#[allow(clippy::too_many_arguments)]
fn args(
    vary: &Bound<'_, PyDict>,
    task: &str,
    params: Option<&Bound<'_, PyDict>>,
    set: Option<&Bound<'_, PyDict>>,
    input: Option<Vec<String>>,
    tolerance: Option<f64>,
    finite: bool,
) -> PyResult<(Result<Task, Error>, Request)> {
    let request = Request {
        vary: vary_texts(vary)?,
        task: Task::Mobility,
        params: assignments(params, "params")?,
        set: assignments(set, "set")?,
        input: input.unwrap_or_default(),
        tolerance,
        finite,
    };
    Ok((Task::parse(task), request))
}

/// The checks and the plan of `screwkit sweep`, in the CLI's order.
fn plan(path: &std::path::Path, a: &(Result<Task, Error>, Request)) -> Result<Plan, Error> {
    let mut request = a.1.clone();
    request.task = a.0.clone()?;
    // URDF and MJCF models too, as `sk.load` reads them.
    request.plan(|| graph_source(path, None).map(|m| m.source))
}

/// The whole document of `screwkit sweep --format json`, computed on `jobs` threads (default:
/// one per core).
#[pyfunction]
#[pyo3(signature = (path, vary, task="mobility", params=None, set=None, input=None, tolerance=None, finite=false, jobs=None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep_document<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    vary: &Bound<'py, PyDict>,
    task: &str,
    params: Option<&Bound<'py, PyDict>>,
    set: Option<&Bound<'py, PyDict>>,
    input: Option<Vec<String>>,
    tolerance: Option<f64>,
    finite: bool,
    jobs: Option<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    let a = args(vary, task, params, set, input, tolerance, finite)?;
    let file = path.display().to_string();
    let doc = py
        .detach(|| {
            guarded(|| {
                let plan = plan(&path, &a)?;
                let rows = plan.run(plan.workers(jobs), |_| {})?;
                Ok(plan.output(&rows).json())
            })
        })
        .map_err(|e| py_err(py, &e, Some(&file)))?;
    to_python(py, &doc)
}

/// The configurations of a sweep (each a list of the varied params' values), checked as
/// `sweep_document` checks them.
#[pyfunction]
#[pyo3(signature = (path, vary, task="mobility", params=None, set=None, input=None, tolerance=None, finite=false))]
#[allow(clippy::too_many_arguments)]
pub fn sweep_configurations<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    vary: &Bound<'py, PyDict>,
    task: &str,
    params: Option<&Bound<'py, PyDict>>,
    set: Option<&Bound<'py, PyDict>>,
    input: Option<Vec<String>>,
    tolerance: Option<f64>,
    finite: bool,
) -> PyResult<Vec<Vec<f64>>> {
    let a = args(vary, task, params, set, input, tolerance, finite)?;
    let file = path.display().to_string();
    py.detach(|| guarded(|| plan(&path, &a).map(|p| p.configs)))
        .map_err(|e| py_err(py, &e, Some(&file)))
}

/// The row of configuration `index` of a sweep, as in `screwkit sweep --format json`.
#[pyfunction]
#[pyo3(signature = (path, vary, index, task="mobility", params=None, set=None, input=None, tolerance=None, finite=false))]
#[allow(clippy::too_many_arguments)]
pub fn sweep_row<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    vary: &Bound<'py, PyDict>,
    index: usize,
    task: &str,
    params: Option<&Bound<'py, PyDict>>,
    set: Option<&Bound<'py, PyDict>>,
    input: Option<Vec<String>>,
    tolerance: Option<f64>,
    finite: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let a = args(vary, task, params, set, input, tolerance, finite)?;
    let file = path.display().to_string();
    let row = py
        .detach(|| {
            guarded(|| {
                let plan = plan(&path, &a)?;
                let values = plan.configs.get(index).ok_or_else(|| {
                    Error::input(
                        format!("configuration {index} of a sweep of {}", plan.configs.len()),
                        "",
                    )
                })?;
                let row = plan.job.run(values);
                Ok(plan.output(std::slice::from_ref(&row)).row_json(&row))
            })
        })
        .map_err(|e| py_err(py, &e, Some(&file)))?;
    to_python(py, &row)
}
