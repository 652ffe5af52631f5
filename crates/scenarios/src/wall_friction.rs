//! The wall friction test (Jenike's wall friction tester, ASTM D6128): a
//! ring of soil standing on a plate of the wall material, a normal stress
//! held by a servo-controlled lid, the plate driven sideways under the
//! sample at a constant speed; the steady shear stress on the plate at each
//! normal stress, and the wall yield locus through them (the wall friction
//! angle φ_w and the wall adhesion).
//!
//! Why it is a scenario: a heap in a box and a shear box both carry the
//! soil-wall friction mixed with the soil's own, and at the sizes the
//! calibration can afford a slippery soil in a box looks like a rough soil
//! between slick walls (`docs/guides/discover.md`). EDEM and LIGGGHTS users
//! calibrate the particle-wall friction apart, on the wall material,
//! for that reason; this is that test.
//!
//! Set-up, for each normal stress a fresh sample (same seed): the cell of
//! the shear and compression tests (`sample_cell.rs`) with one ring over
//! the whole height whose lower edge stands `ring_gap` above the floor,
//! which is the plate. The soil settles, the lid consolidates it at the
//! target stress (the model's cohesion switched on as `cohesion_from`
//! says), then the plate moves along +x at `plate_speed` for
//! `plate_displacement` while the ring stays and the lid keeps the stress.
//!
//! Measurements, on the plate itself (the loads the particles exert on it):
//! the shear stress `τ = |F_x| / A` and the normal stress `σ_w = |F_z| / A`,
//! with A the ring's area `πR²` (the plate is wider than the ring, so the
//! area does not change). Their steady values are the means over the
//! second half of the plate's travel. The wall yield locus is the line
//! `τ = a + σ_w tan φ_w` through the steady points (least squares). The
//! plate carries less than the lid's stress where the ring holds some of
//! the sample's weight by friction (Janssen); `plate_stress_ratio` says how
//! much (the mean `σ_w / σ_target`). Also reported: the mean overlap over
//! the radius, the servo's error on the lid's stress during the travel,
//! and the shear curves.

use dem_contact::{ContactLaw, Material, Vec3};
use dem_engine::observe::{mean_overlap_ratio, SettleDetector};
use dem_engine::WallMotion;
use serde::{Deserialize, Serialize};

use crate::checks::{bad, integral_time, normal_stresses, positive};
use crate::fidelity::Fidelity;
use crate::mohr_coulomb::fit_mohr_coulomb;
use crate::observables::{profile, scalar, ObservableInfo, Observables, Profile, Provenance};
use crate::sample_cell::CohesionFrom;
use crate::sample_cell::{
    check_cell, check_material, in_cell, prepare, switch_on, Cell, Rings, Sample, Servo,
};
use crate::soil::SoilModel;
use crate::ScenarioError;

/// What a run gives: the catalogue's entries ([`crate::ScenarioKind::observables`]).
pub const OBSERVABLES: &[ObservableInfo] = &[
    scalar("wall_friction_angle", "deg", "slope of the wall yield locus (soil sliding on the wall material)"),
    scalar("wall_adhesion", "Pa", "intercept of the wall yield locus"),
    profile(
        "wall_shear_stress",
        "Pa",
        "Pa",
        "steady shear stress on the plate versus the normal stress on the lid",
    ),
];

/// The wall friction set-up (SI units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct WallFrictionConfig {
    /// Inner diameter of the ring (m). Presets: `paper` 0.095 (the Jenike
    /// wall friction cell), `quick` 0.0618, `test` 0.040.
    pub diameter: f64,
    /// Sample height (m). Presets: 0.020 (`test`: 0.012).
    pub height: f64,
    /// Sides of the polygon approximating the ring. Presets: 36.
    pub facets: usize,
    /// Particle radius (m). Presets: the paper's 2.5 mm.
    pub particle_radius: f64,
    /// Particles in the sample. Presets: a packing of 0.58 of the ring.
    pub particles: usize,
    /// Height of the ring's lower edge above the plate (m). Presets: a
    /// tenth of the particle radius (no grain fits through).
    pub ring_gap: f64,
    /// Normal stresses on the lid (Pa). Presets: 25, 50, 100, 200 kPa
    /// (`test`: 10, 20, 40 kPa).
    pub normal_stresses: Vec<f64>,
    /// Speed of the plate (m/s). Presets: 0.02 (`test`: 0.03).
    pub plate_speed: f64,
    /// Travel of the plate (m). Presets: 0.004 (`test`: 0.003).
    pub plate_displacement: f64,
    /// Largest lid speed of the servo (m/s). Presets: 0.05.
    pub servo_speed: f64,
    /// Consolidation ends within this relative error of the target stress.
    /// Presets: 0.02.
    pub servo_tolerance: f64,
    /// Integral time of the servo's PI law (s), as
    /// [`ShearConfig::servo_integral_time`](crate::ShearConfig::servo_integral_time).
    /// Presets, and when a file omits it: `None`, proportional only (then
    /// not written).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub servo_integral_time: Option<f64>,
    /// Steps between servo updates and samples. Presets: 10.
    pub control_every: u64,
    /// Settle detector after filling. Presets: spin counted, as the shear
    /// test's.
    pub settle: SettleDetector,
    /// Longest settling after filling (s). Presets: 0.5.
    pub settle_max_time: f64,
    /// Longest consolidation (s). Presets: 1.0.
    pub consolidation_max_time: f64,
    /// Time step (s); `None`: 20 % of the Rayleigh step.
    pub time_step: Option<f64>,
    /// When the model's surface energy is switched on. Presets:
    /// [`CohesionFrom::Consolidated`], as the shear test's.
    pub cohesion_from: CohesionFrom,
    /// Material of the plate, ring and lid (the soil-wall coefficients stay
    /// the model's); `None`: the model's wall material, the one whose
    /// friction with the soil the test measures. Presets: `None`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plate_material: Option<Material>,
}

