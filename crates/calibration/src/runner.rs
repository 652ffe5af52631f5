//! Runs batches of simulations: from the cache when it has them, in
//! parallel otherwise (`jobs` at a time), or written out as job files for
//! a batch scheduler.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use scenarios::Observables;
use serde::{Deserialize, Serialize};

use crate::cache::{Cache, Lookup};
use crate::error::CalibError;
use crate::json_file::read_json;
use crate::run_spec::RunSpec;

/// What the user sees while a campaign runs. Every method has a default
/// that does nothing.
pub trait Progress: Sync {
    /// A stage begins with `runs` simulations (some may be cached).
    fn stage(&self, _name: &str, _runs: usize) {}
    /// One simulation finished (`cached`: read from the cache).
    fn run_finished(&self, _cached: bool) {}
    /// Something worth telling (a corrupt cache entry, a moved region).
    fn message(&self, _text: &str) {}
}

/// No progress output.
pub struct Silent;
impl Progress for Silent {}

/// A job file: one run and the cache it writes into.
#[derive(Debug, Clone, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct JobFile {
    /// The run.
    pub spec: RunSpec,
    /// The cache directory (absolute, or relative to where the job runs).
    pub cache_dir: PathBuf,
}

/// Counts of how runs were obtained (not part of any report, so that a
/// resumed campaign's report equals an uninterrupted one).
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct RunStats {
    /// Read from the cache.
    pub cached: usize,
    /// Simulated now.
    pub computed: usize,
    /// Cache entries found corrupt and recomputed.
    pub corrupt: usize,
}

/// Executes batches of runs.
pub struct Runner<'a> {
    cache: Cache,
    pool: rayon::ThreadPool,
    progress: &'a dyn Progress,
    emit_jobs: Option<PathBuf>,
    cached: AtomicUsize,
    computed: AtomicUsize,
    corrupt: AtomicUsize,
    problems: Mutex<Vec<String>>,
}

impl<'a> Runner<'a> {
    /// A runner over `cache` running `jobs` simulations at a time; with
    /// `emit_jobs`, missing runs are written there as job files instead.
    pub fn new(
        cache: Cache,
        jobs: usize,
        progress: &'a dyn Progress,
        emit_jobs: Option<PathBuf>,
    ) -> Result<Self, CalibError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(jobs.max(1))
            .build()
            .map_err(|e| CalibError::Stuck(format!("thread pool: {e}")))?;
        Ok(Self {
            cache,
            pool,
            progress,
            emit_jobs,
            cached: AtomicUsize::new(0),
            computed: AtomicUsize::new(0),
            corrupt: AtomicUsize::new(0),
            problems: Mutex::new(Vec::new()),
        })
    }

    /// How runs were obtained so far.
    pub fn stats(&self) -> RunStats {
        RunStats {
            cached: self.cached.load(Ordering::Relaxed),
            computed: self.computed.load(Ordering::Relaxed),
            corrupt: self.corrupt.load(Ordering::Relaxed),
        }
    }

    /// Cache problems met so far.
    pub fn problems(&self) -> Vec<String> {
        self.problems.lock().map(|p| p.clone()).unwrap_or_default()
    }

    /// Runs a batch; results in the order of `specs`.
    pub fn run(&self, stage: &str, specs: &[RunSpec]) -> Result<Vec<Observables>, CalibError> {
        self.run_with(stage, specs, &RunSpec::execute)
    }

    /// [`Runner::run`] with `execute` running a missing spec (a caller
    /// that supplies user effects' laws).
    pub fn run_with(
        &self,
        stage: &str,
        specs: &[RunSpec],
        execute: &(dyn Fn(&RunSpec) -> Result<Observables, CalibError> + Sync),
    ) -> Result<Vec<Observables>, CalibError> {
        self.progress.stage(stage, specs.len());
        let mut found: Vec<Option<Observables>> = Vec::with_capacity(specs.len());
        for s in specs {
            match self.cache.get(s) {
                Lookup::Hit(o) => {
                    self.cached.fetch_add(1, Ordering::Relaxed);
                    self.progress.run_finished(true);
                    found.push(Some(*o));
                }
                Lookup::Miss => found.push(None),
                Lookup::Corrupt(msg) => {
                    self.corrupt.fetch_add(1, Ordering::Relaxed);
                    self.progress.message(&msg);
                    if let Ok(mut p) = self.problems.lock() {
                        p.push(msg);
                    }
                    found.push(None);
                }
            }
        }
        let missing: Vec<usize> = (0..specs.len()).filter(|&i| found[i].is_none()).collect();
        // Identical runs in one batch (three shear experiments under the
        // same conditions) are computed once.
        let keys: Vec<String> = missing.iter().map(|&i| specs[i].key()).collect();
        let mut seen = std::collections::HashSet::new();
        let first: Vec<bool> = keys.iter().map(|k| seen.insert(k.as_str())).collect();
        let unique: Vec<usize> = (0..missing.len()).filter(|&a| first[a]).map(|a| missing[a]).collect();
        if let Some(dir) = &self.emit_jobs {
            if !unique.is_empty() {
                write_jobs(dir, self.cache.dir(), unique.iter().map(|&i| &specs[i]))?;
                return Err(CalibError::JobsEmitted {
                    stage: stage.into(),
                    count: unique.len(),
                    dir: dir.display().to_string(),
                });
            }
        }
        let computed = self.compute(specs, &unique, execute);
        let unique_keys = (0..missing.len()).filter(|&a| first[a]).map(|a| keys[a].as_str());
        let mut by_key = std::collections::HashMap::new();
        for (k, r) in unique_keys.zip(computed) {
            by_key.insert(k, r?);
        }
        for (a, &i) in missing.iter().enumerate() {
            if !first[a] {
                self.cached.fetch_add(1, Ordering::Relaxed);
                self.progress.run_finished(true);
            }
            found[i] = Some(by_key[keys[a].as_str()].clone());
        }
        Ok(found.into_iter().map(|o| o.expect("every run found or computed")).collect())
    }
}

