//! The factorisation driver: independent subtrees of the elimination tree in parallel, then
//! their ancestors (the rest) in order, each worker walking its supernodes with the lists of
//! pending descendants.

use faer::Par;
use faer::sparse::linalg::cholesky::SymbolicCholesky;
use faer::sparse::linalg::cholesky::supernodal::SymbolicSupernodalCholesky;
use rayon::prelude::*;

use super::*;
use crate::error::{OperatorsError, Result};

/// Scratch of [`SupernodalNumeric::factor_with`], kept to factor again without allocating.
pub struct FactorScratch<T> {
    pub(super) workers: Vec<Worker<T>>,
    pub(super) lists: Lists,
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
    /// Factors the Hermitian positive-definite matrix whose stored values (on the analysed
    /// pattern, lower triangle read) are `values` into `l` (`symbolic.len_val()` values).
    ///
    /// # Errors
    /// [`OperatorsError::NotPositiveDefinite`] with the failing elimination step,
    /// [`OperatorsError::LengthMismatch`] for slices of the wrong length or another
    /// structure, [`OperatorsError::Resource`] when scratch cannot be allocated.
    #[cfg(test)]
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
        // Large dense blocks at the top of the tree use every thread once the groups are done.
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

/// Multiply-adds of every supernode's own panel and of the updates it sends (`Σ c²` over its
/// columns' counts): the weight of the parallel cut.
pub(super) fn supernode_flops(sym: &SymbolicSupernodalCholesky<u32>) -> Vec<usize> {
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
pub(super) struct Lists {
    pub(super) head: Vec<u32>,
    pub(super) next: Vec<u32>,
    pub(super) ptr: Vec<u32>,
}

/// A window of the lists (supernodes `lo..hi` of a [`Scope`]).
pub(super) struct ListsMut<'a> {
    pub(super) head: &'a mut [u32],
    pub(super) next: &'a mut [u32],
    pub(super) ptr: &'a mut [u32],
}

/// The supernodes `lo..hi` a worker owns, the first factor value its slice holds, and the
/// parallelism of its dense kernels.
#[derive(Clone, Copy)]
pub(super) struct Scope {
    pub(super) lo: usize,
    pub(super) hi: usize,
    pub(super) vbase: usize,
    pub(super) par: Par,
}

/// What a worker does besides factoring its supernodes.
#[derive(Clone, Copy)]
pub(super) enum Phase<'a, T> {
    /// A group's: then sums its supernodes' updates of the rest into its rest buffer.
    Group,
    /// The rest's: adds the groups' rest buffers (in group order) to each supernode first,
    /// where a group updated it.
    Rest(&'a [(&'a [T], &'a [bool])]),
}

pub(super) type Task<'a, T> = (super::plan::Group, &'a mut [T], ListsMut<'a>);

/// The factor values and lists cut into the plan's groups.
pub(super) fn split_groups<'a, T>(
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
