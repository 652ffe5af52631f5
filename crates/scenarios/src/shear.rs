//! The direct shear test: a split cylindrical box (the usual ZJ strain-
//! controlled apparatus, 61.8 mm diameter, 20 mm high), a normal stress held
//! by a servo-controlled lid, the lower half driven sideways at a constant
//! rate; the peak shear stress at each normal stress, and the Mohr-Coulomb
//! line through them (friction angle and cohesion).
//!
//! Set-up, for each normal stress a fresh sample (same seed, as a lab
//! prepares a new specimen per load): the box is two rings (triangle-mesh
//! prisms, `facets` sides, meeting at mid-height without a gap) on a floor
//! plane; the factory fills a box around the rings and the particles
//! outside the circle are left out; the soil settles under gravity. The lid
//! (a plane) then comes down under servo control until the normal stress it
//! measures has stayed within `servo_tolerance` of the target for 20
//! control steps (consolidation). The lower ring and the floor then move along +x at
//! `shear_speed` for `shear_displacement` while the lid keeps the stress.
//! The model's cohesion acts from the fill on, or (`cohesion_from`) is
//! switched on once the sample has settled or once it is consolidated (the
//! servo then consolidates it again before the shear).
//!
//! Measurements: the shear force is the x load of the particles on the
//! upper half of the box (upper ring and lid, which a real apparatus holds
//! together), the shear stress that force over the contact area of two
//! circles of radius R offset by the displacement δ,
//! `A(δ) = 2R²(θ − sin θ cos θ)` with `θ = acos(δ / 2R)`, and the normal
//! stress the lid's load over the same area. The peak is the largest shear
//! stress over the displacement. The servo moves the lid by
//! `v = v_max · clamp((σ − σ_target) / σ_target, −1, 1)` each control step
//! (a plane displaced in place, so it carries no velocity into the contact
//! damping). Reported with each stress: the mean overlap over the radius
//! (a soft model at high stress is outside the range where Hertz contacts
//! mean anything), the servo's mean relative error on the normal stress
//! during shear (`normal_stress_error`, the worst stress), and the inertial
//! number `I = γ̇ d √(ρ/σ)` with the
//! shear-band thickness taken as ten diameters (quasi-static below 10⁻³).

use dem_contact::{ContactLaw, Material, Vec3};
use dem_engine::observe::{mean_overlap_ratio, SettleDetector};
use dem_engine::WallMotion;
use serde::{Deserialize, Serialize};

use crate::checks::{bad, integral_time, normal_stresses, positive};
use crate::fidelity::Fidelity;
use crate::mohr_coulomb::fit_mohr_coulomb;
use crate::observables::{profile, scalar, ObservableInfo, Observables, Profile, Provenance};
use crate::sample_cell::{
    check_cell, check_material, in_cell, prepare, switch_on, Cell, CohesionFrom, Rings, Sample, Servo,
};
use crate::soil::SoilModel;
use crate::ScenarioError;

/// What a run gives: the catalogue's entries ([`crate::ScenarioKind::observables`]).
pub const OBSERVABLES: &[ObservableInfo] = &[
    scalar("friction_angle", "deg", "Mohr-Coulomb internal friction angle"),
    scalar("cohesion", "Pa", "Mohr-Coulomb cohesion"),
    scalar("cohesion_force", "N", "cohesion times the box area (the paper reports newtons)"),
    profile("peak_shear_stress", "Pa", "Pa", "peak shear stress versus normal stress"),
];

