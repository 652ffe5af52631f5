//! The lateral-wall collapse test of the paper ("Soil angle of repose").
//!
//! A PMMA box (130 × 100 × 100 mm in the paper) is filled by a factory, the
//! soil settles until it is at rest, one lateral wall (at x = box length) is
//! removed at once or lifted at a set speed, the soil flows out onto the
//! floor and comes to rest; the angle of repose is the slope of its free
//! surface (method in `surface.rs`), 90° when the block stands: its front
//! moved less than two profile stations (10 mm by default) past the wall,
//! or it ends in a vertical face with its top intact up to the wall (a
//! block that slid without slumping), or its face is too steep to hold
//! three stations of slope. The flow ends when the kinetic energy says
//! rest or the measured shape (surface heights, angle, verdict) stopped
//! changing over a window.

use dem_contact::{ContactLaw, Vec3};
use dem_engine::observe::SettleDetector;
use dem_engine::walls::TriMesh;
use dem_engine::{Domain, SimConfig, Simulation, SymmetryPlane, Wall, WallMotion};
use serde::{Deserialize, Serialize};

use crate::checks::{bad, fill_growing, fill_sizes, radius_and_extents, settle_detector};
use crate::fidelity::Fidelity;
use crate::grain::add_soil;
use crate::observables::{profile, scalar, ObservableInfo, Observables, Profile, Provenance};
use crate::repose_angle::{read_angles, slope_angle, AngleDefinition, AngleRules};
use crate::soil::{SoilModel, MIRROR, SCALED_SIDE, WALL};
use crate::surface::{ends_in_a_face, mean_change, surface_profile, top_intact_to, SurfaceProfile};
use crate::ScenarioError;

/// What a run gives: the catalogue's entries ([`crate::ScenarioKind::observables`]).
pub const OBSERVABLES: &[ObservableInfo] = &[
    scalar(
        "angle_of_repose",
        "deg",
        "slope of the heap left by the collapse, read by the experiment's angle_definition",
    ),
    scalar(
        "angle_line_fit",
        "deg",
        "the slope's least-squares line between 20 % and 80 % of the peak height",
    ),
    scalar("angle_face", "deg", "the steepest coherent segment of the surface (the inclined face)"),
    scalar("angle_top_to_toe", "deg", "the line from the crest to the toe"),
    scalar("runout_length", "m", "how far the soil flowed beyond the box"),
    profile("surface", "m", "m", "heap surface height h(x) from the open side's far wall"),
];

/// How the lateral wall goes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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

