//! Iso-surfaces of scalar fields on regular grids: marching cubes and marching tetrahedra.
//!
//! Conventions: a grid of `nx × ny × nz` points, point `(i, j, k)` at `origin + (i·sx, j·sy,
//! k·sz)`, samples stored at `i + nx·(j + ny·k)` (libigl's order). A sample is *inside* when
//! `value < iso`. Triangles are oriented with normals towards increasing values, i.e. **outward
//! for a field negative inside** (a signed distance), as libigl and scikit-image do.
//!
//! Guarantees, for both methods: vertices are shared (one per grid edge the level set crosses,
//! so the output is indexed, not a soup); the mesh is edge-manifold and, when the level set does
//! not reach the grid boundary, closed, so its Euler characteristic is that of the level set.
//! - [`marching_cubes`] builds each cube's polygons from its faces: on every cube face the
//!   crossing edges are paired into segments, and an ambiguous face (alternating signs) is
//!   resolved by the asymptotic decider (Nielson and Hamann 1991), whose decision depends on the
//!   four face values only, so the two cubes sharing the face agree and there are no cracks. The
//!   segments of a cube chain into closed loops, triangulated as fans (or, for a loop that visits
//!   a cube face twice, around an added centre vertex, so that no diagonal is shared by two
//!   cubes). Interior ambiguities (Chernyaev's cases 4, 6, 7, 10, 12, 13) are not resolved:
//!   topology is always consistent, if not always the trilinear one.
//! - [`marching_tetrahedra`] splits each cube into six tetrahedra around its main diagonal
//!   (the Freudenthal/Kuhn split, consistent between neighbouring cubes), which has no ambiguous
//!   cases at all, at the price of more and thinner triangles.
//!
//! [`marching_cubes_sparse`] runs the same cube polygoniser over a listed set of cells of a
//! virtual grid (a narrow band, octree leaves at one depth) with per-point values.
//!
//! Work is parallel over z-slabs in two passes (vertices, then triangles); the output is the same
//! for any thread count.
//!
//! ```
//! use meridian_mesh_core::{marching::{Grid, marching_cubes_fn}, nalgebra::{Point3, Vector3}};
//! let grid = Grid::new(Point3::new(-1.5, -1.5, -1.5), Vector3::repeat(0.1), [31, 31, 31])?;
//! let sphere = marching_cubes_fn(&grid, |p| p.coords.norm() - 1.0, 0.0)?;
//! let chi = sphere.n_vertices() as i64 - sphere.edges().len() as i64 + sphere.n_faces() as i64;
//! assert_eq!(chi, 2);
//! # Ok::<(), meridian_mesh_core::MeshError>(())
//! ```

mod cubes;
mod extract;
mod sparse;
mod tetrahedra;

pub use sparse::{SparseCell, marching_cubes_sparse};

use nalgebra::{Point3, Vector3};
use rayon::prelude::*;

use crate::error::{MeshError, Result};
use crate::mesh::TriMesh;

/// A regular grid of sample points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    origin: Point3<f64>,
    spacing: Vector3<f64>,
    dims: [usize; 3],
}

impl Grid {
    /// A grid of `dims` points from `origin` with the given spacing.
    ///
    /// # Errors
    /// [`MeshError::GridDimension`] when a dimension is below 2 (no cell);
    /// [`MeshError::InvalidArgument`] for a non-positive or non-finite spacing or origin.
    pub fn new(origin: Point3<f64>, spacing: Vector3<f64>, dims: [usize; 3]) -> Result<Self> {
        if dims.iter().any(|&d| d < 2) {
            return Err(MeshError::GridDimension { dims });
        }
        if dims
            .iter()
            .try_fold(1usize, |a, &d| a.checked_mul(d))
            .is_none_or(|n| n >= u32::MAX as usize / 8)
        {
            return Err(MeshError::InvalidArgument(format!(
                "grid of {dims:?} points is too large"
            )));
        }
        if !spacing.iter().all(|s| *s > 0.0 && s.is_finite())
            || !origin.iter().all(|o| o.is_finite())
        {
            return Err(MeshError::InvalidArgument(format!(
                "grid needs a finite origin and positive spacing, got {origin:?}, {spacing:?}"
            )));
        }
        Ok(Grid { origin, spacing, dims })
    }

    /// Points along x, y and z.
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }

    /// Number of sample points.
    pub fn len(&self) -> usize {
        self.dims[0] * self.dims[1] * self.dims[2]
    }

    /// Always false: a grid has at least 8 points.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Position of point `(i, j, k)`.
    #[inline]
    pub fn point(&self, i: usize, j: usize, k: usize) -> Point3<f64> {
        self.origin
            + Vector3::new(
                i as f64 * self.spacing.x,
                j as f64 * self.spacing.y,
                k as f64 * self.spacing.z,
            )
    }

    /// Flat index of point `(i, j, k)`.
    #[inline]
    pub fn index(&self, i: usize, j: usize, k: usize) -> usize {
        i + self.dims[0] * (j + self.dims[1] * k)
    }

    /// Evaluates `f` at every grid point, in parallel, in the grid's storage order.
    pub fn sample(&self, f: impl Fn(&Point3<f64>) -> f64 + Sync) -> Vec<f64> {
        let [nx, ny, _] = self.dims;
        (0..self.len())
            .into_par_iter()
            .map(|n| f(&self.point(n % nx, (n / nx) % ny, n / (nx * ny))))
            .collect()
    }
}

/// Marching cubes over sampled `values` (length `grid.len()`) at level `iso`.
///
/// # Errors
/// [`MeshError::InvalidArgument`] for a wrong length or non-finite `iso`;
/// [`MeshError::NonFiniteValue`] for a NaN or infinite sample; [`MeshError::Empty`] when the level
/// set does not cross the grid.
pub fn marching_cubes(grid: &Grid, values: &[f64], iso: f64) -> Result<TriMesh> {
    extract::extract(grid, values, iso, extract::Method::Cubes)
}

/// Marching cubes of a function evaluated on the grid in parallel.
///
/// # Errors
/// As [`marching_cubes`].
pub fn marching_cubes_fn(
    grid: &Grid,
    f: impl Fn(&Point3<f64>) -> f64 + Sync,
    iso: f64,
) -> Result<TriMesh> {
    marching_cubes(grid, &grid.sample(f), iso)
}

/// Marching tetrahedra over sampled `values` at level `iso`.
///
/// # Errors
/// As [`marching_cubes`].
pub fn marching_tetrahedra(grid: &Grid, values: &[f64], iso: f64) -> Result<TriMesh> {
    extract::extract(grid, values, iso, extract::Method::Tetrahedra)
}

/// Marching tetrahedra of a function evaluated on the grid in parallel.
///
/// # Errors
/// As [`marching_cubes`].
pub fn marching_tetrahedra_fn(
    grid: &Grid,
    f: impl Fn(&Point3<f64>) -> f64 + Sync,
    iso: f64,
) -> Result<TriMesh> {
    marching_tetrahedra(grid, &grid.sample(f), iso)
}

#[cfg(test)]
mod tests;
