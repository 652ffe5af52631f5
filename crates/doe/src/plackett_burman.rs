//! Plackett-Burman screening designs of 8, 12, 16, 20 and 24 runs.
//!
//! Each design is N − 1 cyclic shifts of a generator row plus a row of all
//! minus signs (Plackett & Burman 1946, Biometrika 33, the first rows of
//! their Table). Columns beyond the real factors are dummy factors: their
//! effects estimate the error.

use crate::design::{coded_factors, Design};
use crate::error::DoeError;

/// Generator rows of Plackett & Burman (1946).
fn generator(n: usize) -> Option<&'static str> {
    Some(match n {
        8 => "+++-+--",
        12 => "++-+++---+-",
        16 => "++++-+-++--+---",
        20 => "++--++++-+-+----++-",
        24 => "+++++-+-++--++--+-+----",
        _ => return None,
    })
}

/// The N-run Plackett-Burman design for `factors` columns (≤ N − 1; real
/// and dummy together), in the order of the published construction.
pub fn plackett_burman(n: usize, factors: usize) -> Result<Design, DoeError> {
    let g = generator(n).ok_or_else(|| {
        DoeError::Unsupported(format!(
            "Plackett-Burman designs exist here for 8, 12, 16, 20, 24 runs, not {n}"
        ))
    })?;
    if factors == 0 || factors > n - 1 {
        return Err(DoeError::Unsupported(format!(
            "a {n}-run Plackett-Burman design holds 1-{} factors",
            n - 1
        )));
    }
    let row: Vec<f64> = g.chars().map(|c| if c == '+' { 1.0 } else { -1.0 }).collect();
    let m = n - 1;
    let mut runs = Vec::with_capacity(n);
    for shift in 0..m {
        runs.push((0..factors).map(|j| row[(j + m - shift) % m]).collect());
    }
    runs.push(vec![-1.0; factors]);
    Design::new(&format!("plackett-burman {n}"), coded_factors(factors), runs)
}
