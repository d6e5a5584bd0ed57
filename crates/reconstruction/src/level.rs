//! One depth of the adaptive octree: the B-spline functions it holds, stored in 8³ bricks so
//! that the matrix-free operators run on dense blocks with a halo, and only bricks near the
//! samples exist.

use rayon::prelude::*;

use crate::bspline::{Degree, Tables};

/// Brick edge (functions per axis).
pub(crate) const B: i64 = 8;
/// Functions per brick.
pub(crate) const BB: usize = 512;
/// No brick.
pub(crate) const NONE: u32 = u32::MAX;

/// What a function slot of a level is.
pub(crate) const ABSENT: u8 = 0;
/// Held, with its coefficient fixed from the coarser level (the band's outer ring).
pub(crate) const GHOST: u8 = 1;
/// Held and solved for at this level.
pub(crate) const UNKNOWN: u8 = 2;

#[inline]
pub(crate) fn pack(b: [i64; 3]) -> u64 {
    (b[0] as u64) | ((b[1] as u64) << 21) | ((b[2] as u64) << 42)
}

#[inline]
fn unpack(k: u64) -> [i64; 3] {
    let m = (1u64 << 21) - 1;
    [(k & m) as i64, ((k >> 21) & m) as i64, (k >> 42) as i64]
}

/// The functions of one depth.
pub(crate) struct Level {
    pub depth: u32,
    pub degree: Degree,
    /// Cells per axis (`2^depth`).
    pub n: i64,
    /// Functions per axis.
    pub count: i64,
    /// Sorted brick keys.
    pub keys: Vec<u64>,
    /// Brick coordinates, in key order.
    pub coords: Vec<[i64; 3]>,
    /// The 27 neighbouring bricks (offsets −1..=1, x fastest), [`NONE`] where absent.
    pub nbr: Vec<[u32; 27]>,
    /// [`ABSENT`], [`GHOST`] or [`UNKNOWN`] per slot (`brick · 512 + local`).
    pub kind: Vec<u8>,
    pub tables: Tables,
}

impl Level {
    /// A level with the given bricks (keys sorted and unique) and all slots absent.
    pub(crate) fn with_bricks(depth: u32, degree: Degree, keys: Vec<u64>) -> Self {
        let n = 1i64 << depth;
        let count = degree.count(n);
        let coords: Vec<[i64; 3]> = keys.iter().map(|&k| unpack(k)).collect();
        let find = |b: [i64; 3]| -> u32 {
            if b.iter().any(|&x| x < 0) {
                return NONE;
            }
            keys.binary_search(&pack(b)).map_or(NONE, |i| i as u32)
        };
        let nbr = coords
            .par_iter()
            .map(|c| {
                let mut out = [NONE; 27];
                for (o, slot) in out.iter_mut().enumerate() {
                    let o = o as i64;
                    *slot = find([c[0] + o % 3 - 1, c[1] + (o / 3) % 3 - 1, c[2] + o / 9 - 1]);
                }
                out
            })
            .collect();
        let kind = vec![ABSENT; keys.len() * BB];
        Level { depth, degree, n, count, keys, coords, nbr, kind, tables: Tables::new(degree, n) }
    }

    /// A level holding every function of its depth, all unknown.
    pub(crate) fn full(depth: u32, degree: Degree) -> Self {
        let count = degree.count(1 << depth);
        let nb = (count + B - 1) / B;
        let mut keys = Vec::with_capacity((nb * nb * nb) as usize);
        for z in 0..nb {
            for y in 0..nb {
                for x in 0..nb {
                    keys.push(pack([x, y, z]));
                }
            }
        }
        keys.sort_unstable();
        let mut level = Level::with_bricks(depth, degree, keys);
        let count = level.count;
        let coords = level.coords.clone();
        level.kind.par_chunks_mut(BB).zip(&coords).for_each(|(k, c)| {
            for (l, s) in k.iter_mut().enumerate() {
                let g = global(c, l);
                if g.iter().all(|&x| x < count) {
                    *s = UNKNOWN;
                }
            }
        });
        level
    }

