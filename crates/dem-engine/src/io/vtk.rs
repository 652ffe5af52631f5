//! VTK snapshots that ParaView opens: particles and meshes as `.vtu`
//! (ASCII XML, no native library).

use std::fmt::Write as _;
use std::path::Path;

use dem_contact::Vec3;

use crate::error::EngineError;
use crate::particles::Particles;
use crate::walls::TriMesh;

fn write_atomic(path: &Path, text: &str) -> Result<(), EngineError> {
    let io = |source| EngineError::Io { path: path.display().to_string(), source };
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(io)
}

/// The XML prologue of an unstructured grid piece.
fn header(s: &mut String, points: usize, cells: usize) {
    let _ = writeln!(s, r#"<?xml version="1.0"?>"#);
    let _ = writeln!(s, r#"<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">"#);
    let _ = writeln!(s, r#"<UnstructuredGrid><Piece NumberOfPoints="{points}" NumberOfCells="{cells}">"#);
    let _ = writeln!(s, r#"<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">"#);
}

/// Writes particles as VTK vertices with radius, velocity, angular
/// velocity, id and material as point data.
pub fn write_particles(path: &Path, p: &Particles) -> Result<(), EngineError> {
    let n = p.len();
    let mut s = String::new();
    header(&mut s, n, n);
    for x in &p.position {
        let _ = writeln!(s, "{} {} {}", x.x, x.y, x.z);
    }
    let _ = writeln!(s, "</DataArray></Points>");
    let _ = writeln!(s, r#"<PointData Scalars="radius" Vectors="velocity">"#);
    let scalar = |s: &mut String, name: &str, ty: &str, v: &mut dyn Iterator<Item = String>| {
        let _ = writeln!(s, r#"<DataArray type="{ty}" Name="{name}" format="ascii">"#);
        for x in v {
            let _ = writeln!(s, "{x}");
        }
        let _ = writeln!(s, "</DataArray>");
    };
    let vector = |s: &mut String, name: &str, v: &[Vec3]| {
        let _ =
            writeln!(s, r#"<DataArray type="Float64" Name="{name}" NumberOfComponents="3" format="ascii">"#);
        for x in v {
            let _ = writeln!(s, "{} {} {}", x.x, x.y, x.z);
        }
        let _ = writeln!(s, "</DataArray>");
    };
    scalar(&mut s, "radius", "Float64", &mut p.radius.iter().map(|r| r.to_string()));
    vector(&mut s, "velocity", &p.velocity);
    vector(&mut s, "omega", &p.omega);
    scalar(&mut s, "id", "UInt64", &mut p.id.iter().map(|r| r.to_string()));
    scalar(&mut s, "material", "UInt16", &mut p.material.iter().map(|r| r.to_string()));
    let _ = writeln!(s, "</PointData>");
    let _ = writeln!(s, r#"<Cells><DataArray type="Int64" Name="connectivity" format="ascii">"#);
    for i in 0..n {
        let _ = writeln!(s, "{i}");
    }
    let _ = writeln!(s, r#"</DataArray><DataArray type="Int64" Name="offsets" format="ascii">"#);
    for i in 0..n {
        let _ = writeln!(s, "{}", i + 1);
    }
    let _ = writeln!(s, r#"</DataArray><DataArray type="UInt8" Name="types" format="ascii">"#);
    for _ in 0..n {
        let _ = writeln!(s, "1");
    }
    let _ = writeln!(s, "</DataArray></Cells></Piece></UnstructuredGrid></VTKFile>");
    write_atomic(path, &s)
}

/// Writes a mesh, displaced by `offset`, as VTK triangles.
pub fn write_mesh(path: &Path, mesh: &TriMesh, offset: Vec3) -> Result<(), EngineError> {
    let (nv, nt) = (mesh.vertices.len(), mesh.triangles.len());
    let mut s = String::new();
    header(&mut s, nv, nt);
    for v in &mesh.vertices {
        let x = v + offset;
        let _ = writeln!(s, "{} {} {}", x.x, x.y, x.z);
    }
    let _ = writeln!(
        s,
        r#"</DataArray></Points><Cells><DataArray type="Int64" Name="connectivity" format="ascii">"#
    );
    for t in &mesh.triangles {
        let _ = writeln!(s, "{} {} {}", t[0], t[1], t[2]);
    }
    let _ = writeln!(s, r#"</DataArray><DataArray type="Int64" Name="offsets" format="ascii">"#);
    for k in 0..nt {
        let _ = writeln!(s, "{}", 3 * (k + 1));
    }
    let _ = writeln!(s, r#"</DataArray><DataArray type="UInt8" Name="types" format="ascii">"#);
    for _ in 0..nt {
        let _ = writeln!(s, "5");
    }
    let _ = writeln!(s, "</DataArray></Cells></Piece></UnstructuredGrid></VTKFile>");
    write_atomic(path, &s)
}
