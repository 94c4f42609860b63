//! The outputs of a benchmark: one row per configuration × task × implementation, as an
//! aligned table, CSV, JSON, and the data of the report's log–log chart.
//!
//! Owns the columns (with their units), the formatting of durations and the chart's series
//! and reference slope. Not: drawing (crates/report), where the text goes (the CLI).

use super::{Config, Plan, Size};
use crate::simulate::{field, number};
use crate::sweep::grid::is_whole;
use crate::sweep::output::json_number;
use serde::Serialize;
use serde_json::Value;

/// A benchmark's results with its plan.
pub struct Bench<'a> {
    /// What was asked.
    pub plan: &'a Plan,
    /// One per configuration, in order.
    pub configs: &'a [Config],
}

/// The implementation that is screwkit in the rows.
pub const SCREWKIT: &str = "screwkit";

/// One row: a task of one configuration by one implementation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    /// The varied param's value.
    pub value: Option<f64>,
    /// Joints (None: the configuration did not load).
    pub joints: Option<usize>,
    /// Joint freedoms.
    pub freedoms: Option<usize>,
    /// Independent loops.
    pub loops: Option<usize>,
    /// The task's name.
    pub task: &'static str,
    /// `screwkit` or the peer's name.
    pub implementation: &'static str,
    /// Timed runs.
    pub runs: Option<usize>,
    /// Fastest run (s; per step for step).
    pub min_s: Option<f64>,
    /// Median run (s; screwkit only: the peer reports mean and fastest).
    pub median_s: Option<f64>,
    /// Mean run (s).
    pub mean_s: Option<f64>,
    /// Slowest run (s; screwkit only).
    pub max_s: Option<f64>,
    /// The mobility the mobility task computed.
    pub mobility: Option<usize>,
    /// The peer's agreement with screwkit.
    pub agreement: Option<String>,
    /// `ok` or `failed`.
    pub status: &'static str,
    /// The error of a failed row; notes (`cold`: the warm-up was the only run).
    pub note: String,
}

impl Row {
    /// The fastest run per joint (s): the cost a joint adds where the task scales as O(n).
    pub fn min_per_joint_s(&self) -> Option<f64> {
        Some(self.min_s? / self.joints?.max(1) as f64)
    }

    /// The heads of [`Row::timing_cells`], in order.
    pub const TIMING_HEADS: [&'static str; 10] = [
        "joints",
        "freedoms",
        "loops",
        "task",
        "by",
        "runs",
        "min",
        "median",
        "max",
        "min/joint",
    ];

    /// The cells the printed table and the report's table share, from `joints` to `min/joint`
    /// (times as [`duration`]), with `missing` where a row has no value.
    pub fn timing_cells(&self, missing: &str) -> [String; 10] {
        let d = |x: Option<f64>| x.map_or_else(|| missing.to_string(), duration);
        let u = |x: Option<usize>| x.map_or_else(|| missing.to_string(), |v| v.to_string());
        [
            u(self.joints),
            u(self.freedoms),
            u(self.loops),
            self.task.to_string(),
            self.implementation.to_string(),
            u(self.runs),
            d(self.min_s),
            d(self.median_s),
            d(self.max_s),
            d(self.min_per_joint_s()),
        ]
    }
}

/// `12.3 µs`, `4.56 ms`, `1.23 s`: three significant digits.
pub fn duration(s: f64) -> String {
    let (v, unit) = if s < 1e-6 {
        (s * 1e9, "ns")
    } else if s < 1e-3 {
        (s * 1e6, "µs")
    } else if s < 1.0 {
        (s * 1e3, "ms")
    } else {
        (s, "s")
    };
    let digits = if v >= 100.0 {
        0
    } else if v >= 10.0 {
        1
    } else {
        2
    };
    format!("{v:.digits$} {unit}")
}

fn value_text(v: f64) -> String {
    if is_whole(v) {
        format!("{}", v as i64)
    } else {
        number(v)
    }
}

