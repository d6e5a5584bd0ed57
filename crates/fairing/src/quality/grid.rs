//! A uniform grid over a point set for exact nearest-point queries (the vertex-to-vertex
//! distances; point-to-surface distances use the spatial layer's BVH).

use nalgebra::Vector3;

/// Points bucketed in a uniform grid of about two points per cell (CSR layout).
pub(crate) struct PointGrid<'a> {
    points: &'a [Vector3<f64>],
    lo: Vector3<f64>,
    h: f64,
    dims: [usize; 3],
    offsets: Vec<u32>,
    items: Vec<u32>,
}

impl<'a> PointGrid<'a> {
    /// # Panics
    /// If `points` is empty (the callers pass mesh vertices, never empty).
    pub(crate) fn new(points: &'a [Vector3<f64>]) -> Self {
        let (mut lo, mut hi) = (points[0], points[0]);
        for p in points {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let ext = hi - lo;
        let vol = ext.iter().map(|e| e.max(1e-300)).product::<f64>();
        let cells = (points.len() as f64 / 2.0).max(1.0);
        let mut h = (vol / cells).cbrt();
        // Flat or thin sets: no more cells along an axis than points.
        h = h.max(ext.max() / points.len() as f64).max(f64::MIN_POSITIVE);
        let dims = [0, 1, 2].map(|a| ((ext[a] / h).floor() as usize + 1).min(1 << 20));
        let cell_of = |p: &Vector3<f64>| -> usize {
            let c = [0, 1, 2].map(|a| (((p[a] - lo[a]) / h) as usize).min(dims[a] - 1));
            (c[2] * dims[1] + c[1]) * dims[0] + c[0]
        };
        let n_cells = dims[0] * dims[1] * dims[2];
        let mut offsets = vec![0u32; n_cells + 1];
        for p in points {
            offsets[cell_of(p) + 1] += 1;
        }
        for i in 0..n_cells {
            offsets[i + 1] += offsets[i];
        }
        let mut fill = offsets.clone();
        let mut items = vec![0u32; points.len()];
        for (i, p) in points.iter().enumerate() {
            let c = cell_of(p);
            items[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        Self { points, lo, h, dims, offsets, items }
    }

    /// Distance from `q` to the nearest point of the set.
    pub(crate) fn nearest_distance(&self, q: &Vector3<f64>) -> f64 {
        let c = [0, 1, 2].map(|a| {
            let x = ((q[a] - self.lo[a]) / self.h).floor();
            x.clamp(0.0, (self.dims[a] - 1) as f64) as i64
        });
        let mut best = f64::INFINITY;
        let max_ring = *self.dims.iter().max().unwrap_or(&1) as i64;
        for r in 0..=max_ring {
            let range = |a: usize| (c[a] - r).max(0)..=(c[a] + r).min(self.dims[a] as i64 - 1);
            for k in range(2) {
                for j in range(1) {
                    for i in range(0) {
                        let ring = (i - c[0]).abs().max((j - c[1]).abs()).max((k - c[2]).abs());
                        if ring != r {
                            continue;
                        }
                        let cell =
                            ((k as usize * self.dims[1]) + j as usize) * self.dims[0] + i as usize;
                        for &p in &self.items
                            [self.offsets[cell] as usize..self.offsets[cell + 1] as usize]
                        {
                            best = best.min((self.points[p as usize] - q).norm_squared());
                        }
                    }
                }
            }
            // Every point in ring r + 1 or beyond is at least r·h away from q.
            let bound = r as f64 * self.h;
            if best.is_finite() && best.sqrt() <= bound {
                break;
            }
        }
        best.sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn matches_brute_force() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(1);
        let pts: Vec<Vector3<f64>> =
            (0..500).map(|_| Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0))).collect();
        let grid = PointGrid::new(&pts);
        for _ in 0..200 {
            let q = Vector3::from_fn(|_, _| rng.random_range(-1.5..1.5));
            let brute = pts.iter().map(|p| (p - q).norm()).fold(f64::INFINITY, f64::min);
            assert_eq!(grid.nearest_distance(&q), brute);
        }
        // A flat set.
        let flat: Vec<Vector3<f64>> = pts.iter().map(|p| Vector3::new(p.x, p.y, 0.0)).collect();
        let grid = PointGrid::new(&flat);
        let q = Vector3::new(0.1, 0.2, 0.3);
        let brute = flat.iter().map(|p| (p - q).norm()).fold(f64::INFINITY, f64::min);
        assert_eq!(grid.nearest_distance(&q), brute);
    }
}
