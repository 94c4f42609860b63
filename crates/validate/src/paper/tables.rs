//! `[[table]]`: a printed table kept as the paper prints it, in a CSV file beside
//! `paper.toml`, and claim and check templates that turn its cells into claims.
//!
//! ```toml
//! [[table]]
//! file = "table6.csv"                 # header: node,unit,v_max,v_min,v_avg,…
//! [[table.claim]]
//! columns = ["v_max", "v_min"]        # one claim per row and column; `paper` is the cell
//! id = "table6.{node:lower}.{column}.unit{unit}"
//! ...
//! [[table.check]]
//! id = "table6.{node:lower}.unit{unit}.v_order"
//! holds = "table6.{node:lower}.v_min.unit{unit} <= table6.{node:lower}.v_max.unit{unit}"
//! ```
//!
//! In every string of a template `{NAME}` is the row's cell of column NAME, `{NAME:lower}`
//! the same in lower case, `{column}` the column a claim is for and `{value}` its cell; `{{`
//! and `}}` are literal braces. An empty cell (nothing printed) makes no claim. Errors in a
//! template point at the template; a claim's reason names its CSV line.

use super::{Claim, RawCheck, RawClaim, RawReading, RawTable, SStr, SVal, claims, missing};
use crate::error::{PaperError, PaperErrorKind as K};
use serde_spanned::Spanned;
use std::path::Path;

struct Row<'a> {
    header: &'a [String],
    cells: Vec<String>,
    column: Option<(String, String)>,
}

impl Row<'_> {
    fn get(&self, name: &str) -> Option<String> {
        if let Some((c, v)) = &self.column {
            match name {
                "column" => return Some(c.clone()),
                "value" => return Some(v.clone()),
                _ => {}
            }
        }
        let i = self.header.iter().position(|h| h == name)?;
        self.cells.get(i).cloned()
    }
}

fn fill_text(s: &str, row: &Row) -> Result<String, String> {
    let mut out = String::new();
    let mut rest = s;
    while let Some(i) = rest.find(['{', '}']) {
        out.push_str(&rest[..i]);
        let tail = &rest[i..];
        if tail.starts_with("{{") || tail.starts_with("}}") {
            out.push_str(&tail[..1]);
            rest = &tail[2..];
            continue;
        }
        if tail.starts_with('}') {
            return Err("a `}` without its `{` (write `}}` for a brace)".into());
        }
        let Some(end) = tail.find('}') else {
            return Err("a `{` without its `}` (write `{{` for a brace)".into());
        };
        let inner = &tail[1..end];
        let (name, lower) = match inner.strip_suffix(":lower") {
            Some(n) => (n, true),
            None => (inner, false),
        };
        let v = row.get(name).ok_or_else(|| {
            let mut names: Vec<&str> = row.header.iter().map(String::as_str).collect();
            if row.column.is_some() {
                names.extend(["column", "value"]);
            }
            format!(
                "unknown column `{{{inner}}}`; the columns are: {}",
                names.join(", ")
            )
        })?;
        out.push_str(&if lower { v.to_lowercase() } else { v });
        rest = &tail[end + 1..];
    }
    out.push_str(rest);
    Ok(out)
}

fn fill(s: &SStr, row: &Row) -> Result<SStr, PaperError> {
    fill_text(s.get_ref(), row)
        .map(|t| Spanned::new(s.span(), t))
        .map_err(|why| {
            PaperError::new(K::BadValue, format!("table template: {why}"))
                .at(s.span(), "in this template")
                .help("`{NAME}` is the row's cell of column NAME, `{NAME:lower}` in lower case; `{column}` and `{value}` in a claim with `columns`")
        })
}

fn fill_opt(s: &Option<SStr>, row: &Row) -> Result<Option<SStr>, PaperError> {
    s.as_ref().map(|s| fill(s, row)).transpose()
}

fn fill_claim(c: &RawClaim, row: &Row) -> Result<RawClaim, PaperError> {
    let readings = match &c.readings {
        None => None,
        Some(list) => {
            let v = list
                .get_ref()
                .iter()
                .map(|r| {
                    let x = r.get_ref();
                    Ok(Spanned::new(
                        r.span(),
                        RawReading {
                            reading: fill_opt(&x.reading, row)?,
                            ours: fill_opt(&x.ours, row)?,
                            at_least: fill_opt(&x.at_least, row)?,
                            at_most: fill_opt(&x.at_most, row)?,
                            holds: fill_opt(&x.holds, row)?,
                            tolerance: x.tolerance.clone(),
                            informative: x.informative.clone(),
                        },
                    ))
                })
                .collect::<Result<Vec<_>, PaperError>>()?;
            Some(Spanned::new(list.span(), v))
        }
    };
    let paper = match &c.paper {
        Some(p) => match p.get_ref() {
            toml::Value::String(s) => {
                let f = fill(&Spanned::new(p.span(), s.clone()), row)?;
                Some(Spanned::new(p.span(), toml::Value::String(f.into_inner())))
            }
            _ => Some(p.clone()),
        },
        None => None,
    };
    Ok(RawClaim {
        id: fill_opt(&c.id, row)?,
        source: fill_opt(&c.source, row)?,
        quantity: fill_opt(&c.quantity, row)?,
        paper,
        statement: fill_opt(&c.statement, row)?,
        unit: fill_opt(&c.unit, row)?,
        ours: fill_opt(&c.ours, row)?,
        readings,
        holds: fill_opt(&c.holds, row)?,
        needs: fill_opt(&c.needs, row)?,
        tolerance: c.tolerance.clone(),
        note: fill_opt(&c.note, row)?,
        columns: None,
    })
}

