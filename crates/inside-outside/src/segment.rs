//! Segmentation: inside/outside labels, with the field they come from, for a batch of query
//! points or a regular grid (a voxelisation).
//!
//! Any [`InsideOutside`] field labels the points: a point is inside when its value (winding
//! number, ray parity or fraction of odd rays) is at least ½: the winding number (exact or fast) crosses ½
//! at the surface of a closed mesh and stays near ½ across holes, so open meshes segment
//! gracefully (a hole is bridged by the harmonic field rather than leaking the inside out).

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::memory::{self, MemoryNeed};
use nalgebra::{Point3, Vector3};

use crate::error::{InsideOutsideError, Result};
use crate::field::InsideOutside;

/// The field and its labels, one per query.
#[derive(Clone, Debug, PartialEq)]
pub struct Segmentation {
    /// Winding number per query.
    pub values: Vec<f64>,
    /// `values[i] >= 0.5`.
    pub inside: Vec<bool>,
}

impl Segmentation {
    /// Labels the values (inside when `≥ ½`).
    pub fn from_values(values: Vec<f64>) -> Self {
        let inside = values.iter().map(|&v| v >= 0.5).collect();
        Self { values, inside }
    }

    /// Fraction of labels equal to `other`'s (same length expected; `0` for empty input).
    pub fn agreement(&self, other: &Segmentation) -> f64 {
        let n = self.inside.len().min(other.inside.len());
        if n == 0 {
            return 0.0;
        }
        self.inside.iter().zip(&other.inside).filter(|(a, b)| a == b).count() as f64 / n as f64
    }
}

/// A regular grid, x fastest: point `(i, j, k)` is `origin + (i, j, k) ⊙ spacing`, at index
/// `i + n_x (j + n_y k)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// Position of point `(0, 0, 0)`.
    pub origin: Point3<f64>,
    /// Step along each axis.
    pub spacing: Vector3<f64>,
    /// Points per axis.
    pub dims: [usize; 3],
}

/// Each side of a grid's box extends this fraction of the largest extent beyond the mesh.
pub const GRID_PADDING: f64 = 0.05;

impl Grid {
    /// `n³` points over the mesh's bounding box enlarged by [`GRID_PADDING`] of its largest
    /// extent on every side.
    ///
    /// # Errors
    /// [`InsideOutsideError::InvalidParameter`] for `n < 2`; [`meridian_mesh_core::MeshError::OutOfMemory`]
    /// (as [`InsideOutsideError::Mesh`]) when the `n³` points would not fit in memory.
    pub fn around(mesh: &TriMesh, n: usize) -> Result<Self> {
        if n < 2 {
            return Err(InsideOutsideError::InvalidParameter {
                name: "n",
                reason: format!("a grid needs at least 2 points per axis, got {n}"),
            });
        }
        // Before anything is allocated: n³ points must fit in memory (and in usize).
        MemoryNeed::new(format!("a {n}³ grid"), "lower the grid resolution")
            .array::<Point3<f64>>(memory::count(&[n, n, n]))
            .check()?;
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for f in mesh.faces() {
            for &v in f {
                let p = mesh.positions()[v as usize];
                for d in 0..3 {
                    lo[d] = lo[d].min(p[d]);
                    hi[d] = hi[d].max(p[d]);
                }
            }
        }
        let ext = (0..3).map(|d| hi[d] - lo[d]).fold(0.0, f64::max);
        let pad = GRID_PADDING * if ext > 0.0 { ext } else { 1.0 };
        let origin = Point3::new(lo[0] - pad, lo[1] - pad, lo[2] - pad);
        let step = |d: usize| (hi[d] - lo[d] + 2.0 * pad) / (n - 1) as f64;
        Ok(Self { origin, spacing: Vector3::new(step(0), step(1), step(2)), dims: [n; 3] })
    }

    /// All grid points, x fastest.
    pub fn points(&self) -> Vec<Point3<f64>> {
        let [nx, ny, nz] = self.dims;
        let mut out = Vec::with_capacity(nx * ny * nz);
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    out.push(
                        self.origin
                            + Vector3::new(
                                i as f64 * self.spacing.x,
                                j as f64 * self.spacing.y,
                                k as f64 * self.spacing.z,
                            ),
                    );
                }
            }
        }
        out
    }
}

/// The values of `field` and their labels at `queries`.
///
/// ```
/// use meridian_inside_outside::{WindingNumber, segment::segment_points};
/// use nalgebra::Point3;
/// let s = meridian_mesh_core::shapes::icosphere(3)?;
/// let wn = WindingNumber::new(&s)?;
/// let seg = segment_points(&wn, &[Point3::origin(), Point3::new(0.0, 2.0, 0.0)])?;
/// assert_eq!(seg.inside, vec![true, false]);
/// # Ok::<(), meridian_inside_outside::InsideOutsideError>(())
/// ```
///
/// # Errors
/// As the field's [`InsideOutside::values`] ([`InsideOutsideError::NonFiniteQuery`] for the
/// methods of this crate).
pub fn segment_points<F: InsideOutside + ?Sized>(
    field: &F,
    queries: &[Point3<f64>],
) -> Result<Segmentation> {
    Ok(Segmentation::from_values(field.values(queries)?))
}

/// The grid `Grid::around(mesh, n)` and the segmentation of its points by `field` (a
/// voxelisation; `field` is usually built from `mesh`).
///
/// # Errors
/// As [`Grid::around`] and [`segment_points`].
pub fn segment_grid<F: InsideOutside + ?Sized>(
    mesh: &TriMesh,
    n: usize,
    field: &F,
) -> Result<(Grid, Segmentation)> {
    let grid = Grid::around(mesh, n)?;
    let seg = segment_points(field, &grid.points())?;
    Ok((grid, seg))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{FastParams, FastWindingNumber, WindingNumber};
    use meridian_mesh_core::shapes;

    #[test]
    fn grid_is_x_fastest_and_padded() {
        let s = shapes::icosphere(1).expect("sphere");
        let g = Grid::around(&s, 3).expect("grid");
        let p = g.points();
        assert_eq!(p.len(), 27);
        assert!((p[1].x - p[0].x - g.spacing.x).abs() < 1e-15 && p[1].y == p[0].y);
        assert!((g.origin.x + 1.0 + 0.1).abs() < 1e-12, "{}", g.origin.x);
        assert!(Grid::around(&s, 1).is_err());
    }

    #[test]
    fn torus_voxelisation_has_the_right_volume() {
        let t = shapes::torus(1.0, 0.4, 48, 24).expect("torus");
        let (g, seg) = segment_grid(&t, 40, &WindingNumber::new(&t).expect("wn")).expect("grid");
        let voxel = g.spacing.x * g.spacing.y * g.spacing.z;
        let vol = seg.inside.iter().filter(|&&b| b).count() as f64 * voxel;
        let exact = 2.0 * std::f64::consts::PI.powi(2) * 1.0 * 0.4 * 0.4;
        assert!((vol - exact).abs() < 0.05 * exact, "{vol} vs {exact}");
        let fwn = FastWindingNumber::new(&t, &FastParams::default()).expect("fast");
        let (_, fast) = segment_grid(&t, 40, &fwn).expect("fast");
        assert!(fast.agreement(&seg) > 0.995);
    }
}
