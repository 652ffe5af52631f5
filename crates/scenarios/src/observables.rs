//! What a scenario measures: named scalars and profiles, each with a unit,
//! plus the provenance of the run, so that a measurement file and a
//! simulation result can be compared field by field.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// JSON has no NaN: serde_json writes it as `null`; these read `null` back
/// as NaN, so that an unmeasured value survives a round trip (the run cache
/// depends on it).
mod nan_as_null {
    use serde::{Deserialize, Deserializer};

    pub fn one<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
    }

    pub fn many<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        Ok(Vec::<Option<f64>>::deserialize(d)?.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect())
    }
}

/// A scalar observable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Scalar {
    /// Value, in `unit` (NaN, written `null`, when it could not be measured).
    #[serde(deserialize_with = "nan_as_null::one")]
    pub value: f64,
    /// Unit ("deg", "m", "s", "N").
    pub unit: String,
}

/// A profile y(x).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Profile {
    /// Stations.
    #[serde(deserialize_with = "nan_as_null::many")]
    pub x: Vec<f64>,
    /// Values at the stations (NaN, written `null`, where nothing was found).
    #[serde(deserialize_with = "nan_as_null::many")]
    pub y: Vec<f64>,
    /// Unit of x.
    pub x_unit: String,
    /// Unit of y.
    pub y_unit: String,
}

/// Where a result comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Provenance {
    /// Scenario name.
    pub scenario: String,
    /// Fidelity preset or "custom".
    pub fidelity: String,
    /// Seed.
    pub seed: u64,
    /// Code version (crate version).
    pub code_version: String,
    /// The model and config, for the record.
    pub inputs: serde_json::Value,
}

/// All observables of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Observables {
    /// Scalars by name.
    pub scalars: BTreeMap<String, Scalar>,
    /// Profiles by name.
    pub profiles: BTreeMap<String, Profile>,
    /// Provenance.
    pub provenance: Provenance,
}

impl Observables {
    /// An empty set with its provenance.
    pub fn new(provenance: Provenance) -> Self {
        Self { scalars: BTreeMap::new(), profiles: BTreeMap::new(), provenance }
    }

    /// Adds a scalar.
    pub fn scalar(&mut self, name: &str, value: f64, unit: &str) {
        self.scalars.insert(name.into(), Scalar { value, unit: unit.into() });
    }

    /// The value of a scalar.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.scalars.get(name).map(|s| s.value)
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
    /// Name, as in [`Observables`].
    pub name: &'static str,
    /// Unit of the value (y for a profile).
    pub unit: &'static str,
    /// Scalar or profile.
    pub shape: Shape,
    /// What it is, for people.
    pub about: &'static str,
}

pub(crate) const fn scalar(name: &'static str, unit: &'static str, about: &'static str) -> ObservableInfo {
    ObservableInfo { name, unit, shape: Shape::Scalar, about }
}

pub(crate) const fn profile(
    name: &'static str,
    x: &'static str,
    unit: &'static str,
    about: &'static str,
) -> ObservableInfo {
    ObservableInfo { name, unit, shape: Shape::Profile(x), about }
}
