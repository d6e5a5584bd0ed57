//! The intrinsic Delaunay cotangent Laplacian.
//!
//! Edges are flipped on intrinsic edge lengths (the surface metric is unchanged; only the
//! triangulation of it changes) until every interior edge is Delaunay, `cot α + cot β ≥ 0`
//! (Bobenko and Springborn 2007; Fisher et al. 2007). The cotangent Laplacian of that
//! triangulation has non-negative weights on every interior edge, hence a maximum principle on
//! closed meshes, even on the needles of real scans.
//!
//! Boundaries are handled as `robust_laplacian` (Sharp and Crane 2020) does: on a mesh with
//! boundary the flips run on its tufted cover, two copies of the mesh with opposite orientations
//! glued along the boundary edges, so that a boundary edge opposite an obtuse angle can be
//! flipped too (towards the mirrored apex); the result is half the cover's Laplacian and mass.
//! Closed meshes are flipped on one sheet (the cover would be two identical, disjoint copies).
//! This equals `robust_laplacian.mesh_laplacian(V, F, mollify_factor=0)` on edge-manifold,
//! oriented meshes up to the sign (theirs is positive semi-definite); libigl's
//! `intrinsic_delaunay_cotmatrix` keeps boundary edges unflipped and differs there.
//!
//! Requirements: edge-manifold (every edge has one or two faces) and consistently oriented
//! input, else [`OperatorsError::NotEdgeManifold`] / [`OperatorsError::InconsistentOrientation`]
//! (`robust_laplacian` handles those with a tufted cover, not implemented here). Zero-length
//! edges are rejected as degenerate faces; zero-area faces with positive edge lengths are flipped
//! away when possible, and an error names any that survive.

use meridian_mesh_core::TriMesh;
use rayon::prelude::*;

use crate::error::{OperatorsError, Result};
use crate::pattern::{SparseMatrix, VertexPattern};

/// An edge is flipped when its weight `½(cot α + cot β)` is below minus this (geometry-central's
/// and `robust_laplacian`'s threshold): near-ties (nearly cocircular quads, e.g. a regular grid
/// whose coordinates were rounded to a few decimals) are left alone, so the result does not
/// depend on rounding there. Weights may thus be as negative as `−1e-6`.
const DELAUNAY_TOLERANCE: f64 = 1e-6;

/// No side marker for boundary edges.
const NONE: u32 = u32::MAX;

/// The intrinsic Delaunay triangulation's Laplacian and lumped mass.
#[derive(Clone, Debug)]
pub struct IntrinsicDelaunay {
    /// The cotangent Laplacian (libigl sign: negative semi-definite, off-diagonals `≥ 0`).
    pub laplacian: SparseMatrix,
    /// Barycentric lumped mass of the intrinsic triangles (a third of incident intrinsic areas).
    pub mass: Vec<f64>,
    /// Number of edge flips performed (on both sheets of the tufted cover for a mesh with
    /// boundary).
    pub n_flips: usize,
    /// The intrinsic triangles (vertex indices; may differ from the input faces). For a mesh
    /// with boundary, the `2F` triangles of the tufted cover (see the module docs).
    pub faces: Vec<[u32; 3]>,
    /// Intrinsic lengths, `[f][k]` opposite corner `k`.
    pub lengths: Vec<[f64; 3]>,
    /// Interior edges of the result whose weight `½(cot α + cot β)` lies in
    /// `[−1e-6, 1e-6]`: nearly cocircular quads, where the flip tolerance and the flip order
    /// decide which diagonal stays. Another implementation (another edge order) may keep the
    /// other diagonal: its Laplacian then differs by about the tolerance and its barycentric mass
    /// by the two diagonals' area split. Zero means the triangulation is unambiguous.
    pub near_ties: usize,
}

