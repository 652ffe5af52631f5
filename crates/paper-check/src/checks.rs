//! Every figure the paper's tables determine, recomputed.

use rsm::{anova, fit, screen, Model};

use crate::check::{Check, Verdict};
use crate::data::PaperData;

/// A single sign flip in a two-level design that makes every column
/// balanced and every pair orthogonal: `(run, factor)`.
pub fn find_sign_fix(runs: &[Vec<f64>]) -> Option<(usize, usize)> {
    let ok = |r: &[Vec<f64>]| {
        let k = r[0].len();
        (0..k).all(|i| {
            r.iter().map(|x| x[i]).sum::<f64>() == 0.0
                && (i + 1..k).all(|j| r.iter().map(|x| x[i] * x[j]).sum::<f64>() == 0.0)
        })
    };
    if ok(runs) {
        return None;
    }
    for i in 0..runs.len() {
        for j in 0..runs[i].len() {
            let mut r = runs.to_vec();
            r[i][j] = -r[i][j];
            if ok(&r) {
                return Some((i, j));
            }
        }
    }
    None
}

/// Table 3 → Table 4.
fn screening_checks(d: &PaperData, out: &mut Vec<Check>) {
    let t3 = &d.table3_plackett_burman_runs;
    let factorial: Vec<usize> =
        (0..t3.runs.len()).filter(|&i| t3.runs[i].iter().all(|v| *v != 0.0)).collect();
    let x: Vec<Vec<f64>> = factorial.iter().map(|&i| t3.runs[i].clone()).collect();
    let y: Vec<f64> = factorial.iter().map(|&i| t3.r1_deg[i]).collect();
    let names = t3.factors.clone();
    let dummy: Vec<bool> =
        names.iter().map(|n| !["A", "B", "C", "D", "E", "F"].contains(&n.as_str())).collect();
    let fix = find_sign_fix(&x);
    let mut design =
        Check::cannot("table3.design", "Table 3 is an orthogonal, balanced Plackett-Burman design", None, "");
    design.verdict = if fix.is_none() { Verdict::Reproduced } else { Verdict::NotReproduced };
    design.reason = match fix {
        None => "every column balanced, every pair orthogonal".into(),
        Some((r, c)) => format!(
            "column {} is unbalanced and not orthogonal to the others; flipping run {} of {} from {} to {} \
             makes the design orthogonal: a likely transcription error, shown below as 'corrected'",
            names[c],
            factorial[r] + 1,
            names[c],
            x[r][c],
            -x[r][c]
        ),
    };
    out.push(design);
    let Ok(as_printed) = screen(&names, &dummy, &x, &y) else { return };
    let corrected = fix.and_then(|(r, c)| {
        let mut xc = x.clone();
        xc[r][c] = -xc[r][c];
        screen(&names, &dummy, &xc, &y).ok()
    });
    // The paper's contributions use the corrected total over all 13 runs
    // (the centre point included): test which total it used.
    let all_mean = t3.r1_deg.iter().sum::<f64>() / t3.r1_deg.len() as f64;
    let total13: f64 = t3.r1_deg.iter().map(|v| (v - all_mean).powi(2)).sum();
    // Responses are printed to 0.01°: an effect (a difference of two means)
    // can move by 0.01, a sum of squares by (N/2)·|effect|·0.01, a
    // contribution by that over the total.
    for row in &d.table4_significance {
        let Some(j) = names.iter().position(|n| *n == row.factor) else { continue };
        let e = &as_printed.effects[j];
        let ec = corrected.as_ref().map(|c| &c.effects[j]);
        let tol_effect = 0.005 + 0.01;
        let tol_ss = 0.005 + 6.0 * e.effect.abs().max(row.effect.abs()) * 0.01;
        let tol_contrib = 0.5 * 10f64.powi(-3) + 100.0 * tol_ss / total13;
        let reason = |what: &str, paper: f64, corrected: Option<f64>, tol: f64| match corrected {
            Some(c) if (c - paper).abs() <= tol => {
                format!("{what} from Table 3 as printed differs; with the corrected sign it is reproduced")
            }
            Some(c) => format!(
                "{what} differs as printed, and still by {:.2} % after the sign correction: more than the \
                 rounding of the printed responses explains",
                100.0 * (c - paper).abs() / paper.abs()
            ),
            None => format!("{what} from Table 3 differs beyond the rounding of the printed responses"),
        };
        let items = [
            (
                "effect",
                "effect (mean at +1 minus mean at -1)",
                row.effect,
                e.effect,
                ec.map(|c| c.effect),
                tol_effect,
            ),
            (
                "ss",
                "sum of squares (N·effect²/4, N = 12)",
                row.sum_of_squares,
                e.sum_of_squares,
                ec.map(|c| c.sum_of_squares),
                tol_ss,
            ),
            (
                "contribution",
                "contribution (% of the corrected total of all 13 runs)",
                row.contribution_percent,
                100.0 * e.sum_of_squares / total13,
                ec.map(|c| 100.0 * c.sum_of_squares / total13),
                tol_contrib,
            ),
        ];
        for (key, what, paper, ours, corr, tol) in items {
            let mut c = Check::compare_within(
                &format!("table4.{}.{key}", row.factor),
                &format!("{what} of {}", row.factor),
                paper,
                ours,
                tol,
                &reason(key, paper, corr, tol),
            );
            if let Some(v) = corr {
                c = c.with_corrected(v);
            }
            out.push(c);
        }
    }
    // Ranking of the four factors carried forward.
    let mut c = Check::cannot("table4.selection", "A, B, C, D are the four largest effects", None, "");
    let source = corrected.as_ref().unwrap_or(&as_printed);
    let mut ranked: Vec<&str> =
        source.effects.iter().filter(|e| !e.dummy && e.rank <= 4).map(|e| e.name.as_str()).collect();
    ranked.sort_unstable();
    c.verdict = if ranked == ["A", "B", "C", "D"] { Verdict::Reproduced } else { Verdict::NotReproduced };
    c.reason = format!("the four largest real effects are {}", ranked.join(", "));
    out.push(c);
}

