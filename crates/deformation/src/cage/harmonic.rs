//! Harmonic cage coordinates (Joshi, Meyer, DeRose, Green & Sanocki 2007) on a regular grid:
//! each coordinate `h_j` solves Laplace's equation inside the cage with the piecewise-linear
//! indicator of cage vertex `j` on the cage; a point's coordinates are the trilinear
//! interpolation of the grid's. Unlike mean value coordinates they stay (nearly: see below)
//! non-negative inside non-convex cages and do not reach through the cage to parts across a
//! gap.
//!
//! The grid covers the cage's bounding box with a cell of `extent / resolution` and one cell
//! of padding. Grid nodes inside the cage (winding number ≥ ½) are unknowns; the nodes outside
//! next to an inside node (26-neighbourhood) form the boundary band, where the values are the
//! nodes' mean value coordinates: on the cage they are its piecewise-linear interpolation
//! (Joshi et al.'s boundary condition), and they reproduce linear functions exactly, so that
//! with the 7-point Laplacian (exact on linear functions) and trilinear interpolation the
//! coordinates keep linear precision: an affine map of the cage moves the points by that map,
//! to the solver's rounding. The boundary sits within a cell diagonal of the cage, the
//! discretisation's `O(h)`; the band's mean value coordinates can be slightly negative next to
//! a non-convex part (−3.4e-3 at 40 cells in a U-shaped cage's arm, where the mean value
//! coordinates reach −1.8e-2). One sparse Cholesky factorisation serves all cage vertices.

use faer::Mat;
use faer::sparse::Triplet;
use meridian_mesh_core::memory::{MemoryNeed, count};
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_operators::SparseMatrix;
use meridian_operators::solver::MinQuadWithFixed;
use rayon::prelude::*;

use super::mvc::per_point;
use super::{Cage, Outside};
use crate::error::{DeformError, Result};

/// The resolutions [`HarmonicCage::new`] accepts (cells along the longest axis).
pub const RESOLUTIONS: std::ops::RangeInclusive<usize> = 4..=256;

const NONE: u32 = u32::MAX;

/// Harmonic coordinates of a cage, tabulated on a grid (see the module docs).
///
/// ```
/// use meridian_deformation::cage::{Cage, HarmonicCage, Outside};
/// use meridian_mesh_core::nalgebra::{Point3, Vector3};
/// let cage = Cage::new(meridian_mesh_core::shapes::cube()?)?; // [−½, ½]³
/// let hc = HarmonicCage::new(&cage, 16)?;
/// // Stretch the cage along x: the points stretch with it (linear precision).
/// let moved: Vec<Point3<f64>> = cage.mesh().positions().iter().map(|p| Point3::new(2.0 * p.x, p.y, p.z)).collect();
/// let x = Point3::new(0.1, -0.2, 0.3);
/// let out = hc.deform(&moved, &[x], Outside::Refuse)?;
/// assert!((out[0] - Point3::new(0.2, -0.2, 0.3)).norm() < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct HarmonicCage {
    cage: Cage,
    origin: Point3<f64>,
    spacing: f64,
    dims: [usize; 3],
    /// Per grid node, its row in `values`, or `NONE` (not inside, not in the band).
    row: Vec<u32>,
    /// `active nodes × cage vertices`.
    values: Mat<f64>,
}

impl std::fmt::Debug for HarmonicCage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HarmonicCage")
            .field("dims", &self.dims)
            .field("spacing", &self.spacing)
            .field("active_nodes", &self.values.nrows())
            .field("cage_vertices", &self.values.ncols())
            .finish()
    }
}

