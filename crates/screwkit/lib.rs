//! # screwkit
//!
//! Screw-theory kinematics and structure of closed-loop mechanisms. This crate is the front
//! door: it re-exports the layers, one direction of dependency each —
//!
//! | module | crate | owns |
//! |---|---|---|
//! | [`screw`] | `screwkit-screw` | twists, wrenches, the exponential and adjoint maps, generic over `f64` and dual numbers |
//! | [`graph`] | `screwkit-graph` | graph files: parsing, params and expressions, topology, loop-closure equations |
//! | [`kinematics`] | `screwkit-kinematics` | mobility, position / velocity / acceleration, finite mobility, sensitivities, trajectories, inverse dynamics |
//! | [`structure`] | `screwkit-structure` | the latched mechanism as a 3D frame: statics, modes, equilibrium-matrix counts |
//! | [`interop`] | `screwkit-interop` | URDF and MJCF import |
//! | [`validate`] | `screwkit-validate` | papers as data: claims, checks, verdicts |
//! | [`api`] | `screwkit-api` | the commands as library calls: [`Mechanism`], sweeps, tolerance, their documents and errors |
//! | [`report`] | `screwkit-report` | HTML reports, a pure renderer |
//!
//! and a [`prelude`] with what a script needs. It owns nothing of its own: every type lives in
//! the layer that owns it, so `screwkit::kinematics::Kinematics` and
//! `screwkit_kinematics::Kinematics` are the same type.
//!
//! ```
//! use screwkit::prelude::*;
//!
//! let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
//! let bennett = Mechanism::load(root.join("graphs/bennett.toml"))?;
//! let mobility = bennett.mobility(DEFAULT_RANK_TOLERANCE)?;
//! // Grübler–Kutzbach says −2; the rank of the screw matrix says 1.
//! assert_eq!(mobility.mobility.mobility, 1);
//! assert_eq!(mobility.mobility.redundant_constraints, 3);
//! # Ok::<(), screwkit::Error>(())
//! ```
//!
//! The examples (`cargo run --example NAME`): `four_bar_motion`, `bennett_mobility`, `sweep`,
//! `tsdam_ring`.

#![deny(missing_docs)]

pub use screwkit_api as api;
pub use screwkit_graph as graph;
pub use screwkit_interop as interop;
pub use screwkit_kinematics as kinematics;
pub use screwkit_report as report;
pub use screwkit_screw as screw;
pub use screwkit_structure as structure;
pub use screwkit_validate as validate;

pub use screwkit_api::{Error, Mechanism, Solution, SolveRequest};

/// What a script needs: `use screwkit::prelude::*;`.
pub mod prelude {
    pub use screwkit_api::tolerance::Request as ToleranceRequest;
    pub use screwkit_api::{Error, Mechanism, Solution, SolveRequest};
    pub use screwkit_graph::{BodyId, FreedomId, JointId};
    pub use screwkit_kinematics::{
        DEFAULT_RANK_TOLERANCE, Kinematics, Mobility, MotionState, Profile, Sample, TrajectorySpec,
    };
    pub use screwkit_screw::{Scalar, Transform, Twist, Wrench};
}
