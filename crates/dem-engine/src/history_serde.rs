//! Serde for [`ContactHistory`], which lives in `dem-contact` without serde
//! derives on purpose (it is an in-memory hot-loop type).

use dem_contact::{ContactHistory, Vec3};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

#[derive(Serialize, Deserialize)]
struct H(Vec3, Vec3, f64, u32, f64);

fn to(h: &ContactHistory) -> H {
    H(h.tangential, h.rolling, h.contact_radius, h.flags, h.max_overlap)
}

fn from(h: H) -> ContactHistory {
    ContactHistory { tangential: h.0, rolling: h.1, contact_radius: h.2, flags: h.3, max_overlap: h.4 }
}

/// Serialises one history.
pub fn serialize<S: Serializer>(h: &ContactHistory, s: S) -> Result<S::Ok, S::Error> {
    to(h).serialize(s)
}

/// Deserialises one history.
pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<ContactHistory, D::Error> {
    H::deserialize(d).map(from)
}