/// Table 5: relative errors and the choice of the centre.
fn steepest_checks(d: &PaperData, out: &mut Vec<Check>) {
    let target = d.scalars.measured_angle_deg;
    let mut best = (0, f64::INFINITY);
    for (i, r) in d.table5_steepest_ascent.rows.iter().enumerate() {
        let err = 100.0 * (r[4] - target).abs() / target;
        if err < best.1 {
            best = (i, err);
        }
        // R1 is printed to 0.1°: the error can move by 100·0.05/53 %.
        out.push(Check::compare_within(
            &format!("table5.{}.relative_error", i + 1),
            &format!("relative error of step {} to {target}°", i + 1),
            r[5],
            err,
            0.005 + 100.0 * 0.05 / target,
            "|R1 − 53|/53 of the printed R1 gives a different value",
        ));
    }
    let mut c = Check::cannot("table5.centre", "step 3 has the least relative error", None, "");
    c.verdict = if best.0 == 2 { Verdict::Reproduced } else { Verdict::NotReproduced };
    c.reason = format!("least error at step {} ({:.2} %)", best.0 + 1, best.1);
    out.push(c);
}

fn coded_table6(d: &PaperData) -> (Vec<Vec<f64>>, Vec<f64>) {
    let letters = ["A", "B", "C", "D"];
    let x = d
        .table6
        .iter()
        .map(|r| {
            (0..4)
                .map(|k| {
                    let [lo, hi] = d.table6_coding[letters[k]];
                    let c = (r[k] - 0.5 * (lo + hi)) / (0.5 * (hi - lo));
                    // Coded levels are −1, 0, 1 up to the printed decimals.
                    if (c - c.round()).abs() < 1e-6 {
                        c.round()
                    } else {
                        c
                    }
                })
                .collect()
        })
        .collect();
    (x, d.table6.iter().map(|r| r[4]).collect())
}

