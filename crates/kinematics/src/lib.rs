//! Numerical kinematics of closed-loop mechanisms.
//!
//! Owns: the numeric loop-closure screw matrix ([`ConstraintMatrix`]) and its rank decision
//! ([`Mobility`], by SVD with a stated relative tolerance and the singular-value gap) and the
//! states of self-stress it leaves, with the joints that carry them ([`SelfStress`]); the
//! kinematic model ([`model`]); position kinematics by Newton continuation on the
//! product-of-exponentials closure ([`Configuration`], [`SolverOptions`]) and the time step of a driven motion from a
//! full state ([`StepFrom`]); velocity and acceleration — by Lie brackets
//! and, independently, by num-dual — with body and point motion ([`motion`]); finite mobility
//! and singular configurations ([`singular`]); exact design sensitivities ([`Sensitivity`]);
//! motion profiles and driven trajectories ([`trajectory`], the one driven-motion engine),
//! the input sweep built on it ([`input_sweep`]) and the reference study a generic report
//! renders ([`ReferenceStudy`]) with its 3D view's frames ([`view_frames`]); moving frames defined by points ([`frames`]); inverse dynamics — drive
//! forces by virtual power, energies, joint wrenches ([`dynamics`]); the facade
//! [`Kinematics`].
//!
//! Does not own: the file format, topology or symbolic equations (the graph crate), screw
//! algebra (the screw crate), or any printing (the CLI and report crates).

#![deny(missing_docs)]

pub mod bodies;
mod branch;
mod branch_study;
mod closure;
mod constraint;
pub mod cyclic;
pub mod dense;
mod drive_sweep;
pub mod dynamics;
pub mod engine;
mod error;
pub mod frames;
pub mod input_sweep;
mod lsq;
pub mod mobility;
pub mod model;
pub mod motion;
mod position;
mod reference_joints;
mod self_stress;
mod sensitivity;
pub mod singular;
mod solve;
mod sparse;
mod sparse_rank;
mod step;
mod step_workspace;
mod study;
pub mod trajectory;
pub mod view_frames;

pub use branch::{BranchDirection, BranchError, Departure};
pub use branch_study::{BranchStudy, CountRow, LARGEST_COUNT, NamedBranch, module_count_param};
pub use closure::residual_norm;
pub use constraint::{ConstraintMatrix, MAX_DENSE_ENTRIES};
pub use cyclic::{CyclicSummary, FourierBlocks, cyclic_mobility};
pub use drive_sweep::{DriveSample, DriveSweep};
pub use dynamics::{
    DriveState, DynamicsError, InverseDynamics, MassModel, MassProperties, Reactions,
    SpatialInertia,
};
pub use error::{Failure, KinematicsError};
/// faer's parallelism, for [`SolverOptions::par`] and the other options that drive a
/// factorisation.
pub use faer::Par;
pub use mobility::{DEFAULT_RANK_TOLERANCE, Mobility, RankMethod};
pub use motion::{BodyMotion, MotionState, PointMotion};
pub use position::{
    CONDITIONING_CUTOFF, Conditioning, Configuration, SolverOptions, continue_to, newton,
};
pub use self_stress::SelfStress;
pub use sensitivity::{PointSensitivity, Sensitivity, dual_geometry, param_names};
pub use singular::{Branch, FiniteMobility, SingularOptions};
pub use solve::{Engine, Kinematics, SPARSE_FROM_FREEDOMS};
pub use sparse::{NumericFactor, QR_MEMORY, QR_TRIGGER, SparseFailure, SparseStructure};
pub use step::{Earlier, StepCounts, StepFrom, StepWorkspace};
pub use study::{ReferenceStudy, StudyOptions};
pub use trajectory::{
    InvalidTrajectory, Profile, ProfileValue, Sample, SimulationError, Trajectory, TrajectorySpec,
};
