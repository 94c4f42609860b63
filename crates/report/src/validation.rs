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

#[cfg(test)]
mod tests {
    use super::*;
    use screwkit_validate::Verdict;
    use screwkit_validate::audit::{
        CheckRow, ConclusionClaim, ConclusionRow, Counts, Row, StudyRow,
    };

    fn row(id: &str, verdict: Verdict, reason: &str) -> Row {
        Row {
            id: id.into(),
            source: "Table <1>".into(),
            quantity: "q & r".into(),
            paper: "1".into(),
            ours: "1".into(),
            unit: "-".into(),
            verdict,
            reason: reason.into(),
            answer: "fb.mobility".into(),
            tolerance: "exact".into(),
        }
    }

    #[test]
    fn the_page_renders_the_model_escaped_and_the_audit_beside_it() {
        let report = Report {
            title: "<script>alert(1)</script>".into(),
            citation: "A & B \"2024\"".into(),
            note: String::new(),
            file: "papers/x/paper.toml".into(),
            counts: Counts {
                claims: 2,
                reproduced: 1,
                inconsistent: 0,
                not_reproducible: 1,
            },
            studies: vec![StudyRow {
                id: "fb".into(),
                task: "mobility".into(),
                graph: "g.toml".into(),
                settings: String::new(),
                summary: "mobility 1".into(),
                note: String::new(),
            }],
            rows: vec![
                row("a.one", Verdict::Reproduced, "ours 1; printed 1"),
                row("b.two", Verdict::NotReproducible, "needs <x>"),
            ],
            checks: vec![CheckRow {
                id: "k".into(),
                claims: vec!["a.one".into(), "b.two".into()],
                agree: true,
                detail: "agree".into(),
                note: String::new(),
            }],
            conclusions: vec![ConclusionRow {
                id: "c".into(),
                text: "the <mechanism> moves".into(),
                standing: Verdict::NotReproducible,
                claims: vec![
                    ConclusionClaim {
                        id: "a.one".into(),
                        verdict: Verdict::Reproduced,
                    },
                    ConclusionClaim {
                        id: "b.two".into(),
                        verdict: Verdict::NotReproducible,
                    },
                ],
                counts: "2 claims: 1 reproduced, 1 not-reproducible".into(),
                note: String::new(),
            }],
        };
        let files = validation_report(&report).unwrap();
        let html = String::from_utf8(files.get("index.html").unwrap().to_vec()).unwrap();
        assert!(!html.contains("<script>"), "{html}");
        assert!(html.contains("&lt;script&gt;"), "{html}");
        // The conclusion, escaped, with links to the claims it rests on.
        assert!(html.contains("the &lt;mechanism&gt; moves"), "{html}");
        assert!(html.contains("<a href=\"#claim-b.two\">"), "{html}");
        assert!(html.contains("A &amp; B &quot;2024&quot;"), "{html}");
        assert!(html.contains("needs &lt;x&gt;"), "{html}");
        assert!(
            html.contains("<td class=\"not-reproducible\">not-reproducible</td>"),
            "{html}"
        );
        assert!(
            html.contains("<td class=\"reproduced\">reproduced</td>"),
            "{html}"
        );
        assert!(
            html.contains("2 claims: 1 reproduced, 0 inconsistent, 1 not reproducible"),
            "{html}"
        );
        assert!(
            html.find("a.one").unwrap() < html.find("b.two").unwrap(),
            "rows in order"
        );
        let csv = String::from_utf8(files.get("audit.csv").unwrap().to_vec()).unwrap();
        assert_eq!(csv, audit_csv(&report.rows));
        assert!(csv.starts_with(
            "id,source,quantity,paper,ours,unit,verdict,reason\na.one,Table <1>,q & r,"
        ));
        // The same model, the same bytes.
        assert_eq!(validation_report(&report).unwrap(), files);
    }
}
