//! Screened Poisson surface reconstruction (Kazhdan and Hoppe 2013) on an adaptive octree.
//!
//! The indicator χ (1 inside, 0 outside) minimises `∫ |∇χ − V|² + α·2^d·Σ_s a_s (χ(s) − ½)²`,
//! with `V = −Σ_s a_s n_s` splatted on the B-splines of each depth and `a_s` the area a sample
//! stands for, from a density estimate. Depths up to `full_depth` hold every function of their
//! grid; finer depths hold a band of functions around the cells with samples (the octree). Each
//! depth is solved by conjugate gradients on its own functions, starting from the coarser
//! solution refined into it (a cascadic multigrid, coarse to fine); the band's outer ring keeps
//! the coarser solution (its coefficients refined exactly by the two-scale relation), so the
//! composite indicator, read at each point from the finest depth that holds all functions
//! there, is continuous across depths.
//!
//! Everything is deterministic for any thread count: parallel loops write disjoint slots, and
//! sums go over bricks in order.

use meridian_mesh_core::nalgebra::{Point3, Vector3};
use rayon::prelude::*;

use crate::bspline::{Degree, Tables};
use crate::error::{ReconstructionError, Result};
use crate::level::{ABSENT, B, BB, GHOST, Level, NONE, UNKNOWN, global, pack};

/// How the indicator behaves on the boundary of the bounding cube.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Boundary {
    /// Zero normal derivative (natural boundary; PoissonRecon's default).
    #[default]
    Neumann,
    /// χ = 0 on the cube, imposed weakly by a boundary penalty.
    Dirichlet,
}

/// Parameters of [`crate::reconstruct`].
#[derive(Clone, Debug, PartialEq)]
pub struct PoissonParams {
    /// Maximum octree depth `D` (1..=16). Default 8.
    pub depth: u32,
    /// B-spline degree. Default [`Degree::Two`].
    pub degree: Degree,
    /// Screening weight α (≥ 0). Default 4.
    pub screening: f64,
    /// Boundary condition. Default [`Boundary::Neumann`].
    pub boundary: Boundary,
    /// Bounding cube as a multiple of the cloud's largest extent (≥ 1). Default 1.1.
    pub scale: f64,
    /// Depths up to this one hold every function of their grid. Default 5.
    pub full_depth: u32,
    /// Conjugate-gradient iterations per depth (at most). Default 60.
    pub iterations: usize,
    /// Relative residual at which a depth's solve stops. Default 1e-6.
    pub tolerance: f64,
    /// Memory bound in bytes for the octree and its solver; `None` for no bound. When the
    /// next depth would exceed it, the reconstruction stops refining there and says so in
    /// [`crate::Reconstruction::notes`].
    pub max_memory: Option<u64>,
}

impl Default for PoissonParams {
    fn default() -> Self {
        Self {
            depth: 8,
            degree: Degree::Two,
            screening: 4.0,
            boundary: Boundary::Neumann,
            scale: 1.1,
            full_depth: 5,
            iterations: 60,
            tolerance: 1e-6,
            max_memory: None,
        }
    }
}

/// The deepest depth [`PoissonParams::depth`] accepts.
pub const MAX_DEPTH: u32 = 16;

/// Bytes a slot of the depth being solved costs (kind, coefficient, the solver's vectors).
const SOLVE_BYTES_PER_SLOT: u64 = 1 + 8 + 11 * 8;
/// Bytes a slot of a finished depth keeps.
const KEPT_BYTES_PER_SLOT: u64 = 1 + 8;
/// Bytes per aggregated sample cell (stencil both ways).
const AGG_BYTES: u64 = 27 * 24 + 64;
/// Dirichlet penalty in cell units (times the boundary traces).
const DIRICHLET_PENALTY: f64 = 64.0;

/// The unit cube the octree lives in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Cube {
    pub origin: Point3<f64>,
    pub side: f64,
}

impl Cube {
    pub(crate) fn unit(&self, p: &Point3<f64>) -> [f64; 3] {
        let u = (p - self.origin) / self.side;
        [u.x, u.y, u.z]
    }
}

/// One depth with its sample cells aggregated and its solution.
pub(crate) struct Solved {
    pub level: Level,
    /// Coefficients per slot (unknowns solved, ghosts from the coarser depth).
    pub coef: Vec<f64>,
}

