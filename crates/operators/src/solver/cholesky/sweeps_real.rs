//! Triangular solves with a supernodal Cholesky factor, as plain loops.
//!
//! faer's supernodal solve calls a dense triangular solve and a matrix product per supernode;
//! mesh Laplacians have tens of thousands of small supernodes (a few columns each), where that
//! per-call overhead made a single-column solve several times slower than a simplicial one
//! (`docs/solver.md`). Here each
//! supernode column is one contiguous slice of the factor, swept once for all right-hand sides:
//! the work is held row-major (`x[i·k + j]`), so every factor entry updates `k` contiguous values.
//!
//! Independent subtrees of the elimination tree ([`SweepPlan`]) are swept in parallel: in the
//! forward sweep each accumulates its updates of the rows outside it (those of the rest, its
//! ancestors) in its own buffer, added afterwards in a fixed order; the backward sweep only
//! reads those rows. The arithmetic depends on the structure alone, not on the thread
//! schedule: deterministic.
//!
//! A right-hand side with few non-zero rows (a heat source) only makes the supernodes on their
//! paths to the root non-zero in the forward sweep: the others are skipped (their values would
//! stay exact zeros, and so would their updates), in the serial sweep's order, so the result is
//! the serial sweep's to the bit.

use faer::MatMut;
use faer::sparse::linalg::cholesky::supernodal::SymbolicSupernodalCholesky;
use rayon::prelude::*;

use super::plan::SweepPlan;
use super::scalar::FactorScalar;
use super::structure::{Block, Supernodes};

/// A forward sweep is restricted to the reach of the right-hand side's non-zero rows when these
/// are at most one in this many rows and the reach holds at most this fraction of the factor.
const SPARSE_RHS_FRACTION: usize = 4;

/// Solves `A X = B` in place, with `A = P⁻¹ L Lᵀ P` given by the supernodal `symbolic`
/// structure, the factor `values` and the fill-reducing permutation `perm` (forward, inverse);
/// `plan` (from [`SweepPlan::new`] on the same structure) schedules the sweeps.
pub(crate) fn solve(
    symbolic: &SymbolicSupernodalCholesky<u32>,
    perm: Option<(&[u32], &[u32])>,
    values: &[f64],
    plan: &SweepPlan,
    rhs: MatMut<'_, f64>,
) {
    // Three columns (positions) sweep as four, the fourth zero: each factor entry then updates
    // one 4-wide vector (see `Factor::forward`), the same arithmetic per column.
    let stride = if rhs.ncols() == 3 { 4 } else { rhs.ncols() };
    let done: Result<(), std::convert::Infallible> =
        solve_strided(&Factor { symbolic, values }, perm, plan, rhs, stride, |_, _| Ok(()));
    let Ok(()) = done;
}

/// Solves `A X = B` in place with the sweeps `f` (real or complex), permuting in and out of
/// row-major work, with `between` run on that work (`k` values per row, the factor's order)
/// after the forward sweep and before the backward one; its error ends the solve.
pub(crate) fn solve_with<S: Sweeps, E>(
    f: &S,
    perm: Option<(&[u32], &[u32])>,
    plan: &SweepPlan,
    rhs: MatMut<'_, S::T>,
    between: impl FnOnce(&mut [S::T], usize) -> Result<(), E>,
) -> Result<(), E> {
    let k = rhs.ncols();
    solve_strided(f, perm, plan, rhs, k, between)
}

