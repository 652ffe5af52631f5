//! What a scenario measures: named scalars and profiles, each with a unit,
//! plus the provenance of the run, so that a measurement file and a
//! simulation result can be compared field by field.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// A scalar observable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scalar {
    /// Value, in `unit`.
    pub value: f64,
    /// Unit ("deg", "m", "s", "N").
    pub unit: String,
}

/// A profile y(x).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Profile {
    /// Stations.
    pub x: Vec<f64>,
    /// Values at the stations (NaN where nothing was found).
    pub y: Vec<f64>,
    /// Unit of x.
    pub x_unit: String,
    /// Unit of y.
    pub y_unit: String,
}

/// Where a result comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
