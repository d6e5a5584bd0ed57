//! Crossing counts along one fixed direction by point stabbing in the plane across it.
//!
//! Voting casts the same few directions from every query, so each direction gets its own
//! structure: the triangles are sheared as [`Shear`] shears them for that direction (the ray
//! becomes the `+z` axis), their projected boxes are binned into a uniform 2D grid, and each
//! cell lists its triangles by decreasing largest depth `sign·x[kz]`. A ray from `o` then reads
//! the one cell under `o`'s projection and scans it until the depths fall behind `o` (every
//! later triangle lies wholly behind the origin); a triangle whose box holds the projection is
//! decided by [`ShearExt::crosses`], the spatial layer's own watertight test. No 3D box is tested.
//!
//! The rejections are conservative by construction ([`Bounds`]): the boxes are grown by the
//! proven error of the watertight test and rounded outward to `f32`, the query is compared
//! after rounding to nearest (monotone, so never past a bound it lies within), cells are found
//! by one monotone function for boxes and queries alike, and depths carry a margin that keeps
//! the `t ≥ 0` decision out of underflow. So a triangle is skipped only when the watertight test
//! would reject it, and the count equals the BVH's count bit for bit. Triangles too thin in the
//! projection for the bound (doubled area within `6T`), and those whose box covers a large part
//! of the grid, sit in a list every query of the direction scans.

use meridian_mesh_core::spatial::Aabb;
use nalgebra::{Point3, Vector3};
use rayon::prelude::*;

use super::watertight::{Bounds, Shear, ShearExt, U};

/// A triangle in a cell: grown projected box and depth bound in `f32`, and its index.
#[derive(Clone, Copy, Debug)]
struct Entry {
    /// Upper bound of the depth `sign·x[kz]` of its vertices, plus [`Bounds::depth`].
    depth: f32,
    lo: [f32; 2],
    hi: [f32; 2],
    face: u32,
}

/// Cells per triangle of the grid (tuned on the armadillo).
const CELLS_PER_TRIANGLE: f64 = 1.0;
/// Largest grid side.
const MAX_SIDE: usize = 2048;
/// A triangle covering more cells than this goes to the list every query scans.
const MAX_CELLS: usize = 64;

/// The stabbing grid of one direction.
#[derive(Clone, Debug)]
pub(crate) struct DirectionGrid {
    shear: Shear,
    sign: f64,
    origin: [f64; 2],
    inv_cell: [f64; 2],
    side: [usize; 2],
    /// `cells[c]..cells[c + 1]` index `entries` of cell `c` (x fastest).
    cells: Vec<u32>,
    entries: Vec<Entry>,
    /// Scanned by every query, by decreasing depth.
    always: Vec<Entry>,
}

/// Largest `f32` not above `x`.
pub(crate) fn round_down(x: f64) -> f32 {
    let y = x as f32;
    if f64::from(y) <= x { y } else { step(y, false) }
}

/// Smallest `f32` not below `x`.
pub(crate) fn round_up(x: f64) -> f32 {
    let y = x as f32;
    if f64::from(y) >= x { y } else { step(y, true) }
}

fn step(y: f32, up: bool) -> f32 {
    if y == 0.0 {
        let tiny = f32::from_bits(1);
        return if up { tiny } else { -tiny };
    }
    let away_from_zero = (y > 0.0) == up;
    f32::from_bits(if away_from_zero { y.to_bits() + 1 } else { y.to_bits() - 1 })
}

