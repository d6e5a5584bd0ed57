//! The numeric phase of a supernodal Cholesky factorisation `A = P⁻¹ L Lᴴ P`, written into
//! faer's supernodal value layout (so faer's and our solves read the result unchanged).
//!
//! faer's own numeric phase pays, for every pair of a supernode and a descendant that updates
//! it, a binary search, two scratch index lists and a call of a general sparse-indexed matrix
//! product; mesh Laplacians have about ten thousand supernodes of a few columns and many
//! times more such pairs, and there that overhead, not the arithmetic, set the time (81 M
//! multiply-adds in 30 ms on the armadillo's heat system). Here the factorisation is
//! left-looking with CHOLMOD's linked lists: each finished supernode waits in the list of the
//! next supernode its rows reach, so the pairs are found without search. Small updates and
//! panels are plain loops compiled for AVX2 with fused multiply-adds where the CPU has them;
//! large ones go to faer's dense kernels.
//!
//! Independent subtrees of the elimination tree (a [`SweepPlan`] cut weighted by flops)
//! factor in parallel, then the rest (their ancestors) in order. Every update is summed in an
//! order fixed by the structure alone: the factor's bits do not depend on the thread count.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltError;
use faer::sparse::SymbolicSparseColMatRef;
use faer::sparse::linalg::cholesky::supernodal::SymbolicSupernodalCholesky;
use faer::sparse::linalg::cholesky::{SymbolicCholesky, SymbolicCholeskyRaw};
use faer::traits::ComplexField;
use faer::{Accum, Conj, Mat, MatMut, MatRef, Par, c64};
use rayon::prelude::*;

use super::sweep_plan::SweepPlan;
use crate::error::{OperatorsError, Result};

/// Panels from this many columns on go to faer's blocked dense Cholesky and triangular solve.
const DENSE_PANEL: usize = 48;

/// No supernode (list terminator).
const NONE: u32 = u32::MAX;

/// Marks a stored entry that the permutation moves above the diagonal: its conjugate lands in
/// the factor's lower triangle.
const CONJ: u32 = 1 << 31;

/// The scalars the factorisation handles: `f64` (symmetric) and [`c64`] (Hermitian).
pub trait FactorScalar: ComplexField + Copy + Send + Sync + 'static + private::Sealed {
    /// Zero.
    const ZERO: Self;
    /// Updates of at least this many multiply-adds (rows × columns × inner) go to faer's
    /// matrix product: its SIMD kernels win earlier for complex numbers, whose plain loops
    /// vectorise poorly.
    const DENSE_UPDATE: usize;
    /// The real part.
    fn re(self) -> f64;
    /// A real number.
    fn from_re(x: f64) -> Self;
    /// The complex conjugate.
    fn conj(self) -> Self;
    /// Times a real number.
    fn scale(self, s: f64) -> Self;
    /// `self + x·a`, with fused multiply-adds when `FMA`.
    fn mul_acc<const FMA: bool>(self, x: Self, a: Self) -> Self;
    /// `self − x`.
    fn minus(self, x: Self) -> Self;
    /// `self + x`.
    fn plus(self, x: Self) -> Self;
    /// The squared modulus.
    fn abs2(self) -> f64;
}

#[allow(private_interfaces)]
mod private {
    use super::{MatMut, Structure, SweepPlan, SymbolicSupernodalCholesky};

    /// Seals [`super::FactorScalar`] and carries what differs by scalar type.
    pub trait Sealed: Sized {
        /// Solves with a factor of this scalar type: real factors take the tuned, tree-parallel
        /// sweeps of `supernodal`, complex ones the plain sweeps here.
        fn solve_factor(
            sym: &SymbolicSupernodalCholesky<u32>,
            perm: Option<(&[u32], &[u32])>,
            plan: &SweepPlan,
            f: &Structure<'_, Self>,
            rhs: MatMut<'_, Self>,
        );
    }

    impl Sealed for f64 {
        fn solve_factor(
            sym: &SymbolicSupernodalCholesky<u32>,
            perm: Option<(&[u32], &[u32])>,
            plan: &SweepPlan,
            f: &Structure<'_, Self>,
            rhs: MatMut<'_, Self>,
        ) {
            crate::solver::supernodal::solve(sym, perm, f.values, plan, rhs);
        }
    }

    impl Sealed for faer::c64 {
        fn solve_factor(
            _sym: &SymbolicSupernodalCholesky<u32>,
            perm: Option<(&[u32], &[u32])>,
            plan: &SweepPlan,
            f: &Structure<'_, Self>,
            rhs: MatMut<'_, Self>,
        ) {
            super::generic_solve(f, plan, perm, rhs);
        }
    }
}

#[inline(always)]
fn fma<const FMA: bool>(x: f64, a: f64, c: f64) -> f64 {
    if FMA { x.mul_add(a, c) } else { x * a + c }
}

impl FactorScalar for f64 {
    const ZERO: Self = 0.0;
    const DENSE_UPDATE: usize = 2048;
    #[inline(always)]
    fn re(self) -> f64 {
        self
    }
    #[inline(always)]
    fn from_re(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn conj(self) -> Self {
        self
    }
    #[inline(always)]
    fn scale(self, s: f64) -> Self {
        self * s
    }
    #[inline(always)]
    fn mul_acc<const FMA: bool>(self, x: Self, a: Self) -> Self {
        fma::<FMA>(x, a, self)
    }
    #[inline(always)]
    fn minus(self, x: Self) -> Self {
        self - x
    }
    #[inline(always)]
    fn plus(self, x: Self) -> Self {
        self + x
    }
    #[inline(always)]
    fn abs2(self) -> f64 {
        self * self
    }
}

impl FactorScalar for c64 {
    const ZERO: Self = c64 { re: 0.0, im: 0.0 };
    const DENSE_UPDATE: usize = 256;
    #[inline(always)]
    fn re(self) -> f64 {
        self.re
    }
    #[inline(always)]
    fn from_re(x: f64) -> Self {
        c64 { re: x, im: 0.0 }
    }
    #[inline(always)]
    fn conj(self) -> Self {
        c64 { re: self.re, im: -self.im }
    }
    #[inline(always)]
    fn scale(self, s: f64) -> Self {
        c64 { re: self.re * s, im: self.im * s }
    }
    #[inline(always)]
    fn mul_acc<const FMA: bool>(self, x: Self, a: Self) -> Self {
        c64 {
            re: fma::<FMA>(-x.im, a.im, fma::<FMA>(x.re, a.re, self.re)),
            im: fma::<FMA>(x.im, a.re, fma::<FMA>(x.re, a.im, self.im)),
        }
    }
    #[inline(always)]
    fn minus(self, x: Self) -> Self {
        c64 { re: self.re - x.re, im: self.im - x.im }
    }
    #[inline(always)]
    fn plus(self, x: Self) -> Self {
        c64 { re: self.re + x.re, im: self.im + x.im }
    }
    #[inline(always)]
    fn abs2(self) -> f64 {
        self.re * self.re + self.im * self.im
    }
}

/// What the numeric factorisation of one supernodal structure reuses across matrices with the
/// analysed pattern: where each stored entry of `A` lands in the factor, and the parallel
/// schedule.
#[derive(Clone, Debug)]
pub struct SupernodalNumeric {
    /// `(position in the factor values, index of the stored entry of A, or'ed with [`CONJ`])`,
    /// by supernode:
    /// supernode `s` owns `entries[entry_ptr[s]..entry_ptr[s + 1]]`.
    entries: Vec<(u32, u32)>,
    entry_ptr: Vec<u32>,
    plan: SweepPlan,
    /// Where each rest supernode's block starts in a group's buffer of updates to the rest
    /// (`NONE` for a group's supernode), and the buffer's length.
    rest_off: Vec<u32>,
    rest_len: usize,
    /// Columns of the widest supernode (the dense Cholesky scratch's size).
    max_cols: usize,
    n: usize,
    n_values: usize,
    len_val: usize,
}

/// Scratch of [`SupernodalNumeric::factor_with`], kept to factor again without allocating.
pub struct FactorScratch<T> {
    workers: Vec<Worker<T>>,
    lists: Lists,
}

impl<T> Default for FactorScratch<T> {
    fn default() -> Self {
        Self {
            workers: Vec::new(),
            lists: Lists { head: Vec::new(), next: Vec::new(), ptr: Vec::new() },
        }
    }
}

impl<T> std::fmt::Debug for FactorScratch<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FactorScratch").field("workers", &self.workers.len()).finish()
    }
}

