//! Defects that do not break the mesh type but break algorithms: unreferenced vertices,
//! duplicate faces, degenerate faces.

use rayon::prelude::*;

use super::vertex_faces::VertexFaces;
use crate::mesh::TriMesh;

/// Default relative tolerance of [`degenerate_faces`]: a triangle whose height over its longest
/// edge is at most `1e-12` times that edge is treated as collinear (a few hundred ulps of the
/// edge length, well below any meaningful sliver).
pub const DEGENERATE_TOLERANCE: f64 = 1e-12;

/// Vertices used by no face, in increasing order.
pub fn unreferenced_vertices(vf: &VertexFaces) -> Vec<u32> {
    (0..vf.n_vertices()).filter(|&v| vf.degree(v) == 0).map(|v| v as u32).collect()
}

/// Faces with the same vertex set as an earlier face (either orientation), as pairs
/// `[face, earlier]` where `earlier` is the lowest face with that vertex set; sorted by `face`.
pub fn duplicate_faces(faces: &[[u32; 3]]) -> Vec<[u32; 2]> {
    let mut keys: Vec<([u32; 3], u32)> = faces
        .par_iter()
        .enumerate()
        .map(|(f, t)| {
            let mut s = *t;
            s.sort_unstable();
            (s, f as u32)
        })
        .collect();
    keys.par_sort_unstable();
    let mut out = Vec::new();
    let mut i = 0;
    while i < keys.len() {
        let mut j = i + 1;
        while j < keys.len() && keys[j].0 == keys[i].0 {
            out.push([keys[j].1, keys[i].1]);
            j += 1;
        }
        i = j;
    }
    out.sort_unstable();
    out
}

/// Faces of (near) zero area: `2·area ≤ rel_tol · ℓ²` with `ℓ` the longest edge, i.e. the height
/// over the longest edge is at most `rel_tol · ℓ` (collinear corners, or coincident ones).
/// The test is scale-invariant; see [`DEGENERATE_TOLERANCE`] for the usual value. Sorted.
///
/// ```
/// use meridian_mesh_core::{TriMesh, nalgebra::Point3, topology::{degenerate_faces, DEGENERATE_TOLERANCE}};
/// let p = vec![Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(2.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0)];
/// let m = TriMesh::new(p, vec![[0, 1, 2], [0, 1, 3]])?;
/// assert_eq!(degenerate_faces(&m, DEGENERATE_TOLERANCE), vec![0]);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
pub fn degenerate_faces(mesh: &TriMesh, rel_tol: f64) -> Vec<u32> {
    (0..mesh.n_faces())
        .into_par_iter()
        .filter(|&f| {
            let [a, b, c] = mesh.triangle(f);
            let (u, v, w) = (b - a, c - a, c - b);
            let l2 = u.norm_squared().max(v.norm_squared()).max(w.norm_squared());
            u.cross(&v).norm() <= rel_tol * l2
        })
        .map(|f| f as u32)
        .collect()
}
