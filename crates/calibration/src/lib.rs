//! The paper's calibration pipeline, end to end, on our engine.
//!
//! [`calibrate`] runs the lateral-wall collapse through Plackett-Burman
//! screening ([`screening`]), the path of steepest ascent ([`ascent`]), a
//! Box-Behnken response surface with reduction, ANOVA and the solve for the
//! measured angle ([`surface`]), and verification runs at the optimum. Every
//! simulation is a [`RunSpec`] whose content hash keys an atomic,
//! checksummed [`Cache`]; a [`Runner`] takes runs from the cache, runs the
//! missing ones `jobs` at a time, or writes them as job files for a batch
//! scheduler ([`run_job`] executes one). [`verify_furrow`] runs the
//! soil-bin furrow with the calibrated model and compares it with a
//! furrow measurement file (the paper's Eq. 8).
//!
//! The key design decision: saturated responses are data, not failures. A
//! block that stands reads 90° and is treated as censored (the true angle
//! is at least 90°): the screening moves a saturated region to its
//! low-angle end, the ascent extends and bisects the path until the target
//! is bracketed by measurable angles, and the surface is fitted by the
//! censored-normal likelihood when any run stands. The report says which
//! of these happened and why.

pub mod ascent;
mod cache;
pub mod collapse_plots;
mod config;
mod error;
mod isolines;
mod json_file;
pub mod jump;
pub use json_file::read_json;
mod parameter;
mod pipeline;
pub mod plots;
mod record;
mod report_md;
pub mod repose_map;
mod run_spec;
mod runner;
pub mod screening;
pub mod surface;
mod verify_furrow;

pub use cache::{Cache, Lookup};
pub use config::{
    AscentConfig, CalibrationConfig, FactorSpec, JumpConfig, ScreeningConfig, SurfaceConfig, VerifyConfig,
};
pub use error::CalibError;
pub use parameter::Parameter;
pub use pipeline::{
    calibrate, calibrate_verified_on, calibrate_with, fidelity_name, Optimum, Report, VerificationReport,
};
pub use record::RunRecord;
pub use report_md::{write_atomic, write_furrow_report, write_report, ReportFiles};
pub use run_spec::{RunSpec, Scenario, SyntheticAngle, UserEffectValue, RESULTS_VERSION};
pub use runner::{run_job, JobFile, Progress, RunStats, Runner, Silent};
pub use verify_furrow::{
    load_params, verify_furrow, FurrowMeasurement, FurrowReport, MeasuredStation, StationComparison,
};