/// Samples of a depth aggregated per cell: weight, weighted mean position (unit coordinates),
/// weighted normal sum.
struct Aggregates {
    weight: Vec<f64>,
    pos: Vec<[f64; 3]>,
    normal: Vec<[f64; 3]>,
}

/// Samples in unit coordinates with their areas.
pub(crate) struct Samples {
    pub unit: Vec<[f64; 3]>,
    pub normals: Vec<Vector3<f64>>,
    pub areas: Vec<f64>,
}

/// Cell key of unit point `p` at `n` cells per axis.
#[inline]
fn cell_of(p: &[f64; 3], n: i64) -> [i64; 3] {
    p.map(|x| ((x * n as f64).floor() as i64).clamp(0, n - 1))
}

/// Sample indices sorted by their cell at depth `d`, with the keys.
fn sorted_cells(unit: &[[f64; 3]], n: i64) -> Vec<(u64, u32)> {
    let mut v: Vec<(u64, u32)> =
        unit.par_iter().enumerate().map(|(i, p)| (pack(cell_of(p, n)), i as u32)).collect();
    v.par_sort_unstable();
    v
}

fn aggregate(order: &[(u64, u32)], s: &Samples) -> Aggregates {
    let mut a = Aggregates { weight: Vec::new(), pos: Vec::new(), normal: Vec::new() };
    let mut i = 0;
    while i < order.len() {
        let k = order[i].0;
        let (mut w, mut p, mut nrm) = (0.0, [0.0; 3], [0.0; 3]);
        while i < order.len() && order[i].0 == k {
            let j = order[i].1 as usize;
            let aj = s.areas[j];
            w += aj;
            for c in 0..3 {
                p[c] += aj * s.unit[j][c];
                nrm[c] += aj * s.normals[j][c];
            }
            i += 1;
        }
        let p = if w > 0.0 { p.map(|x| x / w) } else { s.unit[order[i - 1].1 as usize] };
        a.weight.push(w);
        a.pos.push(p);
        a.normal.push(nrm);
    }
    a
}

/// Unique cells of a sorted order.
fn unique_cells(order: &[(u64, u32)]) -> Vec<u64> {
    let mut c: Vec<u64> = order.iter().map(|o| o.0).collect();
    c.dedup();
    c
}

fn unpack(k: u64) -> [i64; 3] {
    let m = (1u64 << 21) - 1;
    [(k & m) as i64, ((k >> 21) & m) as i64, (k >> 42) as i64]
}

/// Width (in functions) of the band around a sample cell's functions.
fn band(degree: Degree) -> i64 {
    degree.reach() + 2
}

/// The bricks a band level at depth `d` needs for these sample cells.
fn band_bricks(cells: &[u64], degree: Degree, count: i64) -> Vec<u64> {
    let r = band(degree);
    let width = degree.width() as i64;
    let mut keys: Vec<u64> = cells
        .par_iter()
        .flat_map_iter(|&c| {
            let c = unpack(c);
            let lo = c.map(|x| (x - r).max(0) / B);
            let hi = c.map(|x| (x + width - 1 + r).min(count - 1) / B);
            let mut out = Vec::new();
            for z in lo[2]..=hi[2] {
                for y in lo[1]..=hi[1] {
                    for x in lo[0]..=hi[0] {
                        out.push(pack([x, y, z]));
                    }
                }
            }
            out
        })
        .collect();
    keys.par_sort_unstable();
    keys.dedup();
    keys
}