/// Table 6 → Table 7 and its statistics.
fn anova_checks(d: &PaperData, out: &mut Vec<Check>) {
    let (x, y) = coded_table6(d);
    // Design structure.
    let bbd = doe::box_behnken(4, 0).expect("4-factor design exists");
    let mut missing = 0;
    for r in &bbd.runs {
        if !x.iter().any(|xi| xi == r) {
            missing += 1;
        }
    }
    let centres = x.iter().filter(|r| r.iter().all(|v| *v == 0.0)).count();
    let mut c = Check::cannot(
        "table6.design",
        "Table 6 is a 4-factor Box-Behnken design with 5 centre points",
        None,
        "",
    );
    c.verdict = if missing == 0 && centres == 5 && x.len() == 29 {
        Verdict::Reproduced
    } else {
        Verdict::NotReproduced
    };
    c.reason = format!("{} of 24 edge runs present, {centres} centre points, {} runs", 24 - missing, x.len());
    out.push(c);

    let formula = d.table7_terms.join(" + ");
    let model = match Model::parse(&formula, 4) {
        Ok(m) => m,
        Err(e) => {
            out.push(Check::cannot("table7", "Table 7", None, &format!("the term list does not parse: {e}")));
            return;
        }
    };
    let Ok(f) = fit(&model, &x, &y) else { return };
    let Ok(a) = anova(&f) else { return };
    let why = "refitting the listed terms to Table 6 gives a different value";
    for row in &d.table7_anova {
        let Some(ours) = a.row(&row.source) else {
            out.push(Check::cannot(
                &format!("table7.{}", row.source),
                "row",
                Some(row.ss),
                "no such row in our ANOVA",
            ));
            continue;
        };
        out.push(Check::compare(
            &format!("table7.{}.ss", row.source),
            &format!("sum of squares of {}", row.source),
            row.ss,
            ours.sum_of_squares,
            2,
            why,
        ));
        if let Some(fv) = row.f {
            if ours.f_value.is_finite() {
                out.push(Check::compare(
                    &format!("table7.{}.f", row.source),
                    &format!("F value of {}", row.source),
                    fv,
                    ours.f_value,
                    2,
                    why,
                ));
            }
        }
    }
    // Internal consistency of Table 7 with itself.
    let get = |s: &str| d.table7_anova.iter().find(|r| r.source == s);
    if let (Some(m), Some(r), Some(l), Some(p), Some(t)) =
        (get("Model"), get("Residual"), get("Lack of Fit"), get("Pure Error"), get("Cor Total"))
    {
        out.push(Check::compare(
            "table7.internal.total",
            "Cor Total = Model + Residual (Table 7 alone)",
            t.ss,
            m.ss + r.ss,
            2,
            "Table 7 does not add up",
        ));
        out.push(Check::compare(
            "table7.internal.residual",
            "Residual = Lack of Fit + Pure Error (Table 7 alone)",
            r.ss,
            l.ss + p.ss,
            2,
            "Table 7 does not add up",
        ));
        out.push(Check::compare(
            "table7.internal.r_squared",
            "R² = Model SS / Cor Total SS (Table 7 alone)",
            d.table7_statistics.r_squared,
            m.ss / t.ss,
            2,
            "the printed R² does not follow from Table 7's own sums",
        ));
        out.push(Check::compare(
            "table7.internal.adj_r_squared",
            "adjusted R² from Table 7's own sums",
            d.table7_statistics.adj_r_squared,
            1.0 - (r.ss / r.df as f64) / (t.ss / t.df as f64),
            2,
            "the printed adjusted R² does not follow from Table 7's own sums",
        ));
        let mean = y.iter().sum::<f64>() / y.len() as f64;
        out.push(Check::compare(
            "table7.internal.cv",
            "CV = 100·√MS_residual / mean of Table 6 (Table 7's residual)",
            d.table7_statistics.cv_percent,
            100.0 * (r.ss / r.df as f64).sqrt() / mean,
            2,
            "the printed CV does not follow from Table 7's residual and Table 6's mean",
        ));
        if let (Some(rf), Some(lm), Some(pm)) = (r.f, l.ms, p.ms) {
            out.push(Check::compare(
                "table7.internal.lack_of_fit_f",
                "the F printed on the Residual row = MS lack of fit / MS pure error (Table 7 alone)",
                rf,
                lm / pm,
                2,
                "Table 7's lack-of-fit F does not follow from its own mean squares",
            ));
        }
        if let Some(ours) = a.row("Lack of Fit") {
            if let Some(rf) = r.f {
                out.push(Check::compare(
                    "table7.lack_of_fit_f",
                    "lack-of-fit F of the refit",
                    rf,
                    ours.f_value,
                    2,
                    "refitting gives a different lack-of-fit F",
                ));
            }
        }
        let (ss_pe, df_pe) = rsm::pure_error(&x, &y);
        out.push(
            Check::compare(
                "table7.pure_error.from_centre_points",
                "pure error from the five centre-point replicates of Table 6",
                p.ss,
                ss_pe,
                2,
                "",
            )
            .because(format!(
                "the five centre points (26.55, 26.87, 27.00, 28.72, 30.16°) give {ss_pe:.2} on {df_pe} df; the \
                 printed pure error is {:.0}× larger",
                p.ss / ss_pe
            )),
        );
    }
    let s = &a.stats;
    let t = &d.table7_statistics;
    out.push(Check::compare("table7.stats.r_squared", "R² of the refit", t.r_squared, s.r_squared, 2, why));
    out.push(Check::compare(
        "table7.stats.adj_r_squared",
        "adjusted R² of the refit",
        t.adj_r_squared,
        s.adj_r_squared,
        2,
        why,
    ));
    out.push(Check::compare("table7.stats.cv", "CV of the refit (%)", t.cv_percent, s.cv_percent, 2, why));
    out.push(Check::compare(
        "table7.stats.adeq_precision",
        "Adeq precision of the refit",
        t.adeq_precision,
        s.adeq_precision,
        2,
        why,
    ));
}

