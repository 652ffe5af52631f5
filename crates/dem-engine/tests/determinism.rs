//! Bitwise determinism across thread counts, and exact checkpoint/restart.

use dem_engine::bench_bed::state_hash;
use dem_engine::dem_contact::{HertzMindlinJkr, Material, PairCoefficients, Vec3};
use dem_engine::insertion::{FillTarget, RandomFill, SizeDistribution};
use dem_engine::walls::TriMesh;
use dem_engine::*;

/// A cohesive pour into a box with a mesh ramp, small blocks so that the
/// parallel loop has many of them (and far pairs across the periodic axis).
fn pour() -> Simulation {
    pour_with(32)
}

fn pour_with(min_block: usize) -> Simulation {
    let config = SimConfig {
        domain: Domain { min: [0.0, 0.0, 0.0], max: [0.06, 0.03, 0.08], periodic: [false, true, false] },
        min_block,
        ..SimConfig::default()
    };
    let c = PairCoefficients {
        restitution: 0.3,
        static_friction: 0.4,
        rolling_friction: 0.1,
        surface_energy: 1.0,
    };
    let mut s =
        Simulation::new(config, HertzMindlinJkr::default(), MaterialTable::single(Material::default(), c))
            .unwrap();
    let fill = RandomFill {
        region: Region { min: [0.002, 0.0, 0.01], max: [0.058, 0.03, 0.078] },
        sizes: SizeDistribution::Uniform { min: 1.5e-3, max: 2.5e-3 },
        material: 0,
        target: FillTarget::Count(700),
        seed: 3,
        max_attempts: 100_000,
    };
    s.add_particles(&fill.generate().unwrap()).unwrap();
    s.add_wall(Wall::plane("floor", Vec3::zeros(), Vec3::z(), 0)).unwrap();
    s.add_wall(Wall::plane("left", Vec3::zeros(), Vec3::x(), 0)).unwrap();
    s.add_wall(Wall::plane("right", Vec3::new(0.06, 0.0, 0.0), -Vec3::x(), 0)).unwrap();
    let ramp = TriMesh::from_triangles(
        "ramp",
        &[
            [Vec3::new(0.0, -0.01, 0.03), Vec3::new(0.03, -0.01, 0.005), Vec3::new(0.03, 0.04, 0.005)],
            [Vec3::new(0.0, -0.01, 0.03), Vec3::new(0.03, 0.04, 0.005), Vec3::new(0.0, 0.04, 0.03)],
        ],
    )
    .unwrap();
    let motion = WallMotion { velocity: Vec3::new(0.0, 0.0, 0.05), start_time: 0.02, ..Default::default() };
    s.add_wall(Wall::mesh("ramp", ramp, 0).with_motion(motion)).unwrap();
    s
}

fn with_threads<T: Send>(n: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap().install(f)
}

#[test]
fn thread_count_does_not_change_a_single_bit() {
    // Small blocks: pairs reach over several blocks. Large ones: each
    // block's pairs reach only the next block, and there are few blocks.
    for (min_block, reach) in [(32, 4), (256, 1)] {
        let run = || {
            let mut s = pour_with(min_block);
            s.run(10_000).unwrap();
            assert!(s.rebuild_count() > 5);
            assert_eq!(s.neighbors().reach, reach, "min_block {min_block}");
            (state_hash(&s), s.wall_loads().to_vec(), s.particles().len())
        };
        let one = with_threads(1, run);
        let two = with_threads(2, run);
        let three = with_threads(3, run);
        assert_eq!(one, two, "min_block {min_block}");
        assert_eq!(one, three, "min_block {min_block}");
    }
}

#[test]
fn checkpoint_restart_equals_an_uninterrupted_run() {
    let dir = std::env::temp_dir().join(format!("dem-ckpt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("state.json");
    let mut straight = pour();
    straight.run(3000).unwrap();
    let mut first = pour();
    first.run(1700).unwrap();
    first.save_checkpoint(&path).unwrap();
    drop(first);
    let mut resumed = Simulation::restore(&path, HertzMindlinJkr::default()).unwrap();
    resumed.run(1300).unwrap();
    assert_eq!(state_hash(&straight), state_hash(&resumed));
    assert_eq!(straight.wall_loads(), resumed.wall_loads());
    assert_eq!(straight.time().to_bits(), resumed.time().to_bits());

    // A law that needs other stored history parts is refused, by name.
    let epsd = HertzMindlinJkr {
        rolling: dem_engine::dem_contact::RollingResistance::Epsd(Default::default()),
        ..Default::default()
    };
    let err = Simulation::restore(&path, epsd).err().expect("refused").to_string();
    assert!(err.contains("state.json") && err.contains("restore with the law"), "{err}");
    // So is another format.
    let text =
        std::fs::read_to_string(&path).unwrap().replace("dem-engine-checkpoint-2", "dem-engine-checkpoint-1");
    std::fs::write(&path, text).unwrap();
    let err = Simulation::restore(&path, HertzMindlinJkr::default()).err().expect("refused").to_string();
    assert!(err.contains("dem-engine-checkpoint-1"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