/// Builds the band level: functions within the band of the sample cells whose coarser parents
/// are all held; unknown where their whole coupling box is held, ghost otherwise.
fn band_level(depth: u32, degree: Degree, cells: &[u64], keys: Vec<u64>, coarse: &Level) -> Level {
    let mut level = Level::with_bricks(depth, degree, keys);
    let r = band(degree);
    let width = degree.width() as i64;
    let count = level.count;
    // Mark the boxes (a union: sequential, order irrelevant).
    let mut mark = vec![0u8; level.kind.len()];
    for &c in cells {
        let c = unpack(c);
        let lo = c.map(|x| (x - r).max(0));
        let hi = c.map(|x| (x + width - 1 + r).min(count - 1));
        for z in lo[2]..=hi[2] {
            for y in lo[1]..=hi[1] {
                for x in lo[0]..=hi[0] {
                    if let Some(s) = level.slot([x, y, z]) {
                        mark[s] = 1;
                    }
                }
            }
        }
    }
    // Parents must be held at the coarser depth.
    let (shift, off, ws) = degree.refinement();
    let coords = level.coords.clone();
    mark.par_chunks_mut(BB).zip(&coords).for_each(|(m, c)| {
        for (l, v) in m.iter_mut().enumerate() {
            if *v == 0 {
                continue;
            }
            let g = global(c, l);
            let ok = parents(g, shift, off, ws.len(), coarse.count)
                .iter()
                .all(|(k, _)| coarse.held(*k).is_some());
            if !ok {
                *v = 0;
            }
        }
    });
    // Unknown where the whole coupling box is marked.
    let reach = degree.reach();
    let w = (B + 2 * reach) as usize;
    let mut kind = vec![ABSENT; mark.len()];
    kind.par_chunks_mut(BB).enumerate().for_each_init(
        || vec![0u8; w * w * w],
        |h, (b, out)| {
            level.halo(b, &mark, reach, h);
            for (l, o) in out.iter_mut().enumerate() {
                if mark[b * BB + l] == 0 {
                    continue;
                }
                let g = global(&level.coords[b], l);
                let lx = (l % 8) + reach as usize;
                let ly = ((l / 8) % 8) + reach as usize;
                let lz = (l / 64) + reach as usize;
                let mut all = true;
                'scan: for dz in 0..=2 * reach as usize {
                    for dy in 0..=2 * reach as usize {
                        for dx in 0..=2 * reach as usize {
                            let q = [
                                g[0] + dx as i64 - reach,
                                g[1] + dy as i64 - reach,
                                g[2] + dz as i64 - reach,
                            ];
                            if q.iter().any(|&v| v < 0 || v >= count) {
                                continue;
                            }
                            let x = lx + dx - reach as usize;
                            let y = ly + dy - reach as usize;
                            let z = lz + dz - reach as usize;
                            if h[x + w * (y + w * z)] == 0 {
                                all = false;
                                break 'scan;
                            }
                        }
                    }
                }
                *o = if all { UNKNOWN } else { GHOST };
            }
        },
    );
    level.kind = kind;
    level
}

/// Coarse parents of fine function `g` with their two-scale weights (in-range ones only).
fn parents(g: [i64; 3], shift: i64, off: i64, len: usize, count: i64) -> Vec<([i64; 3], f64)> {
    let mut per: [[(i64, f64); 2]; 3] = [[(-1, 0.0); 2]; 3];
    let mut n = [0usize; 3];
    let weights: &[f64] = match len {
        3 => &[0.5, 1.0, 0.5],
        _ => &[0.25, 0.75, 0.75, 0.25],
    };
    for a in 0..3 {
        for (o, &w) in weights.iter().enumerate() {
            // g = 2k − shift + off + o.
            let t = g[a] + shift - off - o as i64;
            if t % 2 == 0 {
                let k = t / 2;
                if k >= 0 && k < count && n[a] < 2 {
                    per[a][n[a]] = (k, w);
                    n[a] += 1;
                }
            }
        }
    }
    let mut out = Vec::with_capacity(8);
    for z in &per[2][..n[2]] {
        for y in &per[1][..n[1]] {
            for x in &per[0][..n[0]] {
                out.push(([x.0, y.0, z.0], x.1 * y.1 * z.1));
            }
        }
    }
    out
}

/// The coarser solution refined onto every held slot of `fine`.
fn prolong(coarse: &Solved, fine: &Level) -> Vec<f64> {
    let (shift, off, ws) = fine.degree.refinement();
    let mut out = vec![0.0; fine.kind.len()];
    out.par_chunks_mut(BB).enumerate().for_each(|(b, o)| {
        for (l, v) in o.iter_mut().enumerate() {
            if fine.kind[b * BB + l] == ABSENT {
                continue;
            }
            let g = global(&fine.coords[b], l);
            let mut s = 0.0;
            for (k, w) in parents(g, shift, off, ws.len(), coarse.level.count) {
                if let Some(slot) = coarse.level.held(k) {
                    s += w * coarse.coef[slot];
                }
            }
            *v = s;
        }
    });
    out
}

