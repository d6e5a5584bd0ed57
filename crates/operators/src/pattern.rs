//! The fixed sparsity pattern of vertex–vertex operators, built once and filled many times.
//!
//! Every vertex–vertex operator (Laplacians, Galerkin mass) has the pattern "diagonal plus one
//! symmetric pair per edge". [`VertexPattern`] builds that compressed-column pattern straight from
//! a sorted edge list (no triplet sort) and remembers, for every edge, the two value slots it
//! owns and, for every vertex, its diagonal slot. Filling a matrix is then a parallel gather over
//! the value slots: deterministic (each slot has one source), allocation-light, and the result
//! shares the pattern, so a Cholesky analysis of one matrix applies to all of them.

use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use rayon::prelude::*;

use crate::error::{OperatorsError, Result};

/// Compressed sparse column matrix with `u32` indices: the matrix type of this crate.
pub type SparseMatrix = SparseColMat<u32, f64>;

/// Marks a diagonal slot in [`VertexPattern`]'s slot-to-source map.
const DIAG: u32 = u32::MAX;

/// The pattern of a symmetric `n × n` matrix with a full diagonal and the entries `(a, b)`,
/// `(b, a)` of each edge `[a, b]`.
#[derive(Clone, Debug)]
pub struct VertexPattern {
    symbolic: SymbolicSparseColMat<u32>,
    /// Source of every value slot: an edge index, or [`DIAG`].
    slot_edge: Vec<u32>,
    /// Diagonal slot of every vertex.
    diag_slot: Vec<u32>,
    /// The two slots `(a, b)` and `(b, a)` of every edge.
    edge_slots: Vec<[u32; 2]>,
}

impl VertexPattern {
    /// Builds the pattern of `n` vertices and the edges `edges`, which must be sorted, unique,
    /// with `a < b < n` in every `[a, b]` (as [`meridian_mesh_core::Edges::vertices`]).
    ///
    /// # Errors
    /// [`OperatorsError::InvalidArgument`] for unsorted, repeated or out-of-range edges,
    /// [`OperatorsError::TooLarge`] when `n + 2·edges` does not fit in `u32`.
    pub fn new(n: usize, edges: &[[u32; 2]]) -> Result<Self> {
        let nnz = n + 2 * edges.len();
        if nnz >= u32::MAX as usize {
            return Err(OperatorsError::TooLarge { nnz });
        }
        let sorted = edges.windows(2).all(|w| w[0] < w[1]);
        if !sorted || edges.iter().any(|&[a, b]| a >= b || b as usize >= n) {
            return Err(OperatorsError::InvalidArgument(
                "pattern edges must be sorted, unique, with a < b < n".into(),
            ));
        }
        let mut count = vec![1u32; n];
        for &[a, b] in edges {
            count[a as usize] += 1;
            count[b as usize] += 1;
        }
        let mut col_ptr = Vec::with_capacity(n + 1);
        col_ptr.push(0u32);
        let mut acc = 0u32;
        for &c in &count {
            acc += c;
            col_ptr.push(acc);
        }
        // Column j holds its rows in increasing order: the lower neighbours a < j (edges [a, j]
        // come in increasing a because the edge list is sorted), then j, then the upper
        // neighbours b > j (edges [j, b] in increasing b). Two passes over the edges keep that
        // order without sorting.
        let mut cursor: Vec<u32> = col_ptr[..n].to_vec();
        let mut row_idx = vec![0u32; nnz];
        let mut slot_edge = vec![DIAG; nnz];
        let mut edge_slots = vec![[0u32; 2]; edges.len()];
        for (e, &[a, b]) in edges.iter().enumerate() {
            let s = cursor[b as usize];
            cursor[b as usize] += 1;
            row_idx[s as usize] = a;
            slot_edge[s as usize] = e as u32;
            edge_slots[e][0] = s;
        }
        let mut diag_slot = vec![0u32; n];
        for j in 0..n {
            let s = cursor[j];
            cursor[j] += 1;
            row_idx[s as usize] = j as u32;
            diag_slot[j] = s;
        }
        for (e, &[a, b]) in edges.iter().enumerate() {
            let s = cursor[a as usize];
            cursor[a as usize] += 1;
            row_idx[s as usize] = b;
            slot_edge[s as usize] = e as u32;
            edge_slots[e][1] = s;
        }
        let symbolic = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        Ok(Self { symbolic, slot_edge, diag_slot, edge_slots })
    }