impl HarmonicCage {
    /// Tabulates the coordinates of `cage` with `resolution` cells along its longest axis.
    ///
    /// # Errors
    /// [`DeformError::InvalidParameter`] for a resolution outside [`RESOLUTIONS`];
    /// [`DeformError::Mesh`] when the table would not fit in memory (lower the resolution);
    /// [`DeformError::Operators`] if the factorisation fails; [`DeformError::NonFinite`] from
    /// the band's mean value coordinates.
    pub fn new(cage: &Cage, resolution: usize) -> Result<Self> {
        if !RESOLUTIONS.contains(&resolution) {
            return Err(DeformError::InvalidParameter {
                name: "resolution",
                reason: format!(
                    "the grid takes {} to {} cells along the cage's longest side, got {resolution}",
                    RESOLUTIONS.start(),
                    RESOLUTIONS.end()
                ),
            });
        }
        let bb = meridian_mesh_core::geometry::bounding_box(cage.mesh());
        let ext = bb.max - bb.min;
        let spacing = ext.max() / resolution as f64;
        let origin = bb.min - Vector3::repeat(spacing);
        // Nodes: the cells over the box plus one cell of padding each side.
        let dims = [0, 1, 2].map(|k| (ext[k] / spacing).ceil() as usize + 3);
        let n_nodes = dims[0] * dims[1] * dims[2];
        let nc = cage.n_vertices();
        // The Cholesky factor of a 3D grid Laplacian grows like n^(4/3) under nested dissection:
        // measured 1.4 GB peak for ~1.6e5 unknowns (spot in its box at resolution 64), ~20
        // n^(4/3) values; the grid's node count bounds the unknowns.
        let factor = 20.0 * (n_nodes as f64).powf(4.0 / 3.0);
        MemoryNeed::new(
            "the harmonic cage coordinates' grid and factor",
            "a lower grid resolution",
        )
        .array::<f64>(count(&[n_nodes, 4]))
        .array::<f64>(count(&[n_nodes, nc]).saturating_mul(3))
        .array::<f64>(factor.min(u128::MAX as f64) as u128)
        .check()?;
        let node = |i: usize, j: usize, k: usize| i + dims[0] * (j + dims[1] * k);
        let at = |i: usize, j: usize, k: usize| {
            origin + Vector3::new(i as f64, j as f64, k as f64) * spacing
        };
        let points: Vec<Point3<f64>> = (0..n_nodes)
            .map(|n| at(n % dims[0], (n / dims[0]) % dims[1], n / (dims[0] * dims[1])))
            .collect();
        let inside: Vec<bool> = per_point(cage, &points, Outside::Allow, |_, w| w >= 0.5)?;
        // The band: outside nodes with an inside node among their 26 neighbours.
        let band: Vec<bool> = (0..n_nodes)
            .into_par_iter()
            .map(|n| {
                let (i, j, k) = (n % dims[0], (n / dims[0]) % dims[1], n / (dims[0] * dims[1]));
                !inside[n]
                    && neighbours(dims, (i, j, k), true).any(|(a, b, c)| inside[node(a, b, c)])
            })
            .collect();
        // Rows: the band first (the fixed values), then the inside nodes.
        let mut row = vec![NONE; n_nodes];
        let mut next = 0u32;
        for flag in [&band, &inside] {
            for n in 0..n_nodes {
                if flag[n] {
                    row[n] = next;
                    next += 1;
                }
            }
        }
        let n_band = band.iter().filter(|&&b| b).count();
        let n_active = next as usize;
        // The 7-point graph Laplacian over the edges with an inside end (every neighbour of an
        // inside node is active, so its row is the full stencil).
        let mut t = Vec::new();
        for n in 0..n_nodes {
            if !inside[n] {
                continue;
            }
            let (i, j, k) = (n % dims[0], (n / dims[0]) % dims[1], n / (dims[0] * dims[1]));
            let r = row[n];
            for (a, b, c) in neighbours(dims, (i, j, k), false) {
                let m = node(a, b, c);
                // Each inside–inside edge once (from its lower end); inside–band edges here.
                if inside[m] && m < n {
                    continue;
                }
                let s = row[m];
                t.push(Triplet::new(r, s, -1.0));
                t.push(Triplet::new(s, r, -1.0));
                t.push(Triplet::new(r, r, 1.0));
                t.push(Triplet::new(s, s, 1.0));
            }
        }
        let a = SparseMatrix::try_new_from_triplets(n_active, n_active, &t).map_err(|e| {
            DeformError::InvalidParameter {
                name: "resolution",
                reason: format!("the grid Laplacian could not be assembled: {e:?}"),
            }
        })?;
        let band_points: Vec<Point3<f64>> =
            (0..n_nodes).filter(|&n| band[n]).map(|n| points[n]).collect();
        let band_values = per_point(cage, &band_points, Outside::Allow, |l, _| l.to_vec())?;
        let known: Vec<u32> = (0..n_band as u32).collect();
        let solver = MinQuadWithFixed::new(&a, &known, None)?;
        let y = Mat::from_fn(n_band, nc, |r, j| band_values[r][j]);
        let b = Mat::<f64>::zeros(n_active, nc);
        let values = solver.solve(b.as_ref(), y.as_ref(), None)?;
        Ok(Self { cage: cage.clone(), origin, spacing, dims, row, values })
    }

    /// The grid: origin, spacing, nodes per axis.
    pub fn grid(&self) -> (Point3<f64>, f64, [usize; 3]) {
        (self.origin, self.spacing, self.dims)
    }

    /// The dense `points × cage vertices` coordinates; each row sums to one.
    ///
    /// # Errors
    /// [`DeformError::InvalidParameter`] for a non-finite point or one whose grid cell has a
    /// corner neither inside nor next to the cage (outside the grid's band: a thin part of the
    /// cage needs a higher resolution), [`DeformError::OutsideCage`] under
    /// [`Outside::Refuse`].
    pub fn coordinates(&self, points: &[Point3<f64>], outside: Outside) -> Result<Mat<f64>> {
        let nc = self.values.ncols();
        MemoryNeed::new("the harmonic coordinates of the points", "fewer points")
            .array::<f64>(count(&[points.len(), nc]))
            .check()?;
        let cells = self.cells(points, outside)?;
        let mut out = Mat::<f64>::zeros(points.len(), nc);
        for (p, corners) in cells.iter().enumerate() {
            for &(r, w) in corners {
                for j in 0..nc {
                    out[(p, j)] += w * self.values[(r as usize, j)];
                }
            }
        }
        Ok(out)
    }