/// The direct shear set-up (SI units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ShearConfig {
    /// Inner diameter of the box (m). ZJ: 0.0618.
    pub diameter: f64,
    /// Sample height, the two halves together (m). ZJ: 0.020.
    pub height: f64,
    /// Sides of the polygon approximating each ring.
    pub facets: usize,
    /// Particle radius (m).
    pub particle_radius: f64,
    /// Particles in the sample.
    pub particles: usize,
    /// Normal stresses (Pa). ZJ practice: 100, 200, 300, 400 kPa.
    pub normal_stresses: Vec<f64>,
    /// Speed of the lower half (m/s).
    pub shear_speed: f64,
    /// Shear displacement (m).
    pub shear_displacement: f64,
    /// Largest lid speed of the servo (m/s).
    pub servo_speed: f64,
    /// Consolidation ends within this relative error of the target stress.
    pub servo_tolerance: f64,
    /// Integral time of the servo's PI law (s): the lid speed is
    /// `v_max · clamp(e + ∫e dt / T_i, −1, 1)`, which removes the lag of a
    /// purely proportional servo behind a sample that keeps contracting or
    /// dilating (`docs/reference/scenarios/shear.md`). `None`: proportional only. Presets, and
    /// when a file omits it: `None` (then not written).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub servo_integral_time: Option<f64>,
    /// Steps between servo updates and samples.
    pub control_every: u64,
    /// Settle detector after filling. Presets: spin counted
    /// (`rotation: true`), as before results version r11: the settling only
    /// decides when the lid starts, and the figures `docs/reference/scenarios/shear.md` checks
    /// were made so (with translation only, the `test` sample's servo error
    /// is 5.2 %, above the 5 % its check allows; not yet revalidated).
    pub settle: SettleDetector,
    /// Longest settling after filling (s).
    pub settle_max_time: f64,
    /// Longest consolidation (s). Presets: 1.0 s (results version r13;
    /// 0.3 s before, which left the `test` sample at 120 kPa and cohesive
    /// samples unconsolidated when the shear began).
    pub consolidation_max_time: f64,
    /// Time step (s); `None`: 20 % of the Rayleigh step.
    pub time_step: Option<f64>,
    /// When the model's cohesion (its soil-soil and soil-wall surface
    /// energy; a capillary bridge, a law, acts from the fill) is switched
    /// on. A model without surface energy runs as with
    /// [`CohesionFrom::Fill`] whatever this says. Presets:
    /// [`CohesionFrom::Consolidated`] (results version r13;
    /// `docs/reference/scenarios/shear.md`). When a file omits it: [`CohesionFrom::Fill`], then
    /// not written, so files made before the field read as they were made.
    #[serde(default, skip_serializing_if = "CohesionFrom::is_fill")]
    pub cohesion_from: CohesionFrom,
    /// Material of the rings, floor and lid (the soil-wall coefficients
    /// stay the model's); `None`: the model's wall material (the paper's
    /// PMMA at G = 2 MPa). Presets, and when a file omits it: `None` (then
    /// not written). A steel box (`Material::steel`, the ZJ apparatus's)
    /// is not yet the preset: with the proportional servo the `test`
    /// sample's servo error is 5.3 %, past the 5 % its check allows; with
    /// the PI servo (`servo_integral_time`) it holds 1.7-2.1 %, but a
    /// cohesive sample does not peak higher at every stress within the
    /// seed scatter (`docs/reference/scenarios/shear.md`; `data/shear/steel_box_pi_test.json`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub box_material: Option<Material>,
}

impl ShearConfig {
    /// A preset. `paper` and `quick`: the ZJ box at 100-400 kPa with the
    /// paper's 2.5 mm particles (the paper did not simulate this test; the
    /// box holds about 550 of them); `quick` shears 5 mm instead of 6 mm.
    /// `test`: three stresses up to 120 kPa, 3 mm.
    pub fn preset(f: Fidelity) -> Self {
        let r: f64 = 2.5e-3;
        let (d, h) = (0.0618, 0.020);
        let v = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
        let n = (0.58 * std::f64::consts::PI * 0.25 * d * d * h / v).round() as usize;
        let base = Self {
            diameter: d,
            height: h,
            facets: 36,
            particle_radius: r,
            particles: n,
            normal_stresses: vec![100e3, 200e3, 300e3, 400e3],
            shear_speed: 0.02,
            shear_displacement: 0.006,
            servo_speed: 0.05,
            servo_tolerance: 0.02,
            control_every: 10,
            settle: SettleDetector { rotation: true, ..SettleDetector::default() },
            settle_max_time: 0.5,
            consolidation_max_time: 1.0,
            time_step: None,
            cohesion_from: CohesionFrom::Consolidated,
            box_material: None,
            servo_integral_time: None,
        };
        match f {
            Fidelity::Paper => base,
            Fidelity::Quick => Self { shear_displacement: 0.005, ..base },
            Fidelity::Test => Self {
                normal_stresses: vec![40e3, 80e3, 120e3],
                shear_displacement: 0.003,
                shear_speed: 0.03,
                ..base
            },
        }
    }

