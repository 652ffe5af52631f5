//! Neighbour-list rebuilds keep every pair's contact history: the in-place
//! rebuild (block by block) and the full one after a re-sort, with the
//! optional history parts (rolling spring, largest overlap) stored.

use std::collections::BTreeMap;

use dem_engine::dem_contact::{
    ContactHistory, EpsdParams, HertzMindlinJkr, Material, PairCoefficients, PlasticUnloading,
    RollingResistance, Vec3,
};
use dem_engine::insertion::{FillTarget, RandomFill, SizeDistribution};
use dem_engine::*;

type Key = (u64, u64);

/// Histories by particle ids (lower id first; vectors as seen from it).
fn by_ids<L: dem_engine::dem_contact::ContactLaw>(s: &Simulation<L>) -> BTreeMap<Key, ContactHistory> {
    let p = s.particles();
    s.neighbors()
        .histories()
        .filter(|(_, _, h)| *h != ContactHistory::default())
        .map(|(i, j, mut h)| {
            let (a, b) = (p.id[i], p.id[j]);
            if a > b {
                h.tangential = -h.tangential;
                h.rolling = -h.rolling;
                ((b, a), h)
            } else {
                ((a, b), h)
            }
        })
        .collect()
}

fn heap() -> Simulation<HertzMindlinJkr> {
    let config = SimConfig {
        domain: Domain { min: [0.0, 0.0, 0.0], max: [0.05, 0.03, 0.06], periodic: [false, true, false] },
        min_block: 32,
        ..SimConfig::default()
    };
    let c = PairCoefficients {
        restitution: 0.3,
        static_friction: 0.5,
        rolling_friction: 0.2,
        surface_energy: 0.5,
    };
    let law = HertzMindlinJkr {
        rolling: RollingResistance::Epsd(EpsdParams::default()),
        plastic: PlasticUnloading { ratio: 0.3 },
        ..Default::default()
    };
    let mut s = Simulation::new(config, law, MaterialTable::single(Material::default(), c)).unwrap();
    let fill = RandomFill {
        region: Region { min: [0.002, 0.0, 0.002], max: [0.048, 0.03, 0.058] },
        sizes: SizeDistribution::Uniform { min: 1.5e-3, max: 2.5e-3 },
        material: 0,
        target: FillTarget::Count(500),
        seed: 11,
        max_attempts: 100_000,
    };
    s.add_particles(&fill.generate().unwrap()).unwrap();
    s.add_box(Vec3::zeros(), Vec3::new(0.05, 0.03, 0.06), 0).unwrap();
    s
}

#[test]
fn rebuilds_in_place_and_after_a_resort_keep_every_history() {
    let mut s = heap();
    s.run(4000).unwrap();
    let before = by_ids(&s);
    // Enough live contacts, with every optional part in use.
    assert!(before.len() > 300, "{} contacts", before.len());
    assert!(before.values().any(|h| h.rolling != Vec3::zeros()));
    assert!(before.values().any(|h| h.max_overlap > 0.0));
    assert!(before.values().any(|h| h.tangential != Vec3::zeros()));

    s.rebuild_neighbors().unwrap();
    assert_eq!(by_ids(&s), before, "in-place rebuild");
    let order_before: Vec<u64> = s.particles().id.clone();
    s.resort().unwrap();
    // The particles settled across cells, so the re-sort renumbered them
    // (and swapped the order of some pairs).
    let order_after = &s.particles().id;
    let moved = order_before.iter().zip(order_after).filter(|(a, b)| a != b).count();
    assert!(moved > 50, "only {moved} particles renumbered");
    assert_eq!(by_ids(&s), before, "full rebuild after a re-sort");
}

/// One sphere of radius 2.5 mm at x = 20 mm, no gravity, and a plane at
/// x = 0 facing it (17.5 mm away: outside every candidate list).
fn sphere_and_far_plane() -> (Simulation<HertzMindlinJkr>, usize) {
    let config = SimConfig {
        domain: Domain { min: [-0.05, -0.05, -0.05], max: [0.1, 0.05, 0.05], periodic: [false; 3] },
        gravity: Vec3::zeros(),
        ..SimConfig::default()
    };
    let table = MaterialTable::single(Material::default(), PairCoefficients::default());
    let mut s = Simulation::new(config, HertzMindlinJkr::default(), table).unwrap();
    s.add_particles(&[ParticleSpec::at_rest(Vec3::new(0.02, 0.0, 0.0), 2.5e-3, 0)]).unwrap();
    let w = s.add_wall(Wall::plane("pusher", Vec3::zeros(), Vec3::x(), 0)).unwrap();
    s.run(10).unwrap();
    assert_eq!(s.wall_contact_count(), 0);
    (s, w)
}

#[test]
fn a_plane_moved_through_wall_mut_is_felt_at_once() {
    // Moving a plane's geometry by hand (not by its motion) triggers no
    // rebuild: the plane candidate lists notice and every plane is checked.
    let (mut s, w) = sphere_and_far_plane();
    if let WallShape::Plane(p) = &mut s.wall_mut(w).shape {
        p.point = Vec3::new(0.018, 0.0, 0.0); // 0.5 mm into the sphere
    }
    s.step().unwrap();
    assert_eq!(s.wall_contact_count(), 1);
    assert!(s.wall_loads()[w].force.x < 0.0, "{:?}", s.wall_loads()[w].force);
    assert!(s.particles().velocity[0].x > 0.0);
}

