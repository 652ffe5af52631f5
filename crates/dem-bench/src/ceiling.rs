//! The machine's own ceiling for two-thread scaling, beside the bed
//! benchmark (`cargo xtask bench-ceiling`).
//!
//! The bed's two-thread figure (`bed`) mixes the engine's parallel
//! efficiency with what the machine gives two threads at all: two virtual
//! CPUs may share a physical core, a memory bus, a power budget. This
//! measures the second alone: each region of work is split into two equal,
//! independent halves (no shared data, no reduction), a dependent chain of
//! multiply-adds per half (latency-bound; the pair loop's branchy,
//! gather-heavy work is likely closer to that than to a throughput-bound
//! stream, not measured), run one after the other on one thread and as a
//! `rayon::join` on two; the ratio is the speedup a perfectly parallel
//! code of that region size could reach here.
//! Short regions also pay the fork-join; the longest show the machine.
//!
//! A bed step is three such regions back to back (the first pass, the
//! pair graph, the wall pass), so each point also times a "step" of three
//! regions two ways: three joins, and one region for the step, each
//! thread running its half of the three phases with a spinning barrier
//! between them (`rayon::broadcast`, so both threads take part). The gap
//! between the two is what fusing a step's regions could gain.
//!
//! A dependent chain leaves most of a core idle, waiting on each result:
//! two threads scale it fully even on the two hardware threads of one SMT
//! core. So the report also times, at one region size, two kinds of work
//! that fill a core ([`KindPoint`]): eight independent chains a half
//! (limited by the core's floating-point units, which SMT siblings
//! share) and a sum streamed over 4 MiB a half (limited by the caches and
//! memory, which any two cores share in part). Where these scale much
//! less than the chain, the host's two threads share hardware, and work
//! of that kind (the bed's particle passes) cannot reach 2× there.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use serde::{Deserialize, Serialize};

/// The ceiling measurement's settings. Default: regions of 1, 4, 16, 64
/// and 256 sweeps over 4 096 values per half (about 14 µs to 3.6 ms of
/// work a region on this machine's one thread), 16 000 regions of one
/// sweep and proportionally fewer of longer ones (at least 21), the least
/// of 5 tries of each timing.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CeilingArgs {
    /// Sweeps over the half's values per region, one entry per region size.
    /// Default: `[1, 4, 16, 64, 256]`.
    pub sweeps: Vec<usize>,
    /// Values per half. Default: 4 096.
    pub half_len: usize,
    /// Regions measured at one sweep; at `s` sweeps `regions / s`, at
    /// least 21 (a multiple of three). Default: 16 000.
    pub regions: usize,
    /// Tries of each timing; the least counts. Default: 5.
    pub rounds: usize,
}

impl Default for CeilingArgs {
    fn default() -> Self {
        Self { sweeps: vec![1, 4, 16, 64, 256], half_len: 4096, regions: 16_000, rounds: 5 }
    }
}

/// One region size's result.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CeilingPoint {
    /// Sweeps per region.
    pub sweeps: usize,
    /// Both halves one after the other on one thread (µs a region).
    pub serial_us: f64,
    /// The halves as a `rayon::join` on the two-thread pool (µs a region).
    pub parallel_us: f64,
    /// `serial_us / parallel_us`.
    pub speedup: f64,
    /// Three such regions as one, each thread running its half of the
    /// three phases with a spinning barrier between them: one thread's
    /// time over two threads' (`speedup` is the same work as three joins).
    pub step_one_region_speedup: f64,
}

/// What fills a core in a [`KindPoint`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WorkKind {
    /// One dependent chain of multiply-adds (latency-bound).
    Chain,
    /// Eight independent chains interleaved (bound by the floating-point
    /// units' throughput).
    Parallel8,
    /// A sum streamed over a 4 MiB array (bound by the caches and memory).
    Stream,
}

/// One kind of work's scaling, a `rayon::join` a region.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct KindPoint {
    /// The work.
    pub kind: WorkKind,
    /// Both halves one after the other on one thread (µs a region).
    pub serial_us: f64,
    /// The halves as a `rayon::join` on two threads (µs a region).
    pub parallel_us: f64,
    /// `serial_us / parallel_us`.
    pub speedup: f64,
}

/// Eight independent chains over `x`, `sweeps` times.
fn parallel8(x: &[f64], sweeps: usize) -> f64 {
    let mut acc = [0.0f64; 8];
    for _ in 0..sweeps {
        for c in x.chunks_exact(8) {
            for k in 0..8 {
                acc[k] = acc[k] * 0.999_999 + c[k] * 1e-9;
            }
        }
    }
    std::hint::black_box(acc.iter().sum())
}

/// A sum over `x` (four accumulators, so that loads, not additions, bound
/// it), `sweeps` times.
fn stream(x: &[f64], sweeps: usize) -> f64 {
    let mut acc = [0.0f64; 4];
    for _ in 0..sweeps {
        for c in x.chunks_exact(4) {
            for k in 0..4 {
                acc[k] += c[k];
            }
        }
    }
    std::hint::black_box(acc.iter().sum())
}

/// One half's work of a [`KindPoint`].
type Work = dyn Fn(&[f64]) -> f64 + Sync;

/// Values a half of the stream kind: 4 MiB, beyond one core's L2 here.
const STREAM_LEN: usize = 1 << 19;

/// A barrier for the two threads of the pool that spins instead of
/// sleeping (the phases it separates last microseconds to milliseconds).
struct SpinBarrier {
    arrived: AtomicUsize,
    generation: AtomicUsize,
}

