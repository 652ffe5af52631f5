//! `dem-bench-bed`: the bed benchmark of `bench/bed/README.md` in a process
//! of its own (the engine and the bed only), printing one JSON object.
//! `cargo xtask bench-bed` builds and runs it; see
//! [`dem_bench::bed`] for why the benchmark has its own binary.
//!
//! Options: `--n N --model hertz|jkr --threads T --settle S --steps K
//! --paired`.

use dem_bench::args::{run_args, BedArgs};

fn main() {
    let args = match BedArgs::parse(std::env::args().skip(1)) {
        Ok(a) => a,
        Err(e) => {
            eprintln!("dem-bench-bed: {e}");
            std::process::exit(2);
        }
    };
    match run_args(&args) {
        Ok(json) => println!("{json}"),
        Err(e) => {
            eprintln!("dem-bench-bed: {e}");
            std::process::exit(1);
        }
    }
}
