//! `cargo xtask bench-bed`: the benchmark of `shared/bench/bed.md`, as JSON.

use anyhow::Context;
use clap::{Args, ValueEnum};
use dem_engine::bench_bed::{run_bed, BedModel};

/// Arguments of `bench-bed`.
#[derive(Args)]
pub struct BenchBed {
    /// Lattice sites per edge: 20 gives 8 000 particles, 40 gives 64 000.
    #[arg(long, default_value_t = 20)]
    n: usize,
    /// Contact law.
    #[arg(long, value_enum, default_value_t = Model::Hertz)]
    model: Model,
    /// Threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Untimed settling steps.
    #[arg(long, default_value_t = 20_000)]
    settle: u64,
    /// Timed steps.
    #[arg(long, default_value_t = 5_000)]
    steps: u64,
}

#[derive(Clone, Copy, ValueEnum)]
enum Model {
    Hertz,
    Jkr,
}

/// Peak resident set size from /proc (Linux), in bytes.
fn peak_rss() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

pub fn run(args: BenchBed) -> anyhow::Result<()> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(t) = args.threads {
        pool = pool.num_threads(t);
    }
    let pool = pool.build().context("building the thread pool")?;
    let model = match args.model {
        Model::Hertz => BedModel::Hertz,
        Model::Jkr => BedModel::Jkr,
    };
    let mut report = pool.install(|| run_bed(args.n, model, args.settle, args.steps))?;
    report.peak_rss_bytes = peak_rss();
    println!("{}", serde_json::to_string(&report)?);
    Ok(())
}
