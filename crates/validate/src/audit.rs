//! The audit: one row per claim in file order, `audit.csv` exactly as the contract writes it,
//! and the report model the report crate renders (plain serializable structs, all text
//! already formatted: the renderer decides nothing).

use crate::paper::Paper;
use crate::study::Task;
use crate::tree::{Node, Value};
use crate::verdict::{
    CheckMember, ClaimInput, Decided, ReadingInput, StatementInput, Verdict, check, check_relation,
    judge, sig,
};
use serde::Serialize;
use std::path::Path;

/// The header of `audit.csv` (the contract's, in its order).
pub const AUDIT_CSV_HEADER: &str = "id,source,quantity,paper,ours,unit,verdict,reason";

/// One claim's row of the audit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    /// The claim's id.
    pub id: String,
    /// Where the paper prints it.
    pub source: String,
    /// What the number is.
    pub quantity: String,
    /// The number as printed (or the statement).
    pub paper: String,
    /// Ours in the printed unit, or `-`.
    pub ours: String,
    /// The printed unit.
    pub unit: String,
    /// The verdict.
    pub verdict: Verdict,
    /// Why, generated.
    pub reason: String,
    /// What answers it: the `ours` expression, or `needs: …`.
    pub answer: String,
    /// The tolerance, described.
    pub tolerance: String,
}

/// One `[[check]]` and its outcome.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckRow {
    /// Its id.
    pub id: String,
    /// The claims it names.
    pub claims: Vec<String>,
    /// Whether their printed numbers agree (or its relation holds).
    pub agree: bool,
    /// Why, generated.
    pub detail: String,
    /// Its note, or empty.
    pub note: String,
}

/// One study, summarised.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyRow {
    /// Its id.
    pub id: String,
    /// Its task (`mobility`, `solve`, `simulate`, `measure`).
    pub task: String,
    /// The graph file, or empty.
    pub graph: String,
    /// Its settings, as text.
    pub settings: String,
    /// What it found, in one line.
    pub summary: String,
    /// Its note, or empty.
    pub note: String,
}

/// How many claims got each verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct Counts {
    /// Every claim.
    pub claims: usize,
    /// Reproduced.
    pub reproduced: usize,
    /// Inconsistent.
    pub inconsistent: usize,
    /// Not reproducible.
    pub not_reproducible: usize,
}

/// The report model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// The paper's title.
    pub title: String,
    /// How to cite it.
    pub citation: String,
    /// The file's note, or empty.
    pub note: String,
    /// The paper file as given.
    pub file: String,
    /// How many claims got each verdict.
    pub counts: Counts,
    /// The studies, in file order.
    pub studies: Vec<StudyRow>,
    /// The audit: one row per claim, in file order.
    pub rows: Vec<Row>,
    /// The checks and their outcomes.
    pub checks: Vec<CheckRow>,
    /// The conclusions and their standing.
    pub conclusions: Vec<ConclusionRow>,
}

/// A claim a conclusion rests on, with its verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConclusionClaim {
    /// The claim's id.
    pub id: String,
    /// Its verdict.
    pub verdict: Verdict,
}

/// A conclusion of the paper, the claims it rests on with their verdicts, and its standing
/// by rule: `inconsistent` when any of them is, `reproduced` when all are, otherwise
/// `not-reproducible`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConclusionRow {
    /// Its id.
    pub id: String,
    /// The conclusion as the paper draws it.
    pub text: String,
    /// Its standing by rule.
    pub standing: Verdict,
    /// The claims, in the order listed.
    pub claims: Vec<ConclusionClaim>,
    /// `3 claims: 1 reproduced, 2 inconsistent`.
    pub counts: String,
    /// Its note, or empty.
    pub note: String,
}

/// Study values named by relations, per check and per claim (in file order).
pub struct Constants<'a> {
    /// Per check, in file order.
    pub checks: &'a [Vec<(String, f64)>],
    /// Per claim, in file order.
    pub claims: &'a [Vec<(String, f64)>],
}

