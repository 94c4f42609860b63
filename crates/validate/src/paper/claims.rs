//! `[[claim]]` and `[[check]]` tables (also as expanded from a `[[table]]`): printed numbers
//! or statements, what answers them (`ours`, `readings`, `holds`, `needs`), tolerances, and
//! checks between printed numbers.

use super::{
    Check, Claim, Conclusion, Holds, Ours, RawCheck, RawClaim, RawConclusion, RawReading, Reading,
    ReadingKind, SStr, SVal, content_start, id, missing,
};
use crate::error::{PaperError, PaperErrorKind as K, Span};
use crate::expr;
use crate::relation;
use crate::units;
use crate::verdict::{Printed, Tolerance};
use serde_spanned::Spanned;

/// Parse a string field with `parse`, an error located in the file: at the offending part
/// when the file holds the text verbatim, else at the whole string. Gives the text, where its
/// content starts in the file, its span and the parsed value.
fn located<T>(
    o: SStr,
    text: &str,
    field: &str,
    parse: impl Fn(&str) -> Result<T, expr::ExprError>,
) -> Result<(String, Option<usize>, Span, T), PaperError> {
    let whole = o.span();
    let text_o = o.into_inner();
    let base = content_start(text, &whole, &text_o);
    let parsed = parse(&text_o).map_err(|e| {
        let at = match base {
            Some(b) => b + e.span.start..b + e.span.end,
            None => whole.clone(),
        };
        PaperError::new(K::Expression, format!("`{field}`: {}", e.message))
            .at(at, "here")
            .help(e.help)
    })?;
    Ok((text_o, base, whole, parsed))
}

/// An expression string as [`Ours`]: `field` names it in errors.
fn expression(o: SStr, text: &str, field: &str) -> Result<Ours, PaperError> {
    let (text, base, whole, expr) = located(o, text, field, expr::parse)?;
    Ok(Ours {
        text,
        expr,
        base,
        whole,
    })
}

/// A relation string, its sides as [`Ours`] over the same text.
fn relation_of(o: SStr, text: &str, field: &str) -> Result<Holds, PaperError> {
    let (text, base, whole, r) = located(o, text, field, relation::parse)?;
    let side = |expr| Ours {
        text: text.clone(),
        expr,
        base,
        whole: whole.clone(),
    };
    Ok(Holds {
        op: r.op,
        lhs: side(r.lhs),
        rhs: side(r.rhs),
        text: text.clone(),
    })
}

fn reading(r: Spanned<RawReading>, text: &str) -> Result<Reading, PaperError> {
    let span = r.span();
    let r = r.into_inner();
    let name = r.reading.ok_or_else(|| {
        missing(
            "reading",
            &span,
            "reading",
            "name the reading: reading = \"ring frame (ring axis fixed)\"",
        )
    })?;
    let given: Vec<(Option<ReadingKind>, SStr, &str)> = [
        (Some(ReadingKind::Value), r.ours, "ours"),
        (Some(ReadingKind::AtLeast), r.at_least, "at_least"),
        (Some(ReadingKind::AtMost), r.at_most, "at_most"),
        (None, r.holds, "holds"),
    ]
    .into_iter()
    .filter_map(|(k, v, f)| v.map(|v| (k, v, f)))
    .collect();
    let mut given = given.into_iter();
    let Some((kind, e, field)) = given.next() else {
        return Err(PaperError::new(
            K::NoOurs,
            format!("reading `{}` has no answer", name.get_ref()),
        )
        .at(name.span(), "this reading")
        .help("give ours = \"…\" (a value), at_least = \"…\" or at_most = \"…\" (a bound the printed value must respect), or holds = \"A <= B\" (a statement)"));
    };
    if let Some((_, e2, f2)) = given.next() {
        return Err(PaperError::new(
            K::BadValue,
            format!("reading `{}` has both `{field}` and `{f2}`", name.get_ref()),
        )
        .at(e2.span(), "a second answer")
        .help("one answer a reading: split it into two readings"));
    }
    let tolerance = r.tolerance.as_ref().map(tolerance).transpose()?;
    let informative = r.informative.is_some_and(|b| *b.get_ref());
    let name = name.into_inner();
    Ok(match kind {
        Some(kind) => Reading {
            expr: expression(e, text, field)?,
            rhs: None,
            name,
            kind,
            tolerance,
            informative,
        },
        None => {
            let h = relation_of(e, text, "holds")?;
            Reading {
                expr: h.lhs,
                rhs: Some(h.rhs),
                name,
                kind: ReadingKind::Holds(h.op),
                tolerance,
                informative,
            }
        }
    })
}

