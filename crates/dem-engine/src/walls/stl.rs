//! STL import, ASCII and binary.

use std::path::Path;

use dem_contact::Vec3;

use super::mesh::TriMesh;
use crate::error::EngineError;

/// Reads an STL file (ASCII or binary) into a mesh, scaling coordinates by
/// `scale` (use 1e-3 for a file in millimetres).
pub fn read_stl(path: &Path, scale: f64) -> Result<TriMesh, EngineError> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| EngineError::Io { path: name.clone(), source })?;
    let tris = parse_stl(&name, &bytes)?;
    let scaled: Vec<[Vec3; 3]> = tris.iter().map(|t| [t[0] * scale, t[1] * scale, t[2] * scale]).collect();
    TriMesh::from_triangles(&name, &scaled)
}

/// Parses STL bytes; `name` is used in errors.
pub fn parse_stl(name: &str, bytes: &[u8]) -> Result<Vec<[Vec3; 3]>, EngineError> {
    let err = |reason: String| EngineError::Stl { path: name.into(), reason };
    if bytes.is_empty() {
        return Err(err("the file is empty".into()));
    }
    // Binary if the size matches the triangle count; ASCII files start with
    // "solid" but so do some binary ones, hence the size test first.
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if bytes.len() == 84 + 50 * n {
            let mut out = Vec::with_capacity(n);
            for t in 0..n {
                let base = 84 + 50 * t + 12;
                let f = |k: usize| {
                    let o = base + 4 * k;
                    f32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]) as f64
                };
                out.push([
                    Vec3::new(f(0), f(1), f(2)),
                    Vec3::new(f(3), f(4), f(5)),
                    Vec3::new(f(6), f(7), f(8)),
                ]);
            }
            return Ok(out);
        }
    }
    let text = std::str::from_utf8(bytes)
        .map_err(|_| err("neither a binary STL (size does not match its triangle count) nor ASCII".into()))?;
    if !text.trim_start().starts_with("solid") {
        return Err(err("an ASCII STL must start with 'solid'".into()));
    }
    let mut out = Vec::new();
    let mut current: Vec<Vec3> = Vec::new();
    for (lineno, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("vertex") => {
                let nums: Result<Vec<f64>, _> = words.map(str::parse::<f64>).collect();
                match nums {
                    Ok(v) if v.len() == 3 => current.push(Vec3::new(v[0], v[1], v[2])),
                    _ => return Err(err(format!("line {}: a vertex needs three numbers", lineno + 1))),
                }
            }
            Some("endloop") => {
                if current.len() != 3 {
                    return Err(err(format!(
                        "line {}: a facet needs 3 vertices, found {}",
                        lineno + 1,
                        current.len()
                    )));
                }
                out.push([current[0], current[1], current[2]]);
                current.clear();
            }
            _ => {}
        }
    }
    if !current.is_empty() {
        return Err(err("truncated: the last facet is incomplete".into()));
    }
    if !text.contains("endsolid") {
        return Err(err("truncated: no 'endsolid'".into()));
    }
    Ok(out)
}