/// Decide `lhs OP rhs`: over the printed tolerances when it names claims, else exactly.
fn decide(
    text: &str,
    op: crate::relation::Op,
    lhs: &crate::expr::Expr,
    rhs: &crate::expr::Expr,
    values: (f64, f64),
    paper: &Paper,
    constants: &[(String, f64)],
) -> Decided {
    let mut members: Vec<CheckMember> = Vec::new();
    for (n, _) in lhs.names().into_iter().chain(rhs.names()) {
        if let Some(c) = paper
            .claims
            .iter()
            .find(|c| c.id == n && c.statement.is_none())
            && !members.iter().any(|m| m.id == n)
        {
            members.push(CheckMember {
                id: &c.id,
                paper: &c.paper,
                unit: c.unit,
                tolerance: c.tolerance,
            });
        }
    }
    if members.is_empty() {
        return Decided::exact(text, op, values.0, values.1);
    }
    let rel = crate::relation::Relation {
        text: text.to_string(),
        lhs: lhs.clone(),
        op,
        rhs: rhs.clone(),
    };
    let out = check_relation(&rel, &members, constants);
    Decided {
        holds: out.agree,
        detail: out.detail,
    }
}

/// Judge every claim and every check of the paper in `file` into the report model.
/// `values` are each claim's expressions evaluated (SI; ours, then its readings, then its
/// relation's sides), `results` the studies' result trees in file order.
pub fn report(
    file: &Path,
    paper: &Paper,
    values: &[Vec<f64>],
    constants: &Constants,
    results: &[Node],
) -> Report {
    let mut failed: Vec<Vec<String>> = vec![Vec::new(); paper.claims.len()];
    let mut checks = Vec::new();
    for (ci, ch) in paper.checks.iter().enumerate() {
        let members: Vec<CheckMember> = ch
            .claims
            .iter()
            .map(|&i| {
                let c = &paper.claims[i];
                CheckMember {
                    id: &c.id,
                    paper: &c.paper,
                    unit: c.unit,
                    tolerance: c.tolerance,
                }
            })
            .collect();
        let out = match &ch.relation {
            Some(rel) => check_relation(
                rel,
                &members,
                constants.checks.get(ci).map_or(&[][..], |c| c),
            ),
            None => check(&members),
        };
        if !out.agree {
            for &i in &ch.claims {
                failed[i].push(format!("check `{}` failed: {}", ch.id, out.detail));
            }
        }
        checks.push(CheckRow {
            id: ch.id.clone(),
            claims: ch
                .claims
                .iter()
                .map(|&i| paper.claims[i].id.clone())
                .collect(),
            agree: out.agree,
            detail: out.detail,
            note: ch.note.clone().unwrap_or_default(),
        });
    }
    let mut counts = Counts::default();
    let rows: Vec<Row> = paper
        .claims
        .iter()
        .zip(values)
        .zip(failed)
        .enumerate()
        .map(|(ci, ((c, v), failed_checks))| {
            let consts = constants.claims.get(ci).map_or(&[][..], |c| c);
            // Values come in the order of the claim's expressions: ours, readings, holds.
            let mut v = v.iter().copied();
            let ours = c.ours.as_ref().and_then(|_| v.next());
            let readings = c
                .readings
                .iter()
                .map(|r| {
                    let value = v.next().unwrap_or(f64::NAN);
                    let decided = match (r.kind, &r.rhs) {
                        (crate::paper::ReadingKind::Holds(op), Some(rhs)) => {
                            let rv = v.next().unwrap_or(f64::NAN);
                            Some(decide(
                                &r.expr.text,
                                op,
                                &r.expr.expr,
                                &rhs.expr,
                                (value, rv),
                                paper,
                                consts,
                            ))
                        }
                        _ => None,
                    };
                    ReadingInput {
                        name: &r.name,
                        kind: r.kind,
                        value,
                        decided,
                        tolerance: r.tolerance,
                        informative: r.informative,
                    }
                })
                .collect();
            let statement = c.statement.as_deref().map(|text| StatementInput {
                text,
                holds: c.holds.as_ref().map(|h| {
                    let l = v.next().unwrap_or(f64::NAN);
                    let r = v.next().unwrap_or(f64::NAN);
                    decide(
                        &h.text,
                        h.op,
                        &h.lhs.expr,
                        &h.rhs.expr,
                        (l, r),
                        paper,
                        consts,
                    )
                }),
            });
            let j = judge(&ClaimInput {
                paper: &c.paper,
                unit: c.unit,
                tolerance: c.tolerance,
                ours,
                readings,
                statement,
                needs: c.needs.as_deref(),
                note: c.note.as_deref(),
                failed_checks,
            });
            counts.claims += 1;
            match j.verdict {
                Verdict::Reproduced => counts.reproduced += 1,
                Verdict::Inconsistent => counts.inconsistent += 1,
                Verdict::NotReproducible => counts.not_reproducible += 1,
            }
            let mut answers: Vec<String> = c.ours.iter().map(|o| o.text.clone()).collect();
            answers.extend(
                c.readings
                    .iter()
                    .map(|r| format!("{}: {}", r.name, r.expr.text)),
            );
            answers.extend(c.holds.iter().map(|h| format!("holds {}", h.text)));
            if let Some(n) = &c.needs {
                answers.push(format!("needs {n}"));
            }
            let answer = answers.join("; ");
            Row {
                id: c.id.clone(),
                source: c.source.clone(),
                quantity: c.quantity.clone(),
                paper: c.paper.text.clone(),
                ours: j.ours,
                unit: c.unit.name.to_string(),
                verdict: j.verdict,
                reason: j.reason,
                answer,
                tolerance: if c.statement.is_some() {
                    "-".to_string()
                } else {
                    c.tolerance.describe(&c.paper, c.unit)
                },
            }
        })
        .collect();
    let studies = paper
        .studies
        .iter()
        .zip(results)
        .map(|(s, r)| StudyRow {
            id: s.id.clone(),
            task: s.task.name().to_string(),
            graph: s.graph_text.clone(),
            settings: settings(s),
            summary: summary(&s.task, r),
            note: s.note.clone().unwrap_or_default(),
        })
        .collect();
    let conclusions = paper
        .conclusions
        .iter()
        .map(|c| {
            let claims: Vec<ConclusionClaim> = c
                .claims
                .iter()
                .map(|&i| ConclusionClaim {
                    id: rows[i].id.clone(),
                    verdict: rows[i].verdict,
                })
                .collect();
            let n = |v: Verdict| claims.iter().filter(|k| k.verdict == v).count();
            let standing = if n(Verdict::Inconsistent) > 0 {
                Verdict::Inconsistent
            } else if n(Verdict::Reproduced) == claims.len() {
                Verdict::Reproduced
            } else {
                Verdict::NotReproducible
            };
            let mut parts = Vec::new();
            for v in [
                Verdict::Reproduced,
                Verdict::Inconsistent,
                Verdict::NotReproducible,
            ] {
                if n(v) > 0 {
                    parts.push(format!("{} {}", n(v), v.word()));
                }
            }
            ConclusionRow {
                id: c.id.clone(),
                text: c.text.clone(),
                standing,
                counts: format!(
                    "{} claim{}: {}",
                    claims.len(),
                    if claims.len() == 1 { "" } else { "s" },
                    parts.join(", ")
                ),
                claims,
                note: c.note.clone().unwrap_or_default(),
            }
        })
        .collect();
    Report {
        conclusions,
        title: paper.title.clone(),
        citation: paper.citation.clone(),
        note: paper.note.clone().unwrap_or_default(),
        file: file.display().to_string(),
        counts,
        studies,
        rows,
        checks,
    }
}

