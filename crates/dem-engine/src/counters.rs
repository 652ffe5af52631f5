//! Where a simulation's time goes: wall-clock time per phase of a step,
//! summed over the steps since the counters were enabled (rapier's
//! `Counters` habit). Off by default; a profile is then a few clock reads
//! a step, not a sampling profiler's rebuild.

use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

/// Time spent in each phase of the steps counted. Not simulation state: a
/// checkpoint does not store it and no result depends on it. `pair_loop`
/// and `wall_pass` also count the force evaluation of
/// `Simulation::prepare` when the counters are on before the first step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PhaseTimes {
    /// Steps counted.
    pub steps: u64,
    /// A step's own first pass (first half kick, force reset, drift, the
    /// rebuild bookkeeping), run only where the last wall pass did not
    /// already begin the step (the first step of each `run` call, and
    /// every `step` call).
    pub first_pass: Duration,
    /// Steps that ran their own first pass (the others began in the wall
    /// pass before them).
    pub first_passes: u64,
    /// Neighbour-list rebuilds, particle removal included.
    pub rebuild: Duration,
    /// The pair loop: the parallel block graph and the serial far pairs.
    pub pair_loop: Duration,
    /// The wall pass: wall contacts, the second half kick and, inside a
    /// run, the next step's first pass on each chunk.
    pub wall_pass: Duration,
}

/// [`PhaseTimes`] as µs a step (zeros before any step counted).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PhaseMicros {
    /// See [`PhaseTimes::first_pass`].
    pub first_pass: f64,
    /// See [`PhaseTimes::rebuild`].
    pub rebuild: f64,
    /// See [`PhaseTimes::pair_loop`].
    pub pair_loop: f64,
    /// See [`PhaseTimes::wall_pass`].
    pub wall_pass: f64,
}

impl PhaseTimes {
    /// Each phase in µs a step.
    pub fn micros_per_step(&self) -> PhaseMicros {
        let per = |d: Duration| {
            if self.steps == 0 {
                0.0
            } else {
                d.as_secs_f64() * 1e6 / self.steps as f64
            }
        };
        PhaseMicros {
            first_pass: per(self.first_pass),
            rebuild: per(self.rebuild),
            pair_loop: per(self.pair_loop),
            wall_pass: per(self.wall_pass),
        }
    }
}

/// The counters of one simulation: enabled or not, and what they measured.
#[derive(Debug, Clone, Default)]
pub(crate) struct Counters {
    pub enabled: bool,
    pub times: PhaseTimes,
}

impl Counters {
    /// Starts timing a phase, if enabled.
    #[inline]
    pub fn start(&self) -> Option<Instant> {
        self.enabled.then(Instant::now)
    }

    /// Adds the time since `t0` (from [`Counters::start`]) to `phase`.
    #[inline]
    pub fn add(t0: Option<Instant>, phase: &mut Duration) {
        if let Some(t0) = t0 {
            *phase += t0.elapsed();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn micros_per_step_divide_by_the_steps_counted() {
        let t = PhaseTimes {
            steps: 4,
            first_pass: Duration::from_micros(8),
            first_passes: 1,
            rebuild: Duration::ZERO,
            pair_loop: Duration::from_micros(400),
            wall_pass: Duration::from_micros(40),
        };
        let m = t.micros_per_step();
        assert_eq!([m.first_pass, m.rebuild, m.pair_loop, m.wall_pass], [2.0, 0.0, 100.0, 10.0]);
        assert_eq!(PhaseTimes::default().micros_per_step(), PhaseMicros::default());
    }
}
