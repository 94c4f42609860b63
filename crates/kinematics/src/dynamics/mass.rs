//! Mass properties of bodies and what a moving mass needs: [`MassProperties`] at the reference
//! configuration, [`SpatialInertia`] placed in a configuration, the Newton–Euler wrench a body
//! needs to follow its motion, and its kinetic and potential energy. Generic over the scalar,
//! so derivatives (num-dual) flow through every formula.
//!
//! Conventions: world frame throughout; a body's twist V = (ω; v) is its spatial twist (v the
//! velocity of the body point at the world origin), its acceleration A = dV/dt
//! ([`crate::BodyMotion`]); a [`Wrench`] is (f; m) with m about the world origin, and power is
//! f·v + m·ω.

use nalgebra::{Matrix3, Vector3};
use screwkit_graph::{GraphError, Mechanism};
use screwkit_screw::{Scalar, Transform, Twist, Wrench};

/// A body's mass, centre of mass and inertia tensor about it, at the reference configuration
/// (world frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties<T: Scalar> {
    /// kg.
    pub mass: T,
    /// Centre of mass (m).
    pub com: Vector3<T>,
    /// About the centre of mass, world axes: `[[Ixx, −Ixy, −Ixz], …]` with Ixy = ∫ x y dm.
    pub inertia: Matrix3<T>,
}

impl<T: Scalar> MassProperties<T> {
    /// No mass.
    pub fn zero() -> Self {
        Self {
            mass: T::zero(),
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }

    /// No mass and no inertia.
    pub fn is_massless(&self) -> bool {
        self.mass.value() == 0.0 && self.inertia.iter().all(|x| x.value() == 0.0)
    }

    /// The mass properties when the body has the displacement `g` from its reference pose.
    pub fn posed(&self, g: &Transform<T>) -> SpatialInertia<T> {
        let r = g.rotation;
        SpatialInertia {
            mass: self.mass,
            com: g.transform_point(&self.com),
            inertia: r * self.inertia * r.transpose(),
        }
    }

    /// Two bodies' mass properties as one (a body made of parts).
    pub fn combine(&self, other: &Self) -> Self {
        let m = self.mass + other.mass;
        if m.value() == 0.0 {
            return Self {
                inertia: self.inertia + other.inertia,
                ..Self::zero()
            };
        }
        let com = (self.com * self.mass + other.com * other.mass) / m;
        // Parallel axes: I_c + m (|d|² 1 − d dᵀ) for each part's offset d from the new centre.
        let shift = |p: &Self| {
            let d = p.com - com;
            (Matrix3::identity() * d.dot(&d) - d * d.transpose()) * p.mass
        };
        Self {
            mass: m,
            com,
            inertia: self.inertia + shift(self) + other.inertia + shift(other),
        }
    }
}

/// Mass properties placed in a configuration: mass, centre of mass and inertia about it, all in
/// the world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialInertia<T: Scalar> {
    /// kg.
    pub mass: T,
    /// Centre of mass (m).
    pub com: Vector3<T>,
    /// About the centre of mass (kg m²).
    pub inertia: Matrix3<T>,
}

impl<T: Scalar> SpatialInertia<T> {
    /// The velocity of the centre of mass for body twist `v`.
    pub fn com_velocity(&self, v: &Twist<T>) -> Vector3<T> {
        v.v + v.w.cross(&self.com)
    }

    /// The wrench the body needs to move with twist `v` and acceleration `a` against gravity
    /// `g` (m/s²): Newton–Euler about the centre of mass,
    /// f = m (a_c − g), n_c = I α + ω × I ω, moved to the origin, m = n_c + c × f.
    pub fn wrench(&self, v: &Twist<T>, a: &Twist<T>, g: &Vector3<T>) -> Wrench<T> {
        let c = self.com;
        let (w, alpha) = (v.w, a.w);
        let vc = self.com_velocity(v);
        let ac = a.v + alpha.cross(&c) + w.cross(&vc);
        let f = (ac - g) * self.mass;
        let nc = self.inertia * alpha + w.cross(&(self.inertia * w));
        Wrench::new(f, nc + c.cross(&f))
    }