/// The names in a claim's relations that are other claims' ids: a statement may rest on the
/// paper's own printed numbers.
pub fn holds_names<'a>(c: &'a Claim, claims: &[Claim]) -> Vec<&'a str> {
    let mut out: Vec<&str> = Vec::new();
    let mut add = |o: &'a Ours| {
        for (n, _) in o.expr.names() {
            if claims.iter().any(|k| k.id == n && k.statement.is_none()) && !out.contains(&n) {
                out.push(n);
            }
        }
    };
    if let Some(h) = &c.holds {
        add(&h.lhs);
        add(&h.rhs);
    }
    for r in &c.readings {
        if let Some(rhs) = &r.rhs {
            add(&r.expr);
            add(rhs);
        }
    }
    out
}

/// Check one claim table. `row` says where a claim expanded from a `[[table]]` comes from.
pub(super) fn claim(
    c: Spanned<RawClaim>,
    text: &str,
    row: Option<String>,
) -> Result<Claim, PaperError> {
    let span = c.span();
    let r = c.into_inner();
    let (id, id_span) = id(r.id, &span, "[[claim]]")?;
    if let Some(cols) = &r.columns {
        return Err(PaperError::new(
            K::UnknownField,
            "`columns` belongs to a [[table.claim]], not to a [[claim]]",
        )
        .at(cols.span(), "not here")
        .help("move the claim into a [[table]] with file = \"….csv\", or remove `columns`"));
    }
    let need = |v: Option<SStr>, f: &str, hint: &str| {
        v.ok_or_else(|| missing(f, &span, "[[claim]]", hint))
    };
    let source = need(
        r.source,
        "source",
        "add source = \"Table 2\": where the paper prints it",
    )?;
    let quantity = need(
        r.quantity,
        "quantity",
        "add quantity = \"…\": what the number is",
    )?;
    let statement = r.statement;
    let (paper, unit) = if let Some(st) = &statement {
        if let Some(p) = &r.paper {
            return Err(PaperError::new(
                K::BadValue,
                format!("claim `{id}` has both `paper` and `statement`"),
            )
            .at(p.span(), "a second answer")
            .help("a claim is a printed number (`paper`) or a statement the paper makes (`statement`), not both"));
        }
        for (present, f) in [
            (r.ours.is_some(), "ours"),
            (r.tolerance.is_some(), "tolerance"),
        ] {
            if present {
                return Err(PaperError::new(
                    K::UnknownField,
                    format!("claim `{id}`: a statement takes no `{f}`"),
                )
                .at(st.span(), "a statement")
                .help("a statement is decided by holds = \"A <= B\" over study values, or needs = \"…\""));
            }
        }
        let printed = Printed {
            text: st.get_ref().clone(),
            value: f64::NAN,
            half_unit: 0.0,
            significant: 0,
        };
        let unit = match &r.unit {
            None => units::unit("-").expect("the pure number"),
            Some(u) => unit_of(u)?,
        };
        (printed, unit)
    } else {
        if let Some(h) = &r.holds {
            return Err(PaperError::new(
                K::UnknownField,
                format!("claim `{id}`: `holds` decides a statement, not a printed number"),
            )
            .at(h.span(), "not for a number")
            .help("write statement = \"…\" for what the paper states, or compare the number with ours = \"…\""));
        }
        let unit_s = need(
            r.unit,
            "unit",
            "add unit = \"mm\" (the printed unit; \"-\" for a pure number)",
        )?;
        let paper_v = r.paper.ok_or_else(|| {
            missing(
                "paper",
                &span,
                "[[claim]]",
                "add paper = \"15.3\": the value exactly as printed (or statement = \"…\")",
            )
        })?;
        (printed(&paper_v, row.as_deref())?, unit_of(&unit_s)?)
    };
    let tolerance = match &r.tolerance {
        None => Tolerance::Printed,
        Some(t) => tolerance(t)?,
    };
    let ours = r.ours.map(|o| expression(o, text, "ours")).transpose()?;
    let readings = match r.readings {
        None => Vec::new(),
        Some(list) => {
            if let Some(o) = &ours {
                return Err(PaperError::new(
                    K::BadValue,
                    format!("claim `{id}` has both `ours` and `readings`"),
                )
                .at(o.whole.clone(), "a second answer")
                .help("with readings, ours is one of them: move it into readings = [{ reading = \"…\", ours = \"…\" }]"));
            }
            let lspan = list.span();
            let v = list
                .into_inner()
                .into_iter()
                .map(|x| reading(x, text))
                .collect::<Result<Vec<_>, _>>()?;
            if v.is_empty() {
                return Err(PaperError::new(
                    K::BadValue,
                    format!("claim `{id}` has an empty `readings`"),
                )
                .at(lspan, "empty")
                .help("give at least one reading, or remove `readings`"));
            }
            let statement_reading = |r: &Reading| matches!(r.kind, ReadingKind::Holds(_));
            if let Some(bad) = v
                .iter()
                .find(|r| statement_reading(r) != statement.is_some())
            {
                return Err(PaperError::new(
                    K::BadValue,
                    format!("claim `{id}`: reading `{}` does not fit the claim", bad.name),
                )
                .at(bad.expr.whole.clone(), "this reading")
                .help(if statement.is_some() {
                    "a statement's readings decide it with holds = \"A <= B\""
                } else {
                    "a printed number's readings answer it with ours, at_least or at_most; holds is for statements"
                }));
            }
            v
        }
    };
    let holds = r.holds.map(|h| relation_of(h, text, "holds")).transpose()?;
    let needs = r.needs.map(Spanned::into_inner);
    // Informative readings are shown, not judged: they answer nothing.
    let judged_readings = readings.iter().any(|r| !r.informative);
    if ours.is_none() && !judged_readings && holds.is_none() && needs.is_none() {
        return Err(PaperError::new(
            K::NoOurs,
            format!("claim `{id}` has neither `ours` nor `needs`"),
        )
        .at(id_span, "this claim")
        .help(if statement.is_some() {
            "add holds = \"STUDY.PATH < STUDY.PATH\" (what decides it) or needs = \"…\" (what the paper omits)"
        } else {
            "add ours = \"STUDY.PATH\" (what answers it), readings = [ … ], or needs = \"…\" (what the paper omits)"
        }));
    }
    Ok(Claim {
        id,
        span: id_span,
        source: source.into_inner(),
        quantity: quantity.into_inner(),
        paper,
        unit,
        tolerance,
        ours,
        readings,
        statement: statement.map(Spanned::into_inner),
        holds,
        needs,
        note: r.note.map(Spanned::into_inner),
        row,
    })
}

