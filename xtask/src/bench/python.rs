//! The `meridian (Python)` peer rows: the same work as our Rust side, timed through the Python
//! module (release wheel, `xtask/py/bench_python.py`), so the report shows what the binding
//! adds. Their ratio is Python time / Rust time: at most 1.1 means the binding keeps each
//! function's ratio to libigl or potpourri3d within 10% of the Rust one.

use std::path::Path;

use anyhow::Result;
use meridian_mesh_core::TriMesh;
use meridian_mesh_core::nalgebra::Point3;

use super::cases::{Peer, Timed};

const fn peer(case: &'static str) -> Peer {
    Peer { label: "meridian (Python)", script: crate::python::BENCH_SCRIPT, case }
}

/// `read_triangle_mesh`.
pub const LOAD: Peer = peer("load");
/// `cotmatrix` + `massmatrix`.
pub const COTAN_MASS: Peer = peer("cotan_mass");
/// `HeatMethodDistanceSolver(V, F)`.
pub const HEAT_PRECOMPUTE: Peer = peer("heat_precompute");
/// `compute_distance(0)` on a prebuilt solver.
pub const HEAT_SOLVE: Peer = peer("heat_solve");
/// `tutte(V, F, weights="cotangent")`.
pub const HARMONIC_CAP: Peer = peer("harmonic_cap");
/// `lscm(V, F, b, bc)`.
pub const LSCM_CAP: Peer = peer("lscm_cap");
/// `V + harmonic(V, F, b, targets − V[b], 2)`.
pub const BIHARMONIC_CAP: Peer = peer("biharmonic_cap");
/// `ARAP(V, F, b, max_iter=10, tolerance=0, acceleration=False).solve(targets)`.
pub const ARAP_CAP: Peer = peer("arap_cap");
/// `gaussian_curvature(V, F)` on the 1,000-face grid.
pub const CALL_1K: Peer = peer("call_1k");

/// The 1,000-face mesh of the per-call overhead row: a 25 × 20 grid of unit squares, each split
/// into two triangles (the Python side builds the same arrays).
pub fn grid_1k() -> Result<TriMesh> {
    let (nx, ny) = (25u32, 20u32);
    let mut p = Vec::new();
    for j in 0..=ny {
        for i in 0..=nx {
            p.push(Point3::new(f64::from(i), f64::from(j), 0.0));
        }
    }
    let id = |i: u32, j: u32| j * (nx + 1) + i;
    let mut f = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    Ok(TriMesh::new(p, f)?)
}

/// Calls per timed run of the per-call row (xtask/py/bench_python.py's `CALLS`).
pub const CALLS: usize = 200;

/// Our side of the per-call row: [`CALLS`] times the mesh built from its arrays (what the
/// binding does with NumPy's) and the angle defects, with a one-thread global pool as the
/// Python side (`RAYON_NUM_THREADS=1`), called from the main thread as Python calls it (so
/// both pay the same hand-over to the pool's worker), so the difference of the two rows over
/// [`CALLS`] is the binding's fixed cost per call rather than the noise of waking threads.
pub fn call_1k(_: &Path) -> Result<Timed> {
    let m = grid_1k()?;
    // `xtask bench-case` runs this case alone in its process: the global pool is not built yet.
    rayon::ThreadPoolBuilder::new().num_threads(1).build_global()?;
    Ok(Box::new(move || {
        for _ in 0..CALLS {
            let m = super::data::cold(&m)?;
            std::hint::black_box(meridian_operators::curvature::angle_defect(&m));
        }
        Ok(())
    }))
}
