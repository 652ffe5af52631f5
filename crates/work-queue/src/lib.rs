//! Work queues on the current rayon pool, shared by the engine (the pair
//! loop's blocks) and the calibration (batches of simulations).
//!
//! * [`run_queue`]: independent tasks taken by the pool's threads one at a
//!   time in a given order (longest first, say), so that a batch of unequal
//!   tasks does not end waiting for a long one that started last. Used by
//!   the calibration's batches of simulations. A graph without
//!   prerequisites.
//! * [`run_graph`]: tasks with prerequisites, each started as soon as its
//!   prerequisites have finished, the most important ready task first.
//!   Used by the pair loop, whose odd blocks wait only for their two even
//!   neighbours instead of for a barrier after all even blocks.

use std::collections::BinaryHeap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

/// Runs every task with `run`, `workers` at a time (at most the number of
/// tasks), each worker taking the next task in `order` (indices into
/// `tasks`; each index once). Returns the results in the order of `tasks`,
/// whichever thread ran each. With one worker the tasks run on the calling
/// thread, in `order`.
///
/// # Panics
/// If `order` is not a permutation of the task indices, or if `run` panics
/// (the panic is propagated).
pub fn run_queue<T, R, F>(tasks: Vec<T>, order: &[usize], workers: usize, run: F) -> Vec<R>
where
    T: Send,
    R: Send,
    F: Fn(T) -> R + Sync,
{
    let n = tasks.len();
    assert_eq!(order.len(), n, "order must list every task once");
    // The earlier in `order`, the higher the priority; no prerequisites.
    let mut priority = vec![None; n];
    for (q, &i) in order.iter().enumerate() {
        assert!(i < n && priority[i].replace((n - q) as u64).is_none(), "order must list every task once");
    }
    let priority: Vec<u64> = priority.into_iter().map(|p| p.expect("a permutation")).collect();
    run_graph(tasks, &priority, &vec![Vec::new(); n], workers, run)
}

