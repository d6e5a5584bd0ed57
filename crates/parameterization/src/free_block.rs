//! The free-vertex block of an edge-weighted system, assembled straight from the vertex
//! adjacency.
//!
//! Every map of this crate solves `K_ff x_f = −K_fk x_k` for a matrix `K` with the pattern of
//! the mesh's edges plus the diagonal (the cotangent Laplacian `−L`, or LSCM's Hermitian form).
//! Building `K_ff` directly (lower triangle, CSC, local indices increasing with the vertex
//! index) avoids assembling the full matrix by triplets and slicing it: the free block is all
//! the factorisation reads.

use faer::sparse::SymbolicSparseColMat;
use meridian_mesh_core::TriMesh;
use meridian_operators::OperatorsError;

use crate::error::Result;

/// The lower-triangle pattern of the free block of a mesh's vertex adjacency.
pub(crate) struct FreeBlock {
    /// Local index of every vertex; `u32::MAX` for fixed ones.
    pub local: Vec<u32>,
    /// Free vertices in local order (increasing vertex index).
    pub free: Vec<u32>,
    /// Column `j` (free vertex `free[j]`): its diagonal, then its free upper neighbours in
    /// increasing order.
    pub pattern: SymbolicSparseColMat<u32>,
}

impl FreeBlock {
    /// The pattern for the vertices not flagged in `is_fixed`.
    pub fn new(mesh: &TriMesh, is_fixed: &[bool]) -> Result<Self> {
        let n = mesh.n_vertices();
        let nb = mesh.vertex_neighbours();
        let mut local = vec![u32::MAX; n];
        let mut free = Vec::with_capacity(n);
        for v in 0..n {
            if !is_fixed[v] {
                local[v] = free.len() as u32;
                free.push(v as u32);
            }
        }
        let m = free.len();
        let mut col_ptr = Vec::with_capacity(m + 1);
        let mut row_idx = Vec::with_capacity(m + nb.neighbours().len() / 2);
        col_ptr.push(0u32);
        for &v in &free {
            row_idx.push(local[v as usize]);
            row_idx.extend(
                nb.of(v as usize)
                    .iter()
                    .filter(|&&w| w > v && local[w as usize] != u32::MAX)
                    .map(|&w| local[w as usize]),
            );
            let len = u32::try_from(row_idx.len()).map_err(|_| {
                OperatorsError::InvalidArgument("free block too large for u32 indices".into())
            })?;
            col_ptr.push(len);
        }
        // Sorted by construction: local indices increase with the vertex index, the neighbour
        // lists are increasing and the diagonal comes first.
        let pattern = SymbolicSparseColMat::new_checked(m, m, col_ptr, None, row_idx);
        Ok(Self { local, free, pattern })
    }

    /// Number of free vertices.
    pub fn len(&self) -> usize {
        self.free.len()
    }

    /// Values on [`Self::pattern`]: `diag(v)` on the diagonal of free vertex `v`, `off(v, w, e)`
    /// for its free upper neighbour `w` joined by edge `e` (the entry in row `w`, column `v`).
    pub fn values<T>(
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
                if w > v && self.local[w] != u32::MAX {
                    values.push(off(v, w, e as usize));
                }
            }
        }
        values
    }
}
