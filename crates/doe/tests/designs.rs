//! Defining properties of every design, checked rather than assumed.

use approx::assert_relative_eq;
use doe::*;

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Every column sums to zero and every pair of columns is orthogonal.
fn assert_orthogonal_and_balanced(d: &Design) {
    let k = d.factor_count();
    for i in 0..k {
        let ci = d.column(i);
        assert_eq!(ci.iter().sum::<f64>(), 0.0, "{}: column {i} unbalanced", d.kind);
        for j in i + 1..k {
            assert_eq!(dot(&ci, &d.column(j)), 0.0, "{}: columns {i} and {j} not orthogonal", d.kind);
        }
    }
}

#[test]
fn plackett_burman_designs_are_orthogonal_and_balanced() {
    for n in [8, 12, 16, 20, 24] {
        let d = plackett_burman(n, n - 1).unwrap();
        assert_eq!(d.len(), n);
        assert_orthogonal_and_balanced(&d);
        for r in &d.runs {
            assert!(r.iter().all(|v| *v == 1.0 || *v == -1.0));
        }
    }
}

#[test]
fn paper_screening_has_13_runs_with_a_centre_point() {
    let d = plackett_burman(12, 11).unwrap().with_center_points(1);
    assert_eq!(d.len(), 13);
    assert_eq!(d.runs[12], vec![0.0; 11]);
}

#[test]
fn full_and_fractional_factorials_are_orthogonal() {
    for k in 1..=6 {
        let d = full_factorial(k).unwrap();
        assert_eq!(d.len(), 1 << k);
        assert_orthogonal_and_balanced(&d);
    }
    let f = FractionalFactorial::new(5, &["E=ABCD"]).unwrap();
    assert_eq!(f.design.len(), 16);
    assert_orthogonal_and_balanced(&f.design);
    assert_eq!(f.resolution, 5);
    assert_eq!(f.defining_relation, vec![0b11111]);
    // E's column is the product of A, B, C, D.
    for r in &f.design.runs {
        assert_eq!(r[4], r[0] * r[1] * r[2] * r[3]);
    }
}

#[test]
fn fractional_alias_structure_matches_the_textbook() {
    // 2^(7-4) with D=AB, E=AC, F=BC, G=ABC: resolution III, A = BD = CE = FG.
    let f = FractionalFactorial::new(7, &["D=AB", "E=AC", "F=BC", "G=ABC"]).unwrap();
    assert_eq!(f.resolution, 3);
    assert_eq!(f.defining_relation.len(), 15);
    let a = f.aliases(0b1);
    let names: Vec<String> = a.iter().filter(|w| w.count_ones() == 2).map(|w| word_name(*w)).collect();
    assert_eq!(names, vec!["BD", "CE", "FG"]);
    assert!(f.alias_table(2)[0].starts_with("A = BD = CE = FG"));
    // 2^(6-2) with E=ABC, F=BCD: I = ABCE = BCDF = ADEF (resolution IV).
    let g = FractionalFactorial::new(6, &["E=ABC", "F=BCD"]).unwrap();
    assert_eq!(g.resolution, 4);
    let mut rel: Vec<String> = g.defining_relation.iter().map(|w| word_name(*w)).collect();
    rel.sort();
    assert_eq!(rel, vec!["ABCE", "ADEF", "BCDF"]);
}

#[test]
fn bad_generators_are_reported() {
    assert!(matches!(FractionalFactorial::new(5, &["E=ABXD"]), Err(DoeError::BadGenerator { .. })));
    assert!(matches!(FractionalFactorial::new(5, &["D=ABC"]), Err(DoeError::BadGenerator { .. })));
    assert!(matches!(FractionalFactorial::new(5, &["EABCD"]), Err(DoeError::BadGenerator { .. })));
    assert!(matches!(FractionalFactorial::new(5, &["E=A"]), Err(DoeError::BadGenerator { .. })));
    assert!(plackett_burman(10, 5).is_err());
    assert!(plackett_burman(12, 12).is_err());
}

#[test]
fn box_behnken_has_every_pair_at_plus_minus_one_with_the_others_at_zero() {
    for (k, runs) in [(3, 12), (4, 24), (5, 40)] {
        let d = box_behnken(k, 0).unwrap();
        assert_eq!(d.len(), runs);
        assert_orthogonal_and_balanced(&d);
        for i in 0..k {
            for j in i + 1..k {
                for (si, sj) in [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)] {
                    let hits = d
                        .runs
                        .iter()
                        .filter(|r| {
                            r[i] == si && r[j] == sj && (0..k).all(|m| m == i || m == j || r[m] == 0.0)
                        })
                        .count();
                    assert_eq!(hits, 1, "k = {k}, pair ({i}, {j}) at ({si}, {sj})");
                }
            }
        }
    }
    // The paper's design: 4 factors, 24 runs + 5 centre points = 29.
    let d = box_behnken(4, 5).unwrap();
    assert_eq!(d.len(), 29);
    assert_eq!(d.runs.iter().filter(|r| r.iter().all(|v| *v == 0.0)).count(), 5);
}

