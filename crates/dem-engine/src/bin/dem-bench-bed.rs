//! `dem-bench-bed`: the bed benchmark of `shared/bench/bed.md` in a process
//! of its own (the engine and the bed only), printing one JSON object.
//! `cargo xtask bench-bed` builds and runs it; see
//! [`dem_engine::bench_bed`] for why the benchmark has its own binary.
//!
//! Options: `--n N --model hertz|jkr --threads T --settle S --steps K`.

use dem_engine::bench_bed::{run_bed_with, BedArgs};

fn main() {
    let args = match BedArgs::parse(std::env::args().skip(1)) {
        Ok(a) => a,
        Err(e) => {
            eprintln!("dem-bench-bed: {e}");
            std::process::exit(2);
        }
    };
    match run_bed_with(&args).map(|r| serde_json::to_string(&r)) {
        Ok(Ok(json)) => println!("{json}"),
        Ok(Err(e)) => {
            eprintln!("dem-bench-bed: writing the report: {e}");
            std::process::exit(1);
        }
        Err(e) => {
            eprintln!("dem-bench-bed: {e}");
            std::process::exit(1);
        }
    }
}
