//! The Crouzeix–Raviart (non-conforming, edge-midpoint) Laplacian and mass of a triangle mesh
//! (libigl's `crouzeix_raviart_cotmatrix` / `crouzeix_raviart_massmatrix`).
//!
//! The unknowns live at the edge midpoints (numbered as [`meridian_mesh_core::Edges`]). On a
//! triangle the Crouzeix–Raviart basis function of the edge opposite corner `i` is `1 − 2λᵢ`,
//! so its stiffness is four times the linear one: the off-diagonal entry between the edges
//! opposite corners `i` and `j` is `4 · ½ cot θₖ` (`k` the third corner), summed over the
//! faces. The sign is this crate's (negative semi-definite, rows summing to zero); libigl's
//! `crouzeix_raviart_cotmatrix` returns the positive semi-definite negation. Why it is here:
//! its discrete Laplacian of a linear function vanishes at every interior edge of a flat
//! mesh, which gives libigl's `biharmonic_coordinates` their linear precision.

use faer::sparse::Triplet;
use meridian_mesh_core::TriMesh;
use meridian_mesh_core::geometry::face_areas;

use super::cotan::{Degenerate, corner_cotangents};
use crate::dec::from_triplets;
use crate::error::Result;
use crate::pattern::SparseMatrix;

/// The `E × E` Crouzeix–Raviart Laplacian (edges of [`TriMesh::edges`]), negative
/// semi-definite. Non-manifold edges sum every incident face.
///
/// ```
/// use meridian_operators::laplacian::crouzeix_raviart_laplacian;
/// let disk = meridian_mesh_core::shapes::disk(1.0, 4, 16)?;
/// let l = crouzeix_raviart_laplacian(&disk)?;
/// assert_eq!(l.nrows(), disk.edges().len());
/// // Constants are in the kernel.
/// let ones = faer::Mat::<f64>::from_fn(l.ncols(), 1, |_, _| 1.0);
/// assert!((&l * &ones).col(0).iter().all(|v| v.abs() < 1e-12));
/// # Ok::<(), meridian_operators::OperatorsError>(())
/// ```
///
/// # Errors
/// [`crate::OperatorsError::DegenerateFaces`] when a face has (numerically) zero area.
pub fn crouzeix_raviart_laplacian(mesh: &TriMesh) -> Result<SparseMatrix> {
    let cots = corner_cotangents(mesh, Degenerate::Error)?;
    let fe = mesh.edges().face_edges();
    let mut t = Vec::with_capacity(12 * fe.len());
    for (edges, cot) in fe.iter().zip(&cots) {
        for (k, c) in cot.iter().enumerate() {
            // The pair of edges opposite corners i and j meets at corner k.
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            let w = 2.0 * c;
            let (ei, ej) = (edges[i], edges[j]);
            t.push(Triplet::new(ei, ej, w));
            t.push(Triplet::new(ej, ei, w));
            t.push(Triplet::new(ei, ei, -w));
            t.push(Triplet::new(ej, ej, -w));
        }
    }
    let n = mesh.edges().len();
    from_triplets(n, n, &t)
}

/// The lumped Crouzeix–Raviart mass of every edge: a third of the area of each incident face
/// (the integral of its basis function). libigl's `crouzeix_raviart_massmatrix` gives each
/// edge the whole face area, three times this; the factor cancels wherever it is used as a
/// metric of an energy's minimiser.
///
/// ```
/// let s = meridian_mesh_core::shapes::icosphere(2)?;
/// let m = meridian_operators::laplacian::crouzeix_raviart_mass(&s);
/// let total: f64 = m.iter().sum();
/// let area = meridian_mesh_core::geometry::total_area(&s);
/// assert!((total - area).abs() < 1e-12 * area);
/// # Ok::<(), meridian_operators::OperatorsError>(())
/// ```
pub fn crouzeix_raviart_mass(mesh: &TriMesh) -> Vec<f64> {
    let areas = face_areas(mesh);
    let mut m = vec![0.0; mesh.edges().len()];
    for (edges, a) in mesh.edges().face_edges().iter().zip(&areas) {
        for &e in edges {
            m[e as usize] += a / 3.0;
        }
    }
    m
}

/// The `E × V` midpoint averaging: `(A u)_e = ½(u_a + u_b)` for edge `e = [a, b]` (libigl's
/// facet–vertex incidence divided by the degrees); its transpose when `transposed`.
///
/// # Errors
/// [`crate::OperatorsError::Resource`] if assembly runs out of memory.
pub fn edge_midpoint_average(mesh: &TriMesh, transposed: bool) -> Result<SparseMatrix> {
    let ev = mesh.edges().vertices();
    let mut t = Vec::with_capacity(2 * ev.len());
    for (e, ab) in ev.iter().enumerate() {
        for &v in ab {
            let (r, c) = if transposed { (v, e as u32) } else { (e as u32, v) };
            t.push(Triplet::new(r, c, 0.5));
        }
    }
    let (ne, nv) = (ev.len(), mesh.n_vertices());
    if transposed { from_triplets(nv, ne, &t) } else { from_triplets(ne, nv, &t) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;
    use meridian_mesh_core::shapes;

    /// On a flat mesh the Laplacian of the midpoint values of a linear function vanishes at
    /// every interior edge (linear precision), and the matrix is symmetric.
    #[test]
    fn linear_precision_on_flat_interior_edges() {
        let disk = shapes::disk(1.0, 6, 24).unwrap();
        let l = crouzeix_raviart_laplacian(&disk).unwrap();
        let avg = edge_midpoint_average(&disk, false).unwrap();
        let f = Mat::<f64>::from_fn(disk.n_vertices(), 1, |v, _| {
            let p = disk.positions()[v];
            0.3 + 2.0 * p.x - 1.5 * p.y
        });
        let lf = &l * (&avg * &f);
        let edges = disk.edges();
        let mut interior = 0;
        for e in 0..edges.len() {
            if edges.valence(e) == 2 {
                interior += 1;
                assert!(lf[(e, 0)].abs() < 1e-12, "edge {e}: {}", lf[(e, 0)]);
            }
        }
        assert!(interior > 100);
        let d = l.to_dense();
        assert!((&d - d.transpose()).norm_max() < 1e-14 * d.norm_max());
        // Negative semi-definite: xᵀLx ≤ 0 for a few vectors.
        for s in 0..3 {
            let x = Mat::<f64>::from_fn(l.ncols(), 1, |i, _| ((i * 7 + s * 13) % 11) as f64 - 5.0);
            assert!((x.transpose() * (&l * &x))[(0, 0)] <= 0.0);
        }
    }
}