fn eq7_value(d: &PaperData, a: f64, b: f64, c: f64, dd: f64, unsigned_sign: f64) -> f64 {
    d.equation7_actual
        .terms
        .iter()
        .map(|(name, coef)| {
            let v = if name == "1" {
                1.0
            } else {
                let t = Model::parse(name, 4).expect("Eq. 7 terms are valid").terms[1].clone();
                t.eval(&[a, b, c, dd])
            };
            let sign = if *name == d.equation7_actual.unsigned_term { unsigned_sign } else { 1.0 };
            sign * coef * v
        })
        .sum()
}

/// Eq. 7, the optimum, Eq. 8.
fn optimum_checks(d: &PaperData, out: &mut Vec<Check>) {
    let o = &d.scalars.optimum;
    let num = |k: &str| o.get(k).and_then(|v| v.as_f64()).unwrap_or(f64::NAN);
    let (a, b, c, dd) =
        (num("shear_modulus_mpa"), num("restitution"), num("rolling_friction"), num("surface_energy_j_m2"));
    let target = d.scalars.predicted_angle_at_optimum_deg;
    let mut options = Vec::new();
    for (unit, scale) in [("MPa", 1.0), ("Pa", 1e6)] {
        for sign in [1.0, -1.0] {
            let v = eq7_value(d, a * scale, b, c, dd, sign);
            options.push((unit, sign, v));
        }
    }
    let (unit, sign, best) = options
        .iter()
        .copied()
        .min_by(|x, y| (x.2 - target).abs().total_cmp(&(y.2 - target).abs()))
        .expect("four options");
    let listing: Vec<String> = options
        .iter()
        .map(|(u, s, v)| format!("A in {u}, {}: {v:.2}°", if *s > 0.0 { "+AB²" } else { "−AB²" }))
        .collect();
    out.push(
        Check::compare("eq7.at_optimum", "Eq. 7 at the reported optimum", target, best, 2, "")
            .because(format!(
                "no reading of the printed Eq. 7 gives {target}° at the optimum ({}); nearest: A in {unit}, {} sign",
                listing.join("; "),
                if sign > 0.0 { "+" } else { "−" }
            )),
    );
    // Our own fit at the optimum, and what the simulations there gave.
    let (x, y) = coded_table6(d);
    let letters = ["A", "B", "C", "D"];
    let coded: Vec<f64> = [a, b, c, dd]
        .iter()
        .enumerate()
        .map(|(k, v)| {
            let [lo, hi] = d.table6_coding[letters[k]];
            (v - 0.5 * (lo + hi)) / (0.5 * (hi - lo))
        })
        .collect();
    if let Ok(model) = Model::parse(&d.table7_terms.join(" + "), 4) {
        if let Ok(f) = fit(&model, &x, &y) {
            out.push(Check::compare(
                "fit.at_optimum",
                "the Table 7 model refitted to Table 6, at the reported optimum",
                target,
                f.predict(&coded),
                2,
                "the refitted surface does not predict the reported angle there",
            ));
        }
    }
    let at_centre: Vec<f64> = x
        .iter()
        .zip(&y)
        .filter(|(xi, _)| xi.iter().zip(&coded).all(|(p, q)| (p - q).abs() < 1e-9))
        .map(|(_, v)| *v)
        .collect();
    if !at_centre.is_empty() {
        let mean = at_centre.iter().sum::<f64>() / at_centre.len() as f64;
        out.push(
            Check::compare("table6.at_optimum", "Table 6's own simulations at the reported optimum", target, mean, 2, "")
                .because(format!(
                    "the reported optimum is the design centre; the paper's {} simulations there gave {:?}°, mean {mean:.2}°, \
                     not {target}° (and not the measured {}°)",
                    at_centre.len(),
                    at_centre,
                    d.scalars.measured_angle_deg
                )),
        );
    }
    let m = d.scalars.measured_angle_deg;
    out.push(Check::compare(
        "deviation",
        "deviation |51.82 − 53|/53 (%)",
        d.scalars.deviation_percent,
        100.0 * (target - m).abs() / m,
        2,
        "the printed deviation does not follow from 51.82° and 53°",
    ));
    let s = &d.scalars;
    out.push(Check::compare(
        "eq8.comprehensive_error",
        "Eq. 8: mean of the width and depth relative errors (%)",
        s.comprehensive_error_percent,
        0.5 * (s.furrow_width_relative_error_percent + s.furrow_depth_relative_error_percent),
        2,
        "Eq. 8 on the printed errors gives a different value",
    ));
    out.push(Check::cannot(
        "furrow.relative_errors",
        "furrow width and depth relative errors",
        Some(s.furrow_width_relative_error_percent),
        "the paper gives neither the measured nor the simulated widths and depths",
    ));
}