/// Deterministic dot product over the slots whose kind is `UNKNOWN`.
fn dot(kind: &[u8], a: &[f64], b: &[f64]) -> f64 {
    let parts: Vec<f64> = kind
        .par_chunks(BB)
        .zip(a.par_chunks(BB))
        .zip(b.par_chunks(BB))
        .map(|((k, a), b)| {
            let mut s = 0.0;
            for i in 0..k.len() {
                if k[i] == UNKNOWN {
                    s += a[i] * b[i];
                }
            }
            s
        })
        .collect();
    parts.iter().sum()
}

/// The linear system of one depth, applied matrix-free.
struct System<'a> {
    level: &'a Level,
    /// Per-axis tables: mass and the stiffness with the boundary term.
    mass: Vec<f64>,
    stiff: Vec<f64>,
    /// Screening stencil per aggregate (slot, B) and its transpose (CSR by slot: aggregate, B).
    agg_slots: Vec<[(u32, f64); 27]>,
    agg_weight: Vec<f64>,
    row_ptr: Vec<u32>,
    rows: Vec<(u32, f64)>,
    /// α / h² (the screening weight of this depth in the system's scaling).
    sigma: f64,
}

impl<'a> System<'a> {
    fn new(level: &'a Level, aggs: &Aggregates, params: &PoissonParams) -> Self {
        let t: &Tables = &level.tables;
        let stiff = match params.boundary {
            Boundary::Neumann => t.stiff.clone(),
            Boundary::Dirichlet => {
                t.stiff.iter().zip(&t.trace).map(|(s, b)| s + DIRICHLET_PENALTY * b).collect()
            }
        };
        let agg_slots: Vec<[(u32, f64); 27]> =
            aggs.pos.par_iter().map(|p| level.stencil(p)).collect();
        let mut counts = vec![0u32; level.kind.len() + 1];
        for st in &agg_slots {
            for &(s, _) in st {
                if s != NONE {
                    counts[s as usize + 1] += 1;
                }
            }
        }
        for i in 1..counts.len() {
            counts[i] += counts[i - 1];
        }
        let mut fill = counts.clone();
        let mut rows = vec![(0u32, 0.0); *counts.last().unwrap_or(&0) as usize];
        for (a, st) in agg_slots.iter().enumerate() {
            for &(s, w) in st {
                if s != NONE {
                    rows[fill[s as usize] as usize] = (a as u32, w);
                    fill[s as usize] += 1;
                }
            }
        }
        let h = 1.0 / level.n as f64;
        System {
            level,
            mass: t.mass.clone(),
            stiff,
            agg_slots,
            agg_weight: aggs.weight.clone(),
            row_ptr: counts,
            rows,
            sigma: params.screening / (h * h),
        }
    }

    /// `y = A x` over all held slots (callers mask).
    fn apply(&self, x: &[f64], y: &mut [f64], tmp: &mut [f64]) {
        let (m, s) = (&self.mass[..], &self.stiff[..]);
        self.level.apply(x, [s, m, m], y);
        self.level.apply(x, [m, s, m], tmp);
        y.par_iter_mut().zip(tmp.par_iter()).for_each(|(a, b)| *a += b);
        self.level.apply(x, [m, m, s], tmp);
        y.par_iter_mut().zip(tmp.par_iter()).for_each(|(a, b)| *a += b);
        if self.sigma > 0.0 {
            let v: Vec<f64> = self
                .agg_slots
                .par_iter()
                .zip(&self.agg_weight)
                .map(|(st, w)| {
                    let mut s = 0.0;
                    for &(slot, b) in st {
                        if slot != NONE {
                            s += b * x[slot as usize];
                        }
                    }
                    s * w * self.sigma
                })
                .collect();
            y.par_chunks_mut(BB).enumerate().for_each(|(b, out)| {
                for (l, o) in out.iter_mut().enumerate() {
                    let i = b * BB + l;
                    let (lo, hi) = (self.row_ptr[i] as usize, self.row_ptr[i + 1] as usize);
                    let mut s = 0.0;
                    for &(a, w) in &self.rows[lo..hi] {
                        s += w * v[a as usize];
                    }
                    *o += s;
                }
            });
        }
    }

