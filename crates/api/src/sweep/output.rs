//! The output of a sweep: the table, the CSV and the JSON of `screwkit sweep --format …`.
//!
//! Owns the columns of each task and how a row of each outcome is shown. Not: computing the
//! rows ([`super::run`]).

use super::grid::{Axis, is_whole};
use super::run::{Job, Outcome, Row, Task, plural};
use crate::mobility::Counts;
use crate::simulate::{field, number};
use screwkit_kinematics::trajectory::short;
use serde::Serialize;
use serde_json::{Value, json};

/// A finished sweep, ready to be written as a table, CSV or JSON.
pub struct Sweep<'a> {
    /// The mechanism's name.
    pub mechanism: &'a str,
    /// What every configuration shared.
    pub job: &'a Job,
    /// The varied params.
    pub axes: &'a [Axis],
    /// One row per configuration, in sweep order.
    pub rows: &'a [Row],
}

/// A param value in JSON: whole numbers as integers (`"units": 12`).
pub fn json_number(x: f64) -> Value {
    if is_whole(x) {
        json!(x as i64)
    } else {
        json!(x)
    }
}

fn sigma(x: Option<f64>) -> String {
    x.map_or_else(|| "none".to_string(), |v| format!("{v:.2e}"))
}

fn opt(x: Option<f64>) -> String {
    x.map_or_else(String::new, number)
}

