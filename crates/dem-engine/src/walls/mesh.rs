//! Triangle meshes: topology (shared vertices and edges), closest points,
//! and the feature rule that prevents double counting.
//!
//! A sphere near a mesh may be within reach of several triangles. The
//! closest point on each is on its face, one of its edges or one of its
//! vertices. Counting each triangle's closest point would count a contact
//! on a shared edge twice and make the force jump when a sphere slides from
//! one triangle to its neighbour. The rule (after Hu et al. 2013, and as
//! LIGGGHTS does): accept every face contact; accept an edge contact only if
//! the edge is not already accepted and belongs to no triangle in face
//! contact; accept a vertex contact only if the vertex belongs to no
//! accepted face or edge. Coplanar faces touched at the same point (a
//! sphere exactly above a shared edge) count once.

use std::collections::HashMap;

use dem_contact::Vec3;
use serde::{Deserialize, Serialize};

use crate::error::EngineError;

/// A triangle mesh with shared vertices and numbered edges.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TriMesh {
    /// Vertex positions (m), each stored once.
    pub vertices: Vec<Vec3>,
    /// Vertex indices of each triangle.
    pub triangles: Vec<[u32; 3]>,
    /// Edge ids of each triangle: edge k joins vertex k and k+1.
    pub edges: Vec<[u32; 3]>,
    /// Number of distinct edges.
    pub edge_count: u32,
}

/// Where on a triangle the closest point lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Feature {
    /// Inside the face.
    Face,
    /// On edge k (from vertex k to vertex k+1).
    Edge(u8),
    /// At vertex k.
    Vertex(u8),
}

/// Closest point to `p` on triangle (a, b, c) and the feature it lies on
/// (Ericson, Real-Time Collision Detection, §5.1.5, by Voronoi regions).
pub fn closest_point_on_triangle(p: &Vec3, a: &Vec3, b: &Vec3, c: &Vec3) -> (Vec3, Feature) {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(&ap);
    let d2 = ac.dot(&ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (*a, Feature::Vertex(0));
    }
    let bp = p - b;
    let d3 = ab.dot(&bp);
    let d4 = ac.dot(&bp);
    if d3 >= 0.0 && d4 <= d3 {
        return (*b, Feature::Vertex(1));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (a + ab * v, Feature::Edge(0));
    }
    let cp = p - c;
    let d5 = ab.dot(&cp);
    let d6 = ac.dot(&cp);
    if d6 >= 0.0 && d5 <= d6 {
        return (*c, Feature::Vertex(2));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (a + ac * w, Feature::Edge(2));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (b + (c - b) * w, Feature::Edge(1));
    }
    let denom = 1.0 / (va + vb + vc);
    let v = vb * denom;
    let w = vc * denom;
    (a + ab * v + ac * w, Feature::Face)
}

impl TriMesh {
    /// Builds a mesh from a triangle soup: merges identical vertices,
    /// numbers edges, and rejects degenerate triangles.
    pub fn from_triangles(name: &str, tris: &[[Vec3; 3]]) -> Result<Self, EngineError> {
        if tris.is_empty() {
            return Err(EngineError::Stl { path: name.into(), reason: "the mesh has no triangles".into() });
        }
        let mut index: HashMap<[u64; 3], u32> = HashMap::new();
        let mut vertices = Vec::new();
        let mut triangles = Vec::with_capacity(tris.len());
        for (t, tri) in tris.iter().enumerate() {
            let mut ids = [0u32; 3];
            for (k, v) in tri.iter().enumerate() {
                if !(v.x.is_finite() && v.y.is_finite() && v.z.is_finite()) {
                    return Err(EngineError::Stl {
                        path: name.into(),
                        reason: format!("triangle {t}: vertex {k} is not finite"),
                    });
                }
                let key = [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
                ids[k] = *index.entry(key).or_insert_with(|| {
                    vertices.push(*v);
                    (vertices.len() - 1) as u32
                });
            }
            let area2 = (tri[1] - tri[0]).cross(&(tri[2] - tri[0])).norm();
            let scale = (tri[1] - tri[0]).norm().max((tri[2] - tri[0]).norm()).max((tri[2] - tri[1]).norm());
            if ids[0] == ids[1] || ids[1] == ids[2] || ids[0] == ids[2] || area2 <= 1e-12 * scale * scale {
                return Err(EngineError::Stl {
                    path: name.into(),
                    reason: format!("triangle {t} is degenerate (zero area)"),
                });
            }
            triangles.push(ids);
        }
        let mut edge_id: HashMap<(u32, u32), u32> = HashMap::new();
        let mut edges = Vec::with_capacity(triangles.len());
        for t in &triangles {
            let mut e = [0u32; 3];
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                let key = (a.min(b), a.max(b));
                let n = edge_id.len() as u32;
                e[k] = *edge_id.entry(key).or_insert(n);
            }
            edges.push(e);
        }
        let edge_count = edge_id.len() as u32;
        Ok(Self { vertices, triangles, edges, edge_count })
    }

