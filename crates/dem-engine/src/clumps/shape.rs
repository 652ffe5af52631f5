//! A clump's shape (overlapping spheres) and its mass properties.
//!
//! A clump is one rigid grain made of spheres that overlap, the EDEM and
//! LIGGGHTS `multisphere` convention for non-spherical particles. Its mass,
//! centre of mass and inertia tensor are those of the *union* of its
//! spheres (overlaps counted once), found by midpoint quadrature on a grid
//! over the bounding box ([`MassProperties::RESOLUTION`] cells along the
//! longest side); a single sphere is exact. The body frame is the principal
//! frame: origin at the centre of mass, axes the inertia tensor's
//! eigenvectors (right-handed).

use dem_contact::Vec3;
use nalgebra::{Matrix3, SymmetricEigen};
use serde::{Deserialize, Serialize};

use crate::error::EngineError;

/// One sphere of a clump, in the shape's own frame (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClumpSphere {
    /// Centre (m).
    pub centre: Vec3,
    /// Radius (m).
    pub radius: f64,
}

/// The spheres of one clump. They must overlap into one connected grain.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClumpShape {
    /// The spheres (at least one).
    pub spheres: Vec<ClumpSphere>,
}

/// Mass properties of a clump of unit density (multiply mass and moments
/// by the density).
#[derive(Debug, Clone, PartialEq)]
pub struct MassProperties {
    /// Volume of the union of the spheres (m³).
    pub volume: f64,
    /// Centre of mass in the shape's frame (m).
    pub centre: Vec3,
    /// Principal moments of inertia per unit density (m⁵), ascending.
    pub moments: Vec3,
    /// Principal axes (columns) in the shape's frame, right-handed.
    pub axes: Matrix3<f64>,
    /// Each sphere's centre in the body frame (principal axes, origin at
    /// the centre of mass) (m).
    pub offsets: Vec<Vec3>,
}

impl ClumpShape {
    /// A clump of two equal spheres of radius `radius` whose centres lie
    /// `distance` apart on the x axis (they overlap when `distance` is
    /// below twice the radius).
    pub fn dimer(radius: f64, distance: f64) -> Self {
        let h = 0.5 * distance;
        Self {
            spheres: vec![
                ClumpSphere { centre: Vec3::new(-h, 0.0, 0.0), radius },
                ClumpSphere { centre: Vec3::new(h, 0.0, 0.0), radius },
            ],
        }
    }

    /// Checks the spheres: finite centres, radii > 0, and one connected
    /// grain (every sphere reaches every other through overlaps). Errors
    /// name `field` and the sphere.
    pub fn validate(&self, field: &str) -> Result<(), EngineError> {
        if self.spheres.is_empty() {
            return Err(EngineError::config(format!("{field}.spheres"), "a clump needs at least one sphere"));
        }
        for (k, s) in self.spheres.iter().enumerate() {
            if !(s.radius.is_finite() && s.radius > 0.0) {
                return Err(EngineError::config(format!("{field}.spheres[{k}].radius"), "must be > 0"));
            }
            if !s.centre.iter().all(|c| c.is_finite()) {
                return Err(EngineError::config(format!("{field}.spheres[{k}].centre"), "must be finite"));
            }
        }
        // Connected through overlaps: a flood from sphere 0.
        let n = self.spheres.len();
        let mut reached = vec![false; n];
        reached[0] = true;
        let mut stack = vec![0];
        while let Some(a) = stack.pop() {
            for b in 0..n {
                let (sa, sb) = (&self.spheres[a], &self.spheres[b]);
                if !reached[b] && (sa.centre - sb.centre).norm() < sa.radius + sb.radius {
                    reached[b] = true;
                    stack.push(b);
                }
            }
        }
        if let Some(k) = reached.iter().position(|r| !r) {
            return Err(EngineError::config(
                format!("{field}.spheres[{k}]"),
                "does not overlap the rest of the clump: a clump is one rigid grain, its spheres must overlap",
            ));
        }
        Ok(())
    }

