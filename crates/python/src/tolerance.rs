//! `screwkit.tolerance`: the Rust half. The analysis document (first order, and the Monte Carlo
//! when samples are asked for), and blocks of samples by index for the Dask path in
//! `python/screwkit/__init__.py`, whose gathered results the document then takes instead of
//! computing them — so a run on a cluster gives the local run's document.

use crate::convert::{assignments, guarded, py_err, to_python};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use screwkit_api::Error;
use screwkit_api::load::{param_overrides, read_text, resolve};
use screwkit_api::tolerance::{Request, Tolerance, tolerance_json};

const WHAT: &str = "a graph file (TOML), e.g. graphs/four-bar.toml";

/// One sample's result: the asked points' positions, or why the design could not be solved.
type Sample = Result<Vec<[f64; 3]>, String>;

/// The analysis `path` with `params` overrides asks for.
fn analysis(
    path: &std::path::Path,
    params: &[String],
    request: &Request,
) -> Result<Tolerance, Error> {
    let source = read_text(path, WHAT)?;
    let m = resolve(&source, &param_overrides(params)?)?;
    request.analyse(&m, &source)
}

fn request(
    sigma: &Bound<'_, PyDict>,
    set: Option<&Bound<'_, PyDict>>,
    input: Option<Vec<String>>,
    points: Option<Vec<String>>,
) -> PyResult<Request> {
    Ok(Request {
        sigma: assignments(Some(sigma), "sigma")?,
        set: assignments(set, "set")?,
        input: input.unwrap_or_default(),
        points: points.unwrap_or_default(),
    })
}

/// A sample as Python: a list of `[x, y, z]` per point, or the error's text.
fn sample_to_python<'py>(py: Python<'py>, s: &Sample) -> PyResult<Bound<'py, PyAny>> {
    use pyo3::IntoPyObjectExt;
    match s {
        Ok(points) => points.clone().into_bound_py_any(py),
        Err(why) => why.into_bound_py_any(py),
    }
}

fn sample_from_python(x: &Bound<'_, PyAny>) -> PyResult<Sample> {
    if x.is_instance_of::<PyString>() {
        return Ok(Err(x.extract()?));
    }
    x.extract::<Vec<[f64; 3]>>().map(Ok).map_err(|_| {
        PyTypeError::new_err(
            "results: each item is a sample from tolerance_samples (a list of [x, y, z] or an error text)",
        )
    })
}

/// The document of `screwkit tolerance --json`. With `samples`, the Monte Carlo too: computed
/// here on `jobs` threads, or taken from `results` (samples 0..samples of `seed`, in order, as
/// `tolerance_samples` returns them).
#[pyfunction]
#[pyo3(signature = (path, sigma, points=None, set=None, input=None, params=None, samples=0, seed=1, jobs=None, results=None))]
#[allow(clippy::too_many_arguments)]
pub fn tolerance_document<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    sigma: &Bound<'py, PyDict>,
    points: Option<Vec<String>>,
    set: Option<&Bound<'py, PyDict>>,
    input: Option<Vec<String>>,
    params: Option<&Bound<'py, PyDict>>,
    samples: u64,
    seed: u64,
    jobs: Option<usize>,
    results: Option<&Bound<'py, PyList>>,
) -> PyResult<Bound<'py, PyAny>> {
    let req = request(sigma, set, input, points)?;
    let params = assignments(params, "params")?;
    let given = results
        .map(|r| {
            r.iter()
                .map(|x| sample_from_python(&x))
                .collect::<PyResult<Vec<_>>>()
        })
        .transpose()?;
    let file = path.display().to_string();
    let doc = py
        .detach(|| {
            guarded(|| {
                let t = analysis(&path, &params, &req)?;
                let mc = match given {
                    Some(r) if r.len() as u64 != samples => {
                        return Err(Error::input(
                            format!("results has {} samples, and samples is {samples}", r.len()),
                            "pass the samples 0..samples of tolerance_samples, gathered in order",
                        ));
                    }
                    Some(r) => Some(t.statistics(seed, &r)),
                    None if samples > 0 => {
                        let workers = jobs.unwrap_or_else(|| {
                            std::thread::available_parallelism().map_or(1, |n| n.get())
                        });
                        Some(t.statistics(seed, &t.samples(seed, 0..samples, workers)))
                    }
                    None => None,
                };
                Ok(tolerance_json(&t, mc.as_ref()))
            })
        })
        .map_err(|e| py_err(py, &e, Some(&file)))?;
    to_python(py, &doc)
}

/// Samples `start..end` of `seed` (one thread): for the workers of a Dask cluster.
#[pyfunction]
#[pyo3(signature = (path, sigma, start, end, points=None, set=None, input=None, params=None, seed=1))]
#[allow(clippy::too_many_arguments)]
pub fn tolerance_samples<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    sigma: &Bound<'py, PyDict>,
    start: u64,
    end: u64,
    points: Option<Vec<String>>,
    set: Option<&Bound<'py, PyDict>>,
    input: Option<Vec<String>>,
    params: Option<&Bound<'py, PyDict>>,
    seed: u64,
) -> PyResult<Bound<'py, PyList>> {
    let req = request(sigma, set, input, points)?;
    let params = assignments(params, "params")?;
    let file = path.display().to_string();
    let out = py
        .detach(|| {
            guarded(|| {
                let t = analysis(&path, &params, &req)?;
                Ok(t.samples(seed, start..end.max(start), 1))
            })
        })
        .map_err(|e| py_err(py, &e, Some(&file)))?;
    let items = out
        .iter()
        .map(|s| sample_to_python(py, s))
        .collect::<PyResult<Vec<_>>>()?;
    PyList::new(py, items)
}
