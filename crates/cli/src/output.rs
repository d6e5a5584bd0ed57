//! Mesh files in and out with their UV seams, and the warnings about what a format cannot keep.
//!
//! Commands that read a mesh to write a mesh of the same connectivity (convert, fair, deform)
//! read it as a [`SeamedMesh`] so the file's per-corner UVs survive; every write reports on
//! stderr each attribute the output format cannot store, so nothing is dropped silently.

use std::path::Path;

use meridian_mesh_core::seamed::SeamedMesh;
use meridian_mesh_core::{TriMesh, io};

use crate::error::CliResult;

/// One warning line on stderr, naming the file.
pub fn warn(path: &Path, message: &str) {
    eprintln!("meridian: warning: {}: {message}", path.display());
}

/// Reads a mesh with its per-corner UVs and normals, printing the reader's warnings.
///
/// # Errors
/// The reader's error.
pub fn read_seamed(path: &Path) -> CliResult<SeamedMesh> {
    let (mesh, warnings) = io::read_seamed(path)?;
    for w in warnings {
        warn(path, &w);
    }
    Ok(mesh)
}

/// Writes a seamed mesh, printing a warning for every attribute the format cannot store.
///
/// # Errors
/// The writer's error.
pub fn write_seamed(path: &Path, mesh: &SeamedMesh) -> CliResult {
    for w in io::write_seamed(path, mesh)? {
        warn(path, &w);
    }
    Ok(())
}

/// [`write_seamed`] for a mesh with per-vertex attributes.
///
/// # Errors
/// The writer's error.
pub fn write_mesh(path: &Path, mesh: &TriMesh) -> CliResult {
    write_seamed(path, &SeamedMesh::from_mesh(mesh.clone()))
}

/// Names the attributes a seamed mesh carries, for summaries (`uvs`, `normals`, `colors`).
pub fn attribute_names(mesh: &SeamedMesh) -> Vec<&'static str> {
    let mut out = Vec::new();
    if mesh.uvs().is_some() {
        out.push("uvs");
    }
    if mesh.normals().is_some() {
        out.push("normals");
    }
    if mesh.mesh().attributes().colors.is_some() {
        out.push("colors");
    }
    out
}