    /// An axis-aligned rectangle in the plane `axis = value`, spanning
    /// `lo..hi` in the other two axes (two triangles).
    pub fn rectangle(axis: usize, value: f64, lo: [f64; 2], hi: [f64; 2]) -> Self {
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        let corner = |a: f64, b: f64| {
            let mut p = Vec3::zeros();
            p[axis] = value;
            p[u] = a;
            p[v] = b;
            p
        };
        let p00 = corner(lo[0], lo[1]);
        let p10 = corner(hi[0], lo[1]);
        let p11 = corner(hi[0], hi[1]);
        let p01 = corner(lo[0], hi[1]);
        Self::from_triangles("rectangle", &[[p00, p10, p11], [p00, p11, p01]]).expect("a rectangle is valid")
    }

    /// Mean of the vertices (m).
    pub fn centroid(&self) -> Vec3 {
        self.vertices.iter().sum::<Vec3>() / self.vertices.len() as f64
    }

    /// Vertices of triangle t.
    #[inline]
    pub fn corners(&self, t: usize) -> [Vec3; 3] {
        let [a, b, c] = self.triangles[t];
        [self.vertices[a as usize], self.vertices[b as usize], self.vertices[c as usize]]
    }

    /// Axis-aligned bounds of triangle t.
    pub fn triangle_bounds(&self, t: usize) -> (Vec3, Vec3) {
        let [a, b, c] = self.corners(t);
        (a.inf(&b).inf(&c), a.sup(&b).sup(&c))
    }

    /// A stable key for the feature `f` of triangle `t`, unique over the
    /// mesh (shared edges and vertices get one key).
    #[inline]
    pub fn feature_key(&self, t: usize, f: Feature) -> u32 {
        let nt = self.triangles.len() as u32;
        match f {
            Feature::Face => t as u32,
            Feature::Edge(k) => nt + self.edges[t][k as usize],
            Feature::Vertex(k) => nt + self.edge_count + self.triangles[t][k as usize],
        }
    }

    /// Whether the feature key `key` (an edge or vertex) is part of triangle `t`.
    pub fn feature_in_triangle(&self, key: u32, t: usize) -> bool {
        let nt = self.triangles.len() as u32;
        if key < nt {
            key == t as u32
        } else if key < nt + self.edge_count {
            self.edges[t].contains(&(key - nt))
        } else {
            self.triangles[t].contains(&(key - nt - self.edge_count))
        }
    }

    /// Whether vertex key `v` lies on edge key `e`.
    pub fn vertex_on_edge(&self, v: u32, e: u32, t_of_edge: usize) -> bool {
        let nt = self.triangles.len() as u32;
        let vid = v - nt - self.edge_count;
        let eid = e - nt;
        let t = self.triangles[t_of_edge];
        (0..3).any(|k| self.edges[t_of_edge][k] == eid && (t[k] == vid || t[(k + 1) % 3] == vid))
    }
}

/// One candidate contact of a sphere with a mesh.
#[derive(Debug, Clone, Copy)]
pub(crate) struct MeshHit {
    pub tri: u32,
    pub key: u32,
    pub kind: u8, // 0 face, 1 edge, 2 vertex
    pub point: Vec3,
    pub dist: f64,
}

/// Applies the feature rule to the hits of one sphere on one mesh, keeping
/// the accepted ones in `hits` (order: faces, edges, vertices, each in
/// candidate order).
pub(crate) fn select_features(mesh: &TriMesh, hits: &mut Vec<MeshHit>, radius: f64) {
    if hits.len() <= 1 {
        return;
    }
    hits.sort_by_key(|h| h.kind);
    let mut accepted: Vec<MeshHit> = Vec::with_capacity(hits.len());
    for h in hits.iter() {
        let keep = match h.kind {
            0 => !accepted.iter().any(|a| (a.point - h.point).norm() <= 1e-9 * radius),
            1 => !accepted
                .iter()
                .any(|a| a.key == h.key || (a.kind == 0 && mesh.feature_in_triangle(h.key, a.tri as usize))),
            _ => !accepted.iter().any(|a| {
                a.key == h.key
                    || (a.kind == 0 && mesh.feature_in_triangle(h.key, a.tri as usize))
                    || (a.kind == 1 && mesh.vertex_on_edge(h.key, a.key, a.tri as usize))
            }),
        };
        if keep {
            accepted.push(*h);
        }
    }
    *hits = accepted;
}