fn unit_of(u: &SStr) -> Result<units::Unit, PaperError> {
    units::unit(u.get_ref()).ok_or_else(|| {
        PaperError::new(K::UnknownUnit, format!("unknown unit `{}`", u.get_ref()))
            .at(u.span(), "unknown unit")
            .help(format!("the units are: {}", units::names()))
    })
}

fn printed(paper_v: &SVal, row: Option<&str>) -> Result<Printed, PaperError> {
    let at = |why: String| match row {
        Some(r) => format!("{r}: {why}"),
        None => why,
    };
    match paper_v.get_ref() {
        toml::Value::String(s) => Printed::parse(s).map_err(|why| {
            PaperError::new(K::BadValue, at(why))
                .at(paper_v.span(), "not a printed number")
                .help("write the number exactly as printed, e.g. paper = \"0.01048\" or \"1.5e-3\"")
        }),
        _ => Err(PaperError::new(K::BadValue, "`paper` is the printed text, in quotes")
            .at(paper_v.span(), "not a string")
            .help("quote it, with the digits the paper prints: paper = \"15.30\" (its digits set the tolerance)")),
    }
}

fn tolerance(t: &SVal) -> Result<Tolerance, PaperError> {
    let bad = || {
        PaperError::new(
            K::BadValue,
            "a tolerance is \"printed\", \"exact\", { rel = R } or { abs = A }",
        )
        .at(t.span(), "bad tolerance")
        .help("e.g. tolerance = { rel = 0.05 } (5 %), or { abs = 0.005 } in the printed unit")
    };
    match t.get_ref() {
        toml::Value::String(s) if s == "printed" => Ok(Tolerance::Printed),
        toml::Value::String(s) if s == "exact" => Ok(Tolerance::Exact),
        toml::Value::Table(tab) if tab.len() == 1 => {
            let (k, v) = tab.iter().next().expect("one entry");
            let x = match v {
                toml::Value::Float(f) => *f,
                toml::Value::Integer(i) => *i as f64,
                _ => return Err(bad()),
            };
            if !(x.is_finite() && x >= 0.0) {
                return Err(bad());
            }
            match k.as_str() {
                "rel" => Ok(Tolerance::Relative(x)),
                "abs" => Ok(Tolerance::Absolute(x)),
                _ => Err(bad()),
            }
        }
        _ => Err(bad()),
    }
}

