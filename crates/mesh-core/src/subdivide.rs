//! Subdivision: midpoint and Loop 1 → 4 refinement (same connectivity, different positions).

use nalgebra::{Point3, Vector3};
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
    let faces = split_faces(mesh);
    let attributes = subdivide_attributes(mesh.attributes(), edges.vertices());
    TriMesh::with_attributes(positions, faces, attributes)
}

/// The 1 → 4 split of every face, with edge vertex `V + e`.
fn split_faces(mesh: &TriMesh) -> Vec<[u32; 3]> {
    let edges = mesh.edges();
    let nv = mesh.n_vertices();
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
    faces
}

/// Loop subdivision (Loop 1987): the connectivity of [`midpoint`], with smoothed positions.
///
/// - Edge vertex of an interior edge `ab` with opposite vertices `c, d`: `⅜(a + b) + ⅛(c + d)`;
///   of a boundary or non-manifold edge: the midpoint.
/// - Old interior vertex of valence n: `(1 − nβ) v + β Σ neighbours` with Loop's
///   `β = (⅝ − (⅜ + ¼ cos 2π/n)²) / n`; old boundary vertex: `¾ v + ⅛ (b₁ + b₂)` from its two
///   boundary neighbours (so boundary curves are refined as cubic B-splines, independently of the
///   interior).
/// - Vertices on non-manifold edges, pinched vertices and unreferenced vertices stay in place.
///
/// Attributes are carried as in [`midpoint`] (averaged, not smoothed). Numbering as
/// [`midpoint`].
///
/// ```
/// use meridian_mesh_core::{geometry::signed_volume, shapes::icosphere, subdivide::loop_subdivide};
/// let s = icosphere(1)?;
/// let l = loop_subdivide(&s)?;
/// assert_eq!(l.n_faces(), 4 * s.n_faces());
/// // Loop shrinks a convex polyhedron.
/// assert!(signed_volume(&l) < signed_volume(&s));
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// [`MeshError::TooManyVertices`] when V + E exceeds `u32` indices.
pub fn loop_subdivide(mesh: &TriMesh) -> Result<TriMesh> {
    let edges = mesh.edges();
    let nv = mesh.n_vertices();
    if nv + edges.len() > u32::MAX as usize {
        return Err(MeshError::TooManyVertices { n: nv + edges.len() });
    }
    let p = mesh.positions();
    let faces = mesh.faces();
    let vf = mesh.vertex_faces();
    let mut pinched = vec![false; nv];
    for &v in mesh.topology().non_manifold_vertices() {
        pinched[v as usize] = true;
    }
    let old: Vec<Point3<f64>> = (0..nv)
        .into_par_iter()
        .map(|v| {
            let corners = vf.corners_of(v);
            if corners.is_empty() || pinched[v] {
                return p[v];
            }
            let mut ring = Vector3::zeros();
            let mut boundary = Vector3::zeros();
            let mut n_boundary = 0;
            for &c in corners {
                let (f, k) = (c as usize / 3, c as usize % 3);
                let fe = edges.face_edges()[f];
                let t = faces[f];
                for (e, w) in [(fe[(k + 2) % 3], t[(k + 1) % 3]), (fe[(k + 1) % 3], t[(k + 2) % 3])]
                {
                    let q = p[w as usize].coords;
                    ring += q;
                    match edges.valence(e as usize) {
                        1 => {
                            boundary += q;
                            n_boundary += 1;
                        }
                        2 => {}
                        _ => return p[v],
                    }
                }
            }
            match n_boundary {
                // Each interior neighbour was seen from its two faces.
                0 => {
                    let n = corners.len() as f64;
                    let x = 0.375 + 0.25 * (std::f64::consts::TAU / n).cos();
                    let beta = (0.625 - x * x) / n;
                    Point3::from(p[v].coords * (1.0 - n * beta) + ring * (0.5 * beta))
                }
                2 => Point3::from(p[v].coords * 0.75 + boundary * 0.125),
                _ => p[v],
            }
        })
        .collect();
    let mut positions = old;
    positions.par_extend((0..edges.len()).into_par_iter().map(|e| {
        let [a, b] = edges.vertices()[e];
        let (pa, pb) = (p[a as usize].coords, p[b as usize].coords);
        if edges.valence(e) == 2 {
            let opposite: Vector3<f64> =
                edges.corners_of(e).map(|(f, k)| p[faces[f][k] as usize].coords).sum();
            Point3::from((pa + pb) * 0.375 + opposite * 0.125)
        } else {
            Point3::from((pa + pb) * 0.5)
        }
    }));
    let attributes = subdivide_attributes(mesh.attributes(), edges.vertices());
    TriMesh::with_attributes(positions, split_faces(mesh), attributes)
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
