//! Papers as data: a paper's printed numbers, the computations that answer them and their
//! tolerances are one TOML file (`papers/NAME/paper.toml`, the contract in
//! `shared/design/claims.md`); the verdicts follow by rule.
//!
//! Owns: the paper format and its errors with spans ([`paper`]); studies — mobility, solve and
//! simulate run through the kinematics library — and their results as trees addressed by
//! paths ([`study`], [`tree`]); the `ours` expressions ([`expr`]); printed units ([`units`]);
//! the one [`Verdict`] type and the rule with tolerances, checks and generated reasons
//! ([`verdict`]); `audit.csv` and the report model ([`audit`]); the run that ties them
//! together ([`validate`]).
//!
//! Does not own: the kinematics (the kinematics crate; nothing here solves), graph files (the
//! graph crate), HTML (the report crate renders [`audit::Report`]), printing or exit codes
//! (the CLI), nor the structure task (`task = "structure"` is refused until the structure crate
//! can answer it) or any paper-specific measurement.

#![deny(missing_docs)]

pub mod audit;
mod error;
pub mod expr;
pub mod measure;
pub mod paper;
pub mod relation;
pub mod study;
pub mod tree;
pub mod units;
pub mod verdict;

pub use audit::{AUDIT_CSV_HEADER, Report, audit_csv};
pub use error::{PaperError, PaperErrorKind, Span, ValidateError};
pub use measure::{Measurement, Measurements, Options};
pub use paper::{Paper, name_of, paper_file};
pub use verdict::Verdict;

use crate::paper::Claim;
use crate::study::{Prepared, RunError};
use crate::tree::{Node, Shape, Type};
use screwkit_graph::{ErrorKind, Source};
use std::path::Path;

/// A finished validation: the report model (its rows are the audit, in file order).
pub struct Outcome {
    /// The report model: the audit's rows, the checks and the conclusions.
    pub report: Report,
}

fn paper_error(source: &Source, error: PaperError) -> ValidateError {
    ValidateError::Paper {
        file: Box::new(source.clone()),
        error: Box::new(error),
    }
}

/// Read `paper.toml` into its text.
pub fn read(file: &Path) -> Result<Source, ValidateError> {
    let bytes = std::fs::read(file).map_err(|e| ValidateError::Read {
        path: file.display().to_string(),
        message: e.to_string(),
    })?;
    Source::from_bytes(file.display().to_string(), bytes).map_err(|e| ValidateError::Paper {
        error: Box::new(
            PaperError::new(PaperErrorKind::Syntax, e.error.message.clone())
                .at(e.error.span.clone().unwrap_or(0..0), "not UTF-8")
                .help(e.error.help.clone()),
        ),
        file: Box::new(e.source),
    })
}

/// Validate the paper in `file` with no measurement plugins (generic tasks only).
pub fn validate(file: &Path) -> Result<Outcome, ValidateError> {
    validate_with(file, &Measurements::none())
}

