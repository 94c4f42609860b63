//! The one error type of the commands: what went wrong, said as the user reads it.
//!
//! Owns the message text (and the help) of every failure of a command, and whether it is bad
//! input (the CLI's exit status 2, Python's `GraphError`) or a computation that failed (exit
//! status 1, Python's `KinematicsError`). It does not render: the CLI turns an [`Error`] into a
//! miette diagnostic (the span underlined), Python into an exception with `path`, `line` and
//! `column`; both print the same first line, [`Error`]'s `Display`.

use screwkit_graph::{GraphError, Source};

/// A failure of a command.
#[derive(Debug, Clone, thiserror::Error)]
pub enum Error {
    /// A graph-file error (or a bad `--param`), with the file it is in when there is one.
    #[error("{}", graph_message(.error, .file.as_ref()))]
    Graph {
        /// Boxed: the error is large, and `Result<_, Error>` is returned everywhere.
        error: Box<GraphError>,
        /// The file (named as the user gave it) and its text.
        file: Option<Source>,
    },
    /// An error at a place of a file that is not a graph file (a URDF or MJCF model, a closure
    /// file), located as graph-file errors are. Boxed: it is large.
    #[error("{}: {}", located_at(&.0.file, .0.span.as_ref()), .0.message)]
    Located(Box<Located>),
    /// Bad usage or input that is not located in a file.
    #[error("{message}")]
    Input {
        /// What is wrong.
        message: String,
        /// How to fix it.
        help: String,
    },
    /// A computation that failed.
    #[error("{message}")]
    Compute {
        /// What failed, and why.
        message: String,
    },
}

/// `file:line:column: message` (the file alone without a span; `command line` without a file).
fn graph_message(error: &GraphError, source: Option<&Source>) -> String {
    let location = match (source, &error.span) {
        (Some(src), Some(span)) => src.location(span.start),
        (Some(src), None) => src.name.clone(),
        (None, _) => "command line".to_string(),
    };
    format!("{location}: {}", error.message)
}

/// What [`Error::Located`] carries.
#[derive(Debug, Clone)]
pub struct Located {
    /// The file (named as the user gave it) and its text.
    pub file: Source,
    /// Byte range of what is wrong.
    pub span: Option<std::ops::Range<usize>>,
    /// What is wrong.
    pub message: String,
    /// A short label shown under the span.
    pub label: String,
    /// How to fix it.
    pub help: String,
    /// A short code (`screwkit::CODE` at the CLI).
    pub code: String,
    /// A computation that failed (a model that cannot be assembled) rather than bad input.
    pub compute: bool,
}

fn located_at(source: &Source, span: Option<&std::ops::Range<usize>>) -> String {
    span.map_or_else(|| source.name.clone(), |s| source.location(s.start))
}

impl Error {
    /// Bad usage or input not located in a file: what is wrong and how to fix it.
    pub fn input(message: impl Into<String>, help: impl Into<String>) -> Self {
        Error::Input {
            message: message.into(),
            help: help.into(),
        }
    }

    /// A computation that failed.
    pub fn compute(message: impl Into<String>) -> Self {
        Error::Compute {
            message: message.into(),
        }
    }

    /// A graph-file error, located in `source` when given (else on the command line).
    pub fn graph(error: GraphError, source: Option<&Source>) -> Self {
        Error::Graph {
            error: Box::new(error),
            file: source.cloned(),
        }
    }

    /// Bad usage or input (exit status 2), as opposed to a computation that failed.
    pub fn is_input(&self) -> bool {
        !matches!(self, Error::Compute { .. }) && !matches!(self, Error::Located(l) if l.compute)
    }

    /// How to fix it ("" when there is nothing to say).
    pub fn help(&self) -> &str {
        match self {
            Error::Graph { error, .. } => &error.help,
            Error::Input { help, .. } => help,
            Error::Located(l) => &l.help,
            Error::Compute { .. } => "",
        }
    }

    /// The file the error is in, and the 1-based line and column (in characters) when it has
    /// a place in it.
    pub fn location(&self) -> Option<(&str, Option<(usize, usize)>)> {
        match self {
            Error::Graph {
                error,
                file: Some(src),
            } => Some((
                src.name.as_str(),
                error.span.as_ref().map(|s| src.line_col(s.start)),
            )),
            Error::Located(l) => Some((
                l.file.name.as_str(),
                l.span.as_ref().map(|s| l.file.line_col(s.start)),
            )),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use screwkit_graph::ErrorKind;

    #[test]
    fn a_graph_error_is_said_at_its_line_and_column() {
        let source = Source::new("m.toml", "name = \"x\"\nground = 3\n");
        let at = source.text.find('3').unwrap();
        let e = Error::graph(
            GraphError::new(ErrorKind::BadValue, "`ground` is not a body name")
                .at(at..at + 1, "here"),
            Some(&source),
        );
        assert_eq!(e.to_string(), "m.toml:2:10: `ground` is not a body name");
        assert_eq!(e.location(), Some(("m.toml", Some((2, 10)))));
        assert!(e.is_input());
    }

    #[test]
    fn errors_without_a_place_say_where_they_come_from() {
        let override_error = Error::graph(GraphError::new(ErrorKind::BadOverride, "bad"), None);
        assert_eq!(override_error.to_string(), "command line: bad");
        assert_eq!(override_error.location(), None);
        let compute = Error::compute("m.toml: singular");
        assert!(!compute.is_input());
        assert_eq!(compute.help(), "");
        assert_eq!(Error::input("m", "do this").help(), "do this");
    }
}
