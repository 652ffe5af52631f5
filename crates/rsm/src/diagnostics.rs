//! Residual diagnostics: studentized residuals, leverage, Cook's distance,
//! and the Box-Cox power suggestion.

use serde::{Deserialize, Serialize};

use crate::dist::t_critical;
use crate::error::RsmError;
use crate::fit::{fit, Fit};

/// Per-run diagnostics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Diagnostics {
    /// Residuals.
    pub residuals: Vec<f64>,
    /// Leverage h_ii.
    pub leverage: Vec<f64>,
    /// Internally studentized residuals e/(σ̂√(1 − h)).
    pub studentized: Vec<f64>,
    /// Cook's distance r²·h/(p(1 − h)).
    pub cooks_distance: Vec<f64>,
}

/// Diagnostics of a fit.
pub fn diagnostics(f: &Fit) -> Diagnostics {
    let s = f.sigma2().sqrt();
    let p = f.rank as f64;
    let studentized: Vec<f64> =
        f.residuals.iter().zip(&f.leverage).map(|(e, h)| e / (s * (1.0 - h).sqrt())).collect();
    let cooks_distance =
        studentized.iter().zip(&f.leverage).map(|(r, h)| r * r * h / (p * (1.0 - h))).collect();
    Diagnostics { residuals: f.residuals.clone(), leverage: f.leverage.clone(), studentized, cooks_distance }
}

/// The Box-Cox profile: the λ that maximises the likelihood and a 95 %
/// interval, for a strictly positive response.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BoxCox {
    /// Best λ on the grid.
    pub lambda: f64,
    /// Lower end of the 95 % interval.
    pub low: f64,
    /// Upper end.
    pub high: f64,
    /// Whether λ = 1 (no transform) lies in the interval.
    pub none_needed: bool,
    /// A plain recommendation ("none", "log", "square root", "inverse", "power λ").
    pub recommendation: String,
}

/// Box-Cox analysis of `f`'s model on its data, λ ∈ [−3, 3].
///
/// Uses the geometric-mean-scaled transform so that residual sums of
/// squares are comparable across λ; the interval is Design-Expert's:
/// ln SS(λ) ≤ ln SS_min + t²(α/2, df)/df.
pub fn box_cox(f: &Fit) -> Result<BoxCox, RsmError> {
    if let Some((i, v)) = f.y.iter().enumerate().find(|(_, v)| **v <= 0.0) {
        return Err(RsmError::BadResponse { index: i, value: *v });
    }
    let n = f.y.len() as f64;
    let gm = (f.y.iter().map(|v| v.ln()).sum::<f64>() / n).exp();
    let ss_at = |lambda: f64| -> Result<f64, RsmError> {
        let yt: Vec<f64> =
            f.y.iter()
                .map(|v| {
                    if lambda.abs() < 1e-12 {
                        gm * v.ln()
                    } else {
                        (v.powf(lambda) - 1.0) / (lambda * gm.powf(lambda - 1.0))
                    }
                })
                .collect();
        Ok(fit(&f.model, &f.x, &yt)?.sse)
    };
    let grid: Vec<f64> = (0..=600).map(|i| -3.0 + i as f64 * 0.01).collect();
    let ss: Vec<f64> = grid.iter().map(|l| ss_at(*l)).collect::<Result<_, _>>()?;
    let (imin, smin) =
        ss.iter().enumerate().fold((0, f64::INFINITY), |a, (i, s)| if *s < a.1 { (i, *s) } else { a });
    let df = f.df_residual.max(1) as f64;
    let t = t_critical(0.05, df);
    let cut = smin.ln() + t * t / df;
    let inside: Vec<f64> = grid.iter().zip(&ss).filter(|(_, s)| s.ln() <= cut).map(|(l, _)| *l).collect();
    let low = inside.first().copied().unwrap_or(grid[imin]);
    let high = inside.last().copied().unwrap_or(grid[imin]);
    let lambda = grid[imin];
    let none_needed = low <= 1.0 && 1.0 <= high;
    let recommendation = if none_needed {
        "none".to_string()
    } else {
        let near = |v: f64| low <= v && v <= high;
        if near(0.0) {
            "log".into()
        } else if near(0.5) {
            "square root".into()
        } else if near(-1.0) {
            "inverse".into()
        } else {
            format!("power {lambda:.2}")
        }
    };
    Ok(BoxCox { lambda, low, high, none_needed, recommendation })
}
