//! `cargo xtask`: the project's commands. Glue only; the logic lives in the library crates.
fn main() {}