fn settings(s: &crate::study::Study) -> String {
    let mut parts: Vec<String> = s
        .params
        .iter()
        .map(|o| format!("{} = {}", o.name, o.value))
        .collect();
    match &s.task {
        Task::Mobility {
            rank_tolerance,
            finite,
        } => {
            parts.push(format!("rank tolerance {rank_tolerance:e}"));
            if !finite {
                parts.push("no finite-mobility analysis".to_string());
            }
        }
        Task::Measure { name, options, .. } => {
            parts.push(format!("measurement {name}"));
            parts.extend(options.0.iter().map(|(k, v)| format!("{k} = {v}")));
        }
        Task::Solve {
            set, rate, accel, ..
        } => {
            for (what, list) in [("set", set), ("rate", rate), ("accel", accel)] {
                for a in list {
                    parts.push(format!("{what} {} = {}", a.joint, sig(a.value, 6)));
                }
            }
        }
        Task::Structure { set, modes } => {
            for a in set {
                parts.push(format!("set {} = {}", a.joint, sig(a.value, 6)));
            }
            parts.push(format!("{modes} modes"));
        }
        Task::Simulate {
            input,
            from,
            to,
            duration,
            steps,
            profile,
            ..
        } => parts.push(format!(
            "{input} from {} to {} in {} s, {steps} steps, {profile}",
            sig(*from, 6),
            sig(*to, 6),
            sig(*duration, 6)
        )),
    }
    parts.join("; ")
}

