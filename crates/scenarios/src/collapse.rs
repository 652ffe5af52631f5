//! The lateral-wall collapse test of the paper ("Soil angle of repose").
//!
//! A PMMA box (130 × 100 × 100 mm in the paper) is filled by a factory, the
//! soil settles until it is at rest, one lateral wall (at x = box length) is
//! removed at once or lifted at a set speed, the soil flows out onto the
//! floor and comes to rest; the angle of repose is the slope of its free
//! surface (method in `surface.rs`), 90° when the block stands (its front
//! moved less than two profile stations, 10 mm by default, past the wall).

use dem_contact::Vec3;
use dem_engine::insertion::{FillTarget, RandomFill, SizeDistribution};
use dem_engine::observe::SettleDetector;
use dem_engine::walls::TriMesh;
use dem_engine::{Domain, Region, SimConfig, Simulation, Wall, WallMotion};
use serde::{Deserialize, Serialize};

use crate::observables::{Observables, Profile, Provenance};
use crate::soil::{SoilModel, SOIL, WALL};
use crate::surface::{slope_angle, surface_profile};
use crate::ScenarioError;

/// How the lateral wall goes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Release {
    /// Removed at once.
    Remove,
    /// Lifted at `speed` (m/s).
    Lift {
        /// Lifting speed (m/s).
        speed: f64,
    },
}

/// Fidelity presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Fidelity {
    /// The paper's box and 8 000 particles.
    Paper,
    /// A periodic slice 25 mm (five diameters) wide, 2 000 particles, same
    /// box length and height: the default for calibration.
    Quick,
    /// A small periodic slice for CI.
    Test,
}

/// The collapse set-up (SI units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CollapseConfig {
    /// Box length along x (m); the lateral wall is at x = length.
    pub box_length: f64,
    /// Box width along y (m); with `periodic_width` the slice width.
    pub box_width: f64,
    /// Box height (m), for the record and the lift wall.
    pub box_height: f64,
    /// Treat y as periodic (a slice of an infinitely wide box).
    pub periodic_width: bool,
    /// Particle radius (m).
    pub particle_radius: f64,
    /// Number of particles.
    pub particles: usize,
    /// Floor length beyond the lateral wall (m).
    pub runout_length: f64,
    /// How the lateral wall goes.
    pub release: Release,
    /// Settle detector before and after the release.
    pub settle: SettleDetector,
    /// Longest settling before the release (s).
    pub settle_max_time: f64,
    /// Shortest and longest flow time after the release (s).
    pub flow_time: (f64, f64),
    /// Station width of the surface profile (m).
    pub station_width: f64,
    /// Band of the maximum height over which the slope is fitted.
    pub slope_band: (f64, f64),
    /// Time step (s); `None`: 20 % of the Rayleigh step.
    pub time_step: Option<f64>,
}

impl CollapseConfig {
    /// A preset.
    pub fn preset(f: Fidelity) -> Self {
        let paper = Self {
            box_length: 0.13,
            box_width: 0.10,
            box_height: 0.10,
            periodic_width: false,
            particle_radius: 2.5e-3,
            particles: 8000,
            runout_length: 0.15,
            release: Release::Remove,
            settle: SettleDetector::default(),
            settle_max_time: 2.0,
            flow_time: (0.3, 3.0),
            station_width: 5e-3,
            slope_band: (0.2, 0.8),
            time_step: None,
        };
        match f {
            Fidelity::Paper => paper,
            Fidelity::Quick => Self { box_width: 0.025, periodic_width: true, particles: 2000, ..paper },
            Fidelity::Test => Self {
                box_length: 0.05,
                box_width: 0.02,
                box_height: 0.05,
                periodic_width: true,
                particles: 300,
                runout_length: 0.06,
                settle_max_time: 1.0,
                flow_time: (0.2, 1.5),
                ..paper
            },
        }
    }

    /// Checks the geometry; errors name the field.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let bad = |field: &str, reason: String| Err(ScenarioError::Config { field: field.into(), reason });
        let r = self.particle_radius;
        if !(r.is_finite() && r > 0.0) {
            return bad("particle_radius", format!("{r} must be > 0"));
        }
        for (name, v) in
            [("box_length", self.box_length), ("box_width", self.box_width), ("box_height", self.box_height)]
        {
            if !(v.is_finite() && v > 2.0 * r) {
                return bad(name, format!("{v} m must exceed a particle diameter {}", 2.0 * r));
            }
        }
        if self.particles == 0 {
            return bad("particles", "must be > 0".into());
        }
        // Can the box hold them at a random close packing of 0.64?
        let capacity = 0.64 * self.box_length * self.box_width * self.box_height
            / (4.0 / 3.0 * std::f64::consts::PI * r.powi(3));
        if self.particles as f64 > capacity {
            return bad(
                "particles",
                format!("{} do not fit in the box (at most about {capacity:.0})", self.particles),
            );
        }
        if !(self.runout_length.is_finite() && self.runout_length > 0.0) {
            return bad("runout_length", "must be > 0".into());
        }
        if let Release::Lift { speed } = self.release {
            if !(speed.is_finite() && speed > 0.0) {
                return bad("release.speed", format!("{speed} must be > 0"));
            }
        }
        if !(0.0 <= self.slope_band.0 && self.slope_band.0 < self.slope_band.1 && self.slope_band.1 <= 1.0) {
            return bad("slope_band", "must satisfy 0 <= low < high <= 1".into());
        }
        Ok(())
    }
}