/// [`solve_with`] on work of `stride ≥ k` values per row (the ones past `k` zero, and
/// `between` given the stride).
fn solve_strided<S: Sweeps, E>(
    f: &S,
    perm: Option<(&[u32], &[u32])>,
    plan: &SweepPlan,
    mut rhs: MatMut<'_, S::T>,
    stride: usize,
    between: impl FnOnce(&mut [S::T], usize) -> Result<(), E>,
) -> Result<(), E> {
    let (n, cols) = (rhs.nrows(), rhs.ncols());
    if n == 0 || cols == 0 {
        return Ok(());
    }
    let k = stride.max(cols);
    let mut x = vec![S::T::ZERO; n * k];
    let mut nonzero = Vec::new();
    for i in 0..n {
        let src = perm.map_or(i, |(fwd, _)| fwd[i] as usize);
        let mut any = false;
        for j in 0..cols {
            let v = rhs[(src, j)];
            x[i * k + j] = v;
            any |= v.abs2() != 0.0;
        }
        if any && nonzero.len() <= n / SPARSE_RHS_FRACTION {
            nonzero.push(i);
        }
    }
    let reach = (nonzero.len() <= n / SPARSE_RHS_FRACTION)
        .then(|| plan.reach(nonzero.iter().copied(), f.n_values() / SPARSE_RHS_FRACTION))
        .flatten();
    match reach {
        Some(r) => f.forward(r.iter().map(|&s| s as usize), &mut x, 0, n, &mut [], &[], k),
        None => forward_scheduled(f, &mut x, k, plan),
    }
    between(&mut x, k)?;
    backward_scheduled(f, &mut x, k, plan);
    for j in 0..cols {
        for i in 0..n {
            let src = perm.map_or(i, |(_, inv)| inv[i] as usize);
            rhs[(i, j)] = x[src * k + j];
        }
    }
    Ok(())
}

/// Rows and columns `n − t..n` of the factor `L`, as a dense `t × t` lower-triangular matrix
/// (zeros above the diagonal).
pub(crate) fn trailing_block(
    symbolic: &SymbolicSupernodalCholesky<u32>,
    values: &[f64],
    t: usize,
) -> faer::Mat<f64> {
    let f = Factor { symbolic, values };
    let n = symbolic.nrows();
    let start = n - t.min(n);
    let mut out = faer::Mat::<f64>::zeros(n - start, n - start);
    let end = symbolic.supernode_end();
    // The supernodes holding columns from `start` on: the last ones.
    let first = end.partition_point(|&e| (e as usize) <= start);
    for s in first..symbolic.n_supernodes() {
        let Block { first: b, cols: m, rows: nr, values: vals, below: pattern } = f.block(s);
        for c in b.max(start) - b..m {
            let col = &vals[c * nr..(c + 1) * nr];
            for (r, &v) in col[c..m].iter().enumerate() {
                out[(b + c + r - start, b + c - start)] = v;
            }
            for (&row, &v) in pattern.iter().zip(&col[m..]) {
                out[(row as usize - start, b + c - start)] = v;
            }
        }
    }
    out
}

/// The serial sweeps `L y = b` then `Lᵀ x = y` on the row-major work `x` (`k` values per row),
/// the forward one restricted to `reach` if given: the reference of the scheduled sweeps.
#[cfg(test)]
pub(crate) fn solve_serial(
    symbolic: &SymbolicSupernodalCholesky<u32>,
    values: &[f64],
    x: &mut [f64],
    k: usize,
    reach: Option<&[u32]>,
) {
    let f = Factor { symbolic, values };
    let (ns, n) = (symbolic.n_supernodes(), x.len() / k);
    match reach {
        Some(r) => f.forward(r.iter().map(|&s| s as usize), x, 0, n, &mut [], &[], k),
        None => f.forward(0..ns, x, 0, n, &mut [], &[], k),
    }
    f.backward((0..ns).rev(), x, 0, n, &[], &[], k);
}

/// The row-major work `x` (`k` values per row) cut into the columns of each group of `plan`.
fn group_rows<'x, T>(
    x: &'x mut [T],
    plan: &SweepPlan,
    k: usize,
) -> Vec<(super::plan::Group, &'x mut [T])> {
    let mut parts = Vec::with_capacity(plan.groups.len());
    let mut left = x;
    let mut at = 0;
    for g in &plan.groups {
        let (_, tail) = std::mem::take(&mut left).split_at_mut((g.c_lo - at) * k);
        let (own, tail) = tail.split_at_mut((g.c_hi - g.c_lo) * k);
        parts.push((*g, own));
        left = tail;
        at = g.c_hi;
    }
    parts
}

