//! The calibration config: the shipped file is the paper's default, and bad
//! input names the file and the field.

use calibration::{CalibError, CalibrationConfig};

fn data(path: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(path)
}

#[test]
fn shipped_config_is_the_papers_default() {
    let cfg = CalibrationConfig::load(&data("data/calibration/paper.json")).unwrap();
    assert_eq!(cfg, CalibrationConfig::default());
    assert_eq!(cfg.target_angle_deg, 53.0);
    assert_eq!(cfg.factors.len(), 11);
    assert_eq!(cfg.factors.iter().filter(|f| f.is_dummy()).count(), 5);
    assert_eq!(cfg.screening.runs + cfg.screening.center_points, 13);
}

fn error_of(edit: impl Fn(&mut serde_json::Value)) -> String {
    let mut v = serde_json::to_value(CalibrationConfig::default()).unwrap();
    edit(&mut v);
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("my-config.json");
    std::fs::write(&p, v.to_string()).unwrap();
    match CalibrationConfig::load(&p) {
        Err(e @ CalibError::Config { .. }) => e.to_string(),
        other => panic!("expected a config error, got {other:?}"),
    }
}

#[test]
fn bad_configs_name_the_file_and_the_field() {
    let e = error_of(|v| v["factors"][3]["low"] = 5.0.into());
    assert!(
        e.contains("my-config.json") && e.contains("factors[3] (D surface energy)") && e.contains("inverted"),
        "{e}"
    );
    let e = error_of(|v| v["target_angle_deg"] = 95.0.into());
    assert!(e.contains("target_angle_deg") && e.contains("(0, 90)"), "{e}");
    let e = error_of(|v| v["target_angle_deg"] = 0.0.into());
    assert!(e.contains("target_angle_deg"), "{e}");
    let e = error_of(|v| v["factors"][1]["low"] = (-0.5).into());
    assert!(e.contains("factors[1]") && e.contains("physical domain"), "{e}");
    let e = error_of(|v| v["screening"]["runs"] = 8.into());
    assert!(e.contains("screening.runs"), "{e}");
    let e = error_of(|v| v["surprise"] = 1.into());
    assert!(e.contains("surprise"), "{e}");
    let e = error_of(|v| v["factors"][0]["parameter"] = "elasticity".into());
    assert!(e.contains("elasticity"), "{e}");
}

#[test]
fn an_unknown_angle_definition_names_the_file_and_the_choices() {
    let e = error_of(|v| v["angle_definition"] = "protractor".into());
    assert!(
        e.contains("my-config.json")
            && e.contains("\"protractor\" is not an angle definition")
            && e.contains("face"),
        "{e}"
    );
}

#[test]
fn the_angle_definition_is_read_by_name() {
    let mut v = serde_json::to_value(CalibrationConfig::default()).unwrap();
    assert_eq!(v["angle_definition"], "face", "the paper's default (docs/reference/scenarios/collapse.md)");
    v["angle_definition"] = "top_to_toe".into();
    let cfg: CalibrationConfig = serde_json::from_value(v).unwrap();
    assert_eq!(cfg.angle_definition, scenarios::AngleDefinition::TopToToe);
}
