//! Bitwise determinism across thread counts, and exact checkpoint/restart.

use dem_engine::dem_contact::{HertzMindlinJkr, Material, PairCoefficients, Vec3};
use dem_engine::insertion::{FillTarget, RandomFill, SizeDistribution};
use dem_engine::observe::state_hash;
use dem_engine::walls::TriMesh;
use dem_engine::*;

/// A cohesive pour into a box with a mesh ramp, small blocks so that the
/// parallel loop has many of them (and far pairs across the periodic axis).
fn pour() -> Simulation {
    pour_with(32)
}

fn pour_with(min_block: usize) -> Simulation {
    pour_from(SimConfig { min_block, ..pour_config() })
}

fn pour_config() -> SimConfig {
    SimConfig {
        domain: Domain { min: [0.0, 0.0, 0.0], max: [0.06, 0.03, 0.08], periodic: [false, true, false] },
        min_block: 32,
        ..SimConfig::default()
    }
}

fn pour_from(config: SimConfig) -> Simulation {
    let region = Region { min: [0.002, 0.0, 0.01], max: [0.058, 0.03, 0.078] };
    let mut s = cohesive_box(config, region, 700, 3, 0.06);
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

/// A cohesive fill of `count` particles in `region`, a floor and walls at
/// x = 0 and x = `right`.
fn cohesive_box(config: SimConfig, region: Region, count: usize, seed: u64, right: f64) -> Simulation {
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
        region,
        sizes: SizeDistribution::Uniform { min: 1.5e-3, max: 2.5e-3 },
        material: 0,
        target: FillTarget::Count(count),
        seed,
        max_attempts: 100_000,
    };
    s.add_particles(&fill.generate().unwrap()).unwrap();
    s.add_wall(Wall::plane("floor", Vec3::zeros(), Vec3::z(), 0)).unwrap();
    s.add_wall(Wall::plane("left", Vec3::zeros(), Vec3::x(), 0)).unwrap();
    s.add_wall(Wall::plane("right", Vec3::new(right, 0.0, 0.0), -Vec3::x(), 0)).unwrap();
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

/// A low layer spread along x in a domain tallest in z, with a moving
/// mesh: its re-sorts order the particles along x (`Grid::adapt_order`),
/// and a run restored from a checkpoint keeps that order and equals the
/// uninterrupted one, on one thread and on two.
#[test]
fn an_adapted_axis_order_survives_a_checkpoint() {
    let make = || {
        let config = SimConfig {
            domain: Domain { min: [0.0, 0.0, 0.0], max: [0.16, 0.03, 0.25], periodic: [false, true, false] },
            min_block: 32,
            sort_every: 4,
            ..SimConfig::default()
        };
        let region = Region { min: [0.002, 0.0, 0.002], max: [0.158, 0.03, 0.04] };
        let mut s = cohesive_box(config, region, 600, 4, 0.16);
        let plate = TriMesh::rectangle(0, 0.1585, [-0.01, 0.0], [0.04, 0.05]);
        let motion = WallMotion { velocity: Vec3::new(-0.2, 0.0, 0.0), ..Default::default() };
        s.add_wall(Wall::mesh("plough", plate, 0).with_motion(motion)).unwrap();
        s
    };
    let dir = std::env::temp_dir().join(format!("dem-ckpt-order-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("state.json");
    let run = |threads: usize| {
        with_threads(threads, || {
            let mut straight = make();
            straight.run(1500).unwrap();
            let mut first = make();
            first.run(700).unwrap();
            first.save_checkpoint(&path).unwrap();
            let adapted = first.grid().unwrap().order;
            drop(first);
            let mut resumed = Simulation::restore(&path, HertzMindlinJkr::default()).unwrap();
            assert_eq!(resumed.grid().unwrap().order, adapted);
            resumed.run(800).unwrap();
            assert_eq!(state_hash(&straight), state_hash(&resumed));
            assert_eq!(straight.wall_loads(), resumed.wall_loads());
            (adapted, state_hash(&straight))
        })
    };
    let (adapted, one) = run(1);
    // The domain's cells make z slowest by default; the layer spans 27
    // cells of x and 7 of z: x slowest, the periodic y fastest.
    let default =
        Grid::new(&Domain { min: [0.0; 3], max: [0.16, 0.03, 0.25], periodic: [false, true, false] }, 0.0058)
            .unwrap()
            .order;
    assert_eq!(default, [2, 0, 1]);
    assert_eq!(adapted, [0, 2, 1]);
    assert_eq!(run(2).1, one);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Inside `run`, each wall pass begins the next step (its first half kick
/// and drift): the result must be that of the steps taken one by one, with
/// a moving mesh, a removal region taking particles out, periodic wraps and
/// rebuilds on the way, on one thread and on two.
#[test]
fn a_run_equals_its_steps_taken_one_by_one() {
    // Particles that come down near the right wall's foot are removed.
    let leaky = || {
        pour_from(SimConfig {
            removal_regions: vec![Region { min: [0.045, 0.0, 0.0], max: [0.06, 0.03, 0.012] }],
            ..pour_config()
        })
    };
    for threads in [1, 2] {
        let (by_run, by_steps) = with_threads(threads, || {
            let mut a = leaky();
            a.run(2500).unwrap();
            a.run_until(a.time() + 500.0 * a.time_step()).unwrap();
            let mut b = leaky();
            for _ in 0..3000 {
                b.step().unwrap();
            }
            (a, b)
        });
        assert!(by_run.removed_count() > 0 && by_run.rebuild_count() > 5, "{threads} threads");
        assert_eq!(by_run.step_count(), 3000);
        assert_eq!(state_hash(&by_run), state_hash(&by_steps), "{threads} threads");
        assert_eq!(by_run.wall_loads(), by_steps.wall_loads(), "{threads} threads");
        assert_eq!(by_run.removed_count(), by_steps.removed_count());
        assert_eq!(by_run.rebuild_count(), by_steps.rebuild_count());
        assert_eq!(by_run.time().to_bits(), by_steps.time().to_bits());
    }
}

/// The phase counters count every step, see the fused first pass inside a
/// run (a step's own first pass runs only at each `run` call's first
/// step, but at every `step` call), and change no bit.
#[test]
fn counters_time_the_phases_and_change_no_bit() {
    use std::time::Duration;
    let mut plain = pour();
    plain.run(400).unwrap();
    let mut counted = pour();
    counted.run(100).unwrap();
    assert_eq!(counted.phase_times(), PhaseTimes::default(), "off by default");
    counted.enable_counters(true);
    counted.run(200).unwrap();
    let t = counted.phase_times();
    assert_eq!(t.steps, 200);
    assert!(t.pair_loop > Duration::ZERO && t.wall_pass > Duration::ZERO, "{t:?}");
    // One first pass of its own for the whole run.
    assert_eq!(t.first_passes, 1);
    counted.reset_phase_times();
    for _ in 0..100 {
        counted.step().unwrap();
    }
    let t = counted.phase_times();
    assert_eq!((t.steps, t.first_passes), (100, 100));
    assert!(t.first_pass > Duration::ZERO);
    assert_eq!(state_hash(&plain), state_hash(&counted));
}

/// The four-lane pair kernel (AVX2) gives the scalar kernel's bits: a
/// cohesive pour with rolling resistance, far pairs and walls, and the
/// same pour without cohesion (the Hertz lanes), on one thread and on two.
#[test]
fn four_lane_pair_loop_keeps_every_bit() {
    let hertz = PairCoefficients {
        restitution: 0.5,
        static_friction: 0.5,
        rolling_friction: 0.2,
        surface_energy: 0.0,
    };
    for cohesive in [true, false] {
        for threads in [1, 2] {
            let run = |kernel: PairKernel| {
                with_threads(threads, || {
                    let mut s = pour();
                    if !cohesive {
                        s.set_pair(0, 0, hertz).unwrap();
                    }
                    s.set_pair_kernel(kernel);
                    s.run(4000).unwrap();
                    let contacts = dem_engine::observe::coordination_number(&s);
                    (state_hash(&s), s.wall_loads().to_vec(), s.four_lane_pairs(), contacts)
                })
            };
            let (scalar, four) = (run(PairKernel::Scalar), run(PairKernel::Auto));
            assert!(!scalar.2);
            assert!(scalar.3 > 2.0, "a packed pour: {} contacts a particle", scalar.3);
            #[cfg(target_arch = "x86_64")]
            assert_eq!(four.2, std::arch::is_x86_feature_detected!("avx2"));
            assert_eq!((scalar.0, &scalar.1), (four.0, &four.1), "cohesive {cohesive}, {threads} threads");
        }
    }
}
