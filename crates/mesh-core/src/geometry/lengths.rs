use rayon::prelude::*;

use crate::mesh::TriMesh;

/// Length of every unique edge, indexed like [`crate::TriMesh::edges`].
///
/// ```
/// let c = meridian_mesh_core::shapes::cube()?;
/// let l = meridian_mesh_core::geometry::edge_lengths(&c);
/// assert_eq!(l.len(), 18);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
pub fn edge_lengths(mesh: &TriMesh) -> Vec<f64> {
    let p = mesh.positions();
    mesh.edges()
        .vertices()
        .par_iter()
        .map(|&[a, b]| (p[b as usize] - p[a as usize]).norm())
        .collect()
}

/// Per face, the length of the side opposite each corner (libigl's `edge_lengths` layout:
/// column `k` joins corners `k + 1` and `k + 2`).
///
/// ```
/// let c = meridian_mesh_core::shapes::cube()?;
/// let l = meridian_mesh_core::geometry::corner_edge_lengths(&c);
/// assert!((l[0].iter().fold(0.0f64, |m, x| m.max(*x)) - 2f64.sqrt()).abs() < 1e-12);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
pub fn corner_edge_lengths(mesh: &TriMesh) -> Vec<[f64; 3]> {
    (0..mesh.n_faces())
        .into_par_iter()
        .map(|f| {
            let p = mesh.triangle(f);
            std::array::from_fn(|k| (p[(k + 2) % 3] - p[(k + 1) % 3]).norm())
        })
        .collect()
}

/// Mean length of the unique edges (the usual length scale `h` of the heat method).
pub fn mean_edge_length(mesh: &TriMesh) -> f64 {
    let l = edge_lengths(mesh);
    crate::par::sum_in_order(&l) / l.len() as f64
}
