//! The soil-bin furrow of the paper ("Verification experiment"): a furrow
//! opener with a trapezoid section driven through settled soil at 1 m/s,
//! 90 mm deep; the furrow's cross-section, width and depth at stations,
//! and the draught and vertical forces on the opener.
//!
//! Set-up. The bin is closed by planes (floor, sides, ends). The soil is
//! filled by the factory over the bin except a start zone at x < `soil_start`
//! where the opener waits, held back by a retaining plane removed when the
//! opener starts. The opener's bottom is placed `opener.depth` below the
//! settled surface level (the median height of the surface profile) and it
//! moves along +x at `opener.speed` until its tail has passed the last
//! station by `opener.overrun`; the soil then settles (`after_time`).
//!
//! Opener mesh: the paper's trapezoid (upper base 100 mm, lower base 20
//! mm, height 120 mm) is the section in the y-z plane, extruded along x by
//! `opener.length`, with a wedge nose of length `opener.nose` in front (a
//! vertical leading edge), closed at the top and the back.
//!
//! Measurements. At each station x_s the cross-section h(y) is the surface
//! profile of the particles with |x − x_s| < `section_half_window`, in
//! lateral bins one particle diameter wide, averaged over strips along x
//! (`surface.rs`); width and depth follow the paper's Fig. 10 as
//! `furrow_section.rs` defines them. Forces: the load of the particles on
//! the opener, sampled every `force_every` steps; the draught force is
//! −F_x (the pull needed), the vertical force F_z (positive: the soil
//! pushes the opener up); their steady values are the means over the
//! second half of the travel.
//!
//! Coarse graining. A preset may use particles `coarse_graining` = s times
//! the paper's 2.5 mm radius. Density, moduli, restitution and friction
//! coefficients are kept; the JKR surface energy is multiplied by s, which
//! keeps the cohesive stress (pull-off force per particle cross-section,
//! ∝ γR/R²) of the bulk unchanged (Thakur, Ooi and Ahmadian 2016); the
//! time step follows the Rayleigh step of the larger particles.

use dem_contact::{ContactLaw, Vec3};
use dem_engine::observe::SettleDetector;
use dem_engine::walls::TriMesh;
use dem_engine::{Domain, SimConfig, Simulation, Wall, WallMotion};
use serde::{Deserialize, Serialize};

use crate::checks::{bad, fill_growing, fill_sizes, radius_and_extents};
use crate::fidelity::Fidelity;
use crate::furrow_section::measure_section;
use crate::grain::add_soil;
use crate::observables::{profile, scalar, ObservableInfo, Observables, Profile, Provenance};
use crate::soil::{SoilModel, WALL};
use crate::surface::surface_profile;
use crate::ScenarioError;

/// What a run gives: the catalogue's entries ([`crate::ScenarioKind::observables`]).
pub const OBSERVABLES: &[ObservableInfo] = &[
    scalar("furrow_width_mean", "m", "furrow width (paper Fig. 10) averaged over stations"),
    scalar("furrow_depth_mean", "m", "furrow depth (paper Fig. 10) averaged over stations"),
    scalar("draught_force_mean", "N", "steady draught force on the opener"),
    scalar("vertical_force_mean", "N", "steady vertical force on the opener"),
    profile("furrow_width", "m", "m", "furrow width at stations along the bin"),
    profile("furrow_depth", "m", "m", "furrow depth at stations along the bin"),
    profile("draught_force", "s", "N", "draught force on the opener against time (a load cell's trace)"),
    profile("vertical_force", "s", "N", "vertical force on the opener against time"),
    profile(
        "section_1",
        "m",
        "m",
        "furrow cross-section: surface height across the bin at the first station",
    ),
    profile("section_2", "m", "m", "furrow cross-section at the second station"),
    profile("section_3", "m", "m", "furrow cross-section at the third station"),
];

