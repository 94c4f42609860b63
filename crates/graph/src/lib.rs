//! Mechanism graph files and their topology.
//!
//! Owns: the graph-file format (TOML with spans, `[params]` expressions, repeated modules),
//! its validation and error messages, the resolved [`Mechanism`] with symbolic geometry, the
//! body–joint multigraph and its fundamental cycle basis ([`Topology`]), and the symbolic
//! loop-closure equations ([`LoopClosure`]) with their text, LaTeX and JSON forms, and the
//! bodies' mass properties as written ([`DynamicsSpec`]).
//!
//! Does not own: numerical solving, rank decisions or derivatives (the kinematics crate),
//! printing diagnostics (the CLI), or reading files from disk — callers pass a [`Source`].

pub mod build;
pub mod dynamics;
pub mod equations;
pub mod error;
pub mod expr;
pub mod ids;
pub mod model;
pub mod raw;
pub mod raw_structure;
pub mod source;
pub mod structure;
pub mod topology;

pub use build::{ParamOverride, load};
pub use dynamics::{BodyMass, DynamicsSpec};
pub use equations::LoopClosure;
pub use error::{ErrorKind, GraphError, Span};
pub use ids::{BodyId, FreedomId, JointId};
pub use model::{Joint, JointKind, Mechanism, Param, Point};
pub use source::{NotUtf8, Source};
pub use structure::{Anchor, StructureSpec};
pub use topology::{Loop, LoopTerm, Topology};
