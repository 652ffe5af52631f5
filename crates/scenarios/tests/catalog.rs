//! Every scenario gives exactly what the catalogue says it gives
//! ([`scenarios::ScenarioKind::observables`]): each declared observable is
//! in a run's result with the declared unit and shape (a profile with its
//! x unit), and the run gives no scalar or profile of a name the
//! catalogue does not know beyond its own bookkeeping (diagnostics,
//! timings, particle counts), which are listed here by name. One run per
//! scenario at `test` fidelity with the default soil.

use scenarios::*;

/// What a run reports about itself rather than about the soil: not
/// observables a measurement can name.
const BOOKKEEPING: &[&str] = &[
    "wall_clock_seconds",
    "particles",
    "particles_lost",
    "stands",
    "at_rest_after_release",
    "settled_before_release",
    "time_to_rest",
    "angle_history",
    "angle_face_line",
    "angle_line_fit_line",
    "angle_top_to_toe_line",
    "inertial_number",
    "max_mean_overlap_ratio",
    "consolidated_all",
    "mohr_coulomb_r_squared",
    "normal_stress_error",
    "mean_overlap_ratio",
    "at_rest_after",
    "settled_before_opener",
    "coarse_graining",
    "opener_bottom",
    "surface_level",
    "seating_height",
    "plate_stress_ratio",
    "wall_locus_r_squared",
    "plate_normal_stress",
];

/// Per-stage curves, as many as the config has stages (the shear and
/// wall friction tests' shear stress against displacement at each normal
/// stress): for plots, not named by measurement files.
const PER_STAGE: &[&str] = &["shear_curve_", "slide_curve_"];

fn run(kind: ScenarioKind, m: &SoilModel) -> Observables {
    let f = Fidelity::Test;
    match kind {
        ScenarioKind::Collapse => run_collapse(m, &CollapseConfig::preset(f), 1),
        ScenarioKind::Shear => run_shear(m, &ShearConfig::preset(f), 1),
        ScenarioKind::Furrow => run_furrow(m, &FurrowConfig::preset(f), 1),
        ScenarioKind::Compression => run_compression(m, &CompressionConfig::preset(f), 1),
        ScenarioKind::WallFriction => run_wall_friction(m, &WallFrictionConfig::preset(f), 1),
    }
    .unwrap_or_else(|e| panic!("{}: {e}", kind.name()))
}

#[test]
fn every_scenario_gives_what_the_catalogue_declares() {
    let m = SoilModel::default();
    for kind in ScenarioKind::ALL {
        let obs = run(kind, &m);
        for info in kind.observables() {
            match info.shape {
                Shape::Scalar => {
                    let s = obs
                        .scalars
                        .get(info.name)
                        .unwrap_or_else(|| panic!("{}: no scalar \"{}\" in the run", kind.name(), info.name));
                    assert_eq!(s.unit, info.unit, "{}: unit of {}", kind.name(), info.name);
                }
                Shape::Profile(x_unit) => {
                    let p = obs.profiles.get(info.name).unwrap_or_else(|| {
                        panic!("{}: no profile \"{}\" in the run", kind.name(), info.name)
                    });
                    assert_eq!(p.y_unit, info.unit, "{}: unit of {}", kind.name(), info.name);
                    assert_eq!(p.x_unit, x_unit, "{}: x unit of {}", kind.name(), info.name);
                }
            }
        }
        let undeclared: Vec<&String> = obs
            .scalars
            .keys()
            .chain(obs.profiles.keys())
            .filter(|n| {
                kind.find(n).is_none()
                    && !BOOKKEEPING.contains(&n.as_str())
                    && !PER_STAGE.iter().any(|p| n.starts_with(p))
            })
            .collect();
        assert!(
            undeclared.is_empty(),
            "{}: gives {undeclared:?}, which the catalogue does not declare",
            kind.name()
        );
    }
}

#[test]
fn names_are_unique_and_round_trip() {
    for kind in ScenarioKind::ALL {
        let json = serde_json::to_string(&kind).unwrap();
        assert_eq!(json, format!("\"{}\"", kind.name()));
        let names: Vec<&str> = kind.observables().iter().map(|o| o.name).collect();
        let mut sorted = names.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), names.len(), "{}: an observable declared twice", kind.name());
    }
}
