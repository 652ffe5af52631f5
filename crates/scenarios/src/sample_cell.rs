//! The cylindrical sample cell that the direct shear, the confined
//! compression and the wall friction tests share: two rings (triangle-mesh
//! prisms meeting at mid-height without a gap) on a floor plane, or one
//! ring standing just above it (the wall friction test's, whose floor is
//! the plate under test), filled by the factory and settled under gravity,
//! and a lid plane held at a normal stress by a servo.
//!
//! Preparation: the factory fills a square prism around the rings at a
//! packing of 0.3 and the particles outside the circle are left out; the
//! soil settles; the lid comes down to the highest particle top. The servo
//! moves the lid by `v = v_max · clamp(e + ∫e dt / T_i, −1, 1)`,
//! `e = (σ − σ_target) / σ_target`, each control step (a plane displaced in
//! place, so it carries no velocity into the contact damping; without an
//! integral time `T_i` the law is proportional, as in the presets); a hold
//! ends once the stress has stayed within the tolerance of the target for
//! [`STEADY_STEPS`] control steps.

use std::borrow::Cow;

use dem_contact::{ContactLaw, Material, PairCoefficients, Vec3};
use dem_engine::insertion::{FillTarget, RandomFill};
use dem_engine::observe::SettleDetector;
use dem_engine::walls::{TriMesh, WallShape};
use dem_engine::{Domain, Region, SimConfig, Simulation, Wall};

use serde::{Deserialize, Serialize};

use crate::checks::{bad, fill_sizes};
use crate::grain::add_soil;
use crate::soil::{SoilModel, SOIL, WALL};
use crate::ScenarioError;

/// Control steps within the tolerance that end a hold.
pub(crate) const STEADY_STEPS: usize = 20;

/// The cell's geometry and how its sample is prepared (SI units).
pub(crate) struct Cell {
    /// Inner diameter (m).
    pub diameter: f64,
    /// Sample height, both rings together (m).
    pub height: f64,
    /// Sides of the polygon approximating each ring.
    pub facets: usize,
    /// Particle radius (m).
    pub particle_radius: f64,
    /// Particles in the sample.
    pub particles: usize,
    /// Room left along +x for the lower ring to move into (m).
    pub travel: f64,
    /// The rings around the sample.
    pub rings: Rings,
    /// Settle detector after filling.
    pub settle: SettleDetector,
    /// Longest settling after filling (s).
    pub settle_max_time: f64,
    /// Time step (s); `None`: 20 % of the Rayleigh step.
    pub time_step: Option<f64>,
}

/// The rings around a cell's sample.
#[derive(Clone, Copy)]
pub(crate) enum Rings {
    /// Two rings meeting at mid-height without a gap, the lower one
    /// reaching just below the floor (the shear box, the oedometer).
    Split,
    /// One ring over the whole height, its lower edge `gap` (m) above the
    /// floor, so that the floor can slide under the sample without
    /// touching the ring (the wall friction tester).
    Single {
        /// Height of the ring's lower edge above the floor (m).
        gap: f64,
    },
}

/// A prepared sample and the indices of its walls.
pub(crate) struct Sample<L: ContactLaw> {
    pub sim: Simulation<L>,
    pub floor: usize,
    /// The lower ring ([`Rings::Split`] only).
    pub lower: Option<usize>,
    pub upper: usize,
    pub lid: usize,
    /// Whether the model's cohesion is still to be switched on once the
    /// sample is consolidated (see [`switch_on`]).
    pub cohesion_pending: bool,
}

/// How the lid follows a target stress.
#[derive(Clone, Copy)]
pub(crate) struct Servo {
    /// Largest lid speed (m/s).
    pub speed: f64,
    /// Relative stress error that counts as on target.
    pub tolerance: f64,
    /// Steps between servo updates.
    pub control_every: u64,
    /// Integral time (s) of the PI law; `None`: proportional only.
    integral_time: Option<f64>,
    /// The integral term's state (the relative error integrated over time,
    /// over the integral time).
    integral: f64,
}

/// The end of a hold at a target stress.
pub(crate) struct Hold {
    /// The stress stayed on target for [`STEADY_STEPS`] control steps.
    pub reached: bool,
    /// Mean lid height over those control steps (m; over the last control
    /// steps on target, or the last height, when not reached).
    pub height: f64,
}

