//! One simulation as data: scenario, config, model, seed. Its content hash
//! is the cache key; serialized, it is a job file.

use dem_contact::ContactLaw;
use scenarios::{
    run_collapse_with, run_compression_with, run_furrow_with, run_shear_with, run_wall_friction_with,
    CollapseConfig, CompressionConfig, FurrowConfig, Observables, Provenance, ScenarioKind, ShearConfig,
    SoilModel, WallFrictionConfig,
};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::error::CalibError;
use crate::parameter::Parameter;

/// Bumped whenever a change to the engine or scenarios changes results, so
/// that old cache entries are not reused (a run's cache key hashes it).
/// What each version changed is in `CHANGELOG.md`.
pub const RESULTS_VERSION: &str = concat!("engine-", env!("CARGO_PKG_VERSION"), "-r16");

/// The scenario of a run, with its full config.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "scenario", content = "config", rename_all = "snake_case")]
pub enum Scenario {
    /// The lateral-wall collapse.
    Collapse(CollapseConfig),
    /// The soil-bin furrow.
    Furrow(FurrowConfig),
    /// The direct shear test.
    Shear(ShearConfig),
    /// The confined compression test.
    Compression(CompressionConfig),
    /// The wall friction test (the soil sliding on the wall material).
    WallFriction(WallFrictionConfig),
    /// A closed-form angle of repose (see [`SyntheticAngle`]): tests the
    /// pipeline's statistics and bookkeeping in milliseconds.
    Synthetic(SyntheticAngle),
}

impl Scenario {
    /// Which scenario of the catalogue it is ([`ScenarioKind`]); `None`
    /// for the closed-form angle, which is no simulation.
    pub fn kind(&self) -> Option<ScenarioKind> {
        match self {
            Scenario::Collapse(_) => Some(ScenarioKind::Collapse),
            Scenario::Furrow(_) => Some(ScenarioKind::Furrow),
            Scenario::Shear(_) => Some(ScenarioKind::Shear),
            Scenario::Compression(_) => Some(ScenarioKind::Compression),
            Scenario::WallFriction(_) => Some(ScenarioKind::WallFriction),
            Scenario::Synthetic(_) => None,
        }
    }
}

/// A closed-form "collapse": `angle* = intercept + Σ slope·value +
/// curvature·γ² + N(0, noise_sd²)` with the noise drawn from the seed; the
/// block stands (90°) when `angle* ≥ stands_above_deg` (90 by default).
/// Values in the parameters' SI
/// units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SyntheticAngle {
    /// Intercept (degrees).
    pub intercept: f64,
    /// Linear slopes (degrees per unit) by parameter.
    pub slopes: Vec<(Parameter, f64)>,
    /// Coefficient of the squared surface energy (degrees per (J/m²)²).
    pub curvature: f64,
    /// Standard deviation of the seed-to-seed scatter (degrees).
    pub noise_sd: f64,
    /// The block stands from this latent angle on (degrees): a jump from
    /// heaps to standing blocks below 90°, as cohesive collapses show.
    /// Default: 90 (and then not written, so the cache keys of configs
    /// without it are unchanged).
    #[serde(default = "ninety", skip_serializing_if = "is_ninety")]
    pub stands_above_deg: f64,
}

fn ninety() -> f64 {
    90.0
}

fn is_ninety(v: &f64) -> bool {
    *v == 90.0
}

impl SyntheticAngle {
    fn run(&self, m: &SoilModel, seed: u64) -> Observables {
        let mut rng = seeded_rng::Rng::new(seed);
        let z = rng.normal();
        let g = m.soil_soil.surface_energy;
        let latent = self.intercept
            + self.slopes.iter().map(|(p, s)| s * p.get(m)).sum::<f64>()
            + self.curvature * g * g
            + self.noise_sd * z;
        let stands = latent >= self.stands_above_deg;
        let mut obs = Observables::new(Provenance {
            scenario: "synthetic angle".into(),
            fidelity: "synthetic".into(),
            seed,
            code_version: env!("CARGO_PKG_VERSION").into(),
            inputs: serde_json::json!({ "model": m, "config": self }),
        });
        obs.scalar("angle_of_repose", if stands { 90.0 } else { latent.max(0.0) }, "deg");
        obs.scalar("stands", if stands { 1.0 } else { 0.0 }, "");
        obs
    }
}