/// The `k` values of factor row `row` in a sweep holding rows `c0..c1` in `own` and the rest's
/// rows in `tail` at their `rest_index`.
#[inline(always)]
pub(crate) fn row_mut<'a, T>(
    own: &'a mut [T],
    tail: &'a mut [T],
    row: usize,
    (c0, c1): (usize, usize),
    rest_index: &[u32],
    k: usize,
) -> &'a mut [T] {
    if row < c1 {
        &mut own[(row - c0) * k..(row - c0 + 1) * k]
    } else {
        let t = rest_index[row] as usize;
        &mut tail[t * k..(t + 1) * k]
    }
}

/// [`row_mut`] for reading.
#[inline(always)]
pub(crate) fn row_ref<'a, T>(
    own: &'a [T],
    tail: &'a [T],
    row: usize,
    (c0, c1): (usize, usize),
    rest_index: &[u32],
    k: usize,
) -> &'a [T] {
    if row < c1 {
        &own[(row - c0) * k..(row - c0 + 1) * k]
    } else {
        let t = rest_index[row] as usize;
        &tail[t * k..(t + 1) * k]
    }
}

/// The two sweeps of one factor over supernodes in a given order, on row-major work (`k`
/// values per row) holding rows `c0..c1` in `own`; rows from `c1` on (the rest's) are kept in
/// `tail` at their `rest_index`. [`forward_scheduled`] and [`backward_scheduled`] run them
/// on a [`SweepPlan`]. Real factors sweep with the tuned loops of this module, complex ones
/// with `numeric`'s.
pub(crate) trait Sweeps: Sync {
    /// The factor's scalar.
    type T: FactorScalar;
    /// Supernodes of the factor.
    fn n_supernodes(&self) -> usize;
    /// Values of the factor.
    fn n_values(&self) -> usize;
    /// `L y = b` over `order` (ascending); updates of the rest's rows are subtracted from
    /// `tail`.
    #[allow(clippy::too_many_arguments)]
    fn forward(
        &self,
        order: impl Iterator<Item = usize>,
        own: &mut [Self::T],
        c0: usize,
        c1: usize,
        tail: &mut [Self::T],
        rest_index: &[u32],
        k: usize,
    );
    /// `Lᴴ x = y` over `order` (descending), reading the rest's solved rows in `tail`.
    #[allow(clippy::too_many_arguments)]
    fn backward(
        &self,
        order: impl Iterator<Item = usize>,
        own: &mut [Self::T],
        c0: usize,
        c1: usize,
        tail: &[Self::T],
        rest_index: &[u32],
        k: usize,
    );
}

/// `L y = b` on the row-major work `x`: the plan's groups in parallel, each subtracting its
/// updates of the rest's rows in its own buffer (added in group order, so the result does not
/// depend on the schedule), then the rest.
pub(crate) fn forward_scheduled<S: Sweeps>(f: &S, x: &mut [S::T], k: usize, plan: &SweepPlan) {
    let n = x.len() / k;
    if !plan.parallel() {
        return f.forward(0..f.n_supernodes(), x, 0, n, &mut [], &[], k);
    }
    let len = plan.rest_cols.len() * k;
    let bufs: Vec<Vec<S::T>> = group_rows(x, plan, k)
        .into_par_iter()
        .map(|(g, own)| {
            let mut buf = vec![S::T::ZERO; len];
            f.forward(g.lo..g.hi, own, g.c_lo, g.c_hi, &mut buf, &plan.rest_index, k);
            buf
        })
        .collect();
    for buf in &bufs {
        for (&c, b) in plan.rest_cols.iter().zip(buf.chunks_exact(k)) {
            let c = c as usize;
            for (t, &v) in x[c * k..(c + 1) * k].iter_mut().zip(b) {
                *t = t.plus(v);
            }
        }
    }
    f.forward(plan.rest.iter().map(|&s| s as usize), x, 0, n, &mut [], &[], k);
}