/// Checks a cell's geometry and particle count (errors name the field;
/// `what` names the cell in the message: "box", "ring").
pub(crate) fn check_cell(
    r: f64,
    diameter: f64,
    height: f64,
    facets: usize,
    particles: usize,
    what: &str,
) -> Result<(), ScenarioError> {
    if !(r.is_finite() && r > 0.0) {
        return bad("particle_radius", format!("{r} must be > 0"));
    }
    if !(diameter.is_finite() && diameter > 4.0 * r) {
        return bad("diameter", format!("{diameter} m must exceed two particle diameters"));
    }
    if !(height.is_finite() && height > 4.0 * r) {
        return bad("height", format!("{height} m must exceed two particle diameters"));
    }
    if facets < 8 {
        return bad("facets", "at least 8 sides are needed".into());
    }
    let v = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let cap = 0.64 * std::f64::consts::PI * 0.25 * diameter.powi(2) * height / v;
    if particles == 0 || particles as f64 > cap {
        return bad("particles", format!("{particles} must lie in 1..{cap:.0} for the {what}"));
    }
    Ok(())
}

/// The model as the cell sees it: its walls (rings, floor, lid) in
/// `material`, the soil-wall coefficients the model's own; `None`: the
/// model's wall material.
pub(crate) fn in_cell(model: &SoilModel, material: Option<Material>) -> Cow<'_, SoilModel> {
    match material {
        Some(wall) => Cow::Owned(SoilModel { wall, ..model.clone() }),
        None => Cow::Borrowed(model),
    }
}

/// Checks a cell material given in a config (`field` names it).
pub(crate) fn check_material(field: &str, material: &Option<Material>) -> Result<(), ScenarioError> {
    match material {
        Some(m) => m.validate().or_else(|e| bad(field, e.to_string())),
        None => Ok(()),
    }
}

/// A ring of `n` flat facets, inner radius `radius` at the vertices, from
/// z0 to z1, centred on the z axis.
fn ring(radius: f64, z0: f64, z1: f64, n: usize) -> Result<TriMesh, ScenarioError> {
    let p = |k: usize, z: f64| {
        let a = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
        Vec3::new(radius * a.cos(), radius * a.sin(), z)
    };
    let mut tris = Vec::with_capacity(2 * n);
    for k in 0..n {
        let (a0, a1, b0, b1) = (p(k, z0), p(k + 1, z0), p(k, z1), p(k + 1, z1));
        tris.push([a0, a1, b1]);
        tris.push([a0, b1, b0]);
    }
    Ok(TriMesh::from_triangles("ring", &tris)?)
}

/// Fills and settles a sample of `model` (with a further law `extra`
/// stacked after the model's own) and seats the lid on it. With `from` other
/// than [`CohesionFrom::Fill`] and a cohesive model, the sample is prepared
/// without surface energy; [`CohesionFrom::Settled`] switches it on here.
pub(crate) fn prepare<X: ContactLaw + Copy>(
    model: &SoilModel,
    extra: X,
    cell: &Cell,
    from: CohesionFrom,
    seed: u64,
) -> Result<Sample<(dem_contact::HertzMindlinJkr, X)>, ScenarioError> {
    let (rad, h, r) = (0.5 * cell.diameter, cell.height, cell.particle_radius);
    // A clump grain fills at its bounding radius.
    let (sizes, site_r) = fill_sizes(&model.grain, r, model.radius_spread)?;
    let v = 4.0 / 3.0 * std::f64::consts::PI * site_r.powi(3);
    // Fill a square prism around the cylinder at a packing of 0.3 and keep
    // the particles inside the circle.
    let in_box = (cell.particles as f64 * 4.0 / std::f64::consts::PI).ceil() as usize;
    let fill_h = (in_box as f64 * v / (0.3 * cell.diameter * cell.diameter)).max(2.0 * h);
    let top = fill_h + 0.01;
    let margin = cell.travel + 0.01;
    let domain = Domain {
        min: [-rad - 0.01, -rad - 0.01, -0.01],
        max: [rad + margin, rad + 0.01, top + 0.01],
        periodic: [false; 3],
    };
    let config = SimConfig { domain, time_step: cell.time_step, ..SimConfig::default() };
    // Nothing to switch on without surface energy: the run is the fill's.
    let cohesive = model.soil_soil.surface_energy > 0.0 || model.soil_wall.surface_energy > 0.0;
    let from = if cohesive { from } else { CohesionFrom::Fill };
    let table = if from == CohesionFrom::Fill {
        model.table()?
    } else {
        // Prepared dry: no surface energy until it is switched on.
        SoilModel {
            soil_soil: PairCoefficients { surface_energy: 0.0, ..model.soil_soil },
            soil_wall: PairCoefficients { surface_energy: 0.0, ..model.soil_wall },
            ..model.clone()
        }
        .table()?
    };
    let mut sim = Simulation::new(config, (model.laws, extra), table)?;
    let fill = RandomFill {
        region: Region { min: [-rad, -rad, 0.0], max: [rad, rad, fill_h] },
        sizes,
        material: SOIL,
        target: FillTarget::Count(in_box),
        seed,
        max_attempts: 400_000,
    };
    let mut specs = fill.generate()?;
    specs.retain(|s| s.position.x.hypot(s.position.y) <= rad - 1.05 * site_r);
    specs.truncate(cell.particles);
    add_soil(&mut sim, &model.grain, r, &specs, seed)?;
    let floor = sim.add_wall(Wall::plane("floor", Vec3::zeros(), Vec3::z(), WALL))?;
    let (lower, upper) = match cell.rings {
        Rings::Split => {
            let lower =
                sim.add_wall(Wall::mesh("lower ring", ring(rad, -0.002, 0.5 * h, cell.facets)?, WALL))?;
            (
                Some(lower),
                sim.add_wall(Wall::mesh("upper ring", ring(rad, 0.5 * h, top, cell.facets)?, WALL))?,
            )
        }
        Rings::Single { gap } => {
            (None, sim.add_wall(Wall::mesh("ring", ring(rad, gap, top, cell.facets)?, WALL))?)
        }
    };
    let lid = sim.add_wall(Wall::plane("lid", Vec3::new(0.0, 0.0, top), -Vec3::z(), WALL))?;
    cell.settle.run_until_settled(&mut sim, 100, 0.05, cell.settle_max_time)?;
    if from == CohesionFrom::Settled {
        switch_on(&mut sim, model)?;
    }
    // Bring the lid down to the highest particle top.
    let p = sim.particles();
    let z_top = p.position.iter().zip(&p.radius).map(|(x, r)| x.z + r).fold(0.0, f64::max);
    set_lid(&mut sim, lid, z_top + 0.1 * r);
    Ok(Sample { sim, floor, lower, upper, lid, cohesion_pending: from == CohesionFrom::Consolidated })
}

