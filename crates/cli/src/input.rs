//! Reading a command's input as a mesh or a point cloud.
//!
//! Point-only formats (`.xyz`, `.pts`, `.txt`, `.csv`, `.npy`) are point clouds; a mesh format
//! (`.ply`, `.obj`, `.off`, `.stl`, `.gltf`, `.glb`) is a mesh when the file has faces and a point
//! cloud of its vertices when it has none. Point clouds keep the normals (and colours) their
//! file carries.

use std::path::Path;

use meridian_mesh_core::io::points::{PointFormat, read_points};
use meridian_mesh_core::seamed::SeamedMesh;
use meridian_mesh_core::{PointCloud, TriMesh, io};

use crate::error::CliResult;

/// What a file holds.
pub enum Shape {
    /// Triangles.
    Mesh(TriMesh),
    /// Points, with the normals and colours of the file when it has them.
    Cloud(PointCloud),
}

/// Reads `path` as a mesh when it has faces, else as a point cloud.
///
/// # Errors
/// The mesh reader's error when the file is neither a mesh nor a point cloud.
pub fn read_shape(path: &Path) -> CliResult<Shape> {
    if matches!(
        PointFormat::from_path(path),
        Ok(PointFormat::Xyz | PointFormat::Pts | PointFormat::Csv | PointFormat::Npy)
    ) {
        return Ok(Shape::Cloud(read_points(path)?));
    }
    match io::read(path) {
        Ok(m) => Ok(Shape::Mesh(m)),
        // A file without faces (or otherwise not a mesh) may still be a point cloud; when it is
        // neither, the mesh reader's error says what is wrong.
        Err(e) => read_points(path).map(Shape::Cloud).map_err(|_| e.into()),
    }
}

/// [`read_shape`] keeping a mesh's per-corner UVs and normals (for `meridian info`); the
/// reader's warnings go to stderr.
///
/// # Errors
/// As [`read_shape`].
pub fn read_seamed_shape(path: &Path) -> CliResult<SeamedShape> {
    if matches!(
        PointFormat::from_path(path),
        Ok(PointFormat::Xyz | PointFormat::Pts | PointFormat::Csv | PointFormat::Npy)
    ) {
        return Ok(SeamedShape::Cloud(read_points(path)?));
    }
    match crate::output::read_seamed(path) {
        Ok(m) => Ok(SeamedShape::Mesh(m)),
        Err(e) => read_points(path).map(SeamedShape::Cloud).map_err(|_| e),
    }
}

/// What [`read_seamed_shape`] found.
pub enum SeamedShape {
    /// Triangles with their per-corner attributes.
    Mesh(SeamedMesh),
    /// Points.
    Cloud(PointCloud),
}

/// A fresh scratch folder for a test (named after it and the process).
#[cfg(test)]
pub(crate) fn test_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("meridian-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).ok();
    dir
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use meridian_mesh_core::io::points::write_points;

    #[test]
    fn faces_make_a_mesh_and_their_absence_a_cloud() {
        let dir = crate::input::test_dir("input");
        let sphere = meridian_mesh_core::shapes::icosphere(1).unwrap();
        let cloud = PointCloud::from_mesh(&sphere).unwrap();
        for (name, mesh) in [("m.ply", true), ("c.ply", false), ("c.obj", false), ("c.pts", false)]
        {
            let path = dir.join(name);
            if mesh {
                io::write(&path, &sphere).unwrap();
            } else {
                write_points(&path, &cloud).unwrap();
            }
            match read_shape(&path).unwrap() {
                Shape::Mesh(m) => assert!(mesh && m.n_faces() == sphere.n_faces(), "{name}"),
                Shape::Cloud(c) => assert!(!mesh && c.len() == sphere.n_vertices(), "{name}"),
            }
        }
        // Neither a mesh nor a cloud: the mesh reader's error, naming the file.
        let bad = dir.join("bad.off");
        std::fs::write(&bad, "OFF\n1 0 0\n0 0 nan_or_text\n").unwrap();
        assert!(read_shape(&bad).err().unwrap().to_string().contains("bad.off"));
        std::fs::remove_dir_all(&dir).ok();
    }
}
