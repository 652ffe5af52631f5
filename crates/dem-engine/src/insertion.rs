//! Particle insertion: lattices and a random sequential "factory".

use dem_contact::Vec3;
use serde::{Deserialize, Serialize};

use crate::error::EngineError;
use crate::particles::ParticleSpec;
use crate::region::Region;
use seeded_rng::Rng;

/// Radii of inserted particles.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SizeDistribution {
    /// Every particle has this radius (m).
    Mono {
        /// Radius (m).
        radius: f64,
    },
    /// Radius uniform in [min, max] (m).
    Uniform {
        /// Smallest radius (m).
        min: f64,
        /// Largest radius (m).
        max: f64,
    },
    /// Radii drawn from a list with weights (by number).
    Discrete {
        /// Radii (m).
        radii: Vec<f64>,
        /// Relative weights, one per radius.
        weights: Vec<f64>,
    },
}

impl SizeDistribution {
    /// Checks the radii; errors name the field.
    pub fn validate(&self) -> Result<(), EngineError> {
        let pos = |field: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(EngineError::config(field, format!("{v} must be > 0")))
            }
        };
        match self {
            SizeDistribution::Mono { radius } => pos("radius", *radius),
            SizeDistribution::Uniform { min, max } => {
                pos("min", *min)?;
                pos("max", *max)?;
                if min > max {
                    return Err(EngineError::config("max", "must be >= min"));
                }
                Ok(())
            }
            SizeDistribution::Discrete { radii, weights } => {
                if radii.is_empty() || radii.len() != weights.len() {
                    return Err(EngineError::config(
                        "weights",
                        "needs one weight per radius, and at least one",
                    ));
                }
                for (k, r) in radii.iter().enumerate() {
                    pos(&format!("radii[{k}]"), *r)?;
                }
                for (k, w) in weights.iter().enumerate() {
                    if !(w.is_finite() && *w >= 0.0) {
                        return Err(EngineError::config(format!("weights[{k}]"), "must be >= 0"));
                    }
                }
                if weights.iter().sum::<f64>() <= 0.0 {
                    return Err(EngineError::config("weights", "must not all be zero"));
                }
                Ok(())
            }
        }
    }

    /// Largest radius (m).
    pub fn max_radius(&self) -> f64 {
        match self {
            SizeDistribution::Mono { radius } => *radius,
            SizeDistribution::Uniform { max, .. } => *max,
            SizeDistribution::Discrete { radii, .. } => radii.iter().copied().fold(0.0, f64::max),
        }
    }

    /// Draws one radius.
    pub fn sample(&self, rng: &mut Rng) -> f64 {
        match self {
            SizeDistribution::Mono { radius } => *radius,
            SizeDistribution::Uniform { min, max } => rng.range(*min, *max),
            SizeDistribution::Discrete { radii, weights } => {
                let total: f64 = weights.iter().sum();
                let mut u = rng.uniform() * total;
                for (r, w) in radii.iter().zip(weights) {
                    if u < *w {
                        return *r;
                    }
                    u -= w;
                }
                *radii.last().expect("validated")
            }
        }
    }
}

/// A simple cubic lattice of `counts` sites, spacing `spacing`, the first
/// site at `origin`, each displaced by a uniform random amount in
/// `[−jitter, jitter]` per axis (seeded).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lattice {
    /// First site (m).
    pub origin: [f64; 3],
    /// Site spacing (m).
    pub spacing: f64,
    /// Sites per axis.
    pub counts: [usize; 3],
    /// Particle radius (m).
    pub radius: f64,
    /// Material index.
    pub material: u16,
    /// Random displacement amplitude per axis (m).
    pub jitter: [f64; 3],
    /// Seed of the displacements.
    pub seed: u64,
}

impl Lattice {
    /// The particles, x fastest, then y, then z.
    pub fn generate(&self) -> Vec<ParticleSpec> {
        self.sites().collect()
    }

    /// The same particles as [`Lattice::generate`], in the same order and
    /// with the same displacements, one at a time: with
    /// [`Simulation::extend_particles`](crate::Simulation::extend_particles)
    /// a large lattice goes into the engine without a temporary list of
    /// all its particles (88 bytes each).
    pub fn sites(&self) -> LatticeSites<'_> {
        LatticeSites { lattice: self, rng: Rng::new(self.seed), next: 0 }
    }
}

/// The iterator of [`Lattice::sites`].
#[derive(Debug, Clone)]
pub struct LatticeSites<'a> {
    lattice: &'a Lattice,
    rng: Rng,
    next: usize,
}

impl Iterator for LatticeSites<'_> {
    type Item = ParticleSpec;

    fn next(&mut self) -> Option<ParticleSpec> {
        let l = self.lattice;
        let [nx, ny, nz] = l.counts;
        if self.next >= nx * ny * nz {
            return None;
        }
        let (i, j, k) = (self.next % nx, self.next / nx % ny, self.next / (nx * ny));
        self.next += 1;
        let mut x = Vec3::new(
            l.origin[0] + i as f64 * l.spacing,
            l.origin[1] + j as f64 * l.spacing,
            l.origin[2] + k as f64 * l.spacing,
        );
        for a in 0..3 {
            if l.jitter[a] > 0.0 {
                x[a] += self.rng.range(-l.jitter[a], l.jitter[a]);
            }
        }
        Some(ParticleSpec::at_rest(x, l.radius, l.material))
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self.lattice.counts.iter().product::<usize>().saturating_sub(self.next);
        (left, Some(left))
    }
}

