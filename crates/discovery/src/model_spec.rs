//! A model as data: the effects it contains, its parameters, which are free
//! (with their ranges) and which are fixed. `docs/guides/measurements.md` shows
//! the format; [`ModelSpec::load`] validates a file against the effects of
//! a [`Registry`].

use std::collections::BTreeMap;
use std::path::Path;

use dem_contact::{Material, PairCoefficients};
use scenarios::SoilModel;
use serde::{Deserialize, Serialize};

use crate::effects::{EffectInfo, Registry, BASE_PARAMETERS, SETTINGS};
use crate::error::{invalid, DiscoveryError};

/// Values by parameter name (SI units).
pub type ParamSet = BTreeMap<String, f64>;

/// A free parameter and its range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FreeParameter {
    /// Parameter name.
    pub parameter: String,
    /// Lowest value a fit may use.
    pub low: f64,
    /// Highest value a fit may use.
    pub high: f64,
}

/// A DEM soil model: Hertz-Mindlin plus the listed effects.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    /// What the model is.
    #[serde(default)]
    pub description: String,
    /// Effects beyond Hertz-Mindlin (names from the registry).
    #[serde(default)]
    pub effects: Vec<String>,
    /// Parameter values (fixed ones, and starting values of free ones).
    /// Base parameters left out take their defaults; an effect's parameter
    /// must be given or free.
    #[serde(default)]
    pub parameters: ParamSet,
    /// Parameters a fit varies.
    #[serde(default)]
    pub free: Vec<FreeParameter>,
}

impl ModelSpec {
    /// Reads and validates a file.
    pub fn load(path: &Path, registry: &Registry) -> Result<Self, DiscoveryError> {
        let m: ModelSpec = calibration::read_json(path)?;
        m.validate(&path.display().to_string(), registry)?;
        Ok(m)
    }

    /// Checks effects, parameters and ranges; `file` names the source.
    pub fn validate(&self, file: &str, registry: &Registry) -> Result<(), DiscoveryError> {
        let effects = registry.effects();
        for (k, name) in self.effects.iter().enumerate() {
            if !effects.iter().any(|e| &e.name == name) {
                let known: Vec<String> = effects.iter().map(|e| e.name.clone()).collect();
                return invalid(
                    file,
                    format!("effects[{k}]"),
                    format!("unknown effect \"{name}\"; known: {}", known.join(", ")),
                );
            }
            if self.effects[..k].contains(name) {
                return invalid(file, format!("effects[{k}]"), format!("\"{name}\" listed twice"));
            }
            if let Some(other) =
                effects.iter().find(|e| &e.name == name).and_then(|e| e.conflict(&self.effects[..k]))
            {
                return invalid(
                    file,
                    format!("effects[{k}]"),
                    format!("\"{name}\" cannot be combined with \"{other}\" (one replaces the other)"),
                );
            }
        }
        for (name, v) in &self.parameters {
            let place = format!("parameters / {name}");
            if !v.is_finite() {
                return invalid(file, place, format!("{v} is not a finite number"));
            }
            let base = BASE_PARAMETERS.iter().chain(SETTINGS).any(|p| p.0 == name);
            if !base {
                match effects.iter().find(|e| &e.parameter == name) {
                    None => return invalid(file, place, "no effect has this parameter"),
                    Some(e) if !self.effects.contains(&e.name) => {
                        return invalid(
                            file,
                            place,
                            format!("belongs to effect \"{}\", which the model does not list", e.name),
                        )
                    }
                    Some(_) => {}
                }
            }
        }
        for (k, f) in self.free.iter().enumerate() {
            let place = format!("free[{k}] ({})", f.parameter);
            let known = self.parameter_names(registry);
            if !known.contains(&f.parameter) {
                return invalid(file, place, "not a parameter of this model's effects");
            }
            if self.free[..k].iter().any(|g| g.parameter == f.parameter) {
                return invalid(file, place, "listed twice");
            }
            if !(f.low.is_finite() && f.high.is_finite() && f.low < f.high) {
                return invalid(file, place, format!("range [{}, {}] must have low < high", f.low, f.high));
            }
            if let Some(v) = self.parameters.get(&f.parameter) {
                if !(f.low..=f.high).contains(v) {
                    return invalid(file, place, format!("start {v} lies outside [{}, {}]", f.low, f.high));
                }
            }
        }
        for e in self.effects.iter().filter_map(|n| effects.iter().find(|e| &e.name == n)) {
            if !self.parameters.contains_key(&e.parameter) && !self.is_free(&e.parameter) {
                return invalid(
                    file,
                    format!("parameters / {}", e.parameter),
                    format!("effect \"{}\" needs a value or a free range", e.name),
                );
            }
        }
        Ok(())
    }

