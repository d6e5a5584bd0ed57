//! The slab machinery shared by both methods: one vertex per crossed grid edge, indexed without
//! a grid-sized table.
//!
//! Edges are named by their lower end point and a direction `d ∈ {1..7}` (bits x = 1, y = 2,
//! z = 4: cube methods use the axes, tetrahedra also the face and body diagonals). Slice `k` owns
//! the edges whose lower end lies in it. Pass 1 computes, slice by slice in parallel, the vertex
//! of every crossed owned edge in a fixed scan order; a prefix sum gives each slice's first
//! global index. Pass 2 handles slab `k` (cells between slices `k` and `k + 1`): it rebuilds the
//! index tables of the two slices by the same scan (cheap: sign tests only) and emits the slab's
//! triangles. Extra vertices a cell adds (loop centres) are numbered after all edge vertices.

use nalgebra::Point3;
use rayon::prelude::*;

use super::Grid;
use crate::error::{MeshError, Result};
use crate::mesh::TriMesh;

/// Which polygoniser runs per cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Method {
    Cubes,
    Tetrahedra,
}

/// Flag of a cell-local extra vertex in a slab's triangle list.
pub(crate) const EXTRA: u32 = 1 << 31;
const NONE: u32 = u32::MAX;

/// A slab's triangles and the extra vertices they use.
type Slab = (Vec<[u32; 3]>, Vec<Point3<f64>>);

impl Method {
    fn directions(self) -> &'static [u8] {
        match self {
            Method::Cubes => &[1, 2, 4],
            Method::Tetrahedra => &[1, 2, 3, 4, 5, 6, 7],
        }
    }
}

/// Corner offset of bit pattern `c` (x = 1, y = 2, z = 4).
#[inline]
pub(crate) fn offset(c: u8) -> [usize; 3] {
    [(c & 1) as usize, ((c >> 1) & 1) as usize, ((c >> 2) & 1) as usize]
}

/// What a cell polygoniser sees.
pub(crate) struct Cell<'a> {
    /// Sample minus iso at the 8 corners (corner `c` at offset `offset(c)`).
    pub rel: [f64; 8],
    origin: Point3<f64>,
    spacing: nalgebra::Vector3<f64>,
    table: [&'a [u32]; 2],
    slot: [u8; 8],
    base: usize,
    nx: usize,
    nd: usize,
}

impl Cell<'_> {
    /// Position of corner `c`.
    #[inline]
    pub fn position(&self, c: u8) -> Point3<f64> {
        let [dx, dy, dz] = offset(c);
        self.origin
            + self.spacing.component_mul(&nalgebra::Vector3::new(dx as f64, dy as f64, dz as f64))
    }

    /// Global vertex of the edge from corner `lo` to corner `hi`, where `lo`'s bits are a subset
    /// of `hi`'s.
    #[inline]
    pub fn vertex(&self, lo: u8, hi: u8) -> u32 {
        let [ox, oy, oz] = offset(lo);
        let d = hi ^ lo;
        self.table[oz][(self.base + oy * self.nx + ox) * self.nd + self.slot[d as usize] as usize]
    }
}

impl super::cubes::CellView for Cell<'_> {
    #[inline]
    fn rel(&self, c: u8) -> f64 {
        self.rel[c as usize]
    }
    #[inline]
    fn position(&self, c: u8) -> Point3<f64> {
        Cell::position(self, c)
    }
    #[inline]
    fn vertex(&self, lo: u8, hi: u8) -> u32 {
        Cell::vertex(self, lo, hi)
    }
}

/// Crossing point of the edge from `p` (relative value `a`) to `q` (relative value `b`), where
/// exactly one of `a`, `b` is `< 0`.
#[inline]
pub(crate) fn crossing(p: &Point3<f64>, q: &Point3<f64>, a: f64, b: f64) -> Point3<f64> {
    let t = (a / (a - b)).clamp(0.0, 1.0);
    p + (q - p) * t
}

