//! Criterion benches: the broad phase (neighbour-list rebuild) and one full
//! step of the 8 000-particle bed of `bench/bed/README.md`, and one step of
//! a bed of 4 000 dimer clumps (8 000 spheres, the same Hertz-Mindlin law):
//! what rigid bodies add per sphere.
#![allow(missing_docs)] // criterion_group! generates undocumented items.

use criterion::{criterion_group, criterion_main, Criterion};
use dem_bench::bed::{build_bed, BedModel};
use dem_engine::dem_contact::{HertzMindlinJkr, Material, PairCoefficients, RollingResistance, Vec3};
use dem_engine::{
    random_orientation, ClumpShape, ClumpSpec, Domain, MaterialTable, Rng, SimConfig, Simulation,
};

/// 20 × 20 × 10 dimers (spheres of 2.2 mm, centres 2.2 mm apart) on a
/// lattice in random orientations, in a box, settled for 3 000 steps.
fn dimer_bed() -> Simulation {
    let (r, spacing) = (2.2e-3, 7.0e-3);
    let (nx, nz) = (20, 10);
    let l = nx as f64 * spacing;
    let config = SimConfig {
        domain: Domain { min: [-0.001; 3], max: [l + 0.001, l + 0.001, 2.0 * l], periodic: [false; 3] },
        time_step: Some(2e-5),
        ..SimConfig::default()
    };
    let soil = Material { shear_modulus: 1.2e6, poisson_ratio: 0.2, density: 1661.0 };
    let pair = PairCoefficients {
        restitution: 0.3,
        static_friction: 0.3,
        rolling_friction: 0.0,
        surface_energy: 0.0,
    };
    let law = HertzMindlinJkr { rolling: RollingResistance::None, ..Default::default() };
    let mut sim = Simulation::new(config, law, MaterialTable::single(soil, pair)).unwrap();
    let k = sim.add_clump_shape(ClumpShape::dimer(r, r)).unwrap();
    let mut rng = Rng::new(11);
    let mut specs = Vec::new();
    for a in 0..nx {
        for b in 0..nx {
            for c in 0..nz {
                let at = |i: usize| (i as f64 + 0.5) * spacing;
                specs.push(ClumpSpec {
                    shape: k,
                    position: Vec3::new(at(a), at(b), at(c)),
                    orientation: random_orientation(&mut rng),
                    velocity: Vec3::zeros(),
                    omega: Vec3::zeros(),
                    material: 0,
                });
            }
        }
    }
    sim.add_clumps(&specs).unwrap();
    sim.add_box(Vec3::zeros(), Vec3::new(l, l, 2.0 * l), 0).unwrap();
    sim.run(3000).unwrap();
    sim
}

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
    let mut sim = dimer_bed();
    c.bench_function("dimers4000_hertz_step", |b| b.iter(|| sim.step().unwrap()));
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
