//! The README's closed-form demo, run as a new user would: the commands
//! are read from the README itself (every `cargo xtask ... --simulator
//! closed-form` line of its shell blocks), run with this package's binary
//! from a fresh directory that holds only the repository's `data/`, and
//! what the README says they print and write is checked.

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

#[test]
fn the_readme_demo_prints_and_writes_what_the_readme_says() {
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    let commands: Vec<Vec<String>> = readme
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with("cargo xtask ") && l.contains("--simulator closed-form"))
        .map(|l| l.split_whitespace().skip(2).map(String::from).collect())
        .collect();
    assert!(commands.len() >= 2, "the README's demo commands: {commands:?}");
    assert_eq!(commands[0][0], "synth", "{commands:?}");
    assert_eq!(commands[1][0], "discover", "{commands:?}");
    let dir = tempfile_dir();
    std::os::unix::fs::symlink(repo().join("data").canonicalize().unwrap(), dir.join("data")).unwrap();
    let mut printed = String::new();
    for args in &commands {
        let out = Command::new(env!("CARGO_BIN_EXE_xtask")).args(args).current_dir(&dir).output().unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout).to_string();
        assert!(out.status.success(), "{args:?}: {}\n{stdout}", String::from_utf8_lossy(&out.stderr));
        printed += &stdout;
    }
    // "`synth` writes a measurement set with a hidden liquid bridge;
    // `discover` fits the base model to it, finds the bridge, adds it,
    // watches the misfit fall to the noise, checks no other form explains
    // the data as well, and writes `target/demo/discover.md` with the
    // plots."
    assert!(dir.join("target/demo/data.json").is_file());
    for f in ["discover.md", "discover.json", "misfit.svg", "final_model.json", "residuals_final.svg"] {
        assert!(dir.join("target/demo").join(f).is_file(), "{f} written");
    }
    assert!(printed.contains("→ add capillary_bridge"), "{printed}");
    assert!(printed.contains("is consistent with the uncertainties"), "{printed}");
    assert!(printed.contains("No other form comes within"), "{printed}");
    // Its plots read at a glance: a title, both axes named with units.
    let misfit = std::fs::read_to_string(dir.join("target/demo/misfit.svg")).unwrap();
    for t in ["Misfit over discover", "round (the model", "χ²/dof (dimensionless)"] {
        assert!(misfit.contains(t), "misfit.svg: {t}");
    }
    let resid = std::fs::read_to_string(dir.join("target/demo/residuals_final.svg")).unwrap();
    for t in ["(standard deviations)", "observation"] {
        assert!(resid.contains(t), "residuals_final.svg: {t}");
    }
    let md = std::fs::read_to_string(dir.join("target/demo/discover.md")).unwrap();
    assert!(md.contains("Final model: capillary_bridge."), "{md}");
    std::fs::remove_dir_all(&dir).ok();
}

/// A fresh directory under the system's temporary directory.
fn tempfile_dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("readme-demo-{}", std::process::id()));
    if d.exists() {
        std::fs::remove_dir_all(&d).unwrap();
    }
    std::fs::create_dir_all(&d).unwrap();
    d
}
