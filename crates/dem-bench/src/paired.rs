//! One thread against two on the same bed, timed side by side
//! (`cargo xtask bench-bed --paired`).
//!
//! On a shared host the load comes and goes in bursts of seconds to
//! minutes: two separate bed runs, one on each thread count, can differ by
//! 40 % for the host alone (one thread 10.6-15.0 s for the same run
//! within an hour has been seen), which buries a question like "is two threads
//! 1.8 times one". Here one settled bed is run in segments, each segment
//! on one thread count then the next segment on the other (the order
//! swapped every segment, so a slow drift in the host's speed falls on
//! both alike): a pair of neighbouring segments meets the same host, and
//! the median of the pairs' ratios is the scaling with the host's bursts
//! mostly taken out. The engine gives the same bits whatever the thread
//! count, so switching pools between segments changes nothing computed:
//! the final state is that of one run of `settle + 2·steps` steps.

use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::bed::{build_bed, proc_status_bytes, segment_lengths, state_hash, thread_pool, BedModel};
use dem_engine::EngineError;

/// What `bench-bed --paired` prints.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PairedReport {
    /// Particles.
    pub particles: usize,
    /// `hertz` or `jkr`.
    pub model: BedModel,
    /// The two thread counts compared (the first is the reference).
    pub threads: [usize; 2],
    /// Timed steps on each thread count.
    pub steps: u64,
    /// Segments on each thread count ([`crate::bed::SEGMENTS`], fewer for fewer steps).
    pub segments: u64,
    /// Wall-clock seconds on each thread count, all its segments.
    pub seconds: [f64; 2],
    /// Particles × steps / seconds on each thread count.
    pub particle_steps_per_s: [f64; 2],
    /// The fastest segment's rate on each thread count.
    pub quiet_particle_steps_per_s: [f64; 2],
    /// Each pair of neighbouring segments: the first count's time over the
    /// second's (with 1 and 2 threads, two threads' speedup).
    pub segment_ratios: Vec<f64>,
    /// Median of `segment_ratios`.
    pub median_ratio: f64,
    /// `seconds[0] / seconds[1]`.
    pub overall_ratio: f64,
    /// FNV-1a hash of the final state (as `BedReport::state_hash`).
    pub state_hash: String,
    /// Peak resident memory of the process (bytes), if known (Linux).
    pub peak_rss_bytes: Option<u64>,
}

/// Settles the bed on the larger pool for `settle` steps, then runs
/// `steps` timed steps on each of the two thread counts, in turn segment by
/// segment.
pub fn run_paired(
    n: usize,
    model: BedModel,
    settle: u64,
    steps: u64,
    threads: [usize; 2],
) -> Result<PairedReport, EngineError> {
    let pools = [thread_pool(Some(threads[0]))?, thread_pool(Some(threads[1]))?];
    let mut sim = build_bed(n, model)?;
    let wider = usize::from(threads[1] > threads[0]);
    pools[wider].install(|| sim.run(settle))?;
    let np = sim.particles().len();
    let mut seconds = [0.0; 2];
    let mut quiet = [0.0f64; 2];
    let mut ratios = Vec::new();
    for (k, len) in segment_lengths(steps).into_iter().enumerate() {
        let mut t = [0.0; 2];
        // Alternate which count goes first.
        for which in [k % 2, 1 - k % 2] {
            let t0 = Instant::now();
            pools[which].install(|| sim.run(len))?;
            t[which] = t0.elapsed().as_secs_f64();
        }
        for c in 0..2 {
            seconds[c] += t[c];
            quiet[c] = quiet[c].max(np as f64 * len as f64 / t[c]);
        }
        ratios.push(t[0] / t[1]);
    }
    Ok(PairedReport {
        particles: np,
        model,
        threads,
        steps,
        segments: ratios.len() as u64,
        seconds,
        particle_steps_per_s: seconds.map(|s| np as f64 * steps as f64 / s),
        quiet_particle_steps_per_s: quiet,
        median_ratio: median(&ratios),
        overall_ratio: seconds[0] / seconds[1],
        segment_ratios: ratios,
        state_hash: format!("{:016x}", state_hash(&sim)),
        peak_rss_bytes: proc_status_bytes("VmHWM:"),
    })
}

/// The median (the mean of the middle two for an even count); NaN when
/// empty.
fn median(x: &[f64]) -> f64 {
    let mut v = x.to_vec();
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_of_odd_and_even_counts() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), 2.5);
        assert!(median(&[]).is_nan());
    }
}