impl WallFrictionConfig {
    /// A preset (see each field's documentation).
    pub fn preset(f: Fidelity) -> Self {
        let r: f64 = 2.5e-3;
        let count = |d: f64, h: f64| {
            let v = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
            (0.58 * std::f64::consts::PI * 0.25 * d * d * h / v).round() as usize
        };
        let base = Self {
            diameter: 0.095,
            height: 0.020,
            facets: 36,
            particle_radius: r,
            particles: count(0.095, 0.020),
            ring_gap: 0.1 * r,
            normal_stresses: vec![25e3, 50e3, 100e3, 200e3],
            plate_speed: 0.02,
            plate_displacement: 0.004,
            servo_speed: 0.05,
            servo_tolerance: 0.02,
            control_every: 10,
            settle: SettleDetector { rotation: true, ..SettleDetector::default() },
            settle_max_time: 0.5,
            consolidation_max_time: 1.0,
            time_step: None,
            cohesion_from: CohesionFrom::Consolidated,
            plate_material: None,
            servo_integral_time: None,
        };
        match f {
            Fidelity::Paper => base,
            Fidelity::Quick => Self { diameter: 0.0618, particles: count(0.0618, 0.020), ..base },
            Fidelity::Test => Self {
                diameter: 0.040,
                height: 0.012,
                particles: count(0.040, 0.012),
                normal_stresses: vec![10e3, 20e3, 40e3],
                plate_speed: 0.03,
                plate_displacement: 0.003,
                ..base
            },
        }
    }

    /// Checks the set-up; errors name the field.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        check_cell(self.particle_radius, self.diameter, self.height, self.facets, self.particles, "ring")?;
        if !(self.ring_gap.is_finite() && self.ring_gap >= 0.0 && self.ring_gap < self.particle_radius) {
            return bad(
                "ring_gap",
                format!(
                    "{} m must lie in 0..{} (below a particle radius, or grains escape)",
                    self.ring_gap, self.particle_radius
                ),
            );
        }
        normal_stresses(&self.normal_stresses, "wall yield locus")?;
        positive(&[
            ("plate_speed", self.plate_speed),
            ("plate_displacement", self.plate_displacement),
            ("servo_speed", self.servo_speed),
            ("servo_tolerance", self.servo_tolerance),
        ])?;
        integral_time(self.servo_integral_time)?;
        if self.control_every == 0 {
            return bad("control_every", "must be > 0".into());
        }
        check_material("plate_material", &self.plate_material)
    }
}

/// One normal stress's outcome.
struct Stage {
    target: f64,
    /// Steady shear and normal stress on the plate (Pa).
    shear: f64,
    normal: f64,
    displacement: Vec<f64>,
    curve: Vec<f64>,
    overlap: f64,
    consolidated: bool,
    stress_error: f64,
}