    /// Largest distance from the centre of mass to a sphere's surface (m):
    /// the radius of the sphere that holds the clump in any orientation.
    pub fn bounding_radius(&self, props: &MassProperties) -> f64 {
        self.spheres.iter().zip(&props.offsets).map(|(s, o)| o.norm() + s.radius).fold(0.0, f64::max)
    }

    /// Mass properties at unit density (validates first).
    pub fn mass_properties(&self, field: &str) -> Result<MassProperties, EngineError> {
        self.validate(field)?;
        let (volume, centre, tensor) = if let [s] = self.spheres[..] {
            let v = 4.0 / 3.0 * std::f64::consts::PI * s.radius.powi(3);
            (v, s.centre, Matrix3::identity() * (0.4 * v * s.radius * s.radius))
        } else {
            self.quadrature()
        };
        // Eigenvalues ascending, eigenvectors as columns, right-handed.
        let eig = SymmetricEigen::new(tensor);
        let mut order = [0usize, 1, 2];
        order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
        let moments =
            Vec3::new(eig.eigenvalues[order[0]], eig.eigenvalues[order[1]], eig.eigenvalues[order[2]]);
        let mut axes = Matrix3::from_columns(&[
            eig.eigenvectors.column(order[0]).into_owned(),
            eig.eigenvectors.column(order[1]).into_owned(),
            eig.eigenvectors.column(order[2]).into_owned(),
        ]);
        if axes.determinant() < 0.0 {
            axes.set_column(2, &(-axes.column(2)));
        }
        let offsets = self.spheres.iter().map(|s| axes.transpose() * (s.centre - centre)).collect();
        Ok(MassProperties { volume, centre, moments, axes, offsets })
    }

    /// Volume, centre and inertia tensor (about the centre, unit density)
    /// of the union by midpoint quadrature on a grid over the bounding box.
    fn quadrature(&self) -> (f64, Vec3, Matrix3<f64>) {
        let mut lo = Vec3::repeat(f64::INFINITY);
        let mut hi = Vec3::repeat(f64::NEG_INFINITY);
        for s in &self.spheres {
            lo = lo.inf(&(s.centre - Vec3::repeat(s.radius)));
            hi = hi.sup(&(s.centre + Vec3::repeat(s.radius)));
        }
        let extent = hi - lo;
        let h = extent.max() / MassProperties::RESOLUTION as f64;
        let cells = extent.map(|e| ((e / h).ceil() as usize).max(1));
        let step = Vec3::new(extent.x / cells.x as f64, extent.y / cells.y as f64, extent.z / cells.z as f64);
        let dv = step.x * step.y * step.z;
        // Raw moments about the box's corner, then shifted to the centre.
        let (mut m0, mut m1, mut m2) = (0.0, Vec3::zeros(), Matrix3::zeros());
        for a in 0..cells.x {
            for b in 0..cells.y {
                for c in 0..cells.z {
                    let x = lo
                        + Vec3::new(
                            (a as f64 + 0.5) * step.x,
                            (b as f64 + 0.5) * step.y,
                            (c as f64 + 0.5) * step.z,
                        );
                    if self.spheres.iter().any(|s| (x - s.centre).norm_squared() < s.radius * s.radius) {
                        let d = x - lo;
                        m0 += dv;
                        m1 += d * dv;
                        m2 += d * d.transpose() * dv;
                    }
                }
            }
        }
        let com = m1 / m0;
        // Second moment about the centre, then I = tr(S)·1 − S.
        let s = m2 / m0 - com * com.transpose();
        let s = s * m0;
        let tensor = Matrix3::identity() * s.trace() - s;
        (m0, lo + com, tensor)
    }
}

impl MassProperties {
    /// Quadrature cells along the bounding box's longest side.
    pub const RESOLUTION: usize = 160;
}
