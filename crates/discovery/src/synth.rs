//! Data with a hidden effect: simulate a measurement plan with a "truth"
//! model, add measurement noise, and write a measurement set that carries
//! no trace of the truth (no model, no parameters, no effect names).

use serde::{Deserialize, Serialize};

use crate::effects::Registry;
use crate::error::{invalid, DiscoveryError};
use crate::measurement::{Conditions, Experiment, Measured, MeasurementSet};
use crate::model_spec::ModelSpec;
use crate::simulate::{predict, Simulator};
use scenarios::{ScenarioKind, Shape};

/// What to measure: experiments with their conditions and observables
/// (stations for profiles), no values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Plan {
    /// The experiments.
    pub experiments: Vec<PlannedExperiment>,
}

/// One planned experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PlannedExperiment {
    /// Name.
    pub name: String,
    /// Scenario.
    pub scenario: ScenarioKind,
    /// Conditions.
    #[serde(default)]
    pub conditions: Conditions,
    /// Observables: a name, and stations for a profile.
    pub observables: Vec<PlannedObservable>,
}

/// One planned observable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PlannedObservable {
    /// Name (see `docs/guides/measurements.md`).
    pub name: String,
    /// Stations, for a profile.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub x: Vec<f64>,
}

/// Measurement noise: one standard deviation, max(relative·|value|, the
/// unit's floor); angles get `angle_deg` alone.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct Noise {
    /// Relative noise. Default: 0.03.
    pub relative: f64,
    /// Angles (deg). Default: 1.0.
    pub angle_deg: f64,
    /// Floor for lengths (m). Default: 0.001.
    pub length_m: f64,
    /// Floor for stresses (Pa). Default: 200.
    pub stress_pa: f64,
    /// Floor for forces (N). Default: 0.2.
    pub force_n: f64,
    /// Replicate seeds the truth is averaged over (its own scatter then
    /// enters the stated uncertainty). Default: 4.
    pub truth_replicates: usize,
}

impl Default for Noise {
    fn default() -> Self {
        Self {
            relative: 0.03,
            angle_deg: 1.0,
            length_m: 0.001,
            stress_pa: 200.0,
            force_n: 0.2,
            truth_replicates: 4,
        }
    }
}

impl Noise {
    pub(crate) fn sd(&self, unit: &str, value: f64) -> f64 {
        let floor = match unit {
            "deg" => return self.angle_deg,
            "m" => self.length_m,
            "Pa" => self.stress_pa,
            "N" => self.force_n,
            _ => 0.0,
        };
        (self.relative * value.abs()).max(floor)
    }
}

impl Plan {
    /// Checks names against the scenarios; `file` names the source.
    pub fn validate(&self, file: &str) -> Result<(), DiscoveryError> {
        if self.experiments.is_empty() {
            return invalid(file, "experiments", "no experiment");
        }
        for e in &self.experiments {
            for o in &e.observables {
                let place = format!("experiment \"{}\" / observable \"{}\"", e.name, o.name);
                match e.scenario.find(&o.name) {
                    None => {
                        return invalid(
                            file,
                            place,
                            format!("a {} experiment has no such observable", e.scenario.name()),
                        )
                    }
                    Some(i) if matches!(i.shape, Shape::Profile(_)) && o.x.is_empty() => {
                        return invalid(file, format!("{place} / x"), "a profile needs stations")
                    }
                    Some(i) if i.shape == Shape::Scalar && !o.x.is_empty() => {
                        return invalid(file, format!("{place} / x"), "a scalar has no stations")
                    }
                    Some(_) => {}
                }
            }
        }
        Ok(())
    }

    /// The measurement set with placeholder values (for simulating it).
    pub(crate) fn skeleton(&self) -> MeasurementSet {
        MeasurementSet {
            description: String::new(),
            experiments: self
                .experiments
                .iter()
                .map(|e| Experiment {
                    name: e.name.clone(),
                    scenario: e.scenario,
                    conditions: e.conditions.clone(),
                    observables: e
                        .observables
                        .iter()
                        .map(|o| {
                            let info = e.scenario.find(&o.name).expect("validated");
                            let profile = match info.shape {
                                Shape::Profile(xu) => Some(xu),
                                Shape::Scalar => None,
                            };
                            Measured {
                                name: o.name.clone(),
                                unit: info.unit.into(),
                                value: profile.is_none().then_some(0.0),
                                uncertainty: profile.is_none().then_some(1.0),
                                replicates: Vec::new(),
                                x: o.x.clone(),
                                x_unit: profile.map(String::from),
                                values: vec![0.0; o.x.len()],
                                uncertainties: vec![1.0; o.x.len()],
                            }
                        })
                        .collect(),
                })
                .collect(),
        }
    }
}

/// Simulates `plan` with `truth` and writes noisy data. Simulation seeds
/// are derived from `seed` (so they differ from the seeds a fit uses).
pub fn synth(
    sim: &dyn Simulator,
    truth: &ModelSpec,
    plan: &Plan,
    seed: u64,
    noise: &Noise,
    registry: &Registry,
) -> Result<MeasurementSet, DiscoveryError> {
    plan.validate("(plan)")?;
    let mut set = plan.skeleton();
    let reps = noise.truth_replicates.max(1);
    let seeds: Vec<u64> = (0..reps as u64).map(|k| 1_000_003 * (seed + 1) + k).collect();
    let pred = predict(sim, &set, &[truth.resolve(registry)], &seeds, "synth")?.remove(0);
    let mut rng = seeded_rng::Rng::new(seed ^ 0x5eed_da7a);
    let labels: Vec<String> = set.observations().iter().map(|o| o.label()).collect();
    let mut k = 0;
    for e in &mut set.experiments {
        for m in &mut e.observables {
            let n = m.x.len().max(1);
            let mut drawn = Vec::with_capacity(n);
            for _ in 0..n {
                let (v, se) = (pred.mean[k], pred.se[k]);
                if !v.is_finite() {
                    return Err(DiscoveryError::Refused(format!(
                        "the truth model could not measure {}",
                        labels[k]
                    )));
                }
                let sd = noise.sd(&m.unit, v);
                drawn.push((v + sd * rng.normal(), (sd * sd + se * se).sqrt()));
                k += 1;
            }
            if m.x.is_empty() {
                m.value = Some(drawn[0].0);
                m.uncertainty = Some(drawn[0].1);
            } else {
                m.values = drawn.iter().map(|d| d.0).collect();
                m.uncertainties = drawn.iter().map(|d| d.1).collect();
            }
        }
    }
    set.description = format!(
        "Synthetic measurement set written by `cargo xtask synth` (seed {seed}, relative noise {}, angle noise {} deg). \
         Not measured in a laboratory.",
        noise.relative, noise.angle_deg
    );
    set.validate("(synth output)")?;
    Ok(set)
}