/// The collapse set-up (SI units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
    /// The side wall at y = `box_width` is a symmetry plane (frictionless,
    /// no rolling resistance, no cohesion: [`crate::soil::MIRROR`]), so the
    /// box is one half of a box twice as wide with its real side wall at
    /// y = 0. Not with `periodic_width`. Default: false (and then not
    /// written, so the cache keys of configs without it are unchanged).
    #[serde(default, skip_serializing_if = "is_false")]
    pub mirror_far_side: bool,
    /// The far side (y = `box_width`) is the engine's plane of mirror
    /// symmetry ([`dem_engine::SymmetryPlane`]): the run is the half of a
    /// slice `2 · box_width` wide between its real side wall at y = 0 and
    /// that wall's mirror, and the grains near the plane touch the images
    /// of their neighbours (friction, rolling resistance, cohesion) where
    /// `mirror_far_side`'s wall has none. Not with `periodic_width` or
    /// `mirror_far_side`; `represented_width` then scales the side wall by
    /// the whole width, `2 · box_width`. No preset uses it: in a symmetric
    /// packing a grain reaches another's image only by overlapping that
    /// grain more, so the plane acts as a frictionless (cohesive) slip
    /// plane, and the half of the 50 mm cohesive slice read 3-4° low
    /// (`docs/explanations/collapse-fidelity.md`). Default: false (and then not
    /// written, so the cache keys of configs without it are unchanged).
    #[serde(default, skip_serializing_if = "is_false")]
    pub symmetry_plane: bool,
    /// The box, with real side walls at y = 0 and y = `box_width`, is a
    /// slice that stands for a box this wide (m): the side walls' soil-wall
    /// static and rolling friction are scaled by `box_width /
    /// represented_width` ([`crate::soil::SCALED_SIDE`]), so that the wall
    /// shear per unit width of the heap, the sum over both walls of μ_w
    /// times the wall's normal stress over the width, is the wider box's.
    /// Not with `periodic_width` or `mirror_far_side`; at least
    /// `box_width`. The `quick` preset: a 50 mm slice for the paper's
    /// 100 mm box. Default: `None` (the side walls are the walls
    /// themselves; not written, so the cache keys of configs without it are
    /// unchanged).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub represented_width: Option<f64>,
    /// Particle radius (m).
    pub particle_radius: f64,
    /// Number of particles.
    pub particles: usize,
    /// Floor length beyond the lateral wall (m).
    pub runout_length: f64,
    /// How the lateral wall goes.
    pub release: Release,
    /// Settle detector before and after the release (presets: the
    /// default, 1e-10 J a particle; `quick` 1e-9 J, a mean speed of about
    /// 4 mm/s: on a cohesive heap the packing is down in 0.11 s and then
    /// creeps for 0.4 s more before reaching 1e-10 J, and after the release
    /// the heap has its shape at about 0.85 s and then jitters for another
    /// second, its angle wandering within 1.6° without a trend; the angle
    /// agrees with `paper` at half the cost).
    pub settle: SettleDetector,
    /// Longest settling before the release (s).
    pub settle_max_time: f64,
    /// Shortest and longest flow time after the release (s).
    pub flow_time: (f64, f64),
    /// The heap is also at rest when its measured shape stopped changing
    /// over `rest_window` (s): the mean absolute change of the surface
    /// heights over the occupied stations and the move of the front (the
    /// farthest grain) are below `rest_tolerance` (m), the angle moved less
    /// than `rest_angle_tolerance` (°) and the verdict (heap or standing
    /// block) is unchanged. The kinetic-energy detector alone waits for
    /// every grain: cohesive heaps keep a few grains jittering (about
    /// 2 mm/s) long after their shape is fixed. Presets: 0.1 s.
    pub rest_window: f64,
    /// See `rest_window` (m). Presets: 0.25 mm (a tenth of a radius).
    pub rest_tolerance: f64,
    /// See `rest_window` (°). Presets, and when a file omits it: 0.2°.
    #[serde(default = "default_rest_angle_tolerance")]
    pub rest_angle_tolerance: f64,
    /// Station width of the surface profile (m).
    pub station_width: f64,
    /// Band of the maximum height over which the slope is fitted (the
    /// line-fit definition; presets: 20 % to 80 %).
    pub slope_band: (f64, f64),
    /// Which reading of the surface is `angle_of_repose`
    /// ([`AngleDefinition`]: `line_fit`, `face`, `top_to_toe`); every
    /// reading is reported as its own observable whatever this says.
    /// Default: `line_fit` (and then not written, so the cache keys of
    /// configs without it are unchanged).
    #[serde(default, skip_serializing_if = "AngleDefinition::is_default")]
    pub angle_definition: AngleDefinition,
    /// The parameters of the face and top-to-toe readings. Default:
    /// [`AngleRules::default`] (not written when default).
    #[serde(default, skip_serializing_if = "AngleRules::is_default")]
    pub angle_rules: AngleRules,
    /// Time step (s); `None`: `rayleigh_fraction` of the Rayleigh step.
    pub time_step: Option<f64>,
    /// Fraction of the Rayleigh step used when `time_step` is `None`, in
    /// (0, 0.4] (0.4 is the engine's stability limit). Presets, and when a
    /// file omits it: 0.2 (the paper's 20 %).
    #[serde(default = "default_rayleigh_fraction")]
    pub rayleigh_fraction: f64,
}

fn default_rayleigh_fraction() -> f64 {
    0.2
}

fn is_false(b: &bool) -> bool {
    !*b
}

fn default_rest_angle_tolerance() -> f64 {
    0.2
}

impl CollapseConfig {
    /// A preset.
    pub fn preset(f: Fidelity) -> Self {
        let paper = Self {
            box_length: 0.13,
            box_width: 0.10,
            box_height: 0.10,
            periodic_width: false,
            mirror_far_side: false,
            symmetry_plane: false,
            represented_width: None,
            particle_radius: 2.5e-3,
            particles: 8000,
            runout_length: 0.15,
            release: Release::Remove,
            settle: SettleDetector::default(),
            settle_max_time: 2.0,
            flow_time: (0.2, 3.0),
            rest_window: 0.1,
            rest_tolerance: 0.25e-3,
            rest_angle_tolerance: default_rest_angle_tolerance(),
            station_width: 5e-3,
            slope_band: (0.2, 0.8),
            angle_definition: AngleDefinition::default(),
            angle_rules: AngleRules::default(),
            time_step: None,
            rayleigh_fraction: default_rayleigh_fraction(),
        };
        match f {
            Fidelity::Paper => paper,
            Fidelity::Quick => Self {
                box_width: 0.05,
                represented_width: Some(0.10),
                particles: 4000,
                settle: SettleDetector { kinetic_energy_per_particle: 1e-9, ..SettleDetector::default() },
                ..paper
            },
            Fidelity::Test => Self {
                box_length: 0.05,
                box_width: 0.025,
                box_height: 0.05,
                periodic_width: true,
                particles: 375,
                runout_length: 0.06,
                settle_max_time: 1.0,
                flow_time: (0.2, 1.0),
                ..paper
            },
        }
    }