    /// Moves `points` with the cage moved to `deformed` (one position per cage vertex).
    ///
    /// # Errors
    /// [`DeformError::LengthMismatch`], [`DeformError::InvalidParameter`] for a non-finite
    /// position, and as [`HarmonicCage::coordinates`].
    pub fn deform(
        &self,
        deformed: &[Point3<f64>],
        points: &[Point3<f64>],
        outside: Outside,
    ) -> Result<Vec<Point3<f64>>> {
        if deformed.len() != self.values.ncols() {
            return Err(DeformError::LengthMismatch {
                what: "vertices of the deformed cage",
                expected: self.values.ncols(),
                got: deformed.len(),
            });
        }
        if let Some(j) = deformed.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
            return Err(DeformError::InvalidParameter {
                name: "deformed_cage",
                reason: format!("vertex {j} of the deformed cage is not finite"),
            });
        }
        // The deformed grid nodes once, then trilinear interpolation per point.
        let nodes: Vec<Vector3<f64>> = (0..self.values.nrows())
            .into_par_iter()
            .map(|r| {
                deformed
                    .iter()
                    .enumerate()
                    .fold(Vector3::zeros(), |acc, (j, c)| acc + c.coords * self.values[(r, j)])
            })
            .collect();
        let cells = self.cells(points, outside)?;
        Ok(cells
            .par_iter()
            .map(|corners| {
                Point3::from(
                    corners
                        .iter()
                        .fold(Vector3::zeros(), |acc, &(r, w)| acc + nodes[r as usize] * w),
                )
            })
            .collect())
    }

    /// Each point's eight grid corners (rows of `values`) with their trilinear weights.
    fn cells(&self, points: &[Point3<f64>], outside: Outside) -> Result<Vec<[(u32, f64); 8]>> {
        if let Some(i) = points.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
            return Err(DeformError::InvalidParameter {
                name: "points",
                reason: format!("point {i} is not finite"),
            });
        }
        if outside == Outside::Refuse {
            // The winding number alone decides, as for mean value coordinates.
            let winding = per_point(&self.cage, points, Outside::Allow, |_, w| w)?;
            if let Some(i) = winding.iter().position(|&w| w < 0.5) {
                return Err(DeformError::OutsideCage { point: i, winding: winding[i] });
            }
        }
        let d = self.dims;
        points
            .par_iter()
            .enumerate()
            .map(|(i, p)| {
                let g = (p - self.origin) / self.spacing;
                let mut base = [0usize; 3];
                let mut frac = [0.0f64; 3];
                for k in 0..3 {
                    let c = g[k].floor();
                    let hi = (d[k] - 2) as f64;
                    let c = c.clamp(0.0, hi);
                    base[k] = c as usize;
                    frac[k] = (g[k] - c).clamp(0.0, 1.0);
                }
                let mut out = [(0u32, 0.0f64); 8];
                for (c, slot) in out.iter_mut().enumerate() {
                    let (a, b, e) = (c & 1, (c >> 1) & 1, (c >> 2) & 1);
                    let n = (base[0] + a) + d[0] * ((base[1] + b) + d[1] * (base[2] + e));
                    let w = [a, b, e]
                        .iter()
                        .zip(frac)
                        .map(|(&s, f)| if s == 1 { f } else { 1.0 - f })
                        .product::<f64>();
                    let r = self.row[n];
                    if r == NONE {
                        return Err(DeformError::InvalidParameter {
                            name: "resolution",
                            reason: format!(
                                "point {i} lies in a grid cell reaching beyond the band next to \
                                 the cage (a part thinner than a cell, or far outside): raise \
                                 the resolution"
                            ),
                        });
                    }
                    *slot = (r, w);
                }
                Ok(out)
            })
            .collect()
    }
}

/// The grid neighbours of node `(i, j, k)`: the 6 face neighbours, or all 26 when `all`.
fn neighbours(
    d: [usize; 3],
    (i, j, k): (usize, usize, usize),
    all: bool,
) -> impl Iterator<Item = (usize, usize, usize)> {
    (0..27)
        .map(|c| ((c % 3) as isize - 1, ((c / 3) % 3) as isize - 1, (c / 9) as isize - 1))
        .filter(move |&(a, b, c)| {
            let moved = a.abs() + b.abs() + c.abs();
            moved > 0 && (all || moved == 1)
        })
        .filter_map(move |s| shifted(d, (i, j, k), s))
}

/// `(i, j, k) + s`, when inside the grid.
fn shifted(
    d: [usize; 3],
    (i, j, k): (usize, usize, usize),
    (a, b, c): (isize, isize, isize),
) -> Option<(usize, usize, usize)> {
    let f = |x: usize, s: isize, n: usize| {
        let y = x.checked_add_signed(s)?;
        (y < n).then_some(y)
    };
    Some((f(i, a, d[0])?, f(j, b, d[1])?, f(k, c, d[2])?))
}
