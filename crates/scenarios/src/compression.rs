//! The confined (oedometer) compression test: a sample in a rigid ring
//! loaded by a lid in stages and unloaded again; the vertical strain at each
//! stage and the share of it that the sample recovers on unloading.
//!
//! This is the experiment that tells contact plasticity from friction: the
//! recovered (rebound) strain is the elastic part of the compression, and a
//! plastic contact (`dem_contact::PlasticUnloading`, residual indentation
//! λ_p·δ_max) gives back only about (1 − λ_p) of its indentation, whatever
//! the friction, while a heap's slope or a shear strength cannot tell
//! extra dissipation from lower friction (`docs/guides/discover.md`). EEPA-type
//! models are calibrated on this test in the literature for that reason.
//!
//! Set-up: the cell of the direct shear test (`sample_cell.rs`; the
//! standard 61.8 mm × 20 mm ring of the Chinese oedometer and shear
//! apparatus by default), whose two rings do not move here. The lid seats
//! the sample at `seating_stress`, where its reference height h₀ is read,
//! then holds each of `stresses` in turn (a fresh hold per stage, up to
//! `hold_max_time`), then returns to the seating stress. Heights are the
//! lid's mean over the control steps that ended each hold (the floor is at
//! z = 0). Observables: the loading strain `(h₀ − h_k)/h₀` at each stress,
//! its largest value ε_max, the rebound strain `(h_u − h_min)/h₀` after
//! unloading to the seating stress, and the rebound ratio
//! `(h_u − h_min)/(h₀ − h_min)`; with them the mean overlap over the radius
//! at the highest stress and whether every hold reached its stress.

use dem_contact::{ContactLaw, Material};
use dem_engine::observe::{mean_overlap_ratio, SettleDetector};
use serde::{Deserialize, Serialize};

use crate::checks::{bad, integral_time, positive};
use crate::fidelity::Fidelity;
use crate::observables::{profile, scalar, ObservableInfo, Observables, Profile, Provenance};
use crate::sample_cell::CohesionFrom;
use crate::sample_cell::{
    check_cell, check_material, in_cell, prepare, switch_on, Cell, Rings, Sample, Servo,
};
use crate::soil::SoilModel;
use crate::ScenarioError;

/// What a run gives: the catalogue's entries ([`crate::ScenarioKind::observables`]).
pub const OBSERVABLES: &[ObservableInfo] = &[
    scalar("max_loading_strain", "", "vertical strain at the highest stress, from the seated height"),
    scalar("rebound_strain", "", "strain recovered on unloading to the seating stress"),
    scalar("rebound_ratio", "", "recovered share of the largest compression"),
    profile("loading_strain", "Pa", "", "vertical strain versus the stress of each loading stage"),
];

