//! One run as the report keeps it, and the helpers that turn factor
//! settings into run specs.

use std::collections::BTreeMap;

use scenarios::{Observables, SoilModel};
use serde::{Deserialize, Serialize};

use crate::config::FactorSpec;
use crate::error::CalibError;
use crate::run_spec::{RunSpec, Scenario};
use crate::runner::Runner;

/// A finished run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct RunRecord {
    /// Label ("screening r1 #3").
    pub label: String,
    /// Coded levels in the design that asked for it (empty when none).
    pub coded: Vec<f64>,
    /// Actual values of the varied parameters, by factor name (SI).
    pub settings: BTreeMap<String, f64>,
    /// Seed.
    pub seed: u64,
    /// Cache key.
    pub key: String,
    /// The angle of repose (degrees; 90 when it stands).
    pub angle_deg: f64,
    /// Whether the block stood (a censored response).
    pub stands: bool,
    /// Every scalar observable of the run.
    pub scalars: BTreeMap<String, f64>,
}

impl RunRecord {
    /// Builds the record of a finished run.
    pub fn new(spec: &RunSpec, coded: Vec<f64>, settings: BTreeMap<String, f64>, obs: &Observables) -> Self {
        let angle = obs.get("angle_of_repose").unwrap_or(f64::NAN);
        let stands = obs.get("stands").unwrap_or(0.0) > 0.5;
        Self {
            label: spec.label.clone(),
            coded,
            settings,
            seed: spec.seed,
            key: spec.key(),
            angle_deg: if stands { 90.0 } else { angle },
            stands,
            scalars: obs.scalars.iter().map(|(k, v)| (k.clone(), v.value)).collect(),
        }
    }
}

#[cfg(test)]
impl RunRecord {
    /// A record of a run that gave `angle` (or stood), for unit tests.
    pub(crate) fn of_angle(angle: f64, stands: bool) -> Self {
        Self {
            label: "r".into(),
            coded: vec![],
            settings: BTreeMap::new(),
            seed: 1,
            key: String::new(),
            angle_deg: if stands { 90.0 } else { angle },
            stands,
            scalars: BTreeMap::new(),
        }
    }
}

/// The model with `values[i]` applied to `factors[i]` (values clamped into
/// each parameter's physical domain).
pub fn model_at(base: &SoilModel, factors: &[FactorSpec], values: &[f64]) -> SoilModel {
    let mut m = base.clone();
    for (f, v) in factors.iter().zip(values) {
        let (lo, hi) = f.parameter.domain();
        f.parameter.apply(&mut m, v.clamp(lo, hi));
    }
    m
}

/// The settings map of real factors.
pub fn settings_of(factors: &[FactorSpec], values: &[f64]) -> BTreeMap<String, f64> {
    factors
        .iter()
        .zip(values)
        .filter(|(f, _)| !f.is_dummy())
        .map(|(f, v)| {
            let (lo, hi) = f.parameter.domain();
            (f.name.clone(), v.clamp(lo, hi))
        })
        .collect()
}

/// A run spec.
pub fn run_spec(label: String, scenario: &Scenario, fidelity: &str, model: SoilModel, seed: u64) -> RunSpec {
    RunSpec {
        label,
        scenario: scenario.clone(),
        fidelity: fidelity.into(),
        model,
        seed,
        user_effects: Vec::new(),
    }
}

/// Where a design's runs come from: one spec per coded run, the model
/// `base` with the factors at their actual values, seeds `seed0 + i`.
pub struct DesignRuns<'a> {
    /// Label prefix ("screening r1"); runs are "prefix #i".
    pub label: String,
    /// The coded runs.
    pub coded: &'a [Vec<f64>],
    /// The factors of the columns.
    pub factors: &'a [FactorSpec],
    /// The model the factors are applied to.
    pub base: &'a SoilModel,
    /// Seed of the first run.
    pub seed0: u64,
}

impl DesignRuns<'_> {
    /// Runs the design through `runner` as `stage`; records in design order.
    pub fn run(
        &self,
        scenario: &Scenario,
        fidelity: &str,
        runner: &Runner,
        stage: &str,
    ) -> Result<Vec<RunRecord>, CalibError> {
        let values =
            |c: &[f64]| -> Vec<f64> { self.factors.iter().zip(c).map(|(f, c)| f.actual(*c)).collect() };
        let specs: Vec<RunSpec> = self
            .coded
            .iter()
            .enumerate()
            .map(|(i, c)| {
                run_spec(
                    format!("{} #{}", self.label, i + 1),
                    scenario,
                    fidelity,
                    model_at(self.base, self.factors, &values(c)),
                    self.seed0 + i as u64,
                )
            })
            .collect();
        let obs = runner.run(stage, &specs)?;
        Ok(specs
            .iter()
            .zip(&obs)
            .zip(self.coded)
            .map(|((sp, o), c)| RunRecord::new(sp, c.clone(), settings_of(self.factors, &values(c)), o))
            .collect())
    }
}
