//! `Solution` and `Trajectory`: results as numpy arrays, and as the CLI's documents.
//!
//! Owns the array shapes (q/qd/qdd in the order of `Mechanism.freedoms`, points as (3,) or
//! (steps+1, 3)) and the HTML summaries. The numbers are the library's, copied once.

use crate::convert::to_python;
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyKeyError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use screwkit_api::dynamics::SolvedDynamics;
use screwkit_api::simulate::{header, row};
use screwkit_api::solve::{SolveDocument, Solved, sensitivity_documents};
use screwkit_kinematics::model::KinematicModel;
use screwkit_kinematics::{Kinematics, Sample, Sensitivity};
use std::sync::Arc;

/// One solved configuration.
#[pyclass(module = "screwkit", frozen)]
pub struct Solution {
    kinematics: Arc<Kinematics>,
    solved: Solved,
    sensitivities: Vec<Sensitivity>,
    dynamics: Option<SolvedDynamics>,
    /// Seconds spent in the Rust position and motion solve.
    #[pyo3(get)]
    elapsed_s: f64,
}

impl Solution {
    pub fn new(solution: screwkit_api::Solution, elapsed_s: f64) -> Self {
        Solution {
            kinematics: solution.kinematics,
            solved: solution.solved,
            sensitivities: solution.sensitivities,
            dynamics: solution.dynamics,
            elapsed_s,
        }
    }

    fn point_index(&self, id: &str) -> PyResult<usize> {
        self.kinematics
            .model
            .point_ids
            .iter()
            .position(|p| p == id)
            .ok_or_else(|| {
                PyKeyError::new_err(format!(
                    "no point `{id}` (points: {})",
                    self.kinematics.model.point_ids.join(", ")
                ))
            })
    }
}

#[pymethods]
impl Solution {
    /// Joint values, shape (len(freedoms),).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.solved.state.q)
    }

    /// Joint rates.
    #[getter]
    fn qd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.solved.state.qd)
    }

    /// Joint accelerations.
    #[getter]
    fn qdd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.solved.state.qdd)
    }

    /// The exact derivatives with respect to `param` (one of those `solve(sensitivity=...)`
    /// named): `{"dependents", "joints", "points"}` as in `solve --json --sensitivity`.
    fn sensitivity<'py>(&self, py: Python<'py>, param: &str) -> PyResult<Bound<'py, PyAny>> {
        let Some(s) = self.sensitivities.iter().find(|s| s.param == param) else {
            let asked: Vec<&str> = self
                .sensitivities
                .iter()
                .map(|s| s.param.as_str())
                .collect();
            return Err(PyKeyError::new_err(format!(
                "no sensitivity to `{param}` (asked for: {}); name it in solve(sensitivity=[...])",
                if asked.is_empty() {
                    "none".to_string()
                } else {
                    asked.join(", ")
                }
            )));
        };
        let doc = serde_json::to_value(sensitivity_documents(
            &self.kinematics,
            std::slice::from_ref(s),
        ))
        .expect("a sensitivity document serialises");
        to_python(py, &doc[param])
    }

    /// The closure residual of the configuration.
    #[getter]
    fn residual(&self) -> f64 {
        self.solved.config.residual
    }

    /// A point's position, velocity and acceleration (ground frame), each of shape (3,).
    fn point<'py>(&self, py: Python<'py>, id: &str) -> PyResult<Bound<'py, PyDict>> {
        let p = &self.solved.state.points[self.point_index(id)?];
        let d = PyDict::new(py);
        d.set_item("position", PyArray1::from_slice(py, p.position.as_slice()))?;
        d.set_item("velocity", PyArray1::from_slice(py, p.velocity.as_slice()))?;
        d.set_item(
            "acceleration",
            PyArray1::from_slice(py, p.acceleration.as_slice()),
        )?;
        Ok(d)
    }

    /// The document `screwkit solve --json` prints (with `--dynamics` when
    /// `solve(dynamics=True)`).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let doc = SolveDocument::new(
            &self.kinematics,
            &self.solved,
            &self.sensitivities,
            self.dynamics.as_ref(),
        );
        to_python(py, &doc.to_value())
    }

    /// The inverse dynamics of `solve(dynamics=True)`, else None: a dict with the drive forces
    /// `tau` (by input), `kinetic` and `potential` (J), `power` (W), `reactions` (every
    /// joint's wrench on its second body: `force`, `moment`, `at`, `determinate`, `method` —
    /// `exact`, `compliant` or `minimum_norm`) and `reactions_rank`, the fields `solve
    /// --dynamics --json` adds.
    #[getter]
    fn dynamics<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        let Some(d) = &self.dynamics else {
            return Ok(None);
        };
        let doc = serde_json::to_value(d.document(&self.kinematics))
            .expect("a dynamics document serialises");
        to_python(py, &doc).map(Some)
    }

    fn __repr__(&self) -> String {
        format!(
            "<screwkit.Solution of {:?}: residual {:.1e}>",
            self.kinematics.model.name, self.solved.config.residual
        )
    }

    fn _repr_html_(&self) -> String {
        let model = &self.kinematics.model;
        let s = &self.solved.state;
        let mut rows: Vec<(&str, String)> = Vec::new();
        let labels: Vec<String> = model
            .freedoms
            .iter()
            .enumerate()
            .map(|(f, fr)| {
                format!(
                    "{}: q {:.6}, qd {:.6}, qdd {:.6}",
                    fr.label, s.q[f], s.qd[f], s.qdd[f]
                )
            })
            .collect();
        rows.push(("residual", format!("{:.1e}", self.solved.config.residual)));
        rows.push(("joints", labels.join("<br>")));
        let points: Vec<String> = model
            .point_ids
            .iter()
            .zip(&s.points)
            .map(|(id, p)| {
                format!(
                    "{id}: ({:.6}, {:.6}, {:.6})",
                    p.position.x, p.position.y, p.position.z
                )
            })
            .collect();
        rows.push(("points", points.join("<br>")));
        html_table(&model.name, &rows)
    }
}

