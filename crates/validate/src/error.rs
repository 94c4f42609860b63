//! Errors of a validation run: a bad paper file (with its span), a bad graph file a study
//! names, a study that cannot be computed, a claim that cannot be evaluated.

use screwkit_graph::{GraphError, Source};
use std::ops::Range;

/// A byte range in `paper.toml`.
pub type Span = Range<usize>;

/// Which rule of the paper format a file broke.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PaperErrorKind {
    /// Not valid TOML.
    Syntax,
    /// A field the format does not have.
    UnknownField,
    /// A required field is absent.
    MissingField,
    /// A value of the wrong type or form.
    BadValue,
    /// Two studies, claims or checks share an id.
    DuplicateId,
    /// A claim names a study that is not declared.
    UnknownStudy,
    /// A study's `task` is not one of the tasks.
    UnknownTask,
    /// A path the task's result does not have.
    UnknownPath,
    /// A unit the table does not know.
    UnknownUnit,
    /// A claim with neither `ours` nor `needs`.
    NoOurs,
    /// An `ours` expression that does not parse or has the wrong type.
    Expression,
    /// A check names a claim that is not declared.
    UnknownClaim,
    /// A study names a joint the mechanism does not have, or one that is not an input.
    UnknownJoint,
}

/// An error in `paper.toml`: what, where, and how to fix it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct PaperError {
    /// Which rule the file broke.
    pub kind: PaperErrorKind,
    /// What is wrong, as the user reads it.
    pub message: String,
    /// Where in the file, when the error has a place.
    pub span: Option<Span>,
    /// Shown under the span.
    pub label: String,
    /// How to fix it.
    pub help: String,
}

impl PaperError {
    /// An error of `kind`, without a place or a hint yet.
    pub fn new(kind: PaperErrorKind, message: impl Into<String>) -> Self {
        Self {
            kind,
            message: message.into(),
            span: None,
            label: String::new(),
            help: String::new(),
        }
    }

    /// The same error, placed at `span` with `label` shown under it.
    pub fn at(mut self, span: Span, label: impl Into<String>) -> Self {
        self.span = Some(span);
        self.label = label.into();
        self
    }

    /// The same error, with how to fix it.
    pub fn help(mut self, help: impl Into<String>) -> Self {
        self.help = help.into();
        self
    }
}

/// Why a validation run stopped.
#[derive(Debug, thiserror::Error)]
pub enum ValidateError {
    /// The paper file cannot be read.
    #[error("cannot read `{path}`: {message}")]
    Read {
        /// The path as given.
        path: String,
        /// The system's error.
        message: String,
    },
    /// The paper file is wrong: exit status 2, at `file:line:column`.
    #[error("{}: {error}", location(file, error.span.as_ref()))]
    Paper {
        /// The paper file.
        file: Box<Source>,
        /// What is wrong in it.
        error: Box<PaperError>,
    },
    /// A graph file a study names is wrong: exit status 2, located in that file (or, for a
    /// `params` override, with the study).
    #[error("study `{study}`: {error}")]
    Graph {
        /// The study that names the file.
        study: String,
        /// The graph file (or the study's text, for a `params` override).
        file: Box<Source>,
        /// What is wrong in it.
        error: Box<GraphError>,
    },
    /// A study that cannot be computed: exit status 1.
    #[error("study `{study}` cannot be computed: {message}")]
    Study {
        /// The study's id.
        study: String,
        /// Why.
        message: String,
    },
    /// A claim whose expression has no value on the computed results: exit status 1.
    #[error("{location}: claim `{claim}`: {message}")]
    Evaluation {
        /// The claim's id.
        claim: String,
        /// `FILE:line:column` of the failing part of the claim's expression.
        location: String,
        /// Why the expression has no value.
        message: String,
    },
}

impl ValidateError {
    /// 2 for bad input, 1 for a computation that failed.
    pub fn is_input_error(&self) -> bool {
        matches!(
            self,
            ValidateError::Read { .. } | ValidateError::Paper { .. } | ValidateError::Graph { .. }
        )
    }
}

fn location(source: &Source, span: Option<&Span>) -> String {
    match span {
        Some(s) => source.location(s.start),
        None => source.name.clone(),
    }
}
