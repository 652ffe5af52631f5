//! `cargo xtask bench-ceiling`: what two threads can reach on this machine
//! for perfectly parallel work (`dem_bench::ceiling`), as JSON, to
//! read beside `bench-bed`'s two-thread figure.

use clap::Args;
use dem_bench::ceiling::{run_ceiling, CeilingArgs};

/// Arguments of `bench-ceiling`.
#[derive(Args)]
pub struct BenchCeiling {
    /// Sweeps per region, comma-separated (one measurement each).
    #[arg(long, value_delimiter = ',', default_values_t = CeilingArgs::default().sweeps)]
    sweeps: Vec<usize>,
    /// Regions per measurement.
    #[arg(long, default_value_t = CeilingArgs::default().regions)]
    regions: usize,
}

pub fn run(args: BenchCeiling) -> anyhow::Result<()> {
    let cfg = CeilingArgs { sweeps: args.sweeps, regions: args.regions, ..CeilingArgs::default() };
    anyhow::ensure!(
        !cfg.sweeps.is_empty() && cfg.regions > 0,
        "--sweeps and --regions must be non-empty and > 0"
    );
    println!("{}", serde_json::to_string(&run_ceiling(&cfg)?)?);
    Ok(())
}