/// A sampled driven motion.
#[pyclass(module = "screwkit", frozen)]
pub struct Trajectory {
    freedoms: Vec<String>,
    point_ids: Vec<String>,
    t: Vec<f64>,
    /// Row-major (samples × freedoms).
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    /// Per point: row-major (samples × 3) position, velocity, acceleration.
    points: Vec<[Vec<f64>; 3]>,
    csv: String,
}

impl Trajectory {
    pub fn new(model: &KinematicModel, samples: &[Sample]) -> Self {
        let freedoms: Vec<String> = model.freedoms.iter().map(|f| f.label.clone()).collect();
        let mut csv = header(
            freedoms.iter().map(String::as_str),
            model.point_ids.iter().map(String::as_str),
        );
        let mut tr = Trajectory {
            freedoms,
            point_ids: model.point_ids.clone(),
            t: Vec::with_capacity(samples.len()),
            q: Vec::new(),
            qd: Vec::new(),
            qdd: Vec::new(),
            points: vec![[Vec::new(), Vec::new(), Vec::new()]; model.point_ids.len()],
            csv: String::new(),
        };
        for s in samples {
            row(&mut csv, s);
            tr.t.push(s.t);
            tr.q.extend_from_slice(&s.state.q);
            tr.qd.extend_from_slice(&s.state.qd);
            tr.qdd.extend_from_slice(&s.state.qdd);
            for (p, m) in tr.points.iter_mut().zip(&s.state.points) {
                p[0].extend_from_slice(m.position.as_slice());
                p[1].extend_from_slice(m.velocity.as_slice());
                p[2].extend_from_slice(m.acceleration.as_slice());
            }
        }
        tr.csv = csv;
        tr
    }

    fn matrix<'py>(&self, py: Python<'py>, data: &[f64], cols: usize) -> Bound<'py, PyArray2<f64>> {
        let a = Array2::from_shape_vec((self.t.len(), cols), data.to_vec())
            .expect("rows × cols values");
        PyArray2::from_owned_array(py, a)
    }
}

#[pymethods]
impl Trajectory {
    /// Sample times, shape (steps+1,).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.t)
    }

    /// Joint values, shape (steps+1, len(freedoms)).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.matrix(py, &self.q, self.freedoms.len())
    }

    #[getter]
    fn qd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.matrix(py, &self.qd, self.freedoms.len())
    }

    #[getter]
    fn qdd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.matrix(py, &self.qdd, self.freedoms.len())
    }

    /// The freedoms' labels, the columns of q/qd/qdd.
    #[getter]
    fn freedoms(&self) -> Vec<String> {
        self.freedoms.clone()
    }

    /// A point's position, velocity and acceleration, each of shape (steps+1, 3).
    fn point<'py>(&self, py: Python<'py>, id: &str) -> PyResult<Bound<'py, PyDict>> {
        let i = self.point_ids.iter().position(|p| p == id).ok_or_else(|| {
            PyKeyError::new_err(format!(
                "no point `{id}` (points: {})",
                self.point_ids.join(", ")
            ))
        })?;
        let d = PyDict::new(py);
        for (key, data) in ["position", "velocity", "acceleration"]
            .iter()
            .zip(&self.points[i])
        {
            d.set_item(key, self.matrix(py, data, 3))?;
        }
        Ok(d)
    }

    /// The CSV `screwkit simulate` writes.
    fn to_csv(&self) -> String {
        self.csv.clone()
    }

    fn __len__(&self) -> usize {
        self.t.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "<screwkit.Trajectory: {} samples of {} freedoms>",
            self.t.len(),
            self.freedoms.len()
        )
    }

    fn _repr_html_(&self) -> String {
        let span = match (self.t.first(), self.t.last()) {
            (Some(a), Some(b)) => format!("{a} s to {b} s"),
            _ => String::new(),
        };
        let rows = [
            ("samples", self.t.len().to_string()),
            ("time", span),
            ("freedoms", self.freedoms.join(", ")),
            ("points", self.point_ids.join(", ")),
        ];
        html_table("trajectory", &rows)
    }
}

/// Text made safe inside HTML.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A two-column table with a caption; the values may hold `<br>` line breaks.
pub fn html_table(caption: &str, rows: &[(&str, String)]) -> String {
    let mut out = format!(
        "<table class=\"screwkit\"><caption>{}</caption>",
        escape(caption)
    );
    for (k, v) in rows {
        let v = escape(v).replace("&lt;br&gt;", "<br>");
        out.push_str(&format!(
            "<tr><th style=\"text-align:left\">{}</th><td style=\"text-align:left\">{v}</td></tr>",
            escape(k)
        ));
    }
    out.push_str("</table>");
    out
}
