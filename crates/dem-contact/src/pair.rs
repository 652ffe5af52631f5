//! Interaction coefficients of a pair of materials (soil-soil, soil-wall).

use serde::{Deserialize, Serialize};

use crate::error::{non_negative, ContactError};

/// Coefficients that belong to a material *pair*, as EDEM's "interaction" tab.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct PairCoefficients {
    /// Coefficient of restitution e in (0, 1]. Default: 0.3.
    pub restitution: f64,
    /// Static (sliding) friction coefficient μ_s ≥ 0. Default: 0.3.
    pub static_friction: f64,
    /// Rolling friction coefficient μ_r ≥ 0 (dimensionless). Default: 0.2.
    pub rolling_friction: f64,
    /// JKR surface energy γ in J/m² ≥ 0; the work of adhesion is w = 2γ.
    /// Default: 0 (no cohesion).
    pub surface_energy: f64,
}

impl Default for PairCoefficients {
    fn default() -> Self {
        Self { restitution: 0.3, static_friction: 0.3, rolling_friction: 0.2, surface_energy: 0.0 }
    }
}

impl PairCoefficients {
    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), ContactError> {
        let e = self.restitution;
        if !e.is_finite() || e <= 0.0 || e > 1.0 {
            return Err(ContactError::InvalidParameter {
                field: "restitution",
                value: e,
                reason: "must lie in (0, 1]",
            });
        }
        non_negative("static_friction", self.static_friction)?;
        non_negative("rolling_friction", self.rolling_friction)?;
        non_negative("surface_energy", self.surface_energy)?;
        Ok(())
    }
}