/// Signed area times four and corner cotangents from three edge lengths (`l[k]` opposite corner
/// `k`), by Kahan's stable Heron formula. `None` when the lengths give no positive area.
#[inline]
fn cotangents_from_lengths(l: [f64; 3]) -> Option<([f64; 3], f64)> {
    let mut s = l;
    s.sort_by(|a, b| b.total_cmp(a));
    let [a, b, c] = s;
    let q = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
    if !(q > 0.0) {
        return None;
    }
    let four_area = q.sqrt();
    let sq = [l[0] * l[0], l[1] * l[1], l[2] * l[2]];
    let cot = |k: usize| (sq[(k + 1) % 3] + sq[(k + 2) % 3] - sq[k]) / four_area;
    Some(([cot(0), cot(1), cot(2)], four_area))
}

/// Cotangent of corner `k` of a triangle with lengths `l`, `-inf` for a flat triangle whose
/// angle there is π (so that its opposite edge gets flipped), `+inf` for a zero angle.
#[inline]
fn corner_cot(l: [f64; 3], k: usize) -> f64 {
    match cotangents_from_lengths(l) {
        Some((c, _)) => c[k],
        None => {
            let num = l[(k + 1) % 3].powi(2) + l[(k + 2) % 3].powi(2) - l[k].powi(2);
            if num < 0.0 { f64::NEG_INFINITY } else { f64::INFINITY }
        }
    }
}

struct Triangulation {
    faces: Vec<[u32; 3]>,
    lengths: Vec<[f64; 3]>,
    face_edges: Vec<[u32; 3]>,
    /// Packed `3f + k` sides of every edge; the second is [`NONE`] on the boundary.
    sides: Vec<[u32; 2]>,
    /// Whether this is the tufted cover (two sheets: weights and areas count twice).
    cover: bool,
}

impl Triangulation {
    fn new(mesh: &TriMesh) -> Result<Self> {
        let edges = mesh.edges();
        let faces = mesh.faces().to_vec();
        let non_manifold: Vec<[u32; 2]> =
            edges.non_manifold().map(|e| edges.vertices()[e]).collect();
        if !non_manifold.is_empty() {
            return Err(OperatorsError::NotEdgeManifold { edges: non_manifold });
        }
        let fe = edges.face_edges().to_vec();
        let mut sides = vec![[NONE; 2]; edges.len()];
        for (f, t) in fe.iter().enumerate() {
            for (k, &e) in t.iter().enumerate() {
                let s = &mut sides[e as usize];
                let slot = if s[0] == NONE { 0 } else { 1 };
                s[slot] = (3 * f + k) as u32;
            }
        }
        let flipped: Vec<[u32; 2]> = (0..edges.len())
            .filter(|&e| {
                let [s0, s1] = sides[e];
                s1 != NONE && {
                    let (f0, k0) = (s0 as usize / 3, s0 as usize % 3);
                    let (f1, k1) = (s1 as usize / 3, s1 as usize % 3);
                    edges.sign_in_face(&faces, f0, k0) == edges.sign_in_face(&faces, f1, k1)
                }
            })
            .map(|e| edges.vertices()[e])
            .collect();
        if !flipped.is_empty() {
            return Err(OperatorsError::InconsistentOrientation { edges: flipped });
        }
        let pos = mesh.positions();
        let lengths: Vec<[f64; 3]> = faces
            .par_iter()
            .map(|t| {
                let p = |k: usize| pos[t[k] as usize];
                [(p(2) - p(1)).norm(), (p(0) - p(2)).norm(), (p(1) - p(0)).norm()]
            })
            .collect();
        let zero: Vec<usize> = lengths
            .iter()
            .enumerate()
            .filter(|(_, l)| l.iter().any(|&x| !(x > 0.0)))
            .map(|(f, _)| f)
            .collect();
        if !zero.is_empty() {
            return Err(OperatorsError::DegenerateFaces { faces: zero });
        }
        let mut tri = Self { faces, lengths, face_edges: fe, sides, cover: false };
        if tri.sides.iter().any(|s| s[1] == NONE) {
            tri.make_tufted_cover();
        }
        Ok(tri)
    }

