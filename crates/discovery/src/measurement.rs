//! A measurement set as data: experiments (a scenario with its conditions)
//! and their observables, each with a unit, a value and an uncertainty,
//! and replicates where there are any. The format is documented in
//! `docs/guides/measurements.md`; [`MeasurementSet::load`] validates a file and
//! names the file, the experiment, the observable and the field of every
//! problem.

use std::collections::BTreeSet;
use std::path::Path;

use scenarios::AngleDefinition;
use serde::{Deserialize, Serialize};

use crate::error::{invalid, DiscoveryError};
use scenarios::{ScenarioKind, Shape};

/// A set of experiments on one soil.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MeasurementSet {
    /// What these measurements are and where they come from (a paper, a
    /// laboratory, `synth`).
    pub description: String,
    /// The experiments.
    pub experiments: Vec<Experiment>,
}

/// One experiment: a scenario run under stated conditions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Experiment {
    /// A unique name ("repose", "shear-duchang").
    pub name: String,
    /// The virtual test that reproduces it.
    pub scenario: ScenarioKind,
    /// Conditions of the test.
    #[serde(default)]
    pub conditions: Conditions,
    /// What was measured (may be empty: a set-up recorded with the data,
    /// nothing to compare).
    #[serde(default)]
    pub observables: Vec<Measured>,
}

/// The conditions of an experiment. Those marked "applied" set the
/// simulated scenario's config; the others are recorded with the data.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Conditions {
    /// Shear and wall friction: the normal stresses of the tests;
    /// compression: the loading stages, increasing, the sample seated at a
    /// quarter of the lowest (kPa; applied).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal_stresses_kpa: Option<Vec<f64>>,
    /// Furrow: opener speed (m/s; applied).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub opener_speed: Option<f64>,
    /// Furrow: working depth of the opener (mm; applied).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub furrow_depth_mm: Option<f64>,
    /// Collapse: width of the box across the slope (mm). Applied to a
    /// preset that is a walled slice standing for a wider box (`quick`:
    /// its `represented_width`; a box no wider than the slice is simulated
    /// as itself, between real walls); recorded with a periodic preset
    /// (`test`); used by the closed-form surrogate's wall term.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub box_width_mm: Option<f64>,
    /// Collapse: simulate a box `box_width_mm` wide with real side walls
    /// (the model's soil-wall contact) instead of the fidelity preset's
    /// slice (applied; needs `box_width_mm`). The particle count is the
    /// preset's scaled by the width, so the fill height stays the same.
    /// Default false: the preset (at `quick` a 50 mm walled slice standing
    /// for the box, at `test` a periodic slice).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub side_walls: bool,
    /// Collapse: how the laboratory read the angle of repose, by name
    /// (`line_fit`, `face`, `top_to_toe`; `docs/reference/scenarios/collapse.md`); the
    /// simulated `angle_of_repose` is read the same way (applied). Default:
    /// `line_fit`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle_definition: Option<String>,
    /// Soil moisture content (% by mass; recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub moisture_percent: Option<f64>,
    /// Anything else worth keeping with the data.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub notes: String,
}

/// One measured observable: a scalar (`value`, `uncertainty`, optional
/// `replicates`) or a profile (`x`, `x_unit`, `values`, `uncertainties`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Measured {
    /// Observable name, one the scenario produces (`docs/guides/measurements.md`).
    pub name: String,
    /// Unit of the value(s); must be the scenario's.
    pub unit: String,
    /// Scalar: the value (the replicates' mean when omitted).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    /// Scalar: standard uncertainty of `value` (> 0; the replicates'
    /// standard error when omitted).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uncertainty: Option<f64>,
    /// Scalar: individual replicate values.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub replicates: Vec<f64>,
    /// Profile: stations.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub x: Vec<f64>,
    /// Profile: unit of the stations.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub x_unit: Option<String>,
    /// Profile: values at the stations.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub values: Vec<f64>,
    /// Profile: standard uncertainties at the stations (> 0).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub uncertainties: Vec<f64>,
}

/// One number to compare: a scalar, or one station of a profile.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Observation {
    /// Experiment name.
    pub experiment: String,
    /// Observable name.
    pub observable: String,
    /// Station of a profile (`None` for a scalar).
    pub station: Option<f64>,
    /// Unit.
    pub unit: String,
    /// Measured value.
    pub value: f64,
    /// Its standard uncertainty.
    pub uncertainty: f64,
}

impl Observation {
    /// "experiment / observable [@ station]".
    pub fn label(&self) -> String {
        match self.station {
            Some(x) => format!("{} / {} @ {x:.4}", self.experiment, self.observable),
            None => format!("{} / {}", self.experiment, self.observable),
        }
    }
}

