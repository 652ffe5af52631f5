//! Criterion benches: the broad phase (neighbour-list rebuild) and one full
//! step of the 8 000-particle bed of `bench/bed/README.md`.
#![allow(missing_docs)] // criterion_group! generates undocumented items.

use criterion::{criterion_group, criterion_main, Criterion};
use dem_bench::bed::{build_bed, BedModel};

fn bench(c: &mut Criterion) {
    for model in [BedModel::Hertz, BedModel::Jkr] {
        let mut sim = build_bed(20, model).unwrap();
        sim.run(3000).unwrap();
        let name = format!("{model:?}").to_lowercase();
        c.bench_function(&format!("bed8000_{name}_step"), |b| b.iter(|| sim.step().unwrap()));
        c.bench_function(&format!("bed8000_{name}_broad_phase"), |b| {
            b.iter(|| sim.rebuild_neighbors().unwrap())
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
