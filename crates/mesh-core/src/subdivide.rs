//! Subdivision: midpoint 1 → 4 refinement.

use rayon::prelude::*;

use crate::error::{MeshError, Result};
use crate::mesh::{TriMesh, VertexAttributes};

/// Midpoint ("1 → 4") subdivision: a new vertex at the midpoint of every edge, each face split
/// into four (three corner triangles and the middle one), orientation kept.
///
/// Numbering: old vertices keep their indices; the vertex of edge `e` (in
/// [`crate::TriMesh::edges`] order) is `V + e`; face `f` becomes faces `4f .. 4f + 4`. So V' = V +
/// E, F' = 4F, E' = 2E + 3F and χ is unchanged. Attributes are carried along: midpoints average
/// the two endpoints (normals renormalised).
///
/// ```
/// let s = meridian_mesh_core::shapes::icosphere(1)?;
/// let t = meridian_mesh_core::subdivide::midpoint(&s)?;
/// assert_eq!(t.n_faces(), 4 * s.n_faces());
/// assert_eq!(t.topology().euler_characteristic(), 2);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// [`MeshError::TooManyVertices`] when V + E exceeds `u32` indices.
pub fn midpoint(mesh: &TriMesh) -> Result<TriMesh> {
    let edges = mesh.edges();
    let nv = mesh.n_vertices();
    if nv + edges.len() > u32::MAX as usize {
        return Err(MeshError::TooManyVertices { n: nv + edges.len() });
    }
    let p = mesh.positions();
    let mut positions = Vec::with_capacity(nv + edges.len());
    positions.extend_from_slice(p);
    positions.par_extend(
        edges.vertices().par_iter().map(|&[a, b]| nalgebra::center(&p[a as usize], &p[b as usize])),
    );
    let mut faces = vec![[0u32; 3]; 4 * mesh.n_faces()];
    let base = nv as u32;
    faces
        .par_chunks_mut(4)
        .zip(mesh.faces().par_iter().zip(edges.face_edges().par_iter()))
        .for_each(|(out, (&[a, b, c], fe))| {
            // fe[k] is opposite corner k: bc = fe[0], ca = fe[1], ab = fe[2].
            let (bc, ca, ab) = (base + fe[0], base + fe[1], base + fe[2]);
            out.copy_from_slice(&[[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        });
    let attributes = subdivide_attributes(mesh.attributes(), edges.vertices());
    TriMesh::with_attributes(positions, faces, attributes)
}

fn extend_mid<T: Copy + Send + Sync>(
    v: &[T],
    edges: &[[u32; 2]],
    mid: impl Fn(T, T) -> T + Sync,
) -> Vec<T> {
    let mut out = Vec::with_capacity(v.len() + edges.len());
    out.extend_from_slice(v);
    out.par_extend(edges.par_iter().map(|&[a, b]| mid(v[a as usize], v[b as usize])));
    out
}

fn subdivide_attributes(attrs: &VertexAttributes, edges: &[[u32; 2]]) -> VertexAttributes {
    VertexAttributes {
        normals: attrs.normals.as_deref().map(|n| {
            extend_mid(n, edges, |a, b| {
                let m = a + b;
                let len = m.norm();
                if len > 0.0 { m / len } else { m }
            })
        }),
        uvs: attrs
            .uvs
            .as_deref()
            .map(|uv| extend_mid(uv, edges, |a, b| [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])])),
        colors: attrs
            .colors
            .as_deref()
            .map(|c| extend_mid(c, edges, |a, b| std::array::from_fn(|i| 0.5 * (a[i] + b[i])))),
    }
}

/// Applies [`midpoint`] `levels` times.
///
/// # Errors
/// As [`midpoint`].
pub fn midpoint_n(mesh: &TriMesh, levels: u32) -> Result<TriMesh> {
    let mut m = mesh.clone();
    for _ in 0..levels {
        m = midpoint(&m)?;
    }
    Ok(m)
}