    /// Checks the geometry; errors name the field.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let r = self.particle_radius;
        radius_and_extents(
            r,
            &[
                ("box_length", self.box_length),
                ("box_width", self.box_width),
                ("box_height", self.box_height),
            ],
        )?;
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
        if !(self.flow_time.0 >= 0.0 && self.flow_time.0 <= self.flow_time.1) {
            return bad("flow_time", "must satisfy 0 <= shortest <= longest".into());
        }
        if !(self.rest_window > 0.0 && self.rest_tolerance > 0.0) {
            return bad("rest_window", "rest_window and rest_tolerance must be > 0".into());
        }
        settle_detector("settle", &self.settle)?;
        if self.mirror_far_side && self.periodic_width {
            return bad("mirror_far_side", "a periodic width has no side walls to mirror".into());
        }
        if self.symmetry_plane && (self.periodic_width || self.mirror_far_side) {
            return bad(
                "symmetry_plane",
                "the far side is either a plane of symmetry or periodic or a mirror wall, not two of them"
                    .into(),
            );
        }
        if let Some(rw) = self.represented_width {
            if self.periodic_width || self.mirror_far_side {
                return bad(
                    "represented_width",
                    "needs real side walls on both sides (not periodic_width, not mirror_far_side)".into(),
                );
            }
            let whole = self.slice_width();
            if !(rw.is_finite() && rw >= whole) {
                return bad(
                    "represented_width",
                    format!("{rw} must be at least the slice's width ({whole})"),
                );
            }
        }
        if !(self.rest_angle_tolerance.is_finite() && self.rest_angle_tolerance > 0.0) {
            return bad("rest_angle_tolerance", format!("{} must be > 0", self.rest_angle_tolerance));
        }
        if let Release::Lift { speed } = self.release {
            if !(speed.is_finite() && speed > 0.0) {
                return bad("release.speed", format!("{speed} must be > 0"));
            }
        }
        if !(self.rayleigh_fraction > 0.0 && self.rayleigh_fraction <= 0.4) {
            return bad(
                "rayleigh_fraction",
                format!("{} must lie in (0, 0.4] (0.4: the stability limit)", self.rayleigh_fraction),
            );
        }
        if !(0.0 <= self.slope_band.0 && self.slope_band.0 < self.slope_band.1 && self.slope_band.1 <= 1.0) {
            return bad("slope_band", "must satisfy 0 <= low < high <= 1".into());
        }
        if let Err((field, reason)) = self.angle_rules.validate() {
            return bad(&format!("angle_rules.{field}"), reason);
        }
        Ok(())
    }

    /// The width of the slice the run stands for (m): `box_width`, twice
    /// that with a [`Self::symmetry_plane`].
    pub fn slice_width(&self) -> f64 {
        if self.symmetry_plane {
            2.0 * self.box_width
        } else {
            self.box_width
        }
    }
}

/// What the surface shows: a heap with its slope angle (°), or a block
/// that stands.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Verdict {
    Heap(f64),
    Stands,
    /// Neither: too few slope stations and a front far out (a cohesive
    /// slab that broke off); the angle is reported missing (NaN).
    Unmeasured,
}

/// The measured angle after the release, at every rest-test window and at
/// the end: 90° while the block stands, missing (NaN) when unmeasured. It
/// shows whether a heap that ran to the longest flow time was still
/// changing.
#[derive(Default)]
struct AngleHistory {
    time: Vec<f64>,
    angle: Vec<f64>,
}

impl AngleHistory {
    fn push(&mut self, t: f64, v: Verdict) {
        self.time.push(t);
        self.angle.push(match v {
            Verdict::Heap(a) => a,
            Verdict::Stands => 90.0,
            Verdict::Unmeasured => f64::NAN,
        });
    }
}

