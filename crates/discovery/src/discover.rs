//! Add the missing effect and watch the error fall: fit, diagnose, add
//! the best significant candidate (free, starting at its estimate), refit,
//! and repeat until no candidate is significant. A starting model without
//! free parameters is evaluated as it is in the first round. When the
//! diagnosis finds that the fit stopped short of its minimum (a confirming
//! refit lowered χ² with its effect at about zero: [`Diagnosis::restart`]),
//! the round is refitted from that better point before anything is added,
//! at most [`DiscoverOptions::restarts`] times in a row.

use serde::{Deserialize, Serialize};

use crate::diagnose::{diagnose, DiagnoseOptions, Diagnosis};
use crate::effects::Registry;
use crate::error::DiscoveryError;
use crate::fit::{evaluate, fit, FitOptions, FitReport};
use crate::measurement::MeasurementSet;
use crate::model_spec::ModelSpec;
use crate::simulate::Simulator;

/// Options of [`discover`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DiscoverOptions {
    /// Fit options (seeds, iterations).
    pub fit: FitOptions,
    /// Test options (level, candidates).
    pub diagnose: DiagnoseOptions,
    /// Most effects to add. Default (0): as many as there are candidates.
    pub max_added: usize,
    /// Most refits from a diagnosis's better start in a row, before an
    /// effect is added or the loop stops. Default: 1.
    pub restarts: usize,
}

impl Default for DiscoverOptions {
    fn default() -> Self {
        Self { fit: FitOptions::default(), diagnose: DiagnoseOptions::default(), max_added: 0, restarts: 1 }
    }
}

/// One round: the model, its fit and its diagnosis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DiscoverStep {
    /// The model's effects this round.
    pub effects: Vec<String>,
    /// The fit.
    pub fit: FitReport,
    /// The tests at the fitted point.
    pub diagnosis: Diagnosis,
    /// The effect added after this round, if any.
    pub added: Option<String>,
    /// Whether the next round refits the same effects from the diagnosis's
    /// better start instead.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub restarted: bool,
}

/// The whole loop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DiscoverReport {
    /// What simulated.
    pub simulator: String,
    /// Rounds in order.
    pub steps: Vec<DiscoverStep>,
    /// The final model, fitted.
    pub model: ModelSpec,
    /// Why it stopped.
    pub stopped: String,
}

impl DiscoverReport {
    /// χ²/dof per round.
    pub fn misfit_history(&self) -> Vec<f64> {
        self.steps.iter().map(|s| s.fit.comparison.chi2_per_dof).collect()
    }
}

/// Runs the loop from `model`.
pub fn discover(
    sim: &dyn Simulator,
    set: &MeasurementSet,
    model: &ModelSpec,
    registry: &Registry,
    opts: &DiscoverOptions,
) -> Result<DiscoverReport, DiscoveryError> {
    let max_added = if opts.max_added == 0 { registry.effects().len() } else { opts.max_added };
    let mut current = model.clone();
    let mut steps = Vec::new();
    let mut restarts = 0;
    let stopped = loop {
        let f = if current.free.is_empty() {
            evaluate(sim, set, &current, registry, &opts.fit.seeds)?
        } else {
            fit(sim, set, &current, registry, &opts.fit)?
        };
        let d = diagnose(sim, set, &f, registry, &opts.diagnose)?;
        let next = d.detected.clone();
        let added_count = steps.iter().filter(|s: &&DiscoverStep| s.added.is_some()).count();
        current = f.model.clone();
        let mut step = DiscoverStep {
            effects: current.effects.clone(),
            fit: f,
            diagnosis: d,
            added: None,
            restarted: false,
        };
        if let Some(better) = step.diagnosis.restart.clone().filter(|_| restarts < opts.restarts) {
            for (name, value) in better {
                current.parameters.insert(name, value);
            }
            restarts += 1;
            step.restarted = true;
            steps.push(step);
            continue;
        }
        restarts = 0;
        match next {
            Some(name) if added_count < max_added => {
                let t =
                    step.diagnosis.ranked.iter().find(|t| t.effect.name == name).expect("detected is ranked");
                let start = if t.estimate != 0.0 { t.estimate } else { t.effect.probe };
                current = current.with_effect(&t.effect, start)?;
                step.added = Some(name);
                steps.push(step);
            }
            Some(_) => {
                steps.push(step);
                break format!("stopped after adding {max_added} effect(s), the limit set");
            }
            None => {
                let unneeded = step.diagnosis.ranked.iter().any(|t| t.significant);
                steps.push(step);
                break if unneeded {
                    "no candidate effect is confirmed (the significant ones' refits did not need them)".into()
                } else {
                    "no candidate effect is significant any more".into()
                };
            }
        }
    };
    Ok(DiscoverReport { simulator: sim.name(), model: current, steps, stopped })
}
