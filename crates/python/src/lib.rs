//! The Python module `screwkit._screwkit` (re-exported as `screwkit`): the library crates
//! through PyO3, with numpy arrays and Python exceptions.
//!
//! Owns the conversions at the Python edge only — Python values to the `J=V` values and param
//! overrides the commands take, results to numpy arrays and dicts, [`screwkit_api::Error`] to
//! `GraphError` / `KinematicsError` with the CLI's message, panics to `KinematicsError`. Every
//! number and every document comes from `screwkit_api` (the same calls as the CLI's); nothing
//! is computed here. The pure-Python part (`python/screwkit/__init__.py`) adds the Dask path of
//! `sweep`.

#![deny(missing_docs)]

mod convert;
mod mechanism;
mod results;
mod sweep;
mod tolerance;

use pyo3::prelude::*;

pyo3::create_exception!(
    screwkit,
    GraphError,
    pyo3::exceptions::PyValueError,
    "A bad graph file or a bad parameter: `path`, `line`, `column` (None where unknown), `help`, and the CLI's message."
);
pyo3::create_exception!(
    screwkit,
    KinematicsError,
    pyo3::exceptions::PyRuntimeError,
    "A computation that failed (singular configuration, no assembly, ...), with the CLI's message."
);

#[pymodule]
fn _screwkit(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("GraphError", py.get_type::<GraphError>())?;
    m.add("KinematicsError", py.get_type::<KinematicsError>())?;
    m.add_class::<mechanism::Mechanism>()?;
    m.add_class::<results::Solution>()?;
    m.add_class::<results::Trajectory>()?;
    m.add_function(wrap_pyfunction!(mechanism::load, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_document, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_configurations, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_row, m)?)?;
    m.add_function(wrap_pyfunction!(tolerance::tolerance_document, m)?)?;
    m.add_function(wrap_pyfunction!(tolerance::tolerance_samples, m)?)?;
    Ok(())
}