    /// Every parameter name this model has (base, settings, its effects').
    pub fn parameter_names(&self, registry: &Registry) -> Vec<String> {
        let mut v: Vec<String> = BASE_PARAMETERS.iter().chain(SETTINGS).map(|p| p.0.to_string()).collect();
        v.extend(self.effects.iter().filter_map(|n| registry.effect(n)).map(|e| e.parameter));
        v
    }

    /// Whether `parameter` is free.
    pub fn is_free(&self, parameter: &str) -> bool {
        self.free.iter().any(|f| f.parameter == parameter)
    }

    /// Every parameter of every known effect with its value: the model's
    /// own (free ones at their start: given, else mid-range), base defaults,
    /// and 0 ("off") for the effects the model lacks.
    pub fn resolve(&self, registry: &Registry) -> ParamSet {
        let mut p: ParamSet =
            BASE_PARAMETERS.iter().chain(SETTINGS).map(|(n, v, _)| (n.to_string(), *v)).collect();
        for e in registry.effects() {
            p.insert(e.parameter, 0.0);
        }
        for f in &self.free {
            p.insert(f.parameter.clone(), 0.5 * (f.low + f.high));
        }
        for (k, v) in &self.parameters {
            p.insert(k.clone(), *v);
        }
        p
    }

    /// This model with `effect` added, its parameter free over the
    /// effect's range starting at `start`.
    pub fn with_effect(&self, effect: &EffectInfo, start: f64) -> Result<ModelSpec, DiscoveryError> {
        if self.effects.contains(&effect.name) {
            return Err(DiscoveryError::Refused(format!(
                "effect \"{}\" is already in the model",
                effect.name
            )));
        }
        if let Some(other) = effect.conflict(&self.effects) {
            return Err(DiscoveryError::Refused(format!(
                "effect \"{}\" cannot be combined with \"{other}\", which the model has (one replaces the other)",
                effect.name
            )));
        }
        let mut m = self.clone();
        m.effects.push(effect.name.clone());
        m.parameters.insert(effect.parameter.clone(), start.clamp(effect.range.0, effect.range.1));
        m.free.push(FreeParameter {
            parameter: effect.parameter.clone(),
            low: effect.range.0,
            high: effect.range.1,
        });
        Ok(m)
    }
}

impl ModelSpec {
    /// This model without `effect`: its name, its parameter's value and
    /// its free range removed (the effect is then off, at 0).
    pub fn without_effect(&self, effect: &EffectInfo) -> Result<ModelSpec, DiscoveryError> {
        if !self.effects.contains(&effect.name) {
            return Err(DiscoveryError::Refused(format!("effect \"{}\" is not in the model", effect.name)));
        }
        let mut m = self.clone();
        m.effects.retain(|e| e != &effect.name);
        m.parameters.remove(&effect.parameter);
        m.free.retain(|f| f.parameter != effect.parameter);
        Ok(m)
    }

    /// The effects as a sorted set: the identity of a model form.
    pub fn effect_set(&self) -> std::collections::BTreeSet<String> {
        self.effects.iter().cloned().collect()
    }
}

/// The engine's soil model for a full parameter set (see
/// [`ModelSpec::resolve`]). Walls are the paper's PMMA; the wall friction
/// is the soil friction plus `wall_friction_offset` (kept ≥ 0); wall
/// rolling friction and restitution follow the soil's.
pub fn soil_model(p: &ParamSet) -> SoilModel {
    let g = |k: &str| p.get(k).copied().unwrap_or(0.0);
    let mut m = SoilModel {
        soil: Material {
            shear_modulus: g("shear_modulus"),
            poisson_ratio: g("poisson_ratio"),
            density: g("density"),
        },
        soil_soil: PairCoefficients {
            restitution: g("restitution"),
            static_friction: g("static_friction"),
            rolling_friction: g("rolling_friction"),
            surface_energy: g("surface_energy"),
        },
        radius_spread: g("radius_spread"),
        ..SoilModel::default()
    };
    m.soil_wall = PairCoefficients {
        restitution: g("restitution"),
        static_friction: (g("static_friction") + g("wall_friction_offset")).max(0.0),
        rolling_friction: g("rolling_friction"),
        surface_energy: 0.0,
    };
    m.laws.plastic.ratio = g("plasticity_ratio");
    m.laws.capillary.volume_ratio = g("bridge_volume_ratio");
    m.laws.capillary.surface_tension = g("bridge_surface_tension");
    m.laws.capillary.contact_angle = g("bridge_contact_angle");
    let spacing = g("grain_spacing");
    if spacing > 0.0 {
        m.grain = scenarios::GrainShape::Dimer { spacing };
    }
    let eepa = g("eepa_surface_energy");
    if eepa > 0.0 {
        m.laws.eepa.surface_energy = eepa;
        m.laws.eepa.plasticity_ratio = g("eepa_plasticity_ratio");
    }
    m
}