    /// Brick index of brick coordinates.
    #[inline]
    pub(crate) fn brick(&self, b: [i64; 3]) -> Option<usize> {
        if b.iter().any(|&x| x < 0) {
            return None;
        }
        self.keys.binary_search(&pack(b)).ok()
    }

    /// Slot of function `j`, if its brick exists (the slot may still be absent).
    #[inline]
    pub(crate) fn slot(&self, j: [i64; 3]) -> Option<usize> {
        if j.iter().any(|&x| x < 0 || x >= self.count) {
            return None;
        }
        let b = self.brick([j[0] / B, j[1] / B, j[2] / B])?;
        Some(b * BB + local([j[0] % B, j[1] % B, j[2] % B]))
    }

    /// Slot of function `j` when it is held (ghost or unknown).
    #[inline]
    pub(crate) fn held(&self, j: [i64; 3]) -> Option<usize> {
        self.slot(j).filter(|&s| self.kind[s] != ABSENT)
    }

    /// Copies the values of brick `b` and its halo of width `r ≤ 8` from `src` into `out`
    /// (dims `(8 + 2r)³`, x fastest), zero where no brick is.
    pub(crate) fn halo<T: Copy + Default>(&self, b: usize, src: &[T], r: i64, out: &mut [T]) {
        let w = B + 2 * r;
        for z in 0..w {
            let (bz, lz) = split(z - r);
            for y in 0..w {
                let (by, ly) = split(y - r);
                for x in 0..w {
                    let (bx, lx) = split(x - r);
                    let nb = self.nbr[b][((bx + 1) + 3 * (by + 1) + 9 * (bz + 1)) as usize];
                    out[(x + w * (y + w * z)) as usize] = if nb == NONE {
                        T::default()
                    } else {
                        src[nb as usize * BB + local([lx, ly, lz])]
                    };
                }
            }
        }
    }

    /// `out = (Tx ⊗ Ty ⊗ Tz) src` over every slot, with per-axis tables of `2·reach + 1`
    /// entries per function (`T[j][Δ]` couples `j` with `j + Δ`), separably per brick.
    pub(crate) fn apply(&self, src: &[f64], t: [&[f64]; 3], out: &mut [f64]) {
        let r = self.tables.reach;
        let stride = (2 * r + 1) as usize;
        let w = (B + 2 * r) as usize;
        let b8 = B as usize;
        let count = self.count;
        out.par_chunks_mut(BB).enumerate().for_each_init(
            || (vec![0.0; w * w * w], vec![0.0; w * w * b8], vec![0.0; w * b8 * b8]),
            |(h, a, bv), (b, o)| {
                self.halo(b, src, r, h);
                let c = self.coords[b];
                // z pass: a[x, y, z] over the halo in x, y.
                for z in 0..b8 {
                    let gz = c[2] * B + z as i64;
                    if gz >= count {
                        for v in a[z * w * w..(z + 1) * w * w].iter_mut() {
                            *v = 0.0;
                        }
                        continue;
                    }
                    let tz = &t[2][gz as usize * stride..][..stride];
                    for y in 0..w {
                        for x in 0..w {
                            let mut s = 0.0;
                            for (d, tv) in tz.iter().enumerate() {
                                s += tv * h[x + w * (y + w * (z + d))];
                            }
                            a[x + w * (y + w * z)] = s;
                        }
                    }
                }
                // y pass: bv[x, y, z] over the halo in x.
                for z in 0..b8 {
                    for y in 0..b8 {
                        let gy = c[1] * B + y as i64;
                        if gy >= count {
                            for x in 0..w {
                                bv[x + w * (y + b8 * z)] = 0.0;
                            }
                            continue;
                        }
                        let ty = &t[1][gy as usize * stride..][..stride];
                        for x in 0..w {
                            let mut s = 0.0;
                            for (d, tv) in ty.iter().enumerate() {
                                s += tv * a[x + w * ((y + d) + w * z)];
                            }
                            bv[x + w * (y + b8 * z)] = s;
                        }
                    }
                }
                // x pass.
                for z in 0..b8 {
                    for y in 0..b8 {
                        for x in 0..b8 {
                            let gx = c[0] * B + x as i64;
                            let l = x + b8 * (y + b8 * z);
                            if gx >= count {
                                o[l] = 0.0;
                                continue;
                            }
                            let tx = &t[0][gx as usize * stride..][..stride];
                            let mut s = 0.0;
                            for (d, tv) in tx.iter().enumerate() {
                                s += tv * bv[(x + d) + w * (y + b8 * z)];
                            }
                            o[l] = s;
                        }
                    }
                }
            },
        );
    }

