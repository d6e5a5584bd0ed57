//! Mass matrices: barycentric, Voronoi (mixed) and the full Galerkin mass.
//!
//! - [`MassKind::Barycentric`]: `M_ii` = a third of the areas of the faces around `i` (libigl
//!   `MASSMATRIX_TYPE_BARYCENTRIC`, potpourri3d `vertex_areas`, gpytoolbox `dec_h0`).
//! - [`MassKind::Voronoi`]: the mixed Voronoi area of Meyer, Desbrun, Schröder and Barr 2003
//!   (libigl `MASSMATRIX_TYPE_VORONOI`, its default for triangles): each non-obtuse face gives
//!   its corners their circumcentric Voronoi areas `(|e_j|² cot θ_j + |e_k|² cot θ_k)/8`; an
//!   obtuse face gives half its area to the obtuse corner and a quarter to each other one.
//! - [`full_mass_matrix`]: the consistent P1 Galerkin mass, `A/6` on the diagonal and `A/12` per
//!   edge for every face.
//!
//! All three sum to the total area. They are defined on any mesh (non-manifold included); a
//! zero-area face contributes zero, so no degenerate check is needed here.

use meridian_mesh_core::TriMesh;
use rayon::prelude::*;

use crate::error::Result;
use crate::pattern::{SparseMatrix, VertexPattern};

/// Lumped (diagonal) mass types.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MassKind {
    /// A third of the incident face areas.
    Barycentric,
    /// Mixed Voronoi areas (Meyer et al. 2003), libigl's default.
    #[default]
    Voronoi,
}

/// Per-corner areas `[f][k]` of every face under `kind`.
fn corner_areas(mesh: &TriMesh, kind: MassKind) -> Vec<[f64; 3]> {
    let pos = mesh.positions();
    mesh.faces()
        .par_iter()
        .map(|t| {
            let p = [pos[t[0] as usize], pos[t[1] as usize], pos[t[2] as usize]];
            let e = [p[2] - p[1], p[0] - p[2], p[1] - p[0]];
            let area = 0.5 * e[1].cross(&e[2]).norm();
            match kind {
                MassKind::Barycentric => [area / 3.0; 3],
                MassKind::Voronoi => voronoi_corners(&e, area),
            }
        })
        .collect()
}

/// Mixed Voronoi corner areas of one face with edges `e[k]` opposite corner `k`.
fn voronoi_corners(e: &[meridian_mesh_core::nalgebra::Vector3<f64>; 3], area: f64) -> [f64; 3] {
    let sq = [e[0].norm_squared(), e[1].norm_squared(), e[2].norm_squared()];
    // Corner k is obtuse when |e_k|² > |e_{k+1}|² + |e_{k+2}|² (its cosine is negative).
    for k in 0..3 {
        if sq[k] > sq[(k + 1) % 3] + sq[(k + 2) % 3] {
            let mut out = [0.25 * area; 3];
            out[k] = 0.5 * area;
            return out;
        }
    }
    if !(area > 0.0) {
        return [0.0; 3];
    }
    // cot θ_k = (−e_{k+1}·e_{k+2})/(2A); corner k gets the two half-edge kites next to it.
    let cot = |k: usize| -e[(k + 1) % 3].dot(&e[(k + 2) % 3]) / (2.0 * area);
    let c = [cot(0), cot(1), cot(2)];
    let kite = |k: usize| {
        let (j, l) = ((k + 1) % 3, (k + 2) % 3);
        // Edge e_l (opposite l) touches corner k; its kite uses the angle at l, and likewise e_j.
        (sq[l] * c[l] + sq[j] * c[j]) / 8.0
    };
    [kite(0), kite(1), kite(2)]
}

/// Lumped vertex areas (the diagonal of the mass matrix), summed in face order; zero for
/// unreferenced vertices.
///
/// ```
/// use meridian_operators::mass::{vertex_areas, MassKind};
/// let s = meridian_mesh_core::shapes::icosphere(2)?;
/// let total: f64 = vertex_areas(&s, MassKind::Voronoi).iter().sum();
/// assert!((total - meridian_mesh_core::geometry::total_area(&s)).abs() < 1e-12);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
pub fn vertex_areas(mesh: &TriMesh, kind: MassKind) -> Vec<f64> {
    let corners = corner_areas(mesh, kind);
    let mut m = vec![0.0; mesh.n_vertices()];
    for (t, a) in mesh.faces().iter().zip(&corners) {
        for k in 0..3 {
            m[t[k] as usize] += a[k];
        }
    }
    m
}

