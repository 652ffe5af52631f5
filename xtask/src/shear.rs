//! `cargo xtask shear`: run the direct shear test once and print its
//! observables (friction angle, cohesion, peak stresses).

use scenarios::{run_shear, ShearConfig};

use crate::fidelity::{load_model, RunArgs};

/// Arguments of `shear` (`--out` also writes the shear curves).
#[derive(clap::Args)]
pub struct Shear {
    #[command(flatten)]
    run: RunArgs,
}

pub fn run(args: Shear) -> anyhow::Result<()> {
    let a = args.run;
    let Some(cfg) = a.setup("shear config", ShearConfig::preset, ShearConfig::validate)? else {
        return Ok(());
    };
    let model = load_model(a.model.as_deref())?;
    let t0 = std::time::Instant::now();
    let mut obs = run_shear(&model, &cfg, a.seed)?;
    obs.scalar("wall_clock_seconds", t0.elapsed().as_secs_f64(), "s");
    a.write_out(&obs)?;
    println!("{}", serde_json::to_string(&obs.scalars)?);
    let peaks = &obs.profiles["peak_shear_stress"];
    for (s, t) in peaks.x.iter().zip(&peaks.y) {
        println!("  normal {:.0} kPa: peak shear {:.2} kPa", s / 1e3, t / 1e3);
    }
    Ok(())
}