impl SupernodalNumeric {
    /// The plan for `symbolic` (the analysis of `pattern`), or `None` when the analysis is
    /// simplicial, the factor has more than `u32::MAX` values, or `pattern` is not the analysed
    /// one.
    pub fn new(
        symbolic: &SymbolicCholesky<u32>,
        pattern: SymbolicSparseColMatRef<'_, u32>,
    ) -> Option<Self> {
        let SymbolicCholeskyRaw::Supernodal(sym) = symbolic.raw() else { return None };
        let n = sym.nrows();
        let n_values = pattern.row_idx().len();
        if pattern.nrows() != n
            || pattern.ncols() != n
            || sym.len_val() >= NONE as usize
            || n_values >= CONJ as usize
        {
            return None;
        }
        let plan = SweepPlan::weighted(sym, &supernode_flops(sym));
        let inv = symbolic.perm().map(|p| p.arrays().1);
        let pinv = |i: usize| inv.map_or(i, |inv| inv[i] as usize);
        // The permuted lower triangle by column: (row, stored entry).
        let mut col_ptr = vec![0u32; n + 1];
        for c in 0..n {
            for &r in pattern.row_idx_of_col_raw(c) {
                if r as usize >= c {
                    col_ptr[pinv(r as usize).min(pinv(c)) + 1] += 1;
                }
            }
        }
        for j in 0..n {
            col_ptr[j + 1] += col_ptr[j];
        }
        let mut fill = col_ptr[..n].to_vec();
        let mut entries = vec![(0u32, 0u32); col_ptr[n] as usize];
        let mut e = 0u32;
        for c in 0..n {
            for &r in pattern.row_idx_of_col_raw(c) {
                if r as usize >= c {
                    let (pr, pc) = (pinv(r as usize), pinv(c));
                    let j = pr.min(pc);
                    let flag = if pr < pc { CONJ } else { 0 };
                    entries[fill[j] as usize] = (pr.max(pc) as u32, e | flag);
                    fill[j] += 1;
                }
                e += 1;
            }
        }
        drop(fill);
        // Rows → positions in the factor, supernode by supernode (the columns of a supernode
        // are contiguous, so its entries are too).
        let (begin, end) = (sym.supernode_begin(), sym.supernode_end());
        let (cp_val, cp_row, row_idx) =
            (sym.col_ptr_for_val(), sym.col_ptr_for_row_idx(), sym.row_idx());
        let ns = sym.n_supernodes();
        let mut local = vec![0u32; n];
        let mut owner = vec![NONE; n];
        let mut entry_ptr = vec![0u32; ns + 1];
        for s in 0..ns {
            let (b, e) = (begin[s] as usize, end[s] as usize);
            let rows = &row_idx[cp_row[s] as usize..cp_row[s + 1] as usize];
            let (m, nr) = (e - b, e - b + rows.len());
            for t in 0..m {
                local[b + t] = t as u32;
                owner[b + t] = s as u32;
            }
            for (t, &r) in rows.iter().enumerate() {
                local[r as usize] = (m + t) as u32;
                owner[r as usize] = s as u32;
            }
            for j in b..e {
                let base = cp_val[s] as usize + (j - b) * nr;
                for en in &mut entries[col_ptr[j] as usize..col_ptr[j + 1] as usize] {
                    let i = en.0 as usize;
                    if owner[i] != s as u32 || i < j {
                        return None;
                    }
                    en.0 = (base + local[i] as usize) as u32;
                }
            }
            entry_ptr[s + 1] = col_ptr[e];
        }
        let mut rest_off = vec![NONE; ns];
        let mut rest_len = 0usize;
        if plan.parallel() {
            for &r in &plan.rest {
                rest_off[r as usize] = rest_len as u32;
                rest_len += (cp_val[r as usize + 1] - cp_val[r as usize]) as usize;
            }
        }
        let max_cols = (0..ns).map(|s| (end[s] - begin[s]) as usize).max().unwrap_or(0);
        Some(Self {
            entries,
            entry_ptr,
            plan,
            rest_off,
            rest_len,
            max_cols,
            n,
            n_values,
            len_val: sym.len_val(),
        })
    }

    /// Whether independent subtrees are factored in parallel.
    pub fn parallel(&self) -> bool {
        self.plan.parallel()
    }

    /// Factors the Hermitian positive-definite matrix whose stored values (on the analysed
    /// pattern, lower triangle read) are `values` into `l` (`symbolic.len_val()` values).
    ///
    /// # Errors
    /// [`OperatorsError::NotPositiveDefinite`] with the failing elimination step,
    /// [`OperatorsError::DimensionMismatch`] for slices of the wrong length or another
    /// structure, [`OperatorsError::Resource`] when scratch cannot be allocated.
    pub fn factor<T: FactorScalar>(
        &self,
        symbolic: &SymbolicCholesky<u32>,
        values: &[T],
        l: &mut [T],
    ) -> Result<()> {
        self.factor_with(symbolic, values, l, &mut FactorScratch::default())
    }

    /// As [`SupernodalNumeric::factor`], with scratch kept from an earlier call.
    ///
    /// # Errors
    /// As [`SupernodalNumeric::factor`].
    pub fn factor_with<T: FactorScalar>(
        &self,
        symbolic: &SymbolicCholesky<u32>,
        values: &[T],
        l: &mut [T],
        scratch: &mut FactorScratch<T>,
    ) -> Result<()> {
        check_length("matrix values", self.n_values, values.len())?;
        let f = self.structure(symbolic, values, l.len())?;
        let (sym, ns) = (f.sym, f.sym.n_supernodes());
        let n_workers = self.plan.groups.len() + 1;
        while scratch.workers.len() < n_workers {
            scratch.workers.push(Worker::new(self.n, ns, self.max_cols)?);
        }
        // Large dense blocks at the top of the tree use both threads once the groups are done.
        let par_rest = if self.plan.parallel() { Par::rayon(0) } else { Par::Seq };
        let lists = &mut scratch.lists;
        for v in [&mut lists.head, &mut lists.next] {
            v.clear();
            v.resize(ns, NONE);
        }
        lists.ptr.clear();
        lists.ptr.resize(ns, 0);
        let Some((rest_worker, group_workers)) = scratch.workers.split_first_mut() else {
            return Err(OperatorsError::InvalidArgument("no factorisation worker".into()));
        };
        if self.plan.parallel() {
            let cp = sym.col_ptr_for_val();
            let tasks = split_groups(&self.plan, cp, l, lists);
            tasks
                .into_par_iter()
                .zip(group_workers.par_iter_mut())
                .map(|((g, vals, lists), w)| {
                    let scope =
                        Scope { lo: g.lo, hi: g.hi, vbase: cp[g.lo] as usize, par: Par::Seq };
                    w.clear_rest(&f, self.rest_len);
                    w.run(&f, g.lo..g.hi, vals, lists, scope, Phase::Group)
                })
                .collect::<Result<Vec<()>>>()?;
        }
        let bufs: Vec<(&[T], &[bool])> = group_workers[..self.plan.groups.len()]
            .iter()
            .map(|w| (&w.rest_buf[..], &w.rest_touched[..]))
            .collect();
        let order = self.plan.rest.iter().map(|&s| s as usize);
        let (head, next, ptr) = (&mut lists.head[..], &mut lists.next[..], &mut lists.ptr[..]);
        rest_worker.run(
            &f,
            order,
            l,
            ListsMut { head, next, ptr },
            Scope { lo: 0, hi: ns, vbase: 0, par: par_rest },
            Phase::Rest(&bufs),
        )
    }
}

