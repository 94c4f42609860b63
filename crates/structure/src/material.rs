//! Linear elastic isotropic materials.

use crate::error::StructureError;

/// A linear elastic isotropic material (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Young's modulus (Pa).
    pub e: f64,
    /// Poisson's ratio.
    pub nu: f64,
    /// Density (kg/m³).
    pub rho: f64,
}

impl Material {
    /// A material; E and ρ must be positive and ν inside (−1, ½), the range where the isotropic
    /// elastic energy is positive definite.
    pub fn new(e: f64, nu: f64, rho: f64) -> Result<Self, StructureError> {
        if !(e.is_finite() && e > 0.0) {
            return Err(StructureError::Material(format!(
                "Young's modulus E must be positive and finite, got {e} Pa"
            )));
        }
        if !(nu.is_finite() && nu > -1.0 && nu < 0.5) {
            return Err(StructureError::Material(format!(
                "Poisson's ratio must lie in (-1, 0.5), got {nu}"
            )));
        }
        if !(rho.is_finite() && rho > 0.0) {
            return Err(StructureError::Material(format!(
                "density must be positive and finite, got {rho} kg/m3"
            )));
        }
        Ok(Material { e, nu, rho })
    }

    /// A built-in material by name: `al7075-t6` (E 71.7 GPa, ν 0.33, ρ 2810 kg/m³, the values
    /// of ASM's aluminium 7075-T6 data sheet and of the TSDAM paper's FEA).
    pub fn named(name: &str) -> Result<Self, StructureError> {
        match name {
            "al7075-t6" => Material::new(71.7e9, 0.33, 2810.0),
            other => Err(StructureError::Material(format!(
                "unknown material `{other}`; built in: {}; or give E, nu and rho",
                BUILT_IN.join(", ")
            ))),
        }
    }

    /// Shear modulus G = E / 2(1 + ν).
    pub fn shear_modulus(&self) -> f64 {
        self.e / (2.0 * (1.0 + self.nu))
    }
}

/// Names [`Material::named`] knows.
pub(crate) const BUILT_IN: &[&str] = &["al7075-t6"];