#[test]
fn a_plane_driven_by_its_motion_pushes_a_sphere_it_started_far_from() {
    // The plane's displacement since the last build counts in the rebuild
    // rule, so the sphere enters the candidate lists before it is touched.
    let (mut s, w) = sphere_and_far_plane();
    let t0 = s.time();
    s.wall_mut(w).motion =
        WallMotion { velocity: Vec3::new(1.0, 0.0, 0.0), start_time: t0, ..Default::default() };
    let mut touched = false;
    while s.time() < t0 + 0.03 {
        s.step().unwrap();
        touched |= s.wall_contact_count() > 0;
        let plane_x = s.time() - t0;
        let front = s.particles().position[0].x - 2.5e-3;
        // Never more than a tenth of the radius into the plane.
        assert!(front > plane_x - 2.5e-4, "t = {}: sphere at {front}, plane at {plane_x}", s.time() - t0);
    }
    assert!(touched);
    assert!(s.particles().velocity[0].x > 0.9, "{}", s.particles().velocity[0].x);
}

/// The grid's counting sort against a plain stable sort by cell number,
/// with particles outside the domain (clamped into the edge cells) and
/// empty cells.
#[test]
fn binning_matches_a_stable_sort_by_cell() {
    let domain = Domain { min: [0.0, 0.0, 0.0], max: [0.05, 0.03, 0.06], periodic: [false, true, false] };
    let mut grid = Grid::new(&domain, 0.007).unwrap();
    let mut rng = Rng::new(5);
    let positions: Vec<Vec3> = (0..3000)
        .map(|_| Vec3::new(rng.range(-0.01, 0.06), rng.range(0.0, 0.03), rng.range(0.0, 0.02)))
        .collect();
    let layout = grid.clone();
    let cell_of = |x: &Vec3| layout.linear(layout.coords(x));
    grid.bin(&positions);
    let mut expect: Vec<u32> = (0..positions.len() as u32).collect();
    expect.sort_by_key(|&i| cell_of(&positions[i as usize]));
    assert_eq!(grid.sorted, expect);
    assert_eq!(grid.cell_start.len(), grid.len() + 1);
    let mut empty = 0;
    for c in 0..grid.len() {
        let members = grid.cell(c);
        assert!(members.iter().all(|&i| cell_of(&positions[i as usize]) == c), "cell {c}");
        empty += members.is_empty() as usize;
    }
    assert!(empty > 0, "the test wants empty cells (z above 0.02 m)");
    // Binning again (fewer particles) reuses the arrays and gives the same.
    grid.bin(&positions[..100]);
    let mut expect: Vec<u32> = (0..100).collect();
    expect.sort_by_key(|&i| cell_of(&positions[i as usize]));
    assert_eq!(grid.sorted, expect);
    assert_eq!(*grid.cell_start.last().unwrap(), 100);
}

/// The re-sort's axis order follows where the particles are: a low heap
/// spread along x in a domain tallest in z is ordered along x; a block as
/// deep as it is long keeps the default; a periodic axis is never slowest.
#[test]
fn the_slowest_axis_is_the_one_the_particles_span_most() {
    let domain = Domain { min: [0.0, 0.0, 0.0], max: [0.25, 0.05, 0.3], periodic: [false, false, false] };
    let mut grid = Grid::new(&domain, 0.006).unwrap();
    assert_eq!(grid.order[0], 2, "by cells per axis z is slowest: {:?}", grid.dims);
    let default = grid.order;
    let mut rng = Rng::new(9);
    let mut cloud = |x: f64, z: f64| -> Vec<Vec3> {
        (0..2000).map(|_| Vec3::new(rng.range(0.0, x), rng.range(0.0, 0.05), rng.range(0.0, z))).collect()
    };
    let low = cloud(0.24, 0.05);
    grid.adapt_order(&low);
    assert_eq!(grid.order, [0, 2, 1]);
    // Spans are then about half a layer along x (fewer particles a layer).
    let span = |g: &Grid, x: &[Vec3]| {
        let mut g = g.clone();
        g.bin(x);
        let rank: Vec<usize> = {
            let mut r = vec![0; x.len()];
            for (k, &i) in g.sorted.iter().enumerate() {
                r[i as usize] = k;
            }
            r
        };
        let mut spans = Vec::new();
        for i in 0..x.len() {
            for j in i + 1..x.len() {
                if (x[i] - x[j]).norm() < 0.006 {
                    spans.push(rank[i].abs_diff(rank[j]));
                }
            }
        }
        spans.sort_unstable();
        spans[spans.len() * 999 / 1000]
    };
    let adapted = span(&grid, &low);
    let mut plain = grid.clone();
    plain.order = default;
    let before = span(&plain, &low);
    assert!(2 * adapted < before + before / 4, "99.9 % span along x {adapted}, along z {before}");
    // Within 1.25 times the default's span: the default stays.
    let block = cloud(0.12, 0.1);
    grid.adapt_order(&block);
    assert_eq!(grid.order, default);
    // Periodic x: never slowest, whatever the particles span.
    let periodic = Domain { periodic: [true, false, false], ..domain };
    let mut grid = Grid::new(&periodic, 0.006).unwrap();
    let default = grid.order;
    assert_eq!(default[2], 0);
    grid.adapt_order(&low);
    assert_eq!(grid.order, default);
}