fn slide_one<X: ContactLaw + Copy>(
    model: &SoilModel,
    extra: X,
    cfg: &WallFrictionConfig,
    target: f64,
    seed: u64,
) -> Result<Stage, ScenarioError> {
    let cell = Cell {
        diameter: cfg.diameter,
        height: cfg.height,
        facets: cfg.facets,
        particle_radius: cfg.particle_radius,
        particles: cfg.particles,
        travel: 0.0,
        rings: Rings::Single { gap: cfg.ring_gap },
        settle: cfg.settle,
        settle_max_time: cfg.settle_max_time,
        time_step: cfg.time_step,
    };
    let Sample { mut sim, floor, lid, cohesion_pending, .. } =
        prepare(model, extra, &cell, cfg.cohesion_from, seed)?;
    let mut servo =
        Servo::new(cfg.servo_speed, cfg.servo_tolerance, cfg.control_every, cfg.servo_integral_time);
    let area = std::f64::consts::PI * 0.25 * cfg.diameter * cfg.diameter;
    let mut consolidated = servo.hold(&mut sim, lid, area, target, cfg.consolidation_max_time)?.reached;
    if cohesion_pending {
        switch_on(&mut sim, model)?;
        consolidated =
            servo.hold(&mut sim, lid, area, target, cfg.consolidation_max_time)?.reached && consolidated;
    }
    // The plate slides along +x under the sample; the ring stays.
    let t0 = sim.time();
    let t_stop = t0 + cfg.plate_displacement / cfg.plate_speed;
    sim.wall_mut(floor).motion = WallMotion {
        velocity: Vec3::new(cfg.plate_speed, 0.0, 0.0),
        start_time: t0,
        stop_time: Some(t_stop),
        removal_time: None,
    };
    let (mut disp, mut tau, mut sigma_w) = (Vec::new(), Vec::new(), Vec::new());
    let (mut overlaps, mut errors) = (Vec::new(), Vec::new());
    while sim.time() < t_stop {
        sim.run(cfg.control_every)?;
        let sigma = servo.update(&mut sim, lid, area, target);
        errors.push(((sigma - target) / target).abs());
        let f = sim.wall_loads()[floor].force;
        disp.push(cfg.plate_speed * (sim.time() - t0));
        tau.push(f.x.abs() / area);
        sigma_w.push(f.z.abs() / area);
        if disp.len() % 20 == 0 {
            overlaps.push(mean_overlap_ratio(&sim));
        }
    }
    let steady: Vec<usize> = (0..disp.len()).filter(|&k| disp[k] >= 0.5 * cfg.plate_displacement).collect();
    let mean = |v: &[f64]| steady.iter().map(|&k| v[k]).sum::<f64>() / steady.len().max(1) as f64;
    Ok(Stage {
        target,
        shear: mean(&tau),
        normal: mean(&sigma_w),
        overlap: overlaps.iter().sum::<f64>() / overlaps.len().max(1) as f64,
        consolidated,
        stress_error: errors.iter().sum::<f64>() / errors.len().max(1) as f64,
        displacement: disp,
        curve: tau,
    })
}

/// Runs the wall friction test at every normal stress and fits the wall
/// yield locus.
pub fn run_wall_friction(
    model: &SoilModel,
    cfg: &WallFrictionConfig,
    seed: u64,
) -> Result<Observables, ScenarioError> {
    run_wall_friction_with(model, (), cfg, seed)
}

/// [`run_wall_friction`] with a further contact law stacked after the
/// model's own (a user's effect; `()` for none).
pub fn run_wall_friction_with<X: ContactLaw + Copy>(
    model: &SoilModel,
    extra: X,
    cfg: &WallFrictionConfig,
    seed: u64,
) -> Result<Observables, ScenarioError> {
    cfg.validate()?;
    let model = &*in_cell(model, cfg.plate_material);
    let mut stages = Vec::new();
    for &s in &cfg.normal_stresses {
        stages.push(slide_one(model, extra, cfg, s, seed)?);
    }
    let locus = fit_mohr_coulomb(&stages.iter().map(|s| (s.normal, s.shear)).collect::<Vec<_>>());
    let mut obs = Observables::new(Provenance {
        scenario: "wall friction".into(),
        fidelity: "custom".into(),
        seed,
        code_version: env!("CARGO_PKG_VERSION").into(),
        inputs: serde_json::json!({ "model": model, "config": cfg }),
    });
    obs.scalar("wall_friction_angle", locus.map_or(f64::NAN, |m| m.friction_angle_deg), "deg");
    obs.scalar("wall_adhesion", locus.map_or(f64::NAN, |m| m.cohesion), "Pa");
    obs.scalar("wall_locus_r_squared", locus.map_or(f64::NAN, |m| m.r_squared), "");
    let n = stages.len() as f64;
    obs.scalar("plate_stress_ratio", stages.iter().map(|s| s.normal / s.target).sum::<f64>() / n, "");
    obs.scalar("max_mean_overlap_ratio", stages.iter().map(|s| s.overlap).fold(0.0, f64::max), "");
    obs.scalar("normal_stress_error", stages.iter().map(|s| s.stress_error).fold(0.0, f64::max), "");
    obs.scalar("consolidated_all", if stages.iter().all(|s| s.consolidated) { 1.0 } else { 0.0 }, "");
    let x: Vec<f64> = stages.iter().map(|s| s.target).collect();
    let profile =
        |y: Vec<f64>, unit: &str| Profile { x: x.clone(), y, x_unit: "Pa".into(), y_unit: unit.into() };
    obs.profiles.insert("wall_shear_stress".into(), profile(stages.iter().map(|s| s.shear).collect(), "Pa"));
    obs.profiles
        .insert("plate_normal_stress".into(), profile(stages.iter().map(|s| s.normal).collect(), "Pa"));
    obs.profiles.insert("mean_overlap_ratio".into(), profile(stages.iter().map(|s| s.overlap).collect(), ""));
    for (k, s) in stages.into_iter().enumerate() {
        obs.profiles.insert(
            format!("slide_curve_{}", k + 1),
            Profile { x: s.displacement, y: s.curve, x_unit: "m".into(), y_unit: "Pa".into() },
        );
    }
    Ok(obs)
}
