//! A work queue on the current rayon pool: independent tasks taken by the
//! pool's threads one at a time in a given order (longest first, say), so
//! that a batch of unequal tasks does not end waiting for a long one that
//! started last. Used by the pair loop's phases and by the calibration's
//! batches of simulations.

use std::sync::atomic::{AtomicUsize, Ordering};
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
    assert_eq!(order.len(), tasks.len(), "order must list every task once");
    let slots: Vec<Mutex<Option<T>>> = tasks.into_iter().map(|t| Mutex::new(Some(t))).collect();
    let results: Vec<Mutex<Option<R>>> = slots.iter().map(|_| Mutex::new(None)).collect();
    let take = |i: usize| slots[i].lock().ok().and_then(|mut g| g.take()).expect("each task once");
    let put = |i: usize, r: R| {
        if let Ok(mut g) = results[i].lock() {
            *g = Some(r);
        }
    };
    let workers = workers.min(slots.len());
    if workers <= 1 {
        for &i in order {
            put(i, run(take(i)));
        }
    } else {
        let next = AtomicUsize::new(0);
        rayon::scope(|s| {
            for _ in 0..workers {
                s.spawn(|_| loop {
                    let q = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&i) = order.get(q) else { break };
                    put(i, run(take(i)));
                });
            }
        });
    }
    results.into_iter().map(|m| m.into_inner().ok().flatten().expect("every task ran")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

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