/// Runs every task with `run`, `workers` at a time, where task `i` may
/// start only after every task `p` with `i` in `unlocks[p]` has finished.
/// Among the tasks ready to start, the one of highest `priority` goes first
/// (ties: the lower index). Returns the results in the order of `tasks`.
/// With one worker the tasks run on the calling thread in that order.
///
/// Which thread runs a task, and when, is up to the schedule; a caller whose
/// results must not depend on it makes every order that the prerequisites
/// allow give the same result.
///
/// # Panics
/// If `priority` or `unlocks` does not have one entry per task, if an entry
/// of `unlocks` is out of range, if the prerequisites form a cycle (every
/// remaining task waits), or if `run` panics (propagated; the other
/// workers stop taking tasks).
pub fn run_graph<T, R, F>(
    tasks: Vec<T>,
    priority: &[u64],
    unlocks: &[Vec<usize>],
    workers: usize,
    run: F,
) -> Vec<R>
where
    T: Send,
    R: Send,
    F: Fn(T) -> R + Sync,
{
    let n = tasks.len();
    assert_eq!(priority.len(), n, "one priority per task");
    assert_eq!(unlocks.len(), n, "one unlock list per task");
    let mut waiting = vec![0u32; n];
    for &d in unlocks.iter().flatten() {
        assert!(d < n, "unlocked task {d} out of range");
        waiting[d] += 1;
    }
    let key = |i: usize| (priority[i], std::cmp::Reverse(i));
    let mut heap: BinaryHeap<_> = (0..n).filter(|&i| waiting[i] == 0).map(key).collect();
    let slots: Vec<Mutex<Option<T>>> = tasks.into_iter().map(|t| Mutex::new(Some(t))).collect();
    let results: Vec<Mutex<Option<R>>> = slots.iter().map(|_| Mutex::new(None)).collect();
    let take = |i: usize| slots[i].lock().ok().and_then(|mut g| g.take()).expect("each task once");
    let put = |i: usize, r: R| {
        if let Ok(mut g) = results[i].lock() {
            *g = Some(r);
        }
    };
    let workers = workers.min(n);
    if workers <= 1 {
        let mut left = waiting;
        while let Some((_, std::cmp::Reverse(i))) = heap.pop() {
            put(i, run(take(i)));
            for &d in &unlocks[i] {
                left[d] -= 1;
                if left[d] == 0 {
                    heap.push(key(d));
                }
            }
        }
    } else {
        // The schedule's state, all under one lock: ready tasks, what each
        // waiting task still waits for, how many were taken and are running.
        struct State<H> {
            ready: H,
            left: Vec<u32>,
            taken: usize,
            running: usize,
        }
        enum Next {
            Run(usize),
            Wait,
            Leave,
        }
        let state = Mutex::new(State { ready: heap, left: waiting, taken: 0, running: 0 });
        let stop = AtomicBool::new(false);
        // Sets `stop` if `run` unwinds, so that the others do not wait for
        // a task that will never finish.
        struct StopOnUnwind<'a>(&'a AtomicBool);
        impl Drop for StopOnUnwind<'_> {
            fn drop(&mut self) {
                if std::thread::panicking() {
                    self.0.store(true, Ordering::Release);
                }
            }
        }
        let next = || {
            let Ok(mut st) = state.lock() else { return Next::Leave };
            if let Some((_, std::cmp::Reverse(i))) = st.ready.pop() {
                st.taken += 1;
                st.running += 1;
                Next::Run(i)
            } else if st.taken == n || st.running == 0 {
                // Every task taken (the pool's thread is then free for other
                // work, such as the parallel loops of a run still going), or
                // nothing running that could make one ready: a cycle, which
                // the results below report.
                Next::Leave
            } else {
                Next::Wait
            }
        };
        rayon::scope(|s| {
            for _ in 0..workers {
                s.spawn(|_| {
                    let mut idle = 0u32;
                    while !stop.load(Ordering::Acquire) {
                        let i = match next() {
                            Next::Run(i) => i,
                            Next::Leave => break,
                            Next::Wait => {
                                // Another worker runs a prerequisite.
                                idle += 1;
                                if idle < 64 {
                                    std::hint::spin_loop();
                                } else {
                                    std::thread::yield_now();
                                }
                                continue;
                            }
                        };
                        idle = 0;
                        let guard = StopOnUnwind(&stop);
                        put(i, run(take(i)));
                        drop(guard);
                        if let Ok(mut st) = state.lock() {
                            for &d in &unlocks[i] {
                                st.left[d] -= 1;
                                if st.left[d] == 0 {
                                    st.ready.push(key(d));
                                }
                            }
                            st.running -= 1;
                        }
                    }
                });
            }
        });
    }
    results
        .into_iter()
        .map(|m| m.into_inner().ok().flatten().expect("every task ran (the prerequisites have no cycle)"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A chain of even and odd tasks as the pair loop builds it: odd task k
    /// after k − 1 and k + 1.
    fn chain(n: usize) -> Vec<Vec<usize>> {
        (0..n)
            .map(|k| {
                if k % 2 == 0 {
                    [k.wrapping_sub(1), k + 1].into_iter().filter(|&d| d < n).collect()
                } else {
                    Vec::new()
                }
            })
            .collect()
    }

    #[test]
    fn graph_tasks_start_only_after_their_prerequisites() {
        let n = 23;
        let unlocks = chain(n);
        let priority: Vec<u64> = (0..n as u64).map(|k| (k * 7919) % 13).collect();
        for workers in [1, 2, 3, 8] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(workers).build().unwrap();
            let done: Vec<AtomicBool> = (0..n).map(|_| AtomicBool::new(false)).collect();
            let out = pool.install(|| {
                run_graph((0..n).collect(), &priority, &unlocks, workers, |k: usize| {
                    let ok = k % 2 == 0
                        || (done[k - 1].load(Ordering::Acquire)
                            && done.get(k + 1).is_none_or(|d| d.load(Ordering::Acquire)));
                    done[k].store(true, Ordering::Release);
                    (k, ok)
                })
            });
            assert_eq!(
                out.iter().map(|r| r.0).collect::<Vec<_>>(),
                (0..n).collect::<Vec<_>>(),
                "{workers} workers"
            );
            assert!(out.iter().all(|r| r.1), "{workers} workers: a task ran before a prerequisite");
        }
    }

    #[test]
    fn one_graph_worker_takes_ready_tasks_by_priority() {
        let seen = Mutex::new(Vec::new());
        // 0 and 2 ready; 1 waits for both.
        run_graph(vec![0, 1, 2], &[1, 9, 5], &chain(3), 1, |t| seen.lock().unwrap().push(t));
        assert_eq!(seen.into_inner().unwrap(), vec![2, 0, 1]);
    }

    #[test]
    #[should_panic(expected = "every task ran")]
    fn a_cycle_is_refused() {
        run_graph(vec![0, 1], &[0, 0], &[vec![1], vec![0]], 1, |t: i32| t);
    }

    #[test]
    #[should_panic(expected = "every task ran")]
    fn a_cycle_is_refused_on_several_threads_too() {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        // 0 and 1 run; 2 and 3 wait for each other.
        pool.install(|| {
            run_graph(vec![0, 1, 2, 3], &[0; 4], &[vec![], vec![], vec![3], vec![2]], 2, |t: i32| t)
        });
    }

    #[test]
    #[should_panic(expected = "boom")]
    fn a_panicking_graph_task_stops_the_others() {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        pool.install(|| {
            run_graph((0..9).collect(), &[0; 9], &chain(9), 2, |k: usize| {
                if k == 2 {
                    panic!("boom");
                }
                k
            })
        });
    }

    #[test]
    fn results_come_back_in_task_order_for_any_worker_count() {
        let tasks: Vec<u64> = (0..37).collect();
        let mut order: Vec<usize> = (0..37).collect();
        order.reverse();
        for workers in [1, 2, 3, 8] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(workers).build().unwrap();
            let out = pool.install(|| run_queue(tasks.clone(), &order, workers, |t| t * t));
            assert_eq!(out, (0..37u64).map(|t| t * t).collect::<Vec<_>>(), "{workers} workers");
        }
    }

    #[test]
    fn one_worker_runs_in_the_given_order() {
        let seen = Mutex::new(Vec::new());
        run_queue(vec![10, 20, 30], &[2, 0, 1], 1, |t| seen.lock().unwrap().push(t));
        assert_eq!(seen.into_inner().unwrap(), vec![30, 10, 20]);
    }

    #[test]
    #[should_panic(expected = "order must list every task once")]
    fn an_incomplete_order_is_refused() {
        run_queue(vec![1, 2], &[0], 2, |t: i32| t);
    }
}