/// The confined compression set-up (SI units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CompressionConfig {
    /// Inner diameter of the ring (m). Presets: 0.0618 (`test`: 0.040).
    pub diameter: f64,
    /// Sample height (m). Presets: 0.020 (`test`: 0.015).
    pub height: f64,
    /// Sides of the polygon approximating the ring. Presets: 36.
    pub facets: usize,
    /// Particle radius (m). Presets: 2.5 mm.
    pub particle_radius: f64,
    /// Particles in the sample (presets: a solid fraction of 0.58).
    pub particles: usize,
    /// Stress at which the reference height is read and to which the
    /// sample is unloaded (Pa). Presets: 12.5 kPa (`test`: 6.25 kPa).
    pub seating_stress: f64,
    /// Loading stresses (Pa), increasing, each above the seating stress.
    /// Presets: 50, 100, 200, 400 kPa (`test`: 25, 50, 100 kPa).
    pub stresses: Vec<f64>,
    /// Largest lid speed of the servo (m/s). Presets: 0.05.
    pub servo_speed: f64,
    /// A hold ends within this relative error of its stress. Presets: 0.02.
    pub servo_tolerance: f64,
    /// Integral time of the servo's PI law (s), as
    /// [`ShearConfig::servo_integral_time`](crate::ShearConfig::servo_integral_time).
    /// Presets, and when a file omits it: `None`, proportional only (then
    /// not written).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub servo_integral_time: Option<f64>,
    /// Steps between servo updates. Presets: 10.
    pub control_every: u64,
    /// Settle detector after filling. Presets: spin counted, as the shear
    /// test's.
    pub settle: SettleDetector,
    /// Longest settling after filling (s). Presets: 0.5.
    pub settle_max_time: f64,
    /// Longest hold at each stress (s). Presets: 1.0 (`test`: 0.5).
    pub hold_max_time: f64,
    /// Time step (s); `None`: 20 % of the Rayleigh step (of the soil: the
    /// walls do not move it).
    pub time_step: Option<f64>,
    /// Material of the ring, floor and lid (the soil-wall coefficients stay
    /// the model's); `None`: the model's wall material (the paper's PMMA
    /// at G = 2 MPa, softer than most DEM soils: its contacts would then
    /// dominate the strain). Presets: steel, G = 79 GPa
    /// (`Material::steel`).
    pub cell_material: Option<Material>,
    /// When the model's surface energy is switched on
    /// ([`CohesionFrom::Consolidated`]: once seated, and the seating is
    /// held again). Presets: [`CohesionFrom::Consolidated`].
    pub cohesion_from: CohesionFrom,
}

impl CompressionConfig {
    /// A preset: `paper` and `quick` the standard ring with the paper's
    /// 2.5 mm particles (532) at the usual oedometer stages; `test` a
    /// 40 mm × 15 mm ring (167 particles) at 25-100 kPa.
    pub fn preset(f: Fidelity) -> Self {
        let r: f64 = 2.5e-3;
        let count = |d: f64, h: f64| {
            let v = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
            (0.58 * std::f64::consts::PI * 0.25 * d * d * h / v).round() as usize
        };
        let base = Self {
            diameter: 0.0618,
            height: 0.020,
            facets: 36,
            particle_radius: r,
            particles: count(0.0618, 0.020),
            seating_stress: 12.5e3,
            stresses: vec![50e3, 100e3, 200e3, 400e3],
            servo_speed: 0.05,
            servo_tolerance: 0.02,
            control_every: 10,
            settle: SettleDetector { rotation: true, ..SettleDetector::default() },
            settle_max_time: 0.5,
            hold_max_time: 1.0,
            time_step: None,
            cell_material: Some(Material::steel()),
            servo_integral_time: None,
            cohesion_from: CohesionFrom::Consolidated,
        };
        match f {
            Fidelity::Paper | Fidelity::Quick => base,
            Fidelity::Test => Self {
                diameter: 0.040,
                height: 0.015,
                particles: count(0.040, 0.015),
                seating_stress: 6.25e3,
                stresses: vec![25e3, 50e3, 100e3],
                hold_max_time: 0.5,
                ..base
            },
        }
    }

    /// This set-up loaded to `stresses` (Pa) instead, seated at a quarter
    /// of the lowest of them.
    pub fn with_stresses(self, stresses: Vec<f64>) -> Self {
        let low = stresses.iter().copied().fold(f64::INFINITY, f64::min);
        Self { seating_stress: 0.25 * low, stresses, ..self }
    }

    /// Checks the set-up; errors name the field.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        check_cell(self.particle_radius, self.diameter, self.height, self.facets, self.particles, "ring")?;
        let s0 = self.seating_stress;
        if !(s0.is_finite() && s0 > 0.0) {
            return bad("seating_stress", format!("{s0} Pa must be > 0"));
        }
        if self.stresses.is_empty() {
            return bad("stresses", "at least one loading stress is needed".into());
        }
        let mut last = s0;
        for (i, &s) in self.stresses.iter().enumerate() {
            if !(s.is_finite() && s > last) {
                return bad(
                    &format!("stresses[{i}]"),
                    format!("{s} Pa must exceed the seating stress and the stage before ({last} Pa)"),
                );
            }
            last = s;
        }
        positive(&[
            ("servo_speed", self.servo_speed),
            ("servo_tolerance", self.servo_tolerance),
            ("settle_max_time", self.settle_max_time),
            ("hold_max_time", self.hold_max_time),
        ])?;
        integral_time(self.servo_integral_time)?;
        if self.control_every == 0 {
            return bad("control_every", "must be > 0".into());
        }
        check_material("cell_material", &self.cell_material)
    }
}

