//! k nearest neighbours over a uniform grid of occupied cells (sorted cell keys, binary search),
//! enough for the per-point area estimate until the spatial layer's kd-tree is available.

use nalgebra::Point3;

/// Points bucketed by grid cell.
pub(crate) struct Grid {
    lo: [f64; 3],
    h: f64,
    dims: [i64; 3],
    /// Sorted keys of occupied cells, with `starts[i]..starts[i + 1]` their range in `points`.
    keys: Vec<u64>,
    starts: Vec<u32>,
    points: Vec<u32>,
}

impl Grid {
    /// A grid whose cell edge is about twice the mean spacing of points on a surface whose area is
    /// of the order of the bounding box's: a few points per occupied cell.
    pub(crate) fn new(pos: &[Point3<f64>]) -> Self {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in pos {
            for d in 0..3 {
                lo[d] = lo[d].min(p[d]);
                hi[d] = hi[d].max(p[d]);
            }
        }
        let e = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
        let box_area = 2.0 * (e[0] * e[1] + e[1] * e[2] + e[0] * e[2]);
        let diag = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
        let mut h = 2.0 * (box_area / pos.len() as f64).sqrt();
        if h.is_nan() || h <= 0.0 {
            // Collinear or coincident points.
            h = if diag > 0.0 { diag / pos.len() as f64 } else { 1.0 };
        }
        // Keep the key space within u64 (2^21 cells per axis).
        h = h.max(diag / 2e6);
        let dims = e.map(|x| (x / h).floor() as i64 + 1);
        let mut keyed: Vec<(u64, u32)> =
            pos.iter().enumerate().map(|(i, p)| (key(cell(&lo, h, p), dims), i as u32)).collect();
        keyed.sort_unstable();
        let mut keys = Vec::new();
        let mut starts = Vec::new();
        for (i, &(k, _)) in keyed.iter().enumerate() {
            if keys.last() != Some(&k) {
                keys.push(k);
                starts.push(i as u32);
            }
        }
        starts.push(keyed.len() as u32);
        Self { lo, h, dims, keys, starts, points: keyed.into_iter().map(|(_, i)| i).collect() }
    }

    /// The `out.len()` nearest points to point `me` other than itself, nearest first, written to
    /// `out` as `(squared distance, index)`; returns how many were found.
    pub(crate) fn nearest(&self, pos: &[Point3<f64>], me: usize, out: &mut [(f64, u32)]) -> usize {
        let k = out.len();
        let q = pos[me];
        let c = cell(&self.lo, self.h, &q);
        let mut found = 0;
        let max_shell = self.dims.iter().copied().max().unwrap_or(1);
        for s in 0..=max_shell {
            for dx in -s..=s {
                for dy in -s..=s {
                    for dz in -s..=s {
                        if dx.abs().max(dy.abs()).max(dz.abs()) != s {
                            continue;
                        }
                        let cc = [c[0] + dx, c[1] + dy, c[2] + dz];
                        if (0..3).any(|d| cc[d] < 0 || cc[d] >= self.dims[d]) {
                            continue;
                        }
                        let Ok(slot) = self.keys.binary_search(&key(cc, self.dims)) else {
                            continue;
                        };
                        let range = self.starts[slot] as usize..self.starts[slot + 1] as usize;
                        for &j in &self.points[range] {
                            if j as usize == me {
                                continue;
                            }
                            let d2 = (pos[j as usize] - q).norm_squared();
                            if found < k {
                                found += 1;
                            } else if d2 >= out[k - 1].0 {
                                continue;
                            }
                            // Insert in order (k is small).
                            let mut i = found - 1;
                            while i > 0 && (out[i - 1].0, out[i - 1].1) > (d2, j) {
                                out[i] = out[i - 1];
                                i -= 1;
                            }
                            out[i] = (d2, j);
                        }
                    }
                }
            }
            // Every point of shell s + 1 is at least s·h away.
            let reach = s as f64 * self.h;
            if found == k && out[k - 1].0 <= reach * reach {
                break;
            }
        }
        found
    }
}

fn cell(lo: &[f64; 3], h: f64, p: &Point3<f64>) -> [i64; 3] {
    [0, 1, 2].map(|d| ((p[d] - lo[d]) / h).floor() as i64)
}

fn key(c: [i64; 3], dims: [i64; 3]) -> u64 {
    ((c[2] * dims[1] + c[1]) * dims[0] + c[0]) as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_brute_force() {
        let pos: Vec<Point3<f64>> = (0..500)
            .map(|i| {
                let t = i as f64 * 0.37;
                Point3::new(t.sin() * 2.0, (t * 1.7).cos(), (t * 0.3).sin() * 0.5)
            })
            .collect();
        let g = Grid::new(&pos);
        let mut out = [(0.0, 0u32); 7];
        for me in [0usize, 17, 250, 499] {
            assert_eq!(g.nearest(&pos, me, &mut out), 7);
            let mut all: Vec<(f64, u32)> = (0..pos.len())
                .filter(|&j| j != me)
                .map(|j| ((pos[j] - pos[me]).norm_squared(), j as u32))
                .collect();
            all.sort_by(|a, b| a.partial_cmp(b).expect("finite"));
            assert_eq!(&all[..7], &out[..]);
        }
    }
}
