//! ANOVA as Design-Expert prints it, fit statistics, and the fit summary.
//!
//! Term rows are partial (type III) sums of squares: the rise in the
//! residual sum of squares when the term alone is dropped. The model row is
//! the corrected total minus the residual. The residual splits into lack
//! of fit and pure error when runs are replicated (identical settings).

use serde::{Deserialize, Serialize};

use crate::dist::f_pvalue;
use crate::error::RsmError;
use crate::fit::{fit, Fit};
use crate::model::Model;

/// One ANOVA line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnovaRow {
    /// "Model", a term name, "Residual", "Lack of Fit", "Pure Error", "Cor Total".
    pub source: String,
    /// Sum of squares.
    pub sum_of_squares: f64,
    /// Degrees of freedom.
    pub df: usize,
    /// Mean square (NaN where not printed).
    pub mean_square: f64,
    /// F value (NaN where not printed).
    pub f_value: f64,
    /// p value (NaN where not printed).
    pub p_value: f64,
}

/// Fit statistics as Design-Expert's "Fit Statistics" table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitStatistics {
    /// Standard deviation √MS_residual.
    pub std_dev: f64,
    /// Mean response.
    pub mean: f64,
    /// Coefficient of variation, 100·std_dev/mean (%).
    pub cv_percent: f64,
    /// R².
    pub r_squared: f64,
    /// Adjusted R².
    pub adj_r_squared: f64,
    /// Predicted R² = 1 − PRESS/SS_total; NaN when a leverage is 1.
    pub pred_r_squared: f64,
    /// PRESS = Σ (e_i/(1 − h_ii))².
    pub press: f64,
    /// Adeq Precision (Stat-Ease): (max ŷ − min ŷ)/√(p·σ̂²/n).
    pub adeq_precision: f64,
}

/// The whole analysis of one fitted model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Anova {
    /// Rows in Design-Expert's order.
    pub rows: Vec<AnovaRow>,
    /// Fit statistics.
    pub stats: FitStatistics,
}

impl Anova {
    /// The row named `source`.
    pub fn row(&self, source: &str) -> Option<&AnovaRow> {
        self.rows.iter().find(|r| r.source == source)
    }
}

fn row(source: &str, ss: f64, df: usize, ms_error: Option<(f64, usize)>) -> AnovaRow {
    let ms = if df > 0 { ss / df as f64 } else { f64::NAN };
    let (f, p) = match ms_error {
        Some((mse, dfe)) if df > 0 && dfe > 0 => {
            let f = ms / mse;
            (f, f_pvalue(f, df as f64, dfe as f64))
        }
        _ => (f64::NAN, f64::NAN),
    };
    AnovaRow { source: source.into(), sum_of_squares: ss, df, mean_square: ms, f_value: f, p_value: p }
}

/// Pure-error sum of squares and df from replicated settings.
pub fn pure_error(x: &[Vec<f64>], y: &[f64]) -> (f64, usize) {
    let mut groups: Vec<(Vec<u64>, Vec<f64>)> = Vec::new();
    for (xi, yi) in x.iter().zip(y) {
        let key: Vec<u64> = xi.iter().map(|v| (v + 0.0).to_bits()).collect();
        match groups.iter_mut().find(|g| g.0 == key) {
            Some(g) => g.1.push(*yi),
            None => groups.push((key, vec![*yi])),
        }
    }
    let mut ss = 0.0;
    let mut df = 0;
    for (_, ys) in groups {
        if ys.len() > 1 {
            let m = ys.iter().sum::<f64>() / ys.len() as f64;
            ss += ys.iter().map(|v| (v - m) * (v - m)).sum::<f64>();
            df += ys.len() - 1;
        }
    }
    (ss, df)
}

/// ANOVA of a fit, with partial (type III) sums of squares per term.
pub fn anova(f: &Fit) -> Result<Anova, RsmError> {
    let n = f.n();
    if f.df_residual == 0 {
        return Err(RsmError::NoResidual(format!("{n} runs and rank {}", f.rank)));
    }
    let mean = f.y.iter().sum::<f64>() / n as f64;
    let sst: f64 = f.y.iter().map(|v| (v - mean) * (v - mean)).sum();
    let mse = f.sigma2();
    let dfe = f.df_residual;
    let df_model = f.rank - 1;
    let mut rows = vec![row("Model", sst - f.sse, df_model, Some((mse, dfe)))];
    for (j, t) in f.model.terms.iter().enumerate() {
        if t.is_intercept() || f.coefficients[j].is_nan() {
            continue;
        }
        let reduced = fit(&f.model.without(j), &f.x, &f.y)?;
        let df = f.rank - reduced.rank;
        rows.push(row(&t.name(), reduced.sse - f.sse, df, Some((mse, dfe))));
    }
    rows.push(row("Residual", f.sse, dfe, None));
    let (ss_pe, df_pe) = pure_error(&f.x, &f.y);
    if df_pe > 0 && dfe > df_pe {
        let ms_pe = ss_pe / df_pe as f64;
        rows.push(row("Lack of Fit", f.sse - ss_pe, dfe - df_pe, Some((ms_pe, df_pe))));
        rows.push(row("Pure Error", ss_pe, df_pe, None));
    }
    rows.push(row("Cor Total", sst, n - 1, None));
    Ok(Anova { rows, stats: fit_statistics(f) })
}

