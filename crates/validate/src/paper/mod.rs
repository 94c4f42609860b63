//! `paper.toml`: the raw file with spans (unknown fields refused), then checked into a
//! [`Paper`] whose every error points at the offending value with a hint.
//!
//! Names inside `ours` are resolved later, against the studies' result shapes
//! (`resolve` in the crate root); here they are only parsed.

use crate::error::{PaperError, PaperErrorKind as K, Span};
use crate::expr::{self, Expr};
use crate::study::Study;
use crate::units::Unit;
use crate::verdict::{Printed, Tolerance};
pub use claims::holds_names;
use serde::Deserialize;
use serde::de::{self, Deserializer, MapAccess, Visitor};

mod claims;
mod studies;
mod tables;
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
    #[serde(default)]
    table: Vec<Spanned<RawTable>>,
    #[serde(default)]
    conclusion: Vec<Spanned<RawConclusion>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConclusion {
    id: Option<SStr>,
    text: Option<SStr>,
    claims: Option<Spanned<Vec<SStr>>>,
    note: Option<SStr>,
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
    finite: Option<Spanned<bool>>,
    /// structure: how many natural frequencies (default 6, as `screwkit structure`).
    modes: Option<Spanned<i64>>,
    measurement: Option<SStr>,
    options: Option<Spanned<Entries>>,
    note: Option<SStr>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawClaim {
    id: Option<SStr>,
    source: Option<SStr>,
    quantity: Option<SStr>,
    paper: Option<SVal>,
    statement: Option<SStr>,
    unit: Option<SStr>,
    ours: Option<SStr>,
    readings: Option<Spanned<Vec<Spanned<RawReading>>>>,
    holds: Option<SStr>,
    needs: Option<SStr>,
    tolerance: Option<SVal>,
    note: Option<SStr>,
    /// Only in a `[[table.claim]]`: the printed columns, one claim per cell.
    columns: Option<Spanned<Vec<SStr>>>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawReading {
    reading: Option<SStr>,
    ours: Option<SStr>,
    at_least: Option<SStr>,
    at_most: Option<SStr>,
    holds: Option<SStr>,
    tolerance: Option<SVal>,
    informative: Option<Spanned<bool>>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCheck {
    id: Option<SStr>,
    claims: Option<Spanned<Vec<SStr>>>,
    holds: Option<SStr>,
    note: Option<SStr>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTable {
    file: Option<SStr>,
    note: Option<SStr>,
    #[serde(default)]
    claim: Vec<Spanned<RawClaim>>,
    #[serde(default)]
    check: Vec<Spanned<RawCheck>>,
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
    /// The paper's title.
    pub title: String,
    /// How to cite it.
    pub citation: String,
    /// A note on the file as a whole.
    pub note: Option<String>,
    /// The computations, in file order.
    pub studies: Vec<Study>,
    /// The printed numbers and statements, in file order (tables' rows expanded).
    pub claims: Vec<Claim>,
    /// The `[[check]]`s.
    pub checks: Vec<Check>,
    /// The conclusions.
    pub conclusions: Vec<Conclusion>,
}

/// A conclusion the paper draws and the claims it rests on: its standing follows from their
/// verdicts ([`crate::audit::ConclusionRow`]).
#[derive(Debug, Clone)]
pub struct Conclusion {
    /// Its id.
    pub id: String,
    /// The conclusion as the paper draws it.
    pub text: String,
    /// Indices into [`Paper::claims`].
    pub claims: Vec<usize>,
    /// A note shown with it.
    pub note: Option<String>,
}

/// One printed number and what answers it.
#[derive(Debug, Clone)]
pub struct Claim {
    /// Its id (a table's rows: the table's id and the row's).
    pub id: String,
    /// Where it is in the file.
    pub span: Span,
    /// Where the paper prints it (`Table 2`, `abstract`).
    pub source: String,
    /// What the number is.
    pub quantity: String,
    /// The number as printed.
    pub paper: Printed,
    /// Its printed unit.
    pub unit: Unit,
    /// How far ours may lie from it, in the printed unit.
    pub tolerance: Tolerance,
    /// The expression over study values that answers it.
    pub ours: Option<Ours>,
    /// Answers under different readings of an ambiguous paper ([`Reading`]).
    pub readings: Vec<Reading>,
    /// A statement (`statement = "…"` instead of a printed number) and the relation over
    /// study values that decides it.
    pub statement: Option<String>,
    /// The relation that decides the statement.
    pub holds: Option<Holds>,
    /// What the paper omits that the claim needs (the verdict is then `not-reproducible`).
    pub needs: Option<String>,
    /// A note appended to the reason.
    pub note: Option<String>,
    /// For a claim from a `[[table]]`: the CSV file and line it comes from.
    pub row: Option<String>,
}

/// One reading of an ambiguous paper (which frame, which stowed angle, …) and what answers
/// the claim under it: a value of ours, or a bound the printed value must respect whatever
/// the paper left unstated. An informative reading is shown, not judged (a value under a
/// choice of ours, such as our drive profile).
#[derive(Debug, Clone)]
pub struct Reading {
    /// Its name.
    pub name: String,
    /// What it claims of the value.
    pub kind: ReadingKind,
    /// The expression of ours under it.
    pub expr: Ours,
    /// The right-hand side of a [`ReadingKind::Holds`] relation.
    pub rhs: Option<Ours>,
    /// This reading's own tolerance (how a printed number is read: rounded or truncated).
    pub tolerance: Option<Tolerance>,
    /// Shown, not judged.
    pub informative: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
/// What a reading claims of the printed value.
pub enum ReadingKind {
    /// Ours under this reading must match it within the tolerance.
    Value,
    /// The printed value is at least ours.
    AtLeast,
    /// The printed value is at most ours.
    AtMost,
    /// A statement under this reading: the relation `expr OP rhs` must hold.
    Holds(crate::relation::Op),
}

/// A statement's relation: both sides are `ours` expressions over study values.
#[derive(Debug, Clone)]
pub struct Holds {
    /// The relation as written.
    pub text: String,
    /// Its comparison.
    pub op: crate::relation::Op,
    /// The left side.
    pub lhs: Ours,
    /// The right side.
    pub rhs: Ours,
}

/// An `ours` expression and where its text starts in the file (expression offsets + `base`
/// are file offsets; `whole` is the string's span, used when the text has escapes).
#[derive(Debug, Clone)]
pub struct Ours {
    /// The expression as written (escapes undone).
    pub text: String,
    /// Parsed.
    pub expr: Expr,
    /// The file offset of the text's first character; `None` when the text has escapes (offsets then do not map).
    pub base: Option<usize>,
    /// The string's span in the file.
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
    /// Its id.
    pub id: String,
    /// Where it is in the file.
    pub span: Span,
    /// Indices into [`Paper::claims`].
    pub claims: Vec<usize>,
    /// `holds = "…"`: a relation over the named claims' printed values; without it, the
    /// claims must agree.
    pub relation: Option<crate::relation::Relation>,
    /// Names in `holds` that are study values (`STUDY.PATH`), not claims: exact, no
    /// tolerance.
    pub study_names: Vec<String>,
    /// A note appended to the reason.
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
        let cl = claims::claim(c, text, None)?;
        unique(&mut seen, &cl.id, &cl.span, "claim")?;
        claims.push(cl);
    }
    // Tables expand into claims (after the file's own, in table order) and checks.
    let mut table_checks = Vec::new();
    for t in raw.table {
        let (cls, chs) = tables::expand(t, dir, text)?;
        for cl in cls {
            unique(&mut seen, &cl.id, &cl.span, "claim")?;
            claims.push(cl);
        }
        table_checks.extend(chs);
    }
    let mut checks = Vec::new();
    let mut seen_checks: HashMap<String, Span> = HashMap::new();
    for c in raw.check.into_iter().chain(table_checks) {
        let ch = claims::check(c, &claims, &studies)?;
        unique(&mut seen_checks, &ch.id, &ch.span, "check")?;
        checks.push(ch);
    }
    let mut conclusions = Vec::new();
    let mut seen_conclusions: HashMap<String, Span> = HashMap::new();
    for c in raw.conclusion {
        let cl = claims::conclusion(c, &claims)?;
        unique(
            &mut seen_conclusions,
            &cl.id,
            &span_of_id(text, &cl.id),
            "conclusion",
        )?;
        conclusions.push(cl);
    }
    Ok(Paper {
        conclusions,
        title: title.into_inner(),
        citation: citation.into_inner(),
        note: meta.note.map(Spanned::into_inner),
        studies,
        claims,
        checks,
    })
}

/// Where `id = "ID"` is written (for a duplicate conclusion).
fn span_of_id(text: &str, id: &str) -> Span {
    let needle = format!("\"{id}\"");
    text.rfind(&needle).map_or(0..0, |i| i..i + needle.len())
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
