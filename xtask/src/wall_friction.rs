//! `cargo xtask wall-friction`: run the wall friction test once and print
//! its observables (wall friction angle, adhesion, steady stresses).

use scenarios::{run_wall_friction, WallFrictionConfig};

use crate::fidelity::{load_model, RunArgs};

/// Arguments of `wall-friction` (`--out` also writes the slide curves).
#[derive(clap::Args)]
pub struct WallFriction {
    #[command(flatten)]
    run: RunArgs,
}

pub fn run(args: WallFriction) -> anyhow::Result<()> {
    let a = args.run;
    let Some(cfg) =
        a.setup("wall friction config", WallFrictionConfig::preset, WallFrictionConfig::validate)?
    else {
        return Ok(());
    };
    let model = load_model(a.model.as_deref())?;
    let t0 = std::time::Instant::now();
    let mut obs = run_wall_friction(&model, &cfg, a.seed)?;
    obs.scalar("wall_clock_seconds", t0.elapsed().as_secs_f64(), "s");
    a.write_out(&obs)?;
    println!("{}", serde_json::to_string(&obs.scalars)?);
    let (tau, sigma) = (&obs.profiles["wall_shear_stress"], &obs.profiles["plate_normal_stress"]);
    for ((s, t), n) in tau.x.iter().zip(&tau.y).zip(&sigma.y) {
        println!(
            "  lid {:.1} kPa: on the plate normal {:.2} kPa, shear {:.2} kPa (ratio {:.3})",
            s / 1e3,
            n / 1e3,
            t / 1e3,
            t / n
        );
    }
    Ok(())
}