/// Validate the paper in `file` (see the crate docs): parse, load and check every study and
/// claim against the result shapes, run the studies, evaluate, judge. `measurements` are
/// the plugins `task = "measure"` studies may name.
pub fn validate_with(file: &Path, measurements: &Measurements) -> Result<Outcome, ValidateError> {
    let source = read(file)?;
    let dir = file.parent().unwrap_or(Path::new("."));
    let paper = paper::parse(&source.text, dir).map_err(|e| paper_error(&source, e))?;

    // A study is a generic task on its loaded graph, or a measurement plugin.
    let mut prepared: Vec<Result<Prepared, &dyn Measurement>> = Vec::new();
    let mut shapes = Vec::new();
    for s in &paper.studies {
        if let study::Task::Measure {
            name,
            name_span,
            options,
        } = &s.task
        {
            let m = measurements.find(name).ok_or_else(|| {
                paper_error(
                    &source,
                    PaperError::new(
                        PaperErrorKind::UnknownTask,
                        format!("study `{}`: unknown measurement `{name}`", s.id),
                    )
                    .at(name_span.clone(), "unknown measurement")
                    .help(format!("the measurements are: {}", measurements.names())),
                )
            })?;
            let shape = m.shape(options).map_err(|why| {
                paper_error(
                    &source,
                    PaperError::new(
                        PaperErrorKind::BadValue,
                        format!("study `{}`: {}: {why}", s.id, m.name()),
                    )
                    .at(s.id_span.clone(), "this study")
                    .help(format!("`{}`: {}", m.name(), m.describe())),
                )
            })?;
            shapes.push(shape);
            prepared.push(Err(m));
            continue;
        }
        let p = load(s, &source)?;
        shapes.push(study::shape(s, &p));
        prepared.push(Ok(p));
    }
    for c in &paper.claims {
        resolve(c, &paper, &shapes).map_err(|e| paper_error(&source, e))?;
    }
    for ch in &paper.checks {
        for name in &ch.study_names {
            let (i, rest) =
                split(name, ch.span.clone(), &paper).map_err(|e| paper_error(&source, e))?;
            let t = tree::resolve(&shapes[i], &rest)
                .map(|(_, t)| t)
                .map_err(|e| {
                    paper_error(
                        &source,
                        PaperError::new(
                            PaperErrorKind::UnknownPath,
                            format!(
                                "check `{}`: study `{}` has no `{}`: {}",
                                ch.id,
                                paper.studies[i].id,
                                rest.join("."),
                                e.message
                            ),
                        )
                        .at(ch.span.clone(), "this check")
                        .help(e.help),
                    )
                })?;
            if t != Type::Num {
                return Err(paper_error(
                    &source,
                    PaperError::new(
                        PaperErrorKind::Expression,
                        format!(
                            "check `{}`: `{name}` is {}, not a number",
                            ch.id,
                            t.describe()
                        ),
                    )
                    .at(ch.span.clone(), "this check")
                    .help("name a number: a component `.0`, or a statistic"),
                ));
            }
        }
    }

    let mut results = Vec::new();
    for (s, p) in paper.studies.iter().zip(&prepared) {
        let outcome = match (p, &s.task) {
            (Err(m), study::Task::Measure { options, .. }) => {
                m.run(options).map_err(RunError::Compute)
            }
            (Ok(p), _) => study::run(s, p),
            (Err(m), _) => Err(RunError::Compute(format!(
                "`{}` is not this study's task",
                m.name()
            ))),
        };
        let node = outcome.map_err(|e| match e {
            RunError::Input(message) => paper_error(
                &source,
                PaperError::new(
                    PaperErrorKind::BadValue,
                    format!("study `{}`: {message}", s.id),
                )
                .at(s.id_span.clone(), "this study")
                .help("change the study's inputs or settings so that they drive the mechanism"),
            ),
            RunError::Compute(message) => ValidateError::Study {
                study: s.id.clone(),
                message,
            },
        })?;
        results.push(node);
    }

    let mut ours = Vec::new();
    for c in &paper.claims {
        ours.push(evaluate(c, &paper, &shapes, &results, &source)?);
    }
    let constants: Vec<Vec<(String, f64)>> = paper
        .checks
        .iter()
        .map(|ch| {
            ch.study_names
                .iter()
                .map(|n| {
                    let v = study_value(n, &paper, &shapes, &results).unwrap_or(f64::NAN);
                    (n.clone(), v)
                })
                .collect()
        })
        .collect();
    // Study values named in statements' relations, for the relations that also rest on
    // printed numbers (decided over the printed tolerances, like a check).
    let claim_constants: Vec<Vec<(String, f64)>> = paper
        .claims
        .iter()
        .map(|c| {
            let mut out: Vec<(String, f64)> = Vec::new();
            for (o, field) in expressions(c) {
                if field != "holds" {
                    continue;
                }
                for (n, _) in o.expr.names() {
                    if printed_claim(&paper, n).is_none()
                        && !out.iter().any(|(m, _)| m == n)
                        && let Some(x) = study_value(n, &paper, &shapes, &results)
                    {
                        out.push((n.to_string(), x));
                    }
                }
            }
            out
        })
        .collect();
    let report = audit::report(
        file,
        &paper,
        &ours,
        &audit::Constants {
            checks: &constants,
            claims: &claim_constants,
        },
        &results,
    );
    Ok(Outcome { report })
}