/// Runs every check.
pub fn run_checks(d: &PaperData) -> Vec<Check> {
    let mut out = Vec::new();
    screening_checks(d, &mut out);
    steepest_checks(d, &mut out);
    anova_checks(d, &mut out);
    optimum_checks(d, &mut out);
    gap_checks(d, &mut out);
    furrow_checks(d, &mut out);
    site_checks(d, &mut out);
    out
}

/// Did any of the paper's own simulations come near the measured angle?
/// Every simulated angle it prints (Tables 3, 5 and 6) is either a heap or
/// a block that (nearly) stands; the measured angle is compared with the
/// nearest of them, and the largest gap around it is named.
fn gap_checks(d: &PaperData, out: &mut Vec<Check>) {
    let mut all: Vec<f64> = d.table3_plackett_burman_runs.r1_deg.clone();
    all.extend(d.table5_steepest_ascent.rows.iter().map(|r| r[4]));
    all.extend(d.table6.iter().map(|r| r[4]));
    all.sort_by(f64::total_cmp);
    let m = d.scalars.measured_angle_deg;
    let below = all.iter().copied().filter(|v| *v <= m).fold(f64::NAN, f64::max);
    let above = all.iter().copied().filter(|v| *v >= m).fold(f64::NAN, f64::min);
    let nearest = if (m - below).abs() <= (above - m).abs() || above.is_nan() { below } else { above };
    let standing = all.iter().filter(|v| **v >= 89.995).count();
    out.push(
        Check::compare_within(
            "simulations.near_target",
            "the paper's simulated angle nearest the measured one (Tables 3, 5, 6; within 10 %)",
            m,
            nearest,
            0.1 * m,
            "",
        )
        .because(format!(
            "none of the paper's {} simulated angles lies within {:.1}° of the measured {m}°: the steepest heap is \
             {below:.2}°, the next value {above:.2}°, and {standing} are 90° (the block stood); the model jumps from a \
             heap to a standing block, and the measured angle lies in the jump its simulations never visited",
            all.len(),
            (nearest - m).abs(),
        )),
    );
}

