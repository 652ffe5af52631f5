//! The soil-model parameters a calibration can vary, with their units and
//! physical domains.

use scenarios::SoilModel;
use serde::{Deserialize, Serialize};

/// A parameter of [`SoilModel`] that a factor sets (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Parameter {
    /// Soil shear modulus G (Pa).
    ShearModulus,
    /// Soil Poisson ratio ν.
    PoissonRatio,
    /// Soil-soil coefficient of restitution.
    Restitution,
    /// Soil-soil static friction coefficient.
    StaticFriction,
    /// Soil-soil rolling friction coefficient.
    RollingFriction,
    /// Soil-soil JKR surface energy γ (J/m²).
    SurfaceEnergy,
    /// Soil-wall static friction coefficient.
    WallStaticFriction,
    /// Soil-wall rolling friction coefficient.
    WallRollingFriction,
    /// Soil-wall coefficient of restitution.
    WallRestitution,
    /// A dummy (virtual) factor: sets nothing; its effect estimates error.
    Dummy,
}

impl Parameter {
    /// Unit of the values.
    pub fn unit(self) -> &'static str {
        match self {
            Parameter::ShearModulus => "Pa",
            Parameter::SurfaceEnergy => "J/m^2",
            _ => "",
        }
    }

    /// Physical domain `[min, max]` that a moved range is kept inside.
    pub fn domain(self) -> (f64, f64) {
        match self {
            Parameter::ShearModulus => (1e5, 1e10),
            Parameter::PoissonRatio => (0.0, 0.49),
            Parameter::Restitution | Parameter::WallRestitution => (0.01, 0.99),
            Parameter::StaticFriction | Parameter::WallStaticFriction => (0.0, 2.0),
            Parameter::RollingFriction | Parameter::WallRollingFriction => (0.0, 1.0),
            Parameter::SurfaceEnergy => (0.0, 50.0),
            Parameter::Dummy => (f64::NEG_INFINITY, f64::INFINITY),
        }
    }

    /// Sets the parameter in a model.
    pub fn apply(self, m: &mut SoilModel, v: f64) {
        match self {
            Parameter::ShearModulus => m.soil.shear_modulus = v,
            Parameter::PoissonRatio => m.soil.poisson_ratio = v,
            Parameter::Restitution => m.soil_soil.restitution = v,
            Parameter::StaticFriction => m.soil_soil.static_friction = v,
            Parameter::RollingFriction => m.soil_soil.rolling_friction = v,
            Parameter::SurfaceEnergy => m.soil_soil.surface_energy = v,
            Parameter::WallStaticFriction => m.soil_wall.static_friction = v,
            Parameter::WallRollingFriction => m.soil_wall.rolling_friction = v,
            Parameter::WallRestitution => m.soil_wall.restitution = v,
            Parameter::Dummy => {}
        }
    }

    /// Reads the parameter from a model (NaN for a dummy).
    pub fn get(self, m: &SoilModel) -> f64 {
        match self {
            Parameter::ShearModulus => m.soil.shear_modulus,
            Parameter::PoissonRatio => m.soil.poisson_ratio,
            Parameter::Restitution => m.soil_soil.restitution,
            Parameter::StaticFriction => m.soil_soil.static_friction,
            Parameter::RollingFriction => m.soil_soil.rolling_friction,
            Parameter::SurfaceEnergy => m.soil_soil.surface_energy,
            Parameter::WallStaticFriction => m.soil_wall.static_friction,
            Parameter::WallRollingFriction => m.soil_wall.rolling_friction,
            Parameter::WallRestitution => m.soil_wall.restitution,
            Parameter::Dummy => f64::NAN,
        }
    }
}
