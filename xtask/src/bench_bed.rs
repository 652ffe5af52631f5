//! `cargo xtask bench-bed`: the benchmark of `bench/bed/README.md`, as JSON.
//!
//! By default it builds `dem-bench-bed` (release) and runs the bed there, a
//! process holding only the engine, so that its peak RSS is the engine's
//! and not the calibration tool's (`dem_bench::bed` says why);
//! `--in-process` runs it inside xtask instead, for comparison.

use std::path::PathBuf;
use std::process::Command;

use anyhow::{bail, Context};
use clap::{Args, ValueEnum};
use dem_bench::args::{run_args, BedArgs};
use dem_bench::bed::BedModel;
use dem_engine::PairKernel;

/// Arguments of `bench-bed`.
#[derive(Args)]
pub struct BenchBed {
    /// Lattice sites per edge: 20 gives 8 000 particles, 40 gives 64 000.
    #[arg(long, default_value_t = BedArgs::default().n)]
    n: usize,
    /// Contact law.
    #[arg(long, value_enum, default_value_t = Model::Hertz)]
    model: Model,
    /// Threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Untimed settling steps.
    #[arg(long, default_value_t = BedArgs::default().settle)]
    settle: u64,
    /// Timed steps.
    #[arg(long, default_value_t = BedArgs::default().steps)]
    steps: u64,
    /// Time one thread against `--threads` (default 2) on the same bed,
    /// segment by segment in turn: the scaling with the host's bursts of
    /// load mostly taken out (`dem_bench::paired`).
    #[arg(long)]
    paired: bool,
    /// The pair loop's kernel: `auto` evaluates the standard law's contacts
    /// four at a time on CPUs with AVX2, `scalar` one at a time (the same
    /// bits; `scalar` is the reference the lanes are timed against).
    #[arg(long, value_enum, default_value_t = Kernel::Auto)]
    kernel: Kernel,
    /// Run the bed inside this process instead of `dem-bench-bed` (the
    /// same figures, but peak RSS then counts xtask's code too).
    #[arg(long)]
    in_process: bool,
}

#[derive(Clone, Copy, ValueEnum)]
enum Model {
    Hertz,
    Jkr,
}

#[derive(Clone, Copy, ValueEnum)]
enum Kernel {
    Auto,
    Scalar,
}

pub fn run(args: BenchBed) -> anyhow::Result<()> {
    let bed = BedArgs {
        n: args.n,
        model: match args.model {
            Model::Hertz => BedModel::Hertz,
            Model::Jkr => BedModel::Jkr,
        },
        threads: args.threads,
        settle: args.settle,
        steps: args.steps,
        paired: args.paired,
        kernel: match args.kernel {
            Kernel::Auto => PairKernel::Auto,
            Kernel::Scalar => PairKernel::Scalar,
        },
    };
    if args.in_process {
        println!("{}", run_args(&bed)?);
        return Ok(());
    }
    let exe = build_bench_binary()?;
    let status = Command::new(&exe)
        .args(bed.to_args())
        .status()
        .with_context(|| format!("running {}", exe.display()))?;
    if !status.success() {
        bail!("{} failed ({status})", exe.display());
    }
    Ok(())
}

/// Builds `dem-bench-bed` with xtask's own profile (`cargo xtask` builds
/// in release) and returns its path, beside xtask's binary.
fn build_bench_binary() -> anyhow::Result<PathBuf> {
    let me = std::env::current_exe().context("locating xtask's binary")?;
    let dir = me.parent().context("xtask's binary has no folder")?;
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut build = Command::new(&cargo);
    build.args(["build", "--quiet", "--package", "dem-bench", "--bin", "dem-bench-bed"]);
    if dir.file_name().is_some_and(|d| d == "release") {
        build.arg("--release");
    }
    let status = build.status().context("running cargo build for dem-bench-bed")?;
    if !status.success() {
        bail!("building dem-bench-bed failed ({status})");
    }
    let exe = dir.join(format!("dem-bench-bed{}", std::env::consts::EXE_SUFFIX));
    if !exe.is_file() {
        bail!(
            "built dem-bench-bed but found no {} (xtask and the benchmark must share a target folder)",
            exe.display()
        );
    }
    Ok(exe)
}
