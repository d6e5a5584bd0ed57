//! Triangle coverage in fixed point: which sample centres a screen triangle covers.
//!
//! Vertices are snapped to 1/256 of a sample ([`to_fixed`]) and edge functions are evaluated in
//! `i64`, so coverage is exact: a sample centre on an edge shared by two triangles belongs to
//! exactly one of them (an antisymmetric tie rule on the edge direction, the role the top-left
//! rule plays on GPUs), and a closed mesh leaves no cracks and draws no sample twice. Sample
//! `(i, j)` has its centre at `(i + ½, j + ½)` in sample units, `y` down.

use std::ops::Range;

/// Fixed-point steps per sample.
pub const SUBSAMPLE: i64 = 256;

/// Largest fixed-point coordinate magnitude accepted (products of two stay far inside `i64`).
const LIMIT: i64 = 1 << 40;

/// `v` samples in fixed point (round to nearest).
pub fn to_fixed(v: f64) -> i64 {
    (v * SUBSAMPLE as f64).round() as i64
}

/// A non-degenerate screen triangle, ready to enumerate its samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Triangle {
    v: [[i64; 2]; 3],
    area2: i64,
    bias: [i64; 3],
    order: [usize; 3],
}

impl Triangle {
    /// The triangle of fixed-point vertices `p`; `None` when it has zero area or a coordinate
    /// beyond ±2⁴⁰ (far outside any image; the caller's camera keeps meshes in the frame).
    pub fn new(p: [[i64; 2]; 3]) -> Option<Self> {
        if p.iter().flatten().any(|c| c.abs() > LIMIT) {
            return None;
        }
        let area = |v: &[[i64; 2]; 3]| {
            (v[1][0] - v[0][0]) * (v[2][1] - v[0][1]) - (v[1][1] - v[0][1]) * (v[2][0] - v[0][0])
        };
        let (v, order) = match area(&p) {
            0 => return None,
            a if a > 0 => (p, [0, 1, 2]),
            _ => ([p[0], p[2], p[1]], [0, 2, 1]),
        };
        let mut bias = [0; 3];
        for (k, b) in bias.iter_mut().enumerate() {
            let (a, c) = (v[(k + 1) % 3], v[(k + 2) % 3]);
            let (dx, dy) = (c[0] - a[0], c[1] - a[1]);
            // Ties on this edge go to the triangle that runs it "downwards" (or leftwards when
            // horizontal); its neighbour runs it the other way and excludes them.
            *b = if dy > 0 || (dy == 0 && dx < 0) { 0 } else { -1 };
        }
        Some(Self { v, area2: area(&v), bias, order })
    }

    /// Twice the area in fixed-point units squared (positive).
    pub fn area2(&self) -> i64 {
        self.area2
    }

    /// Where the vertices went: internal vertex `k` is the caller's vertex `order[k]` (the
    /// second and third are swapped for a clockwise triangle).
    pub fn order(&self) -> [usize; 3] {
        self.order
    }

    /// The range of sample rows whose centres the triangle's bounding box spans (maybe empty).
    pub fn rows(&self) -> Range<i64> {
        let (lo, hi) = self.span(1);
        lo..hi + 1
    }

    fn span(&self, axis: usize) -> (i64, i64) {
        let lo = self.v.iter().map(|p| p[axis]).min().unwrap_or(0);
        let hi = self.v.iter().map(|p| p[axis]).max().unwrap_or(0);
        let half = SUBSAMPLE / 2;
        (-(half - lo).div_euclid(SUBSAMPLE), (hi - half).div_euclid(SUBSAMPLE))
    }

