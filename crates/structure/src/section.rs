//! Cross-sections of prismatic members: area, second moments, torsion constant, Cowper's shear
//! coefficients and the outer-fibre distance for stresses.
//!
//! Local axes: x along the member, y and z in the section. `Iy` is the second moment about the
//! local y axis (bending in the x–z plane), `Iz` about z (bending in x–y).

use crate::error::StructureError;
use std::f64::consts::PI;

/// A section's geometry. Shear coefficients depend on Poisson's ratio, so they are asked for
/// with the material's ν ([`Section::shear_coefficient`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Section {
    /// A circular tube: outer diameter and wall thickness (m).
    Tube {
        /// Outer diameter (m).
        outer: f64,
        /// Wall thickness (m), below half the outer diameter.
        wall: f64,
    },
    /// A solid circle of this diameter (m).
    Solid {
        /// Diameter (m).
        diameter: f64,
    },
    /// Any section given by its properties (m², m⁴). `shear_coefficient` κ (As = κA, the same
    /// in both directions) is optional: without it the section is rigid in shear (Φ = 0 even
    /// for a Timoshenko element), as a code without shear areas would treat it.
    /// `outer_fibre` is the largest distance from the centroid, needed for stresses.
    Generic {
        /// Area A (m²).
        area: f64,
        /// Second moment about the local y axis (m⁴).
        iy: f64,
        /// Second moment about the local z axis (m⁴).
        iz: f64,
        /// Saint-Venant torsion constant J (m⁴).
        j: f64,
        /// Shear coefficient κ, or `None` for a section rigid in shear.
        shear_coefficient: Option<f64>,
        /// Largest distance from the centroid (m), or `None` if stresses are not wanted.
        outer_fibre: Option<f64>,
    },
}

fn positive(name: &str, value: f64) -> Result<(), StructureError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(StructureError::Section(format!(
            "{name} must be a positive finite number, got {value}"
        )))
    }
}

impl Section {
    /// A circular tube; refuses non-positive sizes and a wall reaching the centre (ask for a
    /// solid section instead).
    pub fn tube(outer: f64, wall: f64) -> Result<Self, StructureError> {
        positive("tube outer diameter", outer)?;
        positive("tube wall thickness", wall)?;
        if wall >= outer / 2.0 {
            return Err(StructureError::Section(format!(
                "tube wall {wall} m is not thinner than the outer radius {} m: use a solid section",
                outer / 2.0
            )));
        }
        Ok(Section::Tube { outer, wall })
    }

    /// A solid circle; refuses a non-positive or non-finite diameter.
    pub fn solid(diameter: f64) -> Result<Self, StructureError> {
        positive("solid diameter", diameter)?;
        Ok(Section::Solid { diameter })
    }

    /// A generic section. Besides positivity it refuses properties no section can have (the
    /// usual sign of a unit slip such as mm⁴ for m⁴): a torsion constant above the polar moment
    /// (J ≤ Iy + Iz, Saint-Venant) and a polar moment below the disc's of the same area
    /// (Iy + Iz ≥ A²/2π, the disc minimises it).
    pub fn generic(area: f64, iy: f64, iz: f64, j: f64) -> Result<Self, StructureError> {
        positive("section area A", area)?;
        positive("second moment Iy", iy)?;
        positive("second moment Iz", iz)?;
        positive("torsion constant J", j)?;
        let polar = iy + iz;
        if j > polar * (1.0 + 1e-9) {
            return Err(StructureError::Section(format!(
                "torsion constant J = {j:e} m⁴ exceeds the polar moment Iy + Iz = {polar:e} m⁴, which no section can"
            )));
        }
        let disc = area * area / (2.0 * PI);
        if polar < disc * (1.0 - 1e-9) {
            return Err(StructureError::Section(format!(
                "Iy + Iz = {polar:e} m⁴ is below A²/2π = {disc:e} m⁴ (a disc of area A), which no section can: check the units of A and I"
            )));
        }
        Ok(Section::Generic {
            area,
            iy,
            iz,
            j,
            shear_coefficient: None,
            outer_fibre: None,
        })
    }

