//! Bulk material properties of a particle or wall species.

use serde::{Deserialize, Serialize};

use crate::error::{positive, ContactError};

/// Elastic properties and density of one material (SI units).
///
/// Young's modulus is derived, never stored: `E = 2G(1 + ν)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Shear modulus G in Pa. Default: 1.2e6 (the paper's calibrated soil).
    pub shear_modulus: f64,
    /// Poisson ratio ν, in (−1, 0.5). Default: 0.2.
    pub poisson_ratio: f64,
    /// Density in kg/m³. Default: 1661 (the paper's soil).
    pub density: f64,
}

impl Default for Material {
    fn default() -> Self {
        Self { shear_modulus: 1.2e6, poisson_ratio: 0.2, density: 1661.0 }
    }
}

impl Material {
    /// The PMMA of the paper's box: G = 2 MPa, ν = 0.3, ρ = 1180 kg/m³.
    pub fn pmma() -> Self {
        Self { shear_modulus: 2.0e6, poisson_ratio: 0.3, density: 1180.0 }
    }

    /// Structural steel (the ring, floor and lid of an oedometer): G = 79 GPa,
    /// ν = 0.3, ρ = 7850 kg/m³.
    pub fn steel() -> Self {
        Self { shear_modulus: 7.9e10, poisson_ratio: 0.3, density: 7850.0 }
    }

    /// Young's modulus `E = 2G(1 + ν)` in Pa.
    pub fn youngs_modulus(&self) -> f64 {
        2.0 * self.shear_modulus * (1.0 + self.poisson_ratio)
    }

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), ContactError> {
        positive("shear_modulus", self.shear_modulus)?;
        positive("density", self.density)?;
        let nu = self.poisson_ratio;
        if !nu.is_finite() || nu <= -1.0 || nu >= 0.5 {
            return Err(ContactError::InvalidParameter {
                field: "poisson_ratio",
                value: nu,
                reason: "must lie in (-1, 0.5)",
            });
        }
        Ok(())
    }
}
