//! Marching cubes over a sparse list of cells of a virtual regular grid (octree leaves at one
//! depth, a narrow band), for fields that are never sampled on a whole grid.
//!
//! The cells are polygonised by the same cube code as [`super::marching_cubes`], so the
//! ambiguous faces are decided alike and two listed cells sharing a face share its vertices:
//! the output is indexed, edge-manifold, and closed when the listed cells cover every cell the
//! level set crosses.

use nalgebra::{Point3, Vector3};
use rayon::prelude::*;

use super::cubes::{CellView, polygonise};
use super::extract::{EXTRA, crossing, offset};
use crate::error::{MeshError, Result};
use crate::mesh::TriMesh;

/// A chunk's triangles and the extra vertices they use.
type Chunk = (Vec<[u32; 3]>, Vec<Point3<f64>>);

/// Coordinates below this per axis keep a grid point's key in 21 bits.
const MAX_COORD: u32 = 1 << 21;

/// One cell of a sparse cell list: its lower corner on the virtual grid and the field's
/// values at its eight corners (corner `c` at offset `(c & 1, (c >> 1) & 1, (c >> 2) & 1)`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SparseCell {
    /// Lower corner `(i, j, k)`.
    pub corner: [u32; 3],
    /// Field values at the eight corners.
    pub values: [f64; 8],
}

#[inline]
fn key(p: [u32; 3]) -> u64 {
    (p[0] as u64) | ((p[1] as u64) << 21) | ((p[2] as u64) << 42)
}

struct View<'a> {
    cell: &'a SparseCell,
    iso: f64,
    origin: Point3<f64>,
    spacing: Vector3<f64>,
    edges: &'a [u64],
}

/// Key of the grid edge from point `p` along axis bit `d` (1, 2 or 4).
#[inline]
fn edge_key(p: [u32; 3], d: u8) -> u64 {
    (key(p) << 2) | d.trailing_zeros() as u64
}

impl View<'_> {
    fn point(&self, c: u8) -> [u32; 3] {
        let [dx, dy, dz] = offset(c);
        let p = self.cell.corner;
        [p[0] + dx as u32, p[1] + dy as u32, p[2] + dz as u32]
    }
}

impl CellView for View<'_> {
    #[inline]
    fn rel(&self, c: u8) -> f64 {
        self.cell.values[c as usize] - self.iso
    }
    #[inline]
    fn position(&self, c: u8) -> Point3<f64> {
        let p = self.point(c);
        self.origin
            + self.spacing.component_mul(&Vector3::new(p[0] as f64, p[1] as f64, p[2] as f64))
    }
    #[inline]
    fn vertex(&self, lo: u8, hi: u8) -> u32 {
        let k = edge_key(self.point(lo), hi ^ lo);
        // Every crossed edge of every listed cell was collected, so the search succeeds.
        self.edges.binary_search(&k).unwrap_or(0) as u32
    }
}