/// The furrow opener.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OpenerConfig {
    /// Width of the section at the top (m). Paper: 0.100.
    pub top_width: f64,
    /// Width at the bottom (m). Paper: 0.020.
    pub bottom_width: f64,
    /// Height of the section (m). Paper: 0.120.
    pub height: f64,
    /// Length of the prism along the travel (m).
    pub length: f64,
    /// Length of the wedge nose ahead of the prism (m).
    pub nose: f64,
    /// Furrow depth: the bottom's depth below the settled surface (m).
    /// Paper: 0.090.
    pub depth: f64,
    /// Forward speed (m/s). Paper: 1.0.
    pub speed: f64,
    /// Distance the tail travels past the last station (m).
    pub overrun: f64,
}

/// The soil-bin set-up (SI units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FurrowConfig {
    /// Bin length along the travel, x (m).
    pub bin_length: f64,
    /// Bin width, y (m).
    pub bin_width: f64,
    /// Bin height (m).
    pub bin_height: f64,
    /// Where the soil begins along x (m); the opener waits before it.
    pub soil_start: f64,
    /// Particle radius (m).
    pub particle_radius: f64,
    /// Coarse-graining factor s (radius over the paper's 2.5 mm); the
    /// surface energy is scaled by s (module docs). 1 = none.
    pub coarse_graining: f64,
    /// Number of particles.
    pub particles: usize,
    /// The opener.
    pub opener: OpenerConfig,
    /// Stations along x where the cross-section is measured (m).
    pub stations: Vec<f64>,
    /// Half the x window of a cross-section (m).
    pub section_half_window: f64,
    /// Outer fraction of the section taken as undisturbed surface.
    pub edge_fraction: f64,
    /// Settle detector before the opener starts and after it stops.
    pub settle: SettleDetector,
    /// Longest settling before the opener starts (s).
    pub settle_max_time: f64,
    /// Settling after the opener stops (s).
    pub after_time: f64,
    /// Steps between force samples.
    pub force_every: u64,
    /// Time step (s); `None`: 20 % of the Rayleigh step.
    pub time_step: Option<f64>,
}

impl FurrowConfig {
    /// A preset.
    ///
    /// - `paper`: the 2000 × 600 × 400 mm bin, r = 2.5 mm, soil 150 mm deep
    ///   (the paper's sampling depth) = 1.53 × 10⁶ particles; stations every
    ///   0.5 m. The paper's 4.5 × 10⁵ particles of that radius would fill
    ///   the bin only about 41 mm deep, less than its 90 mm furrow, so its
    ///   count cannot be kept.
    /// - `quick`: a 0.72 × 0.32 m bin, soil about 135 mm deep, coarse grained
    ///   s = 2 (r = 5 mm, γ × 2), stations at 0.35, 0.45, 0.55 m.
    /// - `test`: a 0.36 × 0.2 m bin with a half-size opener (45 mm deep), r
    ///   = 5 mm (s = 2), for CI.
    pub fn preset(f: Fidelity) -> Self {
        let opener = OpenerConfig {
            top_width: 0.100,
            bottom_width: 0.020,
            height: 0.120,
            length: 0.060,
            nose: 0.040,
            depth: 0.090,
            speed: 1.0,
            overrun: 0.05,
        };
        let base = Self {
            bin_length: 2.0,
            bin_width: 0.6,
            bin_height: 0.4,
            soil_start: 0.15,
            particle_radius: 2.5e-3,
            coarse_graining: 1.0,
            particles: 0,
            opener,
            stations: vec![0.5, 1.0, 1.5],
            section_half_window: 0.02,
            edge_fraction: 0.15,
            settle: SettleDetector::default(),
            settle_max_time: 2.0,
            after_time: 0.15,
            force_every: 20,
            time_step: None,
        };
        let count = |c: &Self, depth: f64| {
            let v = 4.0 / 3.0 * std::f64::consts::PI * c.particle_radius.powi(3);
            (0.6 * (c.bin_length - c.soil_start) * c.bin_width * depth / v).round() as usize
        };
        let mut c = match f {
            Fidelity::Paper => base,
            Fidelity::Quick => Self {
                bin_length: 0.72,
                bin_width: 0.32,
                bin_height: 0.25,
                soil_start: 0.15,
                particle_radius: 5e-3,
                coarse_graining: 2.0,
                stations: vec![0.35, 0.45, 0.55],
                section_half_window: 0.025,
                settle_max_time: 1.0,
                ..base
            },
            Fidelity::Test => Self {
                bin_length: 0.36,
                bin_width: 0.2,
                bin_height: 0.15,
                soil_start: 0.09,
                particle_radius: 5e-3,
                coarse_graining: 2.0,
                opener: OpenerConfig {
                    top_width: 0.05,
                    bottom_width: 0.01,
                    height: 0.06,
                    length: 0.03,
                    nose: 0.02,
                    depth: 0.045,
                    speed: 1.0,
                    overrun: 0.03,
                },
                stations: vec![0.18, 0.22, 0.26],
                section_half_window: 0.02,
                settle_max_time: 0.6,
                after_time: 0.1,
                ..base
            },
        };
        let depth = match f {
            Fidelity::Paper => 0.15,
            Fidelity::Quick => 0.135,
            Fidelity::Test => 0.07,
        };
        c.particles = count(&c, depth);
        c
    }

