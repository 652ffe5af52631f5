//! Verification on the soil-bin furrow: simulate the furrow with the
//! calibrated model and compare width and depth per station with a
//! measurement file (relative errors and the paper's Eq. 8), plus the
//! draught force.
//!
//! Measurement file (JSON, lengths in mm as the field names say):
//!
//! ```json
//! { "description": "...", "example": false,
//!   "stations": [ { "x_m": 0.5, "width_mm": 101.0, "depth_mm": 88.0 }, ... ],
//!   "draught_force_n": 120.0 }
//! ```
//!
//! Simulated stations are matched to measured ones by order (the `quick`
//! and `test` bins are shorter than the paper's, so their positions
//! differ); the counts must agree. `draught_force_n` is optional.

use std::path::Path;

use scenarios::{comprehensive_error, Fidelity, FurrowConfig, Observables, SoilModel};
use serde::{Deserialize, Serialize};

use crate::error::CalibError;
use crate::json_file::read_json;
use crate::pipeline::fidelity_name;
use crate::record::run_spec;
use crate::run_spec::Scenario;
use crate::runner::Runner;

/// One measured station.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MeasuredStation {
    /// Position along the bin (m).
    pub x_m: f64,
    /// Furrow width (mm).
    pub width_mm: f64,
    /// Furrow depth (mm).
    pub depth_mm: f64,
}

/// A furrow measurement file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FurrowMeasurement {
    /// What it is and where it comes from.
    pub description: String,
    /// True for an example that is not a measurement.
    #[serde(default)]
    pub example: bool,
    /// Stations, in order along the bin.
    pub stations: Vec<MeasuredStation>,
    /// Measured draught force (N), if any.
    #[serde(default)]
    pub draught_force_n: Option<f64>,
}

impl FurrowMeasurement {
    /// Reads and validates a file; errors name the file and field.
    pub fn load(path: &Path) -> Result<Self, CalibError> {
        let file = path.display().to_string();
        let m: Self = read_json(path)?;
        m.validate(&file)?;
        Ok(m)
    }

    /// Checks every field.
    pub fn validate(&self, file: &str) -> Result<(), CalibError> {
        let bad =
            |field: String, reason: String| Err(CalibError::Config { file: file.into(), field, reason });
        if self.stations.is_empty() {
            return bad("stations".into(), "no stations: at least one is needed".into());
        }
        for (i, s) in self.stations.iter().enumerate() {
            for (name, v) in [("x_m", s.x_m), ("width_mm", s.width_mm), ("depth_mm", s.depth_mm)] {
                if !v.is_finite() {
                    return bad(format!("stations[{i}].{name}"), format!("{v} is not a number"));
                }
            }
            if s.width_mm <= 0.0 {
                return bad(format!("stations[{i}].width_mm"), format!("{} must be > 0", s.width_mm));
            }
            if s.depth_mm <= 0.0 {
                return bad(format!("stations[{i}].depth_mm"), format!("{} must be > 0", s.depth_mm));
            }
            if i > 0 && s.x_m <= self.stations[i - 1].x_m {
                return bad(format!("stations[{i}].x_m"), "stations must be in increasing order".into());
            }
        }
        if let Some(f) = self.draught_force_n {
            if !(f.is_finite() && f >= 0.0) {
                return bad("draught_force_n".into(), format!("{f} must be >= 0"));
            }
        }
        Ok(())
    }
}

/// Reads calibrated parameters: a calibration `report.json` (its optimum)
/// or a bare [`SoilModel`] JSON.
pub fn load_params(path: &Path) -> Result<SoilModel, CalibError> {
    let file = path.display().to_string();
    let v: serde_json::Value = read_json(path)?;
    let (field, model) = match v.get("optimum").and_then(|o| o.get("model")) {
        Some(m) => ("optimum.model", m.clone()),
        None => ("(soil model)", v),
    };
    let m: SoilModel = serde_json::from_value(model).map_err(|e| CalibError::Config {
        file: file.clone(),
        field: field.into(),
        reason: e.to_string(),
    })?;
    m.table().map_err(|e| CalibError::Config { file, field: field.into(), reason: e.to_string() })?;
    Ok(m)
}

