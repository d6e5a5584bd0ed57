//! The free block of a system with fixed rows: which rows are free, their numbering, and the
//! lower-triangle pattern of `A_ff`, built straight from a mesh's vertex adjacency or from a
//! matrix's pattern.
//!
//! Fixed-value problems solve `A_ff x_f = b_f − A_fk x_k`. Building `A_ff` directly (lower
//! triangle, CSC, local indices increasing with the row index) avoids assembling the full
//! matrix by triplets and slicing it: the free block is all the factorisation reads, and its
//! pattern is all the analysis ([`super::SpdSymbolic::from_pattern`]) needs, so the analysis can
//! run before (or beside) the assembly of the values.

use std::sync::Arc;

use faer::sparse::{SparseColMat, SymbolicSparseColMat, SymbolicSparseColMatRef};
use meridian_mesh_core::TriMesh;

use crate::error::{OperatorsError, Result};

/// No local index: a fixed row.
const FIXED: u32 = u32::MAX;

/// The free rows of a system and the lower-triangle pattern of its free block.
///
/// ```
/// use meridian_operators::solver::{FreeBlock, SpdSolver, SpdSymbolic, FillOrdering};
/// // The graph Laplacian plus identity of a disk, with its boundary fixed.
/// let disk = meridian_mesh_core::shapes::disk(1.0, 4, 12)?;
/// let edges = disk.edges();
/// let mut fixed = vec![false; disk.n_vertices()];
/// for e in edges.boundary() {
///     for v in edges.vertices()[e] {
///         fixed[v as usize] = true;
///     }
/// }
/// let block = FreeBlock::from_mesh(&disk, &fixed)?;
/// let nb = disk.vertex_neighbours();
/// let values = block.mesh_values(&disk, |v| 1.0 + nb.of(v).len() as f64, |_, _, _| -1.0);
/// let symbolic = SpdSymbolic::from_pattern(block.pattern().clone(), FillOrdering::Auto)?;
/// let solver = SpdSolver::with_values(&symbolic, &values)?;
/// assert_eq!(solver.n(), block.len());
/// # Ok::<(), meridian_operators::OperatorsError>(())
/// ```
#[derive(Clone, Debug)]
pub struct FreeBlock {
    /// Local index of every row; [`FIXED`] for fixed ones.
    local: Vec<u32>,
    /// Free rows in local order (increasing row index).
    free: Vec<u32>,
    /// Column `j` (free row `free[j]`): its diagonal, then its free rows below in increasing
    /// order.
    pattern: Arc<SymbolicSparseColMat<u32>>,
    /// For a block cut from a matrix: where each entry of the pattern is among the matrix's
    /// stored values, and the matrix's pattern (to check later matrices against).
    source: Option<(Vec<u32>, Arc<SymbolicSparseColMat<u32>>)>,
}

impl FreeBlock {
    /// The free block of a mesh's vertex adjacency (vertex–edge pattern plus the diagonal) for
    /// the vertices not flagged in `is_fixed`.
    ///
    /// # Errors
    /// [`OperatorsError::LengthMismatch`] when `is_fixed` has no flag per vertex,
    /// [`OperatorsError::TooLarge`] beyond `u32` indices.
    pub fn from_mesh(mesh: &TriMesh, is_fixed: &[bool]) -> Result<Self> {
        let n = mesh.n_vertices();
        check_flags(n, is_fixed)?;
        let nb = mesh.vertex_neighbours();
        let (local, free) = numbering(is_fixed);
        let mut col_ptr = Vec::with_capacity(free.len() + 1);
        let mut row_idx = Vec::with_capacity(free.len() + nb.neighbours().len() / 2);
        col_ptr.push(0u32);
        for &v in &free {
            row_idx.push(local[v as usize]);
            row_idx.extend(
                nb.of(v as usize)
                    .iter()
                    .filter(|&&w| w > v && local[w as usize] != FIXED)
                    .map(|&w| local[w as usize]),
            );
            col_ptr.push(index(row_idx.len())?);
        }
        // Sorted by construction: local indices increase with the vertex index, the neighbour
        // lists are increasing and the diagonal comes first.
        let m = free.len();
        let pattern = SymbolicSparseColMat::new_checked(m, m, col_ptr, None, row_idx);
        Ok(Self { local, free, pattern: Arc::new(pattern), source: None })
    }

    /// The free block of the square matrix pattern `a` (lower triangle kept) for the rows not
    /// flagged in `is_fixed`; [`FreeBlock::gather`] then reads the block's values from any
    /// matrix with this pattern.
    ///
    /// # Errors
    /// [`OperatorsError::LengthMismatch`] for a non-square pattern or a wrong number of
    /// flags, [`OperatorsError::TooLarge`] beyond `u32` indices.
    pub fn from_pattern(a: SymbolicSparseColMatRef<'_, u32>, is_fixed: &[bool]) -> Result<Self> {
        let n = a.nrows();
        if a.ncols() != n {
            return Err(OperatorsError::LengthMismatch {
                what: "square pattern columns",
                expected: n,
                got: a.ncols(),
            });
        }
        check_flags(n, is_fixed)?;
        let (local, free) = numbering(is_fixed);
        let mut col_ptr = Vec::with_capacity(free.len() + 1);
        let mut row_idx = Vec::new();
        let mut positions = Vec::new();
        col_ptr.push(0u32);
        let cp = a.col_ptr();
        for &j in &free {
            let j = j as usize;
            let start = cp[j] as usize;
            for (p, &i) in a.row_idx_of_col_raw(j).iter().enumerate() {
                let i = i as usize;
                if i >= j && local[i] != FIXED {
                    row_idx.push(local[i]);
                    positions.push(index(start + p)?);
                }
            }
            col_ptr.push(index(row_idx.len())?);
        }
        // Sorted: the matrix's rows are, and the local numbering keeps their order.
        let m = free.len();
        let pattern = SymbolicSparseColMat::new_checked(m, m, col_ptr, None, row_idx);
        let original = Arc::new(a.to_owned().map_err(OperatorsError::from)?);
        Ok(Self { local, free, pattern: Arc::new(pattern), source: Some((positions, original)) })
    }

