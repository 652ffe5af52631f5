//! `cargo run --release -p user-candidate -- DATA [MODEL] [OUT]`: runs
//! `discover` on the engine (`test` fidelity, 3 seeds, cache in
//! target/run-cache) with the built-in candidates plus this crate's wall
//! adhesion, and writes the report to OUT (default
//! target/discovery-user).

use std::path::PathBuf;
use std::sync::Arc;

use calibration::{Cache, Runner, Silent};
use discovery::{
    discover, report, DiagnoseOptions, DiscoverOptions, Engine, FitOptions, MeasurementSet, ModelSpec,
    Registry,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(data) = args.first() else {
        eprintln!("usage: user-candidate DATA [MODEL] [OUT]");
        std::process::exit(2);
    };
    let model = args.get(1).cloned().unwrap_or_else(|| "data/discovery/base_model_soft.json".into());
    let out = PathBuf::from(args.get(2).cloned().unwrap_or_else(|| "target/discovery-user".into()));
    let mut registry = Registry::new();
    registry.register(Arc::new(user_candidate::WallAdhesionEffect));
    let set = MeasurementSet::load(data.as_ref())?;
    let model = ModelSpec::load(model.as_ref(), &registry)?;
    let runner = Runner::new(Cache::open("target/run-cache".as_ref())?, 2, &Silent, None)?;
    let engine = Engine { runner: &runner, fidelity: scenarios::Fidelity::Test, registry: &registry };
    let opts = DiscoverOptions {
        fit: FitOptions::default(),
        diagnose: DiagnoseOptions { confirm_top: 0, ..Default::default() },
        ..Default::default()
    };
    let r = discover(&engine, &set, &model, &registry, &opts)?;
    for (k, s) in r.steps.iter().enumerate() {
        println!(
            "round {k}: [{}] χ²/dof = {:.2}: {}",
            s.effects.join(", "),
            s.fit.comparison.chi2_per_dof,
            s.summary()
        );
    }
    for f in report::write_discover(&set, &r, &out)? {
        println!("  {}", f.display());
    }
    Ok(())
}