/// One station compared.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct StationComparison {
    /// Measured station.
    pub measured: MeasuredStation,
    /// Simulated station position (m).
    pub simulated_x_m: f64,
    /// Simulated width (mm), mean over seeds.
    pub simulated_width_mm: f64,
    /// Simulated depth (mm), mean over seeds.
    pub simulated_depth_mm: f64,
    /// |W_P − W_S| / W_P (%).
    pub width_error_percent: f64,
    /// |V_P − V_S| / V_P (%).
    pub depth_error_percent: f64,
    /// The paper's Eq. 8 (%).
    pub comprehensive_error_percent: f64,
}

/// The verification report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct FurrowReport {
    /// The model simulated.
    pub model: SoilModel,
    /// The measurement compared with.
    pub measurement: FurrowMeasurement,
    /// Fidelity.
    pub fidelity: String,
    /// The scenario config.
    pub config: FurrowConfig,
    /// Seeds simulated.
    pub seeds: Vec<u64>,
    /// Per station.
    pub stations: Vec<StationComparison>,
    /// Mean width error (%).
    pub width_error_percent: f64,
    /// Mean depth error (%).
    pub depth_error_percent: f64,
    /// Eq. 8 on the mean errors (%).
    pub comprehensive_error_percent: f64,
    /// Simulated steady draught force (N), mean over seeds.
    pub draught_force_n: f64,
    /// Simulated steady vertical force (N), mean over seeds.
    pub vertical_force_n: f64,
    /// Relative draught force error (%) when the file has one.
    pub draught_force_error_percent: Option<f64>,
    /// The simulated observables of each seed (cross-sections, forces).
    pub runs: Vec<Observables>,
}

/// Runs the furrow `seeds` times and compares.
pub fn verify_furrow(
    model: &SoilModel,
    measured: &FurrowMeasurement,
    fidelity: Fidelity,
    seeds: usize,
    runner: &Runner,
) -> Result<FurrowReport, CalibError> {
    let config = FurrowConfig::preset(fidelity);
    if config.stations.len() != measured.stations.len() {
        return Err(CalibError::Config {
            file: "measurement".into(),
            field: "stations".into(),
            reason: format!(
                "{} measured stations, but the {} furrow measures {}: give one per simulated station",
                measured.stations.len(),
                fidelity_name(fidelity),
                config.stations.len()
            ),
        });
    }
    let fid = fidelity_name(fidelity);
    let scenario = Scenario::Furrow(config.clone());
    let seed_list: Vec<u64> = (1..=seeds.max(1) as u64).collect();
    let specs: Vec<_> = seed_list
        .iter()
        .map(|&s| run_spec(format!("furrow seed {s}"), &scenario, &fid, model.clone(), s))
        .collect();
    let runs = runner.run("furrow verification", &specs)?;
    let profile_mean = |name: &str, i: usize| {
        let v: Vec<f64> = runs
            .iter()
            .filter_map(|o| o.profiles.get(name))
            .map(|p| p.y[i])
            .filter(|v| v.is_finite())
            .collect();
        if v.is_empty() {
            f64::NAN
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    };
    let scalar_mean = |name: &str| runs.iter().filter_map(|o| o.get(name)).sum::<f64>() / runs.len() as f64;
    let stations: Vec<StationComparison> = measured
        .stations
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let (ws, ds) = (1e3 * profile_mean("furrow_width", i), 1e3 * profile_mean("furrow_depth", i));
            StationComparison {
                measured: m.clone(),
                simulated_x_m: config.stations[i],
                simulated_width_mm: ws,
                simulated_depth_mm: ds,
                width_error_percent: 100.0 * (m.width_mm - ws).abs() / m.width_mm,
                depth_error_percent: 100.0 * (m.depth_mm - ds).abs() / m.depth_mm,
                comprehensive_error_percent: comprehensive_error((m.width_mm, m.depth_mm), (ws, ds)),
            }
        })
        .collect();
    let n = stations.len() as f64;
    let we = stations.iter().map(|s| s.width_error_percent).sum::<f64>() / n;
    let de = stations.iter().map(|s| s.depth_error_percent).sum::<f64>() / n;
    let draught = scalar_mean("draught_force_mean");
    Ok(FurrowReport {
        model: model.clone(),
        measurement: measured.clone(),
        fidelity: fid,
        config,
        seeds: seed_list,
        width_error_percent: we,
        depth_error_percent: de,
        comprehensive_error_percent: 0.5 * (we + de),
        draught_force_n: draught,
        vertical_force_n: scalar_mean("vertical_force_mean"),
        draught_force_error_percent: measured
            .draught_force_n
            .map(|m| 100.0 * (m - draught).abs() / m.max(1e-12)),
        stations,
        runs,
    })
}