    /// Checks the set-up; errors name the field.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        check_cell(self.particle_radius, self.diameter, self.height, self.facets, self.particles, "box")?;
        normal_stresses(&self.normal_stresses, "Mohr-Coulomb line")?;
        positive(&[
            ("shear_speed", self.shear_speed),
            ("shear_displacement", self.shear_displacement),
            ("servo_speed", self.servo_speed),
            ("servo_tolerance", self.servo_tolerance),
        ])?;
        integral_time(self.servo_integral_time)?;
        if self.shear_displacement >= 0.5 * self.diameter {
            return bad("shear_displacement", "must stay below half the diameter".into());
        }
        if self.control_every == 0 {
            return bad("control_every", "must be > 0".into());
        }
        check_material("box_material", &self.box_material)
    }
}

/// Contact area of two circles of radius `r` offset by `d`.
pub fn overlap_area(r: f64, d: f64) -> f64 {
    let t = (d / (2.0 * r)).clamp(0.0, 1.0).acos();
    2.0 * r * r * (t - t.sin() * t.cos())
}

/// One normal stress's outcome.
struct Stage {
    normal: f64,
    peak: f64,
    displacement: Vec<f64>,
    shear: Vec<f64>,
    overlap: f64,
    consolidated: bool,
    stress_error: f64,
}

fn shear_one<X: ContactLaw + Copy>(
    model: &SoilModel,
    extra: X,
    cfg: &ShearConfig,
    target: f64,
    seed: u64,
) -> Result<Stage, ScenarioError> {
    let rad = 0.5 * cfg.diameter;
    let cell = Cell {
        diameter: cfg.diameter,
        height: cfg.height,
        facets: cfg.facets,
        particle_radius: cfg.particle_radius,
        particles: cfg.particles,
        travel: cfg.shear_displacement,
        rings: Rings::Split,
        settle: cfg.settle,
        settle_max_time: cfg.settle_max_time,
        time_step: cfg.time_step,
    };
    let Sample { mut sim, floor, lower, upper, lid, cohesion_pending } =
        prepare(model, extra, &cell, cfg.cohesion_from, seed)?;
    let lower = lower.expect("a split box has a lower ring");
    let mut servo =
        Servo::new(cfg.servo_speed, cfg.servo_tolerance, cfg.control_every, cfg.servo_integral_time);
    let area0 = std::f64::consts::PI * rad * rad;
    let mut consolidated = servo.hold(&mut sim, lid, area0, target, cfg.consolidation_max_time)?.reached;
    if cohesion_pending {
        switch_on(&mut sim, model)?;
        consolidated =
            servo.hold(&mut sim, lid, area0, target, cfg.consolidation_max_time)?.reached && consolidated;
    }
    // Shear: the lower ring and the floor move along +x.
    let t0 = sim.time();
    let t_stop = t0 + cfg.shear_displacement / cfg.shear_speed;
    let motion = WallMotion {
        velocity: Vec3::new(cfg.shear_speed, 0.0, 0.0),
        start_time: t0,
        stop_time: Some(t_stop),
        removal_time: None,
    };
    sim.wall_mut(lower).motion = motion;
    sim.wall_mut(floor).motion = motion;
    let (mut disp, mut tau) = (Vec::new(), Vec::new());
    let mut overlaps = Vec::new();
    let mut errors = Vec::new();
    while sim.time() < t_stop {
        sim.run(cfg.control_every)?;
        let d = cfg.shear_speed * (sim.time() - t0);
        let area = overlap_area(rad, d);
        let sigma = servo.update(&mut sim, lid, area, target);
        errors.push(((sigma - target) / target).abs());
        let loads = sim.wall_loads();
        let fx = loads[upper].force.x + loads[lid].force.x;
        disp.push(d);
        tau.push(fx.abs() / area);
        if disp.len() % 20 == 0 {
            overlaps.push(mean_overlap_ratio(&sim));
        }
    }
    let peak = tau.iter().copied().fold(0.0, f64::max);
    let overlap = overlaps.iter().sum::<f64>() / overlaps.len().max(1) as f64;
    let stress_error = errors.iter().sum::<f64>() / errors.len().max(1) as f64;
    Ok(Stage { normal: target, peak, displacement: disp, shear: tau, overlap, consolidated, stress_error })
}