#[test]
fn box_behnken_six_and_seven_use_three_factor_blocks() {
    let d6 = box_behnken(6, 6).unwrap();
    assert_eq!(d6.len(), 54);
    let d7 = box_behnken(7, 6).unwrap();
    assert_eq!(d7.len(), 62);
    for d in [&d6, &d7] {
        assert_orthogonal_and_balanced(d);
        for r in d.runs.iter().filter(|r| r.iter().any(|v| *v != 0.0)) {
            assert_eq!(r.iter().filter(|v| **v != 0.0).count(), 3);
        }
        // Every factor at ±1 equally often.
        for j in 0..d.factor_count() {
            let c = d.column(j);
            assert_eq!(c.iter().filter(|v| **v == 1.0).count(), c.iter().filter(|v| **v == -1.0).count());
        }
    }
    // Seven factors: the Fano plane puts every pair together exactly once.
    for i in 0..7 {
        for j in i + 1..7 {
            let n = d7.runs.iter().filter(|r| r[i] == 1.0 && r[j] == 1.0).count();
            assert_eq!(n, 2, "pair ({i}, {j})");
        }
    }
    assert!(box_behnken(2, 0).is_err());
    assert!(box_behnken(8, 0).is_err());
}

#[test]
fn rotatable_ccd_has_the_right_axial_distance_and_equal_radial_variance() {
    for k in 2..=5 {
        let d = central_composite(k, CcdKind::Rotatable, 3).unwrap();
        let alpha = rotatable_alpha(k);
        assert_relative_eq!(alpha, ((1 << k) as f64).powf(0.25));
        assert_eq!(d.len(), (1 << k) + 2 * k + 3);
        let axial: Vec<&Vec<f64>> =
            d.runs.iter().filter(|r| r.iter().filter(|v| **v != 0.0).count() == 1).collect();
        assert_eq!(axial.len(), 2 * k);
        for r in axial {
            assert_relative_eq!(r.iter().map(|v| v.abs()).sum::<f64>(), alpha);
        }
        // Rotatability: the pure fourth moment equals 3× the mixed one
        // (Σx_i⁴ = 3·Σx_i²x_j²), the condition of Box & Hunter (1957).
        let s4: f64 = d.runs.iter().map(|r| r[0].powi(4)).sum();
        let s22: f64 = d.runs.iter().map(|r| r[0] * r[0] * r[1] * r[1]).sum();
        assert_relative_eq!(s4, 3.0 * s22, max_relative = 1e-12);
    }
    let fc = central_composite(3, CcdKind::FaceCentred, 0).unwrap();
    assert!(fc.runs.iter().flatten().all(|v| [-1.0, 0.0, 1.0].contains(v)));
    let ins = central_composite(3, CcdKind::Inscribed, 0).unwrap();
    assert!(ins.runs.iter().flatten().all(|v| v.abs() <= 1.0 + 1e-15));
}

#[test]
fn latin_hypercube_puts_one_point_in_every_stratum() {
    let n = 17;
    let d = latin_hypercube(n, 4, 99).unwrap();
    for j in 0..4 {
        let mut strata: Vec<usize> =
            d.column(j).iter().map(|v| (((v + 1.0) / 2.0) * n as f64) as usize).collect();
        strata.sort_unstable();
        assert_eq!(strata, (0..n).collect::<Vec<_>>());
    }
    assert_eq!(latin_hypercube(n, 4, 99).unwrap(), d, "seeded");
    assert_ne!(latin_hypercube(n, 4, 100).unwrap(), d);
}

#[test]
fn coded_and_actual_units_round_trip_and_bad_ranges_fail() {
    let f = Factor::new("shear_modulus", 1e6, 5e7).unwrap();
    assert_relative_eq!(f.to_actual(-1.0), 1e6);
    assert_relative_eq!(f.to_actual(1.0), 5e7);
    assert_relative_eq!(f.to_coded(f.to_actual(0.37)), 0.37, max_relative = 1e-12);
    assert!(matches!(Factor::new("x", 2.0, 1.0), Err(DoeError::BadRange { .. })));
    assert!(Factor::new("x", 1.0, 1.0).is_err());
    assert!(Factor::new("x", f64::NAN, 1.0).is_err());
}

#[test]
fn randomized_order_is_a_seeded_permutation_and_designs_serialise() {
    let mut d = box_behnken(4, 5).unwrap();
    d.randomize(7);
    let mut o = d.order.clone();
    o.sort_unstable();
    assert_eq!(o, (0..29).collect::<Vec<_>>());
    let text = serde_json::to_string(&d).unwrap();
    let back: Design = serde_json::from_str(&text).unwrap();
    assert_eq!(back, d);
}

#[test]
fn steepest_ascent_moves_in_proportion_to_the_coefficients() {
    let factors = vec![Factor::new("A", 0.0, 2.0).unwrap(), Factor::new("B", 10.0, 30.0).unwrap()];
    let path = SteepestPath {
        coefficients: vec![2.0, -1.0],
        factors,
        reference: 0,
        reference_step: 0.5,
        ascent: true,
    };
    let pts = path.points(None, 3).unwrap();
    // Δx_A = 0.5 (coded 0.5); Δx_B = −0.5·0.5 coded = −0.25 → −2.5 actual.
    assert_eq!(pts[0], vec![1.0, 20.0]);
    assert_relative_eq!(pts[1][0], 1.5);
    assert_relative_eq!(pts[1][1], 17.5);
    assert_relative_eq!(pts[2][1], 15.0);
    let down = SteepestPath { ascent: false, ..path.clone() }.points(None, 2).unwrap();
    assert_relative_eq!(down[1][0], 0.5);
    assert!(SteepestPath { coefficients: vec![0.0, 1.0], ..path }.points(None, 2).is_err());
}