/// `Lᴴ x = y` on the row-major work `x`: the rest, then the plan's groups in parallel.
pub(crate) fn backward_scheduled<S: Sweeps>(f: &S, x: &mut [S::T], k: usize, plan: &SweepPlan) {
    let n = x.len() / k;
    if !plan.parallel() {
        return f.backward((0..f.n_supernodes()).rev(), x, 0, n, &[], &[], k);
    }
    f.backward(plan.rest.iter().rev().map(|&s| s as usize), x, 0, n, &[], &[], k);
    let mut tail = Vec::with_capacity(plan.rest_cols.len() * k);
    for &c in &plan.rest_cols {
        tail.extend_from_slice(&x[c as usize * k..(c as usize + 1) * k]);
    }
    let tail = &tail[..];
    group_rows(x, plan, k).into_par_iter().for_each(|(g, own)| {
        f.backward((g.lo..g.hi).rev(), own, g.c_lo, g.c_hi, tail, &plan.rest_index, k)
    });
}

/// A real supernodal factor: structure and values.
pub(crate) type Factor<'a> = Supernodes<'a, f64>;

impl<'a> Factor<'a> {
    /// `L y = b` over the supernodes `order` (ascending), on rows `c0..c1` held in `own`; updates
    /// of rows from `c1` on (the rest's) are subtracted into `tail` at their `rest_index`.
    ///
    /// A supernode's whole update of its rows below is summed first in a contiguous buffer and
    /// scattered once: one indirect read-modify-write per row instead of one per column, and the
    /// summing loop is a plain vectorisable axpy over the column.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn forward_k(
        &self,
        order: impl Iterator<Item = usize>,
        own: &mut [f64],
        c0: usize,
        c1: usize,
        tail: &mut [f64],
        rest_index: &[u32],
        k: usize,
    ) {
        let mut tmp = vec![0.0; k];
        let mut upd: Vec<f64> = Vec::new();
        for s in order {
            let Block { first: b, cols: m, rows: nr, values: vals, below: pattern } = self.block(s);
            let bl = b - c0;
            for c in 0..m {
                let col = &vals[c * nr..(c + 1) * nr];
                let d = col[c];
                let xc = &mut own[(bl + c) * k..(bl + c + 1) * k];
                for (t, v) in tmp.iter_mut().zip(xc.iter_mut()) {
                    *v /= d;
                    *t = *v;
                }
                for (i, &l) in col[c + 1..m].iter().enumerate() {
                    let row = bl + c + 1 + i;
                    for (v, t) in own[row * k..(row + 1) * k].iter_mut().zip(&tmp) {
                        *v -= l * t;
                    }
                }
            }
            if pattern.is_empty() {
                continue;
            }
            upd.clear();
            upd.resize(pattern.len() * k, 0.0);
            for c in 0..m {
                let below = &vals[c * nr + m..(c + 1) * nr];
                let xc = &own[(bl + c) * k..(bl + c + 1) * k];
                if k == 1 {
                    let x = xc[0];
                    for (u, &l) in upd.iter_mut().zip(below) {
                        *u += l * x;
                    }
                } else {
                    for (u, &l) in upd.chunks_exact_mut(k).zip(below) {
                        for (u, &x) in u.iter_mut().zip(xc) {
                            *u += l * x;
                        }
                    }
                }
            }
            for (u, &row) in upd.chunks_exact(k).zip(pattern) {
                let dst = row_mut(own, tail, row as usize, (c0, c1), rest_index, k);
                for (v, u) in dst.iter_mut().zip(u) {
                    *v -= u;
                }
            }
        }
    }

    /// `Lᵀ x = y` over the supernodes `order` (descending), writing rows `c0..c1` held in `own`
    /// and reading rows from `c1` on (the rest's) in `tail` at their `rest_index`.
    ///
    /// A supernode's rows below are gathered once into a contiguous buffer, so each column's
    /// product with them is a contiguous dot product instead of one indirect read per entry.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn backward_k(
        &self,
        order: impl Iterator<Item = usize>,
        own: &mut [f64],
        c0: usize,
        c1: usize,
        tail: &[f64],
        rest_index: &[u32],
        k: usize,
    ) {
        let mut tmp = vec![0.0; k];
        let mut gathered: Vec<f64> = Vec::new();
        for s in order {
            let Block { first: b, cols: m, rows: nr, values: vals, below: pattern } = self.block(s);
            let bl = b - c0;
            gathered.clear();
            for &row in pattern {
                let src = row_ref(own, tail, row as usize, (c0, c1), rest_index, k);
                gathered.extend_from_slice(src);
            }
            for c in (0..m).rev() {
                let col = &vals[c * nr..(c + 1) * nr];
                tmp.copy_from_slice(&own[(bl + c) * k..(bl + c + 1) * k]);
                for (i, &l) in col[c + 1..m].iter().enumerate() {
                    let row = bl + c + 1 + i;
                    for (t, v) in tmp.iter_mut().zip(&own[row * k..(row + 1) * k]) {
                        *t -= l * v;
                    }
                }
                let below = &col[m..];
                if k == 1 {
                    tmp[0] -= dot(below, &gathered);
                } else if k == 2 {
                    let [a, b] = dot2(below, &gathered);
                    tmp[0] -= a;
                    tmp[1] -= b;
                } else {
                    for (g, &l) in gathered.chunks_exact(k).zip(below) {
                        for (t, v) in tmp.iter_mut().zip(g) {
                            *t -= l * v;
                        }
                    }
                }
                let d = col[c];
                for (v, t) in own[(bl + c) * k..(bl + c + 1) * k].iter_mut().zip(&tmp) {
                    *v = t / d;
                }
            }
        }
    }
}

