//! Where each stored entry of `A` lands in the factor: the scatter map, built once per
//! analysis, and the parallel schedule ([`SupernodalNumeric`]).

use faer::sparse::SymbolicSparseColMatRef;
use faer::sparse::linalg::cholesky::{SymbolicCholesky, SymbolicCholeskyRaw};

use super::*;

/// What the numeric factorisation of one supernodal structure reuses across matrices with the
/// analysed pattern: where each stored entry of `A` lands in the factor, and the parallel
/// schedule.
#[derive(Clone, Debug)]
pub struct SupernodalNumeric {
    /// `(position in the factor values, index of the stored entry of A, or'ed with [`CONJ`])`,
    /// by supernode:
    /// supernode `s` owns `entries[entry_ptr[s]..entry_ptr[s + 1]]`.
    pub(super) entries: Vec<(u32, u32)>,
    pub(super) entry_ptr: Vec<u32>,
    pub(super) plan: SweepPlan,
    /// Where each rest supernode's block starts in a group's buffer of updates to the rest
    /// (`NONE` for a group's supernode), and the buffer's length.
    pub(super) rest_off: Vec<u32>,
    pub(super) rest_len: usize,
    /// Columns of the widest supernode (the dense Cholesky scratch's size).
    pub(super) max_cols: usize,
    pub(super) n: usize,
    pub(super) n_values: usize,
    pub(super) len_val: usize,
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
    #[cfg(test)]
    pub fn parallel(&self) -> bool {
        self.plan.parallel()
    }
}