pub(crate) fn extract(grid: &Grid, values: &[f64], iso: f64, method: Method) -> Result<TriMesh> {
    if values.len() != grid.len() {
        return Err(MeshError::LengthMismatch {
            what: "field values (one per grid point)",
            expected: grid.len(),
            got: values.len(),
        });
    }
    if !iso.is_finite() {
        return Err(MeshError::InvalidParameter {
            name: "iso",
            reason: format!("iso-value {iso} is not finite"),
        });
    }
    if let Some(index) = first_non_finite(values) {
        return Err(MeshError::NonFiniteValue { index });
    }
    let [nx, ny, nz] = grid.dims();
    let plane = nx * ny;
    // Sign bitmap (1 = below iso) and, per row, its common value or MIXED: every later test
    // reads bytes, and rows whose neighbourhood is uniform are skipped whole.
    let mut neg = vec![0u8; grid.len()];
    let mut rows = vec![0u8; ny * nz];
    neg.par_chunks_mut(plane).zip(rows.par_chunks_mut(ny)).zip(values.par_chunks(plane)).for_each(
        |((s, r), v)| {
            for ((s, v), r) in s.chunks_exact_mut(nx).zip(v.chunks_exact(nx)).zip(r) {
                for (s, v) in s.iter_mut().zip(v) {
                    *s = u8::from(*v < iso);
                }
                *r = if s.iter().all(|&b| b == s[0]) { s[0] } else { MIXED };
            }
        },
    );
    let dirs = method.directions();
    let steps = dirs
        .iter()
        .map(|&d| {
            let [dx, dy, dz] = offset(d);
            Step { dx, dy, dz, stride: dx + dy * nx + dz * plane }
        })
        .collect();
    let ctx = Ctx { grid, values, iso, neg: &neg, rows: &rows, steps };
    // Pass 1: vertices of owned edges, per slice.
    let slices: Vec<Vec<Point3<f64>>> =
        (0..nz).into_par_iter().map(|k| ctx.slice_vertices(k)).collect();
    let mut first = Vec::with_capacity(nz + 1);
    let mut n = 0usize;
    for s in &slices {
        first.push(n as u32);
        n += s.len();
    }
    if n >= EXTRA as usize {
        return Err(MeshError::TooManyVertices { n });
    }
    // Pass 2: triangles per slab, slabs in chunks so that each chunk builds every slice's index
    // table once (a slab's upper table is the next one's lower).
    let chunks: Vec<usize> = (0..nz - 1).step_by(SLABS_PER_TASK).collect();
    let slabs: Vec<Vec<Slab>> = chunks
        .into_par_iter()
        .map(|k0| ctx.slabs(k0, (k0 + SLABS_PER_TASK).min(nz - 1), &first, method))
        .collect();
    let mut positions: Vec<Point3<f64>> = Vec::with_capacity(n);
    for s in slices {
        positions.extend(s);
    }
    let mut faces = Vec::with_capacity(slabs.iter().flatten().map(|s| s.0.len()).sum());
    for (tris, extra) in slabs.into_iter().flatten() {
        let base = positions.len() as u32;
        faces.extend(
            tris.into_iter()
                .map(|t| t.map(|v| if v & EXTRA != 0 { base + (v & !EXTRA) } else { v })),
        );
        positions.extend(extra);
    }
    if faces.is_empty() {
        return Err(MeshError::Empty { what: "the level set does not cross the grid" });
    }
    TriMesh::new(positions, faces)
}

/// Index of the first NaN or infinite value. Chunks are tested with a branch-free fold (it
/// vectorises) and only a chunk that has one is searched: a per-element `position_first` over
/// rayon was half of a 256³ extraction's time.
fn first_non_finite(values: &[f64]) -> Option<usize> {
    const CHUNK: usize = 1 << 14;
    let chunk = values
        .par_chunks(CHUNK)
        .position_first(|c| c.iter().fold(false, |bad, v| bad | !v.is_finite()))?;
    let start = chunk * CHUNK;
    values[start..].iter().position(|v| !v.is_finite()).map(|i| start + i)
}

/// Row flag: the row's signs differ.
const MIXED: u8 = 2;
/// Slabs one rayon task handles in a row.
const SLABS_PER_TASK: usize = 8;

/// An edge direction as grid offsets and flat stride.
struct Step {
    dx: usize,
    dy: usize,
    dz: usize,
    stride: usize,
}

struct Ctx<'a> {
    grid: &'a Grid,
    values: &'a [f64],
    iso: f64,
    neg: &'a [u8],
    rows: &'a [u8],
    steps: Vec<Step>,
}

