//! Runs two touching particles flying apart, with and without the user's
//! bridge, and prints their final gap.

use user_effect::{separation_after, ConstantBridge};

fn main() -> Result<(), dem_engine::EngineError> {
    let bound = separation_after(Some(ConstantBridge { force: 2e-3, rupture_gap: 5e-4 }))?;
    let free = separation_after(None)?;
    println!("gap after 0.05 s: with the bridge {bound:.3e} m, without {free:.3e} m");
    Ok(())
}
