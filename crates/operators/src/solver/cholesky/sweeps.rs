//! Triangular solves with a factor of any [`FactorScalar`] as plain loops (the complex factors';
//! real ones take the tuned loops of `sweeps_real`), scheduled by the same [`SweepPlan`].

use faer::MatMut;
use faer::sparse::linalg::cholesky::supernodal::SymbolicSupernodalCholesky;

use super::*;
use crate::error::Result;

impl SupernodalNumeric {
    /// Solves `A X = B` in place (`rhs` is `n × k`) with the factor `l` from
    /// [`SupernodalNumeric::factor`] on `symbolic`, all columns in one forward and one backward
    /// pass over the factor: real factors by the tree-parallel sweeps `SpdSolver` uses, complex
    /// ones by plain sweeps that touch a supernode's rows below its diagonal block once (faer's
    /// supernodal solve pays two dense-kernel calls per supernode, most of a solve on meshes).
    ///
    /// # Errors
    /// [`OperatorsError::LengthMismatch`] for a factor or right-hand side of the wrong size.
    #[cfg(test)]
    pub fn solve_in_place<T: FactorScalar>(
        &self,
        symbolic: &faer::sparse::linalg::cholesky::SymbolicCholesky<u32>,
        l: &[T],
        rhs: MatMut<'_, T>,
    ) -> Result<()> {
        check_length("right-hand side rows", self.n, rhs.nrows())?;
        let f = self.structure(symbolic, l, l.len())?;
        let perm = symbolic.perm().map(|p| p.arrays());
        T::solve_factor(f.sym, perm, &self.plan, l, rhs);
        Ok(())
    }
}

/// Solves with the factor in `f.values` by [`PlainSweeps`], scheduled by `plan` as the real
/// sweeps are (a sparse right-hand side, such as LSCM's few pinned neighbours, restricts the
/// forward sweep to its reach).
pub(super) fn generic_solve<T: FactorScalar>(
    symbolic: &SymbolicSupernodalCholesky<u32>,
    values: &[T],
    plan: &SweepPlan,
    perm: Option<(&[u32], &[u32])>,
    rhs: MatMut<'_, T>,
) {
    let f = PlainSweeps(Supernodes { symbolic, values });
    let done: Result<(), std::convert::Infallible> =
        super::sweeps_real::solve_with(&f, perm, plan, rhs, |_, _| Ok(()));
    let Ok(()) = done;
}

/// The sweeps of a factor of any [`FactorScalar`] as plain loops (the complex factors'; real
/// ones take `supernodal`'s tuned loops).
pub(super) struct PlainSweeps<'a, T>(Supernodes<'a, T>);

impl<T: FactorScalar> super::sweeps_real::Sweeps for PlainSweeps<'_, T> {
    type T = T;

    fn n_supernodes(&self) -> usize {
        self.0.symbolic.n_supernodes()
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
            forward(&self.0, order, own, c0, c1, tail, rest_index, 1)
        } else {
            forward(&self.0, order, own, c0, c1, tail, rest_index, k)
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
            backward(&self.0, order, own, c0, c1, tail, rest_index, 1)
        } else {
            backward(&self.0, order, own, c0, c1, tail, rest_index, k)
        }
    }
}

/// `L y = b` over the supernodes `order` (ascending) on rows `c0..c1` held in `own`; updates of
/// rows from `c1` on (the rest's) are subtracted from `tail` at their `rest_index`. Each
/// supernode's update of its rows below is summed in a contiguous buffer and scattered once.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn forward<T: FactorScalar>(
    f: &Supernodes<'_, T>,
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
        let Block { first: b, cols: m, rows: nr, values: blk, below: rows } = f.block(s);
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
            let dst = super::sweeps_real::row_mut(own, tail, r as usize, (c0, c1), rest_index, k);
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
pub(super) fn backward<T: FactorScalar>(
    f: &Supernodes<'_, T>,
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
        let Block { first: b, cols: m, rows: nr, values: blk, below: rows } = f.block(s);
        let b = b - c0;
        tmp.clear();
        for &r in rows {
            let src = super::sweeps_real::row_ref(own, tail, r as usize, (c0, c1), rest_index, k);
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