/// R², adjusted and predicted R², CV, Adeq Precision.
pub fn fit_statistics(f: &Fit) -> FitStatistics {
    let n = f.n() as f64;
    let p = f.rank as f64;
    let mean = f.y.iter().sum::<f64>() / n;
    let sst: f64 = f.y.iter().map(|v| (v - mean) * (v - mean)).sum();
    let s2 = f.sigma2();
    let press: f64 = f
        .residuals
        .iter()
        .zip(&f.leverage)
        .map(|(e, h)| if *h < 1.0 - 1e-12 { (e / (1.0 - h)).powi(2) } else { f64::NAN })
        .sum();
    let (lo, hi) =
        f.fitted.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    FitStatistics {
        std_dev: s2.sqrt(),
        mean,
        cv_percent: 100.0 * s2.sqrt() / mean,
        r_squared: 1.0 - f.sse / sst,
        adj_r_squared: 1.0 - (f.sse / f.df_residual as f64) / (sst / (n - 1.0)),
        pred_r_squared: 1.0 - press / sst,
        press,
        adeq_precision: (hi - lo) / (p * s2 / n).sqrt(),
    }
}

/// One line of the fit summary: a model order against the one below it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryRow {
    /// "Linear", "2FI", "Quadratic", "Cubic".
    pub source: String,
    /// Sequential (type I) sum of squares of the added terms.
    pub sequential_ss: f64,
    /// Its degrees of freedom (added estimable terms).
    pub df: usize,
    /// F against the residual of the larger model.
    pub f_value: f64,
    /// p value.
    pub p_value: f64,
    /// Lack-of-fit p value of the model (NaN without pure error).
    pub lack_of_fit_p: f64,
    /// Fit statistics of the model.
    pub stats: FitStatistics,
    /// Aliased terms of the model.
    pub aliased: Vec<String>,
}

/// Design-Expert's fit summary: linear, 2FI, quadratic and cubic, each with
/// its sequential sum of squares over the previous order.
pub fn fit_summary(k: usize, x: &[Vec<f64>], y: &[f64]) -> Result<Vec<SummaryRow>, RsmError> {
    let models = [
        ("Linear", Model::linear(k)),
        ("2FI", Model::two_fi(k)),
        ("Quadratic", Model::quadratic(k)),
        ("Cubic", Model::cubic(k)),
    ];
    let n = y.len();
    let mean = y.iter().sum::<f64>() / n as f64;
    let mut prev_sse: f64 = y.iter().map(|v| (v - mean) * (v - mean)).sum();
    let mut prev_rank = 1;
    let mut out = Vec::new();
    for (name, m) in models {
        if m.len() > n {
            break;
        }
        let f = fit(&m, x, y)?;
        let df = f.rank - prev_rank;
        let ss = prev_sse - f.sse;
        let (fv, pv) = if df > 0 && f.df_residual > 0 {
            let fv = (ss / df as f64) / f.sigma2();
            (fv, f_pvalue(fv, df as f64, f.df_residual as f64))
        } else {
            (f64::NAN, f64::NAN)
        };
        let (ss_pe, df_pe) = pure_error(x, y);
        let lof_p = if df_pe > 0 && f.df_residual > df_pe {
            let fl = ((f.sse - ss_pe) / (f.df_residual - df_pe) as f64) / (ss_pe / df_pe as f64);
            f_pvalue(fl, (f.df_residual - df_pe) as f64, df_pe as f64)
        } else {
            f64::NAN
        };
        out.push(SummaryRow {
            source: name.into(),
            sequential_ss: ss,
            df,
            f_value: fv,
            p_value: pv,
            lack_of_fit_p: lof_p,
            stats: fit_statistics(&f),
            aliased: f.aliased.clone(),
        });
        prev_sse = f.sse;
        prev_rank = f.rank;
        if f.df_residual == 0 {
            break;
        }
    }
    Ok(out)
}
