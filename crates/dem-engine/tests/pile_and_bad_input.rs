//! A poured pile settles; bad input gives clear errors.

use dem_engine::dem_contact::{HertzMindlinJkr, Material, PairCoefficients, Vec3};
use dem_engine::insertion::{FillTarget, RandomFill, SizeDistribution};
use dem_engine::observe::SettleDetector;
use dem_engine::walls::{read_stl, TriMesh};
use dem_engine::*;

fn base(config: SimConfig) -> Simulation {
    base_with(config, 0.5)
}

fn base_with(config: SimConfig, gamma: f64) -> Simulation {
    let c = PairCoefficients {
        restitution: 0.3,
        static_friction: 0.5,
        rolling_friction: 0.2,
        surface_energy: gamma,
    };
    Simulation::new(config, HertzMindlinJkr::default(), MaterialTable::single(Material::default(), c))
        .unwrap()
}

fn boxed() -> SimConfig {
    SimConfig {
        domain: Domain { min: [0.0; 3], max: [0.04, 0.04, 0.1], periodic: [false; 3] },
        ..SimConfig::default()
    }
}

#[test]
fn poured_pile_comes_to_rest_and_keeps_every_particle() {
    let mut s = base(boxed());
    let fill = RandomFill {
        region: Region { min: [0.0, 0.0, 0.01], max: [0.04, 0.04, 0.09] },
        sizes: SizeDistribution::Mono { radius: 2.5e-3 },
        material: 0,
        target: FillTarget::Count(300),
        seed: 1,
        max_attempts: 10_000,
    };
    s.add_particles(&fill.generate().unwrap()).unwrap();
    s.add_box(Vec3::zeros(), Vec3::new(0.04, 0.04, 0.1), 0).unwrap();
    let settled = SettleDetector::default().run_until_settled(&mut s, 500, 0.05, 3.0).unwrap();
    assert!(settled, "still moving at t = {}", s.time());
    assert_eq!(s.particles().len(), 300);
    assert_eq!(s.removed_count(), 0);
    let top = s.particles().position.iter().map(|x| x.z).fold(0.0, f64::max);
    assert!(top < 0.05, "the pile is down: top at {top}");
    // The walls carry the weight: the floor most of it, the side walls the
    // rest through friction (the Janssen effect).
    // Instantaneous loads ring at the contact frequency; average them.
    let weight: f64 = s.particles().mass.iter().sum::<f64>() * 9.81;
    let (mut carried, mut floor, mut n) = (0.0, 0.0, 0.0);
    for _ in 0..2000 {
        s.step().unwrap();
        carried -= s.wall_loads().iter().map(|l| l.force.z).sum::<f64>();
        floor -= s.wall_loads()[4].force.z; // box-2-min
        n += 1.0;
    }
    let (carried, floor) = (carried / n, floor / n);
    assert!((carried - weight).abs() < 0.01 * weight, "walls carry {carried}, weight {weight}");
    assert!(floor > 0.5 * weight && floor < weight, "floor {floor}");
}

#[test]
fn overlapping_particles_are_rejected() {
    let mut s = base(boxed());
    s.add_particles(&[
        ParticleSpec::at_rest(Vec3::new(0.02, 0.02, 0.02), 2.5e-3, 0),
        ParticleSpec::at_rest(Vec3::new(0.024, 0.02, 0.02), 2.5e-3, 0),
    ])
    .unwrap();
    let e = s.step().unwrap_err();
    assert!(matches!(e, EngineError::InitialOverlap { a: 0, b: 1, .. }), "{e}");
}

