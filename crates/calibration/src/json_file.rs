//! Reading a JSON data file: an unreadable file or a parse error names the
//! file (and, for a parse error, serde's field, line and column).

use std::path::Path;

use serde::de::DeserializeOwned;

use crate::error::CalibError;

/// Reads and parses `path` as `T`.
pub fn read_json<T: DeserializeOwned>(path: &Path) -> Result<T, CalibError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| CalibError::Io { path: file.clone(), reason: e.to_string() })?;
    serde_json::from_str(&text).map_err(|e| CalibError::Config {
        file,
        field: "(parse)".into(),
        reason: e.to_string(),
    })
}