fn mean_and_se(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
}

impl MeasurementSet {
    /// Reads and validates a file.
    pub fn load(path: &Path) -> Result<Self, DiscoveryError> {
        let set: MeasurementSet = calibration::read_json(path)?;
        set.validate(&path.display().to_string())?;
        Ok(set)
    }

    /// Checks every experiment and observable; `file` names the source in
    /// errors.
    pub fn validate(&self, file: &str) -> Result<(), DiscoveryError> {
        if self.experiments.iter().all(|e| e.observables.is_empty()) {
            return invalid(file, "experiments", "no experiment has an observable: nothing to compare");
        }
        let mut names = BTreeSet::new();
        for e in &self.experiments {
            let at = format!("experiment \"{}\"", e.name);
            if e.name.trim().is_empty() {
                return invalid(file, "experiments", "an experiment has an empty name");
            }
            if !names.insert(e.name.as_str()) {
                return invalid(file, at, "name used twice");
            }
            e.conditions.validate(file, &at, e.scenario)?;
            let mut seen = BTreeSet::new();
            for m in &e.observables {
                let place = format!("{at} / observable \"{}\"", m.name);
                if !seen.insert(m.name.as_str()) {
                    return invalid(file, place, "observable listed twice");
                }
                m.validate(file, &place, e.scenario)?;
            }
        }
        Ok(())
    }

    /// The numbers to compare, in file order.
    pub fn observations(&self) -> Vec<Observation> {
        let mut out = Vec::new();
        for e in &self.experiments {
            for m in &e.observables {
                let obs = |station, value, uncertainty| Observation {
                    experiment: e.name.clone(),
                    observable: m.name.clone(),
                    station,
                    unit: m.unit.clone(),
                    value,
                    uncertainty,
                };
                if m.x.is_empty() {
                    let (v, u) = m.scalar();
                    out.push(obs(None, v, u));
                } else {
                    for k in 0..m.x.len() {
                        out.push(obs(Some(m.x[k]), m.values[k], m.uncertainties[k]));
                    }
                }
            }
        }
        out
    }

    /// The experiment of this name.
    pub fn experiment(&self, name: &str) -> Option<&Experiment> {
        self.experiments.iter().find(|e| e.name == name)
    }
}

impl Measured {
    /// A scalar's value and uncertainty (from the replicates where the file
    /// leaves them out; [`MeasurementSet::validate`] guarantees one exists).
    pub fn scalar(&self) -> (f64, f64) {
        let from_reps = (self.replicates.len() >= 2).then(|| mean_and_se(&self.replicates));
        let v = self.value.or(from_reps.map(|r| r.0)).unwrap_or(f64::NAN);
        let u = self.uncertainty.or(from_reps.map(|r| r.1)).unwrap_or(f64::NAN);
        (v, u)
    }

    fn validate(&self, file: &str, place: &str, kind: ScenarioKind) -> Result<(), DiscoveryError> {
        let Some(info) = kind.find(&self.name) else {
            let known: Vec<&str> = kind.observables().iter().map(|o| o.name).collect();
            return invalid(
                file,
                place,
                format!("a {} experiment has no such observable; known: {}", kind.name(), known.join(", ")),
            );
        };
        if self.unit != info.unit {
            return invalid(
                file,
                format!("{place} / unit"),
                format!("\"{}\" does not match the scenario's unit \"{}\"", self.unit, info.unit),
            );
        }
        let finite = |field: &str, v: f64| -> Result<(), DiscoveryError> {
            if v.is_finite() {
                Ok(())
            } else {
                invalid(file, format!("{place} / {field}"), format!("{v} is not a finite number"))
            }
        };
        let positive = |field: &str, v: f64| -> Result<(), DiscoveryError> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                invalid(file, format!("{place} / {field}"), format!("{v}: an uncertainty must be > 0"))
            }
        };
        match info.shape {
            Shape::Scalar => {
                if !self.x.is_empty() || !self.values.is_empty() || !self.uncertainties.is_empty() {
                    return invalid(file, place, "a scalar takes value/uncertainty/replicates, not x/values");
                }
                for r in &self.replicates {
                    finite("replicates", *r)?;
                }
                if self.value.is_none() && self.replicates.len() < 2 {
                    return invalid(
                        file,
                        format!("{place} / value"),
                        "missing (and fewer than 2 replicates)",
                    );
                }
                if self.uncertainty.is_none() && self.replicates.len() < 2 {
                    return invalid(
                        file,
                        format!("{place} / uncertainty"),
                        "missing (and fewer than 2 replicates to estimate it)",
                    );
                }
                let (v, u) = self.scalar();
                finite("value", v)?;
                positive("uncertainty", u)?;
            }
            Shape::Profile(x_unit) => {
                if self.value.is_some() || self.uncertainty.is_some() || !self.replicates.is_empty() {
                    return invalid(
                        file,
                        place,
                        "a profile takes x/values/uncertainties, not value/uncertainty",
                    );
                }
                if self.x.is_empty() {
                    return invalid(file, format!("{place} / x"), "a profile needs at least one station");
                }
                match &self.x_unit {
                    Some(u) if u == x_unit => {}
                    Some(u) => {
                        return invalid(
                            file,
                            format!("{place} / x_unit"),
                            format!("\"{u}\" does not match the scenario's \"{x_unit}\""),
                        )
                    }
                    None => {
                        return invalid(file, format!("{place} / x_unit"), format!("missing (\"{x_unit}\")"))
                    }
                }
                for (field, len) in
                    [("values", self.values.len()), ("uncertainties", self.uncertainties.len())]
                {
                    if len != self.x.len() {
                        return invalid(
                            file,
                            format!("{place} / {field}"),
                            format!("{len} entries for {} stations", self.x.len()),
                        );
                    }
                }
                for k in 0..self.x.len() {
                    finite("x", self.x[k])?;
                    finite("values", self.values[k])?;
                    positive("uncertainties", self.uncertainties[k])?;
                }
                if self.x.windows(2).any(|w| w[1] <= w[0]) {
                    return invalid(file, format!("{place} / x"), "stations must increase");
                }
            }
        }
        Ok(())
    }
}