/// Reads a surface profile and the front (the farthest particle's edge).
///
/// The block stands when the front moved less than two stations past the
/// wall: the station grid cannot resolve a slope there, and a few grains
/// dropping off a vertical face are not a heap. It also stands when it slid
/// forward without slumping: its profile ends in a vertical face before it
/// reaches the slope band's lower edge and its top is intact up to the
/// wall. A mass that lost its top before the wall slumped, and its surface
/// is measured as a heap even if the slid part ends in a face. A slope too
/// steep to hold three stations in the band is steeper than the band can
/// measure: by the paper's convention (its Tables 3 and 6) that is a
/// standing block too, when the front is near the wall; with the front
/// further out the angle is missing.
fn verdict(cfg: &CollapseConfig, profile: &SurfaceProfile, front: f64, r: f64) -> Verdict {
    let l = cfg.box_length;
    let two_stations = 2.0 * cfg.station_width.max(2.0 * r);
    let slid_intact =
        ends_in_a_face(profile, cfg.slope_band.0, l) && top_intact_to(profile, cfg.slope_band.1, l);
    if front < l + two_stations || slid_intact {
        return Verdict::Stands;
    }
    match slope_angle(profile, cfg.slope_band.0, cfg.slope_band.1, l) {
        Some(a) => Verdict::Heap(a),
        None if front < l + 2.5 * two_stations => Verdict::Stands,
        None => Verdict::Unmeasured,
    }
}

/// Why the flow phase ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum RestReason {
    /// The longest flow time ran out.
    None,
    /// The settle detector's kinetic-energy threshold.
    KineticEnergy,
    /// The surface profile and front stopped moving.
    ShapeFrozen,
}

impl RestReason {
    /// As an observable: 0 not at rest, 1 by kinetic energy, 2 by shape.
    fn code(self) -> f64 {
        match self {
            RestReason::None => 0.0,
            RestReason::KineticEnergy => 1.0,
            RestReason::ShapeFrozen => 2.0,
        }
    }
}

/// Runs the collapse and measures it.
pub fn run_collapse(
    model: &SoilModel,
    cfg: &CollapseConfig,
    seed: u64,
) -> Result<Observables, ScenarioError> {
    run_collapse_with(model, (), cfg, seed)
}