impl Ctx<'_> {
    /// Whether rows `j..=j + 1` of slices `k..=k + 1` (those inside the grid) share one sign.
    #[inline]
    fn uniform(&self, j: usize, k: usize) -> bool {
        let [_, ny, nz] = self.grid.dims();
        let r = self.rows[k * ny + j];
        if r == MIXED {
            return false;
        }
        let same = |jj: usize, kk: usize| jj >= ny || kk >= nz || self.rows[kk * ny + jj] == r;
        same(j + 1, k) && same(j, k + 1) && same(j + 1, k + 1)
    }

    /// Calls `f(point index in slice, direction slot, lo, hi)` for every crossed edge owned by
    /// slice `k`, in the fixed scan order (rows, points, directions).
    #[inline]
    fn scan(&self, k: usize, mut f: impl FnMut(usize, usize, usize, usize)) {
        let [nx, ny, nz] = self.grid.dims();
        for j in 0..ny {
            if self.uniform(j, k) {
                continue;
            }
            let base = (k * ny + j) * nx;
            let row = &self.neg[base..base + nx];
            // Directions that stay inside the grid from this row; x is checked per point.
            let mut live = [(0usize, 0usize, 0usize); 7];
            let mut nlive = 0;
            for (s, st) in self.steps.iter().enumerate() {
                if j + st.dy < ny && k + st.dz < nz {
                    live[nlive] = (s, st.stride, st.dx);
                    nlive += 1;
                }
            }
            let live = &live[..nlive];
            for (i, &sa) in row.iter().enumerate() {
                let a = base + i;
                for &(s, stride, dx) in live {
                    if i + dx < nx && self.neg[a + stride] != sa {
                        f(j * nx + i, s, a, a + stride);
                    }
                }
            }
        }
    }

    fn slice_vertices(&self, k: usize) -> Vec<Point3<f64>> {
        let [nx, ny, _] = self.grid.dims();
        let plane = nx * ny;
        let mut out = Vec::new();
        self.scan(k, |p, s, a, b| {
            let (i, j) = (p % nx, p / nx);
            let st = &self.steps[s];
            let p = self.grid.point(i, j, k);
            let q = self.grid.point(i + st.dx, j + st.dy, k + st.dz);
            debug_assert_eq!(a, k * plane + j * nx + i);
            out.push(crossing(&p, &q, self.values[a] - self.iso, self.values[b] - self.iso));
        });
        out
    }

    /// Fills slice `k`'s index table. Only crossed edges are written (and only those are read),
    /// so the table is reused across slices without clearing.
    fn table(&self, k: usize, first: u32, t: &mut [u32]) {
        let nd = self.steps.len();
        let mut next = first;
        self.scan(k, |p, s, _, _| {
            t[p * nd + s] = next;
            next += 1;
        });
    }

    /// Slabs `k0..k1`.
    fn slabs(&self, k0: usize, k1: usize, first: &[u32], method: Method) -> Vec<Slab> {
        let [nx, ny, _] = self.grid.dims();
        let nd = self.steps.len();
        let mut lo = vec![NONE; nx * ny * nd];
        let mut hi = vec![NONE; nx * ny * nd];
        self.table(k0, first[k0], &mut lo);
        let mut out = Vec::with_capacity(k1 - k0);
        for k in k0..k1 {
            self.table(k + 1, first[k + 1], &mut hi);
            out.push(self.slab(k, &lo, &hi, method));
            std::mem::swap(&mut lo, &mut hi);
        }
        out
    }

    fn slab(&self, k: usize, t0: &[u32], t1: &[u32], method: Method) -> Slab {
        let [nx, ny, _] = self.grid.dims();
        let plane = nx * ny;
        let mut slot = [0u8; 8];
        for (s, st) in self.steps.iter().enumerate() {
            slot[st.dx | (st.dy << 1) | (st.dz << 2)] = s as u8;
        }
        let mut tris = Vec::new();
        let mut extra = Vec::new();
        let mut corner = [0usize; 8];
        for (c, o) in corner.iter_mut().enumerate() {
            let [dx, dy, dz] = offset(c as u8);
            *o = dx + dy * nx + dz * plane;
        }
        for j in 0..ny - 1 {
            if self.uniform(j, k) {
                continue;
            }
            let base = k * plane + j * nx;
            let r00 = &self.neg[base..base + nx];
            let r10 = &self.neg[base + nx..base + 2 * nx];
            let r01 = &self.neg[base + plane..base + plane + nx];
            let r11 = &self.neg[base + plane + nx..base + plane + 2 * nx];
            // Corner bits of a column of 4 points at x offset 0 (y = bit 1, z = bit 2).
            let column = |i: usize| r00[i] | (r10[i] << 2) | (r01[i] << 4) | (r11[i] << 6);
            let mut left = column(0);
            for i in 0..nx - 1 {
                let right = column(i + 1);
                let mask = left | (right << 1);
                left = right;
                if mask == 0 || mask == 0xff {
                    continue;
                }
                let a = base + i;
                let rel = corner.map(|o| self.values[a + o] - self.iso);
                let cell = Cell {
                    rel,
                    origin: self.grid.point(i, j, k),
                    spacing: self.grid.spacing,
                    table: [t0, t1],
                    slot,
                    base: j * nx + i,
                    nx,
                    nd: self.steps.len(),
                };
                match method {
                    Method::Cubes => super::cubes::polygonise(&cell, &mut tris, &mut extra),
                    Method::Tetrahedra => super::tetrahedra::polygonise(&cell, &mut tris),
                }
            }
        }
        (tris, extra)
    }
}