    /// The generic section with a shear coefficient κ in (0, 1].
    pub fn with_shear_coefficient(self, kappa: f64) -> Result<Self, StructureError> {
        positive("shear coefficient", kappa)?;
        if kappa > 1.0 {
            return Err(StructureError::Section(format!(
                "shear coefficient {kappa} above 1: κ = As/A of a section is at most 1"
            )));
        }
        match self {
            Section::Generic {
                area,
                iy,
                iz,
                j,
                outer_fibre,
                ..
            } => Ok(Section::Generic {
                area,
                iy,
                iz,
                j,
                shear_coefficient: Some(kappa),
                outer_fibre,
            }),
            _ => Err(StructureError::Section(
                "a shear coefficient can be given only for a generic section (circles use Cowper's)"
                    .into(),
            )),
        }
    }

    /// The generic section with its outer-fibre distance (m), for stresses.
    pub fn with_outer_fibre(self, c: f64) -> Result<Self, StructureError> {
        positive("outer-fibre distance", c)?;
        match self {
            Section::Generic {
                area,
                iy,
                iz,
                j,
                shear_coefficient,
                ..
            } => Ok(Section::Generic {
                area,
                iy,
                iz,
                j,
                shear_coefficient,
                outer_fibre: Some(c),
            }),
            _ => Err(StructureError::Section(
                "an outer-fibre distance can be given only for a generic section".into(),
            )),
        }
    }

    /// Outer and inner radius of a circular section (inner 0 for a solid).
    fn radii(&self) -> Option<(f64, f64)> {
        match *self {
            Section::Tube { outer, wall } => Some((outer / 2.0, outer / 2.0 - wall)),
            Section::Solid { diameter } => Some((diameter / 2.0, 0.0)),
            Section::Generic { .. } => None,
        }
    }

    /// Area (m²).
    pub fn area(&self) -> f64 {
        match (*self, self.radii()) {
            (Section::Generic { area, .. }, _) => area,
            (_, Some((ro, ri))) => PI * (ro * ro - ri * ri),
            _ => unreachable!("circular sections have radii"),
        }
    }

    /// Second moment about the local y axis.
    pub fn iy(&self) -> f64 {
        match (*self, self.radii()) {
            (Section::Generic { iy, .. }, _) => iy,
            (_, Some((ro, ri))) => PI * (ro.powi(4) - ri.powi(4)) / 4.0,
            _ => unreachable!("circular sections have radii"),
        }
    }

    /// Second moment about the local z axis.
    pub fn iz(&self) -> f64 {
        match *self {
            Section::Generic { iz, .. } => iz,
            _ => self.iy(),
        }
    }

    /// Saint-Venant torsion constant; for a circle (solid or tube) the polar moment.
    pub fn torsion_constant(&self) -> f64 {
        match *self {
            Section::Generic { j, .. } => j,
            _ => 2.0 * self.iy(),
        }
    }

    /// Polar moment Iy + Iz, for the rotary inertia in torsion.
    pub fn polar_moment(&self) -> f64 {
        self.iy() + self.iz()
    }

    /// Cowper's (1966) shear coefficient κ for Poisson's ratio `nu`: the hollow circle
    /// k = 6(1+ν)(1+m²)² / [(7+6ν)(1+m²)² + (20+12ν)m²] with m = ri/ro, which is
    /// 6(1+ν)/(7+6ν) for the solid circle (m = 0). `None` for a generic section without one.
    pub fn shear_coefficient(&self, nu: f64) -> Option<f64> {
        match (*self, self.radii()) {
            (
                Section::Generic {
                    shear_coefficient, ..
                },
                _,
            ) => shear_coefficient,
            (_, Some((ro, ri))) => {
                let m = ri / ro;
                let a = (1.0 + m * m).powi(2);
                Some(6.0 * (1.0 + nu) * a / ((7.0 + 6.0 * nu) * a + (20.0 + 12.0 * nu) * m * m))
            }
            _ => unreachable!("circular sections have radii"),
        }
    }

    /// Largest distance of a fibre from the centroid (the outer radius for circles).
    pub fn outer_fibre(&self) -> Option<f64> {
        match (*self, self.radii()) {
            (Section::Generic { outer_fibre, .. }, _) => outer_fibre,
            (_, Some((ro, _))) => Some(ro),
            _ => unreachable!("circular sections have radii"),
        }
    }

    /// Whether bending stress is the same in every direction (circles): then the resultant
    /// moment √(My² + Mz²) gives the peak fibre stress exactly.
    pub fn is_circular(&self) -> bool {
        self.radii().is_some()
    }
}