/// Marching cubes over the listed `cells` of a virtual grid with point `(i, j, k)` at `origin +
/// (i·sx, j·sy, k·sz)`, at level `iso`, oriented like [`super::marching_cubes`] (normals towards
/// increasing values).
///
/// The cells may come in any order and must not repeat; a grid edge shared by two cells must see
/// the same two values from both (values are per grid point). The output does not depend on the
/// cells' order or on the thread count.
///
/// ```
/// use meridian_mesh_core::marching::{SparseCell, marching_cubes_sparse};
/// use meridian_mesh_core::nalgebra::{Point3, Vector3};
/// let h = 0.1;
/// let f = |i: u32, j: u32, k: u32| {
///     let p = Vector3::new(i as f64, j as f64, k as f64) * h - Vector3::repeat(1.5);
///     p.norm() - 1.0
/// };
/// // Only the cells near the sphere are listed.
/// let mut cells = Vec::new();
/// for k in 0..30 { for j in 0..30 { for i in 0..30 {
///     let values = std::array::from_fn(|c| f(i + (c as u32 & 1), j + ((c as u32 >> 1) & 1), k + (c as u32 >> 2)));
///     if values.iter().any(|v: &f64| v.abs() < 0.3) { cells.push(SparseCell { corner: [i, j, k], values }); }
/// }}}
/// let m = marching_cubes_sparse(Point3::origin(), Vector3::repeat(h), &cells, 0.0)?;
/// assert!(m.topology().is_closed());
/// assert_eq!(m.topology().euler_characteristic(), 2);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// [`MeshError::InvalidArgument`] for a non-finite `iso`, origin or spacing, a non-positive
/// spacing or a corner beyond 2²¹ − 2; [`MeshError::NonFiniteValue`] (index of the cell) for a
/// NaN or infinite value; [`MeshError::Empty`] when the level set crosses none of the cells.
pub fn marching_cubes_sparse(
    origin: Point3<f64>,
    spacing: Vector3<f64>,
    cells: &[SparseCell],
    iso: f64,
) -> Result<TriMesh> {
    if !iso.is_finite() {
        return Err(MeshError::InvalidParameter {
            name: "iso",
            reason: format!("iso-value {iso} is not finite"),
        });
    }
    if !spacing.iter().all(|s| *s > 0.0 && s.is_finite()) || !origin.iter().all(|o| o.is_finite()) {
        return Err(MeshError::InvalidArgument(format!(
            "grid needs a finite origin and positive spacing, got {origin:?}, {spacing:?}"
        )));
    }
    if let Some(c) = cells.iter().find(|c| c.corner.iter().any(|&x| x >= MAX_COORD - 1)) {
        return Err(MeshError::InvalidArgument(format!(
            "cell corner {:?} is beyond the sparse grid's range (2^21 - 2)",
            c.corner
        )));
    }
    if let Some(index) = cells.iter().position(|c| c.values.iter().any(|v| !v.is_finite())) {
        return Err(MeshError::NonFiniteValue { index });
    }
    // Crossed edges of all cells (lower end, axis), sorted: the vertex of an edge is its rank.
    let mut crossed: Vec<(u64, Point3<f64>)> = cells
        .par_iter()
        .flat_map_iter(|cell| {
            let v = View { cell, iso, origin, spacing, edges: &[] };
            let mut out = Vec::new();
            for lo in 0..8u8 {
                for d in [1u8, 2, 4] {
                    if lo & d != 0 {
                        continue;
                    }
                    let hi = lo | d;
                    let (a, b) = (v.rel(lo), v.rel(hi));
                    if (a < 0.0) != (b < 0.0) {
                        let p = crossing(&v.position(lo), &v.position(hi), a, b);
                        out.push((edge_key(v.point(lo), d), p));
                    }
                }
            }
            out
        })
        .collect();
    crossed.par_sort_unstable_by_key(|e| e.0);
    crossed.dedup_by_key(|e| e.0);
    if crossed.len() >= EXTRA as usize {
        return Err(MeshError::TooManyVertices { n: crossed.len() });
    }
    let edges: Vec<u64> = crossed.iter().map(|e| e.0).collect();
    let mut positions: Vec<Point3<f64>> = crossed.into_iter().map(|e| e.1).collect();
    // Cells in a fixed order, so that the extra (loop centre) vertices are numbered alike.
    let mut order: Vec<u32> = (0..cells.len() as u32).collect();
    order.par_sort_unstable_by_key(|&c| key(cells[c as usize].corner));
    let per_cell: Vec<Chunk> = order
        .par_chunks(4096)
        .map(|chunk| {
            let mut tris = Vec::new();
            let mut extra = Vec::new();
            for &c in chunk {
                let v = View { cell: &cells[c as usize], iso, origin, spacing, edges: &edges };
                polygonise(&v, &mut tris, &mut extra);
            }
            (tris, extra)
        })
        .collect();
    let mut faces = Vec::new();
    for (tris, extra) in per_cell {
        let base = positions.len() as u32;
        faces.extend(
            tris.into_iter()
                .map(|t| t.map(|v| if v & EXTRA != 0 { base + (v & !EXTRA) } else { v })),
        );
        positions.extend(extra);
    }
    if faces.is_empty() {
        return Err(MeshError::Empty { what: "the level set crosses none of the cells" });
    }
    TriMesh::new(positions, faces)
}
