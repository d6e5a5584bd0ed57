//! One worker's scratch and kernels: assembling a supernode, applying its descendants'
//! updates and factoring its panel, as plain loops compiled for AVX2/FMA where the CPU has
//! them, large blocks through faer's dense kernels.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltError;
use faer::{Accum, Conj, MatMut, MatRef, Par};

use super::*;
use crate::error::{OperatorsError, Result};

/// Panels from this many columns on go to faer's blocked dense Cholesky and triangular solve.
pub(super) const DENSE_PANEL: usize = 48;

/// The supernode an update goes to: columns `first..first + cols`, `rows` rows (diagonal block
/// and below), values `v0..v1` of the factor, and the parallelism of its dense kernels.
#[derive(Clone, Copy)]
pub(super) struct Target {
    pub(super) first: usize,
    pub(super) cols: usize,
    pub(super) rows: usize,
    pub(super) v0: usize,
    pub(super) v1: usize,
    pub(super) par: Par,
}

/// The finished factor values a worker reads: those from index `base` on.
#[derive(Clone, Copy)]
pub(super) struct Done<'a, T> {
    pub(super) values: &'a [T],
    pub(super) base: usize,
}

/// A descendant's pending update: its panel (`rows × cols`, column-major), the index `from` of
/// its first row that reaches the target, `width` of them in the target's columns, and their
/// global rows (`global`, from `from` on).
#[derive(Clone, Copy)]
pub(super) struct Descendant<'a, T> {
    pub(super) values: &'a [T],
    pub(super) rows: usize,
    pub(super) cols: usize,
    pub(super) from: usize,
    pub(super) width: usize,
    pub(super) global: &'a [u32],
}

/// One thread's scratch.
pub(super) struct Worker<T> {
    /// Row → its index among the rows of the supernode being factored.
    pub(super) map: Vec<u32>,
    /// An update before it is scattered.
    pub(super) buf: Vec<T>,
    /// The update's rows as indices into the target supernode.
    pub(super) rel: Vec<u32>,
    /// faer's dense Cholesky scratch.
    pub(super) dense: MemBuffer,
    /// A group's updates of the rest's blocks, and its lists of them by rest supernode.
    pub(super) rest_buf: Vec<T>,
    pub(super) rest_head: Vec<u32>,
    /// The rest supernodes a group's updates reached: the only blocks of `rest_buf` written
    /// (and, from a fresh zeroed buffer, the only pages touched).
    pub(super) rest_touched: Vec<bool>,
}

impl<T: FactorScalar> Worker<T> {
    /// Scratch for `n` rows, `ns` supernodes, supernodes of at most `max_cols` columns.
    pub(super) fn new(n: usize, ns: usize, max_cols: usize) -> Result<Self> {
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
    pub(super) fn clear_rest(&mut self, f: &Structure<'_, T>, len: usize) {
        if self.rest_buf.len() != len {
            self.rest_buf = crate::solver::buffer::factor_values(len);
            self.rest_touched.iter_mut().for_each(|t| *t = false);
            return;
        }
        for &t in f.rest {
            let t = t as usize;
            if std::mem::take(&mut self.rest_touched[t]) {
                let c = f.cols(t);
                let off = f.rest_off[t] as usize;
                self.rest_buf[off..off + (c.v1 - c.v0)].fill(T::ZERO);
            }
        }
    }

    /// Factors the supernodes `order` (ascending); `vals` holds the factor values from
    /// `scope.vbase` on, and `lists` the lists of `scope.lo..scope.hi`, the only supernodes
    /// linked into.
    pub(super) fn run(
        &mut self,
        f: &Structure<'_, T>,
        order: impl Iterator<Item = usize>,
        vals: &mut [T],
        lists: ListsMut<'_>,
        scope: Scope,
        phase: Phase<'_, T>,
    ) -> Result<()> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the CPU has AVX2 and FMA, checked just above.
            #[allow(unsafe_code)]
            return unsafe { self.run_avx2(f, order, vals, lists, scope, phase) };
        }
        self.run_with::<false>(f, order, vals, lists, scope, phase)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    pub(super) fn run_avx2(
        &mut self,
        f: &Structure<'_, T>,
        order: impl Iterator<Item = usize>,
        vals: &mut [T],
        lists: ListsMut<'_>,
        scope: Scope,
        phase: Phase<'_, T>,
    ) -> Result<()> {
        self.run_with::<true>(f, order, vals, lists, scope, phase)
    }