    /// Checks the geometry; errors name the field.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let r = self.particle_radius;
        radius_and_extents(
            r,
            &[
                ("bin_length", self.bin_length),
                ("bin_width", self.bin_width),
                ("bin_height", self.bin_height),
            ],
        )?;
        if !(self.coarse_graining.is_finite() && self.coarse_graining >= 1.0) {
            return bad("coarse_graining", format!("{} must be >= 1", self.coarse_graining));
        }
        let o = &self.opener;
        for (name, v) in [
            ("opener.top_width", o.top_width),
            ("opener.bottom_width", o.bottom_width),
            ("opener.height", o.height),
            ("opener.length", o.length),
            ("opener.depth", o.depth),
            ("opener.speed", o.speed),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(name, format!("{v} must be > 0"));
            }
        }
        if !(o.nose >= 0.0 && o.overrun >= 0.0) {
            return bad("opener.nose", "nose and overrun must be >= 0".into());
        }
        if o.bottom_width > o.top_width {
            return bad(
                "opener.bottom_width",
                "must not exceed top_width (a trapezoid narrowing down)".into(),
            );
        }
        if o.depth >= o.height {
            return bad("opener.depth", format!("{} m buries the whole {} m high opener", o.depth, o.height));
        }
        if o.top_width >= self.bin_width {
            return bad(
                "opener.top_width",
                format!("{} m does not fit the {} m wide bin", o.top_width, self.bin_width),
            );
        }
        if self.soil_start < o.length + o.nose + 2.0 * r {
            return bad(
                "soil_start",
                format!(
                    "{} m leaves no room for the {} m long opener before the soil",
                    self.soil_start,
                    o.length + o.nose
                ),
            );
        }
        if self.particles == 0 {
            return bad("particles", "must be > 0".into());
        }
        let v = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
        let soil_len = self.bin_length - self.soil_start;
        let depth = self.particles as f64 * v / (0.6 * soil_len * self.bin_width);
        if depth > self.bin_height {
            return bad(
                "particles",
                format!(
                    "{} particles fill {depth:.3} m, above the {} m bin",
                    self.particles, self.bin_height
                ),
            );
        }
        if o.depth + 2.0 * r > depth {
            return bad(
                "opener.depth",
                format!(
                    "{} m is deeper than the soil ({depth:.3} m for {} particles)",
                    o.depth, self.particles
                ),
            );
        }
        if self.stations.is_empty() {
            return bad("stations", "at least one station is needed".into());
        }
        let last_ok = self.bin_length - o.overrun - 2.0 * r;
        for (i, s) in self.stations.iter().enumerate() {
            if !(s.is_finite()
                && *s > self.soil_start + o.nose + o.length
                && *s < last_ok - o.length - o.nose)
            {
                return bad(
                    &format!("stations[{i}]"),
                    format!(
                        "{s} m is outside the measurable stretch ({:.3}, {:.3}) m of the bin",
                        self.soil_start + o.nose + o.length,
                        last_ok - o.length - o.nose
                    ),
                );
            }
        }
        if !(self.edge_fraction > 0.0 && self.edge_fraction < 0.5) {
            return bad("edge_fraction", "must lie in (0, 0.5)".into());
        }
        if self.section_half_window.is_nan() || self.section_half_window <= 0.0 {
            return bad("section_half_window", "must be > 0".into());
        }
        if self.force_every == 0 {
            return bad("force_every", "must be > 0".into());
        }
        Ok(())
    }
}

