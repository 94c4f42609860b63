//! Validation reports.
//!
//! Owns: the report model, HTML rendering (tera templates embedded in the binary), SVG charts
//! (plotters), equations as MathML. Reports are self-contained, offline and deterministic.
//!
//! Does not own: any kinematics (it renders what the kinematics and deployable crates
//! computed) or argument parsing (the CLI). The TSDAM reproduction ([`build_tsdam`]) and a paper
//! validation ([`validation_report`]) are pure renderers of models computed elsewhere
//! (`screwkit_deployable::report_data::TsdamData`, `screwkit_validate::Report`), and so is
//! the generic report of a graph file ([`generic_report`], of `screwkit_kinematics::ReferenceStudy`).
//! No solver runs here.
//!
//! # Rules every report keeps
//! - **Offline**: one `index.html` with its CSS inline, SVG figures and CSV data beside it,
//!   equations as native MathML; no web font, no external URL, and no script but the 3D
//!   view's two files beside the page, `view.js` and `view-data.js` (`view.rs`; no inline
//!   script, nothing fetched), the SVG drawings staying for print (the only `http`
//!   text in any file is the SVG namespace name `xmlns="http://www.w3.org/2000/svg"`, which
//!   a standalone SVG file needs and nothing fetches). It opens from `file://`.
//! - **Deterministic**: the same input gives the same bytes — no timestamps, no hash-map
//!   order, every number printed with a fixed format (`format.rs`).
//! - **Escaped**: user text (mechanism names, ids) reaches HTML through tera's autoescape and
//!   SVG/MathML through `svg::escape` / `screwkit_graph::equations::mathml_escape`.
//! - **Readable figures**: every chart has a title, axis labels with units and a legend
//!   (`chart.rs`); every comparison with a paper is a row of its audit, with the one verdict
//!   rule of `screwkit_validate` (paper, ours, verdict, and the reason that says the deviation
//!   and the tolerance).
//!
//! The generic report of any graph file is [`generic_report`].

#![deny(missing_docs)]

mod bench;
mod branches;
mod chart;
mod drive;
mod format;
mod generic;
mod html;
mod projection;
mod svg;
mod topology;
mod tsdam;
mod validation;
mod view;

pub use bench::{bench_chart, bench_report};
pub use generic::generic_report;
pub use tsdam::{TsdamError, TsdamOptions, TsdamSummary, build_tsdam, tsdam_report};
pub use validation::validation_report;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The files of a report, by name relative to the report's directory (`index.html`,
/// `mobility.svg`, …), kept in name order.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ReportFiles {
    files: BTreeMap<String, Vec<u8>>,
}

impl ReportFiles {
    /// No files.
    pub fn new() -> Self {
        Self::default()
    }

    /// Add (or replace) a file.
    pub fn insert(&mut self, name: impl Into<String>, bytes: impl Into<Vec<u8>>) {
        self.files.insert(name.into(), bytes.into());
    }

    /// The bytes of the file `name`, if the report has it.
    pub fn get(&self, name: &str) -> Option<&[u8]> {
        self.files.get(name).map(Vec::as_slice)
    }

    /// The files in name order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &[u8])> {
        self.files.iter().map(|(n, b)| (n.as_str(), b.as_slice()))
    }

    /// How many files.
    pub fn len(&self) -> usize {
        self.files.len()
    }

    /// Whether the report has no file.
    pub fn is_empty(&self) -> bool {
        self.files.is_empty()
    }

    /// Write every file into `dir` (created if missing). Other files in `dir` are left alone.
    pub fn write(&self, dir: &Path) -> Result<(), ReportError> {
        std::fs::create_dir_all(dir).map_err(|source| ReportError::Io {
            path: dir.to_path_buf(),
            source,
        })?;
        for (name, bytes) in &self.files {
            let path = dir.join(name);
            std::fs::write(&path, bytes).map_err(|source| ReportError::Io { path, source })?;
        }
        Ok(())
    }
}

/// Why a report could not be built or written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// The report model lacks what a section needs (a bug in the code that built the model).
    #[error("the report model is incomplete: {0}")]
    Model(String),
    /// A template did not render (a bug in the report crate, not in the input).
    #[error("the report template `{template}` did not render: {message}")]
    Template {
        /// The template's name.
        template: String,
        /// tera's message.
        message: String,
    },
    /// A chart could not be drawn.
    #[error("the chart `{chart}` could not be drawn: {message}")]
    Chart {
        /// The chart's title.
        chart: String,
        /// The drawing backend's message.
        message: String,
    },
    /// A file could not be written.
    #[error("cannot write `{}`: {source}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The system's error.
        source: std::io::Error,
    },
}
