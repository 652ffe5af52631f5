//! Model against measurements, observation by observation: measured ±
//! uncertainty, simulated ± scatter, residual, z-score, relative error, and
//! the overall misfit χ²/dof with both uncertainties.

use serde::{Deserialize, Serialize};
use statrs::distribution::{ChiSquared, ContinuousCDF};

use crate::effects::Registry;
use crate::error::DiscoveryError;
use crate::measurement::MeasurementSet;
use crate::model_spec::ModelSpec;
use crate::simulate::{predict, Prediction, Simulator};

/// One observation compared.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Residual {
    /// "experiment / observable [@ station]".
    pub label: String,
    /// Experiment name.
    pub experiment: String,
    /// Observable name.
    pub observable: String,
    /// Profile station.
    pub station: Option<f64>,
    /// Unit.
    pub unit: String,
    /// Measured value.
    pub measured: f64,
    /// Its uncertainty.
    pub uncertainty: f64,
    /// Mean over the simulated replicates (NaN: not measurable).
    pub simulated: f64,
    /// Standard error of that mean.
    pub simulated_se: f64,
    /// Seed-to-seed standard deviation.
    pub simulated_sd: f64,
    /// simulated − measured.
    pub residual: f64,
    /// √(uncertainty² + simulated_se²).
    pub sigma: f64,
    /// residual / sigma.
    pub z: f64,
    /// residual / |measured|.
    pub relative_error: f64,
}

/// The whole comparison.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Comparison {
    /// What simulated.
    pub simulator: String,
    /// The replicate seeds.
    pub seeds: Vec<u64>,
    /// Every observation, in the measurement file's order.
    pub rows: Vec<Residual>,
    /// Indices into `rows`, largest |z| first (unmeasurable ones last).
    pub worst_first: Vec<usize>,
    /// Σ z² over measurable observations.
    pub chi2: f64,
    /// Measurable observations.
    pub n: usize,
    /// Free parameters fitted to them.
    pub n_free: usize,
    /// n − n_free.
    pub dof: usize,
    /// χ²/dof.
    pub chi2_per_dof: f64,
    /// P(χ²_dof ≥ χ²): the chance that noise alone misfits this much.
    pub p_value: f64,
    /// Observations the simulation could not measure (left out of χ²).
    pub unmeasured: Vec<String>,
}

/// Upper tail of χ²_dof.
pub(crate) fn chi2_p(chi2: f64, dof: usize) -> f64 {
    if dof == 0 {
        return f64::NAN;
    }
    ChiSquared::new(dof as f64).map_or(f64::NAN, |d| 1.0 - d.cdf(chi2))
}

impl Comparison {
    /// From a prediction of every observation of `set`.
    pub fn new(
        set: &MeasurementSet,
        pred: &Prediction,
        n_free: usize,
        simulator: String,
        seeds: &[u64],
    ) -> Self {
        let mut rows = Vec::new();
        for (k, o) in set.observations().into_iter().enumerate() {
            let (sim, se) = (pred.mean[k], pred.se[k]);
            let sigma = (o.uncertainty * o.uncertainty + se * se).sqrt();
            let residual = sim - o.value;
            rows.push(Residual {
                label: o.label(),
                experiment: o.experiment,
                observable: o.observable,
                station: o.station,
                unit: o.unit,
                measured: o.value,
                uncertainty: o.uncertainty,
                simulated: sim,
                simulated_se: se,
                simulated_sd: pred.sd[k],
                residual,
                sigma,
                z: residual / sigma,
                relative_error: residual / o.value.abs(),
            });
        }
        let measurable: Vec<&Residual> = rows.iter().filter(|r| r.z.is_finite()).collect();
        let chi2: f64 = measurable.iter().map(|r| r.z * r.z).sum();
        let n = measurable.len();
        let dof = n.saturating_sub(n_free);
        let mut worst_first: Vec<usize> = (0..rows.len()).collect();
        worst_first.sort_by(|&a, &b| {
            let key = |i: usize| if rows[i].z.is_finite() { rows[i].z.abs() } else { -1.0 };
            key(b).total_cmp(&key(a)).then(a.cmp(&b))
        });
        let unmeasured = rows.iter().filter(|r| !r.z.is_finite()).map(|r| r.label.clone()).collect();
        Self {
            simulator,
            seeds: seeds.to_vec(),
            rows,
            worst_first,
            chi2,
            n,
            n_free,
            dof,
            chi2_per_dof: if dof > 0 { chi2 / dof as f64 } else { f64::NAN },
            p_value: chi2_p(chi2, dof),
            unmeasured,
        }
    }
}

/// Simulates every experiment of `set` with `model` (its free parameters
/// at their current values) over `seeds` and compares.
pub fn compare(
    sim: &dyn Simulator,
    set: &MeasurementSet,
    model: &ModelSpec,
    registry: &Registry,
    seeds: &[u64],
) -> Result<Comparison, DiscoveryError> {
    if seeds.is_empty() {
        return Err(DiscoveryError::Refused("compare needs at least one seed".into()));
    }
    let p = model.resolve(registry);
    let pred = predict(sim, set, &[p], seeds, "compare")?.remove(0);
    Ok(Comparison::new(set, &pred, 0, sim.name(), seeds))
}
