//! The physical effects a model may contain and `diagnose` may propose:
//! each is a contact effect with one parameter whose "off" value is zero.
//!
//! Built in: rolling resistance, JKR cohesion, particle-wall friction
//! distinct from particle-particle friction, size polydispersity, a
//! capillary liquid bridge, plastic unloading and EEPA adhesion (all in
//! `dem-contact` / `scenarios::SoilModel`). An effect that replaces others
//! says so (`EffectInfo::excludes`: EEPA replaces JKR and plastic
//! unloading); the search never combines them. A user adds an effect written in their own
//! crate by implementing [`UserEffect`] and registering it in a
//! [`Registry`] (`docs/guides/user-effect.md`).

use std::collections::BTreeMap;
use std::sync::Arc;

use dem_contact::ContactLaw;
use serde::{Deserialize, Serialize};

/// The base model's parameters (Hertz-Mindlin, always present), with their
/// defaults.
pub const BASE_PARAMETERS: &[(&str, f64, &str)] = &[
    ("shear_modulus", 5.0e7, "Pa"),
    ("poisson_ratio", 0.2, ""),
    ("density", 1661.0, "kg/m^3"),
    ("restitution", 0.3, ""),
    ("static_friction", 0.5, ""),
];

/// Fixed settings of the built-in effects (not candidates' parameters).
pub const SETTINGS: &[(&str, f64, &str)] = &[
    ("bridge_surface_tension", 0.072, "N/m"),
    ("bridge_contact_angle", 0.0, "rad"),
    // EEPA's plasticity ratio, switched on with its surface energy: EEPA's
    // adhesion needs a plastic contact (at λ_p = 0 its unloading branch
    // never pulls), so the candidate steps at its off value from an
    // elastic contact to a plastic one with a pull-off growing from zero.
    ("eepa_plasticity_ratio", 0.5, ""),
];

/// One effect: its name, its parameter and how `diagnose` probes it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct EffectInfo {
    /// Name used in model files ("capillary_bridge").
    pub name: String,
    /// Its parameter ("bridge_volume_ratio"); off at 0.
    pub parameter: String,
    /// Unit of the parameter.
    pub unit: String,
    /// Step of the finite-difference sensitivity from the off value: a
    /// physically meaningful size of the effect.
    pub probe: f64,
    /// Range a fit may use once the effect is added.
    pub range: (f64, f64),
    /// Whether the parameter may be negative (two-sided test).
    pub two_sided: bool,
    /// What the effect is, for people.
    pub about: String,
    /// Effects it cannot be combined with (it replaces them). Default:
    /// none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub excludes: Vec<String>,
}

impl EffectInfo {
    /// The effect of `effects` this one cannot be combined with, if any.
    pub fn conflict<'a>(&self, effects: &'a [String]) -> Option<&'a String> {
        effects.iter().find(|e| self.excludes.contains(e))
    }
}

fn info(
    name: &str,
    parameter: &str,
    unit: &str,
    probe: f64,
    range: (f64, f64),
    two_sided: bool,
    about: &str,
) -> EffectInfo {
    EffectInfo {
        name: name.into(),
        parameter: parameter.into(),
        unit: unit.into(),
        probe,
        range,
        two_sided,
        about: about.into(),
        excludes: Vec::new(),
    }
}

