//! Box-Behnken designs for 3 to 7 factors.
//!
//! For 3-5 factors every pair of factors takes the four combinations of ±1
//! with the others at 0 (4·C(k,2) runs: 12, 24, 40). For 6 and 7 factors
//! Box & Behnken (1960, Technometrics 2, Table 1) use blocks of three
//! factors at the eight combinations of ±1: six blocks (48 runs) for 6
//! factors, the seven lines of the Fano plane (56 runs, each pair of
//! factors together exactly once) for 7. Centre points are added by the
//! caller: 4 factors with 5 centre points is the paper's 29 runs.

use crate::design::{coded_factors, Design};
use crate::error::DoeError;

/// The Box-Behnken design for `k` factors with `center_points` centre runs.
pub fn box_behnken(k: usize, center_points: usize) -> Result<Design, DoeError> {
    let blocks: Vec<Vec<usize>> = match k {
        3..=5 => {
            let mut b = Vec::new();
            for i in 0..k {
                for j in i + 1..k {
                    b.push(vec![i, j]);
                }
            }
            b
        }
        6 => vec![vec![0, 1, 3], vec![1, 2, 4], vec![2, 3, 5], vec![0, 3, 4], vec![1, 4, 5], vec![0, 2, 5]],
        7 => vec![
            vec![3, 4, 5],
            vec![0, 5, 6],
            vec![1, 4, 6],
            vec![0, 1, 3],
            vec![2, 3, 6],
            vec![1, 2, 5],
            vec![0, 2, 4],
        ],
        _ => {
            return Err(DoeError::Unsupported(format!("Box-Behnken designs here take 3-7 factors, not {k}")))
        }
    };
    let mut runs = Vec::new();
    for b in &blocks {
        let m = b.len();
        for s in 0..1usize << m {
            let mut row = vec![0.0; k];
            for (t, &f) in b.iter().enumerate() {
                // The first factor of the block alternates slowest, as in the
                // usual tables (−−, −+, +−, ++ for a pair).
                row[f] = if s >> (m - 1 - t) & 1 == 1 { 1.0 } else { -1.0 };
            }
            runs.push(row);
        }
    }
    Ok(Design::new(&format!("box-behnken {k}"), coded_factors(k), runs)?.with_center_points(center_points))
}
