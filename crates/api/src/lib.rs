//! The commands of screwkit as library calls: what `mobility`, `solve`, `simulate` and `sweep`
//! compute, their JSON and CSV, and their errors with the message the user reads.
//!
//! The CLI (crates/cli) and the Python module (crates/python) are both thin callers of this
//! crate, so the numbers, the output documents and the messages are the same in both. This crate
//! owns the wiring of the library crates into commands and the output documents; it owns no
//! numerics (crates/kinematics), no parsing of graph files (crates/graph), and no rendering,
//! progress bars or files written (the edges).

#![deny(missing_docs)]

pub mod bench;
pub mod dynamics;
pub mod error;
pub mod export;
pub mod load;
pub mod mechanism;
pub mod mobility;
pub mod simulate;
pub mod solve;
pub mod structure;
pub mod study;
pub mod sweep;
pub mod symmetry;
pub mod tolerance;

pub use error::Error;
pub use mechanism::{Mechanism, Solution, SolveRequest, SolveText};
pub use mobility::MobilityAnalysis;