impl SupernodalNumeric {
    /// Solves `A X = B` in place (`rhs` is `n × k`) with the factor `l` from
    /// [`SupernodalNumeric::factor`] on `symbolic`, all columns in one forward and one backward
    /// pass over the factor: real factors by the tree-parallel sweeps `SpdSolver` uses, complex
    /// ones by plain sweeps that touch a supernode's rows below its diagonal block once (faer's
    /// supernodal solve pays two dense-kernel calls per supernode, most of a solve on meshes).
    ///
    /// # Errors
    /// [`OperatorsError::DimensionMismatch`] for a factor or right-hand side of the wrong size.
    pub fn solve_in_place<T: FactorScalar>(
        &self,
        symbolic: &SymbolicCholesky<u32>,
        l: &[T],
        rhs: MatMut<'_, T>,
    ) -> Result<()> {
        check_length("right-hand side rows", self.n, rhs.nrows())?;
        let f = self.structure(symbolic, l, l.len())?;
        let perm = symbolic.perm().map(|p| p.arrays());
        T::solve_factor(f.sym, perm, &self.plan, &f, rhs);
        Ok(())
    }

    /// The Schur complement `S = A₂₂ − A₂₁ A₁₁⁻¹ A₁₂` of the last `t` unknowns of the permuted
    /// matrix `P A Pᵀ = [A₁₁ A₁₂; A₂₁ A₂₂]` (`A₂₂` is `t × t`; its rows are the original rows
    /// `fwd[n − t..n]` of `symbolic.perm()`), from the real factor `l`: `S = L₂₂ L₂₂ᵀ`. Dense,
    /// both triangles. With [`SupernodalNumeric::solve_in_place_with_schur`] it lets a caller
    /// replace `S` (a real factor with a complex or low-rank trailing correction).
    ///
    /// # Errors
    /// [`OperatorsError::DimensionMismatch`] for a factor of the wrong size or `t > n`.
    pub fn trailing_schur(
        &self,
        symbolic: &SymbolicCholesky<u32>,
        l: &[f64],
        t: usize,
    ) -> Result<Mat<f64>> {
        let l22 = self.trailing_factor(symbolic, l, t)?;
        Ok(&l22 * l22.transpose())
    }

    /// Solves `M X = B` in place (`rhs` is `n × k`), where `M` is the factored matrix `A` with
    /// its trailing Schur complement (see [`SupernodalNumeric::trailing_schur`]) replaced by a
    /// matrix `S'` that `schur` inverts: `schur` receives `W` (`t × k`, rows in the factor's
    /// trailing order) and overwrites it with `S'⁻¹ W`. In block form `M = A + Pᵀ [0 0; 0 S' − S] P`:
    /// the leading block is eliminated with the factor, the trailing unknowns solved by
    /// `schur`, and the leading ones recovered with the factor again. `schur` solving with `S`
    /// itself gives [`SupernodalNumeric::solve_in_place`]'s solution.
    ///
    /// # Errors
    /// [`OperatorsError::DimensionMismatch`] for a factor or right-hand side of the wrong size
    /// or `t > n`; an error of `schur`.
    pub fn solve_in_place_with_schur(
        &self,
        symbolic: &SymbolicCholesky<u32>,
        l: &[f64],
        rhs: MatMut<'_, f64>,
        t: usize,
        schur: impl FnOnce(MatMut<'_, f64>) -> Result<()>,
    ) -> Result<()> {
        check_length("right-hand side rows", self.n, rhs.nrows())?;
        let l22 = self.trailing_factor(symbolic, l, t)?;
        let f = self.structure(symbolic, l, l.len())?;
        let perm = symbolic.perm().map(|p| p.arrays());
        let n = self.n;
        let factor = super::supernodal::Factor { symbolic: f.sym, values: l };
        super::supernodal::solve_with(&factor, perm, &self.plan, rhs, |x, k| {
            // After the forward sweep the trailing rows hold L₂₂⁻¹ W; the backward sweep
            // starts by applying L₂₂⁻ᵀ to them.
            let tail = &mut x[(n - t) * k..];
            let y = MatRef::from_row_major_slice(&*tail, t, k);
            let mut w = &l22 * y;
            schur(w.as_mut())?;
            let back = l22.transpose() * &w;
            for (i, row) in tail.chunks_exact_mut(k).enumerate() {
                for (j, v) in row.iter_mut().enumerate() {
                    *v = back[(i, j)];
                }
            }
            Ok(())
        })
    }

    /// Rows and columns `n − t..n` of the real factor `l`, dense lower-triangular.
    fn trailing_factor(
        &self,
        symbolic: &SymbolicCholesky<u32>,
        l: &[f64],
        t: usize,
    ) -> Result<Mat<f64>> {
        let f = self.structure(symbolic, l, l.len())?;
        if t > self.n {
            return Err(OperatorsError::DimensionMismatch {
                what: "trailing block size",
                expected: self.n,
                got: t,
            });
        }
        Ok(super::supernodal::trailing_block(f.sym, l, t))
    }

    /// The structure of `symbolic` with `values`, after checking that it is the analysed one
    /// and that the factor holds `factor_len` values.
    fn structure<'a, T>(
        &'a self,
        symbolic: &'a SymbolicCholesky<u32>,
        values: &'a [T],
        factor_len: usize,
    ) -> Result<Structure<'a, T>> {
        let SymbolicCholeskyRaw::Supernodal(sym) = symbolic.raw() else {
            return Err(OperatorsError::InvalidArgument("simplicial analysis".into()));
        };
        check_length("factor values", self.len_val, factor_len)?;
        check_length("factor size", self.n, sym.nrows())?;
        check_length("factor values", self.len_val, sym.len_val())?;
        Ok(Structure {
            sym,
            super_of: &self.plan.super_of,
            entries: &self.entries,
            entry_ptr: &self.entry_ptr,
            values,
            rest: &self.plan.rest,
            rest_off: &self.rest_off,
        })
    }
}

fn check_length(what: &'static str, expected: usize, got: usize) -> Result<()> {
    if expected == got {
        Ok(())
    } else {
        Err(OperatorsError::DimensionMismatch { what, expected, got })
    }
}

/// Solves with the factor in `f.values` by [`PlainSweeps`], scheduled by `plan` as the real
/// sweeps are (a sparse right-hand side, such as LSCM's few pinned neighbours, restricts the
/// forward sweep to its reach).
fn generic_solve<T: FactorScalar>(
    f: &Structure<'_, T>,
    plan: &SweepPlan,
    perm: Option<(&[u32], &[u32])>,
    rhs: MatMut<'_, T>,
) {
    let done: Result<(), std::convert::Infallible> =
        super::supernodal::solve_with(&PlainSweeps(f), perm, plan, rhs, |_, _| Ok(()));
    let Ok(()) = done;
}

/// The sweeps of a factor of any [`FactorScalar`] as plain loops (the complex factors'; real
/// ones take `supernodal`'s tuned loops).
struct PlainSweeps<'a, 'f, T>(&'a Structure<'f, T>);

impl<T: FactorScalar> super::supernodal::Sweeps for PlainSweeps<'_, '_, T> {
    type T = T;

    fn n_supernodes(&self) -> usize {
        self.0.sym.n_supernodes()
    }

    fn n_values(&self) -> usize {
        self.0.values.len()
    }

    fn forward(
        &self,
        order: impl Iterator<Item = usize>,
        own: &mut [T],
        c0: usize,
        c1: usize,
        tail: &mut [T],
        rest_index: &[u32],
        k: usize,
    ) {
        if k == 1 {
            forward(self.0, order, own, c0, c1, tail, rest_index, 1)
        } else {
            forward(self.0, order, own, c0, c1, tail, rest_index, k)
        }
    }