    /// Functions per axis and weights of the functions whose support holds unit point `p`.
    #[inline]
    pub(crate) fn weights(&self, p: &[f64; 3]) -> ([i64; 3], [[f64; 3]; 3]) {
        let n = self.n as f64;
        let mut j = [0i64; 3];
        let mut w = [[0.0; 3]; 3];
        for a in 0..3 {
            let (ja, wa) = self.degree.weights(p[a] * n);
            j[a] = ja;
            w[a] = wa;
        }
        (j, w)
    }

    /// `Σ c_j B_j(p)` when every function at `p` with a non-zero weight is held, else `None`.
    pub(crate) fn eval(&self, coef: &[f64], p: &[f64; 3]) -> Option<f64> {
        let (j, w) = self.weights(p);
        let width = self.degree.width();
        let mut s = 0.0;
        for z in 0..width {
            for y in 0..width {
                for x in 0..width {
                    let wt = w[0][x] * w[1][y] * w[2][z];
                    let f = [j[0] + x as i64, j[1] + y as i64, j[2] + z as i64];
                    if f.iter().any(|&v| v < 0 || v >= self.count) {
                        continue;
                    }
                    if wt == 0.0 {
                        continue;
                    }
                    s += wt * coef[self.held(f)?];
                }
            }
        }
        Some(s)
    }
}

/// Local index of a function inside its brick.
#[inline]
pub(crate) fn local(l: [i64; 3]) -> usize {
    (l[0] + B * (l[1] + B * l[2])) as usize
}

/// Global function index of local slot `l` of the brick at `c`.
#[inline]
pub(crate) fn global(c: &[i64; 3], l: usize) -> [i64; 3] {
    let l = l as i64;
    [c[0] * B + l % B, c[1] * B + (l / B) % B, c[2] * B + l / (B * B)]
}

/// Brick offset (−1, 0, 1) and local coordinate of a halo coordinate.
#[inline]
fn split(v: i64) -> (i64, i64) {
    if v < 0 {
        (-1, v + B)
    } else if v >= B {
        (1, v - B)
    } else {
        (0, v)
    }
}

impl Level {
    /// The functions (up to 27) whose support holds unit point `p`: slot (or [`NONE`] when out of
    /// range or not held) and weight. One brick search; neighbours come from the brick table.
    pub(crate) fn stencil(&self, p: &[f64; 3]) -> [(u32, f64); 27] {
        let (j, w) = self.weights(p);
        let width = self.degree.width();
        let mut out = [(NONE, 0.0); 27];
        let base = [j[0].max(0) / B, j[1].max(0) / B, j[2].max(0) / B];
        let Some(b0) = self.brick(base) else {
            return out;
        };
        let mut n = 0;
        for z in 0..width {
            for y in 0..width {
                for x in 0..width {
                    let f = [j[0] + x as i64, j[1] + y as i64, j[2] + z as i64];
                    let wt = w[0][x] * w[1][y] * w[2][z];
                    if f.iter().all(|&v| v >= 0 && v < self.count) {
                        let o = [f[0] / B - base[0], f[1] / B - base[1], f[2] / B - base[2]];
                        let nb =
                            self.nbr[b0][((o[0] + 1) + 3 * (o[1] + 1) + 9 * (o[2] + 1)) as usize];
                        if nb != NONE {
                            let s = nb as usize * BB + local([f[0] % B, f[1] % B, f[2] % B]);
                            if self.kind[s] != ABSENT {
                                out[n] = (s as u32, wt);
                            }
                        }
                    }
                    n += 1;
                }
            }
        }
        out
    }
}
