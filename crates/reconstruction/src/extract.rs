//! Extraction of the indicator's level set on the finest depth's virtual grid, following the
//! surface from the cells with samples: only cells the level set crosses are visited, and every
//! grid point has one value (read from the finest depth that holds it), so the mesh has no
//! cracks where the octree changes depth.

use std::collections::{HashMap, HashSet};

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::marching::{SparseCell, marching_cubes_sparse};
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use rayon::prelude::*;

use crate::error::{ReconstructionError, Result};
use crate::poisson::{Cube, Indicator};

#[inline]
fn key(p: [i64; 3]) -> u64 {
    (p[0] as u64) | ((p[1] as u64) << 21) | ((p[2] as u64) << 42)
}

/// Extracts the surface `χ = iso`, oriented outwards (χ is larger inside).
pub(crate) fn extract(
    chi: &Indicator,
    cube: &Cube,
    seeds: &[[f64; 3]],
    iso: f64,
) -> Result<TriMesh> {
    let d = chi.depth();
    let n = 1i64 << d;
    let unit_of = |g: [i64; 3]| g.map(|x| x as f64 / n as f64);
    let mut values: HashMap<u64, f64> = HashMap::new();
    let mut visited: HashSet<u64> = HashSet::new();
    let mut frontier: Vec<[i64; 3]> =
        seeds.iter().map(|p| p.map(|x| ((x * n as f64).floor() as i64).clamp(0, n - 1))).collect();
    frontier.sort_unstable();
    frontier.dedup();
    for c in &frontier {
        visited.insert(key(*c));
    }
    let mut cells: Vec<SparseCell> = Vec::new();
    while !frontier.is_empty() {
        // Values of the frontier's new corners, in parallel, in a fixed order.
        let mut need: Vec<[i64; 3]> = frontier
            .iter()
            .flat_map(|c| (0..8).map(move |o| corner(c, o)))
            .filter(|g| !values.contains_key(&key(*g)))
            .collect();
        need.sort_unstable();
        need.dedup();
        let got: Vec<f64> = need.par_iter().map(|g| chi.eval(&unit_of(*g))).collect();
        for (g, v) in need.iter().zip(got) {
            if !v.is_finite() {
                return Err(ReconstructionError::NoSurface);
            }
            values.insert(key(*g), v);
        }
        let mut next = Vec::new();
        for c in &frontier {
            let vals: [f64; 8] = std::array::from_fn(|o| values[&key(corner(c, o as u8))]);
            let inside = vals.map(|v| v > iso);
            if inside.iter().all(|&b| b) || inside.iter().all(|&b| !b) {
                continue;
            }
            // Negated: marching cubes orients towards increasing values, χ grows inwards.
            cells.push(SparseCell { corner: c.map(|x| x as u32), values: vals.map(|v| -v) });
            for (axis, side) in [(0, 0), (0, 1), (1, 0), (1, 1), (2, 0), (2, 1)] {
                let bit = 1u8 << axis;
                let face: Vec<bool> = (0..8u8)
                    .filter(|o| ((o & bit) != 0) == (side == 1))
                    .map(|o| inside[o as usize])
                    .collect();
                if face.iter().all(|&b| b) || face.iter().all(|&b| !b) {
                    continue;
                }
                let mut m = *c;
                m[axis] += if side == 1 { 1 } else { -1 };
                if m[axis] < 0 || m[axis] >= n {
                    continue;
                }
                if visited.insert(key(m)) {
                    next.push(m);
                }
            }
        }
        next.sort_unstable();
        frontier = next;
    }
    if cells.is_empty() {
        return Err(ReconstructionError::NoSurface);
    }
    let h = cube.side / n as f64;
    let mesh = marching_cubes_sparse(cube.origin, Vector3::repeat(h), &cells, -iso)?;
    Ok(mesh)
}

#[inline]
fn corner(c: &[i64; 3], o: u8) -> [i64; 3] {
    [c[0] + (o & 1) as i64, c[1] + ((o >> 1) & 1) as i64, c[2] + ((o >> 2) & 1) as i64]
}

/// The density at each vertex (samples per cell of the density depth, smoothed by the
/// B-splines), as PoissonRecon writes it.
pub(crate) fn vertex_density(chi: &Indicator, cube: &Cube, positions: &[Point3<f64>]) -> Vec<f64> {
    positions.par_iter().map(|p| chi.density(&cube.unit(p))).collect()
}