/// Gives the soil-soil and soil-wall pairs the model's coefficients (its
/// surface energy included).
pub(crate) fn switch_on<L: ContactLaw>(
    sim: &mut Simulation<L>,
    model: &SoilModel,
) -> Result<(), ScenarioError> {
    sim.set_pair(SOIL, SOIL, model.soil_soil)?;
    sim.set_pair(SOIL, WALL, model.soil_wall)?;
    Ok(())
}

/// The height of the lid plane (m).
pub(crate) fn lid_height<L: ContactLaw>(sim: &Simulation<L>, lid: usize) -> f64 {
    match &sim.walls()[lid].shape {
        WallShape::Plane(p) => p.point.z,
        WallShape::Mesh(_) => unreachable!("the lid is a plane"),
    }
}

fn set_lid<L: ContactLaw>(sim: &mut Simulation<L>, lid: usize, z: f64) {
    if let WallShape::Plane(p) = &mut sim.wall_mut(lid).shape {
        p.point.z = z;
    }
}

impl Servo {
    /// A servo at rest (no integral yet).
    pub(crate) fn new(speed: f64, tolerance: f64, control_every: u64, integral_time: Option<f64>) -> Self {
        Self { speed, tolerance, control_every, integral_time, integral: 0.0 }
    }

    /// One control update after `control_every` steps: reads the lid's
    /// normal stress over `area`, moves the lid toward `target` (at
    /// `speed · clamp(e + I, −1, 1)`, `e` the relative error, `I` its
    /// integral over the integral time, zero without one) and returns the
    /// stress read.
    pub(crate) fn update<L: ContactLaw>(
        &mut self,
        sim: &mut Simulation<L>,
        lid: usize,
        area: f64,
        target: f64,
    ) -> f64 {
        let dt = sim.time_step() * self.control_every as f64;
        let sigma = sim.wall_loads()[lid].force.z.abs() / area;
        let e = (sigma - target) / target;
        let mut u = e + self.integral;
        if let Some(ti) = self.integral_time {
            // Conditional integration: the integral grows only while the
            // lid is not at its largest speed (no wind-up).
            if u.abs() < 1.0 {
                self.integral += e * dt / ti;
                u = e + self.integral;
            }
        }
        let u = u.clamp(-1.0, 1.0);
        let z = lid_height(sim, lid) + self.speed * u * dt;
        set_lid(sim, lid, z);
        sigma
    }

