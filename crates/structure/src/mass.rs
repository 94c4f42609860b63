//! Mass properties of bodies built of uniform members: each member of a body
//! ([`screwkit_kinematics::bodies`], the same bars the frame model is made of) a straight
//! beam of its section and the `[structure]` material's density, and a body the sum of its
//! members (contract: `shared/design/dynamics.md`, "Bodies without a `[[body]]` table …").
//!
//! A member of length L, direction d, section area A and second moments Iy, Iz, density ρ has
//! mass m = ρ A L at its midpoint and, about it, the inertia
//! m L²/12 (1 − d dᵀ) + ρ L (J d dᵀ + (Iy + Iz)/2 (1 − d dᵀ)), J = Iy + Iz:
//! a slender bar plus its section's own rotary inertia (averaged over the section's
//! orientation, which the file does not fix; exact for a circular section). Bodies that are
//! rigid without members (three or more anchors off a line, no member listed) or a single
//! point have no members, and so no mass here.

use crate::from_mechanism::{BuildError, material, section};
use nalgebra::Matrix3;
use screwkit_graph::{BodyId, Mechanism};
use screwkit_kinematics::MassProperties;
use screwkit_kinematics::bodies::{Bodies, Shape};

/// Every body's mass properties from its members, in the order of [`Mechanism::bodies`], at
/// the reference configuration; massless bodies where the file has no `[structure]`.
pub fn member_mass(m: &Mechanism) -> Result<Vec<MassProperties<f64>>, BuildError> {
    let Some(spec) = &m.structure else {
        return Ok(vec![MassProperties::zero(); m.bodies.len()]);
    };
    let rho = material(&spec.material)?.rho;
    let bodies = Bodies::new(m, &spec.members)?;
    let mut out = Vec::with_capacity(m.bodies.len());
    for (b, body) in bodies.bodies.iter().enumerate() {
        let mut total = MassProperties::zero();
        if let Shape::Members { members, .. } = &body.shape {
            let sec = section(spec.section_of(BodyId::new(b)))?;
            for &[s, t] in members {
                let (p, q) = (body.reference[body.sites[s]], body.reference[body.sites[t]]);
                let len = (q - p).norm();
                let d = (q - p) / len;
                let mass = rho * sec.area() * len;
                let across = Matrix3::identity() - d * d.transpose();
                let (iy, iz) = (sec.iy(), sec.iz());
                let inertia = across * (mass * len * len / 12.0)
                    + (d * d.transpose() * (iy + iz) + across * ((iy + iz) / 2.0)) * (rho * len);
                total = total.combine(&MassProperties {
                    mass,
                    com: (p + q) / 2.0,
                    inertia,
                });
            }
        }
        out.push(total);
    }
    Ok(out)
}
