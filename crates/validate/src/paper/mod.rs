//! `paper.toml`: the raw file with spans (unknown fields refused), then checked into a
//! [`Paper`] whose every error points at the offending value with a hint.
//!
//! Names inside `ours` are resolved later, against the studies' result shapes
//! ([`crate::resolve`]); here they are only parsed.

use crate::error::{PaperError, PaperErrorKind as K, Span};
use crate::expr::{self, Expr};
use crate::study::Study;
use crate::units::{self, Unit};
use crate::verdict::{Printed, Tolerance};
use serde::Deserialize;
use serde::de::{self, Deserializer, MapAccess, Visitor};

mod studies;
use serde_spanned::Spanned;
use std::collections::HashMap;
use std::fmt;
use std::path::{Path, PathBuf};
use studies::study;
pub use studies::value;

type SStr = Spanned<String>;
type SVal = Spanned<toml::Value>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPaper {
    paper: Option<Spanned<RawMeta>>,
    #[serde(default)]
    study: Vec<Spanned<RawStudy>>,
    #[serde(default)]
    claim: Vec<Spanned<RawClaim>>,
    #[serde(default)]
    check: Vec<Spanned<RawCheck>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMeta {
    title: Option<SStr>,
    citation: Option<SStr>,
    note: Option<SStr>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStudy {
    id: Option<SStr>,
    graph: Option<SStr>,
    params: Option<Spanned<Entries>>,
    task: Option<SStr>,
    set: Option<Spanned<Entries>>,
    rate: Option<Spanned<Entries>>,
    accel: Option<Spanned<Entries>>,
    inputs: Option<Spanned<Vec<SStr>>>,
    input: Option<SStr>,
    from: Option<SVal>,
    to: Option<SVal>,
    duration: Option<SVal>,
    steps: Option<Spanned<i64>>,
    profile: Option<SStr>,
    rank_tolerance: Option<Spanned<f64>>,
    note: Option<SStr>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawClaim {
    id: Option<SStr>,
    source: Option<SStr>,
    quantity: Option<SStr>,
    paper: Option<SVal>,
    unit: Option<SStr>,
    ours: Option<SStr>,
    needs: Option<SStr>,
    tolerance: Option<SVal>,
    note: Option<SStr>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCheck {
    id: Option<SStr>,
    claims: Option<Spanned<Vec<SStr>>>,
    note: Option<SStr>,
}

/// A table in the order written, each value with its span.
#[derive(Debug, Default)]
struct Entries(Vec<(String, SVal)>);

impl<'de> Deserialize<'de> for Entries {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Entries;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a table of names and values, e.g. { O2 = \"90 deg\" }")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Entries, A::Error> {
                let mut out = Vec::new();
                while let Some(key) = map.next_key::<String>()? {
                    let value: SVal = map
                        .next_value()
                        .map_err(|e: A::Error| de::Error::custom(format!("`{key}`: {e}")))?;
                    out.push((key, value));
                }
                Ok(Entries(out))
            }
        }
        d.deserialize_map(V)
    }
}

/// The checked paper.
#[derive(Debug, Clone)]
pub struct Paper {
    pub title: String,
    pub citation: String,
    pub note: Option<String>,
    pub studies: Vec<Study>,
    pub claims: Vec<Claim>,
    pub checks: Vec<Check>,
}

/// One printed number and what answers it.
#[derive(Debug, Clone)]
pub struct Claim {
    pub id: String,
    pub span: Span,
    pub source: String,
    pub quantity: String,
    pub paper: Printed,
    pub unit: Unit,
    pub tolerance: Tolerance,
    pub ours: Option<Ours>,
    pub needs: Option<String>,
    pub note: Option<String>,
}

/// An `ours` expression and where its text starts in the file (expression offsets + `base`
/// are file offsets; `whole` is the string's span, used when the text has escapes).
#[derive(Debug, Clone)]
pub struct Ours {
    pub text: String,
    pub expr: Expr,
    pub base: Option<usize>,
    pub whole: Span,
}

impl Ours {
    /// An expression span as a span of the file.
    pub fn file_span(&self, s: &expr::Span) -> Span {
        match self.base {
            Some(b) => b + s.start..b + s.end.max(s.start),
            None => self.whole.clone(),
        }
    }
}

/// Printed numbers that must agree.
#[derive(Debug, Clone)]
pub struct Check {
    pub id: String,
    pub span: Span,
    /// Indices into [`Paper::claims`].
    pub claims: Vec<usize>,
    pub note: Option<String>,
}

fn missing(field: &str, span: &Span, what: &str, help: &str) -> PaperError {
    PaperError::new(K::MissingField, format!("{what} has no `{field}`"))
        .at(span.start..span.start + 1, format!("this {what}"))
        .help(help.to_string())
}

fn toml_error(e: toml::de::Error) -> PaperError {
    let message = e.message().trim().to_string();
    let (kind, label, help) = if message.contains("unknown field") {
        (
            K::UnknownField,
            "unknown field",
            "remove it or correct its spelling; the fields this table accepts are listed above",
        )
    } else if message.contains("missing field") {
        (K::MissingField, "here", "add the missing field")
    } else if message.contains("invalid type") {
        (
            K::BadValue,
            "wrong type",
            "see the format in `screwkit validate --help`",
        )
    } else {
        (
            K::Syntax,
            "invalid TOML",
            "fix the TOML syntax at this place (see https://toml.io for the rules)",
        )
    };
    let mut err = PaperError::new(kind, message).help(help);
    if let Some(span) = e.span() {
        err = err.at(span, label);
    }
    err
}

/// Where an expression string's text starts in the file, when the file holds it verbatim
/// (no escapes): one past the opening quote.
fn content_start(text: &str, span: &Span, value: &str) -> Option<usize> {
    let raw = text.get(span.clone())?;
    for q in ["\"\"\"", "'''", "\"", "'"] {
        if raw.starts_with(q) && raw.ends_with(q) && raw.len() >= 2 * q.len() {
            let inner = &raw[q.len()..raw.len() - q.len()];
            return (inner == value).then_some(span.start + q.len());
        }
    }
    None
}

/// Parse and check `paper.toml`. `dir` is the directory graph paths are relative to.
pub fn parse(text: &str, dir: &Path) -> Result<Paper, PaperError> {
    let raw: RawPaper = toml::from_str(text).map_err(toml_error)?;
    let Some(meta) = raw.paper else {
        return Err(
            PaperError::new(K::MissingField, "the file has no [paper] table")
                .at(0..0, "here")
                .help("start with [paper] title = \"…\" citation = \"…\""),
        );
    };
    let mspan = meta.span();
    let meta = meta.into_inner();
    let title = meta
        .title
        .ok_or_else(|| missing("title", &mspan, "[paper]", "add title = \"…\""))?;
    let citation = meta.citation.ok_or_else(|| {
        missing(
            "citation",
            &mspan,
            "[paper]",
            "add citation = \"…\" (authors, title, venue, year)",
        )
    })?;

    let mut studies = Vec::new();
    let mut seen: HashMap<String, Span> = HashMap::new();
    for s in raw.study {
        let st = study(s, dir)?;
        unique(&mut seen, &st.id, &st.id_span, "study")?;
        studies.push(st);
    }
    let mut claims = Vec::new();
    let mut seen: HashMap<String, Span> = HashMap::new();
    for c in raw.claim {
        let cl = claim(c, text)?;
        unique(&mut seen, &cl.id, &cl.span, "claim")?;
        claims.push(cl);
    }
    let mut checks = Vec::new();
    let mut seen_checks: HashMap<String, Span> = HashMap::new();
    for c in raw.check {
        let ch = check(c, &claims)?;
        unique(&mut seen_checks, &ch.id, &ch.span, "check")?;
        checks.push(ch);
    }
    Ok(Paper {
        title: title.into_inner(),
        citation: citation.into_inner(),
        note: meta.note.map(Spanned::into_inner),
        studies,
        claims,
        checks,
    })
}

fn unique(
    seen: &mut HashMap<String, Span>,
    id: &str,
    span: &Span,
    what: &str,
) -> Result<(), PaperError> {
    if seen.contains_key(id) {
        return Err(PaperError::new(
            K::DuplicateId,
            format!("a second {what} with the id `{id}`"),
        )
        .at(span.clone(), "repeated id")
        .help(format!("every {what} needs its own id")));
    }
    seen.insert(id.to_string(), span.clone());
    Ok(())
}

fn id(raw: Option<SStr>, span: &Span, what: &str) -> Result<(String, Span), PaperError> {
    let id = raw.ok_or_else(|| missing("id", span, what, "add id = \"…\" (unique)"))?;
    let s = id.span();
    let id = id.into_inner();
    if id.trim().is_empty() || id.contains(char::is_whitespace) {
        return Err(PaperError::new(
            K::BadValue,
            format!("the {what} id `{id}` is empty or holds spaces"),
        )
        .at(s, "bad id")
        .help("ids are words joined by dots, dashes or underscores: `fig3.coupler_angle`"));
    }
    Ok((id, s))
}

fn claim(c: Spanned<RawClaim>, text: &str) -> Result<Claim, PaperError> {
    let span = c.span();
    let r = c.into_inner();
    let (id, id_span) = id(r.id, &span, "[[claim]]")?;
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
            "add paper = \"15.3\": the value exactly as printed",
        )
    })?;
    let paper = match paper_v.get_ref() {
        toml::Value::String(s) => Printed::parse(s).map_err(|why| {
            PaperError::new(K::BadValue, why)
                .at(paper_v.span(), "not a printed number")
                .help("write the number exactly as printed, e.g. paper = \"0.01048\" or \"1.5e-3\"")
        })?,
        _ => {
            return Err(PaperError::new(K::BadValue, "`paper` is the printed text, in quotes")
                .at(paper_v.span(), "not a string")
                .help("quote it, with the digits the paper prints: paper = \"15.30\" (its digits set the tolerance)"));
        }
    };
    let unit = units::unit(unit_s.get_ref()).ok_or_else(|| {
        PaperError::new(
            K::UnknownUnit,
            format!("unknown unit `{}`", unit_s.get_ref()),
        )
        .at(unit_s.span(), "unknown unit")
        .help(format!("the units are: {}", units::names()))
    })?;
    let tolerance = match &r.tolerance {
        None => Tolerance::Printed,
        Some(t) => tolerance(t)?,
    };
    let ours = match r.ours {
        None => None,
        Some(o) => {
            let whole = o.span();
            let text_o = o.into_inner();
            let base = content_start(text, &whole, &text_o);
            let expr = expr::parse(&text_o).map_err(|e| {
                let at = match base {
                    Some(b) => b + e.span.start..b + e.span.end,
                    None => whole.clone(),
                };
                PaperError::new(K::Expression, format!("`ours`: {}", e.message))
                    .at(at, "here")
                    .help(e.help)
            })?;
            Some(Ours {
                text: text_o,
                expr,
                base,
                whole,
            })
        }
    };
    let needs = r.needs.map(Spanned::into_inner);
    if ours.is_none() && needs.is_none() {
        return Err(PaperError::new(
            K::NoOurs,
            format!("claim `{id}` has neither `ours` nor `needs`"),
        )
        .at(id_span, "this claim")
        .help(
            "add ours = \"STUDY.PATH\" (what answers it) or needs = \"…\" (what the paper omits)",
        ));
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
        needs,
        note: r.note.map(Spanned::into_inner),
    })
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