impl Sweep<'_> {
    /// `units=6, phi=0.5`: a configuration in messages.
    pub fn label(&self, values: &[f64]) -> String {
        self.axes
            .iter()
            .zip(values)
            .map(|(a, &v)| format!("{}={}", a.name, number(v)))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The closing line of a run that took `wall` seconds on `jobs` workers: `Ok` the summary
    /// when every configuration succeeded, else `Err` the failure (how many, and the first
    /// with its message), which makes the run a failed computation.
    pub fn summary(&self, wall: f64, jobs: usize) -> Result<String, String> {
        let rows = self.rows;
        let timing = format!("{wall:.2} s on {jobs} worker{}", plural(jobs));
        let failed: Vec<&Row> = rows.iter().filter(|r| r.error().is_some()).collect();
        match failed.first() {
            None => Ok(format!(
                "sweep: {} configuration{} in {timing}, all ok",
                rows.len(),
                plural(rows.len())
            )),
            Some(first) => Err(format!(
                "sweep: {} of {} configuration{} failed ({timing}; their rows say why); the \
                 first, {}: {}",
                failed.len(),
                rows.len(),
                plural(rows.len()),
                self.label(&first.values),
                first.error().unwrap_or_default()
            )),
        }
    }

    fn task_name(&self) -> &'static str {
        match self.job.task {
            Task::Mobility => "mobility",
            Task::Solve => "solve",
        }
    }

    /// The task's columns: (CSV name, table heading) and each row's cells (None: failed).
    fn columns(&self) -> Vec<(&'static str, &'static str)> {
        match self.job.task {
            Task::Mobility => {
                let mut c = vec![
                    ("bodies", "bodies"),
                    ("joints", "joints"),
                    ("freedoms", "freedoms"),
                    ("loops", "loops"),
                    ("rank", "rank"),
                    ("mobility", "mobility"),
                    ("redundant_constraints", "redundant"),
                    ("gruebler_kutzbach", "GK"),
                    ("smallest_kept_sigma", "kept σ"),
                    ("largest_dropped_sigma", "dropped σ"),
                ];
                if self.job.finite {
                    c.push(("finite_mobility", "finite"));
                    c.push(("singular", "singular"));
                    c.push(("idle_freedoms", "idle"));
                }
                c.push(("time_s", "time (s)"));
                c
            }
            Task::Solve => vec![
                ("converged", "converged"),
                ("residual", "residual"),
                ("iterations", "iterations"),
                ("steps", "steps"),
                ("solve_s", "solve (s)"),
                ("time_s", "time (s)"),
            ],
        }
    }

    /// The cells of a successful row: exact numbers for CSV, or short ones for the table.
    fn cells(&self, row: &Row, exact: bool) -> Vec<String> {
        let real = |x: f64| if exact { number(x) } else { format!("{x:.4}") };
        let time = real(row.time_s);
        match &row.outcome {
            Outcome::Mobility {
                mobility: m,
                finite,
            } => {
                let mut c = vec![
                    m.bodies.to_string(),
                    m.joints.to_string(),
                    m.freedoms.to_string(),
                    m.loops.to_string(),
                    m.rank.to_string(),
                    m.mobility.to_string(),
                    m.redundant_constraints.to_string(),
                    m.gruebler_kutzbach.to_string(),
                ];
                if exact {
                    c.push(opt(m.smallest_kept_sigma));
                    c.push(opt(m.largest_dropped_sigma));
                } else {
                    c.push(sigma(m.smallest_kept_sigma));
                    c.push(sigma(m.largest_dropped_sigma));
                }
                if let Some(f) = finite {
                    c.push(f.finite.to_string());
                    c.push(f.singular.to_string());
                    c.push(f.idle_freedoms.to_string());
                }
                c.push(time);
                c
            }
            Outcome::Solve {
                residual,
                iterations,
                steps,
                solve_s,
            } => vec![
                "true".to_string(),
                if exact {
                    number(*residual)
                } else {
                    format!("{residual:.1e}")
                },
                iterations.to_string(),
                steps.to_string(),
                real(*solve_s),
                time,
            ],
            Outcome::Invalid(_) | Outcome::Failed(_) => Vec::new(),
        }
    }

    fn warning(row: &Row) -> Option<String> {
        match &row.outcome {
            Outcome::Mobility { mobility, .. } => mobility.rank_warning(),
            _ => None,
        }
    }

    /// The aligned table of `--format table`.
    pub fn table(&self) -> String {
        let mut out = format!(
            "{}: {}, {} configuration{} ({})\n",
            self.mechanism,
            match self.job.task {
                Task::Mobility => "mobility at the reference configuration",
                Task::Solve => "position solve from the reference",
            },
            self.rows.len(),
            plural(self.rows.len()),
            self.axes
                .iter()
                .map(|a| format!(
                    "{}: {} value{}",
                    a.name,
                    a.values.len(),
                    plural(a.values.len())
                ))
                .collect::<Vec<_>>()
                .join(" × ")
        );
        let mut heads: Vec<String> = self.axes.iter().map(|a| a.name.clone()).collect();
        heads.extend(self.columns().iter().map(|(_, h)| h.to_string()));
        let body: Vec<(Vec<String>, Vec<String>, Option<String>)> = self
            .rows
            .iter()
            .map(|r| {
                let p: Vec<String> = r.values.iter().map(|&v| short(v)).collect();
                let note = match r.error() {
                    Some(e) => Some(format!("{}: {}", r.status(), e.replace('\n', " "))),
                    None => Self::warning(r).map(|w| format!("WARNING: {w}")),
                };
                (p, self.cells(r, false), note)
            })
            .collect();
        let mut width: Vec<usize> = heads.iter().map(|h| h.chars().count()).collect();
        for (p, c, _) in &body {
            for (i, cell) in p.iter().chain(c).enumerate() {
                width[i] = width[i].max(cell.chars().count());
            }
        }
        let line = |cells: &[&str]| {
            let mut l = String::new();
            for (i, cell) in cells.iter().enumerate() {
                if i > 0 {
                    l.push_str("  ");
                }
                let pad = width[i].saturating_sub(cell.chars().count());
                l.push_str(&" ".repeat(pad));
                l.push_str(cell);
            }
            l
        };
        out.push_str(&line(&heads.iter().map(String::as_str).collect::<Vec<_>>()));
        out.push('\n');
        for (p, c, note) in &body {
            let cells: Vec<&str> = p.iter().chain(c).map(String::as_str).collect();
            let mut l = line(&cells);
            if let Some(n) = note {
                l.push_str("  ");
                l.push_str(n);
            }
            out.push_str(l.trim_end());
            out.push('\n');
        }
        out
    }

    /// The CSV of `--format csv`: a header row, then one row per configuration.
    pub fn csv(&self) -> String {
        let mut cols: Vec<String> = self
            .axes
            .iter()
            .map(|a| field(&format!("param:{}", a.name)))
            .collect();
        cols.push("status".to_string());
        let task_cols = self.columns();
        cols.extend(task_cols.iter().map(|(c, _)| c.to_string()));
        if self.job.task == Task::Mobility {
            cols.push("rank_warning".to_string());
        }
        cols.push("error".to_string());
        let mut out = cols.join(",");
        out.push('\n');
        for r in self.rows {
            let mut cells: Vec<String> = r.values.iter().map(|&v| number(v)).collect();
            cells.push(r.status().to_string());
            let mut task = self.cells(r, true);
            if task.is_empty() {
                task = vec![String::new(); task_cols.len()];
                // A solve that failed did not converge; the time is known either way.
                if self.job.task == Task::Solve {
                    task[0] = "false".to_string();
                }
                let last = task_cols.len() - 1;
                task[last] = number(r.time_s);
            }
            cells.extend(task);
            if self.job.task == Task::Mobility {
                cells.push(field(&Self::warning(r).unwrap_or_default()));
            }
            cells.push(field(r.error().unwrap_or_default()));
            out.push_str(&cells.join(","));
            out.push('\n');
        }
        out
    }

    /// One row of the JSON: the configuration's params, its status, and the task's fields or
    /// the error.
    pub fn row_json(&self, r: &Row) -> Value {
        serde_json::to_value(self.row_document(r)).expect("a sweep row serialises")
    }

    /// The typed row [`Self::row_json`] writes.
    pub fn row_document<'r>(&'r self, r: &'r Row) -> RowDocument<'r> {
        let outcome = match &r.outcome {
            Outcome::Mobility {
                mobility: m,
                finite,
            } => OutcomeDocument::Mobility {
                counts: Counts::of(m),
                smallest_kept_sigma: m.smallest_kept_sigma,
                largest_dropped_sigma: m.largest_dropped_sigma,
                rank_warning: m.rank_warning(),
                finite: finite.as_ref().map(|f| FiniteRow {
                    finite_mobility: f.finite,
                    singular: f.singular,
                    idle_freedoms: f.idle_freedoms,
                }),
            },
            Outcome::Solve {
                residual,
                iterations,
                steps,
                solve_s,
            } => OutcomeDocument::Solve {
                converged: true,
                residual: *residual,
                iterations: *iterations,
                steps: *steps,
                solve_s: *solve_s,
            },
            Outcome::Invalid(e) | Outcome::Failed(e) => OutcomeDocument::Error {
                converged: (self.job.task == Task::Solve).then_some(false),
                error: e,
            },
        };
        RowDocument {
            params: ParamsDocument(
                self.axes
                    .iter()
                    .zip(&r.values)
                    .map(|(a, &v)| (a.name.as_str(), v))
                    .collect(),
            ),
            status: r.status(),
            outcome,
            time_s: r.time_s,
        }
    }

    /// The JSON of `--format json`.
    pub fn json(&self) -> Value {
        serde_json::to_value(self.document()).expect("a sweep serialises")
    }

    /// The typed document [`Self::json`] writes: the plan, the counts and every row.
    pub fn document(&self) -> SweepDocument<'_> {
        let failed = self.rows.iter().filter(|r| r.error().is_some()).count();
        SweepDocument {
            mechanism: self.mechanism,
            file: &self.job.source.name,
            task: self.task_name(),
            fixed: self
                .job
                .fixed
                .iter()
                .map(|p| (p.name.clone(), Value::from(p.value.clone())))
                .collect(),
            vary: self
                .axes
                .iter()
                .map(|a| AxisDocument {
                    param: &a.name,
                    values: Numbers(&a.values),
                })
                .collect(),
            configurations: self.rows.len(),
            ok: self.rows.len() - failed,
            failed,
            tolerance: (self.job.task == Task::Mobility).then_some(self.job.tolerance),
            set: (self.job.task == Task::Solve).then(|| {
                self.job
                    .sets
                    .iter()
                    .map(|(j, v)| (j.clone(), json!(v)))
                    .collect()
            }),
            rows: self.rows.iter().map(|r| self.row_document(r)).collect(),
        }
    }
}

