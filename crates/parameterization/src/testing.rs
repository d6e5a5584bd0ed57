//! Test fixtures (behind the `testing` feature, not part of the library API): the parameterization
//! step of `meridian demo` and its report.

use crate::{DistortionSummary, Method, Result, parameterize, summarize};

/// The demo step: flattens a built-in disk-like shape ([`demo_mesh`]) with `method` and
/// returns the distortion summary.
///
/// # Errors
/// As [`parameterize`].
pub fn demo(method: Method) -> Result<DistortionSummary> {
    let mesh = demo_mesh()?;
    let uv = parameterize(&mesh, method, None)?;
    summarize(&mesh, &uv)
}

/// The demo's disk-like shape: a 16 × 16 grid bent into a half cylinder (also drawn, with its
/// maps' checkerboards, in the demo's report).
///
/// # Errors
/// Not for these fixed sizes (the grid constructor's errors otherwise).
pub fn demo_mesh() -> Result<meridian_mesh_core::TriMesh> {
    let grid = meridian_mesh_core::shapes::grid(16, 16)?;
    let bent: Vec<_> = grid
        .positions()
        .iter()
        .map(|p| {
            let a = std::f64::consts::PI * p.x;
            nalgebra::Point3::new(a.cos(), p.y, a.sin())
        })
        .collect();
    Ok(grid.with_positions(bent)?)
}
