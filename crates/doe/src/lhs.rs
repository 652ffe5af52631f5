//! Seeded Latin hypercube samples in coded units.

use seeded_rng::Rng;

use crate::design::{coded_factors, Design};
use crate::error::DoeError;

/// `n` points in [−1, 1]^k: each factor's range is cut into n equal strata
/// and every stratum holds exactly one point, at a random place within it
/// (McKay, Beckman & Conover 1979).
pub fn latin_hypercube(n: usize, k: usize, seed: u64) -> Result<Design, DoeError> {
    if n == 0 || k == 0 {
        return Err(DoeError::Unsupported(
            "a Latin hypercube needs at least one point and one factor".into(),
        ));
    }
    let mut rng = Rng::new(seed);
    let mut runs = vec![vec![0.0; k]; n];
    for j in 0..k {
        let perm = rng.permutation(n);
        for (i, &stratum) in perm.iter().enumerate() {
            let u = (stratum as f64 + rng.uniform()) / n as f64;
            runs[i][j] = 2.0 * u - 1.0;
        }
    }
    Design::new(&format!("latin hypercube {n}"), coded_factors(k), runs)
}
