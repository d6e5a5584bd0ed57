//! Biharmonic coordinates (libigl's `biharmonic_coordinates`; Wang, Jacobson, Deng & Kavan
//! 2015, "Linear subspace design for real-time shape deformation"): weights `W` such that the
//! deformed positions are `W · dofs`, one row of `dofs` per handle degree of freedom.
//!
//! A handle is a point (one vertex, one degree of freedom: its target position) or a region (a
//! list of vertices moving by one affine map, four degrees of freedom: the rows of `[Aᵀ; tᵀ]`
//! for `x ↦ A x + t`). The columns minimise `wᵀ Q w` with, at the handle vertices, the point
//! handle's indicator or the region vertex's `(x, y, z, 1)` in the region's four columns.
//!
//! The energy is libigl's (its corrected version of the paper's discretisation): with the
//! Crouzeix–Raviart Laplacian `L` (edge midpoints), its lumped mass `M` with the boundary edges'
//! inverse set to zero, and the midpoint averaging `A`, `K = L A` and `Q = Kᵀ M⁻¹ K` (k = 2) or
//! `Kᵀ M⁻¹ (−L) M⁻¹ K` (k = 3). `K` annihilates the linear functions at interior edges of a
//! flat mesh, so on planar meshes affine maps are reproduced exactly (linear precision); on a
//! curved surface the coordinate functions have a Laplacian (the mean curvature normal) and are
//! reproduced only approximately. [`BiharmonicCoordinates::deform`] therefore uses the
//! displacement form `rest + W · (dofs − rest_dofs)`, which equals `W · dofs` wherever linear
//! precision holds and keeps the rest shape at the rest pose everywhere.
//!
//! Against libigl 2.6.3 (`igl.biharmonic_coordinates` on the xy coordinates of an irregular
//! flat disk of 145 vertices, one region and four point handles; this crate's region columns
//! x, y, 1 against libigl's): the largest weight difference is 9.3e-14 for k = 2. For k = 3
//! libigl returns an empty matrix: its Crouzeix–Raviart stiffness is positive, so its
//! `Kᵀ M⁻¹ (−L) M⁻¹ K` is negative definite and its positive-definite solve fails; here `L` is
//! negative and the same product positive definite.

use std::ops::Range;

use faer::{Mat, MatRef};
use meridian_mesh_core::TriMesh;
use meridian_mesh_core::memory::{MemoryNeed, count};
use meridian_mesh_core::nalgebra::{Matrix3, Point3, Vector3};
use meridian_operators::OperatorsError;
use meridian_operators::laplacian::{
    crouzeix_raviart_laplacian, crouzeix_raviart_mass, edge_midpoint_average,
};
use meridian_operators::solver::{MinQuadWithFixed, negated, scale_rows, sparse_product};

use crate::error::{DeformError, Result};
use crate::handles::{FixedSet, Unhandled, displaced};

/// Degrees of freedom of a region handle: the rows of `[Aᵀ; tᵀ]` (x, y, z, 1).
pub const REGION_DOFS: usize = 4;

/// How one handle moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HandleMotion {
    /// A point handle's target position.
    Point(Point3<f64>),
    /// A region handle's affine map `x ↦ A x + t`.
    Affine(Matrix3<f64>, Vector3<f64>),
}

/// The biharmonic coordinates of a mesh for a list of handles (see the module docs).
///
/// ```
/// use meridian_deformation::biharmonic_coordinates::{BiharmonicCoordinates, HandleMotion};
/// use meridian_deformation::Unhandled;
/// use meridian_mesh_core::nalgebra::{Matrix3, Vector3};
/// let disk = meridian_mesh_core::shapes::disk(1.0, 6, 24)?;
/// // A region handle (the centre fan) and three point handles on the rim.
/// let handles = vec![vec![0, 1, 2, 3], vec![100], vec![110], vec![120]];
/// let bc = BiharmonicCoordinates::new(&disk, &handles, 2, Unhandled::Error)?;
/// // Rotating every handle by the same map rotates the whole (flat) disk.
/// let r = Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
/// let motions: Vec<_> = handles.iter().map(|h| match h.len() {
///     1 => HandleMotion::Point(r * disk.positions()[h[0] as usize]),
///     _ => HandleMotion::Affine(r, Vector3::zeros()),
/// }).collect();
/// let moved = bc.deform(&motions)?;
/// for (p, q) in moved.iter().zip(disk.positions()) {
///     assert!((p - r * q).norm() < 1e-10);
/// }
/// # Ok::<(), meridian_deformation::DeformError>(())
/// ```
pub struct BiharmonicCoordinates {
    rest: Vec<Point3<f64>>,
    handles: Vec<Vec<u32>>,
    offsets: Vec<usize>,
    weights: Mat<f64>,
}

