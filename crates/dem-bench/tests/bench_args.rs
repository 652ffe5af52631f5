//! The options of `dem-bench-bed`: parsed as written, written as parsed,
//! and bad ones refused with the option named.

use dem_bench::args::BedArgs;
use dem_bench::bed::BedModel;
use dem_engine::PairKernel;

fn parse(s: &str) -> Result<BedArgs, String> {
    BedArgs::parse(s.split_whitespace().map(String::from))
}

#[test]
fn options_parse_in_both_spellings_and_round_trip() {
    let a = parse("--n 40 --model=jkr --threads 2 --settle=100 --steps 7 --kernel scalar").unwrap();
    assert_eq!(
        a,
        BedArgs {
            n: 40,
            model: BedModel::Jkr,
            threads: Some(2),
            settle: 100,
            steps: 7,
            paired: false,
            kernel: PairKernel::Scalar
        }
    );
    assert_eq!(BedArgs::parse(a.to_args()).unwrap(), a);
    let p = parse("--paired --threads=3").unwrap();
    assert_eq!((p.paired, p.threads), (true, Some(3)));
    assert_eq!(BedArgs::parse(p.to_args()).unwrap(), p);
    let d = parse("").unwrap();
    assert_eq!(d, BedArgs::default());
    assert_eq!(BedArgs::parse(d.to_args()).unwrap(), d);
}

#[test]
fn bad_options_name_the_option() {
    assert!(parse("--n").unwrap_err().contains("--n: missing value"));
    assert!(parse("--steps ten").unwrap_err().contains("--steps: 'ten'"));
    assert!(parse("--model dry").unwrap_err().contains("--model: 'dry'"));
    assert!(parse("--kernel simd").unwrap_err().contains("--kernel: 'simd'"));
    assert!(parse("--threads 0").unwrap_err().contains("--threads"));
    assert!(parse("--seed 3").unwrap_err().contains("unknown option '--seed'"));
    assert!(parse("--paired=yes").unwrap_err().contains("--paired takes no value"));
    assert!(parse("--paired --threads 1").unwrap_err().contains("at least 2"));
    // A particle count typed as the side: 2000³ would be 8e9 particles.
    let e = parse("--n 2000").unwrap_err();
    assert!(e.contains("--n: 2000 is the lattice's side") && e.contains("8.0e9"), "{e}");
    assert!(parse("--n 200").is_ok());
}

#[test]
fn the_report_carries_the_process_memory_where_linux_gives_it() {
    let r = dem_bench::args::run_bed_with(&BedArgs {
        n: 2,
        settle: 2,
        steps: 2,
        threads: Some(1),
        ..Default::default()
    })
    .unwrap();
    assert_eq!(r.particles, 8);
    if cfg!(target_os = "linux") {
        let (base, peak) = (r.baseline_rss_bytes.unwrap(), r.peak_rss_bytes.unwrap());
        assert!(base > 0 && peak >= base, "baseline {base}, peak {peak}");
    }
}

/// The timed steps run in segments, each timed: the bits are those of one
/// run of all the steps, and the fastest segment's rate is at least the
/// whole run's (a rate over all segments is a weighted mean of theirs).
#[test]
fn the_timed_steps_run_in_segments_that_change_no_bit() {
    use dem_bench::bed::{build_bed, run_bed, state_hash, SEGMENTS};
    let (settle, steps) = (30, 45);
    let r = run_bed(3, BedModel::Jkr, settle, steps).unwrap();
    // 45 steps in segments of ⌈45 / 20⌉ = 3.
    assert_eq!((SEGMENTS, r.segments), (20, 15));
    assert!(r.quiet_particle_steps_per_s >= r.particle_steps_per_s, "{r:?}");
    let mut one = build_bed(3, BedModel::Jkr).unwrap();
    one.run(settle + steps).unwrap();
    assert_eq!(r.state_hash, format!("{:016x}", state_hash(&one)));
}

/// One thread against two on one bed, segment by segment: the final state
/// is that of one run of all the steps (the pools change nothing
/// computed), every segment is timed on both, and the figures agree with
/// each other.
#[test]
fn the_paired_run_times_both_thread_counts_on_one_bed() {
    use dem_bench::bed::{build_bed, state_hash};
    use dem_bench::paired::run_paired;
    let (settle, steps) = (20, 12);
    let r = run_paired(3, BedModel::Hertz, settle, steps, [1, 2]).unwrap();
    assert_eq!((r.threads, r.steps, r.segments), ([1, 2], 12, 12));
    assert_eq!(r.segment_ratios.len(), 12);
    let (lo, hi) = r.segment_ratios.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(lo <= r.median_ratio && r.median_ratio <= hi, "{r:?}");
    for c in 0..2 {
        assert!(r.quiet_particle_steps_per_s[c] >= r.particle_steps_per_s[c], "{r:?}");
        let rate = r.particles as f64 * steps as f64 / r.seconds[c];
        assert!((rate - r.particle_steps_per_s[c]).abs() <= 1e-9 * rate, "{r:?}");
    }
    let mut one = build_bed(3, BedModel::Hertz).unwrap();
    one.run(settle + 2 * steps).unwrap();
    assert_eq!(r.state_hash, format!("{:016x}", state_hash(&one)));
}