impl Conditions {
    /// The angle definition the laboratory used (validated by
    /// [`MeasurementSet::load`]; the default, `line_fit`, when none is
    /// named or the name is unknown).
    pub fn angle_definition(&self) -> AngleDefinition {
        self.angle_definition.as_deref().and_then(AngleDefinition::from_name).unwrap_or_default()
    }

    fn validate(&self, file: &str, at: &str, kind: ScenarioKind) -> Result<(), DiscoveryError> {
        let only = |field: &str, set: bool, k: ScenarioKind| -> Result<(), DiscoveryError> {
            if set && kind != k {
                invalid(
                    file,
                    format!("{at} / conditions / {field}"),
                    format!("applies to {} experiments only", k.name()),
                )
            } else {
                Ok(())
            }
        };
        if !matches!(kind, ScenarioKind::Compression | ScenarioKind::WallFriction) {
            only("normal_stresses_kpa", self.normal_stresses_kpa.is_some(), ScenarioKind::Shear)?;
        }
        only("opener_speed", self.opener_speed.is_some(), ScenarioKind::Furrow)?;
        only("furrow_depth_mm", self.furrow_depth_mm.is_some(), ScenarioKind::Furrow)?;
        only("box_width_mm", self.box_width_mm.is_some(), ScenarioKind::Collapse)?;
        only("side_walls", self.side_walls, ScenarioKind::Collapse)?;
        only("angle_definition", self.angle_definition.is_some(), ScenarioKind::Collapse)?;
        if let Some(name) = &self.angle_definition {
            if AngleDefinition::from_name(name).is_none() {
                return invalid(
                    file,
                    format!("{at} / conditions / angle_definition"),
                    format!("\"{name}\" is not an angle definition (one of {})", AngleDefinition::names()),
                );
            }
        }
        if self.side_walls && self.box_width_mm.is_none() {
            return invalid(
                file,
                format!("{at} / conditions / side_walls"),
                "needs box_width_mm (the width of the walled box)",
            );
        }
        if let Some(s) = &self.normal_stresses_kpa {
            if s.is_empty() || s.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
                return invalid(
                    file,
                    format!("{at} / conditions / normal_stresses_kpa"),
                    "needs positive stresses",
                );
            }
            if kind == ScenarioKind::Compression && s.windows(2).any(|w| w[1] <= w[0]) {
                return invalid(
                    file,
                    format!("{at} / conditions / normal_stresses_kpa"),
                    "loading stages must increase",
                );
            }
        }
        for (field, v) in [
            ("opener_speed", self.opener_speed),
            ("furrow_depth_mm", self.furrow_depth_mm),
            ("box_width_mm", self.box_width_mm),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0) {
                    return invalid(file, format!("{at} / conditions / {field}"), format!("{v} must be > 0"));
                }
            }
        }
        if let Some(m) = self.moisture_percent {
            if !(0.0..=100.0).contains(&m) {
                return invalid(
                    file,
                    format!("{at} / conditions / moisture_percent"),
                    format!("{m} is not in [0, 100]"),
                );
            }
        }
        Ok(())
    }
}
