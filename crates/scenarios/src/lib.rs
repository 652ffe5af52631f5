//! Virtual tests on the DEM engine, each measuring what a laboratory would.
//!
//! A scenario is a config (serde, with presets whose defaults are the
//! paper's set-up), and a `run(model, config, seed) -> Observables` that is
//! deterministic for a seed. [`Observables`] are named scalars and profiles
//! with units and provenance, the common currency of calibration and of
//! comparison with measurements.
//!
//! The key design decision: the measurement is part of the scenario and is
//! stated (the angle of repose is the fitted slope of the surface profile
//! between 20 % and 80 % of its height, see `surface.rs`), because an angle
//! of repose depends on how it is measured as much as on the soil.
//!
//! Scenarios: the lateral-wall collapse ([`run_collapse`]), the soil-bin
//! furrow ([`run_furrow`]), the direct shear test ([`run_shear`]), the
//! confined compression test ([`run_compression`]) and the wall friction
//! test ([`run_wall_friction`]), with
//! their measurements: the heap's slope
//! (`surface.rs`), furrow width and depth from a cross-section
//! ([`measure_section`], the paper's Fig. 10 and Eq. 8), and the
//! Mohr-Coulomb fit of a shear test ([`fit_mohr_coulomb`]).

mod catalog;
mod checks;
mod collapse;
mod compression;
mod fidelity;
mod furrow;
mod furrow_section;
mod grain;
mod mohr_coulomb;
mod observables;
mod repose_angle;
mod sample_cell;
mod shear;
mod soil;
mod surface;
mod wall_friction;

pub use catalog::ScenarioKind;
pub use collapse::{run_collapse, run_collapse_with, CollapseConfig, Release};
pub use compression::{run_compression, run_compression_with, CompressionConfig};
pub use fidelity::Fidelity;
pub use furrow::{opener_mesh, run_furrow, run_furrow_with, FurrowConfig, OpenerConfig};
pub use furrow_section::{comprehensive_error, measure_section, FurrowSection};
pub use grain::GrainShape;
pub use mohr_coulomb::{fit_mohr_coulomb, MohrCoulomb};
pub use observables::{ObservableInfo, Observables, Profile, Provenance, Scalar, Shape};
pub use repose_angle::{
    face, line_fit, read_angles, slope_angle, top_to_toe, AngleDefinition, AngleReading, AngleReadings,
    AngleRules,
};
pub use sample_cell::CohesionFrom;
pub use shear::{overlap_area, run_shear, run_shear_with, ShearConfig};
pub use soil::{SoilModel, MIRROR, SCALED_SIDE, SOIL, WALL};
pub use surface::{ends_in_a_face, mean_change, surface_profile, top_intact_to, SurfaceProfile};
pub use wall_friction::{run_wall_friction, run_wall_friction_with, WallFrictionConfig};

use thiserror::Error;

/// What can go wrong running a scenario.
#[derive(Debug, Error)]
pub enum ScenarioError {
    /// A config field is invalid.
    #[error("{field}: {reason}")]
    Config {
        /// The field.
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// The engine refused or failed.
    #[error(transparent)]
    Engine(#[from] dem_engine::EngineError),
}
