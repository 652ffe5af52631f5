//! The soil model a scenario runs: materials, pair coefficients, laws.

use dem_contact::{HertzMindlinJkr, Material, PairCoefficients};
use dem_engine::{EngineError, MaterialTable};
use serde::{Deserialize, Serialize};

use crate::grain::GrainShape;

/// Material index of the soil in a scenario's table.
pub const SOIL: u16 = 0;
/// Material index of the walls (PMMA box, steel opener).
pub const WALL: u16 = 1;
/// Material index of a symmetry plane: the wall material with the soil's
/// restitution against walls but no friction, rolling resistance or
/// cohesion, so that it carries no shear (the mid-plane of a symmetric box).
pub const MIRROR: u16 = 2;
/// Material index of the side walls of a slice that stands for a wider box
/// (the collapse's `represented_width`): the wall material with the
/// soil-wall friction and rolling friction scaled by the slice's width over
/// the width it stands for; only in a table made by
/// [`SoilModel::table_with_side_walls`].
pub const SCALED_SIDE: u16 = 3;

/// A DEM soil model: what calibration tunes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SoilModel {
    /// Soil particles. Default: the paper's optimum, G = 1.2 MPa, ν = 0.2,
    /// ρ = 1661 kg/m³.
    pub soil: Material,
    /// Walls. Default: the paper's PMMA, G = 2 MPa, ν = 0.3, ρ = 1180 kg/m³.
    pub wall: Material,
    /// Soil-soil coefficients. Default: the paper's optimum, e = 0.3,
    /// μ_s = 0.3, μ_r = 0.2, γ = 1.5 J/m².
    pub soil_soil: PairCoefficients,
    /// Soil-wall coefficients. Default: e = 0.3, μ_s = 0.3, μ_r = 0.2, no
    /// cohesion (the paper does not give them).
    pub soil_wall: PairCoefficients,
    /// Contact laws. Default: Hertz-Mindlin + JKR + constant-torque rolling
    /// (plastic unloading and the capillary bridge off).
    pub laws: HertzMindlinJkr,
    /// Particle size polydispersity: radii uniform in r(1 ± spread) around
    /// the scenario's particle radius, in [0, 0.5]. Default: 0 (mono-sized,
    /// as in the paper).
    pub radius_spread: f64,
    /// Grain shape: a sphere or a clump of overlapping spheres of the same
    /// volume (needs `radius_spread` 0). Default: a sphere (left out of
    /// written files, so that a sphere model reads and hashes as before).
    #[serde(skip_serializing_if = "GrainShape::is_sphere")]
    pub grain: GrainShape,
}

impl Default for SoilModel {
    fn default() -> Self {
        Self {
            soil: Material { shear_modulus: 1.2e6, poisson_ratio: 0.2, density: 1661.0 },
            wall: Material::pmma(),
            soil_soil: PairCoefficients {
                restitution: 0.3,
                static_friction: 0.3,
                rolling_friction: 0.2,
                surface_energy: 1.5,
            },
            soil_wall: PairCoefficients {
                restitution: 0.3,
                static_friction: 0.3,
                rolling_friction: 0.2,
                surface_energy: 0.0,
            },
            laws: HertzMindlinJkr::default(),
            radius_spread: 0.0,
            grain: GrainShape::Sphere,
        }
    }
}

impl SoilModel {
    /// The engine's material table: soil is 0, walls are 1, a symmetry
    /// plane is 2 ([`MIRROR`]).
    pub fn table(&self) -> Result<MaterialTable, EngineError> {
        self.soil.validate()?;
        self.wall.validate()?;
        self.laws.validate()?;
        if self.laws.eepa.is_on() {
            for (field, g) in [
                ("soil_soil.surface_energy", self.soil_soil.surface_energy),
                ("soil_wall.surface_energy", self.soil_wall.surface_energy),
            ] {
                if g > 0.0 {
                    return Err(EngineError::InvalidConfig {
                        field: field.into(),
                        reason: format!(
                            "{g} J/m^2 switches JKR on, which EEPA replaces: set it to 0 and EEPA's own laws.eepa.surface_energy"
                        ),
                    });
                }
            }
        }
        if !(0.0..=0.5).contains(&self.radius_spread) {
            return Err(EngineError::InvalidConfig {
                field: "radius_spread".into(),
                reason: format!("{} must be in [0, 0.5]", self.radius_spread),
            });
        }
        self.grain.validate("grain", self.radius_spread)?;
        let mut t = MaterialTable::single(self.soil, self.soil_soil);
        t.add(self.wall);
        t.set_pair(SOIL, WALL, self.soil_wall);
        t.set_pair(WALL, WALL, self.soil_wall);
        t.add(self.wall);
        let smooth = PairCoefficients {
            static_friction: 0.0,
            rolling_friction: 0.0,
            surface_energy: 0.0,
            ..self.soil_wall
        };
        t.set_pair(SOIL, MIRROR, smooth);
        t.set_pair(WALL, MIRROR, smooth);
        t.set_pair(MIRROR, MIRROR, smooth);
        Ok(t)
    }

    /// The soil's JKR pull-off force between two grains of radius
    /// `radius`, 3πγR* with R* = radius/2, in grain weights (ρ·4/3·πr³·g,
    /// g = 9.81 m/s²): the granular Bond number of its cohesion. A capillary
    /// bridge in `laws` is not counted.
    pub fn bond_number(&self, radius: f64) -> f64 {
        let weight = self.soil.density * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3) * 9.81;
        dem_contact::jkr::pull_off_force(self.soil_soil.surface_energy, 0.5 * radius) / weight
    }

    /// [`Self::table`] plus the side walls of a slice ([`SCALED_SIDE`],
    /// index 3): soil-wall static and rolling friction times `scale` (in
    /// (0, 1]), restitution and surface energy unchanged.
    pub fn table_with_side_walls(&self, scale: f64) -> Result<MaterialTable, EngineError> {
        if !(scale > 0.0 && scale <= 1.0) {
            return Err(EngineError::InvalidConfig {
                field: "side wall scale".into(),
                reason: format!("{scale} must be in (0, 1]"),
            });
        }
        let mut t = self.table()?;
        t.add(self.wall);
        let scaled = PairCoefficients {
            static_friction: self.soil_wall.static_friction * scale,
            rolling_friction: self.soil_wall.rolling_friction * scale,
            ..self.soil_wall
        };
        t.set_pair(SOIL, SCALED_SIDE, scaled);
        t.set_pair(WALL, SCALED_SIDE, scaled);
        t.set_pair(MIRROR, SCALED_SIDE, scaled);
        t.set_pair(SCALED_SIDE, SCALED_SIDE, scaled);
        Ok(t)
    }
}