impl Runner<'_> {
    /// Computes `specs[i]` for every `i` in `which`, longest first (by
    /// [`RunSpec::cost_hint`]): `jobs` workers take the next run from one
    /// queue ([`work_queue::run_queue`]), so the batch does not
    /// end waiting for a long run that started last. A worker with nothing
    /// left helps the runs still going (their parallel loops run in the
    /// same pool). Results in the order of `which`.
    fn compute(
        &self,
        specs: &[RunSpec],
        which: &[usize],
        execute: &(dyn Fn(&RunSpec) -> Result<Observables, CalibError> + Sync),
    ) -> Vec<Result<Observables, CalibError>> {
        let order = longest_first(which.iter().map(|&i| specs[i].cost_hint()));
        let workers = self.pool.current_num_threads();
        self.pool.install(|| {
            work_queue::run_queue(which.to_vec(), &order, workers, |i| {
                let spec = &specs[i];
                execute(spec).and_then(|obs| {
                    self.cache.put(spec, &obs)?;
                    self.computed.fetch_add(1, Ordering::Relaxed);
                    self.progress.run_finished(false);
                    Ok(obs)
                })
            })
        })
    }
}

/// Indices of `costs` from the largest to the smallest; ties keep their
/// order.
fn longest_first(costs: impl Iterator<Item = f64>) -> Vec<usize> {
    let costs: Vec<f64> = costs.collect();
    let mut order: Vec<usize> = (0..costs.len()).collect();
    order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]));
    order
}

fn write_jobs<'s>(
    dir: &Path,
    cache: &Path,
    specs: impl Iterator<Item = &'s RunSpec>,
) -> Result<(), CalibError> {
    let io =
        |p: &Path, e: std::io::Error| CalibError::Io { path: p.display().to_string(), reason: e.to_string() };
    std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    let cache_dir = std::fs::canonicalize(cache).unwrap_or_else(|_| cache.to_path_buf());
    for s in specs {
        let job = JobFile { spec: s.clone(), cache_dir: cache_dir.clone() };
        let path = dir.join(format!("{}.job.json", s.key()));
        let text = serde_json::to_string_pretty(&job).expect("job serializes");
        std::fs::write(&path, text).map_err(|e| io(&path, e))?;
    }
    Ok(())
}

/// Executes one job file into its cache (skipping it when cached already).
/// Returns whether it was computed now.
pub fn run_job(path: &Path) -> Result<bool, CalibError> {
    let job: JobFile = read_json(path)?;
    let cache = Cache::open(&job.cache_dir)?;
    if let Lookup::Hit(_) = cache.get(&job.spec) {
        return Ok(false);
    }
    let obs = job.spec.execute()?;
    cache.put(&job.spec, &obs)?;
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::longest_first;

    #[test]
    fn longest_runs_go_first_and_ties_keep_their_order() {
        let order = longest_first([1.0, 7.0, 0.0, 7.0, 3.0].into_iter());
        assert_eq!(order, vec![1, 3, 4, 0, 2]);
    }
}
