//! Screening analysis of two-level designs (Plackett-Burman, fractions).
//!
//! An effect is the mean response at +1 minus the mean at −1 over the
//! factorial runs (centre points excluded). Its sum of squares is
//! `N·effect²/4` with N factorial runs, its contribution that sum over the
//! corrected total of the factorial runs. Dummy factors carry no real
//! effect, so their mean square estimates the error: each real factor is
//! tested by F = SS/MS_dummy on (1, number of dummies) df.

use serde::{Deserialize, Serialize};

use crate::dist::f_pvalue;
use crate::error::RsmError;

/// One factor's screening result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Effect {
    /// Factor name.
    pub name: String,
    /// Whether it is a dummy factor.
    pub dummy: bool,
    /// Effect: mean(+1) − mean(−1).
    pub effect: f64,
    /// Sum of squares N·effect²/4.
    pub sum_of_squares: f64,
    /// Percent of the corrected total sum of squares.
    pub contribution_percent: f64,
    /// Rank by |effect| among the real factors (1 = largest).
    pub rank: usize,
    /// F against the dummy-factor error (NaN without dummies).
    pub f_value: f64,
    /// p value of that F.
    pub p_value: f64,
}

/// The screening analysis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Screening {
    /// One entry per factor, in design order.
    pub effects: Vec<Effect>,
    /// Corrected total sum of squares of the factorial runs.
    pub total_ss: f64,
    /// Error mean square from the dummies (NaN without dummies).
    pub error_ms: f64,
    /// Error degrees of freedom (number of dummies).
    pub error_df: usize,
    /// Factorial runs used (centre points excluded).
    pub runs: usize,
}

/// Screens factors of a two-level design; `dummy[j]` marks dummy columns.
pub fn screen(names: &[String], dummy: &[bool], x: &[Vec<f64>], y: &[f64]) -> Result<Screening, RsmError> {
    if names.len() != dummy.len() || x.len() != y.len() {
        return Err(RsmError::Mismatch("names, dummy flags, runs and responses must agree in size".into()));
    }
    if let Some((i, v)) = y.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(RsmError::BadResponse { index: i, value: *v });
    }
    let k = names.len();
    let idx: Vec<usize> = (0..x.len()).filter(|&i| x[i].iter().all(|v| v.abs() == 1.0)).collect();
    let n = idx.len();
    if n < 2 {
        return Err(RsmError::TooFewRuns { runs: n, terms: 2 });
    }
    let mean = idx.iter().map(|&i| y[i]).sum::<f64>() / n as f64;
    let total_ss: f64 = idx.iter().map(|&i| (y[i] - mean).powi(2)).sum();
    let mut effects: Vec<Effect> = (0..k)
        .map(|j| {
            let (mut sp, mut np, mut sm, mut nm) = (0.0, 0, 0.0, 0);
            for &i in &idx {
                if x[i][j] > 0.0 {
                    sp += y[i];
                    np += 1;
                } else {
                    sm += y[i];
                    nm += 1;
                }
            }
            let effect = sp / np.max(1) as f64 - sm / nm.max(1) as f64;
            let ss = n as f64 * effect * effect / 4.0;
            Effect {
                name: names[j].clone(),
                dummy: dummy[j],
                effect,
                sum_of_squares: ss,
                contribution_percent: 100.0 * ss / total_ss,
                rank: 0,
                f_value: f64::NAN,
                p_value: f64::NAN,
            }
        })
        .collect();
    let dummies: Vec<f64> = effects.iter().filter(|e| e.dummy).map(|e| e.sum_of_squares).collect();
    let error_df = dummies.len();
    let error_ms = if error_df > 0 { dummies.iter().sum::<f64>() / error_df as f64 } else { f64::NAN };
    let mut order: Vec<usize> = (0..k).filter(|&j| !effects[j].dummy).collect();
    order.sort_by(|&a, &b| effects[b].effect.abs().total_cmp(&effects[a].effect.abs()));
    for (r, &j) in order.iter().enumerate() {
        effects[j].rank = r + 1;
    }
    for e in effects.iter_mut() {
        if error_df > 0 {
            e.f_value = e.sum_of_squares / error_ms;
            e.p_value = f_pvalue(e.f_value, 1.0, error_df as f64);
        }
    }
    Ok(Screening { effects, total_ss, error_ms, error_df, runs: n })
}