/// What `screwkit sweep --format json` prints.
#[derive(Debug, Serialize)]
pub struct SweepDocument<'a> {
    mechanism: &'a str,
    file: &'a str,
    task: &'static str,
    /// The `--param` values held fixed, as given.
    fixed: serde_json::Map<String, Value>,
    vary: Vec<AxisDocument<'a>>,
    configurations: usize,
    ok: usize,
    failed: usize,
    /// The rank tolerance (mobility sweeps only).
    #[serde(skip_serializing_if = "Option::is_none")]
    tolerance: Option<f64>,
    /// The inputs' values (solve sweeps only).
    #[serde(skip_serializing_if = "Option::is_none")]
    set: Option<serde_json::Map<String, Value>>,
    rows: Vec<RowDocument<'a>>,
}

/// A varied param and its values.
#[derive(Debug, Serialize)]
struct AxisDocument<'a> {
    param: &'a str,
    values: Numbers<'a>,
}

/// One configuration's row.
#[derive(Debug, Serialize)]
pub struct RowDocument<'a> {
    params: ParamsDocument<'a>,
    status: &'static str,
    #[serde(flatten)]
    outcome: OutcomeDocument<'a>,
    time_s: f64,
}

/// A row's fields by outcome.
#[derive(Debug, Serialize)]
#[serde(untagged)]
enum OutcomeDocument<'a> {
    Mobility {
        #[serde(flatten)]
        counts: Counts,
        smallest_kept_sigma: Option<f64>,
        largest_dropped_sigma: Option<f64>,
        rank_warning: Option<String>,
        #[serde(flatten)]
        finite: Option<FiniteRow>,
    },
    Solve {
        converged: bool,
        residual: f64,
        iterations: usize,
        steps: usize,
        solve_s: f64,
    },
    Error {
        /// `false` in solve sweeps, absent in mobility sweeps.
        #[serde(skip_serializing_if = "Option::is_none")]
        converged: Option<bool>,
        error: &'a str,
    },
}

/// The finite-mobility fields of a mobility row, when analysed.
#[derive(Debug, Serialize)]
struct FiniteRow {
    finite_mobility: usize,
    singular: bool,
    idle_freedoms: usize,
}

/// A configuration's varied params, as an object of name → number (whole numbers as integers).
#[derive(Debug)]
struct ParamsDocument<'a>(Vec<(&'a str, f64)>);

impl Serialize for ParamsDocument<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_map(self.0.iter().map(|&(n, v)| (n, json_number(v))))
    }
}

/// Param values as JSON numbers, whole numbers as integers.
#[derive(Debug)]
struct Numbers<'a>(&'a [f64]);

impl Serialize for Numbers<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.0.iter().map(|&v| json_number(v)))
    }
}