    fn diagonal(&self) -> Vec<f64> {
        let t = &self.level.tables;
        let r = t.reach as usize;
        let stride = 2 * r + 1;
        let level = self.level;
        let mut d = vec![1.0; level.kind.len()];
        d.par_chunks_mut(BB).enumerate().for_each(|(b, out)| {
            for (l, o) in out.iter_mut().enumerate() {
                let i = b * BB + l;
                if level.kind[i] == ABSENT {
                    continue;
                }
                let g = global(&level.coords[b], l);
                let m = g.map(|x| self.mass[x as usize * stride + r]);
                let s = g.map(|x| self.stiff[x as usize * stride + r]);
                let mut v = s[0] * m[1] * m[2] + m[0] * s[1] * m[2] + m[0] * m[1] * s[2];
                let (lo, hi) = (self.row_ptr[i] as usize, self.row_ptr[i + 1] as usize);
                for &(a, w) in &self.rows[lo..hi] {
                    v += self.sigma * self.agg_weight[a as usize] * w * w;
                }
                *o = if v > 0.0 { v } else { 1.0 };
            }
        });
        d
    }

    /// Right-hand side: the splatted field's divergence and the screening target ½.
    fn rhs(&self, aggs: &Aggregates) -> Vec<f64> {
        let level = self.level;
        let len = level.kind.len();
        let h = 1.0 / level.n as f64;
        // Splat the weighted normals (sequential: a fixed-order scatter).
        let mut v = [vec![0.0; len], vec![0.0; len], vec![0.0; len]];
        for (st, nrm) in self.agg_slots.iter().zip(&aggs.normal) {
            for &(s, w) in st {
                if s != NONE {
                    for c in 0..3 {
                        v[c][s as usize] += w * nrm[c];
                    }
                }
            }
        }
        let t = &level.tables;
        let (m, g) = (&t.mass[..], &t.grad[..]);
        let mut b = vec![0.0; len];
        let mut tmp = vec![0.0; len];
        for (c, tables) in [[g, m, m], [m, g, m], [m, m, g]].into_iter().enumerate() {
            level.apply(&v[c], tables, &mut tmp);
            // V = −(splat of n): b = ∫ V·∇B, in the system's scaling 1/h².
            b.par_iter_mut().zip(tmp.par_iter()).for_each(|(a, x)| *a -= x / (h * h));
        }
        if self.sigma > 0.0 {
            b.par_chunks_mut(BB).enumerate().for_each(|(bi, out)| {
                for (l, o) in out.iter_mut().enumerate() {
                    let i = bi * BB + l;
                    let (lo, hi) = (self.row_ptr[i] as usize, self.row_ptr[i + 1] as usize);
                    let mut s = 0.0;
                    for &(a, w) in &self.rows[lo..hi] {
                        s += w * self.agg_weight[a as usize] * 0.5;
                    }
                    *o += self.sigma * s;
                }
            });
        }
        b
    }
}

/// Statistics of one depth's solve.
#[derive(Clone, Debug, PartialEq)]
pub struct DepthStats {
    /// The depth.
    pub depth: u32,
    /// Functions solved for.
    pub unknowns: usize,
    /// Functions held with the coarser solution (the band's ring).
    pub ghosts: usize,
    /// Conjugate-gradient iterations run.
    pub iterations: usize,
    /// Final relative residual.
    pub residual: f64,
}

