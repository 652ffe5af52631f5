//! Walls: infinite planes and triangle meshes, with prescribed motion and
//! removal, reporting the load particles exert on them.

pub(crate) mod contacts;
pub(crate) mod mesh;
mod motion;
pub(crate) mod pass;
mod plane;
mod stl;

pub use mesh::{closest_point_on_triangle, Feature, TriMesh};
pub use motion::WallMotion;
pub use plane::Plane;
pub use stl::read_stl;

use dem_contact::Vec3;
use serde::{Deserialize, Serialize};

/// The geometry of a wall.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case")]
pub enum WallShape {
    /// An infinite plane; particles live on the side its normal points to.
    Plane(Plane),
    /// A triangle mesh, contacted from either side.
    Mesh(TriMesh),
}

/// A wall: geometry, material, motion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Wall {
    /// A name for reports ("floor", "lateral", "opener").
    pub name: String,
    /// Geometry in its reference position.
    pub shape: WallShape,
    /// Material index in the simulation's table.
    pub material: u16,
    /// Prescribed motion and removal.
    #[serde(default)]
    pub motion: WallMotion,
}

impl Wall {
    /// A plane wall at rest.
    pub fn plane(name: &str, point: Vec3, normal: Vec3, material: u16) -> Self {
        Self {
            name: name.into(),
            shape: WallShape::Plane(Plane::new(point, normal)),
            material,
            motion: WallMotion::default(),
        }
    }

    /// A mesh wall at rest.
    pub fn mesh(name: &str, mesh: TriMesh, material: u16) -> Self {
        Self { name: name.into(), shape: WallShape::Mesh(mesh), material, motion: WallMotion::default() }
    }

    /// Sets the motion.
    pub fn with_motion(mut self, motion: WallMotion) -> Self {
        self.motion = motion;
        self
    }

    /// Reference point for torques, at time `t` (m).
    pub fn reference_point(&self, t: f64) -> Vec3 {
        let base = match &self.shape {
            WallShape::Plane(p) => p.point,
            WallShape::Mesh(m) => m.centroid(),
        };
        base + self.motion.displacement(t)
    }
}

/// Force and torque that the particles exert on a wall.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct WallLoad {
    /// Force (N).
    pub force: Vec3,
    /// Torque about [`Wall::reference_point`] (N·m).
    pub torque: Vec3,
}
