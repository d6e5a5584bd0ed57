//! How the supernodal triangular sweeps are scheduled: the supernodal elimination tree, the
//! independent subtrees swept in parallel, and the reach of a sparse right-hand side.
//!
//! The tree is cut into disjoint whole subtrees (the groups) and the rest (the expanded
//! ancestors above them, and subtrees too small to be worth a task). The rest is closed under
//! taking ancestors, and every row a group updates or reads outside its own columns belongs to
//! the rest, so the forward sweep runs the groups in parallel (each buffering its updates of
//! rest rows) and then the rest, and the backward sweep runs the rest and then the groups.

use faer::sparse::linalg::cholesky::supernodal::SymbolicSupernodalCholesky;

/// Below this many factor values in all, one thread sweeps the whole factor.
const PARALLEL_MIN_VALUES: usize = 200_000;

/// Subtrees are expanded into their children at most until each carries this fraction of the
/// factor (`1 / GROUP_FRACTION`), or [`MAX_EXPANSIONS`] times.
const GROUP_FRACTION: usize = 16;

/// The most subtrees expanded when looking for the best cut.
const MAX_EXPANSIONS: usize = 64;

/// Subtrees below this fraction of the factor (`1 / TINY_FRACTION`) are swept with the rest
/// rather than as a task of their own.
const TINY_FRACTION: usize = 256;

/// A whole subtree (or several adjacent sibling subtrees): supernodes `lo..hi`, columns
/// `c_lo..c_hi`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Group {
    pub lo: usize,
    pub hi: usize,
    pub c_lo: usize,
    pub c_hi: usize,
}

/// The schedule of the sweeps of one supernodal structure.
#[derive(Clone, Debug)]
pub(crate) struct SweepPlan {
    /// Parent supernode (`u32::MAX` at a root).
    pub parent: Vec<u32>,
    /// Supernode of every column.
    pub super_of: Vec<u32>,
    /// Factor values of every supernode.
    pub values: Vec<usize>,
    /// Independent subtrees swept in parallel, ascending; empty when one thread sweeps all.
    pub groups: Vec<Group>,
    /// Supernodes in no group, ascending.
    pub rest: Vec<u32>,
    /// Column → its index among the rest's columns (`u32::MAX` for a group's column).
    pub rest_index: Vec<u32>,
    /// The rest's columns, ascending.
    pub rest_cols: Vec<u32>,
}

impl SweepPlan {
    /// The tree of `symbolic` and its cut into parallel groups, balanced by factor values (the
    /// sweeps' work).
    pub(crate) fn new(symbolic: &SymbolicSupernodalCholesky<u32>) -> Self {
        Self::build(symbolic, None)
    }

    /// As [`SweepPlan::new`], the cut balanced by `work` per supernode instead.
    pub(crate) fn weighted(symbolic: &SymbolicSupernodalCholesky<u32>, work: &[usize]) -> Self {
        Self::build(symbolic, Some(work))
    }

    fn build(symbolic: &SymbolicSupernodalCholesky<u32>, work: Option<&[usize]>) -> Self {
        let ns = symbolic.n_supernodes();
        let (begin, end) = (symbolic.supernode_begin(), symbolic.supernode_end());
        let col_ptr_rows = symbolic.col_ptr_for_row_idx();
        let col_ptr_vals = symbolic.col_ptr_for_val();
        let row_idx = symbolic.row_idx();
        let n = symbolic.nrows();
        let mut super_of = vec![0u32; n];
        for s in 0..ns {
            super_of[begin[s] as usize..end[s] as usize].fill(s as u32);
        }
        // Parent: the supernode of the first row below the diagonal block.
        let mut parent = vec![u32::MAX; ns];
        let values: Vec<usize> =
            (0..ns).map(|s| (col_ptr_vals[s + 1] - col_ptr_vals[s]) as usize).collect();
        for s in 0..ns {
            if let Some(&r) =
                row_idx[col_ptr_rows[s] as usize..col_ptr_rows[s + 1] as usize].first()
            {
                parent[s] = super_of[r as usize];
            }
        }
        let mut plan = Self {
            parent,
            super_of,
            values,
            groups: Vec::new(),
            rest: (0..ns as u32).collect(),
            rest_index: (0..n as u32).collect(),
            rest_cols: (0..n as u32).collect(),
        };
        if let Some(groups) = plan.cut(symbolic, work) {
            plan.set_groups(groups, begin, end);
        }
        plan
    }