fn num(r: &Node, key: &str) -> Option<f64> {
    match r {
        Node::Map(m) => m.iter().find(|(k, _)| k == key).and_then(|(_, n)| match n {
            Node::Leaf(Value::Num(x)) => Some(*x),
            _ => None,
        }),
        _ => None,
    }
}

fn summary(task: &Task, r: &Node) -> String {
    let n = |k: &str| num(r, k).map_or("-".to_string(), |x| sig(x, 4));
    match task {
        Task::Mobility { .. } => format!(
            "mobility {}, rank {}, finite mobility {}, Grübler–Kutzbach {}",
            n("mobility"),
            n("rank"),
            n("finite_mobility"),
            n("gruebler_kutzbach")
        ),
        Task::Solve { .. } => format!(
            "converged in {} continuation steps, closure residual {}",
            n("steps"),
            num(r, "residual").map_or("-".to_string(), |x| format!("{x:.1e}"))
        ),
        Task::Simulate {
            steps, duration, ..
        } => {
            format!("{} samples over {} s", steps + 1, sig(*duration, 6))
        }
        Task::Structure { .. } => format!(
            "{} nodes, {} elements, mass {} kg; {} mechanisms, {} states of self-stress",
            n("nodes"),
            n("elements"),
            n("mass"),
            n("mechanism_modes"),
            n("self_stress_states")
        ),
        Task::Measure { name, .. } => format!("measured by `{name}`"),
    }
}

/// A CSV field (RFC 4180): quoted when it holds a comma, a quote or a line break, quotes
/// doubled.
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// `audit.csv`: the header, then one line per claim in file order (lines end in `\n`, as
/// every CSV screwkit writes).
pub fn audit_csv(rows: &[Row]) -> String {
    let mut out = format!("{AUDIT_CSV_HEADER}\n");
    for r in rows {
        let fields = [
            &r.id,
            &r.source,
            &r.quantity,
            &r.paper,
            &r.ours,
            &r.unit,
            r.verdict.word(),
            &r.reason,
        ];
        let line: Vec<String> = fields.iter().map(|f| csv_field(f)).collect();
        out.push_str(&line.join(","));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_are_quoted_as_rfc_4180_says() {
        assert_eq!(csv_field("plain"), "plain");
        assert_eq!(csv_field("a, b"), "\"a, b\"");
        assert_eq!(
            csv_field("the \"skew isogram\""),
            "\"the \"\"skew isogram\"\"\""
        );
        assert_eq!(csv_field("two\nlines"), "\"two\nlines\"");
        let row = Row {
            id: "x".into(),
            source: "Bennett, 1903".into(),
            quantity: "q".into(),
            paper: "1".into(),
            ours: "1".into(),
            unit: "-".into(),
            verdict: Verdict::NotReproducible,
            reason: "r".into(),
            answer: String::new(),
            tolerance: String::new(),
        };
        assert_eq!(
            audit_csv(&[row]),
            "id,source,quantity,paper,ours,unit,verdict,reason\nx,\"Bennett, 1903\",q,1,1,-,not-reproducible,r\n"
        );
    }
}
