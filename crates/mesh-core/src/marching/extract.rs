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

/// Crossing point of the edge from `p` (relative value `a`) to `q` (relative value `b`), where
/// exactly one of `a`, `b` is `< 0`.
#[inline]
pub(crate) fn crossing(p: &Point3<f64>, q: &Point3<f64>, a: f64, b: f64) -> Point3<f64> {
    let t = (a / (a - b)).clamp(0.0, 1.0);
    p + (q - p) * t
}

pub(crate) fn extract(grid: &Grid, values: &[f64], iso: f64, method: Method) -> Result<TriMesh> {
    if values.len() != grid.len() {
        return Err(MeshError::InvalidArgument(format!(
            "{} field values for a grid of {} points",
            values.len(),
            grid.len()
        )));
    }
    if !iso.is_finite() {
        return Err(MeshError::InvalidArgument(format!("iso-value {iso} is not finite")));
    }
    if let Some(index) = values.iter().position(|v| !v.is_finite()) {
        return Err(MeshError::NonFiniteValue { index });
    }
    let [_, _, nz] = grid.dims();
    let dirs = method.directions();
    let ctx = Ctx { grid, values, iso, dirs };
    // Pass 1: vertices of owned edges, per slice.
    let slices: Vec<Vec<Point3<f64>>> =
        (0..nz).into_par_iter().map(|k| ctx.slice_vertices(k)).collect();
    let mut first = Vec::with_capacity(nz + 1);
    let mut n = 0usize;
    for s in &slices {
        first.push(n);
        n += s.len();
    }
    if n >= EXTRA as usize {
        return Err(MeshError::TooManyVertices { n });
    }
    // Pass 2: triangles per slab.
    let slabs: Vec<Slab> = (0..nz - 1)
        .into_par_iter()
        .map(|k| ctx.slab(k, first[k] as u32, first[k + 1] as u32, method))
        .collect();
    let mut positions: Vec<Point3<f64>> = Vec::with_capacity(n);
    for s in slices {
        positions.extend(s);
    }
    let mut faces = Vec::with_capacity(slabs.iter().map(|s| s.0.len()).sum());
    for (tris, extra) in slabs {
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

struct Ctx<'a> {
    grid: &'a Grid,
    values: &'a [f64],
    iso: f64,
    dirs: &'static [u8],
}

impl Ctx<'_> {
    /// Calls `f(point index in slice, direction slot, lo, hi)` for every crossed edge owned by
    /// slice `k`, in the fixed scan order.
    #[inline]
    fn scan(&self, k: usize, mut f: impl FnMut(usize, usize, usize, usize)) {
        let [nx, ny, nz] = self.grid.dims();
        for j in 0..ny {
            for i in 0..nx {
                let a = self.grid.index(i, j, k);
                let inside = self.values[a] < self.iso;
                for (s, &d) in self.dirs.iter().enumerate() {
                    let [dx, dy, dz] = offset(d);
                    if i + dx >= nx || j + dy >= ny || k + dz >= nz {
                        continue;
                    }
                    let b = self.grid.index(i + dx, j + dy, k + dz);
                    if (self.values[b] < self.iso) != inside {
                        f(j * nx + i, s, a, b);
                    }
                }
            }
        }
    }

    fn slice_vertices(&self, k: usize) -> Vec<Point3<f64>> {
        let [nx, ny, _] = self.grid.dims();
        let mut out = Vec::new();
        self.scan(k, |_, s, a, _| {
            let (i, j) = (a % nx, (a / nx) % ny);
            let [dx, dy, dz] = offset(self.dirs[s]);
            let p = self.grid.point(i, j, k);
            let q = self.grid.point(i + dx, j + dy, k + dz);
            let b = self.grid.index(i + dx, j + dy, k + dz);
            out.push(crossing(&p, &q, self.values[a] - self.iso, self.values[b] - self.iso));
        });
        out
    }

    fn table(&self, k: usize, first: u32) -> Vec<u32> {
        let [nx, ny, _] = self.grid.dims();
        let nd = self.dirs.len();
        let mut t = vec![NONE; nx * ny * nd];
        let mut next = first;
        self.scan(k, |p, s, _, _| {
            t[p * nd + s] = next;
            next += 1;
        });
        t
    }

    fn slab(
        &self,
        k: usize,
        first_k: u32,
        first_k1: u32,
        method: Method,
    ) -> (Vec<[u32; 3]>, Vec<Point3<f64>>) {
        let [nx, ny, _] = self.grid.dims();
        let t0 = self.table(k, first_k);
        let t1 = self.table(k + 1, first_k1);
        let mut slot = [0u8; 8];
        for (s, &d) in self.dirs.iter().enumerate() {
            slot[d as usize] = s as u8;
        }
        let mut tris = Vec::new();
        let mut extra = Vec::new();
        for j in 0..ny - 1 {
            for i in 0..nx - 1 {
                let mut rel = [0.0; 8];
                let mut mask = 0u8;
                for c in 0..8u8 {
                    let [dx, dy, dz] = offset(c);
                    rel[c as usize] =
                        self.values[self.grid.index(i + dx, j + dy, k + dz)] - self.iso;
                    if rel[c as usize] < 0.0 {
                        mask |= 1 << c;
                    }
                }
                if mask == 0 || mask == 0xff {
                    continue;
                }
                let cell = Cell {
                    rel,
                    origin: self.grid.point(i, j, k),
                    spacing: self.grid.spacing,
                    table: [&t0, &t1],
                    slot,
                    base: j * nx + i,
                    nx,
                    nd: self.dirs.len(),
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