/// Solves one depth by preconditioned CG, from `init` (refined coarser solution, also the
/// ghosts' fixed values).
fn solve(
    level: Level,
    aggs: &Aggregates,
    init: Vec<f64>,
    params: &PoissonParams,
) -> (Solved, DepthStats) {
    let sys = System::new(&level, aggs, params);
    let len = level.kind.len();
    let kind = &level.kind;
    let mut b = sys.rhs(aggs);
    let mut tmp = vec![0.0; len];
    // Move the ghosts' contribution to the right-hand side.
    let ghost: Vec<f64> = init
        .par_iter()
        .zip(kind.par_iter())
        .map(|(v, k)| if *k == GHOST { *v } else { 0.0 })
        .collect();
    let mut ag = vec![0.0; len];
    sys.apply(&ghost, &mut ag, &mut tmp);
    b.par_iter_mut().zip(ag.par_iter()).for_each(|(b, a)| *b -= a);
    drop(ag);
    let mut x: Vec<f64> = init
        .par_iter()
        .zip(kind.par_iter())
        .map(|(v, k)| if *k == UNKNOWN { *v } else { 0.0 })
        .collect();
    let diag = sys.diagonal();
    let mut ax = vec![0.0; len];
    sys.apply(&x, &mut ax, &mut tmp);
    let mut r: Vec<f64> = (0..len)
        .into_par_iter()
        .map(|i| if kind[i] == UNKNOWN { b[i] - ax[i] } else { 0.0 })
        .collect();
    let bnorm = dot(kind, &b, &b).sqrt().max(f64::MIN_POSITIVE);
    let mut z: Vec<f64> = r.par_iter().zip(diag.par_iter()).map(|(r, d)| r / d).collect();
    let mut p = z.clone();
    let mut rz = dot(kind, &r, &z);
    let mut its = 0;
    let mut res = dot(kind, &r, &r).sqrt() / bnorm;
    while its < params.iterations && res > params.tolerance {
        sys.apply(&p, &mut ax, &mut tmp);
        ax.par_iter_mut().zip(kind.par_iter()).for_each(|(a, k)| {
            if *k != UNKNOWN {
                *a = 0.0;
            }
        });
        let pap = dot(kind, &p, &ax);
        if pap.is_nan() || pap <= 0.0 {
            break;
        }
        let alpha = rz / pap;
        x.par_iter_mut().zip(p.par_iter()).for_each(|(x, p)| *x += alpha * p);
        r.par_iter_mut().zip(ax.par_iter()).for_each(|(r, a)| *r -= alpha * a);
        z.par_iter_mut().zip(r.par_iter().zip(diag.par_iter())).for_each(|(z, (r, d))| *z = r / d);
        let rz2 = dot(kind, &r, &z);
        let beta = rz2 / rz;
        rz = rz2;
        p.par_iter_mut().zip(z.par_iter()).for_each(|(p, z)| *p = z + beta * *p);
        its += 1;
        res = dot(kind, &r, &r).sqrt() / bnorm;
    }
    let coef: Vec<f64> = (0..len)
        .into_par_iter()
        .map(|i| match kind[i] {
            UNKNOWN => x[i],
            GHOST => init[i],
            _ => 0.0,
        })
        .collect();
    let stats = DepthStats {
        depth: level.depth,
        unknowns: kind.iter().filter(|&&k| k == UNKNOWN).count(),
        ghosts: kind.iter().filter(|&&k| k == GHOST).count(),
        iterations: its,
        residual: res,
    };
    (Solved { level, coef }, stats)
}

/// Density splat at one depth: `ρ_k = Σ_s B_k(s)` on the held functions.
pub(crate) fn density_splat(level: &Level, unit: &[[f64; 3]]) -> Vec<f64> {
    let mut rho = vec![0.0; level.kind.len()];
    for p in unit {
        for (s, w) in level.stencil(p) {
            if s != NONE {
                rho[s as usize] += w;
            }
        }
    }
    rho
}

/// The octree solution: depths coarse to fine with their coefficients.
pub(crate) struct Indicator {
    pub depths: Vec<Solved>,
    pub stats: Vec<DepthStats>,
    /// Density splat and its depth index in `depths`.
    pub density: Vec<f64>,
    pub density_at: usize,
    pub notes: Vec<String>,
    /// The largest memory estimate of any depth (what the bound was compared with).
    pub peak_bytes: u64,
}

impl Indicator {
    /// χ at unit point `p` from the finest depth that holds every function there.
    pub(crate) fn eval(&self, p: &[f64; 3]) -> f64 {
        for d in self.depths.iter().rev() {
            if let Some(v) = d.level.eval(&d.coef, p) {
                return v;
            }
        }
        0.0
    }

    /// Sample density (samples per cell of the density depth) at unit point `p`.
    pub(crate) fn density(&self, p: &[f64; 3]) -> f64 {
        let level = &self.depths[self.density_at].level;
        level
            .stencil(p)
            .iter()
            .filter(|(s, _)| *s != NONE)
            .map(|(s, w)| w * self.density[*s as usize])
            .sum()
    }

    /// The finest depth solved.
    pub(crate) fn depth(&self) -> u32 {
        self.depths.last().map_or(0, |d| d.level.depth)
    }
}

