//! Meshes from a code: the network on a regular grid of `[−1, 1]³`, marching cubes (mesh-core),
//! and DeepSDF's Chamfer distance to a reference.
//!
//! The grid is evaluated coarse to fine: first every [`BLOCK`]-th point per axis, then all points
//! of each block whose corner values come within `band · (block diagonal)` of zero; the other
//! blocks lie wholly on one side of the surface and are filled by trilinear interpolation of
//! their corners (which keeps their sign). With `band = 2` a field changing at most twice as fast
//! as a distance is evaluated exactly wherever the surface can be; [`Extraction::dense`] evaluates
//! every point.

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::marching::{Grid, marching_cubes};
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_mesh_core::sampling::sample_uniform;
use meridian_mesh_core::spatial::KdTree;
use rayon::prelude::*;

use crate::error::{NeuralSdfError, Result};
use crate::model::Model;

/// Grid points per coarse block edge.
pub const BLOCK: usize = 4;

/// How a code is turned into a mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extraction {
    /// Grid points per axis over `[−1, 1]` (128).
    pub resolution: usize,
    /// Safety factor of the coarse-to-fine test (2.0); 0 evaluates every point.
    pub band: f64,
    /// Largest memory the grid may take, in bytes (4 GiB).
    pub max_bytes: u128,
}

impl Default for Extraction {
    fn default() -> Self {
        Self { resolution: 128, band: 2.0, max_bytes: 4 << 30 }
    }
}

impl Extraction {
    /// Every grid point evaluated.
    pub fn dense(resolution: usize) -> Self {
        Self { resolution, band: 0.0, ..Self::default() }
    }
}

/// The grid of `[−1, 1]³` with `n` points per axis.
///
/// # Errors
/// [`NeuralSdfError::InvalidParameter`] below 2 points; [`NeuralSdfError::TooLarge`] beyond
/// `max_bytes` (16 bytes per point); [`meridian_mesh_core::MeshError::OutOfMemory`] beyond the
/// memory limit of [`meridian_mesh_core::memory`].
pub fn grid(params: &Extraction) -> Result<Grid> {
    let n = params.resolution;
    if n < 2 {
        return Err(NeuralSdfError::InvalidParameter {
            name: "resolution",
            reason: format!("the grid needs at least 2 points per axis, got {n}"),
        });
    }
    let bytes = (n as u128).pow(3) * 16;
    if bytes > params.max_bytes {
        return Err(NeuralSdfError::TooLarge {
            what: format!("a grid of {n}³ points"),
            bytes,
            limit: params.max_bytes,
        });
    }
    // And against the memory the machine has (or `--max-memory`): the values and the
    // marching-cubes pass over them.
    meridian_mesh_core::memory::MemoryNeed::new(
        format!("a {n}³ extraction grid"),
        "lower the grid resolution",
    )
    .items(meridian_mesh_core::memory::count(&[n, n, n]), 16)
    .check()?;
    let h = 2.0 / (n - 1) as f64;
    Ok(Grid::new(Point3::new(-1.0, -1.0, -1.0), Vector3::repeat(h), [n, n, n])?)
}

fn to_f32(p: Point3<f64>) -> [f32; 3] {
    [p.x as f32, p.y as f32, p.z as f32]
}