/// The opener mesh with its bottom at height `bottom`, nose tip at `x_tip`,
/// centred on `y_mid`.
pub fn opener_mesh(o: &OpenerConfig, x_tip: f64, y_mid: f64, bottom: f64) -> Result<TriMesh, ScenarioError> {
    let (xt, xf, xb) = (x_tip, x_tip - o.nose, x_tip - o.nose - o.length);
    let (zb, zt) = (bottom, bottom + o.height);
    let (ht, hb) = (0.5 * o.top_width, 0.5 * o.bottom_width);
    let p = |x: f64, y: f64, z: f64| Vec3::new(x, y_mid + y, z);
    // Section corners at the front (f) and back (b) of the prism.
    let (ftl, ftr, fbl, fbr) = (p(xf, -ht, zt), p(xf, ht, zt), p(xf, -hb, zb), p(xf, hb, zb));
    let (btl, btr, bbl, bbr) = (p(xb, -ht, zt), p(xb, ht, zt), p(xb, -hb, zb), p(xb, hb, zb));
    let (nt, nb) = (p(xt, 0.0, zt), p(xt, 0.0, zb));
    let quad = |a: Vec3, b: Vec3, c: Vec3, d: Vec3| [[a, b, c], [a, c, d]];
    let mut tris: Vec<[Vec3; 3]> = Vec::new();
    tris.extend(quad(btl, bbl, fbl, ftl)); // left flank
    tris.extend(quad(btr, ftr, fbr, bbr)); // right flank
    tris.extend(quad(bbl, bbr, fbr, fbl)); // bottom
    tris.extend(quad(btl, ftl, ftr, btr)); // top
    tris.extend(quad(btl, btr, bbr, bbl)); // back
    if o.nose > 0.0 {
        tris.extend(quad(ftl, fbl, nb, nt)); // nose, left
        tris.extend(quad(ftr, nt, nb, fbr)); // nose, right
        tris.push([fbl, fbr, nb]); // nose, bottom
        tris.push([ftl, nt, ftr]); // nose, top
    } else {
        tris.extend(quad(ftl, ftr, fbr, fbl));
    }
    Ok(TriMesh::from_triangles("opener", &tris)?)
}

/// Runs the furrow and measures it.
pub fn run_furrow(model: &SoilModel, cfg: &FurrowConfig, seed: u64) -> Result<Observables, ScenarioError> {
    run_furrow_with(model, (), cfg, seed)
}