/// Read and load a study's graph file; a graph error is located in the graph file, a bad
/// `params` override at the study's entry.
fn load(s: &study::Study, paper: &Source) -> Result<Prepared, ValidateError> {
    let bytes = std::fs::read(&s.graph).map_err(|e| {
        paper_error(
            paper,
            PaperError::new(PaperErrorKind::BadValue, format!("study `{}`: cannot read the graph file `{}`: {e}", s.id, s.graph.display()))
                .at(s.graph_span.clone(), "no such graph file")
                .help("graph paths are relative to paper.toml, e.g. graph = \"../../graphs/four-bar.toml\""),
        )
    })?;
    let src = Source::from_bytes(s.graph.display().to_string(), bytes).map_err(|e| {
        ValidateError::Graph {
            study: s.id.clone(),
            file: Box::new(e.source.clone()),
            error: Box::new(e.error.clone()),
        }
    })?;
    let mechanism = screwkit_graph::load(&src, &study::overrides(s)).map_err(|e| {
        if e.kind == ErrorKind::BadOverride || e.span.is_none() {
            let at = s
                .params
                .iter()
                .find(|o| {
                    e.message.contains(&format!("`{}", o.name)) || e.message.contains(&o.name)
                })
                .map_or(s.id_span.clone(), |o| o.span.clone());
            paper_error(
                paper,
                PaperError::new(
                    PaperErrorKind::BadValue,
                    format!(
                        "study `{}`: params: {}",
                        s.id,
                        // The graph crate words it for the command line.
                        e.message.replace("`--param ", "`")
                    ),
                )
                .at(at, "this param")
                .help(if e.help.is_empty() {
                    "params override the graph file's [params] entries".to_string()
                } else {
                    e.help.clone()
                }),
            )
        } else {
            ValidateError::Graph {
                study: s.id.clone(),
                file: Box::new(src.clone()),
                error: Box::new(e),
            }
        }
    })?;
    study::prepare(s, src, mechanism).map_err(|e| paper_error(paper, e))
}

/// Split `STUDY.PATH`; the study must be declared.
fn split<'a>(name: &'a str, at: Span, paper: &Paper) -> Result<(usize, Vec<&'a str>), PaperError> {
    let mut parts = name.split('.');
    let head = parts.next().unwrap_or_default();
    let ids: Vec<&str> = paper.studies.iter().map(|s| s.id.as_str()).collect();
    let Some(i) = paper.studies.iter().position(|s| s.id == head) else {
        return Err(PaperError::new(
            PaperErrorKind::UnknownStudy,
            format!("unknown study `{head}` in `{name}`"),
        )
        .at(at, "unknown study")
        .help(if ids.is_empty() {
            "declare the study with [[study]] id = \"…\"; names are STUDY.PATH".to_string()
        } else {
            format!("names are STUDY.PATH; the studies are: {}", ids.join(", "))
        }));
    };
    let rest: Vec<&str> = parts.collect();
    if rest.is_empty() {
        return Err(PaperError::new(
            PaperErrorKind::UnknownPath,
            format!("`{name}` is a whole study, not a value"),
        )
        .at(at, "a study")
        .help(format!(
            "name a path into its {} result, e.g. `{name}.mobility` or `{name}.joints.J.q`",
            paper.studies[i].task.name()
        )));
    }
    Ok((i, rest))
}

/// Every expression of a claim, with the field it is written in.
fn expressions(c: &Claim) -> Vec<(&paper::Ours, &'static str)> {
    let mut out = Vec::new();
    if let Some(o) = &c.ours {
        out.push((o, "ours"));
    }
    for r in &c.readings {
        out.push((
            &r.expr,
            match r.kind {
                paper::ReadingKind::Value => "ours",
                paper::ReadingKind::AtLeast => "at_least",
                paper::ReadingKind::AtMost => "at_most",
                paper::ReadingKind::Holds(_) => "holds",
            },
        ));
        if let Some(rhs) = &r.rhs {
            out.push((rhs, "holds"));
        }
    }
    if let Some(h) = &c.holds {
        out.push((&h.lhs, "holds"));
        out.push((&h.rhs, "holds"));
    }
    out
}

/// Check a claim's names and types against the shapes: every problem is an error at the name.
fn resolve(c: &Claim, paper: &Paper, shapes: &[Shape]) -> Result<(), PaperError> {
    for (o, field) in expressions(c) {
        resolve_one(c, o, field, paper, shapes)?;
    }
    Ok(())
}

