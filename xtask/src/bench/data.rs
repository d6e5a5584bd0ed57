//! Benchmark inputs too big to commit, generated under `target/bench-data/`.
//!
//! The ~1M-face mesh is the dev mesh `igea.ply` (268k faces) split once by midpoint subdivision
//! (1.07M faces), written as ASCII OBJ and binary little-endian PLY with `float` positions (both
//! files hold the same f32-rounded numbers).

use std::io::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use meridian_mesh_core::{TriMesh, shapes};

/// Splits every triangle into four at its edge midpoints.
pub fn midpoint_subdivide(mesh: &TriMesh) -> Result<TriMesh> {
    Ok(meridian_mesh_core::subdivide::midpoint(mesh)?)
}

/// The same mesh with an empty connectivity cache (edges, adjacency, topology), rebuilt from
/// copies of its arrays. Timed closures call it first so that every run pays for the adjacency
/// it uses, as the peers do, which start from `V, F` arrays (and copy them) on every call.
pub fn cold(mesh: &TriMesh) -> Result<TriMesh> {
    Ok(TriMesh::new(mesh.positions().to_vec(), mesh.faces().to_vec())?)
}

/// The generated benchmark inputs.
pub struct BenchData {
    /// ASCII OBJ.
    pub obj: PathBuf,
    /// Binary little-endian PLY.
    pub ply: PathBuf,
    /// Where the mesh came from.
    pub origin: String,
    /// Vertex count.
    pub n_vertices: usize,
    /// Face count.
    pub n_faces: usize,
}

/// Makes (or reuses) the ~1M-face inputs.
pub fn million_faces() -> Result<BenchData> {
    let dir = crate::workspace_root().join("target/bench-data");
    std::fs::create_dir_all(&dir)?;
    let igea = crate::inputs::dev_dir().join("igea.ply");
    let (base, origin, stem) = match crate::inputs::read_mesh_file(&igea) {
        Ok(m) => (m, "igea.ply (268,686 faces) split once by midpoint subdivision", "igea_sub1"),
        Err(_) => (
            shapes::icosphere(7)?,
            "icosphere(7) (327,680 faces) split once by midpoint subdivision (stand-in until Meridian reads igea.ply)",
            "icosphere7_sub1",
        ),
    };
    let (obj, ply) = (dir.join(format!("{stem}.obj")), dir.join(format!("{stem}.ply")));
    let n_vertices = base.n_vertices() + base.edges().len();
    let n_faces = base.n_faces() * 4;
    if !obj.exists() || !ply.exists() {
        eprintln!("generating {} and {}", obj.display(), ply.display());
        let mesh = midpoint_subdivide(&base)?;
        write_obj(&mesh, &obj)?;
        write_ply(&mesh, &ply)?;
    }
    Ok(BenchData { obj, ply, origin: origin.to_owned(), n_vertices, n_faces })
}

/// ASCII OBJ of the f32-rounded positions (written here rather than by `io::write` so that the
/// OBJ and the PLY hold the same f32 numbers).
pub fn write_obj(mesh: &TriMesh, path: &Path) -> Result<()> {
    let mut w = std::io::BufWriter::new(
        std::fs::File::create(path).with_context(|| format!("{}", path.display()))?,
    );
    for p in mesh.positions() {
        writeln!(w, "v {} {} {}", p.x as f32, p.y as f32, p.z as f32)?;
    }
    for [a, b, c] in mesh.faces() {
        writeln!(w, "f {} {} {}", a + 1, b + 1, c + 1)?;
    }
    Ok(w.flush()?)
}

/// Binary little-endian PLY (`float` x y z, `uchar`/`int` face lists).
pub fn write_ply(mesh: &TriMesh, path: &Path) -> Result<()> {
    let mut w = std::io::BufWriter::new(
        std::fs::File::create(path).with_context(|| format!("{}", path.display()))?,
    );
    write!(
        w,
        "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
        mesh.n_vertices(),
        mesh.n_faces()
    )?;
    for p in mesh.positions() {
        for c in [p.x, p.y, p.z] {
            w.write_all(&(c as f32).to_le_bytes())?;
        }
    }
    for t in mesh.faces() {
        w.write_all(&[3])?;
        for &i in t {
            w.write_all(&(i as i32).to_le_bytes())?;
        }
    }
    Ok(w.flush()?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subdivision_quadruples_faces_and_keeps_the_surface_closed() -> Result<()> {
        let s = shapes::icosphere(1)?;
        let d = midpoint_subdivide(&s)?;
        assert_eq!(d.n_faces(), 4 * s.n_faces());
        assert_eq!(d.n_vertices(), s.n_vertices() + s.edges().len());
        let chi = d.n_vertices() as i64 - d.edges().len() as i64 + d.n_faces() as i64;
        assert_eq!(chi, 2);
        // Every edge still has two faces and the area is unchanged (planar split).
        assert!((0..d.edges().len()).all(|e| d.edges().valence(e) == 2));
        let (a0, a1) = (
            meridian_mesh_core::geometry::total_area(&s),
            meridian_mesh_core::geometry::total_area(&d),
        );
        assert!((a0 - a1).abs() < 1e-12 * a0);
        Ok(())
    }
}