/// [`run_furrow`] with a further contact law stacked after the model's own
/// (a user's effect; `()` for none).
pub fn run_furrow_with<X: ContactLaw + Copy>(
    model: &SoilModel,
    extra: X,
    cfg: &FurrowConfig,
    seed: u64,
) -> Result<Observables, ScenarioError> {
    cfg.validate()?;
    let (l, w, h, r) = (cfg.bin_length, cfg.bin_width, cfg.bin_height, cfg.particle_radius);
    let o = &cfg.opener;
    let mut cg = model.clone();
    cg.soil_soil.surface_energy *= cfg.coarse_graining;
    cg.soil_wall.surface_energy *= cfg.coarse_graining;
    // A bridge's force is ∝ R·σ like JKR's ∝ R·γ: the same scaling rule.
    cg.laws.capillary.surface_tension *= cfg.coarse_graining;
    let soil_len = l - cfg.soil_start;
    // A clump grain fills at its bounding radius.
    let (sizes, site_r) = fill_sizes(&cg.grain, r, cg.radius_spread)?;
    let v = 4.0 / 3.0 * std::f64::consts::PI * site_r.powi(3);
    let fill_height = (cfg.particles as f64 * v / (0.3 * soil_len * w)).max(h);
    let domain = Domain {
        min: [-0.02, -0.02, -0.02],
        max: [l + 0.02, w + 0.02, 2.0 * fill_height + 0.05],
        periodic: [false; 3],
    };
    let config = SimConfig { domain, time_step: cfg.time_step, ..SimConfig::default() };
    let mut sim = Simulation::new(config, (cg.laws, extra), cg.table()?)?;
    let specs = fill_growing(
        [cfg.soil_start, 0.0, 0.0],
        [l, w],
        fill_height,
        sizes,
        cfg.particles,
        seed,
        50 * cfg.particles.max(4000),
    )?;
    add_soil(&mut sim, &cg.grain, r, &specs, seed)?;
    sim.add_wall(Wall::plane("floor", Vec3::zeros(), Vec3::z(), WALL))?;
    sim.add_wall(Wall::plane("side-0", Vec3::zeros(), Vec3::y(), WALL))?;
    sim.add_wall(Wall::plane("side-1", Vec3::new(0.0, w, 0.0), -Vec3::y(), WALL))?;
    sim.add_wall(Wall::plane("end-0", Vec3::zeros(), Vec3::x(), WALL))?;
    sim.add_wall(Wall::plane("end-1", Vec3::new(l, 0.0, 0.0), -Vec3::x(), WALL))?;
    let retainer =
        sim.add_wall(Wall::plane("retainer", Vec3::new(cfg.soil_start, 0.0, 0.0), Vec3::x(), WALL))?;
    let every = 100;
    let settled = cfg.settle.run_until_settled(&mut sim, every, 0.1, cfg.settle_max_time)?;
    // The settled level: median of the surface profile over the soil.
    let tops = |sim: &Simulation<_>, x0: f64, x1: f64| {
        let p = sim.particles();
        let c: Vec<[f64; 3]> = p.position.iter().map(|x| [x.x, x.y, x.z]).collect();
        surface_profile(&c, &p.radius, (x0, x1), 2.0 * r, (0.0, w), ((w / (4.0 * r)) as usize).max(1))
    };
    let mut levels: Vec<f64> =
        tops(&sim, cfg.soil_start + 4.0 * r, l - 4.0 * r).h.into_iter().filter(|v| v.is_finite()).collect();
    levels.sort_by(f64::total_cmp);
    let surface = levels.get(levels.len() / 2).copied().unwrap_or(0.0);
    let bottom = surface - o.depth;
    if bottom < 2.0 * r {
        return Err(ScenarioError::Config {
            field: "opener.depth".into(),
            reason: format!(
                "the settled soil is only {surface:.3} m deep, less than the furrow depth {}",
                o.depth
            ),
        });
    }
    // The opener: nose just before the soil, moving until its tail passes
    // the last station by `overrun`.
    let x_tip0 = cfg.soil_start - 1.5 * r;
    let last = cfg.stations.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let travel = last + o.overrun + o.length + o.nose - x_tip0;
    let t0 = sim.time();
    let t_stop = t0 + travel / o.speed;
    let mesh = opener_mesh(o, x_tip0, 0.5 * w, bottom)?;
    let opener = sim.add_wall(Wall::mesh("opener", mesh, WALL).with_motion(WallMotion {
        velocity: Vec3::new(o.speed, 0.0, 0.0),
        start_time: t0,
        stop_time: Some(t_stop),
        removal_time: None,
    }))?;
    sim.wall_mut(retainer).motion = WallMotion { removal_time: Some(t0), ..Default::default() };
    let mut times = Vec::new();
    let mut draught = Vec::new();
    let mut vertical = Vec::new();
    while sim.time() < t_stop {
        sim.run(cfg.force_every)?;
        let load = sim.wall_loads()[opener];
        times.push(sim.time() - t0);
        draught.push(-load.force.x);
        vertical.push(load.force.z);
    }
    let t_after = sim.time() + cfg.after_time;
    let at_rest = cfg.settle.run_until_settled(&mut sim, every, t_after, t_after + 0.5)?;
    // Steady part: the second half of the travel.
    let half = 0.5 * (t_stop - t0);
    let steady: Vec<usize> = (0..times.len()).filter(|&i| times[i] >= half).collect();
    let mean = |v: &[f64]| steady.iter().map(|&i| v[i]).sum::<f64>() / steady.len().max(1) as f64;
    let mut obs = Observables::new(Provenance {
        scenario: "soil-bin furrow".into(),
        fidelity: "custom".into(),
        seed,
        code_version: env!("CARGO_PKG_VERSION").into(),
        inputs: serde_json::json!({ "model": model, "config": cfg }),
    });
    let p = sim.particles();
    let mut widths = Vec::new();
    let mut depths = Vec::new();
    for (i, &xs) in cfg.stations.iter().enumerate() {
        // Swap x and y: stations across the bin, strips along the travel.
        let c: Vec<[f64; 3]> = p.position.iter().map(|x| [x.y, x.x, x.z]).collect();
        let (x0, x1) = (xs - cfg.section_half_window, xs + cfg.section_half_window);
        let strips = ((2.0 * cfg.section_half_window / (2.0 * r)).round() as usize).max(1);
        let prof = surface_profile(&c, &p.radius, (0.0, w), 2.0 * r, (x0, x1), strips);
        let sec = measure_section(&prof.x, &prof.h, cfg.edge_fraction);
        let (wd, dp) = sec.map_or((f64::NAN, f64::NAN), |s| (s.width, s.depth));
        widths.push(wd);
        depths.push(dp);
        obs.profiles.insert(
            format!("section_{}", i + 1),
            Profile { x: prof.x, y: prof.h, x_unit: "m".into(), y_unit: "m".into() },
        );
    }
    let finite_mean = |v: &[f64]| {
        let f: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
        if f.is_empty() {
            f64::NAN
        } else {
            f.iter().sum::<f64>() / f.len() as f64
        }
    };
    obs.scalar("furrow_width_mean", finite_mean(&widths), "m");
    obs.scalar("furrow_depth_mean", finite_mean(&depths), "m");
    obs.scalar("draught_force_mean", mean(&draught), "N");
    obs.scalar("vertical_force_mean", mean(&vertical), "N");
    obs.scalar("surface_level", surface, "m");
    obs.scalar("opener_bottom", bottom, "m");
    obs.scalar("coarse_graining", cfg.coarse_graining, "");
    obs.scalar("settled_before_opener", if settled { 1.0 } else { 0.0 }, "");
    obs.scalar("at_rest_after", if at_rest { 1.0 } else { 0.0 }, "");
    obs.scalar("particles", p.len() as f64, "");
    obs.scalar("particles_lost", sim.removed_count() as f64, "");
    obs.profiles.insert(
        "furrow_width".into(),
        Profile { x: cfg.stations.clone(), y: widths, x_unit: "m".into(), y_unit: "m".into() },
    );
    obs.profiles.insert(
        "furrow_depth".into(),
        Profile { x: cfg.stations.clone(), y: depths, x_unit: "m".into(), y_unit: "m".into() },
    );
    obs.profiles.insert(
        "draught_force".into(),
        Profile { x: times.clone(), y: draught, x_unit: "s".into(), y_unit: "N".into() },
    );
    obs.profiles.insert(
        "vertical_force".into(),
        Profile { x: times, y: vertical, x_unit: "s".into(), y_unit: "N".into() },
    );
    Ok(obs)
}
