//! The bed benchmark of `bench/bed/README.md`, shared by `cargo xtask
//! bench-bed`, the `dem-bench-bed` binary it runs and the criterion
//! benches.
//!
//! # Why a binary of its own
//!
//! `cargo xtask bench-bed` runs the bed in `dem-bench-bed`, a process that
//! holds the engine and this driver only, as LAMMPS's figure is that of a
//! process holding LAMMPS. Peak RSS counts every mapped page of code: the
//! xtask process, which carries the whole calibration tool (plots, linear
//! algebra, the command line), peaks at 4.6-4.9 MB with an 8-particle bed
//! against 3.0-3.3 MB for `dem-bench-bed` (1-2 threads, measured), a
//! difference of 1.6 MB, 25 bytes a particle of the 64 000 bed that are not
//! the engine's. The report gives [`BedReport::baseline_rss_bytes`] beside
//! the peak: the process's RSS before the bed is built, so that the bed's
//! own share is the difference.

use std::time::Instant;

use dem_engine::dem_contact::{HertzMindlinJkr, Material, PairCoefficients, RollingResistance, Vec3};
use serde::{Deserialize, Serialize};

use dem_engine::insertion::Lattice;
use dem_engine::observe::coordination_number;
use dem_engine::{Domain, EngineError, MaterialTable, PairKernel, PhaseMicros, SimConfig, Simulation, Wall};

/// Lattice spacing of the bed (m).
pub const SPACING: f64 = 0.0052;

/// Which contact law the bed uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BedModel {
    /// Hertz-Mindlin, e = 0.3, μ = 0.3, no rolling resistance, no cohesion.
    Hertz,
    /// The same plus JKR with γ = 3 J/m².
    Jkr,
}

/// The bed of `n × n × n` particles, walls and floor, ready to run.
pub fn build_bed(n: usize, model: BedModel) -> Result<Simulation<HertzMindlinJkr>, EngineError> {
    let l = n as f64 * SPACING;
    let soil = Material { shear_modulus: 1.2e6, poisson_ratio: 0.2, density: 1661.0 };
    let gamma = match model {
        BedModel::Hertz => 0.0,
        BedModel::Jkr => 3.0,
    };
    let pair = PairCoefficients {
        restitution: 0.3,
        static_friction: 0.3,
        rolling_friction: 0.0,
        surface_energy: gamma,
    };
    let config = SimConfig {
        domain: Domain {
            min: [-0.001, -0.001, -0.001],
            max: [l + 0.001, l + 0.001, 1.5 * l],
            periodic: [false; 3],
        },
        time_step: Some(2e-5),
        skin: Some(0.001),
        // The jitter makes lattice neighbours overlap by up to 0.8 mm; the
        // definition accepts that (they push apart in the first steps).
        max_initial_overlap: 0.5,
        ..SimConfig::default()
    };
    let law = HertzMindlinJkr { rolling: RollingResistance::None, ..Default::default() };
    let mut sim = Simulation::new(config, law, MaterialTable::single(soil, pair))?;
    let lattice = Lattice {
        origin: [SPACING / 2.0; 3],
        spacing: SPACING,
        counts: [n; 3],
        radius: 0.0025,
        material: 0,
        jitter: [0.0005, 0.0005, 0.0],
        seed: 4928459,
    };
    // One at a time: a list of all the particles, freed here, would raise
    // glibc's mmap threshold to its size (`Simulation::extend_particles`).
    sim.extend_particles(lattice.sites())?;
    sim.add_wall(Wall::plane("x-min", Vec3::zeros(), Vec3::x(), 0))?;
    sim.add_wall(Wall::plane("x-max", Vec3::new(l, 0.0, 0.0), -Vec3::x(), 0))?;
    sim.add_wall(Wall::plane("y-min", Vec3::zeros(), Vec3::y(), 0))?;
    sim.add_wall(Wall::plane("y-max", Vec3::new(0.0, l, 0.0), -Vec3::y(), 0))?;
    sim.add_wall(Wall::plane("floor", Vec3::zeros(), Vec3::z(), 0))?;
    Ok(sim)
}