/// A simulation to run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// A label for reports ("screening 3").
    pub label: String,
    /// The scenario and its config.
    pub scenario: Scenario,
    /// The fidelity preset name, for the record.
    pub fidelity: String,
    /// The soil model.
    pub model: SoilModel,
    /// The particle factory seed.
    pub seed: u64,
    /// Contact effects from outside the workspace, by registered name and
    /// parameter value (stacked after the model's laws). Default: none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub user_effects: Vec<UserEffectValue>,
}

/// A user effect in a run: its registered name and its parameter value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct UserEffectValue {
    /// Registered name.
    pub name: String,
    /// Parameter value.
    pub value: f64,
}

impl RunSpec {
    /// Content hash of everything that determines the result (the label
    /// excluded), with [`RESULTS_VERSION`], as 64 hex digits.
    pub fn key(&self) -> String {
        let mut body = serde_json::json!({
            "version": RESULTS_VERSION,
            "scenario": self.scenario,
            "fidelity": self.fidelity,
            "model": self.model,
            "seed": self.seed,
        });
        if !self.user_effects.is_empty() {
            body["user_effects"] = serde_json::json!(self.user_effects);
        }
        hex(&Sha256::digest(body.to_string().as_bytes()))
    }

    /// A rough relative cost, for scheduling only: particles divided by
    /// the soil's Rayleigh time step (the work per simulated second).
    /// Synthetic runs cost nothing; an invalid material costs as much as
    /// the particles alone, so that the run still goes first and fails fast.
    pub fn cost_hint(&self) -> f64 {
        let (particles, radius) = match &self.scenario {
            Scenario::Collapse(c) => (c.particles, c.particle_radius),
            Scenario::Furrow(c) => (c.particles, c.particle_radius),
            Scenario::Shear(c) => (c.particles, c.particle_radius),
            Scenario::Compression(c) => (c.particles, c.particle_radius),
            Scenario::WallFriction(c) => (c.particles, c.particle_radius),
            Scenario::Synthetic(_) => return 0.0,
        };
        let dt = dem_contact::rayleigh_time_step(&self.model.soil, radius).unwrap_or(0.0);
        if dt > 0.0 {
            particles as f64 / dt
        } else {
            f64::INFINITY
        }
    }

    /// Runs it (a run with user effects needs their laws: see
    /// [`RunSpec::execute_with`]).
    pub fn execute(&self) -> Result<Observables, CalibError> {
        if let Some(u) = self.user_effects.first() {
            return Err(CalibError::Stuck(format!(
                "run {}: user effect \"{}\" needs its law; this command cannot run user effects",
                self.label, u.name
            )));
        }
        self.execute_with(&[])
    }

    /// Runs it with `extra` laws (the user effects' laws, in the order of
    /// `user_effects`) stacked after the model's.
    pub fn execute_with(&self, extra: &[&dyn ContactLaw]) -> Result<Observables, CalibError> {
        let wrap = |source| CalibError::Run { label: self.label.clone(), source };
        let mut obs = match &self.scenario {
            Scenario::Collapse(c) => run_collapse_with(&self.model, extra, c, self.seed).map_err(wrap)?,
            Scenario::Furrow(c) => run_furrow_with(&self.model, extra, c, self.seed).map_err(wrap)?,
            Scenario::Shear(c) => run_shear_with(&self.model, extra, c, self.seed).map_err(wrap)?,
            Scenario::Compression(c) => {
                run_compression_with(&self.model, extra, c, self.seed).map_err(wrap)?
            }
            Scenario::WallFriction(c) => {
                run_wall_friction_with(&self.model, extra, c, self.seed).map_err(wrap)?
            }
            Scenario::Synthetic(a) => a.run(&self.model, self.seed),
        };
        obs.provenance.fidelity = self.fidelity.clone();
        Ok(obs)
    }
}

/// Lower-case hex of bytes.
pub fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}
