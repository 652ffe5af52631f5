//! Observers: energies, coordination, wall loads as time series, and the
//! settle detector.

use dem_contact::ContactLaw;
use serde::{Deserialize, Serialize};

use crate::simulation::Simulation;
use crate::walls::WallLoad;

/// Particle-particle pairs in contact (overlap ≥ 0).
pub fn contact_count<L: ContactLaw>(sim: &Simulation<L>) -> usize {
    let p = sim.particles();
    let nl = sim.neighbors();
    let d = &sim.config().domain;
    let touching =
        |i: usize, j: usize| d.delta(&p.position[i], &p.position[j]).norm() <= p.radius[i] + p.radius[j];
    nl.pairs().filter(|&(i, j)| i < p.len() && j < p.len() && touching(i, j)).count()
}

/// Mean overlap of the particle-particle contacts over the mean radius of
/// each pair (0 without contacts): how far a soft model is pressed beyond
/// the small-strain range that Hertz contacts describe.
pub fn mean_overlap_ratio<L: ContactLaw>(sim: &Simulation<L>) -> f64 {
    let p = sim.particles();
    let nl = sim.neighbors();
    let d = &sim.config().domain;
    let (mut sum, mut n) = (0.0, 0usize);
    let mut add = |i: usize, j: usize| {
        let ov = p.radius[i] + p.radius[j] - d.delta(&p.position[i], &p.position[j]).norm();
        if ov >= 0.0 {
            sum += ov / (0.5 * (p.radius[i] + p.radius[j]));
            n += 1;
        }
    };
    for (i, j) in nl.pairs().filter(|&(i, j)| i < p.len() && j < p.len()) {
        add(i, j);
    }
    if n == 0 {
        0.0
    } else {
        sum / n as f64
    }
}

/// Mean particle-particle contacts per particle (as LAMMPS's
/// `compute contact/atom` averaged): `2 × pairs / N`.
pub fn coordination_number<L: ContactLaw>(sim: &Simulation<L>) -> f64 {
    let n = sim.particles().len();
    if n == 0 {
        0.0
    } else {
        2.0 * contact_count(sim) as f64 / n as f64
    }
}

/// One observation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Time (s).
    pub time: f64,
    /// Kinetic energy, translational plus rotational (J).
    pub kinetic_energy: f64,
    /// Mean contacts per particle.
    pub coordination: f64,
    /// Particles.
    pub particles: usize,
    /// Load on each wall (N, N·m).
    pub wall_loads: Vec<WallLoad>,
}

/// A time series of observations.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TimeSeries {
    /// The samples, in time order.
    pub samples: Vec<Sample>,
}

impl TimeSeries {
    /// Records the current state.
    pub fn record<L: ContactLaw>(&mut self, sim: &Simulation<L>) {
        self.samples.push(Sample {
            time: sim.time(),
            kinetic_energy: sim.particles().kinetic_energy(),
            coordination: coordination_number(sim),
            particles: sim.particles().len(),
            wall_loads: sim.wall_loads().to_vec(),
        });
    }
}

/// Says when a packing is at rest: mean translational kinetic energy per
/// particle below a threshold (the paper's "ball velocity 0").
///
/// Rotation does not count by default: the rolling models resist the
/// relative rolling of a pair, not a grain's spin about its contact
/// normal, so in a settled bed some grains keep spinning in place while
/// nothing moves. Measured on a quick 50 MPa collapse fill: rotation held
/// about 80 % of the total kinetic energy at the end of settling.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SettleDetector {
    /// Threshold on the mean kinetic energy per particle (J). Default: 1e-10
    /// (a 2.5 mm soil particle at about 1.4 mm/s).
    pub kinetic_energy_per_particle: f64,
    /// Whether rotational kinetic energy counts too. Default: false.
    pub rotation: bool,
}

impl Default for SettleDetector {
    fn default() -> Self {
        Self { kinetic_energy_per_particle: 1e-10, rotation: false }
    }
}

impl SettleDetector {
    /// Whether the simulation is at rest now.
    pub fn is_settled<L: ContactLaw>(&self, sim: &Simulation<L>) -> bool {
        let p = sim.particles();
        let n = p.len();
        let energy = if self.rotation { p.kinetic_energy() } else { p.translational_kinetic_energy() };
        n == 0 || energy / (n as f64) < self.kinetic_energy_per_particle
    }

    /// Runs in chunks of `check_every` steps until settled (and at least
    /// `min_time` has passed) or `max_time` is reached; returns whether it
    /// settled.
    pub fn run_until_settled<L: ContactLaw>(
        &self,
        sim: &mut Simulation<L>,
        check_every: u64,
        min_time: f64,
        max_time: f64,
    ) -> Result<bool, crate::EngineError> {
        loop {
            sim.run(check_every)?;
            if sim.time() >= min_time && self.is_settled(sim) {
                return Ok(true);
            }
            if sim.time() >= max_time {
                return Ok(false);
            }
        }
    }
}

/// FNV-1a over position and velocity bits, particles in id order.
pub fn state_hash<L: ContactLaw>(sim: &Simulation<L>) -> u64 {
    // Each particle's bits are hashed with its id (FNV-1a) and the hashes
    // summed, so the figure does not depend on index order and needs no
    // sorted copy of the particles.
    let p = sim.particles();
    let mut total: u64 = 0;
    for i in 0..p.len() {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let mut eat = |bytes: [u8; 8]| {
            for b in bytes {
                h ^= b as u64;
                h = h.wrapping_mul(0x0100_0000_01b3);
            }
        };
        eat(p.id[i].to_le_bytes());
        for v in [p.position[i], p.velocity[i]] {
            for c in v.iter() {
                eat(c.to_bits().to_le_bytes());
            }
        }
        total = total.wrapping_add(h);
    }
    total
}