/// The figures `bench-bed` prints.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct BedReport {
    /// Particles.
    pub particles: usize,
    /// Timed steps.
    pub steps: u64,
    /// Threads in the pool.
    pub threads: usize,
    /// `hertz` or `jkr`.
    pub model: BedModel,
    /// Whether the pair loop evaluated its contacts four at a time
    /// ([`PairKernel`]; the same bits either way).
    #[serde(default)]
    pub four_lane: bool,
    /// Wall-clock seconds of the timed steps.
    pub seconds: f64,
    /// Particles × steps / seconds.
    pub particle_steps_per_s: f64,
    /// The timed steps were run as this many equal segments (the last one
    /// shorter when they do not divide), each timed: [`SEGMENTS`].
    pub segments: u64,
    /// The fastest segment's particles × steps / seconds: the rate with
    /// the least of the host's noise in it (the host only ever adds time),
    /// the figure to compare one thread with two on a busy host. Not the
    /// definition's figure, which is `particle_steps_per_s`.
    pub quiet_particle_steps_per_s: f64,
    /// Mean particle-particle contacts per particle at the end.
    pub contacts_per_particle: f64,
    /// Kinetic energy at the end (J).
    pub kinetic_energy: f64,
    /// Peak resident memory of the process (bytes), if known (Linux).
    pub peak_rss_bytes: Option<u64>,
    /// Resident memory of the process before the bed was built (bytes), if
    /// known: code, libraries, the thread pool.
    pub baseline_rss_bytes: Option<u64>,
    /// FNV-1a hash of every particle's position and velocity bits, in id order.
    pub state_hash: String,
    /// Neighbour-list rebuilds during the timed steps.
    pub rebuilds: u64,
    /// Where the timed steps' time went, µs a step (the simulation's
    /// counters, on for the timed steps only).
    pub phase_us_per_step: PhaseMicros,
    /// Pairs in the neighbour list at the end (within the skin).
    pub neighbor_pairs: usize,
}

/// Segments the timed steps are run and timed in (so many, to have some
/// free of the host's bursts of load; each is 250 steps of the definition's
/// 5 000, 0.2-0.6 s of the 8 000 bed): 20.
pub const SEGMENTS: u64 = 20;

/// The lengths of the segments `steps` timed steps run in: [`SEGMENTS`]
/// (fewer for fewer steps) of ⌈steps / segments⌉, the last one shorter.
pub(crate) fn segment_lengths(steps: u64) -> Vec<u64> {
    let length = steps.div_ceil(SEGMENTS.min(steps).max(1)).max(1);
    let mut out = Vec::new();
    let mut left = steps;
    while left > 0 {
        out.push(length.min(left));
        left -= length.min(left);
    }
    out
}

/// Runs `settle` untimed steps then `steps` timed ones, in [`SEGMENTS`]
/// segments (the same bits as one run: a run equals its steps one by one).
pub fn run_bed(n: usize, model: BedModel, settle: u64, steps: u64) -> Result<BedReport, EngineError> {
    run_bed_kernel(n, model, settle, steps, PairKernel::Auto)
}

/// [`run_bed`] with the pair loop's kernel chosen.
pub fn run_bed_kernel(
    n: usize,
    model: BedModel,
    settle: u64,
    steps: u64,
    kernel: PairKernel,
) -> Result<BedReport, EngineError> {
    let baseline_rss_bytes = proc_status_bytes("VmRSS:");
    let mut sim = build_bed(n, model)?;
    sim.set_pair_kernel(kernel);
    sim.run(settle)?;
    let r0 = sim.rebuild_count();
    sim.enable_counters(true);
    let np = sim.particles().len();
    let lengths = segment_lengths(steps);
    let mut seconds = 0.0;
    let mut quiet: f64 = 0.0;
    for &k in &lengths {
        let t0 = Instant::now();
        sim.run(k)?;
        let t = t0.elapsed().as_secs_f64();
        seconds += t;
        quiet = quiet.max(np as f64 * k as f64 / t);
    }
    Ok(BedReport {
        particles: np,
        steps,
        threads: rayon::current_num_threads(),
        model,
        four_lane: sim.four_lane_pairs(),
        seconds,
        particle_steps_per_s: np as f64 * steps as f64 / seconds,
        segments: lengths.len() as u64,
        quiet_particle_steps_per_s: quiet,
        contacts_per_particle: coordination_number(&sim),
        kinetic_energy: sim.particles().kinetic_energy(),
        peak_rss_bytes: proc_status_bytes("VmHWM:"),
        baseline_rss_bytes,
        state_hash: format!("{:016x}", state_hash(&sim)),
        rebuilds: sim.rebuild_count() - r0,
        phase_us_per_step: sim.phase_times().micros_per_step(),
        neighbor_pairs: sim.neighbors().pair_count(),
    })
}

/// A `kB` field of `/proc/self/status` (`VmHWM:` peak RSS, `VmRSS:` RSS
/// now) in bytes; `None` off Linux.
pub fn proc_status_bytes(field: &str) -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with(field))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// A thread pool of `threads` (`None`: rayon's default, all cores).
pub(crate) fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool, EngineError> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(t) = threads {
        pool = pool.num_threads(t);
    }
    pool.build().map_err(|e| EngineError::config("threads", e.to_string()))
}

pub use dem_engine::observe::state_hash;
