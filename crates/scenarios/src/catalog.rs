//! The scenarios as data: [`ScenarioKind`] names each one, and each
//! scenario's file declares the observables its run gives
//! ([`ObservableInfo`]: name, unit, scalar or profile), beside the code
//! that computes them. Measurement files, `synth` and the comparison read
//! this catalogue; a test runs every scenario and checks that it gives
//! exactly what it declares. Adding a scenario: its file (config, run,
//! `OBSERVABLES`), a variant here and its two lines in the matches below.

use serde::{Deserialize, Serialize};

use crate::observables::ObservableInfo;

/// The virtual test an experiment corresponds to.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum ScenarioKind {
    /// Lateral-wall collapse (angle of repose).
    Collapse,
    /// Direct shear test.
    Shear,
    /// Soil-bin furrow.
    Furrow,
    /// Confined (oedometer) compression, loading and unloading.
    Compression,
    /// Wall friction test: the soil sliding on a plate of the wall material.
    WallFriction,
}

impl ScenarioKind {
    /// Every scenario, in the order of the docs.
    pub const ALL: [ScenarioKind; 5] = [
        ScenarioKind::Collapse,
        ScenarioKind::Shear,
        ScenarioKind::Furrow,
        ScenarioKind::Compression,
        ScenarioKind::WallFriction,
    ];

    /// The observables its run gives.
    pub fn observables(self) -> &'static [ObservableInfo] {
        match self {
            ScenarioKind::Collapse => crate::collapse::OBSERVABLES,
            ScenarioKind::Shear => crate::shear::OBSERVABLES,
            ScenarioKind::Furrow => crate::furrow::OBSERVABLES,
            ScenarioKind::Compression => crate::compression::OBSERVABLES,
            ScenarioKind::WallFriction => crate::wall_friction::OBSERVABLES,
        }
    }

    /// Its observable of this name.
    pub fn find(self, name: &str) -> Option<&'static ObservableInfo> {
        self.observables().iter().find(|o| o.name == name)
    }

    /// The name used in files.
    pub fn name(self) -> &'static str {
        match self {
            ScenarioKind::Collapse => "collapse",
            ScenarioKind::Shear => "shear",
            ScenarioKind::Furrow => "furrow",
            ScenarioKind::Compression => "compression",
            ScenarioKind::WallFriction => "wall_friction",
        }
    }
}
