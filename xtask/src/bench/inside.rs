//! Our side and the peers of the inside-outside benchmark cases (listed in
//! [`super::cases::CASES`]).
//!
//! A million queries in the bounding box grown by 10%: the splitmix64 points of the spatial
//! validation ([`queries_n`]), the same numbers `xtask/py/bench_inside.py` makes. The peers build
//! their hierarchies inside the call they expose (`igl.winding_number`, `igl.fast_winding_number`),
//! so the winding-number cases time build and evaluation together on both sides; the ray cases
//! build the tree/scene in the untimed setup, as trimesh caches its intersector.

use std::path::Path;

use anyhow::Result;
use meridian_inside_outside::rays::{RayParams, RayTest};
use meridian_inside_outside::{FastParams, FastWindingNumber, InsideOutside, WindingNumber};

use super::cases::{Peer, Timed};
use crate::validate::spatial::queries_n;

/// Queries per batch.
pub const N: usize = 1_000_000;
/// Our β in the fast case: at 2.1 our max and mean errors against the exact winding number
/// (3.2e-3 and 3.4e-4 at the first 10⁵ of these queries) are below libigl's at its default β = 2
/// (3.4e-3 and 3.6e-4), see the case's description.
pub const FAST_BETA: f64 = 2.1;

/// libigl's exact winding number.
pub const IGL_WN: Peer = Peer { label: "libigl", script: "bench_inside.py", case: "wn_igl" };
/// libigl's fast winding number of a triangle soup.
pub const IGL_FWN: Peer = Peer { label: "libigl", script: "bench_inside.py", case: "fwn_igl" };
/// trimesh's `contains` (embree ray engine).
pub const TRIMESH_CONTAINS: Peer =
    Peer { label: "trimesh contains", script: "bench_inside.py", case: "contains_trimesh" };

fn mesh(path: &Path) -> Result<meridian_mesh_core::TriMesh> {
    Ok(meridian_mesh_core::io::read(path)?)
}

/// Exact generalized winding number, hierarchy build included.
pub fn gwn_1m(path: &Path) -> Result<Timed> {
    let m = mesh(path)?;
    let (q, _) = queries_n(&m, N);
    Ok(Box::new(move || {
        std::hint::black_box(WindingNumber::new(&m)?.values(&q)?);
        Ok(())
    }))
}

/// Fast winding number (order 2, β = [`FAST_BETA`]), hierarchy build included.
pub fn fwn_1m(path: &Path) -> Result<Timed> {
    let m = mesh(path)?;
    let (q, _) = queries_n(&m, N);
    let params = FastParams { beta: FAST_BETA, ..FastParams::default() };
    Ok(Box::new(move || {
        std::hint::black_box(FastWindingNumber::new(&m, &params)?.values(&q)?);
        Ok(())
    }))
}

/// Nine-ray voting, its per-direction stabbing grids prebuilt (as the peer's embree scene is).
pub fn rays_vote_1m(path: &Path) -> Result<Timed> {
    let m = mesh(path)?;
    let (q, _) = queries_n(&m, N);
    let test = RayTest::new(&m, &RayParams::default())?;
    Ok(Box::new(move || {
        std::hint::black_box(test.votes(&q)?);
        Ok(())
    }))
}