/// [`run_collapse`] with a further contact law stacked after the model's
/// own (a user's effect; `()` for none).
pub fn run_collapse_with<X: ContactLaw + Copy>(
    model: &SoilModel,
    extra: X,
    cfg: &CollapseConfig,
    seed: u64,
) -> Result<Observables, ScenarioError> {
    cfg.validate()?;
    let (l, w, h, r) = (cfg.box_length, cfg.box_width, cfg.box_height, cfg.particle_radius);
    // The factory fills a taller region at a packing a random sequential
    // addition reaches (0.3); the soil settles into the box.
    // A clump grain fills at its bounding radius.
    let (sizes, site_r) = fill_sizes(&model.grain, r, model.radius_spread)?;
    let solid = cfg.particles as f64 * 4.0 / 3.0 * std::f64::consts::PI * site_r.powi(3);
    let fill_height = (solid / 0.3 / (l * w)).max(h);
    let y_margin = if cfg.periodic_width { 0.0 } else { 0.01 };
    let domain = Domain {
        min: [-0.01, -y_margin, -0.01],
        max: [l + cfg.runout_length, w + y_margin, 2.0 * fill_height + 0.02],
        periodic: [false, cfg.periodic_width, false],
    };
    let config = SimConfig {
        domain,
        time_step: cfg.time_step,
        rayleigh_fraction: cfg.rayleigh_fraction,
        symmetry: cfg.symmetry_plane.then_some(SymmetryPlane { axis: 1, position: w }),
        ..SimConfig::default()
    };
    let (table, side) = match cfg.represented_width {
        Some(rw) => (model.table_with_side_walls(cfg.slice_width() / rw)?, SCALED_SIDE),
        None => (model.table()?, WALL),
    };
    let mut sim = Simulation::new(config, (model.laws, extra), table)?;
    let specs = fill_growing([0.0; 3], [l, w], fill_height, sizes, cfg.particles, seed, 200_000)?;
    add_soil(&mut sim, &model.grain, r, &specs, seed)?;
    sim.add_wall(Wall::plane("floor", Vec3::zeros(), Vec3::z(), WALL))?;
    sim.add_wall(Wall::plane("back", Vec3::zeros(), Vec3::x(), WALL))?;
    if !cfg.periodic_width {
        sim.add_wall(Wall::plane("side-0", Vec3::zeros(), Vec3::y(), side))?;
        if !cfg.symmetry_plane {
            let far = if cfg.mirror_far_side { MIRROR } else { side };
            sim.add_wall(Wall::plane("side-1", Vec3::new(0.0, w, 0.0), -Vec3::y(), far))?;
        }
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
    let strips = ((w / (4.0 * r)).floor() as usize).max(1);
    let measure = |sim: &Simulation<_>| {
        let p = sim.particles();
        let centres: Vec<[f64; 3]> = p.position.iter().map(|x| [x.x, x.y, x.z]).collect();
        let front = p.position.iter().zip(&p.radius).map(|(x, r)| x.x + r).fold(f64::NEG_INFINITY, f64::max);
        let profile = surface_profile(
            &centres,
            &p.radius,
            (0.0, l + cfg.runout_length),
            cfg.station_width,
            (0.0, w),
            strips,
        );
        (front, profile)
    };
    // Flow until the kinetic energy says rest, or the measured shape stops
    // changing over a window, or the longest flow time.
    let window_steps = ((cfg.rest_window / sim.time_step()).ceil() as u64).max(every);
    let mut last = measure(&sim);
    let mut last_verdict = verdict(cfg, &last.1, last.0, r);
    let mut last_time = sim.time();
    let mut rest = RestReason::None;
    let mut history = AngleHistory::default();
    history.push(sim.time() - t_release, last_verdict);
    while sim.time() < t_release + cfg.flow_time.1 {
        sim.run(every)?;
        let elapsed = sim.time() - t_release;
        if elapsed >= cfg.flow_time.0 && cfg.settle.is_settled(&sim) {
            rest = RestReason::KineticEnergy;
            break;
        }
        if sim.step_count() % window_steps < every {
            let now = measure(&sim);
            let now_verdict = verdict(cfg, &now.1, now.0, r);
            history.push(elapsed, now_verdict);
            let same = match (now_verdict, last_verdict) {
                (Verdict::Stands, Verdict::Stands) | (Verdict::Unmeasured, Verdict::Unmeasured) => true,
                (Verdict::Heap(a), Verdict::Heap(b)) => (a - b).abs() < cfg.rest_angle_tolerance,
                _ => false,
            };
            let spanned = sim.time() - last_time >= cfg.rest_window * 0.999;
            if elapsed >= cfg.flow_time.0
                && spanned
                && same
                && mean_change(&now.1, &last.1) < cfg.rest_tolerance
                && (now.0 - last.0).abs() < cfg.rest_tolerance
            {
                rest = RestReason::ShapeFrozen;
                break;
            }
            last = now;
            last_verdict = now_verdict;
            last_time = sim.time();
        }
    }
    let p = sim.particles();
    let (front, profile) = measure(&sim);
    let v = verdict(cfg, &profile, front, r);
    let stands = v == Verdict::Stands;
    // Every definition reads the same final profile; a standing block is
    // 90° by each (the paper's convention), and a heap that a definition
    // cannot read is missing by that definition only.
    let readings = read_angles(&profile, cfg.slope_band, &cfg.angle_rules, l);
    let angle_by = |d: AngleDefinition| match (stands, readings.get(d)) {
        (true, _) => 90.0,
        (false, Some(r)) => r.angle_deg,
        (false, None) => f64::NAN,
    };
    let angle = angle_by(cfg.angle_definition);
    let inputs = serde_json::json!({ "model": model, "config": cfg });
    let mut obs = Observables::new(Provenance {
        scenario: "lateral-wall collapse".into(),
        fidelity: "custom".into(),
        seed,
        code_version: env!("CARGO_PKG_VERSION").into(),
        inputs,
    });
    obs.scalar("angle_of_repose", angle, "deg");
    for d in AngleDefinition::ALL {
        obs.scalar(d.observable(), angle_by(d), "deg");
    }
    obs.scalar("stands", if stands { 1.0 } else { 0.0 }, "");
    obs.scalar("runout_length", (front - l).max(0.0), "m");
    obs.scalar("time_to_rest", sim.time() - t_release, "s");
    obs.scalar("settled_before_release", if settled { 1.0 } else { 0.0 }, "");
    obs.scalar("at_rest_after_release", rest.code(), "");
    obs.scalar("particles", p.len() as f64, "");
    obs.scalar("particles_lost", sim.removed_count() as f64, "");
    history.push(sim.time() - t_release, v);
    obs.profiles.insert(
        "angle_history".into(),
        Profile { x: history.time, y: history.angle, x_unit: "s".into(), y_unit: "deg".into() },
    );
    for d in AngleDefinition::ALL {
        if let (false, Some(r)) = (stands, readings.get(d)) {
            obs.profiles.insert(
                format!("{}_line", d.observable()),
                Profile {
                    x: vec![r.from.0, r.to.0],
                    y: vec![r.from.1, r.to.1],
                    x_unit: "m".into(),
                    y_unit: "m".into(),
                },
            );
        }
    }
    obs.profiles.insert(
        "surface".into(),
        Profile { x: profile.x, y: profile.h, x_unit: "m".into(), y_unit: "m".into() },
    );
    Ok(obs)
}
