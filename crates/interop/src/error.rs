//! Errors in a URDF, MJCF or closure file: what is wrong, where (a byte span in that file), and
//! how to fix it — the shape of the graph crate's [`GraphError`](screwkit_graph::GraphError), so
//! that the CLI shows both the same way (`file:line:column`, the value underlined, a hint).
//!
//! The interop crate does no printing.

use std::ops::Range;

/// A byte range in the file the error is in.
pub type Span = Range<usize>;

/// Which rule an input broke. Tests and front ends match on this; the message is for people.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImportErrorKind {
    /// Not well-formed XML (or a DTD, which the readers refuse: entities could expand).
    Xml,
    /// XML whose root element is neither `<robot>` (URDF) nor `<mujoco>` (MJCF).
    UnknownFormat,
    /// An element screwkit cannot use: a floating, planar or free joint, `mimic`, an
    /// `<include>`, an equality other than `connect` and `weld`, …
    Unsupported,
    /// A joint `type` the format does not have.
    UnknownJointType,
    /// A required attribute or child element is absent.
    Missing,
    /// A value of the wrong shape: not a number, the wrong count of numbers, not finite.
    BadValue,
    /// A zero axis, or a zero quaternion.
    BadAxis,
    /// Two links, bodies, joints or sites share a name.
    DuplicateName,
    /// A reference to a link, body, joint or site that the file does not define.
    UnknownName,
    /// A URDF whose links do not form one tree (two parents, a cycle, two roots).
    NotATree,
    /// Nothing moves: the model has no joint screwkit can use.
    NoJoints,
    /// A closure that is open at the reference configuration (a `weld` whose `relpose` is not
    /// the pose at `qpos0`, `connect` sites that do not coincide).
    Open,
    /// Beyond a size limit (the graph crate's `MAX_GRAPH_ELEMENTS`, the nesting limit).
    TooLarge,
    /// The closure file is not valid TOML, or has a field it does not know.
    ClosureSyntax,
}

/// Which of the two files of an import an error is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InFile {
    /// The URDF or MJCF model.
    Model,
    /// The `--closures` file of a URDF.
    Closures,
}

/// An import error, with the span it refers to and a hint how to fix it.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{message}")]
pub struct ImportError {
    /// Which rule of the import it breaks (the caller maps it to an exit status).
    pub kind: ImportErrorKind,
    /// The file the span is in: the model, or a URDF's closure file.
    pub file: InFile,
    /// What is wrong, as the user reads it.
    pub message: String,
    /// Where in the file, when the error has a place.
    pub span: Option<Span>,
    /// A short label shown under the span.
    pub label: String,
    /// How to fix it.
    pub help: String,
}

impl ImportError {
    /// An error of `kind` in the model file, without a place or a hint yet.
    pub fn new(kind: ImportErrorKind, message: impl Into<String>) -> Self {
        Self {
            kind,
            file: InFile::Model,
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

    /// The same error, in the closure file.
    pub fn in_closures(mut self) -> Self {
        self.file = InFile::Closures;
        self
    }
}

pub type Result<T, E = ImportError> = std::result::Result<T, E>;
