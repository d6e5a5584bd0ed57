//! Meshes from a code: the network on a regular grid of `[−1, 1]³`, marching cubes (mesh-core),
//! and DeepSDF's Chamfer distance to a reference.
//!
//! The grid is evaluated coarse to fine, octree fashion: first the corners of blocks of
//! [`BLOCK`] grid steps; a block is split in eight (and its children's corners evaluated) when
//! its corners change sign or one comes within `band · (block diagonal)` of zero, down to single
//! cells. A block that is never split lies wholly on one side of the surface and its points are
//! filled by trilinear interpolation of its corners (which keeps their sign). The rule is
//! conservative for a field whose gradient stays below `2 · band` (4 with the default band of
//! 2: a signed distance has 1): from the nearest corner, no point of a block is farther than half
//! its diagonal, so such a field cannot reach zero inside. Splitting down to cells (rather than
//! evaluating every point of a near block) only skips what the same rule rules out at the finer
//! block size; [`Extraction::dense`] evaluates every point.

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::marching::{Grid, marching_cubes};
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_mesh_core::sampling::sample_uniform;
use meridian_mesh_core::spatial::KdTree;
use rayon::prelude::*;

use crate::error::{NeuralSdfError, Result};
use crate::model::Model;

/// Grid steps per edge of the coarsest blocks of the coarse-to-fine evaluation (a power of two).
pub const BLOCK: usize = 16;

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
    let at = |m: usize| to_f32(g.point(m % n, (m / n) % n, m / (n * n)));
    if params.band <= 0.0 || n <= 2 * BLOCK {
        let pts: Vec<[f32; 3]> = (0..g.len()).map(at).collect();
        let v = model.evaluate(z, &pts)?;
        return Ok((g, v.into_iter().map(f64::from).collect()));
    }
    let len = g.len();
    let index = |i: usize, j: usize, k: usize| i + n * (j + n * k);
    let mut values = vec![0.0f64; len];
    let mut known = vec![false; len];
    // Evaluates the listed points (not yet known, no repeats) in one batch.
    let evaluate = |points: Vec<usize>, values: &mut [f64], known: &mut [bool]| -> Result<()> {
        let pts: Vec<[f32; 3]> = points.par_iter().map(|&m| at(m)).collect();
        let v = model.evaluate(z, &pts)?;
        for (&m, v) in points.iter().zip(v) {
            values[m] = f64::from(v);
            known[m] = true;
        }
        Ok(())
    };
    // The top level: every BLOCK-th point per axis (and the last), blocks of BLOCK steps.
    let starts: Vec<usize> = (0..n - 1).step_by(BLOCK).collect();
    let mut blocks: Vec<[usize; 3]> = Vec::with_capacity(starts.len().pow(3));
    for &k in &starts {
        for &j in &starts {
            for &i in &starts {
                blocks.push([i, j, k]);
            }
        }
    }
    let hi = |lo: usize, s: usize| (lo + s).min(n - 1);
    let corners = |b: &[usize; 3], s: usize| {
        let [i, j, k] = *b;
        let (i1, j1, k1) = (hi(i, s), hi(j, s), hi(k, s));
        [i, i1, j, j1, k, k1]
    };
    let mut top: Vec<usize> = Vec::with_capacity(blocks.len() * 8);
    for b in &blocks {
        let [i0, i1, j0, j1, k0, k1] = corners(b, BLOCK);
        for c in 0..8 {
            let m = index(
                if c & 1 == 0 { i0 } else { i1 },
                if c & 2 == 0 { j0 } else { j1 },
                if c & 4 == 0 { k0 } else { k1 },
            );
            if !known[m] {
                known[m] = true;
                top.push(m);
            }
        }
    }
    evaluate(top, &mut values, &mut known)?;
    let h = 2.0 / (n - 1) as f64;
    let mut far: Vec<([usize; 3], usize)> = Vec::new();
    let mut s = BLOCK;
    loop {
        // Which blocks of edge `s` straddle (or may straddle) the surface: see the module docs.
        let diag = s as f64 * h * 3f64.sqrt();
        let near: Vec<bool> = blocks
            .par_iter()
            .map(|b| {
                let [i0, i1, j0, j1, k0, k1] = corners(b, s);
                let (mut min, mut pos, mut neg) = (f64::INFINITY, false, false);
                for c in 0..8 {
                    let v = values[index(
                        if c & 1 == 0 { i0 } else { i1 },
                        if c & 2 == 0 { j0 } else { j1 },
                        if c & 4 == 0 { k0 } else { k1 },
                    )];
                    min = min.min(v.abs());
                    pos |= v >= 0.0;
                    neg |= v < 0.0;
                }
                (pos && neg) || min < params.band * diag
            })
            .collect();
        far.extend(blocks.iter().zip(&near).filter(|(_, near)| !**near).map(|(b, _)| (*b, s)));
        if s == 1 {
            // The near blocks are cells: all their corners are known.
            break;
        }
        // Split every near block in eight (fewer at the grid's last index) and evaluate the new
        // corners, each once.
        let half = s / 2;
        let mut children = Vec::new();
        let mut fresh = Vec::new();
        for (b, _) in blocks.iter().zip(&near).filter(|(_, near)| **near) {
            let [i0, i1, j0, j1, k0, k1] = corners(b, s);
            let axis = |lo: usize, top: usize| {
                let mid = lo + half;
                if mid < top { [lo, mid, top] } else { [lo, top, top] }
            };
            let (xi, xj, xk) = (axis(i0, i1), axis(j0, j1), axis(k0, k1));
            for c in 0..8 {
                let (a, b2, d) = (c & 1, c >> 1 & 1, c >> 2);
                if (a == 1 && xi[1] == xi[2])
                    || (b2 == 1 && xj[1] == xj[2])
                    || (d == 1 && xk[1] == xk[2])
                {
                    continue;
                }
                children.push([xi[a], xj[b2], xk[d]]);
            }
            for &k in &xk {
                for &j in &xj {
                    for &i in &xi {
                        let m = index(i, j, k);
                        if !known[m] {
                            known[m] = true;
                            fresh.push(m);
                        }
                    }
                }
            }
        }
        evaluate(fresh, &mut values, &mut known)?;
        blocks = children;
        s = half;
    }
    // Every point not evaluated lies in one far block (blocks own their points half-open, the
    // last index closing the last block): trilinear interpolation of that block's corners,
    // which keeps their common sign.
    let fills: Vec<Vec<(usize, f64)>> = far
        .par_iter()
        .map(|&(b, s)| {
            let [i0, i1, j0, j1, k0, k1] = corners(&b, s);
            let end = |top: usize| if top == n - 1 { top + 1 } else { top };
            let cv = |a: usize, b2: usize, d: usize| {
                values[index(
                    if a == 0 { i0 } else { i1 },
                    if b2 == 0 { j0 } else { j1 },
                    if d == 0 { k0 } else { k1 },
                )]
            };
            let t = |x: usize, lo: usize, top: usize| (x - lo) as f64 / (top - lo) as f64;
            let mut out = Vec::new();
            for k in k0..end(k1) {
                for j in j0..end(j1) {
                    for i in i0..end(i1) {
                        let m = index(i, j, k);
                        if known[m] {
                            continue;
                        }
                        let (u, v, w) = (t(i, i0, i1), t(j, j0, j1), t(k, k0, k1));
                        let mut sum = 0.0;
                        for c in 0..8 {
                            let (a, b2, d) = (c & 1, c >> 1 & 1, c >> 2);
                            let wt = (if a == 1 { u } else { 1.0 - u })
                                * (if b2 == 1 { v } else { 1.0 - v })
                                * (if d == 1 { w } else { 1.0 - w });
                            sum += wt * cv(a, b2, d);
                        }
                        out.push((m, sum));
                    }
                }
            }
            out
        })
        .collect();
    for (m, v) in fills.into_iter().flatten() {
        values[m] = v;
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
