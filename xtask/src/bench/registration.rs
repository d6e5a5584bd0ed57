//! Our side and the peers of the registration benchmark cases (listed in [`super::cases::CASES`]).
//!
//! The protocol of the issue (and of `xtask/py/bench_registration.py`): the bunny, 100k
//! area-uniform samples for the target and 100k (another seed) of the bunny moved by a known
//! motion (10° about (1, 2, 0.5) through the box centre, then (0.03, −0.02, 0.02) diagonals) for
//! the source; Open3D's settings: at most 30 iterations, maximum correspondence distance 5% of
//! the diagonal, target normals from 12 neighbours estimated in the untimed setup, and Open3D's
//! default stopping rule on both sides (fitness and RMSE each changing by less than 1e-6 between
//! two iterations: `fitness_change_tolerance`/`rmse_change_tolerance`; ours also stops on its own
//! step tolerances, and runs its default Anderson acceleration). The timed work
//! includes the target's kd-tree build, as Open3D's `registration_icp` builds its own. Both sides
//! print the final RMSE on stderr, so the report can say the times are at equal RMSE.

use std::path::Path;

use anyhow::Result;
use meridian_mesh_core::geometry::transform_isometry;
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_mesh_core::point_cloud::{NormalParams, estimate_normals_with_tree};
use meridian_mesh_core::spatial::KdTree;
use meridian_mesh_core::{TriMesh, io, sampling};
use meridian_registration::testing::synthetic::{extent, motion};
use meridian_registration::{IcpParams, Method, Source, Target, register};

use super::cases::{Peer, Timed};

/// Points on each side.
pub const N: usize = 100_000;

/// Open3D's point-to-point ICP.
pub const O3D_POINT: Peer =
    Peer { label: "open3d", script: "bench_registration.py", case: "icp_point_o3d" };
/// Open3D's point-to-plane ICP.
pub const O3D_PLANE: Peer =
    Peer { label: "open3d", script: "bench_registration.py", case: "icp_plane_o3d" };

fn points(mesh: &TriMesh, seed: u64) -> Result<Vec<Point3<f64>>> {
    Ok(sampling::sample_uniform(mesh, N, seed)?.into_iter().map(|s| s.point).collect())
}

fn icp(path: &Path, method: Method) -> Result<Timed> {
    let mesh = io::read(path)?;
    let (diag, centre) = extent(&mesh);
    let g = motion(
        &Vector3::new(1.0, 2.0, 0.5),
        10.0,
        &centre,
        &(Vector3::new(0.03, -0.02, 0.02) * diag),
    );
    let tgt = points(&mesh, 1)?;
    let source = Source::cloud(points(&transform_isometry(&mesh, &g)?, 2)?)?;
    let normals = estimate_normals_with_tree(&tgt, &KdTree::new(&tgt)?, &NormalParams::default())?;
    let opts = IcpParams {
        method,
        max_iterations: 30,
        max_correspondence_distance: 0.05 * diag,
        fitness_change_tolerance: 1e-6,
        rmse_change_tolerance: 1e-6,
        ..IcpParams::default()
    };
    Ok(Box::new(move || {
        let target = Target::cloud(tgt.clone(), Some(normals.clone()))?;
        let r = register(&source, &target, &opts)?;
        eprintln!(
            "rmse {:.6e} fitness {:.4} iterations {} converged {}",
            r.rmse, r.fitness, r.iterations, r.converged
        );
        std::hint::black_box(r);
        Ok(())
    }))
}

/// Point-to-point ICP, 100k points each side.
pub fn icp_point(path: &Path) -> Result<Timed> {
    icp(path, Method::PointToPoint)
}

/// Point-to-plane ICP, 100k points each side.
pub fn icp_plane(path: &Path) -> Result<Timed> {
    icp(path, Method::PointToPlane)
}