/// The built-in candidates.
pub fn builtin_effects() -> Vec<EffectInfo> {
    vec![
        info(
            "rolling_resistance",
            "rolling_friction",
            "",
            0.1,
            (0.0, 0.6),
            false,
            "constant-torque rolling resistance (EDEM type A)",
        ),
        info(
            "jkr",
            "surface_energy",
            "J/m^2",
            1.0,
            (0.0, 10.0),
            false,
            "JKR adhesion of the soil-soil contacts",
        ),
        info(
            "wall_friction",
            "wall_friction_offset",
            "",
            0.15,
            // Down to −0.9: with the base models' friction up to 1.0 the wall
            // may go to zero (the model clamps μ + Δμ_w at 0). At −0.45 a
            // smooth wall's refit (μ 0.56, truth 0.5 over μ_w 0.1) sat on
            // the bound with χ² falling beyond it (`docs/guides/discover.md`).
            (-0.9, 0.6),
            true,
            "particle-wall friction differing from particle-particle friction by this offset",
        ),
        info(
            "polydispersity",
            "radius_spread",
            "",
            0.2,
            // Not to 0.5, where scenarios::SoilModel stops: the `test`
            // slice, 25 mm across its periodic width, must be three
            // interaction ranges wide, and radii up to 1.5r make the range
            // 8.4 mm (a fit's design has reached it).
            (0.0, 0.4),
            false,
            "particle radii uniform in r(1 ± spread)",
        ),
        info(
            "capillary_bridge",
            "bridge_volume_ratio",
            "",
            0.02,
            (0.0, 0.2),
            false,
            "pendular liquid bridges (Willett 2000 force, Lian 1993 rupture) of volume ratio V/r³",
        ),
        info(
            "plasticity",
            "plasticity_ratio",
            "",
            0.3,
            (0.0, 0.8),
            false,
            "plastic unloading of the Hertz contact (plasticity ratio, e = √(1 − λp))",
        ),
        info(
            "elongated_grains",
            "grain_spacing",
            "",
            0.3,
            (0.0, 0.9),
            false,
            "elongated grains: dimers of two overlapping spheres (a clump of the sphere's volume), centre distance \
             over sphere diameter; aspect ratio 1 + spacing",
        ),
        EffectInfo {
            excludes: vec!["jkr".into(), "plasticity".into()],
            ..info(
                "eepa",
                "eepa_surface_energy",
                "J/m^2",
                1.0,
                (0.0, 10.0),
                false,
                "EEPA adhesion (Thakur et al. 2014): the pull-off grows with the largest overlap (stress-history \
                 dependent cohesion); replaces JKR and plastic unloading (its own plasticity ratio: the setting \
                 eepa_plasticity_ratio)",
            )
        },
    ]
}

/// A contact effect written outside this workspace, usable as a candidate.
pub trait UserEffect: Send + Sync {
    /// Its description (name, parameter, probe, range).
    fn info(&self) -> EffectInfo;
    /// The law at parameter `value` (the engine stacks it after the soil
    /// model's own laws; `value` = 0 must be "off").
    fn law(&self, value: f64) -> Box<dyn ContactLaw>;
}

/// The effects known to a session: the built-ins plus registered user
/// effects.
#[derive(Clone, Default)]
pub struct Registry {
    user: BTreeMap<String, Arc<dyn UserEffect>>,
}

impl std::fmt::Debug for Registry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Registry").field("user", &self.user.keys().collect::<Vec<_>>()).finish()
    }
}

impl Registry {
    /// The built-ins only.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a user effect (replacing one of the same name).
    pub fn register(&mut self, effect: Arc<dyn UserEffect>) -> &mut Self {
        self.user.insert(effect.info().name, effect);
        self
    }

    /// Every effect, built-ins first. Exclusion is mutual: an effect that
    /// another excludes excludes it too, whichever of the two declared it.
    pub fn effects(&self) -> Vec<EffectInfo> {
        let mut v = builtin_effects();
        v.extend(self.user.values().map(|u| u.info()));
        let declared: Vec<(String, Vec<String>)> =
            v.iter().map(|e| (e.name.clone(), e.excludes.clone())).collect();
        for e in &mut v {
            for (other, excludes) in &declared {
                if excludes.contains(&e.name) && !e.excludes.contains(other) {
                    e.excludes.push(other.clone());
                }
            }
        }
        v
    }

    /// The effect of this name.
    pub fn effect(&self, name: &str) -> Option<EffectInfo> {
        self.effects().into_iter().find(|e| e.name == name)
    }

    /// The user effect of this name.
    pub fn user(&self, name: &str) -> Option<&Arc<dyn UserEffect>> {
        self.user.get(name)
    }

    /// The user effects.
    pub fn user_effects(&self) -> impl Iterator<Item = &Arc<dyn UserEffect>> {
        self.user.values()
    }
}