fn resolve_one(
    c: &Claim,
    o: &paper::Ours,
    field: &str,
    paper: &Paper,
    shapes: &[Shape],
) -> Result<(), PaperError> {
    // The first name that does not resolve, as the paper error it is.
    let failed = std::cell::RefCell::new(None);
    let lookup = |name: &str, span: &expr::Span| -> Result<Type, expr::ExprError> {
        // A statement's relation may name the paper's own printed numbers by claim id.
        if field == "holds" && printed_claim(paper, name).is_some() {
            return Ok(Type::Num);
        }
        let at = o.file_span(span);
        let found = split(name, at.clone(), paper).and_then(|(i, rest)| {
            tree::resolve(&shapes[i], &rest)
                .map(|(_, t)| t)
                .map_err(|e| {
                    let s = &paper.studies[i];
                    PaperError::new(
                        PaperErrorKind::UnknownPath,
                        format!(
                            "claim `{}`: the {} result of study `{}` has no `{}`: {}",
                            c.id,
                            s.task.name(),
                            s.id,
                            rest.join("."),
                            e.message
                        ),
                    )
                    .at(at.clone(), "no such path")
                    .help(e.help)
                })
        });
        found.map_err(|e| {
            failed.borrow_mut().get_or_insert(e);
            expr::ExprError::new("unresolved name", span.clone(), "")
        })
    };
    let t = match expr::check(&o.expr, &lookup) {
        Ok(t) => t,
        Err(e) => {
            return Err(failed.borrow_mut().take().unwrap_or_else(|| {
                PaperError::new(
                    PaperErrorKind::Expression,
                    format!("claim `{}`: `{field}`: {}", c.id, e.message),
                )
                .at(o.file_span(&e.span), "here")
                .help(e.help)
            }));
        }
    };
    if t != Type::Num {
        return Err(PaperError::new(PaperErrorKind::Expression, format!("claim `{}`: `{field}` is {}, not a number", c.id, t.describe()))
            .at(o.whole.clone(), "not a number")
            .help("reduce it to a number: norm(v), a component `.0`, or max/min/mean/first/last of a series"));
    }
    Ok(())
}

/// What a claim's expressions evaluate to, in SI, in the order of [`expressions`].
fn evaluate(
    c: &Claim,
    paper: &Paper,
    shapes: &[Shape],
    results: &[Node],
    source: &Source,
) -> Result<Vec<f64>, ValidateError> {
    expressions(c)
        .into_iter()
        .map(|(o, field)| evaluate_one(c, o, field, paper, shapes, results, source))
        .collect()
}

/// The printed value (SI) of the number claim `id`.
fn printed_claim(paper: &Paper, id: &str) -> Option<f64> {
    paper
        .claims
        .iter()
        .find(|c| c.id == id && c.statement.is_none())
        .map(|c| c.unit.si(c.paper.value))
}

/// A study value named `STUDY.PATH` (checks name them beside printed numbers).
fn study_value(name: &str, paper: &Paper, shapes: &[Shape], results: &[Node]) -> Option<f64> {
    let (i, rest) = split(name, 0..0, paper).ok()?;
    let (steps, t) = tree::resolve(&shapes[i], &rest).ok()?;
    if t != Type::Num {
        return None;
    }
    match tree::get(&results[i], &steps).ok()? {
        tree::Value::Num(x) => Some(x),
        _ => None,
    }
}

fn evaluate_one(
    c: &Claim,
    o: &paper::Ours,
    field: &str,
    paper: &Paper,
    shapes: &[Shape],
    results: &[Node],
    source: &Source,
) -> Result<f64, ValidateError> {
    let missing = std::cell::RefCell::new(None);
    let lookup = |name: &str| {
        if field == "holds"
            && let Some(x) = printed_claim(paper, name)
        {
            return Some(tree::Value::Num(x));
        }
        let (i, rest) = split(name, 0..0, paper).ok()?;
        let (steps, _) = tree::resolve(&shapes[i], &rest).ok()?;
        match tree::get(&results[i], &steps) {
            Ok(v) => Some(v),
            Err(why) => {
                *missing.borrow_mut() = Some(format!("`{name}` has no value: {why}"));
                None
            }
        }
    };
    expr::evaluate(&o.expr, &lookup).map_err(|e| ValidateError::Evaluation {
        claim: c.id.clone(),
        location: source.location(o.file_span(&e.span).start),
        message: missing
            .borrow_mut()
            .take()
            .unwrap_or_else(|| format!("{} ({})", e.message, e.help).replace(" ()", "")),
    })
}