    fn backward(
        &self,
        order: impl Iterator<Item = usize>,
        own: &mut [T],
        c0: usize,
        c1: usize,
        tail: &[T],
        rest_index: &[u32],
        k: usize,
    ) {
        if k == 1 {
            backward(self.0, order, own, c0, c1, tail, rest_index, 1)
        } else {
            backward(self.0, order, own, c0, c1, tail, rest_index, k)
        }
    }
}

/// `L y = b` over the supernodes `order` (ascending) on rows `c0..c1` held in `own`; updates of
/// rows from `c1` on (the rest's) are subtracted from `tail` at their `rest_index`. Each
/// supernode's update of its rows below is summed in a contiguous buffer and scattered once.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn forward<T: FactorScalar>(
    f: &Structure<'_, T>,
    order: impl Iterator<Item = usize>,
    own: &mut [T],
    c0: usize,
    c1: usize,
    tail: &mut [T],
    rest_index: &[u32],
    k: usize,
) {
    let mut xj = vec![T::ZERO; k];
    let mut tmp: Vec<T> = Vec::new();
    for s in order {
        let (b, m, nr, blk, rows) = f.block(s);
        let b = b - c0;
        tmp.clear();
        tmp.resize(rows.len() * k, T::ZERO);
        for j in 0..m {
            let col = &blk[j * nr..(j + 1) * nr];
            let inv = 1.0 / col[j].re();
            for (t, v) in xj.iter_mut().zip(&mut own[(b + j) * k..(b + j + 1) * k]) {
                *v = v.scale(inv);
                *t = *v;
            }
            for i in j + 1..m {
                let v = col[i];
                for (t, &y) in own[(b + i) * k..(b + i + 1) * k].iter_mut().zip(&xj) {
                    *t = t.minus(T::ZERO.mul_acc::<false>(v, y));
                }
            }
            if k == 1 {
                let y = xj[0];
                for (t, &v) in tmp.iter_mut().zip(&col[m..]) {
                    *t = t.mul_acc::<false>(v, y);
                }
            } else {
                for (t, &v) in tmp.chunks_exact_mut(k).zip(&col[m..]) {
                    for (a, &y) in t.iter_mut().zip(&xj) {
                        *a = a.mul_acc::<false>(v, y);
                    }
                }
            }
        }
        for (&r, t) in rows.iter().zip(tmp.chunks_exact(k)) {
            let dst = super::supernodal::row_mut(own, tail, r as usize, (c0, c1), rest_index, k);
            for (a, &u) in dst.iter_mut().zip(t) {
                *a = a.minus(u);
            }
        }
    }
}

/// `Lᴴ x = y` over the supernodes `order` (descending), writing rows `c0..c1` held in `own` and
/// reading rows from `c1` on (the rest's, already solved) in `tail` at their `rest_index`.
/// Each supernode's rows below are gathered once into a contiguous buffer.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn backward<T: FactorScalar>(
    f: &Structure<'_, T>,
    order: impl Iterator<Item = usize>,
    own: &mut [T],
    c0: usize,
    c1: usize,
    tail: &[T],
    rest_index: &[u32],
    k: usize,
) {
    let mut xj = vec![T::ZERO; k];
    let mut tmp: Vec<T> = Vec::new();
    for s in order {
        let (b, m, nr, blk, rows) = f.block(s);
        let b = b - c0;
        tmp.clear();
        for &r in rows {
            let src = super::supernodal::row_ref(own, tail, r as usize, (c0, c1), rest_index, k);
            tmp.extend_from_slice(src);
        }
        for j in (0..m).rev() {
            let col = &blk[j * nr..(j + 1) * nr];
            xj.iter_mut().for_each(|a| *a = T::ZERO);
            if k == 1 {
                let mut acc = T::ZERO;
                for (&v, &y) in col[m..].iter().zip(&tmp) {
                    acc = acc.mul_acc::<false>(v.conj(), y);
                }
                xj[0] = acc;
            } else {
                for (&v, t) in col[m..].iter().zip(tmp.chunks_exact(k)) {
                    let v = v.conj();
                    for (a, &y) in xj.iter_mut().zip(t) {
                        *a = a.mul_acc::<false>(v, y);
                    }
                }
            }
            for i in j + 1..m {
                let v = col[i].conj();
                for (a, &y) in xj.iter_mut().zip(&own[(b + i) * k..(b + i + 1) * k]) {
                    *a = a.mul_acc::<false>(v, y);
                }
            }
            let inv = 1.0 / col[j].re();
            for (t, &a) in own[(b + j) * k..(b + j + 1) * k].iter_mut().zip(&xj) {
                *t = t.minus(a).scale(inv);
            }
        }
    }
}

/// Multiply-adds of every supernode's own panel and of the updates it sends (`Σ c²` over its
/// columns' counts): the weight of the parallel cut.
fn supernode_flops(sym: &SymbolicSupernodalCholesky<u32>) -> Vec<usize> {
    let (b, e) = (sym.supernode_begin(), sym.supernode_end());
    let cp = sym.col_ptr_for_val();
    (0..sym.n_supernodes())
        .map(|s| {
            let m = (e[s] - b[s]) as usize;
            let nr = (cp[s + 1] - cp[s]) as usize / m;
            (0..m).map(|c| (nr - c) * (nr - c)).sum::<usize>().max(1)
        })
        .collect()
}

/// The waiting lists: `head[s]` the first finished supernode with an update pending for `s`,
/// `next[d]` the one after `d`, `ptr[d]` the index in `d`'s row pattern of its first row not
/// yet applied.
struct Lists {
    head: Vec<u32>,
    next: Vec<u32>,
    ptr: Vec<u32>,
}

/// A window of the lists (supernodes `lo..hi` of [`Range`]).
struct ListsMut<'a> {
    head: &'a mut [u32],
    next: &'a mut [u32],
    ptr: &'a mut [u32],
}

/// The supernodes `lo..hi` a worker owns, the first factor value its slice holds, and the
/// parallelism of its dense kernels.
#[derive(Clone, Copy)]
struct Scope {
    lo: usize,
    hi: usize,
    vbase: usize,
    par: Par,
}

/// What a worker does besides factoring its supernodes.
#[derive(Clone, Copy)]
enum Phase<'a, T> {
    /// A group's: then sums its supernodes' updates of the rest into its rest buffer.
    Group,
    /// The rest's: adds the groups' rest buffers (in group order) to each supernode first,
    /// where a group updated it.
    Rest(&'a [(&'a [T], &'a [bool])]),
}

type Task<'a, T> = (super::sweep_plan::Group, &'a mut [T], ListsMut<'a>);

/// The factor values and lists cut into the plan's groups.
fn split_groups<'a, T>(
    plan: &SweepPlan,
    cp: &[u32],
    l: &'a mut [T],
    lists: &'a mut Lists,
) -> Vec<Task<'a, T>> {
    let mut out = Vec::with_capacity(plan.groups.len());
    let (mut vals, mut head, mut next, mut ptr) =
        (l, &mut lists.head[..], &mut lists.next[..], &mut lists.ptr[..]);
    let (mut at_v, mut at_s) = (0usize, 0usize);
    for g in &plan.groups {
        let (v0, v1) = (cp[g.lo] as usize, cp[g.hi] as usize);
        let (_, t) = std::mem::take(&mut vals).split_at_mut(v0 - at_v);
        let (own_v, t) = t.split_at_mut(v1 - v0);
        vals = t;
        at_v = v1;
        let cut = |x: &mut &'a mut [u32]| {
            let (_, t) = std::mem::take(x).split_at_mut(g.lo - at_s);
            let (own, t) = t.split_at_mut(g.hi - g.lo);
            *x = t;
            own
        };
        let (h, nx, p) = (cut(&mut head), cut(&mut next), cut(&mut ptr));
        at_s = g.hi;
        out.push((*g, own_v, ListsMut { head: h, next: nx, ptr: p }));
    }
    out
}