    /// Runs and servos until the stress over `area` has stayed within the
    /// tolerance of `target` for [`STEADY_STEPS`] control steps, or for at
    /// most `max_time`.
    pub(crate) fn hold<L: ContactLaw>(
        &mut self,
        sim: &mut Simulation<L>,
        lid: usize,
        area: f64,
        target: f64,
        max_time: f64,
    ) -> Result<Hold, ScenarioError> {
        let t_end = sim.time() + max_time;
        let (mut steady, mut sum) = (0, 0.0);
        while sim.time() < t_end {
            sim.run(self.control_every)?;
            let z = lid_height(sim, lid);
            let sigma = self.update(sim, lid, area, target);
            if ((sigma - target) / target).abs() < self.tolerance {
                steady += 1;
                sum += z;
            } else {
                (steady, sum) = (0, 0.0);
            }
            if steady >= STEADY_STEPS {
                return Ok(Hold { reached: true, height: sum / steady as f64 });
            }
        }
        let height = if steady > 0 { sum / steady as f64 } else { lid_height(sim, lid) };
        Ok(Hold { reached: false, height })
    }
}

#[cfg(test)]
mod tests {
    use dem_engine::{ParticleSpec, WallMotion};

    use super::*;

    /// One sphere between a floor rising at `v_d` and the servoed lid; the
    /// mean relative stress error over the last fifth of 0.1 s.
    fn ramp_error(integral_time: Option<f64>, v_d: f64) -> f64 {
        let r = 2.5e-3;
        let model = SoilModel {
            soil: Material { shear_modulus: 5e7, ..SoilModel::default().soil },
            wall: Material::steel(),
            ..SoilModel::default()
        };
        let domain = Domain { min: [-0.01, -0.01, -0.01], max: [0.01, 0.01, 0.02], periodic: [false; 3] };
        let config = SimConfig { domain, gravity: Vec3::zeros(), ..SimConfig::default() };
        let mut sim = Simulation::new(config, model.laws, model.table().unwrap()).unwrap();
        sim.add_particles(&[ParticleSpec::at_rest(Vec3::new(0.0, 0.0, r), r, SOIL)]).unwrap();
        let floor = sim.add_wall(Wall::plane("floor", Vec3::zeros(), Vec3::z(), WALL)).unwrap();
        let lid = sim.add_wall(Wall::plane("lid", Vec3::new(0.0, 0.0, 2.0 * r), -Vec3::z(), WALL)).unwrap();
        // 1 N on 1 cm².
        let (area, target) = (1e-4, 1e4);
        let mut servo = Servo::new(0.05, 0.02, 10, integral_time);
        servo.hold(&mut sim, lid, area, target, 0.02).unwrap();
        sim.wall_mut(floor).motion = WallMotion {
            velocity: Vec3::new(0.0, 0.0, v_d),
            start_time: sim.time(),
            ..WallMotion::default()
        };
        let mut errors = Vec::new();
        let t_end = sim.time() + 0.1;
        while sim.time() < t_end {
            sim.run(servo.control_every).unwrap();
            errors.push((servo.update(&mut sim, lid, area, target) - target) / target);
        }
        let tail = &errors[4 * errors.len() / 5..];
        tail.iter().sum::<f64>() / tail.len() as f64
    }

    /// Against a sample that keeps moving (here a floor rising at a
    /// constant speed), a proportional servo can only follow with the lid
    /// at `v_max · e`, so it lags by the closed-form `e = v_d / v_max`; the
    /// PI law's integral takes that lag over and the error goes to zero.
    #[test]
    fn the_integral_term_removes_the_lag_behind_a_moving_sample() {
        let v_d = 0.005;
        let p = ramp_error(None, v_d);
        assert!((p - v_d / 0.05).abs() < 0.005, "proportional lag {p}, closed form {}", v_d / 0.05);
        let pi = ramp_error(Some(0.005), v_d);
        assert!(pi.abs() < 0.002, "PI error {pi}");
    }
}

/// When a shear sample's cohesion is switched on. Cohesive grains poured
/// into the box arch into a loose packing that the test's stresses do not
/// close, so the sample is weaker than a compacted moist soil; DEM practice
/// prepares the sample without cohesion and switches it on before the test
/// (`Simulation::set_pair`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum CohesionFrom {
    /// From the fill on: the grains are cohesive while they pour.
    #[default]
    Fill,
    /// Once the poured sample has settled, before the lid comes down.
    Settled,
    /// Once the sample is consolidated under the normal stress; the servo
    /// then consolidates it again with cohesion before the shear starts.
    Consolidated,
}

impl CohesionFrom {
    pub(crate) fn is_fill(&self) -> bool {
        *self == Self::Fill
    }
}