/// Runs the confined compression test.
pub fn run_compression(
    model: &SoilModel,
    cfg: &CompressionConfig,
    seed: u64,
) -> Result<Observables, ScenarioError> {
    run_compression_with(model, (), cfg, seed)
}

/// [`run_compression`] with a further contact law stacked after the
/// model's own (a user's effect; `()` for none).
pub fn run_compression_with<X: ContactLaw + Copy>(
    model: &SoilModel,
    extra: X,
    cfg: &CompressionConfig,
    seed: u64,
) -> Result<Observables, ScenarioError> {
    cfg.validate()?;
    let model = &*in_cell(model, cfg.cell_material);
    let cell = Cell {
        diameter: cfg.diameter,
        height: cfg.height,
        facets: cfg.facets,
        particle_radius: cfg.particle_radius,
        particles: cfg.particles,
        travel: 0.0,
        rings: Rings::Split,
        settle: cfg.settle,
        settle_max_time: cfg.settle_max_time,
        time_step: cfg.time_step,
    };
    let Sample { mut sim, lid, cohesion_pending, .. } =
        prepare(model, extra, &cell, cfg.cohesion_from, seed)?;
    let mut servo =
        Servo::new(cfg.servo_speed, cfg.servo_tolerance, cfg.control_every, cfg.servo_integral_time);
    let area = std::f64::consts::PI * 0.25 * cfg.diameter * cfg.diameter;
    let mut hold = |sim: &mut _, target: f64| servo.hold(sim, lid, area, target, cfg.hold_max_time);
    let mut seated = hold(&mut sim, cfg.seating_stress)?;
    if cohesion_pending {
        switch_on(&mut sim, model)?;
        seated = hold(&mut sim, cfg.seating_stress)?;
    }
    let h0 = seated.height;
    let mut reached = seated.reached;
    let mut heights = Vec::with_capacity(cfg.stresses.len());
    for &s in &cfg.stresses {
        let h = hold(&mut sim, s)?;
        reached &= h.reached;
        heights.push(h.height);
    }
    // At the highest stage, before unloading.
    let overlap = mean_overlap_ratio(&sim);
    let unloaded = hold(&mut sim, cfg.seating_stress)?;
    reached &= unloaded.reached;
    let h_min = heights.iter().copied().fold(f64::INFINITY, f64::min);
    let strains: Vec<f64> = heights.iter().map(|h| (h0 - h) / h0).collect();

    let mut obs = Observables::new(Provenance {
        scenario: "confined compression".into(),
        fidelity: "custom".into(),
        seed,
        code_version: env!("CARGO_PKG_VERSION").into(),
        inputs: serde_json::json!({ "model": model, "config": cfg }),
    });
    obs.scalar("seating_height", h0, "m");
    obs.scalar("max_loading_strain", (h0 - h_min) / h0, "");
    obs.scalar("rebound_strain", (unloaded.height - h_min) / h0, "");
    obs.scalar("rebound_ratio", (unloaded.height - h_min) / (h0 - h_min), "");
    obs.scalar("max_mean_overlap_ratio", overlap, "");
    obs.scalar("consolidated_all", if reached { 1.0 } else { 0.0 }, "");
    obs.profiles.insert(
        "loading_strain".into(),
        Profile { x: cfg.stresses.clone(), y: strains, x_unit: "Pa".into(), y_unit: "".into() },
    );
    Ok(obs)
}