/// Whether the CPU has AVX2 (the four-column sweeps).
#[cfg(target_arch = "x86_64")]
fn avx2() -> bool {
    std::arch::is_x86_feature_detected!("avx2")
}

impl Factor<'_> {
    /// [`Factor::forward_k`] for four columns compiled for AVX2: each factor entry updates one
    /// 256-bit vector. No fused multiply-adds (the compiler does not contract), so the result is
    /// the scalar loop's to the bit.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn forward4_avx2(
        &self,
        order: impl Iterator<Item = usize>,
        own: &mut [f64],
        c0: usize,
        c1: usize,
        tail: &mut [f64],
        rest_index: &[u32],
    ) {
        self.forward_k(order, own, c0, c1, tail, rest_index, 4)
    }

    /// [`Factor::backward_k`] for four columns compiled for AVX2 (see
    /// [`Factor::forward4_avx2`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn backward4_avx2(
        &self,
        order: impl Iterator<Item = usize>,
        own: &mut [f64],
        c0: usize,
        c1: usize,
        tail: &[f64],
        rest_index: &[u32],
    ) {
        self.backward_k(order, own, c0, c1, tail, rest_index, 4)
    }
}

impl Sweeps for Factor<'_> {
    type T = f64;

    fn n_supernodes(&self) -> usize {
        self.symbolic.n_supernodes()
    }

    fn n_values(&self) -> usize {
        self.values.len()
    }

    /// [`Factor::forward_k`] with its loops specialised for one to four columns (four: the
    /// padded three coordinates of ARAP's and the other position solves, with AVX2 where the
    /// CPU has it).
    #[allow(clippy::too_many_arguments)]
    fn forward(
        &self,
        order: impl Iterator<Item = usize>,
        own: &mut [f64],
        c0: usize,
        c1: usize,
        tail: &mut [f64],
        rest_index: &[u32],
        k: usize,
    ) {
        match k {
            1 => self.forward_k(order, own, c0, c1, tail, rest_index, 1),
            2 => self.forward_k(order, own, c0, c1, tail, rest_index, 2),
            3 => self.forward_k(order, own, c0, c1, tail, rest_index, 3),
            // SAFETY: the guard checked that the CPU has AVX2.
            #[cfg(target_arch = "x86_64")]
            #[allow(unsafe_code)]
            4 if avx2() => unsafe { self.forward4_avx2(order, own, c0, c1, tail, rest_index) },
            4 => self.forward_k(order, own, c0, c1, tail, rest_index, 4),
            _ => self.forward_k(order, own, c0, c1, tail, rest_index, k),
        }
    }

    /// [`Factor::backward_k`] with its loops specialised for one to four columns.
    #[allow(clippy::too_many_arguments)]
    fn backward(
        &self,
        order: impl Iterator<Item = usize>,
        own: &mut [f64],
        c0: usize,
        c1: usize,
        tail: &[f64],
        rest_index: &[u32],
        k: usize,
    ) {
        match k {
            1 => self.backward_k(order, own, c0, c1, tail, rest_index, 1),
            2 => self.backward_k(order, own, c0, c1, tail, rest_index, 2),
            3 => self.backward_k(order, own, c0, c1, tail, rest_index, 3),
            // SAFETY: the guard checked that the CPU has AVX2.
            #[cfg(target_arch = "x86_64")]
            #[allow(unsafe_code)]
            4 if avx2() => unsafe { self.backward4_avx2(order, own, c0, c1, tail, rest_index) },
            4 => self.backward_k(order, own, c0, c1, tail, rest_index, 4),
            _ => self.backward_k(order, own, c0, c1, tail, rest_index, k),
        }
    }
}