    /// Appends a reversed copy of every face; interior edges get a copy of their own on the back
    /// sheet, boundary edges glue a face to its own mirror image.
    fn make_tufted_cover(&mut self) {
        let nf = self.faces.len();
        let ne = self.sides.len();
        // Back copy of each edge: a new edge for interior ones, the edge itself on the boundary.
        let mut back = vec![0u32; ne];
        let mut next = ne as u32;
        for (e, s) in self.sides.iter().enumerate() {
            if s[1] == NONE {
                back[e] = e as u32;
            } else {
                back[e] = next;
                next += 1;
            }
        }
        self.cover = true;
        self.sides.resize(next as usize, [NONE; 2]);
        let pack = |f: usize, k: usize| (3 * f + k) as u32;
        for f in 0..nf {
            let [a, b, c] = self.faces[f];
            let [l0, l1, l2] = self.lengths[f];
            let [e0, e1, e2] = self.face_edges[f];
            // [a, c, b]: corner 0 keeps its opposite edge, corners 1 and 2 swap theirs.
            let fe = [back[e0 as usize], back[e2 as usize], back[e1 as usize]];
            let g = nf + f;
            self.faces.push([a, c, b]);
            self.lengths.push([l0, l2, l1]);
            self.face_edges.push(fe);
            for (k, &e) in fe.iter().enumerate() {
                let s = &mut self.sides[e as usize];
                let slot = if s[0] == NONE { 0 } else { 1 };
                s[slot] = pack(g, k);
            }
        }
    }

    fn cot_sum(&self, e: usize) -> f64 {
        let [s0, s1] = self.sides[e];
        let c = |s: u32| corner_cot(self.lengths[s as usize / 3], s as usize % 3);
        c(s0) + c(s1)
    }

    fn replace_side(&mut self, e: u32, old: u32, new: u32) {
        let s = &mut self.sides[e as usize];
        if s[0] == old {
            s[0] = new;
        } else {
            s[1] = new;
        }
    }

    /// Flips interior edge `e`; returns the four edges of the quad.
    fn flip(&mut self, e: usize) -> [u32; 4] {
        let [s0, s1] = self.sides[e];
        let (f1, c1) = (s0 as usize / 3, s0 as usize % 3);
        let (f2, c2) = (s1 as usize / 3, s1 as usize % 3);
        let (n1, p1) = ((c1 + 1) % 3, (c1 + 2) % 3);
        let (n2, p2) = ((c2 + 1) % 3, (c2 + 2) % 3);
        let v4 = self.faces[f1][c1];
        let v1 = self.faces[f1][n1];
        let v2 = self.faces[f1][p1];
        let v3 = self.faces[f2][c2];
        let le = self.lengths[f1][c1];
        let a = self.lengths[f1][n1]; // |v2 v4|
        let b = self.lengths[f1][p1]; // |v4 v1|
        let c = self.lengths[f2][n2]; // |v1 v3|
        let d = self.lengths[f2][p2]; // |v3 v2|
        let (e24, e41) = (self.face_edges[f1][n1], self.face_edges[f1][p1]);
        let (e13, e32) = (self.face_edges[f2][n2], self.face_edges[f2][p2]);
        // Unfold the quad in the plane: v1 at the origin, v2 on the +x axis, v4 above, v3 below.
        let x4 = (le * le + b * b - a * a) / (2.0 * le);
        let y4 = (b * b - x4 * x4).max(0.0).sqrt();
        let x3 = (le * le + c * c - d * d) / (2.0 * le);
        let y3 = -(c * c - x3 * x3).max(0.0).sqrt();
        let f = ((x4 - x3).powi(2) + (y4 - y3).powi(2)).sqrt();
        // New faces [v1, v3, v4] and [v2, v4, v3] (libigl's flip_edge order).
        self.faces[f1] = [v1, v3, v4];
        self.faces[f2] = [v2, v4, v3];
        self.lengths[f1] = [f, b, c];
        self.lengths[f2] = [f, d, a];
        self.face_edges[f1] = [e as u32, e41, e13];
        self.face_edges[f2] = [e as u32, e32, e24];
        let pack = |f: usize, k: usize| (3 * f + k) as u32;
        self.sides[e] = [pack(f1, 0), pack(f2, 0)];
        self.replace_side(e41, pack(f1, p1), pack(f1, 1));
        self.replace_side(e13, pack(f2, n2), pack(f1, 2));
        self.replace_side(e32, pack(f2, p2), pack(f2, 1));
        self.replace_side(e24, pack(f1, n1), pack(f2, 2));
        [e24, e41, e13, e32]
    }

