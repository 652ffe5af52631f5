//! The paper's tables as typed data, loaded and validated.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Errors reading the paper's data files; each names the file and field.
#[derive(Debug, Error)]
pub enum DataError {
    /// A file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// File.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// A file is not the expected JSON.
    #[error("{path}: {reason}")]
    Parse {
        /// File.
        path: PathBuf,
        /// Cause, with line and column.
        reason: String,
    },
    /// A value is invalid.
    #[error("{path}: {field}: {reason}")]
    Invalid {
        /// File.
        path: PathBuf,
        /// Field.
        field: String,
        /// What is wrong.
        reason: String,
    },
}

/// Table 3.
#[derive(Debug, Clone, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Table3 {
    /// Factor letters.
    pub factors: Vec<String>,
    /// Coded runs.
    pub runs: Vec<Vec<f64>>,
    /// Responses (degrees).
    pub r1_deg: Vec<f64>,
}

/// A Table 4 row.
#[derive(Debug, Clone, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Table4Row {
    /// Factor letter.
    pub factor: String,
    /// "Standardized effect".
    pub effect: f64,
    /// Sum of squares.
    pub sum_of_squares: f64,
    /// Contribution (%).
    pub contribution_percent: f64,
    /// Rank.
    pub rank: usize,
}

/// Table 5.
#[derive(Debug, Clone, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Table5 {
    /// Column names.
    pub columns: Vec<String>,
    /// Rows: A, B, C, D, R1, relative error.
    pub rows: Vec<[f64; 6]>,
}

/// A Table 7 row; `p` may be a number or a string such as "<0.0001".
#[derive(Debug, Clone, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Table7Row {
    /// Source of variation.
    pub source: String,
    /// Sum of squares.
    pub ss: f64,
    /// Degrees of freedom.
    pub df: usize,
    /// Mean square.
    #[serde(default)]
    pub ms: Option<f64>,
    /// F value.
    #[serde(default)]
    pub f: Option<f64>,
    /// p value as printed.
    #[serde(default)]
    pub p: Option<serde_json::Value>,
}

/// The line under Table 7.
#[derive(Debug, Clone, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Table7Stats {
    /// R².
    pub r_squared: f64,
    /// Adjusted R².
    pub adj_r_squared: f64,
    /// CV (%).
    pub cv_percent: f64,
    /// Adeq precision.
    pub adeq_precision: f64,
}

/// Eq. 7 as printed.
#[derive(Debug, Clone, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Equation7 {
    /// What the transcription lost.
    pub note: String,
    /// (term, coefficient), "1" for the constant.
    pub terms: Vec<(String, f64)>,
    /// The term whose sign is missing in the text.
    pub unsigned_term: String,
}

/// Scalars reported in the text.
#[derive(Debug, Clone, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Scalars {
    /// Measured angle of repose (°).
    pub measured_angle_deg: f64,
    /// The optimum parameters.
    pub optimum: serde_json::Map<String, serde_json::Value>,
    /// Predicted angle at the optimum (°).
    pub predicted_angle_at_optimum_deg: f64,
    /// Deviation (%).
    pub deviation_percent: f64,
    /// Furrow width relative error (%).
    pub furrow_width_relative_error_percent: f64,
    /// Furrow depth relative error (%).
    pub furrow_depth_relative_error_percent: f64,
    /// Comprehensive error (%).
    pub comprehensive_error_percent: f64,
    /// Remaining fields.
    #[serde(flatten)]
    pub other: serde_json::Map<String, serde_json::Value>,
}

/// Everything in `data/paper/`.
#[derive(Debug, Clone, Serialize, Deserialize, schemars::JsonSchema)]
pub struct PaperData {
    /// Table 3.
    pub table3_plackett_burman_runs: Table3,
    /// Table 4.
    pub table4_significance: Vec<Table4Row>,
    /// Table 5.
    pub table5_steepest_ascent: Table5,
    /// Table 6 file name, relative to the data directory.
    pub table6_file: String,
    /// Table 6 factor ranges (low, high) by letter.
    pub table6_coding: std::collections::BTreeMap<String, [f64; 2]>,
    /// Table 7 model terms.
    pub table7_terms: Vec<String>,
    /// Table 7.
    pub table7_anova: Vec<Table7Row>,
    /// Statistics under Table 7.
    pub table7_statistics: Table7Stats,
    /// Eq. 7.
    pub equation7_actual: Equation7,
    /// Scalars.
    pub scalars: Scalars,
    /// Table 6 rows: A, B, C, D (actual), R1. Filled by [`load`].
    #[serde(skip)]
    pub table6: Vec<[f64; 5]>,
    /// The rest of the file (tables 1-2, source), kept for reports.
    #[serde(flatten)]
    pub other: serde_json::Map<String, serde_json::Value>,
}

/// Loads `dir/paper.json` and the Table 6 CSV, checking shapes.
pub fn load(dir: &Path) -> Result<PaperData, DataError> {
    let path = dir.join("paper.json");
    let text =
        std::fs::read_to_string(&path).map_err(|source| DataError::Io { path: path.clone(), source })?;
    let mut d: PaperData = serde_json::from_str(&text)
        .map_err(|e| DataError::Parse { path: path.clone(), reason: e.to_string() })?;
    let invalid = |field: String, reason: String| DataError::Invalid { path: path.clone(), field, reason };
    let t3 = &d.table3_plackett_burman_runs;
    if t3.runs.len() != t3.r1_deg.len() {
        return Err(invalid(
            "table3_plackett_burman_runs.r1_deg".into(),
            format!("{} responses for {} runs", t3.r1_deg.len(), t3.runs.len()),
        ));
    }
    for (i, r) in t3.runs.iter().enumerate() {
        if r.len() != t3.factors.len() {
            return Err(invalid(
                format!("table3_plackett_burman_runs.runs[{i}]"),
                format!("{} levels", r.len()),
            ));
        }
        if let Some(v) = r.iter().find(|v| ![-1.0, 0.0, 1.0].contains(*v)) {
            return Err(invalid(
                format!("table3_plackett_burman_runs.runs[{i}]"),
                format!("level {v} is not -1, 0 or 1"),
            ));
        }
    }
    for letter in ["A", "B", "C", "D"] {
        match d.table6_coding.get(letter) {
            Some([lo, hi]) if lo < hi => {}
            _ => {
                return Err(invalid(
                    format!("table6_coding.{letter}"),
                    "needs [low, high] with low < high".into(),
                ))
            }
        }
    }
    let csv = dir.join(&d.table6_file);
    let text = std::fs::read_to_string(&csv).map_err(|source| DataError::Io { path: csv.clone(), source })?;
    for (lineno, line) in text.lines().enumerate().skip(1) {
        if line.trim().is_empty() {
            continue;
        }
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != 6 {
            return Err(DataError::Invalid {
                path: csv.clone(),
                field: format!("line {}", lineno + 1),
                reason: format!("expected 6 columns (run, A, B, C, D, R1), found {}", cells.len()),
            });
        }
        let mut row = [0.0; 5];
        for k in 0..5 {
            row[k] = cells[k + 1].trim().parse().map_err(|_| DataError::Invalid {
                path: csv.clone(),
                field: format!("line {} column {}", lineno + 1, k + 2),
                reason: format!("{:?} is not a number", cells[k + 1]),
            })?;
        }
        d.table6.push(row);
    }
    Ok(d)
}