#[test]
fn overlaps_the_dynamics_made_are_not_initial_overlaps() {
    // A soft sphere pressed onto another by strong gravity overlaps it by
    // about a tenth of its radius. Adding a wall or a particle mid-run
    // prepares the simulation again: only pairs with a new particle are
    // checked (a settled cohesive bed would otherwise be refused, as the
    // furrow's opener was).
    let config = SimConfig { gravity: Vec3::new(0.0, 0.0, -200.0), ..boxed() };
    let soft = Material { shear_modulus: 1e5, ..Material::default() };
    let c = PairCoefficients {
        restitution: 0.3,
        static_friction: 0.5,
        rolling_friction: 0.2,
        surface_energy: 0.0,
    };
    let mut s = Simulation::new(config, HertzMindlinJkr::default(), MaterialTable::single(soft, c)).unwrap();
    s.add_particles(&[
        ParticleSpec::at_rest(Vec3::new(0.02, 0.02, 0.0025), 2.5e-3, 0),
        ParticleSpec::at_rest(Vec3::new(0.02, 0.02, 0.0075), 2.5e-3, 0),
    ])
    .unwrap();
    s.add_box(Vec3::zeros(), Vec3::new(0.04, 0.04, 0.1), 0).unwrap();
    s.run(20_000).unwrap();
    let p = s.particles();
    let overlap = 5e-3 - (p.position[0] - p.position[1]).norm();
    assert!(overlap > 0.05 * 2.5e-3, "overlap {overlap}");
    s.add_wall(Wall::plane("late", Vec3::new(0.0, 0.0, 0.09), -Vec3::z(), 0)).unwrap();
    s.step().unwrap();
    // A new particle overlapping an old one is still refused.
    s.add_particles(&[ParticleSpec::at_rest(Vec3::new(0.02, 0.0235, 0.0075), 2.5e-3, 0)]).unwrap();
    let e = s.step().unwrap_err();
    assert!(matches!(e, EngineError::InitialOverlap { .. }), "{e}");
}

#[test]
fn particle_outside_the_domain_is_rejected() {
    let mut s = base(boxed());
    s.add_particles(&[ParticleSpec::at_rest(Vec3::new(0.02, 0.02, 0.5), 2.5e-3, 0)]).unwrap();
    assert!(matches!(s.step().unwrap_err(), EngineError::OutsideDomain { id: 0, .. }));
}

#[test]
fn time_step_above_the_limit_is_rejected_unless_allowed() {
    let cfg = SimConfig { time_step: Some(1e-3), ..boxed() };
    let mut s = base(cfg.clone());
    s.add_particles(&[ParticleSpec::at_rest(Vec3::new(0.02, 0.02, 0.02), 2.5e-3, 0)]).unwrap();
    let e = s.step().unwrap_err();
    assert!(matches!(e, EngineError::UnstableTimeStep { .. }));
    assert!(e.to_string().contains("allow_unstable_time_step"), "{e}");
    let mut s = base(SimConfig { allow_unstable_time_step: true, ..cfg });
    s.add_particles(&[ParticleSpec::at_rest(Vec3::new(0.02, 0.02, 0.02), 2.5e-3, 0)]).unwrap();
    s.step().unwrap();
}

#[test]
fn nan_during_a_run_stops_with_step_and_particle() {
    let mut s = base(boxed());
    s.add_particles(&[
        ParticleSpec::at_rest(Vec3::new(0.01, 0.02, 0.02), 2.5e-3, 0),
        ParticleSpec::at_rest(Vec3::new(0.03, 0.02, 0.02), 2.5e-3, 0),
    ])
    .unwrap();
    s.run(10).unwrap();
    s.particles_mut().velocity[1].x = f64::NAN;
    let e = s.run(10).unwrap_err();
    match e {
        EngineError::NonFinite { step, id, .. } => {
            assert_eq!(step, 11);
            assert_eq!(id, 1);
        }
        other => panic!("unexpected {other}"),
    }
}

/// A law that goes wrong on touching a wall: the NaN appears in the wall
/// pass's kick, in the middle of a run (where that pass also begins the
/// next step).
struct PoisonedWalls(HertzMindlinJkr);

impl dem_engine::dem_contact::ContactLaw for PoisonedWalls {
    fn evaluate(&self, ctx: &mut dem_engine::dem_contact::ContactContext<'_>) {
        self.0.evaluate(ctx);
        if ctx.geometry.radius_j.is_infinite() && ctx.geometry.overlap > 0.0 {
            ctx.forces.normal_elastic = f64::NAN;
        }
    }
}

