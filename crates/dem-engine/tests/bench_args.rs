//! The options of `dem-bench-bed`: parsed as written, written as parsed,
//! and bad ones refused with the option named.

use dem_engine::bench_bed::{BedArgs, BedModel};

fn parse(s: &str) -> Result<BedArgs, String> {
    BedArgs::parse(s.split_whitespace().map(String::from))
}

#[test]
fn options_parse_in_both_spellings_and_round_trip() {
    let a = parse("--n 40 --model=jkr --threads 2 --settle=100 --steps 7").unwrap();
    assert_eq!(a, BedArgs { n: 40, model: BedModel::Jkr, threads: Some(2), settle: 100, steps: 7 });
    assert_eq!(BedArgs::parse(a.to_args()).unwrap(), a);
    let d = parse("").unwrap();
    assert_eq!(d, BedArgs::default());
    assert_eq!(BedArgs::parse(d.to_args()).unwrap(), d);
}

#[test]
fn bad_options_name_the_option() {
    assert!(parse("--n").unwrap_err().contains("--n: missing value"));
    assert!(parse("--steps ten").unwrap_err().contains("--steps: 'ten'"));
    assert!(parse("--model dry").unwrap_err().contains("--model: 'dry'"));
    assert!(parse("--threads 0").unwrap_err().contains("--threads"));
    assert!(parse("--seed 3").unwrap_err().contains("unknown option '--seed'"));
}

#[test]
fn the_report_carries_the_process_memory_where_linux_gives_it() {
    let r = dem_engine::bench_bed::run_bed_with(&BedArgs {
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
    use dem_engine::bench_bed::{build_bed, run_bed, state_hash, SEGMENTS};
    let (settle, steps) = (30, 45);
    let r = run_bed(3, BedModel::Jkr, settle, steps).unwrap();
    // 45 steps in segments of ⌈45 / 20⌉ = 3.
    assert_eq!((SEGMENTS, r.segments), (20, 15));
    assert!(r.quiet_particle_steps_per_s >= r.particle_steps_per_s, "{r:?}");
    let mut one = build_bed(3, BedModel::Jkr).unwrap();
    one.run(settle + steps).unwrap();
    assert_eq!(r.state_hash, format!("{:016x}", state_hash(&one)));
}
