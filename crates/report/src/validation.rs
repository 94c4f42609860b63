//! The HTML page of a paper validation: a pure renderer of the validation crate's report
//! model (`screwkit_validate::Report`), which holds every number already judged and formatted.
//! Nothing here computes; the page and `audit.csv` come from the same rows.

use crate::html::{SectionLink, engine, render};
use crate::{ReportError, ReportFiles};
use screwkit_validate::{Report, audit_csv};
use serde::Serialize;

const TEMPLATE: (&str, &str) = (
    "validation.html",
    include_str!("../templates/validation.html"),
);

#[derive(Serialize)]
struct Page<'a> {
    version: &'static str,
    kind: &'static str,
    title: &'a str,
    subtitle: String,
    sections: Vec<SectionLink>,
    /// Verdicts serialise as their audit words, which are also the CSS classes.
    report: &'a Report,
}

/// `index.html` and `audit.csv` of a validation.
pub fn validation_report(report: &Report) -> Result<ReportFiles, ReportError> {
    let tera = engine(&[TEMPLATE])?;
    let page = Page {
        version: env!("CARGO_PKG_VERSION"),
        kind: "Paper validation",
        title: &report.title,
        subtitle: format!("{} — {}", report.file, report.citation),
        sections: vec![
            SectionLink::new("summary", "Summary"),
            SectionLink::new("studies", "Studies"),
            SectionLink::new("claims", "Claims"),
            SectionLink::new("checks", "Checks between printed numbers"),
        ],
        report,
    };
    let html = render(&tera, "validation.html", &page)?;
    let mut files = ReportFiles::new();
    files.insert("index.html", html);
    files.insert("audit.csv", audit_csv(&report.rows));
    Ok(files)
}