fn claim_index(claims: &[Claim], id: &str, name: &str, at: Span) -> Result<usize, PaperError> {
    let Some(i) = claims.iter().position(|c| c.id == name) else {
        return Err(PaperError::new(
            K::UnknownClaim,
            format!("check `{id}` names no claim `{name}`"),
        )
        .at(at, "unknown claim")
        .help("name claims declared by [[claim]] ids in this file"));
    };
    if claims[i].statement.is_some() {
        return Err(PaperError::new(
            K::BadValue,
            format!("check `{id}` names `{name}`, a statement: it has no printed number"),
        )
        .at(at, "a statement")
        .help("checks compare printed numbers"));
    }
    Ok(i)
}

/// Check one `[[check]]`: `claims` that must agree, or `holds`, a relation over them.
pub(super) fn check(
    c: Spanned<RawCheck>,
    claims: &[Claim],
    studies: &[crate::study::Study],
) -> Result<Check, PaperError> {
    let span = c.span();
    let r = c.into_inner();
    let (id, id_span) = id(r.id, &span, "[[check]]")?;
    if let Some(h) = r.holds {
        if let Some(l) = &r.claims {
            return Err(PaperError::new(
                K::BadValue,
                format!("check `{id}` has both `claims` and `holds`"),
            )
            .at(l.span(), "not with holds")
            .help("a relation names its claims itself: remove `claims`"));
        }
        let hspan = h.span();
        let rel = relation::parse(h.get_ref()).map_err(|e| {
            PaperError::new(
                K::Expression,
                format!("check `{id}`: `holds`: {}", e.message),
            )
            .at(hspan.clone(), "here")
            .help(e.help)
        })?;
        let mut out = Vec::new();
        let mut study_names = Vec::new();
        for (name, _) in rel.names() {
            let head = name.split('.').next().unwrap_or_default();
            if !claims.iter().any(|c| c.id == name) && studies.iter().any(|s| s.id == head) {
                study_names.push(name.to_string());
                continue;
            }
            out.push(claim_index(claims, &id, name, hspan.clone())?);
        }
        if out.is_empty() {
            return Err(PaperError::new(
                K::BadValue,
                format!("check `{id}`: `holds` names no claim"),
            )
            .at(hspan, "no claim")
            .help("name the claims whose printed numbers the relation is about, by id"));
        }
        return Ok(Check {
            id,
            span: id_span,
            claims: out,
            relation: Some(rel),
            study_names,
            note: r.note.map(Spanned::into_inner),
        });
    }
    let list = r.claims.ok_or_else(|| {
        missing(
            "claims",
            &span,
            "[[check]]",
            "add claims = [\"a\", \"b\"] (printed numbers that must agree) or holds = \"a <= b\"",
        )
    })?;
    let lspan = list.span();
    let mut out: Vec<usize> = Vec::new();
    for name in list.into_inner() {
        let i = claim_index(claims, &id, name.get_ref(), name.span())?;
        if out.contains(&i) {
            return Err(PaperError::new(
                K::DuplicateId,
                format!("check `{id}` names `{}` twice", name.get_ref()),
            )
            .at(name.span(), "repeated"));
        }
        if let Some(&first) = out.first()
            && claims[first].unit.dimension != claims[i].unit.dimension
        {
            return Err(PaperError::new(
                K::UnknownUnit,
                format!("check `{id}` compares `{}` ({}) with `{}` ({})", claims[first].id, claims[first].unit.name, claims[i].id, claims[i].unit.name),
            )
            .at(name.span(), "another dimension")
            .help("a check compares printed numbers of one quantity: their units must measure the same thing"));
        }
        out.push(i);
    }
    if out.len() < 2 {
        return Err(PaperError::new(
            K::BadValue,
            format!(
                "check `{id}` names {} claim(s); it compares at least two",
                out.len()
            ),
        )
        .at(lspan, "too few")
        .help("list two or more claim ids"));
    }
    Ok(Check {
        id,
        span: id_span,
        claims: out,
        relation: None,
        study_names: Vec::new(),
        note: r.note.map(Spanned::into_inner),
    })
}