/// Builds the octree and solves coarse to fine.
pub(crate) fn solve_indicator(
    unit: Vec<[f64; 3]>,
    normals: &[Vector3<f64>],
    params: &PoissonParams,
) -> Result<(Indicator, Samples)> {
    let degree = params.degree;
    let first = 2u32.min(params.depth);
    let mut notes = Vec::new();
    // Build the levels' structure coarse to fine, watching the memory bound.
    let mut levels: Vec<Level> = Vec::new();
    let mut cells_per_level: Vec<Vec<(u64, u32)>> = Vec::new();
    let mut kept: u64 = 0;
    let mut peak_bytes: u64 = 0;
    let sample_bytes = unit.len() as u64 * (24 + 24 + 8 + 16);
    for d in first..=params.depth {
        let n = 1i64 << d;
        let order = sorted_cells(&unit, n);
        let level = if d <= params.full_depth.max(first) {
            let count = degree.count(n);
            let slots = ((count + B - 1) / B).pow(3) as u64 * BB as u64;
            let need =
                kept + sample_bytes + slots * SOLVE_BYTES_PER_SLOT + unique_len(&order) * AGG_BYTES;
            if let Some(max) = params.max_memory
                && need > max
            {
                if levels.is_empty() {
                    return Err(ReconstructionError::MemoryBound {
                        max_bytes: max,
                        depth: d,
                        needed: need,
                    });
                }
                notes.push(format!(
                    "depth {d} would need about {} MB, above the bound of {} MB: stopped at depth {}",
                    need >> 20,
                    max >> 20,
                    d - 1
                ));
                break;
            }
            peak_bytes = peak_bytes.max(need);
            Level::full(d, degree)
        } else {
            let cells = unique_cells(&order);
            let count = degree.count(n);
            let keys = band_bricks(&cells, degree, count);
            let slots = keys.len() as u64 * BB as u64;
            let need =
                kept + sample_bytes + slots * SOLVE_BYTES_PER_SLOT + cells.len() as u64 * AGG_BYTES;
            if let Some(max) = params.max_memory
                && need > max
            {
                if levels.is_empty() {
                    return Err(ReconstructionError::MemoryBound {
                        max_bytes: max,
                        depth: d,
                        needed: need,
                    });
                }
                notes.push(format!(
                    "depth {d} would need about {} MB, above the bound of {} MB: stopped at depth {}",
                    need >> 20,
                    max >> 20,
                    d - 1
                ));
                break;
            }
            peak_bytes = peak_bytes.max(need);
            let coarse = levels.last().ok_or_else(|| ReconstructionError::InvalidParameter {
                name: "full_depth",
                reason: "must reach the first depth".into(),
            })?;
            band_level(d, degree, &cells, keys, coarse)
        };
        kept += level.kind.len() as u64 * KEPT_BYTES_PER_SLOT;
        levels.push(level);
        cells_per_level.push(order);
    }
    // Density at two depths above the finest (at least the first): areas per sample.
    let density_at = levels.len().saturating_sub(3);
    let dl = &levels[density_at];
    let rho = density_splat(dl, &unit);
    let hw = 1.0 / dl.n as f64;
    let m0 = dl.tables.mass
        [(dl.count as usize / 2) * (2 * dl.tables.reach as usize + 1) + dl.tables.reach as usize];
    let areas: Vec<f64> = unit
        .par_iter()
        .map(|p| {
            let r: f64 = dl
                .stencil(p)
                .iter()
                .filter(|(s, _)| *s != NONE)
                .map(|(s, w)| w * rho[*s as usize])
                .sum();
            if r > 0.0 { m0 * hw * hw / r } else { 0.0 }
        })
        .collect();
    let samples = Samples { unit, normals: normals.to_vec(), areas };
    // Solve coarse to fine.
    let mut depths: Vec<Solved> = Vec::with_capacity(levels.len());
    let mut stats = Vec::with_capacity(levels.len());
    for (level, order) in levels.into_iter().zip(cells_per_level) {
        let aggs = aggregate(&order, &samples);
        drop(order);
        let init = match depths.last() {
            Some(c) => prolong(c, &level),
            None => vec![0.0; level.kind.len()],
        };
        let mut p = params.clone();
        if depths.is_empty() {
            // The coarsest depth is solved outright (a few hundred unknowns).
            p.iterations = params.iterations.max(500);
        }
        let (s, st) = solve(level, &aggs, init, &p);
        depths.push(s);
        stats.push(st);
    }
    Ok((Indicator { depths, stats, density: rho, density_at, notes, peak_bytes }, samples))
}

fn unique_len(order: &[(u64, u32)]) -> u64 {
    let mut n = 0u64;
    let mut last = None;
    for o in order {
        if last != Some(o.0) {
            n += 1;
            last = Some(o.0);
        }
    }
    n
}