/// The supernodal structure, the supernode of every column, and the matrix's entries by
/// supernode.
struct Structure<'a, T> {
    sym: &'a SymbolicSupernodalCholesky<u32>,
    super_of: &'a [u32],
    entries: &'a [(u32, u32)],
    entry_ptr: &'a [u32],
    values: &'a [T],
    /// The plan's rest, ascending, and each rest supernode's offset in a rest buffer.
    rest: &'a [u32],
    rest_off: &'a [u32],
}

impl<T> Structure<'_, T> {
    /// The rows below supernode `s`'s diagonal block.
    #[inline(always)]
    fn rows(&self, s: usize) -> &[u32] {
        let cp = self.sym.col_ptr_for_row_idx();
        &self.sym.row_idx()[cp[s] as usize..cp[s + 1] as usize]
    }

    /// Supernode `s` in the factor `self.values`: first column, columns, rows (diagonal block
    /// and below), its column-major values and its rows below the diagonal block.
    #[inline(always)]
    fn block(&self, s: usize) -> (usize, usize, usize, &[T], &[u32]) {
        let (b, m, v0, v1) = self.cols(s);
        let rows = self.rows(s);
        (b, m, m + rows.len(), &self.values[v0..v1], rows)
    }

    /// First column, columns, and the first factor value of supernode `s`.
    #[inline(always)]
    fn cols(&self, s: usize) -> (usize, usize, usize, usize) {
        let b = self.sym.supernode_begin()[s] as usize;
        let e = self.sym.supernode_end()[s] as usize;
        let cp = self.sym.col_ptr_for_val();
        (b, e - b, cp[s] as usize, cp[s + 1] as usize)
    }
}

/// One thread's scratch.
struct Worker<T> {
    /// Row → its index among the rows of the supernode being factored.
    map: Vec<u32>,
    /// An update before it is scattered.
    buf: Vec<T>,
    /// The update's rows as indices into the target supernode.
    rel: Vec<u32>,
    /// faer's dense Cholesky scratch.
    dense: MemBuffer,
    /// A group's updates of the rest's blocks, and its lists of them by rest supernode.
    rest_buf: Vec<T>,
    rest_head: Vec<u32>,
    /// The rest supernodes a group's updates reached: the only blocks of `rest_buf` written
    /// (and, from a fresh zeroed buffer, the only pages touched).
    rest_touched: Vec<bool>,
}

impl<T: FactorScalar> Worker<T> {
    /// Scratch for `n` rows, `ns` supernodes, supernodes of at most `max_cols` columns.
    fn new(n: usize, ns: usize, max_cols: usize) -> Result<Self> {
        let req = faer::linalg::cholesky::llt::factor::cholesky_in_place_scratch::<T>(
            max_cols,
            Par::Seq,
            Default::default(),
        );
        let dense = MemBuffer::try_new(req)
            .map_err(|_| OperatorsError::Resource(faer::sparse::FaerError::OutOfMemory))?;
        Ok(Self {
            map: vec![0; n],
            buf: Vec::new(),
            rel: Vec::new(),
            dense,
            rest_buf: Vec::new(),
            rest_head: vec![NONE; ns],
            rest_touched: vec![false; ns],
        })
    }

    /// A zero rest buffer of `len` values for a group: fresh from the allocator's zeroed pages
    /// (a group updates only its ancestors, and the pages of the other blocks are never
    /// touched), or the last factorisation's with the blocks it wrote cleared.
    fn clear_rest(&mut self, f: &Structure<'_, T>, len: usize) {
        if self.rest_buf.len() != len {
            self.rest_buf = super::buffer::factor_values(len);
            self.rest_touched.iter_mut().for_each(|t| *t = false);
            return;
        }
        for &t in f.rest {
            let t = t as usize;
            if std::mem::take(&mut self.rest_touched[t]) {
                let (_, _, v0, v1) = f.cols(t);
                let off = f.rest_off[t] as usize;
                self.rest_buf[off..off + (v1 - v0)].fill(T::ZERO);
            }
        }
    }