    /// Number of free rows.
    pub fn len(&self) -> usize {
        self.free.len()
    }

    /// Whether every row is fixed.
    pub fn is_empty(&self) -> bool {
        self.free.is_empty()
    }

    /// Number of rows of the whole system.
    pub fn n(&self) -> usize {
        self.local.len()
    }

    /// The free rows, in local order (increasing).
    pub fn free(&self) -> &[u32] {
        &self.free
    }

    /// The local index of row `i`, `None` when it is fixed (or out of range).
    pub fn local(&self, i: usize) -> Option<u32> {
        self.local.get(i).copied().filter(|&l| l != FIXED)
    }

    /// The lower-triangle pattern of the free block (local indices).
    pub fn pattern(&self) -> &Arc<SymbolicSparseColMat<u32>> {
        &self.pattern
    }

    /// Values on [`FreeBlock::pattern`] for a block from [`FreeBlock::from_mesh`]: `diag(v)` on
    /// the diagonal of free vertex `v`, `off(v, w, e)` for its free neighbour `w > v` joined by
    /// edge `e` (the entry in row `w`, column `v`).
    pub fn mesh_values<T>(
        &self,
        mesh: &TriMesh,
        diag: impl Fn(usize) -> T,
        off: impl Fn(usize, usize, usize) -> T,
    ) -> Vec<T> {
        let nb = mesh.vertex_neighbours();
        let mut values = Vec::with_capacity(self.pattern.row_idx().len());
        for &v in &self.free {
            let v = v as usize;
            values.push(diag(v));
            for (&w, &e) in nb.of(v).iter().zip(nb.edges_of(v)) {
                let w = w as usize;
                if w > v && self.local[w] != FIXED {
                    values.push(off(v, w, e as usize));
                }
            }
        }
        values
    }

    /// The values of `a` on [`FreeBlock::pattern`], for a block from
    /// [`FreeBlock::from_pattern`] and a matrix with that pattern.
    ///
    /// # Errors
    /// [`OperatorsError::InvalidArgument`] for a block built from a mesh,
    /// [`OperatorsError::PatternMismatch`] for a matrix with another pattern.
    pub fn gather<T: Copy>(&self, a: &SparseColMat<u32, T>) -> Result<Vec<T>> {
        let positions = self.source_of(a)?;
        let vals = a.val();
        Ok(positions.iter().map(|&p| vals[p as usize]).collect())
    }

    /// The source positions, after checking that `a` has the block's source pattern.
    fn source_of<T>(&self, a: &SparseColMat<u32, T>) -> Result<&[u32]> {
        let Some((positions, original)) = &self.source else {
            return Err(OperatorsError::InvalidArgument(
                "this free block was built from a mesh, not from a matrix pattern".into(),
            ));
        };
        let s = a.symbolic();
        if s.nrows() != original.nrows()
            || s.ncols() != original.ncols()
            || s.col_ptr() != original.col_ptr()
            || s.row_idx() != original.row_idx()
        {
            return Err(OperatorsError::PatternMismatch { what: "the free block" });
        }
        Ok(positions)
    }
}

fn check_flags(n: usize, is_fixed: &[bool]) -> Result<()> {
    match is_fixed.len() == n {
        true => Ok(()),
        false => Err(OperatorsError::LengthMismatch {
            what: "fixed-row flags",
            expected: n,
            got: is_fixed.len(),
        }),
    }
}

/// Local index of every row ([`FIXED`] for fixed ones) and the free rows in order.
fn numbering(is_fixed: &[bool]) -> (Vec<u32>, Vec<u32>) {
    let mut local = vec![FIXED; is_fixed.len()];
    let mut free = Vec::with_capacity(is_fixed.len());
    for (v, &f) in is_fixed.iter().enumerate() {
        if !f {
            local[v] = free.len() as u32;
            free.push(v as u32);
        }
    }
    (local, free)
}

fn index(len: usize) -> Result<u32> {
    u32::try_from(len).map_err(|_| OperatorsError::TooLarge { nnz: len })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::laplacian::cotan_laplacian;

    #[test]
    fn mesh_and_matrix_blocks_have_the_same_pattern() {
        let s = meridian_mesh_core::shapes::icosphere(2).unwrap();
        let fixed: Vec<bool> = (0..s.n_vertices()).map(|v| v % 7 == 0).collect();
        let l = cotan_laplacian(&s).unwrap();
        let a = FreeBlock::from_mesh(&s, &fixed).unwrap();
        let b = FreeBlock::from_pattern(l.symbolic(), &fixed).unwrap();
        assert_eq!(a.pattern().col_ptr(), b.pattern().col_ptr());
        assert_eq!(a.pattern().row_idx(), b.pattern().row_idx());
        assert_eq!(a.free(), b.free());
        let v = b.gather(&l).unwrap();
        assert_eq!(v.len(), b.pattern().row_idx().len());
        // The first free vertex's diagonal.
        let f0 = b.free()[0] as usize;
        let d = l.row_idx_of_col(f0).zip(l.val_of_col(f0)).find(|(i, _)| *i == f0).unwrap().1;
        assert_eq!(v[0], *d);
        assert!(a.gather(&l).is_err());
        assert!(FreeBlock::from_mesh(&s, &fixed[1..]).is_err());
        assert_eq!(b.local(f0), Some(0));
        assert_eq!(b.local(0), None);
    }
}