    /// Disjoint subtrees to sweep in parallel, or `None` when the factor is small, the tree is
    /// not postordered, or it has no two large independent parts.
    fn cut(
        &self,
        symbolic: &SymbolicSupernodalCholesky<u32>,
        own_work: Option<&[usize]>,
    ) -> Option<Vec<Group>> {
        let ns = self.parent.len();
        let begin = symbolic.supernode_begin();
        // Subtree work and first (lowest) supernode; children lists.
        let own = own_work.unwrap_or(&self.values);
        let mut work = own.to_vec();
        let mut first: Vec<usize> = (0..ns).collect();
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); ns];
        for s in 0..ns {
            let p = self.parent[s];
            if p != u32::MAX {
                let p = p as usize;
                if p <= s {
                    return None;
                }
                work[p] += work[s];
                first[p] = first[p].min(first[s]);
                children[p].push(s);
            }
        }
        let total: usize = (0..ns).filter(|&s| self.parent[s] == u32::MAX).map(|s| work[s]).sum();
        if total < PARALLEL_MIN_VALUES {
            return None;
        }
        // Expand the heaviest subtree into its children (its root joins the serial rest), and
        // keep the cut whose estimated time on two threads is least.
        let tiny = |s: usize| TINY_FRACTION * work[s] < total;
        let span = |cand: &[usize], rest: usize| {
            let mut w: Vec<usize> = cand.iter().map(|&s| work[s]).collect();
            w.sort_unstable_by(|a, b| b.cmp(a));
            let mut bins = [0usize; 2];
            let mut serial = rest;
            for x in w {
                if TINY_FRACTION * x < total {
                    serial += x;
                } else {
                    let b = if bins[0] <= bins[1] { 0 } else { 1 };
                    bins[b] += x;
                }
            }
            serial + bins[0].max(bins[1])
        };
        let mut cand: Vec<usize> = (0..ns).filter(|&s| self.parent[s] == u32::MAX).collect();
        let mut rest = 0usize;
        let mut best = (span(&cand, 0), cand.clone());
        for _ in 0..MAX_EXPANSIONS {
            let (i, &h) = cand.iter().enumerate().max_by_key(|&(_, &s)| (work[s], s))?;
            if GROUP_FRACTION * work[h] <= total || children[h].is_empty() {
                break;
            }
            cand.swap_remove(i);
            cand.extend_from_slice(&children[h]);
            rest += own[h];
            let t = span(&cand, rest);
            if t < best.0 {
                best = (t, cand.clone());
            }
        }
        let mut cand = best.1;
        cand.retain(|&s| !tiny(s));
        // Merging adjacent siblings never makes a task larger than the largest one.
        let cap = cand.iter().map(|&s| work[s]).max().unwrap_or(0);
        cand.sort_unstable_by_key(|&s| first[s]);
        // Adjacent siblings merge into one task up to the group size.
        let mut groups: Vec<(usize, usize, usize)> = Vec::new();
        for &s in &cand {
            // A postordered subtree is the contiguous range first..=s.
            let contiguous =
                (first[s]..s).all(|t| (t + 1..=s).contains(&(self.parent[t] as usize)));
            if !contiguous {
                return None;
            }
            match groups.last_mut() {
                Some((_, hi, w)) if *hi == first[s] && *w + work[s] <= cap => {
                    *hi = s + 1;
                    *w += work[s];
                }
                _ => groups.push((first[s], s + 1, work[s])),
            }
        }
        (groups.len() >= 2).then(|| {
            groups
                .into_iter()
                .map(|(lo, hi, _)| Group {
                    lo,
                    hi,
                    c_lo: begin[lo] as usize,
                    c_hi: symbolic.supernode_end()[hi - 1] as usize,
                })
                .collect()
        })
    }

    fn set_groups(&mut self, groups: Vec<Group>, begin: &[u32], end: &[u32]) {
        let ns = self.parent.len();
        let mut in_group = vec![false; ns];
        for g in &groups {
            in_group[g.lo..g.hi].fill(true);
        }
        self.rest = (0..ns as u32).filter(|&s| !in_group[s as usize]).collect();
        let n = self.super_of.len();
        self.rest_index = vec![u32::MAX; n];
        self.rest_cols.clear();
        for &s in &self.rest {
            for c in begin[s as usize] as usize..end[s as usize] as usize {
                self.rest_index[c] = self.rest_cols.len() as u32;
                self.rest_cols.push(c as u32);
            }
        }
        self.groups = groups;
    }

    /// Whether the sweeps run groups in parallel.
    pub(crate) fn parallel(&self) -> bool {
        !self.groups.is_empty()
    }

    /// The supernodes whose columns a forward sweep can make non-zero when the right-hand side
    /// is non-zero only on the columns `rows` (the union of their paths to the root), ascending;
    /// `None` when they hold more than `max_values` factor values.
    pub(crate) fn reach(
        &self,
        rows: impl IntoIterator<Item = usize>,
        max_values: usize,
    ) -> Option<Vec<u32>> {
        let mut seen = vec![false; self.parent.len()];
        let mut out = Vec::new();
        let mut vals = 0usize;
        for r in rows {
            let mut s = self.super_of[r];
            while s != u32::MAX && !seen[s as usize] {
                seen[s as usize] = true;
                out.push(s);
                vals += self.values[s as usize];
                if vals > max_values {
                    return None;
                }
                s = self.parent[s as usize];
            }
        }
        out.sort_unstable();
        Some(out)
    }
}
