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