    fn make_delaunay(&mut self) -> Result<usize> {
        let n_edges = self.sides.len();
        // First in, first out from edge order, as geometry-central: near-ties inside the
        // tolerance can then resolve the same way.
        let mut stack: std::collections::VecDeque<u32> = (0..n_edges as u32).collect();
        let mut queued = vec![true; n_edges];
        let mut flips = 0usize;
        // Flip algorithms terminate in exact arithmetic; this guard turns a rounding cycle into
        // an error instead of a hang.
        let max_flips = 100 * n_edges + 1000;
        while let Some(e) = stack.pop_front() {
            let e = e as usize;
            queued[e] = false;
            let [s0, s1] = self.sides[e];
            // Boundary edges (none in a cover) and edges with both sides in one face cannot be
            // flipped.
            if s1 == NONE || s0 / 3 == s1 / 3 {
                continue;
            }
            if 0.5 * self.cot_sum(e) < -DELAUNAY_TOLERANCE {
                for q in self.flip(e) {
                    if !queued[q as usize] {
                        queued[q as usize] = true;
                        stack.push_back(q);
                    }
                }
                flips += 1;
                if flips > max_flips {
                    return Err(OperatorsError::NoConvergence {
                        what: "intrinsic Delaunay edge flipping",
                        iterations: flips,
                    });
                }
            }
        }
        Ok(flips)
    }
}