impl SpinBarrier {
    fn wait(&self) {
        let g = self.generation.load(Ordering::Acquire);
        if self.arrived.fetch_add(1, Ordering::AcqRel) == 1 {
            self.arrived.store(0, Ordering::Release);
            self.generation.fetch_add(1, Ordering::AcqRel);
        } else {
            while self.generation.load(Ordering::Acquire) == g {
                std::hint::spin_loop();
            }
        }
    }
}

/// The report `cargo xtask bench-ceiling` prints.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CeilingReport {
    /// Threads of the parallel pool (always 2).
    pub threads: usize,
    /// One entry per region size.
    pub points: Vec<CeilingPoint>,
    /// Each kind of work at one region size (the chain's at 64 sweeps of
    /// [`CeilingArgs::half_len`] values, about 1 ms on one thread; the
    /// others as many sweeps as take about as long).
    pub kinds: Vec<KindPoint>,
}

/// A dependent chain of multiply-adds over `x`, `sweeps` times.
fn chain(x: &[f64], sweeps: usize) -> f64 {
    let mut acc = x[0];
    for _ in 0..sweeps {
        for v in x {
            acc = acc * 0.999_999 + v * 1e-9;
        }
    }
    std::hint::black_box(acc)
}

/// Seconds `f` takes, the least of `rounds` tries (the host's noise only
/// ever adds time).
fn least<F: FnMut()>(rounds: usize, mut f: F) -> f64 {
    (0..rounds.max(1))
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Runs the measurement on a fresh two-thread pool.
pub fn run_ceiling(args: &CeilingArgs) -> Result<CeilingReport, rayon::ThreadPoolBuildError> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build()?;
    let a: Vec<f64> = (0..args.half_len).map(|i| i as f64 * 1e-3).collect();
    let b = a.clone();
    let points = pool.install(|| {
        args.sweeps
            .iter()
            .map(|&s| {
                // A multiple of three regions, so that the steps below do
                // the same work.
                let steps = (args.regions / s.max(1) / 3).max(7);
                let regions = 3 * steps;
                let serial = least(args.rounds, || {
                    for _ in 0..regions {
                        chain(&a, s);
                        chain(&b, s);
                    }
                });
                let joins = least(args.rounds, || {
                    for _ in 0..regions {
                        rayon::join(|| chain(&a, s), || chain(&b, s));
                    }
                });
                let barrier = SpinBarrier { arrived: AtomicUsize::new(0), generation: AtomicUsize::new(0) };
                let one = least(args.rounds, || {
                    for _ in 0..steps {
                        rayon::broadcast(|ctx| {
                            let half = if ctx.index() == 0 { &a } else { &b };
                            for _ in 0..3 {
                                chain(half, s);
                                barrier.wait();
                            }
                        });
                    }
                });
                CeilingPoint {
                    sweeps: s,
                    serial_us: serial * 1e6 / regions as f64,
                    parallel_us: joins * 1e6 / regions as f64,
                    speedup: serial / joins,
                    step_one_region_speedup: serial / one,
                }
            })
            .collect()
    });
    let big: Vec<f64> = (0..STREAM_LEN).map(|i| i as f64 * 1e-6).collect();
    let big2 = big.clone();
    let kinds = pool.install(|| {
        let kinds: [(WorkKind, &Work, &[f64], &[f64]); 3] = [
            (WorkKind::Chain, &|x| chain(x, 64), &a, &b),
            // Eight chains do about eight times the work a sweep.
            (WorkKind::Parallel8, &|x| parallel8(x, 64 * 4), &a, &b),
            (WorkKind::Stream, &|x| stream(x, 1), &big, &big2),
        ];
        kinds
            .into_iter()
            .map(|(kind, f, x, y)| {
                let regions = (args.regions / 64).max(21);
                let serial = least(args.rounds, || {
                    for _ in 0..regions {
                        f(x);
                        f(y);
                    }
                });
                let joins = least(args.rounds, || {
                    for _ in 0..regions {
                        rayon::join(|| f(x), || f(y));
                    }
                });
                KindPoint {
                    kind,
                    serial_us: serial * 1e6 / regions as f64,
                    parallel_us: joins * 1e6 / regions as f64,
                    speedup: serial / joins,
                }
            })
            .collect()
    });
    Ok(CeilingReport { threads: 2, points, kinds })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The report has one point per region size with finite, positive
    /// times and speedups (no figure is checked: they are the machine's),
    /// and the barrier-separated steps finish: a barrier that one thread
    /// never reached would hang here.
    #[test]
    fn one_point_per_region_size_and_the_fused_steps_finish() {
        let r =
            run_ceiling(&CeilingArgs { sweeps: vec![1, 2], half_len: 64, regions: 21, rounds: 2 }).unwrap();
        assert_eq!(r.points.iter().map(|p| p.sweeps).collect::<Vec<_>>(), vec![1, 2]);
        for p in &r.points {
            for x in [p.serial_us, p.parallel_us, p.speedup, p.step_one_region_speedup] {
                assert!(x.is_finite() && x > 0.0, "{p:?}");
            }
        }
        let kinds: Vec<WorkKind> = r.kinds.iter().map(|k| k.kind).collect();
        assert_eq!(kinds, [WorkKind::Chain, WorkKind::Parallel8, WorkKind::Stream]);
        for k in &r.kinds {
            assert!(k.serial_us > 0.0 && k.speedup.is_finite() && k.speedup > 0.0, "{k:?}");
        }
    }
}
