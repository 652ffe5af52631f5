//! The engine's benchmarks, outside the engine's library API: the bed of
//! `bench/bed/README.md` (`bed`, run against LAMMPS by `cargo xtask
//! bench-bed` through the `dem-bench-bed` binary), the bed at two thread
//! counts in one process (`paired`), and what perfectly parallel work
//! reaches on this machine (`ceiling`). Criterion benches of the step are
//! in `benches/step.rs`. Figures: `docs/benchmarks.md`.

pub mod args;
pub mod bed;
pub mod ceiling;
pub mod paired;