fn check(c: Spanned<RawCheck>, claims: &[Claim]) -> Result<Check, PaperError> {
    let span = c.span();
    let r = c.into_inner();
    let (id, id_span) = id(r.id, &span, "[[check]]")?;
    let list = r.claims.ok_or_else(|| {
        missing(
            "claims",
            &span,
            "[[check]]",
            "add claims = [\"a\", \"b\"]: the claims whose printed numbers must agree",
        )
    })?;
    let lspan = list.span();
    let mut out: Vec<usize> = Vec::new();
    for name in list.into_inner() {
        let Some(i) = claims.iter().position(|c| c.id == *name.get_ref()) else {
            return Err(PaperError::new(
                K::UnknownClaim,
                format!("check `{id}` names no claim `{}`", name.get_ref()),
            )
            .at(name.span(), "unknown claim")
            .help("name claims declared by [[claim]] ids in this file"));
        };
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
        note: r.note.map(Spanned::into_inner),
    })
}

/// The paper's name for the default report directory: the directory of `paper.toml`, or the
/// file's stem for another name.
pub fn name_of(file: &Path) -> String {
    let stem = file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    if stem == "paper"
        && let Some(dir) = file
            .parent()
            .and_then(|d| d.canonicalize().ok().or_else(|| Some(d.to_path_buf())))
        && let Some(name) = dir.file_name()
    {
        return name.to_string_lossy().into_owned();
    }
    if stem.is_empty() {
        "paper".to_string()
    } else {
        stem
    }
}

/// `DIR_OR_FILE` as a file: `DIR/paper.toml` for a directory.
pub fn paper_file(arg: &Path) -> PathBuf {
    if arg.is_dir() {
        arg.join("paper.toml")
    } else {
        arg.to_path_buf()
    }
}
