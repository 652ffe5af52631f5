//! `cargo xtask shear`: run the direct shear test once and print its
//! observables (friction angle, cohesion, peak stresses).

use std::path::PathBuf;

use clap::Args;
use scenarios::{run_shear, ShearConfig};

use crate::fidelity::{load_model, Level};

/// Arguments of `shear`.
#[derive(Args)]
pub struct Shear {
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

pub fn run(args: Shear) -> anyhow::Result<()> {
    let model = load_model(args.model.as_deref())?;
    let t0 = std::time::Instant::now();
    let mut obs = run_shear(&model, &ShearConfig::preset(args.fidelity.preset()), args.seed)?;
    obs.scalar("wall_clock_seconds", t0.elapsed().as_secs_f64(), "s");
    println!("{}", serde_json::to_string(&obs.scalars)?);
    let peaks = &obs.profiles["peak_shear_stress"];
    for (s, t) in peaks.x.iter().zip(&peaks.y) {
        println!("  normal {:.0} kPa: peak shear {:.2} kPa", s / 1e3, t / 1e3);
    }
    Ok(())
}
