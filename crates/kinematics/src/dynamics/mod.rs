//! Inverse dynamics of a driven closed-loop mechanism: the generalised forces its inputs must
//! apply to follow a motion, its kinetic and potential energy and the drive power, and the
//! wrenches its joints carry (contract: `shared/design/dynamics.md`).
//!
//! **Drive forces by virtual power.** Ideal joints do no work on any motion the mechanism
//! allows. For each input i, the joint rates u_i of a unit rate of that input (the others held)
//! give body twists V_i,b ([`crate::motion::body_twists`]), and
//! τ_i = Σ_b V_i,b · W_b, W_b = M_b A_b + V_b ×* M_b V_b − (m g; c × m g),
//! the Newton–Euler wrench body b needs ([`SpatialInertia::wrench`]). The u_i are one velocity
//! solve per input with the factorisation of the configuration (sparse above the solver's
//! threshold), so τ costs what a velocity solve costs: no mass matrix is formed or factored.
//! With a single input that moves, the state's own twists are q̇ times its unit-rate ones, and
//! τ = Σ_b V_b · W_b / q̇ costs no solve at all ([`InverseDynamics::at`]).
//! Because the actual rates are Σ_i q̇_i u_i, Σ_i τ_i q̇_i = Σ_b V_b · W_b = d(T + V)/dt:
//! the energy balance holds by construction, and the tests check it by differences of T + V.
//!
//! **Joint wrenches** ([`reactions`]): body equilibrium with the drive forces above, solved
//! through the loops, exact where the mechanism is determinate and the minimum-norm solution
//! where it is overconstrained.
//!
//! The formulas ([`mass`]) are generic over the scalar; the facade here is `f64`, on the
//! solver's motion states.

pub mod mass;
pub mod reactions;

pub use mass::{MassModel, MassProperties, SpatialInertia, virtual_power};
pub use reactions::{Reaction, Reactions};

use crate::error::KinematicsError;
use crate::model::world_screws;
use crate::motion::{MotionState, body_twists};
use crate::solve::Kinematics;
use nalgebra::Vector3;
use screwkit_graph::{GraphError, Mechanism};
use screwkit_screw::{Transform, Twist, Wrench};

/// Why an inverse-dynamics evaluation failed.
#[derive(Debug, thiserror::Error)]
pub enum DynamicsError {
    /// Evaluating the mass properties (an expression of the params).
    #[error(transparent)]
    Graph(#[from] GraphError),
    /// The velocity solve for the unit input rates.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// The joints cannot balance the bodies' wrenches: the configuration is singular, or a
    /// body needs a wrench along a freedom that nothing drives (an idle spin with inertia).
    #[error(
        "the joint wrenches cannot balance the bodies (relative residual {residual:.1e}): the \
         configuration is singular, or a body needs a moment about a freedom nothing drives \
         (an idle spin with inertia)"
    )]
    Unbalanced {
        /// The relative residual of the equilibrium equations.
        residual: f64,
    },
}

/// A mechanism's mass properties with what the reactions need of its geometry.
#[derive(Debug, Clone)]
pub struct InverseDynamics {
    /// Every body's mass properties.
    pub mass: MassModel<f64>,
    /// Every joint's `at` point at the reference configuration (world frame).
    pub joint_at: Vec<Vector3<f64>>,
}

/// The inverse dynamics at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveState {
    /// The generalised force of each input, in the order of [`Kinematics::inputs`] (N·m for a
    /// rotation, N for a translation).
    pub tau: Vec<f64>,
    /// J.
    pub kinetic: f64,
    /// J (−Σ m g · c).
    pub potential: f64,
    /// W, Σ τ_i q̇_i.
    pub power: f64,
    /// The wrench each body needs (inertia and weight), world frame, about the origin.
    pub wrenches: Vec<Wrench<f64>>,
}

impl InverseDynamics {
    /// The `[[body]]` tables and gravity of `m` at its params.
    pub fn new(m: &Mechanism) -> Result<Self, GraphError> {
        let params = m.param_values_f64();
        Self::with_mass(m, MassModel::from_tables(m, &params)?)
    }

    /// Given mass properties for the bodies of `m` (e.g. derived from its structure).
    pub fn with_mass(m: &Mechanism, mass: MassModel<f64>) -> Result<Self, GraphError> {
        let joint_at = m.joint_positions::<f64>(&m.param_values_f64())?;
        Ok(Self { mass, joint_at })
    }

    /// Drive forces, energies and power at a motion state of `k` (the state's inputs are
    /// `k.inputs`).
    ///
    /// With one input moving (q̇ ≠ 0, a normal float), the state's own body twists are that
    /// input's unit-rate twists scaled by q̇ (the velocity solve is linear and the passive rates
    /// are its solution), so τ = Σ_b V_b · W_b / q̇ needs no further solve: the trajectory's
    /// factorisation has already paid for the basis. Otherwise (several inputs, or the input at
    /// rest) one velocity solve per input ([`Kinematics::velocity_basis`]).
    pub fn at(&self, k: &Kinematics, state: &MotionState) -> Result<DriveState, DynamicsError> {
        let poses: Vec<Transform<f64>> = state.bodies.iter().map(|b| b.pose).collect();
        let twists: Vec<Twist<f64>> = state.bodies.iter().map(|b| b.twist).collect();
        let accels: Vec<Twist<f64>> = state.bodies.iter().map(|b| b.acceleration).collect();
        let wrenches = self.mass.wrenches(&poses, &twists, &accels);
        let tau: Vec<f64> = match k.inputs.as_slice() {
            [f] if state.qd[*f].is_normal() => {
                vec![virtual_power(&twists, &wrenches) / state.qd[*f]]
            }
            _ => {
                let basis = k.velocity_basis(&state.q)?;
                let screws = world_screws(&k.model, &k.geometry, &poses, &state.q);
                (basis.iter())
                    .map(|u| virtual_power(&body_twists(&k.model, &screws, u), &wrenches))
                    .collect()
            }
        };
        let power = (k.inputs.iter().zip(&tau))
            .map(|(&f, t)| t * state.qd[f])
            .sum();
        Ok(DriveState {
            kinetic: self.mass.kinetic(&poses, &twists),
            potential: self.mass.potential(&poses),
            tau,
            power,
            wrenches,
        })
    }

    /// The joint wrenches at a motion state with its drive state ([`reactions::reactions`]).
    pub fn reactions(
        &self,
        k: &Kinematics,
        state: &MotionState,
        drive: &DriveState,
    ) -> Result<Reactions, DynamicsError> {
        reactions::reactions(k, &self.joint_at, state, drive)
    }

    /// The joint wrenches of several load cases at one configuration, one factorisation for
    /// all ([`reactions::reactions_of_cases`]).
    pub fn reactions_of_cases(
        &self,
        k: &Kinematics,
        state: &MotionState,
        drives: &[&DriveState],
    ) -> Result<Vec<Reactions>, DynamicsError> {
        reactions::reactions_of_cases(k, &self.joint_at, state, drives)
    }
}