/// The intrinsic Delaunay cotangent Laplacian (libigl sign), with the intrinsic lumped mass.
///
/// ```
/// use meridian_operators::laplacian::intrinsic_delaunay_laplacian;
/// let torus = meridian_mesh_core::shapes::torus(1.0, 0.3, 24, 12)?;
/// let idt = intrinsic_delaunay_laplacian(&torus)?;
/// let l = idt.laplacian.to_dense();
/// // Exact ties (cocircular quads of the regular grid) stay at ±1e-17, not flipped.
/// assert!((0..l.nrows()).all(|i| (0..l.ncols()).all(|j| i == j || l[(i, j)] >= -1e-12)));
/// # Ok::<(), meridian_operators::OperatorsError>(())
/// ```
///
/// # Errors
/// [`OperatorsError::NotEdgeManifold`], [`OperatorsError::InconsistentOrientation`],
/// [`OperatorsError::DegenerateFaces`] (zero-length edges, or zero-area faces left after
/// flipping), [`OperatorsError::NoConvergence`] (a rounding cycle; not observed).
pub fn intrinsic_delaunay_laplacian(mesh: &TriMesh) -> Result<IntrinsicDelaunay> {
    let mut tri = Triangulation::new(mesh)?;
    let n_flips = tri.make_delaunay()?;
    let n = mesh.n_vertices();

    let per_face: Vec<Option<([f64; 3], f64)>> =
        tri.lengths.par_iter().map(|&l| cotangents_from_lengths(l)).collect();
    let bad: Vec<usize> =
        per_face.iter().enumerate().filter(|(_, c)| c.is_none()).map(|(f, _)| f).collect();
    if !bad.is_empty() {
        return Err(OperatorsError::DegenerateFaces { faces: bad });
    }
    let per_face: Vec<([f64; 3], f64)> = per_face.into_iter().flatten().collect();
    let near_ties = (0..tri.sides.len())
        .into_par_iter()
        .filter(|&e| {
            let [s0, s1] = tri.sides[e];
            s1 != NONE && s0 / 3 != s1 / 3 && (0.5 * tri.cot_sum(e)).abs() <= DELAUNAY_TOLERANCE
        })
        .count();

    // Vertex pairs of the intrinsic edges; flips can create an edge between vertices that were
    // not adjacent, or a second edge between the same two vertices, or even a loop (whose
    // contributions cancel in the row sum, so it is dropped).
    let pair = |e: usize| {
        let s = tri.sides[e][0] as usize;
        let (f, k) = (s / 3, s % 3);
        let (a, b) = (tri.faces[f][(k + 1) % 3], tri.faces[f][(k + 2) % 3]);
        if a < b { [a, b] } else { [b, a] }
    };
    let n_edges = tri.sides.len();
    let pairs: Vec<[u32; 2]> = (0..n_edges).into_par_iter().map(pair).collect();
    let mut unique: Vec<[u32; 2]> = pairs.iter().copied().filter(|p| p[0] != p[1]).collect();
    unique.par_sort_unstable();
    unique.dedup();
    // Half cotangents; a quarter on the cover, whose two sheets both count.
    let half = if tri.cover { 0.25 } else { 0.5 };
    let weight: Vec<f64> = (0..n_edges)
        .into_par_iter()
        .map(|e| {
            tri.sides[e]
                .iter()
                .filter(|&&s| s != NONE)
                .map(|&s| half * per_face[s as usize / 3].0[s as usize % 3])
                .sum()
        })
        .collect();
    let mut off = vec![0.0; unique.len()];
    // Sequential in edge order: deterministic sums for parallel edges.
    for e in 0..n_edges {
        let p = pairs[e];
        if p[0] != p[1]
            && let Ok(u) = unique.binary_search(&p)
        {
            off[u] += weight[e];
        }
    }
    let pattern = VertexPattern::new(n, &unique)?;
    let laplacian = pattern.assemble_zero_row_sums(&off);

    let mut mass = vec![0.0; n];
    let third = if tri.cover { 1.0 / 24.0 } else { 1.0 / 12.0 };
    for (t, (_, four_area)) in tri.faces.iter().zip(&per_face) {
        for &v in t {
            mass[v as usize] += four_area * third;
        }
    }
    Ok(IntrinsicDelaunay {
        laplacian,
        mass,
        n_flips,
        faces: tri.faces,
        lengths: tri.lengths,
        near_ties,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use meridian_mesh_core::nalgebra::Point3;

    /// A planar quad split along its long diagonal: the flip must pick the short one.
    #[test]
    fn flips_a_non_delaunay_quad() {
        let m = TriMesh::new(
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, -0.2, 0.0),
                Point3::new(2.0, 0.0, 0.0),
                Point3::new(1.0, 0.2, 0.0),
            ],
            vec![[0, 1, 2], [0, 2, 3]],
        )
        .unwrap();
        let idt = intrinsic_delaunay_laplacian(&m).unwrap();
        // One flip on each sheet of the tufted cover (the quad has a boundary).
        assert_eq!(idt.n_flips, 2);
        let l = idt.laplacian.to_dense();
        assert_eq!(l[(0, 2)], 0.0);
        assert!(l[(1, 3)] > 0.0);
        for i in 0..4 {
            for j in 0..4 {
                assert!(i == j || l[(i, j)] >= 0.0);
            }
        }
        let area: f64 = idt.mass.iter().sum();
        assert!((area - 0.4).abs() < 1e-14);
    }

    #[test]
    fn rejects_non_manifold_and_misoriented() {
        let p = vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
            Point3::new(0.0, -1.0, 0.0),
            Point3::new(0.0, 0.0, 1.0),
        ];
        let m = TriMesh::new(p.clone(), vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]]).unwrap();
        assert!(matches!(
            intrinsic_delaunay_laplacian(&m),
            Err(OperatorsError::NotEdgeManifold { .. })
        ));
        let m = TriMesh::new(p, vec![[0, 1, 2], [0, 1, 3]]).unwrap();
        assert!(matches!(
            intrinsic_delaunay_laplacian(&m),
            Err(OperatorsError::InconsistentOrientation { .. })
        ));
    }
}
