//! Scissor deployable structures.
//!
//! Owns: the TSDAM (triple scissors deployable antenna mechanism) family — the unit lattice's
//! closed-form geometry, the ring, stowage geometry, deployment — and the measurement plugins
//! the paper's audit names (`papers/tsdam/paper.toml`: the claims, the printed tables and the
//! verdicts are data, judged by `screwkit-validate`).
//!
//! Does not own: file parsing, topology or solvers (the graph and kinematics crates), or
//! rendering (the report crate).

#![deny(missing_docs)]

pub mod deployment;
pub mod dynamics;
pub mod eq9;
pub mod geometry;
pub mod lattice;
pub mod measure;
pub mod report_data;
pub mod stats;
pub mod structure_measure;
pub mod structure_study;
pub mod view;

pub use lattice::{BARS, LatticeError, Node, TsdamDimensions};
