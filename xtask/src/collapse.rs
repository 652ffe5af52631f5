//! `cargo xtask collapse`: run the lateral-wall collapse once and print its observables.

use std::path::PathBuf;

use clap::Args;
use scenarios::{run_collapse, CollapseConfig};

use crate::fidelity::{load_model, Level};

/// Arguments of `collapse`.
#[derive(Args)]
pub struct Collapse {
    /// Fidelity preset.
    #[arg(long, value_enum, default_value_t = Level::Quick)]
    fidelity: Level,
    /// Soil model as JSON (scenarios::SoilModel); default: the paper's optimum.
    #[arg(long)]
    model: Option<PathBuf>,
    /// Seed of the particle factory.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

pub fn run(args: Collapse) -> anyhow::Result<()> {
    let model = load_model(args.model.as_deref())?;
    let f = args.fidelity.preset();
    let t0 = std::time::Instant::now();
    let mut obs = run_collapse(&model, &CollapseConfig::preset(f), args.seed)?;
    obs.provenance.fidelity = format!("{f:?}").to_lowercase();
    obs.scalar("wall_clock_seconds", t0.elapsed().as_secs_f64(), "s");
    obs.profiles.clear();
    println!("{}", serde_json::to_string(&obs.scalars)?);
    Ok(())
}
