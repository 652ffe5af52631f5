//! The findings of `paper-check` on the real data, against numbers computed
//! independently (numpy/statsmodels in `crates/rsm/tests/fixtures/`).

use paper_check::*;

fn checks() -> Vec<Check> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/paper");
    run_checks(&load(std::path::Path::new(dir)).unwrap())
}

fn get<'a>(c: &'a [Check], id: &str) -> &'a Check {
    c.iter().find(|c| c.id == id).unwrap_or_else(|| panic!("no check {id}"))
}

#[test]
fn table3_sign_error_is_found_and_corrected() {
    let c = checks();
    let d = get(&c, "table3.design");
    assert_eq!(d.verdict, Verdict::NotReproduced);
    assert!(d.reason.contains("run 12 of C"), "{}", d.reason);
    // numpy: C effect −48.029 as printed, −28.867 corrected; paper −28.93.
    let e = get(&c, "table4.C.effect");
    assert!((e.ours.unwrap() + 48.0291).abs() < 1e-3);
    assert!((e.ours_corrected.unwrap() + 28.8667).abs() < 1e-3);
}

#[test]
fn table7_does_not_follow_from_table6() {
    let c = checks();
    // statsmodels on Table 6: model SS 36371.35, pure error 9.4654.
    assert!((get(&c, "table7.Model.ss").ours.unwrap() - 36371.3531).abs() < 1e-3);
    let pe = get(&c, "table7.pure_error.from_centre_points");
    assert!((pe.ours.unwrap() - 9.4654).abs() < 1e-3);
    assert_eq!(pe.verdict, Verdict::NotReproduced);
    // But Table 7 adds up with itself.
    assert_eq!(get(&c, "table7.internal.total").verdict, Verdict::Reproduced);
    assert_eq!(get(&c, "table7.internal.residual").verdict, Verdict::Reproduced);
    assert_eq!(get(&c, "table7.internal.lack_of_fit_f").verdict, Verdict::Reproduced);
}

#[test]
fn optimum_is_the_design_centre_whose_runs_average_27_86() {
    let c = checks();
    let t = get(&c, "table6.at_optimum");
    assert!((t.ours.unwrap() - 27.86).abs() < 1e-9);
    assert_eq!(t.verdict, Verdict::NotReproduced);
    assert_eq!(get(&c, "deviation").verdict, Verdict::Reproduced);
    assert_eq!(get(&c, "eq8.comprehensive_error").verdict, Verdict::Reproduced);
    assert_eq!(get(&c, "furrow.relative_errors").verdict, Verdict::CannotCheck);
}

#[test]
fn sign_fix_finder_is_silent_on_a_clean_design() {
    let d = doe::plackett_burman(12, 11).unwrap();
    assert_eq!(find_sign_fix(&d.runs), None);
    let mut bad = d.runs.clone();
    bad[4][7] = -bad[4][7];
    assert_eq!(find_sign_fix(&bad), Some((4, 7)));
}

#[test]
fn bad_data_files_name_file_and_field() {
    let dir = std::env::temp_dir().join(format!("paper-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let src = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/paper");
    let text = std::fs::read_to_string(format!("{src}/paper.json")).unwrap();
    std::fs::copy(format!("{src}/table6_box_behnken.csv"), dir.join("table6_box_behnken.csv")).unwrap();
    std::fs::write(dir.join("paper.json"), text.replacen("\"r1_deg\": [17.49, ", "\"r1_deg\": [", 1))
        .unwrap();
    let e = load(&dir).unwrap_err().to_string();
    assert!(e.contains("paper.json") && e.contains("table3_plackett_burman_runs.r1_deg"), "{e}");
    std::fs::write(dir.join("paper.json"), &text).unwrap();
    std::fs::write(dir.join("table6_box_behnken.csv"), "run,A,B,C,D,R1\n1,1.2,0.3,x,1.5,26.55\n").unwrap();
    let e = load(&dir).unwrap_err().to_string();
    assert!(e.contains("table6_box_behnken.csv") && e.contains("line 2 column 4"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_furrow_bin_cannot_be_filled_by_the_stated_particles() {
    let c = checks();
    let f = get(&c, "furrow.soil_depth");
    // By hand: 4.5e5 × 4/3 π 2.5³ mm³ = 2.945e7 mm³; / (0.6 × 2000 × 600 mm²)
    // = 40.9 mm, against a 90 mm furrow.
    assert!((f.ours.unwrap() - 40.906).abs() < 0.01, "{:?}", f.ours);
    assert_eq!(f.paper, Some(90.0));
    assert_eq!(f.verdict, Verdict::NotReproduced);
}

#[test]
fn no_simulation_of_the_paper_comes_near_its_measured_angle() {
    let c = checks();
    let g = get(&c, "simulations.near_target");
    // Table 3's largest heap is 19.79°, Table 5's 24.1°, Table 6's 30.16°;
    // above 53° the first is Table 6's 87.09° (run 2).
    assert_eq!(g.ours, Some(30.16));
    assert_eq!(g.verdict, Verdict::NotReproduced);
    assert!(g.reason.contains("47 simulated angles") && g.reason.contains("87.09"), "{}", g.reason);
    assert!(g.reason.contains("18 are 90°"), "{}", g.reason);
}

/// The text names Duchang as the soil of great friction and less cohesion;
/// the printed numbers give both to Poyang.
#[test]
fn the_text_names_the_wrong_site_for_great_friction() {
    let c = checks();
    let s = get(&c, "sites.greatest_friction");
    assert_eq!(s.paper, Some(33.22));
    assert_eq!(s.ours, Some(38.61));
    assert_eq!(s.verdict, Verdict::NotReproduced);
    assert!(s.reason.contains("poyang"), "{}", s.reason);
    let n = get(&c, "sites.no_difference");
    assert_eq!(n.verdict, Verdict::CannotCheck);
    assert!(n.reason.contains("5.39°") && n.reason.contains("5.13 N"), "{}", n.reason);
    // 19.33 from the friction angles, 13.42 from the cohesions.
    assert!(n.reason.contains("χ² = 32.8"), "{}", n.reason);
}