/// `Σ aᵢ bᵢ` in four interleaved partial sums (a fixed order, so deterministic), which lets the
/// compiler keep the loop in vector registers.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (ac, bc) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ar, br) = (ac.remainder(), bc.remainder());
    for (x, y) in ac.zip(bc) {
        for j in 0..4 {
            acc[j] += x[j] * y[j];
        }
    }
    let mut tail = 0.0;
    for (x, y) in ar.iter().zip(br) {
        tail += x * y;
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// `Σ aᵢ bᵢ` for the two interleaved columns of `b` (`b[2i]`, `b[2i + 1]`), four rows at a time
/// in separate partial sums as in [`dot`]: the real and imaginary parts of a complex
/// right-hand side.
fn dot2(a: &[f64], b: &[f64]) -> [f64; 2] {
    let mut acc = [[0.0; 2]; 4];
    let (ac, bc) = (a.chunks_exact(4), b.chunks_exact(8));
    let (ar, br) = (ac.remainder(), bc.remainder());
    for (x, y) in ac.zip(bc) {
        for j in 0..4 {
            acc[j][0] += x[j] * y[2 * j];
            acc[j][1] += x[j] * y[2 * j + 1];
        }
    }
    let mut tail = [0.0; 2];
    for (x, y) in ar.iter().zip(br.chunks_exact(2)) {
        tail[0] += x * y[0];
        tail[1] += x * y[1];
    }
    [0, 1].map(|c| (acc[0][c] + acc[1][c]) + (acc[2][c] + acc[3][c]) + tail[c])
}

#[cfg(test)]
mod tests {
    use faer::Mat;

    #[test]
    fn paired_dot_equals_the_plain_sums_for_every_remainder() {
        for n in 0..13 {
            let a: Vec<f64> = (0..n).map(|i| 1.0 + i as f64 * 0.5).collect();
            let b: Vec<f64> = (0..2 * n).map(|i| 2.0 - i as f64 * 0.25).collect();
            let plain = [0, 1].map(|c| (0..n).map(|i| a[i] * b[2 * i + c]).sum::<f64>());
            assert_eq!(super::dot2(&a, &b), plain, "length {n}");
        }
    }

    #[test]
    fn four_way_dot_equals_the_plain_sum_for_every_remainder() {
        for n in 0..13 {
            let a: Vec<f64> = (0..n).map(|i| 1.0 + i as f64 * 0.5).collect();
            let b: Vec<f64> = (0..n).map(|i| 2.0 - i as f64 * 0.25).collect();
            let plain: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            // Small integers and halves: every partial sum is exact, so any order agrees.
            assert_eq!(super::dot(&a, &b), plain, "length {n}");
        }
    }

    use crate::solver::spd::SUPERNODAL_MIN_N;
    use crate::solver::{FillOrdering, SpdSolver, SpdSymbolic, add_scaled};
    use crate::{laplacian::cotan_laplacian, mass};

    #[test]
    fn supernodal_solve_matches_the_system() {
        // icosphere(4): 2,562 vertices, above the supernodal threshold.
        let s = meridian_mesh_core::shapes::icosphere(4).unwrap();
        assert!(s.n_vertices() >= SUPERNODAL_MIN_N);
        let l = cotan_laplacian(&s).unwrap();
        let m = mass::diagonal(&mass::vertex_areas(&s, mass::MassKind::Voronoi));
        let a = add_scaled(&m, &l, -1e-2).unwrap();
        let solver = SpdSolver::new(&a).unwrap();
        let n = s.n_vertices();
        for k in [1, 2, 3] {
            let b = Mat::<f64>::from_fn(n, k, |i, j| ((i * 7 + j * 13) % 11) as f64 - 5.0);
            let x = solver.solve(b.as_ref()).unwrap();
            let r = &a * &x - &b;
            let rel = r.norm_l2() / b.norm_l2();
            assert!(rel < 1e-12, "k = {k}: relative residual {rel}");
        }
    }

    #[test]
    fn split_solve_matches_the_system_and_any_thread_count() {
        // 20,000 vertices: large enough for two subtrees solved in parallel.
        let s = meridian_mesh_core::shapes::torus(1.0, 0.3, 200, 100).unwrap();
        let l = cotan_laplacian(&s).unwrap();
        let m = mass::diagonal(&mass::vertex_areas(&s, mass::MassKind::Barycentric));
        let a = add_scaled(&m, &l, -1e-3).unwrap();
        for ordering in [FillOrdering::Amd, FillOrdering::NestedDissection] {
            let sym = SpdSymbolic::with_ordering(&a, ordering).unwrap();
            assert!(sym.parallel_solve(), "{ordering:?}: no split");
            let solver = SpdSolver::with_symbolic(&sym, &a).unwrap();
            let n = s.n_vertices();
            for k in [1, 2, 3] {
                let b = Mat::<f64>::from_fn(n, k, |i, j| ((i * 7 + j * 13) % 11) as f64 - 5.0);
                let x = solver.solve(b.as_ref()).unwrap();
                let rel = (&a * &x - &b).norm_l2() / b.norm_l2();
                assert!(rel < 1e-12, "{ordering:?}, k = {k}: relative residual {rel}");
                let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
                let y = pool.install(|| solver.solve(b.as_ref()).unwrap());
                assert_eq!(x, y, "{ordering:?}, k = {k}: depends on the thread count");
            }
        }
    }

    /// The heat system of a 20,000-vertex torus (large enough for a parallel plan).
    fn torus_system() -> crate::SparseMatrix {
        let s = meridian_mesh_core::shapes::torus(1.0, 0.3, 200, 100).unwrap();
        let l = cotan_laplacian(&s).unwrap();
        let m = mass::diagonal(&mass::vertex_areas(&s, mass::MassKind::Barycentric));
        add_scaled(&m, &l, -1e-3).unwrap()
    }

    #[test]
    fn sparse_right_hand_sides_give_the_serial_sweep_bit_for_bit() {
        let a = torus_system();
        let n = a.nrows();
        for ordering in [FillOrdering::Amd, FillOrdering::NestedDissection] {
            let sym = SpdSymbolic::with_ordering(&a, ordering).unwrap();
            let solver = SpdSolver::with_symbolic(&sym, &a).unwrap();
            let (structure, perm, values, plan) = solver.supernodal_parts().unwrap();
            assert!(plan.parallel(), "{ordering:?}: no parallel plan");
            let (fwd, inv) = perm.unwrap();
            // A vertex source, a face point's three corners, and two sources as two columns.
            let cases: [&[(usize, usize, f64)]; 3] = [
                &[(0, 0, 1.0)],
                &[(12_345, 0, 0.2), (12_346, 0, 0.3), (12_545, 0, 0.5)],
                &[(7, 0, 1.0), (19_000, 1, 1.0)],
            ];
            for entries in cases {
                let k = 1 + entries.iter().map(|e| e.1).max().unwrap();
                let mut b = Mat::<f64>::zeros(n, k);
                for &(i, j, v) in entries {
                    b[(i, j)] = v;
                }
                let rows: Vec<usize> = entries.iter().map(|e| inv[e.0] as usize).collect();
                let reach = plan.reach(rows, usize::MAX).unwrap();
                assert!(
                    reach.len() * 20 < structure.n_supernodes(),
                    "{ordering:?}: reach too wide"
                );
                let ours = solver.solve(b.as_ref()).unwrap();
                // The serial sweep over every supernode, the forward one included.
                let mut x = vec![0.0; n * k];
                for i in 0..n {
                    for j in 0..k {
                        x[i * k + j] = b[(fwd[i] as usize, j)];
                    }
                }
                super::solve_serial(structure, values, &mut x, k, None);
                for i in 0..n {
                    for j in 0..k {
                        let want = x[inv[i] as usize * k + j];
                        assert_eq!(ours[(i, j)].to_bits(), want.to_bits(), "{ordering:?}: row {i}");
                    }
                }
            }
        }
    }

    /// Three columns are swept as four (the fourth zero, AVX2 where the CPU has it): the
    /// result is the unpadded three-column sweep's, bit for bit.
    #[test]
    fn padded_three_column_solve_is_the_plain_sweep() {
        let a = torus_system();
        let n = a.nrows();
        let solver = SpdSolver::new(&a).unwrap();
        let (structure, perm, values, plan) = solver.supernodal_parts().unwrap();
        let b = Mat::<f64>::from_fn(n, 3, |i, j| (((i * 7 + j * 13) % 11) as f64 - 5.0) * 0.37);
        let ours = solver.solve(b.as_ref()).unwrap();
        let mut plain = b.clone();
        let f = super::Factor { symbolic: structure, values };
        let done: Result<(), ()> =
            super::solve_strided(&f, perm, plan, plain.as_mut(), 3, |_, _| Ok(()));
        done.unwrap();
        for i in 0..n {
            for j in 0..3 {
                assert_eq!(ours[(i, j)].to_bits(), plain[(i, j)].to_bits(), "row {i}");
            }
        }
    }

    #[test]
    fn plan_groups_are_whole_subtrees_below_the_rest() {
        let a = torus_system();
        for ordering in [FillOrdering::Amd, FillOrdering::NestedDissection] {
            let sym = SpdSymbolic::with_ordering(&a, ordering).unwrap();
            let solver = SpdSolver::with_symbolic(&sym, &a).unwrap();
            let (structure, _, _, plan) = solver.supernodal_parts().unwrap();
            assert!(plan.groups.len() >= 2);
            let ns = structure.n_supernodes();
            let mut group_of = vec![usize::MAX; ns];
            for (i, g) in plan.groups.iter().enumerate() {
                group_of[g.lo..g.hi].fill(i);
            }
            let (cp, rows) = (structure.col_ptr_for_row_idx(), structure.row_idx());
            for s in 0..ns {
                let p = plan.parent[s];
                let pattern = &rows[cp[s] as usize..cp[s + 1] as usize];
                match group_of[s] {
                    // The rest is closed under parents, and so is every row it updates.
                    usize::MAX => {
                        assert!(p == u32::MAX || group_of[p as usize] == usize::MAX);
                        assert!(pattern.iter().all(|&r| plan.rest_index[r as usize] != u32::MAX));
                    }
                    // A group's rows outside it are the rest's.
                    g => {
                        let own = plan.groups[g].c_lo..plan.groups[g].c_hi;
                        assert!(pattern.iter().all(|&r| own.contains(&(r as usize))
                            || plan.rest_index[r as usize] != u32::MAX));
                    }
                }
            }
        }
    }
}
