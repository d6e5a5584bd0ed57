//! The input meshes of the reference harness: procedural shapes and every mesh of the dev folder.
//!
//! Each input has a stable name used as its folder under `testdata/reference/` (`icosphere4`,
//! `spot`, `edge-cases/fan3`).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use meridian_mesh_core::{TriMesh, shapes};

/// A procedural mesh generator.
pub type Generator = fn() -> meridian_mesh_core::Result<TriMesh>;

/// Where an input comes from.
#[derive(Clone, Debug)]
pub enum Source {
    /// A built-in generator.
    Procedural(Generator),
    /// A file of the dev folder, relative to it.
    Dev(PathBuf),
}

/// One input mesh.
#[derive(Clone, Debug)]
pub struct Input {
    /// Stable name (folder of its references).
    pub name: String,
    /// Origin.
    pub source: Source,
}

/// The procedural inputs: add a row when a new shape lands in `meridian_mesh_core::shapes`.
pub const PROCEDURAL: &[(&str, Generator)] = &[
    ("icosphere3", || shapes::icosphere(3)),
    ("icosphere6", || shapes::icosphere(6)),
    ("icosphere4_noisy", || {
        shapes::add_noise(&shapes::icosphere(4)?, 0.01, shapes::NoiseDirection::Isotropic, 7)
    }),
    ("torus_48x24", || shapes::torus(1.0, 0.3, 48, 24)),
    ("uv_sphere_32x16", || shapes::uv_sphere(32, 16)),
    ("cylinder_32x8", || shapes::cylinder(0.5, 2.0, 32, 8)),
    ("disk_8x32", || shapes::disk(1.0, 8, 32)),
    ("grid_20x10", || shapes::grid(20, 10)),
    ("cube", shapes::cube),
    ("pants_32x6", || shapes::pants(32, 6, 0.5)),
    ("double_torus_32x6", || shapes::double_torus(32, 6, 0.3)),
];

/// Mesh file extensions looked for in the dev folder.
const MESH_EXTENSIONS: &[&str] = &["obj", "off", "ply", "stl", "gltf", "glb"];

/// The dev mesh folder: `$MERIDIAN_DATA`, else `<workspace>/../shared/meshes`.
pub fn dev_dir() -> PathBuf {
    match std::env::var_os("MERIDIAN_DATA") {
        Some(d) => PathBuf::from(d),
        None => crate::workspace_root().join("../shared/meshes"),
    }
}

/// Every input: the procedural ones, then the dev meshes on disk (sorted by path).
pub fn all() -> Result<Vec<Input>> {
    let mut out: Vec<Input> = PROCEDURAL
        .iter()
        .map(|(name, f)| Input { name: (*name).to_owned(), source: Source::Procedural(*f) })
        .collect();
    let dir = dev_dir();
    if dir.is_dir() {
        let mut files = Vec::new();
        collect_meshes(&dir, &dir, &mut files)?;
        files.sort();
        out.extend(
            files.into_iter().map(|rel| Input { name: dev_name(&rel), source: Source::Dev(rel) }),
        );
    }
    Ok(out)
}

/// Name of a dev mesh: its relative path without extension, `/`-separated.
pub fn dev_name(rel: &Path) -> String {
    let stem = rel.with_extension("");
    stem.components().map(|c| c.as_os_str().to_string_lossy()).collect::<Vec<_>>().join("/")
}

fn collect_meshes(root: &Path, dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
    for entry in
        std::fs::read_dir(dir).with_context(|| format!("{}: cannot list", dir.display()))?
    {
        let path = entry?.path();
        if path.is_dir() {
            collect_meshes(root, &path, out)?;
        } else if path
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| MESH_EXTENSIONS.contains(&e.to_ascii_lowercase().as_str()))
        {
            out.push(path.strip_prefix(root).unwrap_or(&path).to_path_buf());
        }
    }
    Ok(())
}

/// Loads an input with Meridian's own code.
pub fn load(input: &Input) -> Result<TriMesh> {
    match &input.source {
        Source::Procedural(f) => Ok(f()?),
        Source::Dev(rel) => read_mesh_file(&dev_dir().join(rel)),
    }
}

/// Reads a mesh file with Meridian's reader.
pub fn read_mesh_file(path: &Path) -> Result<TriMesh> {
    Ok(meridian_mesh_core::io::read(path)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dev_names_drop_the_extension_and_keep_folders() {
        assert_eq!(dev_name(Path::new("spot.obj")), "spot");
        assert_eq!(dev_name(Path::new("edge-cases/fan3.obj")), "edge-cases/fan3");
    }

    #[test]
    fn procedural_inputs_build_and_have_unique_names() -> Result<()> {
        let mut names: Vec<&str> = PROCEDURAL.iter().map(|p| p.0).collect();
        for (_, f) in PROCEDURAL {
            assert!(f()?.n_faces() > 0);
        }
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), PROCEDURAL.len());
        Ok(())
    }
}