    /// ½ m |v_c|² + ½ ωᵀ I ω.
    pub fn kinetic(&self, v: &Twist<T>) -> T {
        let vc = self.com_velocity(v);
        let half = T::cst(0.5);
        (vc.dot(&vc) * self.mass + v.w.dot(&(self.inertia * v.w))) * half
    }

    /// −m g · c: zero with the centre of mass at the origin.
    pub fn potential(&self, g: &Vector3<T>) -> T {
        -(g.dot(&self.com) * self.mass)
    }
}

/// The mass properties of every body of a mechanism (massless where nothing is given) and
/// gravity.
#[derive(Debug, Clone, PartialEq)]
pub struct MassModel<T: Scalar> {
    /// In the order of the mechanism's bodies.
    pub bodies: Vec<MassProperties<T>>,
    /// m/s², world frame.
    pub gravity: Vector3<T>,
}

impl<T: Scalar> MassModel<T> {
    /// Every body massless, no gravity.
    pub fn massless(bodies: usize) -> Self {
        Self {
            bodies: vec![MassProperties::zero(); bodies],
            gravity: Vector3::zeros(),
        }
    }

    /// The `[[body]]` tables and `[dynamics] gravity` of `m` at param values `params` (params
    /// order); bodies without a table are massless.
    pub fn from_tables(m: &Mechanism, params: &[T]) -> Result<Self, GraphError> {
        let mut out = Self::massless(m.bodies.len());
        for v in m.mass_values(params)? {
            out.bodies[v.body] = MassProperties {
                mass: v.mass,
                com: v.com,
                inertia: v.inertia,
            };
        }
        out.gravity = m.gravity(params)?;
        Ok(out)
    }

    /// Whether some body has mass or inertia.
    pub fn has_mass(&self) -> bool {
        self.bodies.iter().any(|b| !b.is_massless())
    }

    /// The wrench every body needs ([`SpatialInertia::wrench`]) at body poses, twists and
    /// accelerations given per body.
    pub fn wrenches(
        &self,
        poses: &[Transform<T>],
        twists: &[Twist<T>],
        accels: &[Twist<T>],
    ) -> Vec<Wrench<T>> {
        (self.bodies.iter().enumerate())
            .map(|(b, p)| {
                if p.is_massless() {
                    Wrench::zero()
                } else {
                    p.posed(&poses[b])
                        .wrench(&twists[b], &accels[b], &self.gravity)
                }
            })
            .collect()
    }

    /// Σ_b ½ m |v_c|² + ½ ωᵀ I ω.
    pub fn kinetic(&self, poses: &[Transform<T>], twists: &[Twist<T>]) -> T {
        (self.bodies.iter().enumerate())
            .filter(|(_, p)| !p.is_massless())
            .fold(T::zero(), |s, (b, p)| {
                s + p.posed(&poses[b]).kinetic(&twists[b])
            })
    }

    /// Σ_b −m g · c.
    pub fn potential(&self, poses: &[Transform<T>]) -> T {
        (self.bodies.iter().enumerate())
            .filter(|(_, p)| !p.is_massless())
            .fold(T::zero(), |s, (b, p)| {
                s + p.posed(&poses[b]).potential(&self.gravity)
            })
    }
}

/// Σ_b V_b · W_b: the power of wrenches `w` on twists `v`, body by body; with `v` the body
/// twists of a unit input rate, the generalised force that input must supply.
pub fn virtual_power<T: Scalar>(v: &[Twist<T>], w: &[Wrench<T>]) -> T {
    v.iter()
        .zip(w)
        .fold(T::zero(), |s, (v, w)| s + v.pairing(w))
}
