//! Infinite plane walls.

use dem_contact::Vec3;
use serde::{Deserialize, Serialize};

/// An infinite plane through `point` with unit `normal` pointing to the side
/// where particles live. A particle on the other side is not pushed back.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Plane {
    /// A point on the plane (m).
    pub point: Vec3,
    /// Unit normal towards the particles.
    pub normal: Vec3,
}

impl Plane {
    /// A plane; `normal` is normalised.
    pub fn new(point: Vec3, normal: Vec3) -> Self {
        Self { point, normal: normal.normalize() }
    }

    /// Signed distance of `x` from the plane, positive on the particle side.
    #[inline]
    pub fn distance(&self, x: &Vec3, offset: &Vec3) -> f64 {
        (x - self.point - offset).dot(&self.normal)
    }
}