#[test]
fn nan_from_a_wall_mid_run_stops_as_the_steps_one_by_one_do() {
    let sim = || {
        let table = MaterialTable::single(Material::default(), PairCoefficients::default());
        let mut s = Simulation::new(boxed(), PoisonedWalls(HertzMindlinJkr::default()), table).unwrap();
        s.add_particles(&[
            ParticleSpec::at_rest(Vec3::new(0.01, 0.02, 0.05), 2.5e-3, 0),
            ParticleSpec::at_rest(Vec3::new(0.03, 0.02, 0.02), 2.5e-3, 0),
        ])
        .unwrap();
        s.add_wall(Wall::plane("floor", Vec3::zeros(), Vec3::z(), 0)).unwrap();
        s
    };
    let mut by_run = sim();
    let e_run = by_run.run(1_000_000).unwrap_err();
    let mut by_steps = sim();
    let e_steps = loop {
        if let Err(e) = by_steps.step() {
            break e;
        }
    };
    match (&e_run, &e_steps) {
        (
            EngineError::NonFinite { step, id, quantity },
            EngineError::NonFinite { step: step_b, id: id_b, quantity: quantity_b },
        ) => {
            // Particle 1, lower, lands first, after some steps of falling.
            assert!(*step > 100, "{e_run}");
            assert_eq!((step, id, quantity), (step_b, id_b, quantity_b));
            assert_eq!((*id, *quantity), (1, "velocity"));
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn bad_config_fields_are_named() {
    let c = SimConfig { rayleigh_fraction: 0.0, ..SimConfig::default() };
    let e = Simulation::new(
        c,
        HertzMindlinJkr::default(),
        MaterialTable::single(Material::default(), Default::default()),
    )
    .err()
    .unwrap();
    assert!(e.to_string().starts_with("rayleigh_fraction"), "{e}");
    let c = SimConfig {
        domain: Domain { min: [0.0; 3], max: [1.0, -1.0, 1.0], periodic: [false; 3] },
        ..SimConfig::default()
    };
    let e = Simulation::new(
        c,
        HertzMindlinJkr::default(),
        MaterialTable::single(Material::default(), Default::default()),
    )
    .err()
    .unwrap();
    assert!(e.to_string().starts_with("domain.max[1]"), "{e}");
    let bad =
        MaterialTable::single(Material { poisson_ratio: 0.7, ..Default::default() }, Default::default());
    let e = Simulation::new(SimConfig::default(), HertzMindlinJkr::default(), bad).err().unwrap();
    assert!(e.to_string().contains("poisson_ratio"), "{e}");
}

fn stl_path(name: &str, bytes: &[u8]) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("dem-stl-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

const ASCII: &str = "solid square
facet normal 0 0 1
 outer loop
  vertex 0 0 0
  vertex 10 0 0
  vertex 10 10 0
 endloop
endfacet
facet normal 0 0 1
 outer loop
  vertex 0 0 0
  vertex 10 10 0
  vertex 0 10 0
 endloop
endfacet
endsolid square
";

fn binary(tris: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let mut b = vec![0u8; 80];
    b.extend_from_slice(&(tris.len() as u32).to_le_bytes());
    for t in tris {
        b.extend_from_slice(&[0u8; 12]);
        for v in t {
            for c in v {
                b.extend_from_slice(&c.to_le_bytes());
            }
        }
        b.extend_from_slice(&[0u8; 2]);
    }
    b
}

#[test]
fn stl_ascii_and_binary_read_to_the_same_mesh() {
    let a = read_stl(&stl_path("a.stl", ASCII.as_bytes()), 1e-3).unwrap();
    let tris = [
        [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0], [10.0, 10.0, 0.0]],
        [[0.0, 0.0, 0.0], [10.0, 10.0, 0.0], [0.0, 10.0, 0.0]],
    ];
    let b = read_stl(&stl_path("b.stl", &binary(&tris)), 1e-3).unwrap();
    assert_eq!(a.triangles.len(), 2);
    assert_eq!(a.vertices.len(), 4, "shared vertices merged");
    assert_eq!(a.edge_count, 5, "the diagonal is shared");
    for (x, y) in a.vertices.iter().zip(&b.vertices) {
        assert!((x - y).norm() < 1e-12);
    }
    assert!((a.vertices[2].x - 0.01).abs() < 1e-15, "millimetres scaled to metres");
}

#[test]
fn bad_stl_files_are_rejected_with_reasons() {
    let empty = read_stl(&stl_path("empty.stl", b""), 1.0).unwrap_err();
    assert!(empty.to_string().contains("empty"), "{empty}");
    let cut = &ASCII[..ASCII.rfind(" endloop").unwrap()];
    let e = read_stl(&stl_path("cut.stl", cut.as_bytes()), 1.0).unwrap_err();
    assert!(e.to_string().contains("truncated"), "{e}");
    let mut bin = binary(&[[[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]]);
    bin.truncate(bin.len() - 10);
    bin[0] = 0xff; // not text either
    let e = read_stl(&stl_path("cut.bin.stl", &bin), 1.0).unwrap_err();
    assert!(e.to_string().contains("binary"), "{e}");
    let degenerate = binary(&[[[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]]]);
    let e = read_stl(&stl_path("flat.stl", &degenerate), 1.0).unwrap_err();
    assert!(e.to_string().contains("degenerate"), "{e}");
    let none = read_stl(&stl_path("none.stl", &binary(&[])), 1.0).unwrap_err();
    assert!(none.to_string().contains("no triangles"), "{none}");
    assert!(TriMesh::from_triangles("x", &[]).is_err());
}

#[test]
fn lateral_wall_removal_releases_the_particles() {
    // Gravity tilted towards the lateral wall at x = 0; no cohesion, so the
    // lateral wall must carry the x-load rather than floor adhesion.
    let mut s = base_with(SimConfig { gravity: Vec3::new(-9.81, 0.0, -9.81), ..boxed() }, 0.0);
    s.add_particles(&[ParticleSpec::at_rest(Vec3::new(0.00249, 0.02, 0.00249), 2.5e-3, 0)]).unwrap();
    s.add_wall(Wall::plane("floor", Vec3::zeros(), Vec3::z(), 0)).unwrap();
    let motion = WallMotion { removal_time: Some(0.01), ..Default::default() };
    s.add_wall(Wall::plane("lateral", Vec3::zeros(), Vec3::x(), 0).with_motion(motion)).unwrap();
    s.run_until(0.009).unwrap();
    assert!(s.wall_loads()[1].force.x < 0.0, "the particle leans on the wall");
    s.run_until(0.2).unwrap();
    // Without the lateral wall the particle leaves the domain at x = 0.
    assert_eq!(s.removed_count(), 1);
    assert!(s.particles().is_empty());
}

#[test]
fn a_bad_particle_in_a_batch_adds_none_of_it() {
    let mut s = base(boxed());
    let first = s.add_particles(&[ParticleSpec::at_rest(Vec3::new(0.01, 0.01, 0.01), 0.002, 0)]).unwrap();
    assert_eq!(first, vec![0]);
    let lattice = dem_engine::insertion::Lattice {
        origin: [0.005, 0.005, 0.02],
        spacing: 0.006,
        counts: [3, 3, 2],
        radius: 0.002,
        material: 0,
        jitter: [0.0005, 0.0005, 0.0],
        seed: 3,
    };
    // The 8th particle of the batch is bad: nothing of the batch stays.
    let bad = lattice.sites().enumerate().map(|(k, mut p)| {
        if k == 7 {
            p.radius = -1.0;
        }
        p
    });
    let e = s.extend_particles(bad).unwrap_err();
    assert!(e.to_string().starts_with("particles[7].radius"), "{e}");
    assert_eq!(s.particles().len(), 1);
    let e = s
        .add_particles(&[
            ParticleSpec::at_rest(Vec3::new(0.02, 0.02, 0.02), 0.002, 0),
            ParticleSpec::at_rest(Vec3::new(0.03, 0.02, 0.02), 0.002, 9),
        ])
        .unwrap_err();
    assert!(e.to_string().starts_with("particles[1].material"), "{e}");
    assert_eq!(s.particles().len(), 1);
    // A good batch gets the ids after the first particle's, consecutive,
    // and the lattice's sites in its documented order.
    let ids = s.extend_particles(lattice.sites()).unwrap();
    assert_eq!(ids, 1..19);
    let p = s.particles();
    assert_eq!(p.id[1..], (1..19).collect::<Vec<u64>>()[..]);
    for (k, x) in p.position[1..].iter().enumerate() {
        let site = [k % 3, k / 3 % 3, k / 9];
        for a in 0..3 {
            let centre = lattice.origin[a] + site[a] as f64 * lattice.spacing;
            assert!((x[a] - centre).abs() <= lattice.jitter[a], "particle {k} axis {a}: {x:?}");
        }
    }
    assert_eq!(lattice.sites().len(), 18);
    // The sites and their displacements against the documented rule
    // written out: x fastest, then y, then z, one seeded draw per jittered
    // axis in that order (what `generate` gave before it used `sites`).
    let mut rng = Rng::new(lattice.seed);
    let mut expect = Vec::new();
    for k in 0..lattice.counts[2] {
        for j in 0..lattice.counts[1] {
            for i in 0..lattice.counts[0] {
                let mut x =
                    Vec3::new(i as f64, j as f64, k as f64) * lattice.spacing + Vec3::from(lattice.origin);
                for a in 0..3 {
                    if lattice.jitter[a] > 0.0 {
                        x[a] += rng.range(-lattice.jitter[a], lattice.jitter[a]);
                    }
                }
                expect.push(x);
            }
        }
    }
    let got: Vec<Vec3> = lattice.sites().map(|p| p.position).collect();
    assert_eq!(got, expect);
    assert_eq!(p.position[1..], expect[..]);
}