    /// Factors the supernodes `order` (ascending); `vals` holds the factor values from
    /// `range.vbase` on, and `lists` the lists of `range.lo..range.hi`, the only supernodes
    /// linked into.
    fn run(
        &mut self,
        f: &Structure<'_, T>,
        order: impl Iterator<Item = usize>,
        vals: &mut [T],
        lists: ListsMut<'_>,
        range: Scope,
        phase: Phase<'_, T>,
    ) -> Result<()> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the CPU has AVX2 and FMA, checked just above.
            #[allow(unsafe_code)]
            return unsafe { self.run_avx2(f, order, vals, lists, range, phase) };
        }
        self.run_with::<false>(f, order, vals, lists, range, phase)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn run_avx2(
        &mut self,
        f: &Structure<'_, T>,
        order: impl Iterator<Item = usize>,
        vals: &mut [T],
        lists: ListsMut<'_>,
        range: Scope,
        phase: Phase<'_, T>,
    ) -> Result<()> {
        self.run_with::<true>(f, order, vals, lists, range, phase)
    }

    #[inline(always)]
    fn run_with<const FMA: bool>(
        &mut self,
        f: &Structure<'_, T>,
        order: impl Iterator<Item = usize>,
        vals: &mut [T],
        lists: ListsMut<'_>,
        range: Scope,
        phase: Phase<'_, T>,
    ) -> Result<()> {
        let ListsMut { head, next, ptr } = lists;
        let lo = range.lo;
        for s in order {
            let (b, m, nr, v0, v1) = self.target(f, s);
            let rows_s = f.rows(s);
            let (done, cur) = vals.split_at_mut(v0 - range.vbase);
            let cur = &mut cur[..v1 - v0];
            cur.fill(T::ZERO);
            for &(pos, e) in &f.entries[f.entry_ptr[s] as usize..f.entry_ptr[s + 1] as usize] {
                let t = pos as usize - v0;
                let v = f.values[(e & !CONJ) as usize];
                cur[t] = cur[t].plus(if e & CONJ != 0 { v.conj() } else { v });
            }
            if let Phase::Rest(bufs) = phase {
                let off = f.rest_off[s] as usize;
                for &(buf, _) in bufs.iter().filter(|(_, touched)| touched[s]) {
                    for (c, &u) in cur.iter_mut().zip(&buf[off..off + (v1 - v0)]) {
                        *c = c.plus(u);
                    }
                }
            }
            let mut d = std::mem::replace(&mut head[s - lo], NONE);
            while d != NONE {
                let du = d as usize;
                let dn = next[du - lo];
                let target = (b, m, nr, range.par);
                let after =
                    self.apply::<FMA>(f, (done, range.vbase), du, &mut ptr[du - lo], target, cur);
                if let Some(t) = after {
                    if t < range.hi {
                        next[du - lo] = head[t - lo];
                        head[t - lo] = d;
                    }
                }
                d = dn;
            }
            self.panel::<FMA>(cur, nr, m, range.par)
                .map_err(|k| OperatorsError::NotPositiveDefinite { pivot: b + k })?;
            ptr[s - lo] = 0;
            if let Some(&r) = rows_s.first() {
                let t = f.super_of[r as usize] as usize;
                if t < range.hi {
                    next[s - lo] = head[t - lo];
                    head[t - lo] = s as u32;
                }
            }
        }
        if let Phase::Group = phase {
            self.push_rest::<FMA>(f, vals, next, ptr, range);
        }
        Ok(())
    }

    /// A group's updates of the rest, summed into its rest buffer: the rest's left-looking
    /// pulls, with the group's supernodes as the only descendants.
    #[inline(always)]
    fn push_rest<const FMA: bool>(
        &mut self,
        f: &Structure<'_, T>,
        vals: &[T],
        next: &mut [u32],
        ptr: &mut [u32],
        range: Scope,
    ) {
        let lo = range.lo;
        for d in range.lo..range.hi {
            let rows = f.rows(d);
            let p = ptr[d - lo] as usize;
            if p < rows.len() {
                let t = f.super_of[rows[p] as usize] as usize;
                next[d - lo] = self.rest_head[t];
                self.rest_head[t] = d as u32;
            }
        }
        let mut rest_buf = std::mem::take(&mut self.rest_buf);
        for &t in f.rest {
            let t = t as usize;
            let mut d = std::mem::replace(&mut self.rest_head[t], NONE);
            if d == NONE {
                continue;
            }
            let (b, m, nr, v0, v1) = self.target(f, t);
            let off = f.rest_off[t] as usize;
            let cur = &mut rest_buf[off..off + (v1 - v0)];
            self.rest_touched[t] = true;
            while d != NONE {
                let du = d as usize;
                let dn = next[du - lo];
                let target = (b, m, nr, Par::Seq);
                let after =
                    self.apply::<FMA>(f, (vals, range.vbase), du, &mut ptr[du - lo], target, cur);
                if let Some(t2) = after {
                    next[du - lo] = self.rest_head[t2];
                    self.rest_head[t2] = d;
                }
                d = dn;
            }
        }
        self.rest_buf = rest_buf;
    }

    /// Points the row map at supernode `s`'s rows; its first column, columns, rows and value
    /// range.
    #[inline(always)]
    fn target(&mut self, f: &Structure<'_, T>, s: usize) -> (usize, usize, usize, usize, usize) {
        let (b, m, v0, v1) = f.cols(s);
        let rows = f.rows(s);
        for t in 0..m {
            self.map[b + t] = t as u32;
        }
        for (i, &r) in rows.iter().enumerate() {
            self.map[r as usize] = (m + i) as u32;
        }
        (b, m, m + rows.len(), v0, v1)
    }

    /// Applies descendant `d`'s pending update to the target `(b, m, nr, par)` whose panel is
    /// `cur` (`vals` holds the factor values from `vbase` on), advances its row pointer `ptr`,
    /// and returns the supernode its next row belongs to.
    #[inline(always)]
    fn apply<const FMA: bool>(
        &mut self,
        f: &Structure<'_, T>,
        (vals, vbase): (&[T], usize),
        d: usize,
        ptr: &mut u32,
        (b, m, nr, par): (usize, usize, usize, Par),
        cur: &mut [T],
    ) -> Option<usize> {
        let (_, md, dv0, dv1) = f.cols(d);
        let rows_d = f.rows(d);
        let nrd = md + rows_d.len();
        let p1 = *ptr as usize;
        let mut p2 = p1;
        while p2 < rows_d.len() && (rows_d[p2] as usize) < b + m {
            p2 += 1;
        }
        let ld = &vals[dv0 - vbase..dv1 - vbase];
        self.update::<FMA>(ld, (nrd, md, md + p1, p2 - p1), &rows_d[p1..], b, cur, nr, par);
        *ptr = p2 as u32;
        rows_d.get(p2).map(|&r| f.super_of[r as usize] as usize)
    }

    /// Subtracts from the target panel `cur` (`nr` rows, first column `b`) the update of the
    /// descendant panel `ld` (`nrd × md`): `X Yᴴ` with `X` the descendant's rows from `p` on
    /// (global rows `rows`) and `Y` their first `w`, the ones in the target's columns.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn update<const FMA: bool>(
        &mut self,
        ld: &[T],
        (nrd, md, p, w): (usize, usize, usize, usize),
        rows: &[u32],
        b: usize,
        cur: &mut [T],
        nr: usize,
        par: Par,
    ) {
        let len = nrd - p;
        self.rel.clear();
        self.rel.extend(rows.iter().map(|&r| self.map[r as usize]));
        // Rows and columns landing on contiguous ranges of the target (usual between the large
        // separators at the top of the tree): the product goes straight into it, without a
        // temporary as large as the update. The part above the target's diagonal it also writes
        // is storage no kernel reads.
        let contiguous = w > 0
            && rows[w - 1] - rows[0] == (w - 1) as u32
            && self.rel[len - 1] - self.rel[0] == (len - 1) as u32;
        if contiguous && len * w * md >= T::DENSE_UPDATE {
            let x = MatRef::from_column_major_slice_with_stride(&ld[p..], len, md, nrd);
            let y = x.subrows(0, w);
            let c0 = rows[0] as usize - b;
            let dst =
                MatMut::from_column_major_slice_with_stride_mut(&mut cur[c0 * nr..], nr, w, nr)
                    .subrows_mut(self.rel[0] as usize, len);
            faer::linalg::matmul::matmul_with_conj(
                dst,
                Accum::Add,
                x,
                Conj::No,
                y.transpose(),
                Conj::Yes,
                T::from_re(-1.0),
                par,
            );
            return;
        }
        if self.buf.len() < len * w {
            self.buf.resize(len * w, T::ZERO);
        }
        let c = &mut self.buf[..len * w];
        if len * w * md >= T::DENSE_UPDATE {
            let x = MatRef::from_column_major_slice_with_stride(&ld[p..], len, md, nrd);
            let y = x.subrows(0, w);
            faer::linalg::matmul::matmul_with_conj(
                MatMut::from_column_major_slice_mut(c, len, w),
                Accum::Replace,
                x,
                Conj::No,
                y.transpose(),
                Conj::Yes,
                T::from_re(1.0),
                par,
            );
        } else {
            for jj in 0..w {
                let col = &mut c[jj * len..(jj + 1) * len];
                col[jj..].fill(T::ZERO);
                for k in 0..md {
                    let a = ld[k * nrd + p + jj].conj();
                    let x = &ld[k * nrd + p..k * nrd + p + len];
                    for (ci, &xi) in col[jj..].iter_mut().zip(&x[jj..]) {
                        *ci = ci.mul_acc::<FMA>(xi, a);
                    }
                }
            }
        }
        for jj in 0..w {
            let base = (rows[jj] as usize - b) * nr;
            let target = &mut cur[base..base + nr];
            for (i, &ci) in c[jj * len..(jj + 1) * len].iter().enumerate().skip(jj) {
                let t = self.rel[i] as usize;
                target[t] = target[t].minus(ci);
            }
        }
    }

    /// Factors the panel `cur` (`nr × m`, its top `m × m` the diagonal block) in place:
    /// `L₁₁ L₁₁ᴴ = A₁₁`, `L₂₁ = A₂₁ L₁₁⁻ᴴ`. `Err(k)` when pivot `k` is not positive.
    #[inline(always)]
    fn panel<const FMA: bool>(
        &mut self,
        cur: &mut [T],
        nr: usize,
        m: usize,
        par: Par,
    ) -> std::result::Result<(), usize> {
        if m >= DENSE_PANEL {
            let a = MatMut::from_column_major_slice_mut(cur, nr, m);
            let (mut top, bot) = a.split_at_row_mut(m);
            faer::linalg::cholesky::llt::factor::cholesky_in_place(
                top.as_mut(),
                Default::default(),
                par,
                MemStack::new(&mut self.dense),
                Default::default(),
            )
            .map_err(|LltError::NonPositivePivot { index }| index)?;
            faer::linalg::triangular_solve::solve_lower_triangular_in_place(
                top.as_ref().conjugate(),
                bot.transpose_mut(),
                par,
            );
            return Ok(());
        }
        for k in 0..m {
            let (left, right) = cur.split_at_mut((k + 1) * nr);
            let colk = &mut left[k * nr..];
            let piv = colk[k].re();
            if !(piv > 0.0 && piv.is_finite()) {
                return Err(k);
            }
            let d = piv.sqrt();
            colk[k] = T::from_re(d);
            let inv = 1.0 / d;
            for v in &mut colk[k + 1..] {
                *v = v.scale(inv);
            }
            let colk = &left[k * nr..];
            for j in k + 1..m {
                let a = colk[j].conj();
                let colj = &mut right[(j - k - 1) * nr..(j - k) * nr];
                for (t, &x) in colj[j..].iter_mut().zip(&colk[j..]) {
                    *t = t.mul_acc::<FMA>(x, T::ZERO.minus(a));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use faer::c64;
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::solvers::Solve;
    use faer::perm::PermRef;
    use faer::sparse::linalg::SupernodalThreshold;
    use faer::sparse::linalg::cholesky::{
        CholeskySymbolicParams, SymbolicCholesky, SymmetricOrdering, factorize_symbolic_cholesky,
    };
    use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
    use faer::{Par, Side};

    use super::{FactorScalar, FactorScratch, SupernodalNumeric};
    use crate::error::OperatorsError;
    use crate::solver::{add_scaled, nested_dissection};
    use crate::{laplacian::cotan_laplacian, mass};

    /// A heat system `M − tL` on a torus (7,200 vertices): its pattern and values.
    fn heat_system() -> (SymbolicSparseColMat<u32>, Vec<f64>) {
        let s = meridian_mesh_core::shapes::torus(1.0, 0.3, 120, 60).unwrap();
        let l = cotan_laplacian(&s).unwrap();
        let m = mass::diagonal(&mass::vertex_areas(&s, mass::MassKind::Voronoi));
        let a = add_scaled(&m, &l, -1e-3).unwrap();
        (a.symbolic().to_owned().unwrap(), a.val().to_vec())
    }

    fn analyse(
        p: &SymbolicSparseColMat<u32>,
        nd: Option<&(Vec<u32>, Vec<u32>)>,
    ) -> SymbolicCholesky<u32> {
        let ord = match nd {
            Some((f, i)) => SymmetricOrdering::Custom(PermRef::new_checked(f, i, p.nrows())),
            None => SymmetricOrdering::Amd,
        };
        factorize_symbolic_cholesky(
            p.as_ref(),
            Side::Lower,
            ord,
            CholeskySymbolicParams {
                supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
                ..Default::default()
            },
        )
        .unwrap()
    }

    /// faer's numeric factor of the same analysis.
    fn faer_factor<T: FactorScalar>(
        sym: &SymbolicCholesky<u32>,
        p: &SymbolicSparseColMat<u32>,
        vals: &[T],
    ) -> Vec<T> {
        let mut l = vec![T::ZERO; sym.len_val()];
        let req = sym.factorize_numeric_llt_scratch::<T>(Par::Seq, Default::default());
        let mut mem = MemBuffer::new(req);
        sym.factorize_numeric_llt::<T>(
            &mut l,
            SparseColMatRef::new(p.as_ref(), vals),
            Side::Lower,
            Default::default(),
            Par::Seq,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .unwrap();
        l
    }

    /// The largest difference on the factor's lower triangles, relative to its largest entry.
    fn lower_difference<T: FactorScalar>(sym: &SymbolicCholesky<u32>, a: &[T], b: &[T]) -> f64 {
        let faer::sparse::linalg::cholesky::SymbolicCholeskyRaw::Supernodal(s) = sym.raw() else {
            panic!("supernodal expected")
        };
        let (begin, end, cp) = (s.supernode_begin(), s.supernode_end(), s.col_ptr_for_val());
        let (mut diff, mut big) = (0.0f64, 0.0f64);
        for k in 0..s.n_supernodes() {
            let m = (end[k] - begin[k]) as usize;
            let nr = (cp[k + 1] - cp[k]) as usize / m;
            for j in 0..m {
                for i in j..nr {
                    let at = cp[k] as usize + j * nr + i;
                    diff = diff.max(a[at].minus(b[at]).abs2().sqrt());
                    big = big.max(a[at].abs2().sqrt());
                }
            }
        }
        diff / big
    }

    #[test]
    fn real_factor_equals_faers_with_amd_and_nested_dissection() {
        let (p, vals) = heat_system();
        let nd = nested_dissection(p.as_ref()).unwrap();
        for order in [None, Some(&nd)] {
            let sym = analyse(&p, order);
            let num = SupernodalNumeric::new(&sym, p.as_ref()).unwrap();
            assert!(num.parallel(), "the torus factor is large enough for two subtrees");
            let mut l = vec![f64::NAN; sym.len_val()];
            num.factor(&sym, &vals, &mut l).unwrap();
            let reference = faer_factor(&sym, &p, &vals);
            let d = lower_difference(&sym, &l, &reference);
            assert!(d < 1e-12, "relative difference {d:e}");
            let n = p.nrows();
            let b = faer::Mat::<f64>::from_fn(n, 1, |i, _| (i % 11) as f64 - 5.0);
            let mut x = b.clone();
            num.solve_in_place(&sym, &l, x.as_mut()).unwrap();
            let a = faer::sparse::SparseColMatRef::new(p.as_ref(), &vals);
            // The stored pattern is symmetric (both triangles), so A x is the plain product.
            let r = a * &x - &b;
            assert!(r.norm_l2() < 1e-10 * b.norm_l2(), "residual {:e}", r.norm_l2() / b.norm_l2());
        }
    }

    /// `‖A x − b‖₂` for the Hermitian `A` whose lower triangle is stored on `p` as `vals`.
    fn hermitian_residual(
        p: &SymbolicSparseColMat<u32>,
        vals: &[c64],
        x: &faer::Mat<c64>,
        b: &faer::Mat<c64>,
    ) -> f64 {
        let mut r = b.clone();
        for c in 0..p.ncols() {
            let (lo, hi) = (p.col_ptr()[c] as usize, p.col_ptr()[c + 1] as usize);
            for (&row, &v) in p.row_idx_of_col_raw(c).iter().zip(&vals[lo..hi]) {
                let row = row as usize;
                if row < c {
                    continue;
                }
                for j in 0..b.ncols() {
                    r[(row, j)] -= v * x[(c, j)];
                    if row != c {
                        r[(c, j)] -= v.conj() * x[(row, j)];
                    }
                }
            }
        }
        r.norm_l2()
    }

    #[test]
    fn complex_hermitian_factor_equals_faers() {
        let (p, vals) = heat_system();
        // Lower entries l·(1 + 0.3i): Hermitian, and the diagonal kept dominant.
        let mut cvals: Vec<c64> = Vec::with_capacity(vals.len());
        for c in 0..p.ncols() {
            let rows = p.row_idx_of_col_raw(c);
            let (lo, hi) = (p.col_ptr()[c] as usize, p.col_ptr()[c + 1] as usize);
            let off: f64 = rows
                .iter()
                .zip(&vals[lo..hi])
                .filter(|(r, _)| **r as usize != c)
                .map(|(_, v)| 2.0 * v.abs())
                .sum();
            for (&r, &v) in rows.iter().zip(&vals[lo..hi]) {
                cvals.push(if r as usize == c {
                    c64::new(v + off, 0.0)
                } else {
                    c64::new(v, 0.3 * v)
                });
            }
        }
        let sym = analyse(&p, None);
        let num = SupernodalNumeric::new(&sym, p.as_ref()).unwrap();
        let mut l = vec![c64::new(0.0, 0.0); sym.len_val()];
        num.factor(&sym, &cvals, &mut l).unwrap();
        let reference = faer_factor(&sym, &p, &cvals);
        let d = lower_difference(&sym, &l, &reference);
        assert!(d < 1e-12, "relative difference {d:e}");
        // The sweeps solve the system: residual of A x = b with A's upper triangle the
        // conjugate of the stored lower one.
        let n = p.nrows();
        let b = faer::Mat::<c64>::from_fn(n, 2, |i, j| {
            c64::new((i % 7) as f64 - 3.0, (j + i % 3) as f64)
        });
        let mut x = b.clone();
        num.solve_in_place(&sym, &l, x.as_mut()).unwrap();
        let r = hermitian_residual(&p, &cvals, &x, &b);
        assert!(r < 1e-10 * b.norm_l2(), "residual {:e}", r / b.norm_l2());
        // One column at a time (its own specialised sweep), on one thread or two: the same bits
        // (the subtree sweeps' buffers are added in a fixed order).
        assert!(num.parallel());
        let single = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| {
                let mut y = b.subcols(1, 1).to_owned();
                num.solve_in_place(&sym, &l, y.as_mut()).unwrap();
                y
            })
        };
        let (one, two) = (single(1), single(2));
        assert!(one == two, "thread count changed the solve");
        let d = (0..n).map(|i| (one[(i, 0)] - x[(i, 1)]).abs2().sqrt()).fold(0.0, f64::max);
        assert!(d < 1e-12 * x.norm_max(), "one column vs two: {d:e}");
        // A right-hand side with three non-zero rows takes the forward sweep over its reach
        // alone: the same solution as the dense matrix's.
        let mut sparse = faer::Mat::<c64>::zeros(n, 1);
        for (i, v) in
            [(5, c64::new(1.0, -2.0)), (1000, c64::new(0.5, 0.0)), (4000, c64::new(0.0, 3.0))]
        {
            sparse[(i, 0)] = v;
        }
        let mut y = sparse.clone();
        num.solve_in_place(&sym, &l, y.as_mut()).unwrap();
        let r = hermitian_residual(&p, &cvals, &y, &sparse);
        assert!(r < 1e-10 * sparse.norm_l2(), "sparse residual {r:e}");
    }

    #[test]
    fn bits_do_not_depend_on_the_thread_count_and_scratch_is_reusable() {
        let (p, vals) = heat_system();
        let sym = analyse(&p, None);
        let num = SupernodalNumeric::new(&sym, p.as_ref()).unwrap();
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| {
                let mut l = vec![0.0; sym.len_val()];
                let mut scratch = FactorScratch::default();
                num.factor_with(&sym, &vals, &mut l, &mut scratch).unwrap();
                let first = l.clone();
                num.factor_with(&sym, &vals, &mut l, &mut scratch).unwrap();
                assert_eq!(first, l, "refactoring with kept scratch");
                l
            })
        };
        assert_eq!(run(1), run(2));
    }

    #[test]
    fn indefinite_and_mismatched_input_are_errors() {
        let (p, vals) = heat_system();
        let sym = analyse(&p, None);
        let num = SupernodalNumeric::new(&sym, p.as_ref()).unwrap();
        let neg: Vec<f64> = vals.iter().map(|v| -v).collect();
        let mut l = vec![0.0; sym.len_val()];
        assert!(matches!(
            num.factor(&sym, &neg, &mut l),
            Err(OperatorsError::NotPositiveDefinite { .. })
        ));
        assert!(matches!(
            num.factor(&sym, &vals[1..], &mut l),
            Err(OperatorsError::DimensionMismatch { .. })
        ));
        let small = SymbolicSparseColMat::<u32>::new_checked(2, 2, vec![0, 1, 2], None, vec![0, 1]);
        assert!(SupernodalNumeric::new(&sym, small.as_ref()).is_none());
    }

    /// A small heat system (a 24 × 12 torus, 288 unknowns) as a dense matrix too.
    fn small_system() -> (SymbolicSparseColMat<u32>, Vec<f64>, faer::Mat<f64>) {
        let s = meridian_mesh_core::shapes::torus(1.0, 0.3, 24, 12).unwrap();
        let l = cotan_laplacian(&s).unwrap();
        let m = mass::diagonal(&mass::vertex_areas(&s, mass::MassKind::Voronoi));
        let a = add_scaled(&m, &l, -1e-2).unwrap();
        let n = a.nrows();
        let mut dense = faer::Mat::<f64>::zeros(n, n);
        for c in 0..n {
            let (lo, hi) = (a.col_ptr()[c] as usize, a.col_ptr()[c + 1] as usize);
            for (&r, &v) in a.row_idx_of_col_raw(c).iter().zip(&a.val()[lo..hi]) {
                dense[(r as usize, c)] = v;
            }
        }
        (a.symbolic().to_owned().unwrap(), a.val().to_vec(), dense)
    }

    /// [`small_system`] factored: its pattern, dense matrix, analysis, plan and factor.
    fn small_factored() -> (
        SymbolicSparseColMat<u32>,
        faer::Mat<f64>,
        SymbolicCholesky<u32>,
        SupernodalNumeric,
        Vec<f64>,
    ) {
        let (p, vals, dense) = small_system();
        let sym = analyse(&p, None);
        let num = SupernodalNumeric::new(&sym, p.as_ref()).unwrap();
        let mut l = vec![0.0; sym.len_val()];
        num.factor(&sym, &vals, &mut l).unwrap();
        (p, dense, sym, num, l)
    }

    #[test]
    fn trailing_schur_is_the_dense_schur_complement() {
        let (p, dense, sym, num, l) = small_factored();
        let (n, t) = (p.nrows(), 20);
        let fwd = sym.perm().unwrap().arrays().0;
        let pa = faer::Mat::from_fn(n, n, |i, j| dense[(fwd[i] as usize, fwd[j] as usize)]);
        let a11 = pa.submatrix(0, 0, n - t, n - t).to_owned();
        let a12 = pa.submatrix(0, n - t, n - t, t).to_owned();
        let x = a11.llt(Side::Lower).unwrap().solve(&a12);
        let expected = pa.submatrix(n - t, n - t, t, t) - a12.transpose() * &x;
        let s = num.trailing_schur(&sym, &l, t).unwrap();
        let d = (&s - &expected).norm_max() / expected.norm_max();
        assert!(d < 1e-12, "relative difference {d:e}");
        assert!(num.trailing_schur(&sym, &l, n + 1).is_err());
    }

    /// A Schur hook that solves with the dense factor `llt` in place.
    fn solving_with(
        llt: &faer::linalg::solvers::Llt<f64>,
    ) -> impl FnOnce(faer::MatMut<'_, f64>) -> crate::error::Result<()> + '_ {
        move |mut w| {
            let z = llt.solve(&w);
            w.copy_from(&z);
            Ok(())
        }
    }

    #[test]
    fn schur_solve_solves_the_corrected_system() {
        let (p, dense, sym, num, l) = small_factored();
        let (n, t) = (p.nrows(), 17);
        let fwd = sym.perm().unwrap().arrays().0;
        let b = faer::Mat::<f64>::from_fn(n, 2, |i, j| ((i * 5 + j * 3) % 13) as f64 - 6.0);
        // S' = S + D with D symmetric positive definite: M = A + Pᵀ [0 0; 0 D] P.
        let d = faer::Mat::<f64>::from_fn(t, t, |i, j| {
            if i == j { 2.0 + i as f64 } else { 0.5 / (1.0 + (i + j) as f64) }
        });
        let s = num.trailing_schur(&sym, &l, t).unwrap();
        let sp = (&s + &d).llt(Side::Lower).unwrap();
        let mut x = b.clone();
        num.solve_in_place_with_schur(&sym, &l, x.as_mut(), t, solving_with(&sp)).unwrap();
        let mut m = dense.clone();
        for i in 0..t {
            for j in 0..t {
                m[(fwd[n - t + i] as usize, fwd[n - t + j] as usize)] += d[(i, j)];
            }
        }
        let r = &m * &x - &b;
        assert!(r.norm_l2() < 1e-10 * b.norm_l2(), "residual {:e}", r.norm_l2() / b.norm_l2());
        // Solving with S itself is the plain solve; an error of the hook ends the solve.
        let exact = s.llt(Side::Lower).unwrap();
        let mut y = b.clone();
        num.solve_in_place_with_schur(&sym, &l, y.as_mut(), t, solving_with(&exact)).unwrap();
        let mut plain = b.clone();
        num.solve_in_place(&sym, &l, plain.as_mut()).unwrap();
        assert!((&y - &plain).norm_max() < 1e-10 * plain.norm_max());
        let failed = num.solve_in_place_with_schur(&sym, &l, y.as_mut(), t, |_| {
            Err(OperatorsError::InvalidArgument("hook".into()))
        });
        assert!(matches!(failed, Err(OperatorsError::InvalidArgument(_))));
    }
}