/// Runs the collapse and measures it.
pub fn run_collapse(
    model: &SoilModel,
    cfg: &CollapseConfig,
    seed: u64,
) -> Result<Observables, ScenarioError> {
    cfg.validate()?;
    let (l, w, h, r) = (cfg.box_length, cfg.box_width, cfg.box_height, cfg.particle_radius);
    // The factory fills a taller region at a packing a random sequential
    // addition reaches (0.3); the soil settles into the box.
    let solid = cfg.particles as f64 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let fill_height = (solid / 0.3 / (l * w)).max(h);
    let y_margin = if cfg.periodic_width { 0.0 } else { 0.01 };
    let domain = Domain {
        min: [-0.01, -y_margin, -0.01],
        max: [l + cfg.runout_length, w + y_margin, fill_height + 0.02],
        periodic: [false, cfg.periodic_width, false],
    };
    let config = SimConfig { domain, time_step: cfg.time_step, ..SimConfig::default() };
    let mut sim = Simulation::new(config, model.laws, model.table()?)?;
    let fill = RandomFill {
        region: Region { min: [0.0, 0.0, 0.0], max: [l, w, fill_height] },
        sizes: SizeDistribution::Mono { radius: r },
        material: SOIL,
        target: FillTarget::Count(cfg.particles),
        seed,
        max_attempts: 200_000,
    };
    sim.add_particles(&fill.generate()?)?;
    sim.add_wall(Wall::plane("floor", Vec3::zeros(), Vec3::z(), WALL))?;
    sim.add_wall(Wall::plane("back", Vec3::zeros(), Vec3::x(), WALL))?;
    if !cfg.periodic_width {
        sim.add_wall(Wall::plane("side-0", Vec3::zeros(), Vec3::y(), WALL))?;
        sim.add_wall(Wall::plane("side-1", Vec3::new(0.0, w, 0.0), -Vec3::y(), WALL))?;
    }
    let lateral = match cfg.release {
        Release::Remove => sim.add_wall(Wall::plane("lateral", Vec3::new(l, 0.0, 0.0), -Vec3::x(), WALL))?,
        Release::Lift { .. } => {
            let plate = TriMesh::rectangle(0, l, [-0.01, 0.0], [w + 0.01, fill_height + 0.01]);
            sim.add_wall(Wall::mesh("lateral", plate, WALL))?
        }
    };
    let every = 200;
    let settled = cfg.settle.run_until_settled(&mut sim, every, 0.1, cfg.settle_max_time)?;
    let t_release = sim.time();
    sim.wall_mut(lateral).motion = match cfg.release {
        Release::Remove => WallMotion { removal_time: Some(t_release), ..Default::default() },
        Release::Lift { speed } => WallMotion {
            velocity: Vec3::new(0.0, 0.0, speed),
            start_time: t_release,
            removal_time: Some(t_release + (fill_height + 0.02) / speed),
            ..Default::default()
        },
    };
    let at_rest = cfg.settle.run_until_settled(
        &mut sim,
        every,
        t_release + cfg.flow_time.0,
        t_release + cfg.flow_time.1,
    )?;
    let p = sim.particles();
    let centres: Vec<[f64; 3]> = p.position.iter().map(|x| [x.x, x.y, x.z]).collect();
    let front = p.position.iter().zip(&p.radius).map(|(x, r)| x.x + r).fold(f64::NEG_INFINITY, f64::max);
    let strips = ((w / (4.0 * r)).floor() as usize).max(1);
    let profile = surface_profile(
        &centres,
        &p.radius,
        (0.0, l + cfg.runout_length),
        cfg.station_width,
        (0.0, w),
        strips,
    );
    // The block stands when the front moved less than two stations past
    // the wall: the station grid cannot resolve a slope there, and a few
    // grains dropping off a vertical face are not a heap.
    let stands = front < l + 2.0 * cfg.station_width.max(2.0 * r);
    let angle = if stands { Some(90.0) } else { slope_angle(&profile, cfg.slope_band.0, cfg.slope_band.1) };
    let inputs = serde_json::json!({ "model": model, "config": cfg });
    let mut obs = Observables::new(Provenance {
        scenario: "lateral-wall collapse".into(),
        fidelity: "custom".into(),
        seed,
        code_version: env!("CARGO_PKG_VERSION").into(),
        inputs,
    });
    obs.scalar("angle_of_repose", angle.unwrap_or(f64::NAN), "deg");
    obs.scalar("stands", if stands { 1.0 } else { 0.0 }, "");
    obs.scalar("runout_length", (front - l).max(0.0), "m");
    obs.scalar("time_to_rest", sim.time() - t_release, "s");
    obs.scalar("settled_before_release", if settled { 1.0 } else { 0.0 }, "");
    obs.scalar("at_rest_after_release", if at_rest { 1.0 } else { 0.0 }, "");
    obs.scalar("particles", p.len() as f64, "");
    obs.scalar("particles_lost", sim.removed_count() as f64, "");
    obs.profiles.insert(
        "surface".into(),
        Profile { x: profile.x, y: profile.h, x_unit: "m".into(), y_unit: "m".into() },
    );
    Ok(obs)
}