impl std::fmt::Debug for BiharmonicCoordinates {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BiharmonicCoordinates")
            .field("n_vertices", &self.rest.len())
            .field("n_handles", &self.handles.len())
            .field("n_dofs", &self.weights.ncols())
            .finish()
    }
}

/// `Q` of the module docs for order `k` (2 or 3).
pub fn biharmonic_coordinates_matrix(
    mesh: &TriMesh,
    k: u32,
) -> Result<meridian_operators::SparseMatrix> {
    if !(2..=3).contains(&k) {
        return Err(DeformError::InvalidParameter {
            name: "k",
            reason: format!(
                "biharmonic coordinates take k = 2 (biharmonic) or 3 (triharmonic), got {k}"
            ),
        });
    }
    let l = crouzeix_raviart_laplacian(mesh)?;
    let edges = mesh.edges();
    // Boundary edges carry no energy (libigl "kills" them): the natural boundary condition.
    let minv: Vec<f64> = crouzeix_raviart_mass(mesh)
        .iter()
        .enumerate()
        .map(|(e, &m)| if edges.valence(e) == 1 || !(m > 0.0) { 0.0 } else { 1.0 / m })
        .collect();
    let k_mat = sparse_product(&l, &edge_midpoint_average(mesh, false)?)?;
    // Kᵀ = Aᵀ L (L symmetric), assembled directly rather than transposed.
    let k_t = sparse_product(&edge_midpoint_average(mesh, true)?, &l)?;
    let mut right = scale_rows(&k_mat, &minv)?;
    if k == 3 {
        right = scale_rows(&sparse_product(&negated(&l), &right)?, &minv)?;
    }
    Ok(sparse_product(&k_t, &right)?)
}

impl BiharmonicCoordinates {
    /// Computes the coordinates of `handles` (each a non-empty list of distinct vertices: one
    /// vertex a point handle, more a region handle) for order `k` (2 or 3).
    ///
    /// # Errors
    /// [`DeformError::NoHandles`], [`DeformError::HandleOutOfRange`],
    /// [`DeformError::DuplicateHandle`] (a vertex in two handles; indices into the handles'
    /// concatenation), [`DeformError::UnhandledComponent`] under [`Unhandled::Error`],
    /// [`DeformError::InvalidParameter`] for an empty handle, a bad `k`, or handles that leave
    /// the energy singular (on a flat part, fewer than three non-collinear handle vertices),
    /// [`DeformError::Mesh`] when the dense weights would not fit in memory,
    /// [`DeformError::Operators`] for degenerate faces.
    pub fn new(mesh: &TriMesh, handles: &[Vec<u32>], k: u32, unhandled: Unhandled) -> Result<Self> {
        if let Some(h) = handles.iter().position(Vec::is_empty) {
            return Err(DeformError::InvalidParameter {
                name: "handles",
                reason: format!(
                    "handle {h} has no vertex; give one vertex (a point) or several (a region)"
                ),
            });
        }
        let flat: Vec<u32> = handles.iter().flatten().copied().collect();
        let fixed = FixedSet::new(mesh, &flat, unhandled)?;
        let mut offsets = vec![0usize];
        for h in handles {
            let dofs = if h.len() == 1 { 1 } else { REGION_DOFS };
            offsets.push(offsets.last().copied().unwrap_or(0) + dofs);
        }
        let n_dofs = offsets.last().copied().unwrap_or(0);
        let n = mesh.n_vertices();
        MemoryNeed::new(
            "the biharmonic coordinates (vertices × handle degrees of freedom)",
            "fewer handles",
        )
        .array::<f64>(count(&[n, n_dofs]).saturating_mul(3))
        .check()?;
        let q = biharmonic_coordinates_matrix(mesh, k)?;
        let solver = MinQuadWithFixed::new(&q, &fixed.known, None).map_err(|e| match e {
            OperatorsError::NotPositiveDefinite { .. } => DeformError::InvalidParameter {
                name: "handles",
                reason: "the biharmonic-coordinate energy is singular for these handles: it \
                         vanishes on affine functions of flat parts, so every component needs at \
                         least three non-collinear handle vertices (four off a plane where it is \
                         curved)"
                    .into(),
            },
            other => other.into(),
        })?;
        let pos = mesh.positions();
        let mut y = Mat::<f64>::zeros(fixed.known.len(), n_dofs);
        let mut row = 0;
        for (h, verts) in handles.iter().enumerate() {
            let c = offsets[h];
            for &v in verts {
                if verts.len() == 1 {
                    y[(row, c)] = 1.0;
                } else {
                    let p = pos[v as usize];
                    for d in 0..3 {
                        y[(row, c + d)] = p[d];
                    }
                    y[(row, c + 3)] = 1.0;
                }
                row += 1;
            }
        }
        let b = Mat::<f64>::zeros(n, n_dofs);
        let weights = solver.solve(b.as_ref(), y.as_ref(), None)?;
        Ok(Self { rest: pos.to_vec(), handles: handles.to_vec(), offsets, weights })
    }

