//! Compare a DEM soil model with measurements, see where it fails, find
//! the missing physical effect, add it, and watch the error fall.
//!
//! A [`MeasurementSet`] (experiments and their observables with
//! uncertainties) meets a [`ModelSpec`] (effects, fixed and free
//! parameters) through a [`Simulator`]: the engine via the cached
//! `calibration::Runner`, or the [`ClosedForm`] surrogate that tests the
//! statistics. [`compare`] tabulates residuals and z-scores, [`fit()`]
//! calibrates the free parameters to every observable at once
//! (Levenberg-Marquardt on the whitened residuals, with an identifiability
//! report), [`diagnose`] runs a score test per candidate effect the model
//! lacks, [`discover`] adds the best one and refits until none is
//! significant, and [`synth`] writes data from a truth model with hidden
//! effects.
//!
//! The key design decision: the statistics see only the whitened residual
//! vector r = (measured − simulated)/σ and its sensitivities. σ combines
//! the measurement's uncertainty with the standard error of the simulated
//! replicate mean, so a noisy simulation cannot pass for a failing model.

pub mod closed_form;
pub mod compare;
pub mod diagnose;
pub mod discover;
mod effects;
mod error;
pub mod fit;
mod fit_book;
mod measurement;
mod model_spec;
pub mod propose;
mod refine;
pub mod removal;
pub mod report;
pub mod rivals;
mod simulate;
pub mod synth;

pub use closed_form::{ClosedForm, ClosedFormScatter};
pub use compare::{compare, Comparison, Residual};
pub use diagnose::{diagnose, CandidateTest, DiagnoseOptions, Diagnosis};
pub use discover::{discover, DiscoverOptions, DiscoverReport, DiscoverStep};
pub use effects::{builtin_effects, EffectInfo, Registry, UserEffect, BASE_PARAMETERS, SETTINGS};
pub use error::DiscoveryError;
pub use fit::{fit, FitOptions, FitReport, Identifiability};
pub use measurement::{Conditions, Experiment, Measured, MeasurementSet, Observation};
pub use model_spec::{soil_model, FreeParameter, ModelSpec, ParamSet};
pub use propose::{propose, Proposal, ProposeOptions};
pub use removal::RemovalTest;
pub use rivals::{Rival, RivalReport, Screened};
pub use scenarios::{ObservableInfo, ScenarioKind, Shape};
pub use simulate::{extract, predict, Batch, Engine, FnSimulator, Prediction, Simulator};
pub use synth::{synth, Noise};