fn fill_check(c: &RawCheck, row: &Row) -> Result<RawCheck, PaperError> {
    Ok(RawCheck {
        id: fill_opt(&c.id, row)?,
        claims: match &c.claims {
            None => None,
            Some(l) => Some(Spanned::new(
                l.span(),
                l.get_ref()
                    .iter()
                    .map(|s| fill(s, row))
                    .collect::<Result<_, _>>()?,
            )),
        },
        holds: fill_opt(&c.holds, row)?,
        note: fill_opt(&c.note, row)?,
    })
}

/// The claims and checks of one `[[table]]`, rows in file order, each row's claims in
/// template order and, within a template, in `columns` order.
pub(super) fn expand(
    t: Spanned<RawTable>,
    dir: &Path,
    text: &str,
) -> Result<(Vec<Claim>, Vec<Spanned<RawCheck>>), PaperError> {
    let span = t.span();
    let t = t.into_inner();
    let file = t.file.ok_or_else(|| {
        missing(
            "file",
            &span,
            "[[table]]",
            "add file = \"table6.csv\" (the printed table, relative to this file)",
        )
    })?;
    let path = dir.join(file.get_ref());
    let bad_file = |why: String| {
        PaperError::new(K::BadValue, format!("table `{}`: {why}", file.get_ref()))
            .at(file.span(), "this table")
            .help("a table is a CSV file beside paper.toml: a header row naming the columns, then one line per printed row")
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(&path)
        .map_err(|e| bad_file(format!("cannot read {}: {e}", path.display())))?;
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| bad_file(e.to_string()))?
        .iter()
        .map(str::to_string)
        .collect();
    let mut rows = Vec::new();
    for rec in reader.records() {
        let rec = rec.map_err(|e| bad_file(e.to_string()))?;
        let line = rec.position().map_or(0, |p| p.line());
        rows.push((line, rec.iter().map(str::to_string).collect::<Vec<_>>()));
    }
    for tc in &t.claim {
        if let Some(cols) = &tc.get_ref().columns {
            for c in cols.get_ref() {
                if !header.contains(c.get_ref()) {
                    return Err(PaperError::new(
                        K::BadValue,
                        format!("table `{}` has no column `{}`", file.get_ref(), c.get_ref()),
                    )
                    .at(c.span(), "no such column")
                    .help(format!("the columns are: {}", header.join(", "))));
                }
            }
        }
    }
    let mut claims_out = Vec::new();
    let mut checks_out = Vec::new();
    for (line, cells) in &rows {
        let at = format!("{}:{line}", file.get_ref());
        for tc in &t.claim {
            let template = tc.get_ref();
            let columns: Vec<Option<String>> = match &template.columns {
                Some(cols) => cols
                    .get_ref()
                    .iter()
                    .map(|c| Some(c.get_ref().clone()))
                    .collect(),
                None => vec![None],
            };
            for col in columns {
                let column = col.map(|c| {
                    let i = header.iter().position(|h| *h == c).unwrap_or(0);
                    let v = cells.get(i).cloned().unwrap_or_default();
                    (c, v)
                });
                if column.as_ref().is_some_and(|(_, v)| v.is_empty()) {
                    continue;
                }
                let row = Row {
                    header: &header,
                    cells: cells.clone(),
                    column: column.clone(),
                };
                let mut raw = fill_claim(template, &row)?;
                if let Some((_, v)) = &column {
                    if raw.paper.is_some() {
                        return Err(PaperError::new(
                            K::BadValue,
                            "a [[table.claim]] with `columns` takes its printed value from the cell",
                        )
                        .at(template.columns.as_ref().map_or(span.clone(), |c| c.span()), "the cells")
                        .help("remove `paper`: each cell of these columns is the printed value"));
                    }
                    let s: SVal = Spanned::new(
                        template.columns.as_ref().map_or(span.clone(), |c| c.span()),
                        toml::Value::String(v.clone()),
                    );
                    raw.paper = Some(s);
                }
                let cl = claims::claim(Spanned::new(tc.span(), raw), text, Some(at.clone()))?;
                claims_out.push(cl);
            }
        }
        for tc in &t.check {
            let row = Row {
                header: &header,
                cells: cells.clone(),
                column: None,
            };
            checks_out.push(Spanned::new(tc.span(), fill_check(tc.get_ref(), &row)?));
        }
    }
    let _ = t.note;
    Ok((claims_out, checks_out))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn templates_fill_cells_lower_case_columns_and_literal_braces() {
        let header = vec!["node".to_string(), "unit".to_string()];
        let row = Row {
            header: &header,
            cells: vec!["B".into(), "2".into()],
            column: Some(("v_max".into(), "90".into())),
        };
        assert_eq!(
            fill_text("t6.{node:lower}.{column}.unit{unit} = {value} {{x}}", &row).unwrap(),
            "t6.b.v_max.unit2 = 90 {x}"
        );
        let e = fill_text("{nod}", &row).unwrap_err();
        assert!(
            e.contains("unknown column `{nod}`") && e.contains("node, unit, column, value"),
            "{e}"
        );
        assert!(fill_text("{node", &row).is_err());
        assert!(fill_text("node}", &row).is_err());
    }
}