impl ExactSizeIterator for LatticeSites<'_> {}

/// How many particles a [`RandomFill`] inserts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FillTarget {
    /// This many particles.
    Count(usize),
    /// Until the solid volume over the region's volume reaches this.
    PackingFraction(f64),
}

/// Random sequential insertion into a box without overlaps: EDEM's
/// "factory". Reaches packing fractions up to about 0.35 quickly (the
/// jamming limit of random sequential addition is 0.38); denser beds come
/// from letting an inserted cloud settle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomFill {
    /// The region; particles lie wholly inside it.
    pub region: Region,
    /// Radii.
    pub sizes: SizeDistribution,
    /// Material index.
    pub material: u16,
    /// How many.
    pub target: FillTarget,
    /// Seed.
    pub seed: u64,
    /// Give up after this many rejected attempts in a row. Default: 10 000.
    #[serde(default = "default_attempts")]
    pub max_attempts: usize,
}

fn default_attempts() -> usize {
    10_000
}

impl RandomFill {
    /// Places the particles, or says how many fit.
    pub fn generate(&self) -> Result<Vec<ParticleSpec>, EngineError> {
        self.region.validate("region")?;
        self.sizes.validate()?;
        let r_max = self.sizes.max_radius();
        let lo = Vec3::from(self.region.min);
        let hi = Vec3::from(self.region.max);
        let size = hi - lo;
        if (0..3).any(|k| size[k] < 2.0 * r_max) {
            return Err(EngineError::config(
                "region",
                format!("is smaller than a particle of radius {r_max}"),
            ));
        }
        let volume = size.x * size.y * size.z;
        let (count, fraction) = match self.target {
            FillTarget::Count(n) => (n, f64::INFINITY),
            FillTarget::PackingFraction(f) => {
                if !(f > 0.0 && f < 0.74) {
                    return Err(EngineError::config(
                        "target.packing_fraction",
                        format!("{f} must lie in (0, 0.74)"),
                    ));
                }
                (usize::MAX, f)
            }
        };
        let cell = 2.0 * r_max;
        let dims: Vec<usize> = (0..3).map(|k| ((size[k] / cell).ceil() as usize).max(1)).collect();
        let mut cells: Vec<Vec<u32>> = vec![Vec::new(); dims[0] * dims[1] * dims[2]];
        let cell_of = |x: &Vec3| -> [usize; 3] {
            let mut c = [0; 3];
            for k in 0..3 {
                c[k] = (((x[k] - lo[k]) / cell) as usize).min(dims[k] - 1);
            }
            c
        };
        let mut rng = Rng::new(self.seed);
        let mut out: Vec<ParticleSpec> = Vec::new();
        let mut solid = 0.0;
        let mut misses = 0usize;
        let mut attempts = 0usize;
        while out.len() < count && solid / volume < fraction {
            let r = self.sizes.sample(&mut rng);
            let x = Vec3::new(
                rng.range(lo.x + r, hi.x - r),
                rng.range(lo.y + r, hi.y - r),
                rng.range(lo.z + r, hi.z - r),
            );
            attempts += 1;
            let c = cell_of(&x);
            let mut free = true;
            'search: for dz in -1i64..=1 {
                for dy in -1i64..=1 {
                    for dx in -1i64..=1 {
                        let cc = [c[0] as i64 + dx, c[1] as i64 + dy, c[2] as i64 + dz];
                        if (0..3).any(|k| cc[k] < 0 || cc[k] >= dims[k] as i64) {
                            continue;
                        }
                        let id = (cc[2] as usize * dims[1] + cc[1] as usize) * dims[0] + cc[0] as usize;
                        for &o in &cells[id] {
                            let p = &out[o as usize];
                            if (p.position - x).norm() < p.radius + r {
                                free = false;
                                break 'search;
                            }
                        }
                    }
                }
            }
            if free {
                let id = (c[2] * dims[1] + c[1]) * dims[0] + c[0];
                cells[id].push(out.len() as u32);
                out.push(ParticleSpec::at_rest(x, r, self.material));
                solid += 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
                misses = 0;
            } else {
                misses += 1;
                if misses >= self.max_attempts {
                    if matches!(self.target, FillTarget::Count(_)) {
                        return Err(EngineError::InsertionFailed {
                            placed: out.len(),
                            requested: count,
                            attempts,
                        });
                    }
                    return Err(EngineError::InsertionFailed {
                        placed: out.len(),
                        requested: (fraction * volume / (4.0 / 3.0 * std::f64::consts::PI * r_max.powi(3)))
                            as usize,
                        attempts,
                    });
                }
            }
        }
        Ok(out)
    }
}
