//! The mass properties of a graph file, resolved: `[[body]]` tables (mass, centre of mass,
//! inertia about it) and `[dynamics]` (gravity). Contract: `shared/design/dynamics.md`, format
//! reference: docs/graph-format.md, "Mass properties".
//!
//! Values stay expressions of the params, like the geometry, so they can be evaluated in `f64`
//! or in dual numbers ([`Mechanism::mass_values`]); the builder has already checked them at the
//! file's params (mass ≥ 0, an inertia that a real mass distribution can have), with a span to
//! point at. The inertia is written `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` about the centre of mass,
//! world axes at the reference configuration, with the products Ixy = ∫ x y dm (not their
//! negatives): the tensor is `[[Ixx, −Ixy, −Ixz], [−Ixy, Iyy, −Iyz], [−Ixz, −Iyz, Izz]]`.
//!
//! Does not own: what the masses do (the kinematics crate's `dynamics` module), nor mass
//! derived from `[structure]` members (the structure crate).

use crate::error::{Result, Span};
use crate::expr::Expr;
use crate::ids::BodyId;
use crate::model::{Mechanism, Vec3Expr, eval, eval3};
use nalgebra::{Matrix3, Vector3};
use screwkit_screw::Scalar;

/// One `[[body]]` table.
#[derive(Debug, Clone)]
pub struct BodyMass {
    /// The body (index into [`Mechanism::bodies`]).
    pub body: BodyId,
    /// kg.
    pub mass: Expr,
    /// The centre of mass at the reference configuration, world frame (m).
    pub com: Vec3Expr,
    /// `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` about the centre of mass (kg m²), products as
    /// ∫ x y dm; zeros (a point mass) when the table has no `inertia`.
    pub inertia: [Expr; 6],
    /// The table's `id` value.
    pub span: Span,
}

/// `[[body]]` and `[dynamics]` of a file; empty when it has neither.
#[derive(Debug, Clone, Default)]
pub struct DynamicsSpec {
    /// The `[[body]]` tables (and each module copy's `[[module.body]]`), one per body at most.
    pub bodies: Vec<BodyMass>,
    /// m/s², world frame; `None` without gravity.
    pub gravity: Option<Vec3Expr>,
}

impl DynamicsSpec {
    /// Whether the file gives any mass property at all.
    pub fn has_mass(&self) -> bool {
        !self.bodies.is_empty()
    }
}

/// One body's mass properties evaluated in `T`, at the reference configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassValues<T: Scalar> {
    /// The body.
    pub body: BodyId,
    /// Mass (kg).
    pub mass: T,
    /// Centre of mass (m), world frame at the reference configuration.
    pub com: Vector3<T>,
    /// The inertia tensor about the centre of mass (world axes, reference configuration).
    pub inertia: Matrix3<T>,
}

/// The inertia tensor of `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` with Ixy = ∫ x y dm.
pub fn inertia_tensor<T: Scalar>(i: &[T; 6]) -> Matrix3<T> {
    let [xx, yy, zz, xy, xz, yz] = *i;
    Matrix3::new(xx, -xy, -xz, -xy, yy, -yz, -xz, -yz, zz)
}

impl Mechanism {
    /// Every `[[body]]` table's values at param values `params` (in params order, as
    /// [`Mechanism::param_values`] gives them).
    pub fn mass_values<T: Scalar>(&self, params: &[T]) -> Result<Vec<MassValues<T>>> {
        let index = self.param_index();
        self.dynamics
            .bodies
            .iter()
            .map(|b| {
                let mut i = [T::zero(); 6];
                for (k, e) in b.inertia.iter().enumerate() {
                    i[k] = eval(e, &index, params)?;
                }
                Ok(MassValues {
                    body: b.body,
                    mass: eval(&b.mass, &index, params)?,
                    com: eval3(&b.com, &index, params)?,
                    inertia: inertia_tensor(&i),
                })
            })
            .collect()
    }

    /// `[dynamics] gravity` at `params` (zero without it).
    pub fn gravity<T: Scalar>(&self, params: &[T]) -> Result<Vector3<T>> {
        match &self.dynamics.gravity {
            Some(g) => eval3(g, &self.param_index(), params),
            None => Ok(Vector3::zeros()),
        }
    }
}