/// The network's values for code `z` at every point of [`grid`], in the grid's order.
///
/// # Errors
/// As [`grid`] and [`Model::evaluate`].
pub fn sdf_grid(model: &Model, z: &[f32], params: &Extraction) -> Result<(Grid, Vec<f64>)> {
    let g = grid(params)?;
    let n = params.resolution;
    let at = |i: usize, j: usize, k: usize| to_f32(g.point(i, j, k));
    if params.band <= 0.0 || n <= 2 * BLOCK {
        let pts: Vec<[f32; 3]> =
            (0..g.len()).map(|m| at(m % n, (m / n) % n, m / (n * n))).collect();
        let v = model.evaluate(z, &pts)?;
        return Ok((g, v.into_iter().map(f64::from).collect()));
    }
    // Coarse lattice: every BLOCK-th index and the last.
    let mut coarse: Vec<usize> = (0..n).step_by(BLOCK).collect();
    if coarse.last() != Some(&(n - 1)) {
        coarse.push(n - 1);
    }
    let c = coarse.len();
    let mut cpts = Vec::with_capacity(c * c * c);
    for &k in &coarse {
        for &j in &coarse {
            for &i in &coarse {
                cpts.push(at(i, j, k));
            }
        }
    }
    let cval = model.evaluate(z, &cpts)?;
    let cv = |a: usize, b: usize, d: usize| cval[a + c * (b + c * d)];
    let h = 2.0 / (n - 1) as f64;
    // Which blocks straddle (or may straddle) the surface.
    let blocks = c - 1;
    let near: Vec<bool> = (0..blocks * blocks * blocks)
        .into_par_iter()
        .map(|b| {
            let (bi, bj, bk) = (b % blocks, (b / blocks) % blocks, b / (blocks * blocks));
            let span = (coarse[bi + 1] - coarse[bi]) as f64 * h;
            let diag = span * 3f64.sqrt();
            let mut min = f64::INFINITY;
            let mut pos = false;
            let mut neg = false;
            for corner in 0..8 {
                let v =
                    f64::from(cv(bi + (corner & 1), bj + (corner >> 1 & 1), bk + (corner >> 2)));
                min = min.min(v.abs());
                pos |= v >= 0.0;
                neg |= v < 0.0;
            }
            (pos && neg) || min < params.band * diag
        })
        .collect();
    // Block of a fine index along one axis (the last index belongs to the last block).
    let block_of: Vec<usize> = (0..n).map(|i| (i / BLOCK).min(blocks - 1)).collect();
    let in_near = |i: usize, j: usize, k: usize| {
        // A point on a block face belongs to every block touching it: evaluate it if any is near.
        let lo = |x: usize| {
            if x % BLOCK == 0 && x > 0 { (x / BLOCK - 1).min(blocks - 1) } else { block_of[x] }
        };
        let (i0, i1, j0, j1, k0, k1) = (lo(i), block_of[i], lo(j), block_of[j], lo(k), block_of[k]);
        for bk in k0..=k1 {
            for bj in j0..=j1 {
                for bi in i0..=i1 {
                    if near[bi + blocks * (bj + blocks * bk)] {
                        return true;
                    }
                }
            }
        }
        false
    };
    let len = g.len();
    let exact: Vec<usize> =
        (0..len).into_par_iter().filter(|&m| in_near(m % n, (m / n) % n, m / (n * n))).collect();
    let pts: Vec<[f32; 3]> =
        exact.par_iter().map(|&m| at(m % n, (m / n) % n, m / (n * n))).collect();
    let ev = model.evaluate(z, &pts)?;
    // Trilinear fill of everything, then the exact values on top.
    let mut values: Vec<f64> = (0..len)
        .into_par_iter()
        .map(|m| {
            let (i, j, k) = (m % n, (m / n) % n, m / (n * n));
            let (bi, bj, bk) = (block_of[i], block_of[j], block_of[k]);
            let t =
                |x: usize, b: usize| (x - coarse[b]) as f64 / (coarse[b + 1] - coarse[b]) as f64;
            let (u, v, w) = (t(i, bi), t(j, bj), t(k, bk));
            let mut s = 0.0;
            for corner in 0..8 {
                let (a, b, d) = (corner & 1, corner >> 1 & 1, corner >> 2);
                let wt = (if a == 1 { u } else { 1.0 - u })
                    * (if b == 1 { v } else { 1.0 - v })
                    * (if d == 1 { w } else { 1.0 - w });
                s += wt * f64::from(cv(bi + a, bj + b, bk + d));
            }
            s
        })
        .collect();
    for (&m, v) in exact.iter().zip(ev) {
        values[m] = f64::from(v);
    }
    Ok((g, values))
}

/// The zero level set of code `z`, in the normalised cube.
///
/// # Errors
/// As [`sdf_grid`]; mesh-core's [`meridian_mesh_core::MeshError::Empty`] when the network's
/// field has no zero crossing on the grid.
pub fn extract(model: &Model, z: &[f32], params: &Extraction) -> Result<TriMesh> {
    let (g, values) = sdf_grid(model, z, params)?;
    Ok(marching_cubes(&g, &values, 0.0)?)
}

/// DeepSDF's Chamfer distance: `n` uniform surface samples on each mesh, the mean squared
/// distance from each sample set to the nearest sample of the other, summed over both ways.
///
/// # Errors
/// Mesh-core errors for zero-area meshes or `n = 0`.
pub fn chamfer(a: &TriMesh, b: &TriMesh, n: usize, seed: u64) -> Result<f64> {
    if n == 0 {
        return Err(NeuralSdfError::InvalidArgument("Chamfer needs at least one sample".into()));
    }
    let pa: Vec<Point3<f64>> = sample_uniform(a, n, seed)?.into_iter().map(|s| s.point).collect();
    let pb: Vec<Point3<f64>> =
        sample_uniform(b, n, seed.wrapping_add(1))?.into_iter().map(|s| s.point).collect();
    let one_way = |from: &[Point3<f64>], to: &[Point3<f64>]| -> Result<f64> {
        let tree = KdTree::new(to)?;
        let d: Vec<f64> = from
            .par_iter()
            .map(|p| {
                tree.nearest(p, None).map(|nb| nb.map_or(f64::INFINITY, |n| n.distance_squared))
            })
            .collect::<std::result::Result<_, _>>()?;
        Ok(meridian_mesh_core::par::sum_in_order(&d) / d.len() as f64)
    };
    Ok(one_way(&pa, &pb)? + one_way(&pb, &pa)?)
}

#[cfg(test)]
#[path = "extract_tests.rs"]
mod tests;
