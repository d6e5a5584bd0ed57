use nalgebra::Point3;

use super::pants::pants_parts;
use crate::error::{MeshError, Result};
use crate::mesh::TriMesh;
use crate::topology::boundary_loops;

/// Closed double torus (genus 2, χ = −2): the boundary of a plate of thickness `thickness` over
/// the flat [`super::pants`] domain (a rectangle with two holes), i.e. a top and a bottom copy of
/// the pants joined by one band of wall quads along each of the three boundary loops. Outward
/// normals, positive volume `thickness × (2 − 2·π/16)` up to the polygonal holes.
///
/// ```
/// let d = meridian_mesh_core::shapes::double_torus(16, 2, 0.2)?;
/// let t = d.topology();
/// assert_eq!((t.euler_characteristic(), t.genus()), (-2, Some(2)));
/// assert!(t.is_closed());
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// [`MeshError::InvalidArgument`] unless `thickness` is positive and finite, and as
/// [`super::pants`] for the resolutions.
pub fn double_torus(n_around: u32, n_rings: u32, thickness: f64) -> Result<TriMesh> {
    if !(thickness > 0.0 && thickness.is_finite()) {
        return Err(MeshError::InvalidParameter {
            name: "thickness",
            reason: format!("double torus thickness must be positive, got {thickness}"),
        });
    }
    let (flat, faces) = pants_parts(n_around, n_rings)?;
    let nv = flat.len() as u32;
    let edges = crate::edges::Edges::build(&faces, flat.len());
    let loops = boundary_loops(&faces, &edges, flat.len());
    let h = 0.5 * thickness;
    let mut pos: Vec<Point3<f64>> = flat.iter().map(|p| Point3::new(p.x, p.y, h)).collect();
    pos.extend(flat.iter().map(|p| Point3::new(p.x, p.y, -h)));
    let mut all = Vec::with_capacity(2 * faces.len() + 2 * edges.len());
    all.extend_from_slice(&faces);
    all.extend(faces.iter().map(|&[a, b, c]| [a + nv, c + nv, b + nv]));
    for l in &loops {
        let m = l.vertices.len();
        for i in 0..m {
            // The top face runs u → v; the wall runs v → u on top and u → v at the bottom, where
            // the reversed bottom face runs v → u.
            let (u, v) = (l.vertices[i], l.vertices[(i + 1) % m]);
            all.push([v, u, u + nv]);
            all.push([v, u + nv, v + nv]);
        }
    }
    TriMesh::new(pos, all)
}