    #[inline(always)]
    pub(super) fn run_with<const FMA: bool>(
        &mut self,
        f: &Structure<'_, T>,
        order: impl Iterator<Item = usize>,
        vals: &mut [T],
        lists: ListsMut<'_>,
        scope: Scope,
        phase: Phase<'_, T>,
    ) -> Result<()> {
        let ListsMut { head, next, ptr } = lists;
        let lo = scope.lo;
        for s in order {
            let target = self.target(f, s, scope.par);
            let Target { first: b, rows: nr, v0, v1, .. } = target;
            let rows_s = f.rows(s);
            let (done, cur) = vals.split_at_mut(v0 - scope.vbase);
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
                let done = Done { values: done, base: scope.vbase };
                let after = self.apply::<FMA>(f, done, du, &mut ptr[du - lo], &target, cur);
                if let Some(t) = after {
                    if t < scope.hi {
                        next[du - lo] = head[t - lo];
                        head[t - lo] = d;
                    }
                }
                d = dn;
            }
            self.panel::<FMA>(cur, nr, target.cols, scope.par)
                .map_err(|k| OperatorsError::NotPositiveDefinite { pivot: b + k })?;
            ptr[s - lo] = 0;
            if let Some(&r) = rows_s.first() {
                let t = f.super_of[r as usize] as usize;
                if t < scope.hi {
                    next[s - lo] = head[t - lo];
                    head[t - lo] = s as u32;
                }
            }
        }
        if let Phase::Group = phase {
            self.push_rest::<FMA>(f, vals, next, ptr, scope);
        }
        Ok(())
    }

    /// A group's updates of the rest, summed into its rest buffer: the rest's left-looking
    /// pulls, with the group's supernodes as the only descendants.
    #[inline(always)]
    pub(super) fn push_rest<const FMA: bool>(
        &mut self,
        f: &Structure<'_, T>,
        vals: &[T],
        next: &mut [u32],
        ptr: &mut [u32],
        scope: Scope,
    ) {
        let lo = scope.lo;
        for d in scope.lo..scope.hi {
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
            let target = self.target(f, t, Par::Seq);
            let off = f.rest_off[t] as usize;
            let cur = &mut rest_buf[off..off + (target.v1 - target.v0)];
            self.rest_touched[t] = true;
            while d != NONE {
                let du = d as usize;
                let dn = next[du - lo];
                let done = Done { values: vals, base: scope.vbase };
                let after = self.apply::<FMA>(f, done, du, &mut ptr[du - lo], &target, cur);
                if let Some(t2) = after {
                    next[du - lo] = self.rest_head[t2];
                    self.rest_head[t2] = d;
                }
                d = dn;
            }
        }
        self.rest_buf = rest_buf;
    }

    /// Points the row map at supernode `s`'s rows and describes it as the target of updates
    /// (its dense kernels with `par`).
    #[inline(always)]
    pub(super) fn target(&mut self, f: &Structure<'_, T>, s: usize, par: Par) -> Target {
        let c = f.cols(s);
        let rows = f.rows(s);
        for t in 0..c.count {
            self.map[c.first + t] = t as u32;
        }
        for (i, &r) in rows.iter().enumerate() {
            self.map[r as usize] = (c.count + i) as u32;
        }
        Target {
            first: c.first,
            cols: c.count,
            rows: c.count + rows.len(),
            v0: c.v0,
            v1: c.v1,
            par,
        }
    }

    /// Applies descendant `d`'s pending update to `target`, whose panel is `cur`, advances the
    /// descendant's row pointer `ptr`, and returns the supernode its next row belongs to.
    #[inline(always)]
    pub(super) fn apply<const FMA: bool>(
        &mut self,
        f: &Structure<'_, T>,
        done: Done<'_, T>,
        d: usize,
        ptr: &mut u32,
        target: &Target,
        cur: &mut [T],
    ) -> Option<usize> {
        let c = f.cols(d);
        let rows_d = f.rows(d);
        let p1 = *ptr as usize;
        let mut p2 = p1;
        while p2 < rows_d.len() && (rows_d[p2] as usize) < target.first + target.cols {
            p2 += 1;
        }
        let update = Descendant {
            values: &done.values[c.v0 - done.base..c.v1 - done.base],
            rows: c.count + rows_d.len(),
            cols: c.count,
            from: c.count + p1,
            width: p2 - p1,
            global: &rows_d[p1..],
        };
        self.update::<FMA>(update, target, cur);
        *ptr = p2 as u32;
        rows_d.get(p2).map(|&r| f.super_of[r as usize] as usize)
    }

    /// Subtracts from the target panel `cur` the update of the descendant panel `desc.values`
    /// (`rows × cols`): `X Yᴴ` with `X` the descendant's rows from `desc.from` on (global rows
    /// `desc.global`) and `Y` their first `desc.width`, the ones in the target's columns.
    #[inline(always)]
    pub(super) fn update<const FMA: bool>(
        &mut self,
        desc: Descendant<'_, T>,
        target: &Target,
        cur: &mut [T],
    ) {
        let Descendant { values: ld, rows: nrd, cols: md, from: p, width: w, global: rows } = desc;
        let (b, nr, par) = (target.first, target.rows, target.par);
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
    pub(super) fn panel<const FMA: bool>(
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
