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

#![deny(missing_docs)]

pub mod build;
mod dynamics;
pub mod equations;
mod error;
pub mod expr;
mod ids;
mod model;
pub mod raw;
mod raw_structure;
mod source;
pub mod structure;
mod topology;

pub use build::{CyclicLoad, CyclicRing, ParamOverride, load, load_cyclic};
pub use dynamics::{BodyMass, DynamicsSpec, MassValues, inertia_tensor};
pub use equations::LoopClosure;
pub use error::{ErrorKind, GraphError, Span};
pub use ids::{BodyId, FreedomId, JointId};
pub use model::{Joint, JointKind, Mechanism, Param, Point, Vec3Expr};
pub use source::{NotUtf8, Source};
pub use structure::{Anchor, StructureSpec};
pub use topology::{Loop, LoopTerm, MAX_LOOP_TERMS, Topology};
