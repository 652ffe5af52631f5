//! Mohr-Coulomb fit of peak shear stress against normal stress.

use serde::{Deserialize, Serialize};

/// τ = c + σ·tan φ, fitted by least squares.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct MohrCoulomb {
    /// Internal friction angle φ (degrees).
    pub friction_angle_deg: f64,
    /// Cohesion c (Pa).
    pub cohesion: f64,
    /// Coefficient of determination of the line.
    pub r_squared: f64,
}

impl MohrCoulomb {
    /// Cohesion expressed as a force on a shear plane of area `area` (N),
    /// as the paper reports it (9.57-14.70 N).
    pub fn cohesion_force(&self, area: f64) -> f64 {
        self.cohesion * area
    }
}

/// Fits at least two (normal stress, peak shear stress) pairs (Pa).
pub fn fit_mohr_coulomb(points: &[(f64, f64)]) -> Option<MohrCoulomb> {
    if points.len() < 2 || points.iter().any(|(s, t)| !s.is_finite() || !t.is_finite()) {
        return None;
    }
    let n = points.len() as f64;
    let ms = points.iter().map(|p| p.0).sum::<f64>() / n;
    let mt = points.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = points.iter().map(|p| (p.0 - ms).powi(2)).sum();
    if sxx == 0.0 {
        return None;
    }
    let sxy: f64 = points.iter().map(|p| (p.0 - ms) * (p.1 - mt)).sum();
    let slope = sxy / sxx;
    let c = mt - slope * ms;
    let ss_tot: f64 = points.iter().map(|p| (p.1 - mt).powi(2)).sum();
    let ss_res: f64 = points.iter().map(|p| (p.1 - c - slope * p.0).powi(2)).sum();
    Some(MohrCoulomb {
        friction_angle_deg: slope.atan().to_degrees(),
        cohesion: c,
        r_squared: if ss_tot > 0.0 { 1.0 - ss_res / ss_tot } else { 1.0 },
    })
}