/// One series of the chart: a task by an implementation, the fastest run against joints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Series {
    /// The task's name.
    pub task: &'static str,
    /// `screwkit` or the peer's name.
    pub implementation: &'static str,
    /// (joints, fastest run in s), by joints.
    pub points: Vec<(f64, f64)>,
}

/// The data of the report's log–log chart and table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChartData {
    /// The mechanism.
    pub mechanism: String,
    /// The graph file, as the user named it.
    pub file: String,
    /// The varied param (None: the file as it is).
    pub param: Option<String>,
    /// One per task and implementation with at least one point.
    pub series: Vec<Series>,
    /// The O(n) reference: a line of slope 1 through screwkit's first task at its smallest
    /// size, over the sizes measured; None with fewer than two sizes.
    pub reference: Option<[(f64, f64); 2]>,
    /// How it was timed, in a sentence.
    pub method: String,
}

impl Bench<'_> {
    /// Every row, configuration by configuration, screwkit's tasks then the peer's.
    pub fn rows(&self) -> Vec<Row> {
        let mut out = Vec::new();
        for c in self.configs {
            let size: Option<Size> = c.size.as_ref().ok().copied();
            let base = Row {
                value: c.value,
                joints: size.map(|s| s.joints),
                freedoms: size.map(|s| s.freedoms),
                loops: size.map(|s| s.loops),
                task: "",
                implementation: SCREWKIT,
                runs: None,
                min_s: None,
                median_s: None,
                mean_s: None,
                max_s: None,
                mobility: None,
                agreement: None,
                status: "ok",
                note: String::new(),
            };
            if let Err(e) = &c.size {
                for t in &self.plan.tasks {
                    out.push(Row {
                        task: t.name(),
                        status: "failed",
                        note: e.clone(),
                        ..base.clone()
                    });
                }
                continue;
            }
            for t in &c.timed {
                out.push(match &t.result {
                    Ok((runs, outcome)) => Row {
                        task: t.task.name(),
                        runs: Some(runs.times.len()),
                        min_s: Some(runs.min()),
                        median_s: Some(runs.median()),
                        mean_s: Some(runs.mean()),
                        max_s: Some(runs.max()),
                        mobility: match outcome {
                            super::tasks::Outcome::Mobility { mobility, .. } => Some(*mobility),
                            _ => None,
                        },
                        note: if runs.cold {
                            "cold: the warm-up took the budget and is the one run".to_string()
                        } else {
                            String::new()
                        },
                        ..base.clone()
                    },
                    Err(e) => Row {
                        task: t.task.name(),
                        status: "failed",
                        note: e.clone(),
                        ..base.clone()
                    },
                });
            }
            for p in &c.peer {
                out.push(Row {
                    task: p.task.name(),
                    implementation: super::peer::NAME,
                    runs: Some(p.reps),
                    min_s: Some(p.min_s),
                    mean_s: Some(p.mean_s),
                    agreement: p.agreement.clone(),
                    note: p.note.clone(),
                    ..base.clone()
                });
            }
        }
        out
    }

    /// The CSV columns, units in the names (`param:NAME` first when a param is varied).
    pub fn columns(&self) -> Vec<String> {
        let mut cols: Vec<String> = self
            .plan
            .axis
            .iter()
            .map(|a| field(&format!("param:{}", a.name)))
            .collect();
        cols.extend(
            [
                "joints",
                "freedoms",
                "loops",
                "task",
                "implementation",
                "runs",
                "min_s",
                "median_s",
                "mean_s",
                "max_s",
                "min_per_joint_s",
                "mobility",
                "agreement",
                "status",
                "note",
            ]
            .map(String::from),
        );
        cols
    }

    /// The CSV: a header row ([`Bench::columns`]), then [`Bench::rows`]; empty cells where a
    /// figure does not apply; seconds in shortest round-trip form.
    pub fn csv(&self) -> String {
        let mut out = self.columns().join(",");
        out.push('\n');
        let n = |x: Option<f64>| x.map_or_else(String::new, number);
        let u = |x: Option<usize>| x.map_or_else(String::new, |v| v.to_string());
        for r in self.rows() {
            let mut cells: Vec<String> = Vec::new();
            if self.plan.axis.is_some() {
                cells.push(n(r.value));
            }
            cells.extend([
                u(r.joints),
                u(r.freedoms),
                u(r.loops),
                r.task.to_string(),
                r.implementation.to_string(),
                u(r.runs),
                n(r.min_s),
                n(r.median_s),
                n(r.mean_s),
                n(r.max_s),
                n(r.min_per_joint_s()),
                u(r.mobility),
                field(r.agreement.as_deref().unwrap_or("")),
                r.status.to_string(),
                field(&r.note),
            ]);
            out.push_str(&cells.join(","));
            out.push('\n');
        }
        out
    }

    /// The aligned table of the terminal: size, task, implementation, runs, min / median / max,
    /// the fastest per joint, and the mobility, agreement or error.
    pub fn table(&self) -> String {
        let p = self.plan;
        let mut out = format!(
            "{}: {} (at most {} runs after a warm-up, budget {} s per configuration and task)\n",
            p.mechanism,
            p.tasks
                .iter()
                .map(|t| t.name())
                .collect::<Vec<_>>()
                .join(", "),
            p.policy.repeats,
            number(p.policy.budget_s),
        );
        let mut heads: Vec<String> = p.axis.iter().map(|a| a.name.clone()).collect();
        heads.extend(Row::TIMING_HEADS.map(String::from));
        let body: Vec<(Vec<String>, String)> = self
            .rows()
            .into_iter()
            .map(|r| {
                let mut cells: Vec<String> = Vec::new();
                if p.axis.is_some() {
                    cells.push(r.value.map_or_else(String::new, value_text));
                }
                cells.extend(r.timing_cells("-"));
                let mut note = Vec::new();
                if let Some(m) = r.mobility {
                    note.push(format!("mobility {m}"));
                }
                if let Some(a) = &r.agreement {
                    note.push(format!("agree: {a}"));
                }
                if r.status != "ok" {
                    note.push(format!("failed: {}", r.note.replace('\n', " ")));
                } else if r.note.starts_with("cold") {
                    note.push("cold".to_string());
                }
                (cells, note.join("; "))
            })
            .collect();
        let mut width: Vec<usize> = heads.iter().map(|h| h.chars().count()).collect();
        for (c, _) in &body {
            for (i, cell) in c.iter().enumerate() {
                width[i] = width[i].max(cell.chars().count());
            }
        }
        let line = |cells: &[String], note: &str| {
            let mut l = String::new();
            for (i, cell) in cells.iter().enumerate() {
                if i > 0 {
                    l.push_str("  ");
                }
                let pad = width[i].saturating_sub(cell.chars().count());
                // Names left, numbers right.
                let left = matches!(heads[i].as_str(), "task" | "by");
                if left {
                    l.push_str(cell);
                    l.push_str(&" ".repeat(pad));
                } else {
                    l.push_str(&" ".repeat(pad));
                    l.push_str(cell);
                }
            }
            if !note.is_empty() {
                l.push_str("  ");
                l.push_str(note);
            }
            format!("{}\n", l.trim_end())
        };
        out.push_str(&line(&heads, ""));
        for (c, note) in &body {
            out.push_str(&line(c, note));
        }
        for c in self.configs {
            if let Some(why) = &c.peer_note {
                let at = match (&p.axis, c.value) {
                    (Some(a), Some(v)) => format!(" at {}={}", a.name, value_text(v)),
                    _ => String::new(),
                };
                out.push_str(&format!("peer{at}: {why}\n"));
            }
        }
        out
    }

    /// The document of `--json`: the mechanism, the file, the varied param, how it was timed,
    /// and the rows with the CSV's fields (seconds as numbers, absent figures as null).
    pub fn json(&self) -> Value {
        let p = self.plan;
        let rows: Vec<Value> = self
            .rows()
            .into_iter()
            .map(|r| {
                let mut v = serde_json::to_value(&r).expect("a bench row serialises");
                v["min_per_joint_s"] = serde_json::json!(r.min_per_joint_s());
                if let Some(x) = r.value {
                    v["value"] = json_number(x);
                }
                v
            })
            .collect();
        let peer_notes: Vec<Value> = self
            .configs
            .iter()
            .filter_map(|c| {
                let why = c.peer_note.as_ref()?;
                Some(serde_json::json!({"value": c.value.map(json_number), "note": why}))
            })
            .collect();
        serde_json::json!({
            "mechanism": p.mechanism,
            "file": p.source.name,
            "param": p.axis.as_ref().map(|a| a.name.clone()),
            "tasks": p.tasks.iter().map(|t| t.name()).collect::<Vec<_>>(),
            "repeats": p.policy.repeats,
            "budget_s": p.policy.budget_s,
            "steps": p.steps,
            "rows": rows,
            "peer_notes": peer_notes,
        })
    }

    /// The data of the report: per task and implementation the fastest run against joints,
    /// and the O(n) reference line.
    pub fn chart(&self) -> ChartData {
        let rows = self.rows();
        let mut series: Vec<Series> = Vec::new();
        for r in rows.iter().filter(|r| r.status == "ok") {
            let (Some(j), Some(t)) = (r.joints, r.min_s) else {
                continue;
            };
            if t.is_nan() || t <= 0.0 {
                continue;
            }
            match series
                .iter_mut()
                .find(|s| s.task == r.task && s.implementation == r.implementation)
            {
                Some(s) => s.points.push((j as f64, t)),
                None => series.push(Series {
                    task: r.task,
                    implementation: r.implementation,
                    points: vec![(j as f64, t)],
                }),
            }
        }
        for s in &mut series {
            s.points.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        let xs: Vec<f64> = series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0))
            .collect();
        let (x0, x1) = (
            xs.iter().copied().fold(f64::INFINITY, f64::min),
            xs.iter().copied().fold(0.0, f64::max),
        );
        let reference = series
            .iter()
            .find(|s| s.implementation == SCREWKIT)
            .and_then(|s| s.points.first())
            .filter(|_| x1 > x0)
            .map(|&(xa, ya)| [(x0, ya * x0 / xa), (x1, ya * x1 / xa)]);
        let p = self.plan;
        ChartData {
            mechanism: p.mechanism.clone(),
            file: p.source.name.clone(),
            param: p.axis.as_ref().map(|a| a.name.clone()),
            series,
            reference,
            method: format!(
                "each task timed after one untimed warm-up, at most {} runs within {} s per configuration and task; the fastest run is plotted (the least disturbed by other work on the machine); step is per step of a {}-step quintic",
                p.policy.repeats,
                number(p.policy.budget_s),
                p.steps
            ),
        }
    }

    /// Ok: a one-line summary; Err: how many rows failed and the first, which makes the run a
    /// failed computation (exit status 1).
    pub fn summary(&self, wall_s: f64) -> Result<String, String> {
        let rows = self.rows();
        let failed: Vec<&Row> = rows.iter().filter(|r| r.status != "ok").collect();
        let total = rows.len();
        match failed.first() {
            None => Ok(format!(
                "bench: {} configuration{}, {total} rows in {wall_s:.1} s",
                self.configs.len(),
                if self.configs.len() == 1 { "" } else { "s" }
            )),
            Some(first) => Err(format!(
                "{} of {total} rows failed; the first: {} {}: {}",
                failed.len(),
                first.task,
                match (&self.plan.axis, first.value) {
                    (Some(a), Some(v)) => format!("at {}={}", a.name, value_text(v)),
                    _ => String::new(),
                },
                first.note
            )),
        }
    }
}