    /// Calls `f(i, j, e)` for every covered sample with `i` in `cols` and `j` in `rows`, in row
    /// then column order; `e[k]` is the edge function opposite internal vertex `k` (its
    /// barycentric coordinate times [`Self::area2`]).
    pub fn for_each_sample(
        &self,
        cols: Range<i64>,
        rows: Range<i64>,
        mut f: impl FnMut(i64, i64, [i64; 3]),
    ) {
        let (x0, x1) = self.span(0);
        let (y0, y1) = self.span(1);
        let (x0, x1) = (x0.max(cols.start), x1.min(cols.end - 1));
        let (y0, y1) = (y0.max(rows.start), y1.min(rows.end - 1));
        if x0 > x1 || y0 > y1 {
            return;
        }
        let v = &self.v;
        let edge = |k: usize, px: i64, py: i64| {
            let (a, c) = (v[(k + 1) % 3], v[(k + 2) % 3]);
            (c[0] - a[0]) * (py - a[1]) - (c[1] - a[1]) * (px - a[0])
        };
        let step: [i64; 3] =
            std::array::from_fn(|k| -(v[(k + 2) % 3][1] - v[(k + 1) % 3][1]) * SUBSAMPLE);
        let centre = |i: i64| i * SUBSAMPLE + SUBSAMPLE / 2;
        for j in y0..=y1 {
            let mut e: [i64; 3] = std::array::from_fn(|k| edge(k, centre(x0), centre(j)));
            for i in x0..=x1 {
                if (0..3).all(|k| e[k] + self.bias[k] >= 0) {
                    f(i, j, e);
                }
                for k in 0..3 {
                    e[k] += step[k];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn fixed(p: [[f64; 2]; 3]) -> [[i64; 2]; 3] {
        p.map(|q| q.map(to_fixed))
    }

    fn count(t: &Triangle, grid: &mut [u32], w: i64, h: i64) {
        t.for_each_sample(0..w, 0..h, |i, j, _| grid[(j * w + i) as usize] += 1);
    }

    #[test]
    fn a_rectangle_of_two_triangles_covers_its_sample_centres_once() {
        // Corners (1.3, 2.7) and (9.6, 7.2): centres x = 1.5..9.5 (9 columns), y = 3.5..6.5
        // (4 rows), 36 samples, whichever diagonal splits it and whichever way it winds.
        let (a, b, c, d) = ([1.3, 2.7], [9.6, 2.7], [9.6, 7.2], [1.3, 7.2]);
        for tris in [[[a, b, c], [a, c, d]], [[a, c, b], [d, c, a]], [[a, b, d], [b, c, d]]] {
            let mut grid = vec![0u32; 12 * 10];
            for t in tris {
                count(&Triangle::new(fixed(t)).unwrap(), &mut grid, 12, 10);
            }
            assert_eq!(grid.iter().filter(|&&n| n == 1).count(), 36);
            assert!(grid.iter().all(|&n| n <= 1));
            assert!((1..=9).all(|i| (3..=6).all(|j| grid[j * 12 + i] == 1)));
        }
    }

    #[test]
    fn a_fan_through_sample_centres_has_no_cracks_and_no_overlaps() {
        // Eight triangles around a vertex on a sample centre, with edges through centres: the
        // hardest case for tie rules. Together they cover the octagon's samples exactly once.
        let c = [8.5, 8.5];
        let ring: Vec<[f64; 2]> = (0..8)
            .map(|k| {
                let a = k as f64 * std::f64::consts::FRAC_PI_4;
                [8.5 + 6.0 * a.cos(), 8.5 + 6.0 * a.sin()]
            })
            .map(|p| [p[0].round() + 0.5, p[1].round() + 0.5])
            .collect();
        let mut grid = vec![0u32; 18 * 18];
        for k in 0..8 {
            count(
                &Triangle::new(fixed([c, ring[k], ring[(k + 1) % 8]])).unwrap(),
                &mut grid,
                18,
                18,
            );
        }
        assert!(grid.iter().all(|&n| n <= 1), "a sample drawn twice");
        // Every centre strictly inside the (convex) octagon is covered, none strictly outside.
        let side = |q: [f64; 2], k: usize| {
            let (a, b) = (ring[k], ring[(k + 1) % 8]);
            (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0])
        };
        for j in 0..18 {
            for i in 0..18 {
                let q = [i as f64 + 0.5, j as f64 + 0.5];
                let n = grid[j * 18 + i];
                if (0..8).all(|k| side(q, k) > 0.0) {
                    assert_eq!(n, 1, "crack at {q:?}");
                }
                if (0..8).any(|k| side(q, k) < 0.0) {
                    assert_eq!(n, 0, "outside sample {q:?} drawn");
                }
            }
        }
    }

    #[test]
    fn degenerate_and_far_triangles_are_refused() {
        assert!(Triangle::new(fixed([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]])).is_none());
        assert!(Triangle::new([[0, 0], [1 << 41, 0], [0, 5]]).is_none());
        let t = Triangle::new(fixed([[0.0, 0.0], [0.0, 4.0], [4.0, 0.0]])).unwrap();
        assert_eq!(t.order(), [0, 2, 1]);
        assert_eq!(t.rows(), 0..4);
    }
}
