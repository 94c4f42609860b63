//! Errors in a graph file: what is wrong, where (a byte span in the file), and how to fix it.
//!
//! The graph crate does no printing; the CLI turns a [`GraphError`] into a diagnostic with the
//! source line underlined.

use std::ops::Range;

/// A byte range in the graph file.
pub type Span = Range<usize>;

/// Which rule of the format a file broke. Tests and front ends match on this; the message is
/// for people.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// Not UTF-8 text: the span is on the first bad byte, in the text `NotUtf8` carries.
    Encoding,
    /// Not valid TOML.
    Syntax,
    /// A field the format does not have.
    UnknownField,
    /// A joint `kind` the format does not have.
    UnknownKind,
    /// A required field is absent.
    MissingField,
    /// A value of the wrong type or shape (a string where a list belongs, three numbers expected…).
    BadValue,
    /// Two joints, points or params share an id.
    DuplicateId,
    /// A joint whose two bodies are the same.
    SameBodies,
    /// A zero or non-finite axis.
    BadAxis,
    /// The ground body is named by no joint.
    UnknownGround,
    /// An expression that does not parse.
    ExpressionSyntax,
    /// An expression naming a parameter that does not exist (or a cycle among params).
    UnknownParameter,
    /// An expression that divides by zero.
    DivisionByZero,
    /// An expression outside a function's domain or overflowing.
    ExpressionDomain,
    /// A point on a body that no joint names.
    UnknownBody,
    /// A name in `[input]` that is no joint.
    UnknownJoint,
    /// Some bodies cannot be reached from the ground.
    Disconnected,
    /// A repeated-module definition that cannot be expanded.
    BadModule,
    /// A `--param` override that the file does not declare, cannot parse or cannot evaluate.
    BadOverride,
    /// A graph beyond a stated size limit (see `docs/graph-format.md`, "Limits").
    TooLarge,
}

/// A graph-file error, with the span it refers to and a hint how to fix it.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{message}")]
pub struct GraphError {
    /// What kind of error.
    pub kind: ErrorKind,
    /// The message, naming the offending value.
    pub message: String,
    /// Where in the file, when the error has a place (overrides from the command line do not).
    pub span: Option<Span>,
    /// A short label shown under the span.
    pub label: String,
    /// How to fix it.
    pub help: String,
}

impl GraphError {
    /// An error of `kind` with `message`, no span, label or help yet.
    pub fn new(kind: ErrorKind, message: impl Into<String>) -> Self {
        Self {
            kind,
            message: message.into(),
            span: None,
            label: String::new(),
            help: String::new(),
        }
    }

    /// The same error pointing at `span` of the file, with a short `label` under it.
    pub fn at(mut self, span: Span, label: impl Into<String>) -> Self {
        self.span = Some(span);
        self.label = label.into();
        self
    }

    /// The same error with a hint how to fix it.
    pub fn help(mut self, help: impl Into<String>) -> Self {
        self.help = help.into();
        self
    }
}

pub type Result<T, E = GraphError> = std::result::Result<T, E>;
