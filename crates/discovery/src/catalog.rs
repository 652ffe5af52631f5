//! What each scenario measures: the observables a measurement file may name
//! for an experiment, their kind and unit. The names are those of the
//! scenarios' [`scenarios::Observables`], so a measurement and a simulation
//! meet field by field.

use serde::{Deserialize, Serialize};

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

/// Scalar or profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// One value.
    Scalar,
    /// Values at stations x (with the unit of x).
    Profile(&'static str),
}

/// One observable a scenario produces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ObservableInfo {
    /// Name, as in [`scenarios::Observables`].
    pub name: &'static str,
    /// Unit of the value (y for a profile).
    pub unit: &'static str,
    /// Scalar or profile.
    pub shape: Shape,
    /// What it is, for people.
    pub about: &'static str,
}

const fn scalar(name: &'static str, unit: &'static str, about: &'static str) -> ObservableInfo {
    ObservableInfo { name, unit, shape: Shape::Scalar, about }
}

const fn profile(
    name: &'static str,
    x: &'static str,
    unit: &'static str,
    about: &'static str,
) -> ObservableInfo {
    ObservableInfo { name, unit, shape: Shape::Profile(x), about }
}

const COLLAPSE: &[ObservableInfo] = &[
    scalar(
        "angle_of_repose",
        "deg",
        "slope of the heap left by the collapse, read by the experiment's angle_definition",
    ),
    scalar(
        "angle_line_fit",
        "deg",
        "the slope's least-squares line between 20 % and 80 % of the peak height",
    ),
    scalar("angle_face", "deg", "the steepest coherent segment of the surface (the inclined face)"),
    scalar("angle_top_to_toe", "deg", "the line from the crest to the toe"),
    scalar("runout_length", "m", "how far the soil flowed beyond the box"),
    profile("surface", "m", "m", "heap surface height h(x) from the open side's far wall"),
];

const SHEAR: &[ObservableInfo] = &[
    scalar("friction_angle", "deg", "Mohr-Coulomb internal friction angle"),
    scalar("cohesion", "Pa", "Mohr-Coulomb cohesion"),
    scalar("cohesion_force", "N", "cohesion times the box area (the paper reports newtons)"),
    profile("peak_shear_stress", "Pa", "Pa", "peak shear stress versus normal stress"),
];

const FURROW: &[ObservableInfo] = &[
    scalar("furrow_width_mean", "m", "furrow width (paper Fig. 10) averaged over stations"),
    scalar("furrow_depth_mean", "m", "furrow depth (paper Fig. 10) averaged over stations"),
    scalar("draught_force_mean", "N", "steady draught force on the opener"),
    scalar("vertical_force_mean", "N", "steady vertical force on the opener"),
    profile("furrow_width", "m", "m", "furrow width at stations along the bin"),
    profile("furrow_depth", "m", "m", "furrow depth at stations along the bin"),
    profile(
        "section_1",
        "m",
        "m",
        "furrow cross-section: surface height across the bin at the first station",
    ),
    profile("section_2", "m", "m", "furrow cross-section at the second station"),
    profile("section_3", "m", "m", "furrow cross-section at the third station"),
    profile("section_4", "m", "m", "furrow cross-section at the fourth station"),
];

const COMPRESSION: &[ObservableInfo] = &[
    scalar("max_loading_strain", "", "vertical strain at the highest stress, from the seated height"),
    scalar("rebound_strain", "", "strain recovered on unloading to the seating stress"),
    scalar("rebound_ratio", "", "recovered share of the largest compression"),
    profile("loading_strain", "Pa", "", "vertical strain versus the stress of each loading stage"),
];

const WALL_FRICTION: &[ObservableInfo] = &[
    scalar("wall_friction_angle", "deg", "slope of the wall yield locus (soil sliding on the wall material)"),
    scalar("wall_adhesion", "Pa", "intercept of the wall yield locus"),
    profile(
        "wall_shear_stress",
        "Pa",
        "Pa",
        "steady shear stress on the plate versus the normal stress on the lid",
    ),
];

/// The observables of a scenario.
pub fn observables(kind: ScenarioKind) -> &'static [ObservableInfo] {
    match kind {
        ScenarioKind::Collapse => COLLAPSE,
        ScenarioKind::Shear => SHEAR,
        ScenarioKind::Furrow => FURROW,
        ScenarioKind::Compression => COMPRESSION,
        ScenarioKind::WallFriction => WALL_FRICTION,
    }
}

/// Looks an observable up by name.
pub fn find(kind: ScenarioKind, name: &str) -> Option<&'static ObservableInfo> {
    observables(kind).iter().find(|o| o.name == name)
}