    /// Matrix size.
    pub fn n(&self) -> usize {
        self.diag_slot.len()
    }

    /// Number of edges (off-diagonal pairs).
    pub fn n_edges(&self) -> usize {
        self.edge_slots.len()
    }

    /// The compressed-column pattern.
    pub fn symbolic(&self) -> &SymbolicSparseColMat<u32> {
        &self.symbolic
    }

    /// Value slots `(a, b)` and `(b, a)` of every edge.
    pub fn edge_slots(&self) -> &[[u32; 2]] {
        &self.edge_slots
    }

    /// Value slot of every diagonal entry.
    pub fn diag_slots(&self) -> &[u32] {
        &self.diag_slot
    }

    /// The symmetric matrix with `off[e]` at both entries of edge `e` and `diag[v]` on the
    /// diagonal.
    ///
    /// # Panics
    /// If the lengths differ from the edge and vertex counts (a contract between this crate's
    /// modules).
    #[track_caller]
    pub fn assemble(&self, off: &[f64], diag: &[f64]) -> SparseMatrix {
        assert_eq!(off.len(), self.n_edges(), "one off-diagonal value per edge");
        assert_eq!(diag.len(), self.n(), "one diagonal value per vertex");
        let mut values: Vec<f64> = self
            .slot_edge
            .par_iter()
            .map(|&e| if e == DIAG { 0.0 } else { off[e as usize] })
            .collect();
        for (v, &s) in self.diag_slot.iter().enumerate() {
            values[s as usize] = diag[v];
        }
        SparseColMat::new(self.symbolic.clone(), values)
    }

    /// The Laplacian-like matrix with `off[e]` on the edges and minus the row sums on the
    /// diagonal (rows sum to zero). Row sums run in column order: deterministic.
    pub fn assemble_zero_row_sums(&self, off: &[f64]) -> SparseMatrix {
        let mut values: Vec<f64> = self
            .slot_edge
            .par_iter()
            .map(|&e| if e == DIAG { 0.0 } else { off[e as usize] })
            .collect();
        let col_ptr = self.symbolic.col_ptr();
        let diag: Vec<f64> = (0..self.n())
            .into_par_iter()
            .map(|j| {
                let col = &values[col_ptr[j] as usize..col_ptr[j + 1] as usize];
                -col.iter().sum::<f64>()
            })
            .collect();
        for (v, &s) in self.diag_slot.iter().enumerate() {
            values[s as usize] = diag[v];
        }
        SparseColMat::new(self.symbolic.clone(), values)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pattern_rows_are_sorted_and_slots_right() {
        let edges = [[0, 1], [0, 2], [1, 2], [1, 3], [2, 3]];
        let p = VertexPattern::new(4, &edges).unwrap();
        let m = p.assemble(&[1.0, 2.0, 3.0, 4.0, 5.0], &[10.0, 11.0, 12.0, 13.0]);
        let d = m.to_dense();
        for (e, &[a, b]) in edges.iter().enumerate() {
            assert_eq!(d[(a as usize, b as usize)], (e + 1) as f64);
            assert_eq!(d[(b as usize, a as usize)], (e + 1) as f64);
        }
        assert_eq!(d[(2, 2)], 12.0);
        assert_eq!(d[(0, 3)], 0.0);
        let l = p.assemble_zero_row_sums(&[1.0; 5]);
        assert_eq!(l.to_dense()[(1, 1)], -3.0);
        assert!(VertexPattern::new(3, &[[1, 0]]).is_err());
        assert!(VertexPattern::new(3, &[[0, 1], [0, 1]]).is_err());
    }
}