impl DirectionGrid {
    /// The grid of direction `d` over `triangles`, all inside `bounds`; `None` when the error
    /// analysis does not cover the coordinates (the caller falls back to the BVH).
    pub(crate) fn new(
        d: &Vector3<f64>,
        triangles: &[[[f64; 3]; 3]],
        bounds: &Aabb,
    ) -> Option<Self> {
        let err = Bounds::new(&bounds.min, &bounds.max)?;
        let shear = Shear::new(d);
        let sign = shear.depth_sign();
        let kz = shear.k[2];
        let mut grid_entries = Vec::with_capacity(triangles.len());
        let mut always = Vec::new();
        for (f, t) in triangles.iter().enumerate() {
            let e = entry(&shear, sign, kz, &err, t, f as u32)?;
            match e {
                Placed::Grid(e) => grid_entries.push(e),
                Placed::Always(e) => always.push(e),
            }
        }
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for e in &grid_entries {
            for a in 0..2 {
                lo[a] = lo[a].min(f64::from(e.lo[a]));
                hi[a] = hi[a].max(f64::from(e.hi[a]));
            }
        }
        let n = grid_entries.len().max(1) as f64;
        let (w, h) = ((hi[0] - lo[0]).max(0.0), (hi[1] - lo[1]).max(0.0));
        let cell = (w * h / (CELLS_PER_TRIANGLE * n)).sqrt();
        let side_of = |len: f64| -> usize {
            if cell > 0.0 && len > 0.0 {
                ((len / cell).ceil() as usize).clamp(1, MAX_SIDE)
            } else {
                1
            }
        };
        let side = [side_of(w), side_of(h)];
        let inv = |len: f64, s: usize| if len > 0.0 { s as f64 / len } else { 0.0 };
        let mut g = DirectionGrid {
            shear,
            sign,
            origin: if grid_entries.is_empty() { [0.0; 2] } else { lo },
            inv_cell: [inv(w, side[0]), inv(h, side[1])],
            side,
            cells: Vec::new(),
            entries: Vec::new(),
            always,
        };
        // Counting sort of the entries into their cells, then each cell by decreasing depth.
        let n_cells = side[0] * side[1];
        let mut count = vec![0u32; n_cells + 1];
        let mut placed = Vec::with_capacity(grid_entries.len());
        for e in grid_entries {
            let (x0, x1) = (g.cell(0, f64::from(e.lo[0])), g.cell(0, f64::from(e.hi[0])));
            let (y0, y1) = (g.cell(1, f64::from(e.lo[1])), g.cell(1, f64::from(e.hi[1])));
            if (x1 - x0 + 1) * (y1 - y0 + 1) > MAX_CELLS {
                g.always.push(e);
                continue;
            }
            for y in y0..=y1 {
                for x in x0..=x1 {
                    count[y * side[0] + x] += 1;
                }
            }
            placed.push((e, [x0, x1, y0, y1]));
        }
        let mut start = 0u32;
        for c in count.iter_mut() {
            let k = *c;
            *c = start;
            start += k;
        }
        let mut next = count.clone();
        let mut entries =
            vec![Entry { depth: 0.0, lo: [0.0; 2], hi: [0.0; 2], face: 0 }; start as usize];
        for (e, [x0, x1, y0, y1]) in placed {
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let c = y * side[0] + x;
                    entries[next[c] as usize] = e;
                    next[c] += 1;
                }
            }
        }
        let by_depth = |a: &Entry, b: &Entry| b.depth.total_cmp(&a.depth).then(a.face.cmp(&b.face));
        for c in 0..n_cells {
            entries[count[c] as usize..count[c + 1] as usize].sort_unstable_by(by_depth);
        }
        g.always.sort_unstable_by(by_depth);
        g.cells = count;
        g.entries = entries;
        Some(g)
    }

    /// The cell coordinate of `x` along plane axis `a`: monotone in `x` and clamped, so a point
    /// in a box is in one of the cells the box was binned into.
    #[inline]
    fn cell(&self, a: usize, x: f64) -> usize {
        let c = ((x - self.origin[a]) * self.inv_cell[a]).floor();
        if c >= (self.side[a] - 1) as f64 {
            self.side[a] - 1
        } else if c >= 0.0 {
            c as usize
        } else {
            0
        }
    }

    /// The cell under the projection of `org`.
    #[inline]
    fn cell_of(&self, org: &[f64; 3]) -> usize {
        let p = self.shear.project(org);
        self.cell(1, p[1]) * self.side[0] + self.cell(0, p[0])
    }

    /// Parity of the crossings of the ray from `org` (inside the bounds the grid was built for)
    /// along this grid's direction.
    #[inline]
    pub(crate) fn odd(&self, org: &[f64; 3], triangles: &[[[f64; 3]; 3]]) -> bool {
        self.odd_in(self.cell_of(org), org, triangles)
    }

    /// [`DirectionGrid::odd`] given the cell of `org`.
    #[inline]
    fn odd_in(&self, c: usize, org: &[f64; 3], triangles: &[[[f64; 3]; 3]]) -> bool {
        let p = self.shear.project(org);
        let q = [p[0] as f32, p[1] as f32];
        let depth = (self.sign * org[self.shear.k[2]]) as f32;
        let range = self.cells[c] as usize..self.cells[c + 1] as usize;
        let mut odd = false;
        for list in [&self.entries[range], &self.always[..]] {
            for e in list {
                if depth > e.depth {
                    break;
                }
                if q[0] < e.lo[0] || q[0] > e.hi[0] || q[1] < e.lo[1] || q[1] > e.hi[1] {
                    continue;
                }
                odd ^= self.shear.crosses(org, &triangles[e.face as usize]);
            }
        }
        odd
    }

    /// The parity (0 or 1) of every query of `which` (indices into `queries`, inside the grid's
    /// bounds), one byte per query of `queries` (0 for those not in `which`). The queries are bucketed by cell first (a counting
    /// sort, stable), so each cell's entries and triangles are read once for all the rays
    /// through it rather than once per ray: rays of one direction through one cell are what
    /// share work here, not rays from one query.
    pub(crate) fn parities(
        &self,
        queries: &[Point3<f64>],
        which: &[u32],
        triangles: &[[[f64; 3]; 3]],
    ) -> Vec<u8> {
        let point = |i: u32| {
            let q = &queries[i as usize];
            [q.x, q.y, q.z]
        };
        let cells: Vec<u32> = which.par_iter().map(|&i| self.cell_of(&point(i)) as u32).collect();
        let mut start = vec![0u32; self.cells.len()];
        for &c in &cells {
            start[c as usize + 1] += 1;
        }
        for c in 1..start.len() {
            start[c] += start[c - 1];
        }
        // The coordinates travel with the index: the casting pass then reads memory in order.
        let mut sorted = vec![([0.0; 3], 0u32, 0u32); which.len()];
        for (&i, &c) in which.iter().zip(&cells) {
            let s = &mut start[c as usize];
            sorted[*s as usize] = (point(i), i, c);
            *s += 1;
        }
        drop(cells);
        let bits: Vec<bool> = sorted
            .par_iter()
            .with_min_len(1024)
            .map(|(p, _, c)| self.odd_in(*c as usize, p, triangles))
            .collect();
        let mut odd = vec![0u8; queries.len()];
        for (&(_, i, _), b) in sorted.iter().zip(bits) {
            odd[i as usize] = u8::from(b);
        }
        odd
    }

    /// Entries held (for the memory figure).
    pub(crate) fn memory_bytes(&self) -> usize {
        (self.entries.len() + self.always.len()) * std::mem::size_of::<Entry>()
            + self.cells.len() * std::mem::size_of::<u32>()
    }
}