    /// The weights, `n × dofs`.
    pub fn weights(&self) -> MatRef<'_, f64> {
        self.weights.as_ref()
    }

    /// The handles, as given.
    pub fn handles(&self) -> &[Vec<u32>] {
        &self.handles
    }

    /// The columns of handle `h` in [`BiharmonicCoordinates::weights`] (one for a point, four
    /// for a region: x, y, z, 1).
    pub fn columns(&self, h: usize) -> Range<usize> {
        self.offsets[h]..self.offsets[h + 1]
    }

    /// The constant columns: a point handle's column and a region's fourth; every row's sum
    /// over them is one (constants are in the energy's kernel), except on components without a
    /// handle kept by [`Unhandled::Stay`], whose rows are zero (they stay at rest).
    pub fn constant_columns(&self) -> Vec<usize> {
        (0..self.handles.len()).map(|h| self.offsets[h + 1] - 1).collect()
    }

    /// The degrees of freedom (`dofs × 3`) of `motions`, one per handle.
    ///
    /// # Errors
    /// [`DeformError::TargetCount`], [`DeformError::InvalidParameter`] for a point motion given
    /// to a region or the reverse, [`DeformError::NonFiniteTarget`].
    pub fn dofs(&self, motions: &[HandleMotion]) -> Result<Mat<f64>> {
        if motions.len() != self.handles.len() {
            return Err(DeformError::TargetCount {
                expected: self.handles.len(),
                got: motions.len(),
            });
        }
        let mut dofs = Mat::<f64>::zeros(self.weights.ncols(), 3);
        for (h, m) in motions.iter().enumerate() {
            let c = self.offsets[h];
            let first = self.handles[h][0];
            match (m, self.handles[h].len()) {
                (HandleMotion::Point(p), 1) => {
                    for d in 0..3 {
                        dofs[(c, d)] = p[d];
                    }
                }
                (HandleMotion::Affine(a, t), n) if n > 1 => {
                    for d in 0..3 {
                        for e in 0..3 {
                            dofs[(c + e, d)] = a[(d, e)];
                        }
                        dofs[(c + 3, d)] = t[d];
                    }
                }
                _ => {
                    return Err(DeformError::InvalidParameter {
                        name: "motions",
                        reason: format!(
                            "handle {h} (vertex {first}, {} vertices) takes {}",
                            self.handles[h].len(),
                            if self.handles[h].len() == 1 {
                                "a point target"
                            } else {
                                "an affine map"
                            }
                        ),
                    });
                }
            }
            if !(0..self.columns(h).len()).all(|r| (0..3).all(|d| dofs[(c + r, d)].is_finite())) {
                return Err(DeformError::NonFiniteTarget { index: h, vertex: first });
            }
        }
        Ok(dofs)
    }

    /// The degrees of freedom of the rest pose (points at their rest positions, regions at the
    /// identity).
    pub fn rest_dofs(&self) -> Mat<f64> {
        let motions: Vec<HandleMotion> = self
            .handles
            .iter()
            .map(|h| match h.len() {
                1 => HandleMotion::Point(self.rest[h[0] as usize]),
                _ => HandleMotion::Affine(Matrix3::identity(), Vector3::zeros()),
            })
            .collect();
        self.dofs(&motions).unwrap_or_else(|_| Mat::zeros(self.weights.ncols(), 3))
    }

    /// The deformed positions `rest + W · (dofs(motions) − rest_dofs)`.
    ///
    /// # Errors
    /// As [`BiharmonicCoordinates::dofs`]; [`DeformError::NonFinite`] for a non-finite result.
    pub fn deform(&self, motions: &[HandleMotion]) -> Result<Vec<Point3<f64>>> {
        let delta = self.dofs(motions)? - self.rest_dofs();
        let d = &self.weights * &delta;
        displaced(&self.rest, d.as_ref())
    }

    /// [`BiharmonicCoordinates::deform`] for point handles only, one target each.
    ///
    /// # Errors
    /// As [`BiharmonicCoordinates::deform`].
    pub fn deform_points(&self, targets: &[Point3<f64>]) -> Result<Vec<Point3<f64>>> {
        let motions: Vec<HandleMotion> = targets.iter().map(|&p| HandleMotion::Point(p)).collect();
        self.deform(&motions)
    }
}

#[cfg(test)]
mod tests;
