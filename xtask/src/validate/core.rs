//! Core area: counts, topology, face and vertex geometry, loader facts. References written by
//! `xtask/py/refs_core.py`.

use anyhow::Result;
use meridian_mesh_core::geometry;

use super::{Ctx, MeshCase, Tol};

/// Face areas and totals: libigl's `doublearea/2` uses the same cross-product formula.
const AREA: Tol = Tol::rel(1e-12);
/// Unit normals (scale 1, so relative = absolute per component).
const NORMAL: Tol = Tol::rel(1e-10);

/// Compares the core quantities on one mesh.
pub fn validate(ctx: &mut Ctx, case: &MeshCase) -> Result<()> {
    let m = &case.mesh;
    ctx.compare_count("n_vertices", case, m.n_vertices() as i64);
    ctx.compare_count("n_faces", case, m.n_faces() as i64);
    ctx.compare_count("n_edges", case, m.edges().len() as i64);
    if case.file.is_some() {
        // trimesh reads the original file; the counts must match our reader's.
        ctx.compare_count("loader_vertices", case, m.n_vertices() as i64);
        ctx.compare_count("loader_faces", case, m.n_faces() as i64);
    }
    ctx.compare_per_element("face_areas", case, &geometry::face_areas(m)[..], AREA);
    ctx.compare_per_element("face_normals", case, &geometry::face_normals(m)[..], NORMAL);
    ctx.compare_scalar("total_area", case, geometry::total_area(m), AREA);
    // Pending on main (topology/geometry helpers): euler_characteristic, unreferenced_vertices,
    // components, face_components, boundary_loops, boundary_loop_sizes, boundary_loop_lengths,
    // vertex_normals_{area,angle}, volume. Their references are listed as UNCHECKED.
    Ok(())
}