/// Check one `[[conclusion]]`: its text and the claims it rests on.
pub(super) fn conclusion(
    c: Spanned<RawConclusion>,
    claims: &[Claim],
) -> Result<Conclusion, PaperError> {
    let span = c.span();
    let r = c.into_inner();
    let (id, _) = id(r.id, &span, "[[conclusion]]")?;
    let text = r.text.ok_or_else(|| {
        missing(
            "text",
            &span,
            "[[conclusion]]",
            "add text = \"…\": the conclusion as the paper draws it",
        )
    })?;
    let list = r.claims.ok_or_else(|| {
        missing(
            "claims",
            &span,
            "[[conclusion]]",
            "add claims = [\"a\", \"b\"]: the claims it rests on",
        )
    })?;
    let lspan = list.span();
    let mut out = Vec::new();
    for name in list.into_inner() {
        let Some(i) = claims.iter().position(|c| c.id == *name.get_ref()) else {
            return Err(PaperError::new(
                K::UnknownClaim,
                format!("conclusion `{id}` names no claim `{}`", name.get_ref()),
            )
            .at(name.span(), "unknown claim")
            .help("name claims declared in this file (or expanded from its tables) by id"));
        };
        if !out.contains(&i) {
            out.push(i);
        }
    }
    if out.is_empty() {
        return Err(
            PaperError::new(K::BadValue, format!("conclusion `{id}` rests on no claim"))
                .at(lspan, "empty")
                .help("list the claims it rests on"),
        );
    }
    Ok(Conclusion {
        id,
        text: text.into_inner(),
        claims: out,
        note: r.note.map(Spanned::into_inner),
    })
}