/// The furrow set-up: does the stated particle count fill the stated bin
/// as deep as the stated furrow? (Random close-ish packing 0.6.)
fn furrow_checks(d: &PaperData, out: &mut Vec<Check>) {
    let Some(f) = d.other.get("furrow_setup") else { return };
    let get = |k: &str| f.get(k).and_then(serde_json::Value::as_f64);
    let (Some(n), Some(r), Some(l), Some(w), Some(depth)) = (
        get("particles"),
        get("particle_radius_mm"),
        get("bin_length_mm"),
        get("bin_width_mm"),
        get("furrow_depth_mm"),
    ) else {
        return;
    };
    let v = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let soil = n * v / (0.6 * l * w);
    let ok = soil >= depth;
    out.push(Check {
        id: "furrow.soil_depth".into(),
        what: "soil depth (mm) that the stated particle count gives in the stated bin, against the furrow depth".into(),
        paper: Some(depth),
        ours: Some(soil),
        ours_corrected: None,
        difference: Some(soil - depth),
        verdict: if ok { Verdict::Reproduced } else { Verdict::NotReproduced },
        reason: if ok {
            "the soil is at least as deep as the furrow".into()
        } else {
            format!(
                "{n:.0} particles of radius {r} mm fill the {l:.0} x {w:.0} mm bin only {soil:.1} mm deep at a packing \
                 of 0.6, less than the {depth} mm furrow; a 90 mm furrow needs at least {:.2e}",
                0.6 * l * w * depth / v
            )
        },
    });
}

/// The three sites' direct shear results (its Fig. 5 and conclusion 1)
/// against what its text says of them: "only the soil of Duchang County
/// has a great internal friction and less cohesion", and "there is no
/// difference in three locations".
fn site_checks(d: &PaperData, out: &mut Vec<Check>) {
    let site = |k: &str| -> Option<Vec<(String, f64)>> {
        let m = d.scalars.other.get(k)?.as_object()?;
        Some(m.iter().filter_map(|(n, v)| Some((n.clone(), v.as_f64()?))).collect())
    };
    let (Some(phi), Some(c)) = (site("friction_angles_deg"), site("cohesion_n")) else { return };
    let Some(duchang) = phi.iter().find(|(n, _)| n == "duchang").map(|p| p.1) else { return };
    let by = |v: &[(String, f64)], max: bool| {
        v.iter().cloned().reduce(|a, b| if (b.1 > a.1) == max { b } else { a }).expect("three sites")
    };
    let (hi_phi, lo_c) = (by(&phi, true), by(&c, false));
    let duchang_c = c.iter().find(|(n, _)| n == "duchang").map_or(f64::NAN, |p| p.1);
    out.push(
        Check::compare_within(
            "sites.greatest_friction",
            "the friction angle (°) of the site the text names as the one of great internal friction (Duchang) \
             against the greatest of the three",
            duchang,
            hi_phi.1,
            0.005,
            "",
        )
        .because(if hi_phi.0 == "duchang" {
            "Duchang has the greatest friction angle, as the text says".into()
        } else {
            format!(
                "the text names Duchang (33.22°, cohesion {duchang_c} N) as the soil of great friction and less \
                 cohesion; its own numbers give both to {} ({:.2}°, {} N, the least cohesion {} N at {})",
                hi_phi.0, hi_phi.1, c.iter().find(|(n, _)| *n == hi_phi.0).map_or(f64::NAN, |p| p.1), lo_c.1, lo_c.0
            )
        }),
    );
    let span = |v: &[(String, f64)]| by(v, true).1 - by(v, false).1;
    let mean = |v: &[(String, f64)]| v.iter().map(|p| p.1).sum::<f64>() / v.len() as f64;
    // Σ (x − mean)² at unit uncertainty: χ² of one value fitted to all.
    let scatter = |v: &[(String, f64)]| v.iter().map(|p| (p.1 - mean(v)).powi(2)).sum::<f64>();
    let chi2 = scatter(&phi) + scatter(&c);
    out.push(Check::cannot(
        "sites.no_difference",
        "\"no difference in three locations\" (friction angle and cohesion)",
        None,
        &format!(
            "no uncertainty or replicate count is printed for the shear tests, so the claim cannot be tested; the \
             friction angles span {:.2}° and the cohesions {:.2} N ({:.0} % of their mean): at the ±1° and ±1 N that \
             data/measurements/paper.json assumes, one soil fits the six values at χ² = {:.1} on 4 degrees of \
             freedom at best (its mean at each; p = {:.1e}), so the measurement set's three sites cannot be one \
             soil unless their uncertainties are {:.1} times that",
            span(&phi),
            span(&c),
            100.0 * span(&c) / mean(&c),
            chi2,
            // P(χ²₄ ≥ x) = e^(−x/2)(1 + x/2).
            (-0.5 * chi2).exp() * (1.0 + 0.5 * chi2),
            (chi2 / 4.0).sqrt(),
        ),
    ));
}
