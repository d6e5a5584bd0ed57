//! Core area: counts, topology, face and vertex geometry, loader facts. References written by
//! `xtask/py/refs_core.py`.

use anyhow::Result;
use meridian_mesh_core::geometry::{self, NormalWeighting};

use super::{Ctx, MeshCase, Tol};

/// Face areas and totals: libigl's `doublearea/2` uses the same cross-product formula.
const AREA: Tol = Tol::rel(1e-12);
/// Unit normals (scale 1, so relative = absolute per component).
const NORMAL: Tol = Tol::rel(1e-10);
/// Signed volume: a sum of signed tetrahedra, with cancellation on open meshes.
const VOLUME: Tol = Tol::rel(1e-10);

/// Compares the core quantities on one mesh.
pub fn validate(ctx: &mut Ctx, case: &MeshCase) -> Result<()> {
    let m = &case.mesh;
    let t = m.topology();
    ctx.compare_count("n_vertices", case, m.n_vertices() as i64);
    ctx.compare_count("n_faces", case, m.n_faces() as i64);
    ctx.compare_count("n_edges", case, t.n_edges() as i64);
    ctx.compare_count("euler_characteristic", case, t.euler_characteristic());
    ctx.compare_count("unreferenced_vertices", case, t.unreferenced_vertices().len() as i64);
    ctx.compare_count("components", case, t.components().len() as i64);
    boundary(ctx, case);
    if case.file.is_some() {
        // trimesh reads the original file; the counts must match our reader's. (Its OBJ loader
        // keeps only referenced vertices, so there the reference has no total.)
        ctx.compare_count("loader_vertices", case, m.n_vertices() as i64);
        ctx.compare_count("loader_referenced_vertices", case, t.n_referenced_vertices() as i64);
        ctx.compare_count("loader_faces", case, m.n_faces() as i64);
    }
    ctx.compare_per_element("face_areas", case, &geometry::face_areas(m)[..], AREA);
    ctx.compare_per_element("face_normals", case, &geometry::face_normals(m)[..], NORMAL);
    for (name, w) in [
        ("vertex_normals_area", NormalWeighting::Area),
        ("vertex_normals_angle", NormalWeighting::Angle),
    ] {
        ctx.compare_per_element(name, case, &geometry::vertex_normals(m, w)[..], NORMAL);
    }
    ctx.compare_scalar("total_area", case, geometry::total_area(m), AREA);
    ctx.compare_scalar("volume", case, geometry::signed_volume(m), VOLUME);
    Ok(())
}

/// Number, sizes and perimeters of the boundary loops (sorted). The peer answers only on
/// manifold, consistently oriented meshes; elsewhere `boundary_loops` is NO-PEER and the rest
/// is not dumped.
fn boundary(ctx: &mut Ctx, case: &MeshCase) {
    let loops = case.mesh.topology().boundary_loops();
    ctx.compare_count("boundary_loops", case, loops.len() as i64);
    if !case.refs.quantities.contains_key("boundary_loop_sizes") {
        return;
    }
    let mut sizes: Vec<f64> = loops.iter().map(|l| l.vertices.len() as f64).collect();
    sizes.sort_by(f64::total_cmp);
    ctx.compare_array("boundary_loop_sizes", case, &sizes, Tol::exact());
    let p = case.mesh.positions();
    let mut lengths: Vec<f64> = loops
        .iter()
        .map(|l| {
            let v = &l.vertices;
            // Closed through the last vertex back to the first, as the reference sums it.
            (0..v.len()).map(|i| (p[v[(i + 1) % v.len()] as usize] - p[v[i] as usize]).norm()).sum()
        })
        .collect();
    lengths.sort_by(f64::total_cmp);
    ctx.compare_array("boundary_loop_lengths", case, &lengths, AREA);
}