/// The diagonal mass matrix of [`vertex_areas`].
///
/// # Errors
/// [`crate::OperatorsError::TooLarge`] beyond `u32` indices.
pub fn mass_matrix(mesh: &TriMesh, kind: MassKind) -> Result<SparseMatrix> {
    Ok(diagonal(&vertex_areas(mesh, kind)))
}

/// A diagonal sparse matrix.
pub fn diagonal(d: &[f64]) -> SparseMatrix {
    let n = d.len();
    let symbolic = faer::sparse::SymbolicSparseColMat::new_checked(
        n,
        n,
        (0..=n as u32).collect(),
        None,
        (0..n as u32).collect(),
    );
    faer::sparse::SparseColMat::new(symbolic, d.to_vec())
}

/// The full (consistent) Galerkin mass matrix on the Laplacian's pattern: `∫ φ_i φ_j`.
///
/// # Errors
/// [`crate::OperatorsError::TooLarge`] beyond `u32` indices.
pub fn full_mass_matrix(mesh: &TriMesh) -> Result<SparseMatrix> {
    let areas = meridian_mesh_core::geometry::face_areas(mesh);
    let edges = mesh.edges();
    let off: Vec<f64> = (0..edges.len())
        .into_par_iter()
        .map(|e| edges.faces_of(e).iter().map(|&f| areas[f as usize] / 12.0).sum())
        .collect();
    let mut diag = vec![0.0; mesh.n_vertices()];
    for (t, a) in mesh.faces().iter().zip(&areas) {
        for &v in t {
            diag[v as usize] += a / 6.0;
        }
    }
    let pattern = VertexPattern::new(mesh.n_vertices(), edges.vertices())?;
    Ok(pattern.assemble(&off, &diag))
}

#[cfg(test)]
mod tests {
    use super::*;
    use meridian_mesh_core::nalgebra::Point3;

    fn tri(c: Point3<f64>) -> TriMesh {
        TriMesh::new(
            vec![Point3::new(0.0, 0.0, 0.0), Point3::new(2.0, 0.0, 0.0), c],
            vec![[0, 1, 2]],
        )
        .unwrap()
    }

    #[test]
    fn equilateral_voronoi_is_a_third() {
        let m = tri(Point3::new(1.0, 3f64.sqrt(), 0.0));
        let v = vertex_areas(&m, MassKind::Voronoi);
        let a = 3f64.sqrt();
        for x in v {
            assert!((x - a / 3.0).abs() < 1e-14);
        }
    }

    #[test]
    fn obtuse_and_right_triangles() {
        // Obtuse at corner 2.
        let m = tri(Point3::new(1.0, 0.2, 0.0));
        let v = vertex_areas(&m, MassKind::Voronoi);
        let a = 0.2;
        assert!((v[2] - a / 2.0).abs() < 1e-15 && (v[0] - a / 4.0).abs() < 1e-15);
        // Right angle at corner 0: circumcentre at the hypotenuse midpoint, legs 2 and 1:
        // corner 0 gets (4·0.5 + 1·2)/8 · ... computed from the kites: A/2 = 0.5, others 0.25.
        let r = TriMesh::new(
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(2.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
            ],
            vec![[0, 1, 2]],
        )
        .unwrap();
        let v = vertex_areas(&r, MassKind::Voronoi);
        assert!((v.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!((v[0] - 0.5).abs() < 1e-15, "{v:?}");
    }

    #[test]
    fn full_mass_sums_to_area() {
        let s = meridian_mesh_core::shapes::icosphere(1).unwrap();
        let m = full_mass_matrix(&s).unwrap();
        let total: f64 = m.val().iter().sum();
        assert!((total - meridian_mesh_core::geometry::total_area(&s)).abs() < 1e-12);
    }
}
