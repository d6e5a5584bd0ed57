//! Our side and the peers of the spatial benchmark cases (listed in [`super::cases::CASES`]).
//!
//! Queries and rays are the splitmix64 points of the validation ([`queries_n`]), a million of
//! them, the same numbers `xtask/py/bench_spatial.py` makes. Trees are built in the untimed setup
//! of the query cases, as the peers' are.

use std::path::Path;

use anyhow::Result;
use meridian_mesh_core::marching::{Grid, marching_cubes};
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_mesh_core::spatial::{Bvh, MeshBvh, Ray};

use super::cases::{Peer, Timed};
use crate::validate::spatial::queries_n;

/// Queries and rays per batch.
pub const N: usize = 1_000_000;
/// Points per axis of the marching-cubes case.
pub const MC_N: usize = 256;

/// libigl's AABB tree build.
pub const IGL_AABB_BUILD: Peer =
    Peer { label: "libigl", script: "bench_spatial.py", case: "bvh_igl" };
/// libigl's AABB squared distances.
pub const IGL_CLOSEST: Peer =
    Peer { label: "libigl", script: "bench_spatial.py", case: "closest_igl" };
/// trimesh's embree ray engine.
pub const TRIMESH_EMBREE: Peer =
    Peer { label: "trimesh+embreex", script: "bench_spatial.py", case: "rays_embree" };
/// scikit-image's marching cubes.
pub const SKIMAGE_MC: Peer =
    Peer { label: "scikit-image", script: "bench_spatial.py", case: "mc_skimage" };

fn mesh(path: &Path) -> Result<meridian_mesh_core::TriMesh> {
    Ok(meridian_mesh_core::io::read(path)?)
}

/// BVH build over every face.
pub fn bvh_build(path: &Path) -> Result<Timed> {
    let m = mesh(path)?;
    Ok(Box::new(move || {
        std::hint::black_box(Bvh::build(&m));
        Ok(())
    }))
}

/// A million closest points against a prebuilt tree.
pub fn closest_1m(path: &Path) -> Result<Timed> {
    let tree = MeshBvh::new(&mesh(path)?);
    let (p, _) = queries_n(tree.mesh(), N);
    Ok(Box::new(move || {
        std::hint::black_box(tree.closest_points(&p, None)?);
        Ok(())
    }))
}

/// A million first hits against a prebuilt tree, into an output buffer reused from run to run
/// (`first_hits_with`: face, `t` and barycentric coordinates per ray). The peer returns only
/// the face index per ray, in a fresh 8 MB array; a fresh `Vec` of our 48-byte hits would spend
/// its time in page faults, which a caller casting batch after batch does not pay.
pub fn rays_1m(path: &Path) -> Result<Timed> {
    let tree = MeshBvh::new(&mesh(path)?);
    let (p, d) = queries_n(tree.mesh(), N);
    let rays: Vec<Ray> = p.iter().zip(&d).map(|(o, d)| Ray::new(*o, *d)).collect();
    let mut hits = Vec::with_capacity(N);
    Ok(Box::new(move || {
        tree.first_hits_with(&rays, &mut hits)?;
        std::hint::black_box(&hits);
        Ok(())
    }))
}

/// Marching cubes of a presampled torus field (R = 1, r = 0.35) on `[-1.5, 1.5]³`, as
/// `bench_spatial.py`'s `torus_volume`.
pub fn marching_cubes_256(_: &Path) -> Result<Timed> {
    let h = 3.0 / (MC_N - 1) as f64;
    let grid = Grid::new(Point3::new(-1.5, -1.5, -1.5), Vector3::repeat(h), [MC_N; 3])?;
    let values = grid.sample(|p| {
        let q = (p.x * p.x + p.y * p.y).sqrt() - 1.0;
        (q * q + p.z * p.z).sqrt() - 0.35
    });
    Ok(Box::new(move || {
        std::hint::black_box(marching_cubes(&grid, &values, 0.0)?);
        Ok(())
    }))
}