/// Runs the shear test at every normal stress and fits Mohr-Coulomb.
pub fn run_shear(model: &SoilModel, cfg: &ShearConfig, seed: u64) -> Result<Observables, ScenarioError> {
    run_shear_with(model, (), cfg, seed)
}

/// [`run_shear`] with a further contact law stacked after the model's own
/// (a user's effect; `()` for none).
pub fn run_shear_with<X: ContactLaw + Copy>(
    model: &SoilModel,
    extra: X,
    cfg: &ShearConfig,
    seed: u64,
) -> Result<Observables, ScenarioError> {
    cfg.validate()?;
    let model = &*in_cell(model, cfg.box_material);
    let mut stages = Vec::new();
    for &s in &cfg.normal_stresses {
        stages.push(shear_one(model, extra, cfg, s, seed)?);
    }
    let pts: Vec<(f64, f64)> = stages.iter().map(|s| (s.normal, s.peak)).collect();
    let mc = fit_mohr_coulomb(&pts);
    let area = std::f64::consts::PI * 0.25 * cfg.diameter * cfg.diameter;
    let mut obs = Observables::new(Provenance {
        scenario: "direct shear".into(),
        fidelity: "custom".into(),
        seed,
        code_version: env!("CARGO_PKG_VERSION").into(),
        inputs: serde_json::json!({ "model": model, "config": cfg }),
    });
    obs.scalar("friction_angle", mc.map_or(f64::NAN, |m| m.friction_angle_deg), "deg");
    obs.scalar("cohesion", mc.map_or(f64::NAN, |m| m.cohesion), "Pa");
    obs.scalar("cohesion_force", mc.map_or(f64::NAN, |m| m.cohesion_force(area)), "N");
    obs.scalar("mohr_coulomb_r_squared", mc.map_or(f64::NAN, |m| m.r_squared), "");
    let max_overlap = stages.iter().map(|s| s.overlap).fold(0.0, f64::max);
    obs.scalar("max_mean_overlap_ratio", max_overlap, "");
    obs.scalar("normal_stress_error", stages.iter().map(|s| s.stress_error).fold(0.0, f64::max), "");
    obs.scalar("consolidated_all", if stages.iter().all(|s| s.consolidated) { 1.0 } else { 0.0 }, "");
    let d = 2.0 * cfg.particle_radius;
    let rho = model.soil.density;
    let min_sigma = cfg.normal_stresses.iter().copied().fold(f64::INFINITY, f64::min);
    obs.scalar("inertial_number", cfg.shear_speed / (10.0 * d) * d * (rho / min_sigma).sqrt(), "");
    obs.profiles.insert(
        "peak_shear_stress".into(),
        Profile {
            x: stages.iter().map(|s| s.normal).collect(),
            y: stages.iter().map(|s| s.peak).collect(),
            x_unit: "Pa".into(),
            y_unit: "Pa".into(),
        },
    );
    obs.profiles.insert(
        "mean_overlap_ratio".into(),
        Profile {
            x: stages.iter().map(|s| s.normal).collect(),
            y: stages.iter().map(|s| s.overlap).collect(),
            x_unit: "Pa".into(),
            y_unit: "".into(),
        },
    );
    for (k, s) in stages.into_iter().enumerate() {
        obs.profiles.insert(
            format!("shear_curve_{}", k + 1),
            Profile { x: s.displacement, y: s.shear, x_unit: "m".into(), y_unit: "Pa".into() },
        );
    }
    Ok(obs)
}