enum Placed {
    Grid(Entry),
    Always(Entry),
}

/// The entry of triangle `t`: its projected box grown by the bound of [`Bounds`], or the
/// always-scanned list when the projection is too thin for the bound. `None` when a grown
/// bound is not finite in `f32`.
fn entry(
    shear: &Shear,
    sign: f64,
    kz: usize,
    err: &Bounds,
    t: &[[f64; 3]; 3],
    face: u32,
) -> Option<Placed> {
    let p = t.map(|v| shear.project(&v));
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for v in &p {
        for a in 0..2 {
            lo[a] = lo[a].min(v[a]);
            hi[a] = hi[a].max(v[a]);
        }
    }
    let mu = err.project;
    // True widths, bounded from the rounded projections.
    let width = [0, 1].map(|a| (hi[a] - lo[a]) * (1.0 + 2.0 * U) + 2.0 * mu);
    let big = width[0].max(width[1]);
    // Error of the rounded doubled area: edge vectors off by ζ per component.
    let zeta = 2.0 * mu + 1.1 * U * big;
    let e1 = [p[1][0] - p[0][0], p[1][1] - p[0][1]];
    let e2 = [p[2][0] - p[0][0], p[2][1] - p[0][1]];
    let det = e1[0] * e2[1] - e1[1] * e2[0];
    let det_err = 1.1 * (4.0 * big * zeta + 2.0 * zeta * zeta + 3.0 * U * big * big);
    let det_low = det.abs() - det_err;
    let depth = t.iter().map(|v| sign * v[kz]).fold(f64::NEG_INFINITY, f64::max) + err.depth;
    let depth = round_up(depth + depth.abs() * 2.0 * U + f64::from_bits(1));
    let thin = det_low.is_nan() || det_low <= 6.0 * err.edge;
    let grow = |a: usize| {
        let m = if thin { 0.0 } else { 2.0 * err.edge / det_low * width[a] * 1.01 };
        m + 2.0 * mu + 2.0 * U * err.magnitude
    };
    let g = [grow(0), grow(1)];
    let e = Entry {
        depth,
        lo: [round_down(lo[0] - g[0]), round_down(lo[1] - g[1])],
        hi: [round_up(hi[0] + g[0]), round_up(hi[1] + g[1])],
        face,
    };
    let finite = [e.depth, e.lo[0], e.lo[1], e.hi[0], e.hi[1]].iter().all(|x| x.is_finite());
    if !finite {
        return None;
    }
    Some(if thin {
        // Scanned whatever the box: the analysis says nothing about where a hit lies.
        Placed::Always(Entry { lo: [f32::NEG_INFINITY; 2], hi: [f32::INFINITY; 2], ..e })
    } else {
        Placed::Grid(e)
    })
}
