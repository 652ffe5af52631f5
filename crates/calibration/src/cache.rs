//! The run cache: one JSON file per finished simulation, named by the
//! content hash of its [`RunSpec`], written atomically (a temporary file in
//! the same directory, then a rename), and checked on read by a SHA-256 of
//! its observables. A torn or edited entry is never trusted: it is moved
//! aside as `*.corrupt` and the run is computed again.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use scenarios::Observables;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::error::CalibError;
use crate::run_spec::{hex, RunSpec};

/// What a cache file holds.
#[derive(Debug, Clone, Serialize, Deserialize, schemars::JsonSchema)]
struct Entry {
    key: String,
    checksum: String,
    spec: RunSpec,
    observables: Observables,
}

/// Outcome of a lookup.
#[derive(Debug)]
pub enum Lookup {
    /// A valid entry.
    Hit(Box<Observables>),
    /// No entry.
    Miss,
    /// An entry that failed its checksum or did not parse (moved aside).
    Corrupt(String),
}

/// A directory of cached runs.
#[derive(Debug, Clone)]
pub struct Cache {
    dir: PathBuf,
}

static TMP_COUNTER: AtomicU64 = AtomicU64::new(0);

fn checksum(obs: &Observables) -> String {
    let text = serde_json::to_string(obs).expect("observables serialize");
    hex(&Sha256::digest(text.as_bytes()))
}

impl Cache {
    /// Opens (creates) a cache directory.
    pub fn open(dir: &Path) -> Result<Self, CalibError> {
        std::fs::create_dir_all(dir)
            .map_err(|e| CalibError::Io { path: dir.display().to_string(), reason: e.to_string() })?;
        Ok(Self { dir: dir.to_path_buf() })
    }

    /// The directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    fn path(&self, key: &str) -> PathBuf {
        self.dir.join(format!("{key}.json"))
    }

    /// Looks a run up.
    pub fn get(&self, spec: &RunSpec) -> Lookup {
        let key = spec.key();
        let path = self.path(&key);
        let Ok(text) = std::fs::read_to_string(&path) else {
            return Lookup::Miss;
        };
        let problem = match serde_json::from_str::<Entry>(&text) {
            Ok(e) if e.key != key => "its key does not match its file name".to_string(),
            Ok(e) if e.checksum != checksum(&e.observables) => "its checksum does not match".to_string(),
            Ok(e) => return Lookup::Hit(Box::new(e.observables)),
            Err(err) => format!("it does not parse ({err})"),
        };
        let aside = path.with_extension("json.corrupt");
        let _ = std::fs::rename(&path, &aside);
        Lookup::Corrupt(format!("{}: {problem}; moved to {} and recomputed", path.display(), aside.display()))
    }

    /// Stores a finished run atomically.
    pub fn put(&self, spec: &RunSpec, obs: &Observables) -> Result<(), CalibError> {
        let key = spec.key();
        let entry =
            Entry { key: key.clone(), checksum: checksum(obs), spec: spec.clone(), observables: obs.clone() };
        let text = serde_json::to_string_pretty(&entry).expect("entry serializes");
        let n = TMP_COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp = self.dir.join(format!(".{key}.{}.{n}.tmp", std::process::id()));
        let io = |p: &Path, e: std::io::Error| CalibError::Io {
            path: p.display().to_string(),
            reason: e.to_string(),
        };
        {
            use std::io::Write;
            let mut f = std::fs::File::create(&tmp).map_err(|e| io(&tmp, e))?;
            f.write_all(text.as_bytes()).map_err(|e| io(&tmp, e))?;
            f.sync_all().map_err(|e| io(&tmp, e))?;
        }
        let dst = self.path(&key);
        std::fs::rename(&tmp, &dst).map_err(|e| io(&dst, e))
    }
}
