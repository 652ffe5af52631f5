//! Central composite designs: rotatable, face-centred and inscribed.

use serde::{Deserialize, Serialize};

use crate::design::Design;
use crate::error::DoeError;
use crate::factorial::full_factorial;

/// Where the axial points sit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CcdKind {
    /// α = F^{1/4} (F factorial runs): the variance of a prediction depends
    /// only on the distance from the centre (Box & Hunter 1957).
    Rotatable,
    /// α = 1: axial points on the faces, three levels.
    FaceCentred,
    /// The rotatable design scaled so that the axial points sit at ±1 and
    /// the factorial points inside.
    Inscribed,
}

/// A central composite design on a full 2^k factorial.
pub fn central_composite(k: usize, kind: CcdKind, center_points: usize) -> Result<Design, DoeError> {
    if !(2..=10).contains(&k) {
        return Err(DoeError::Unsupported(format!(
            "central composite designs here take 2-10 factors, not {k}"
        )));
    }
    let fact = full_factorial(k)?;
    let alpha = ((1usize << k) as f64).powf(0.25);
    let (f_scale, a) = match kind {
        CcdKind::Rotatable => (1.0, alpha),
        CcdKind::FaceCentred => (1.0, 1.0),
        CcdKind::Inscribed => (1.0 / alpha, 1.0),
    };
    let mut runs: Vec<Vec<f64>> = fact.runs.iter().map(|r| r.iter().map(|v| v * f_scale).collect()).collect();
    for j in 0..k {
        for s in [-1.0, 1.0] {
            let mut row = vec![0.0; k];
            row[j] = s * a;
            runs.push(row);
        }
    }
    let name = format!("central composite {k} ({kind:?}, alpha {a:.4})");
    Ok(Design::new(&name, fact.factors, runs)?.with_center_points(center_points))
}

/// The rotatable axial distance for k factors on a full factorial.
pub fn rotatable_alpha(k: usize) -> f64 {
    ((1usize << k) as f64).powf(0.25)
}
