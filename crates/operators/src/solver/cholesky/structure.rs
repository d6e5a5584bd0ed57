//! Views of a factor: supernodes, their columns and blocks, and the structure a factorisation
//! walks (the matrix's entries by supernode, the rest's buffers).

use faer::sparse::linalg::cholesky::supernodal::SymbolicSupernodalCholesky;
use faer::sparse::linalg::cholesky::{SymbolicCholesky, SymbolicCholeskyRaw};

use super::*;
use crate::error::{OperatorsError, Result};

impl SupernodalNumeric {
    /// The structure of `symbolic` with `values`, after checking that it is the analysed one
    /// and that the factor holds `factor_len` values.
    pub(super) fn structure<'a, T>(
        &'a self,
        symbolic: &'a SymbolicCholesky<u32>,
        values: &'a [T],
        factor_len: usize,
    ) -> Result<Structure<'a, T>> {
        let SymbolicCholeskyRaw::Supernodal(sym) = symbolic.raw() else {
            return Err(OperatorsError::InvalidArgument(
                "the numeric factor needs a supernodal analysis, not a simplicial one".into(),
            ));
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

/// The supernodal structure, the supernode of every column, and the matrix's entries by
/// supernode.
pub(super) struct Structure<'a, T> {
    pub(super) sym: &'a SymbolicSupernodalCholesky<u32>,
    pub(super) super_of: &'a [u32],
    pub(super) entries: &'a [(u32, u32)],
    pub(super) entry_ptr: &'a [u32],
    pub(super) values: &'a [T],
    /// The plan's rest, ascending, and each rest supernode's offset in a rest buffer.
    pub(super) rest: &'a [u32],
    pub(super) rest_off: &'a [u32],
}

impl<T> Structure<'_, T> {
    /// The factor's supernodes.
    #[inline(always)]
    pub(super) fn nodes(&self) -> Supernodes<'_, T> {
        Supernodes { symbolic: self.sym, values: self.values }
    }

    /// The rows below supernode `s`'s diagonal block.
    #[inline(always)]
    pub(super) fn rows(&self, s: usize) -> &[u32] {
        let cp = self.sym.col_ptr_for_row_idx();
        &self.sym.row_idx()[cp[s] as usize..cp[s + 1] as usize]
    }

    /// Supernode `s`'s columns and value range.
    #[inline(always)]
    pub(super) fn cols(&self, s: usize) -> Cols {
        self.nodes().cols(s)
    }
}

/// A supernodal factor: its structure and values.
#[derive(Clone, Copy)]
pub(crate) struct Supernodes<'a, T> {
    pub symbolic: &'a SymbolicSupernodalCholesky<u32>,
    pub values: &'a [T],
}

/// The columns of one supernode and where its values lie in the factor.
#[derive(Clone, Copy)]
pub(crate) struct Cols {
    /// First column.
    pub first: usize,
    /// Number of columns.
    pub count: usize,
    /// Its values are `values[v0..v1]` of the factor.
    pub v0: usize,
    pub v1: usize,
}

/// One supernode of a factor: columns `first..first + cols`, a dense column-major block of
/// `rows × cols` values whose first `cols` rows are the diagonal block and whose others are
/// the rows `below`.
pub(crate) struct Block<'a, T> {
    pub first: usize,
    pub cols: usize,
    pub rows: usize,
    pub values: &'a [T],
    pub below: &'a [u32],
}

impl<'a, T> Supernodes<'a, T> {
    /// The rows below supernode `s`'s diagonal block.
    #[inline(always)]
    pub fn below(&self, s: usize) -> &'a [u32] {
        let cp = self.symbolic.col_ptr_for_row_idx();
        &self.symbolic.row_idx()[cp[s] as usize..cp[s + 1] as usize]
    }

    /// Supernode `s`'s columns and value range.
    #[inline(always)]
    pub fn cols(&self, s: usize) -> Cols {
        let sym = self.symbolic;
        let first = sym.supernode_begin()[s] as usize;
        let e = sym.supernode_end()[s] as usize;
        let cp = sym.col_ptr_for_val();
        Cols { first, count: e - first, v0: cp[s] as usize, v1: cp[s + 1] as usize }
    }

    /// Supernode `s`.
    #[inline(always)]
    pub fn block(&self, s: usize) -> Block<'a, T> {
        let c = self.cols(s);
        let below = self.below(s);
        Block {
            first: c.first,
            cols: c.count,
            rows: c.count + below.len(),
            values: &self.values[c.v0..c.v1],
            below,
        }
    }
}
