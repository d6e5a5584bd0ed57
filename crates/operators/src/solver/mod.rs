//! The sparse solver layer: the only place in Meridian that calls faer's sparse factorisations.
//!
//! Entry points:
//!
//! - [`SpdSolver`]: sparse Cholesky `A = LLᴴ` of a real symmetric (`f64`) or complex Hermitian
//!   ([`faer::c64`]) positive-definite matrix. The symbolic analysis ([`SpdSymbolic`]) is done
//!   once and shared behind an [`std::sync::Arc`]; [`SpdSolver::refactor`] recomputes only the
//!   numeric factor for new values on the same pattern, into buffers allocated once.
//! - [`FixedSystem`]: the fixed-value block, `A x = b` with `x = y` on chosen rows, solved on
//!   the free rows as `A_ff x_f = b_f − A_fk y` (one-shot or refactored, several right-hand
//!   sides). [`FreeBlock`] builds the free block's pattern straight from a mesh's adjacency
//!   for callers that assemble the values themselves (parameterisation), and
//!   [`SpdSymbolic::with_trailing`] with [`SpdSolver::trailing_schur`] /
//!   [`SpdSolver::solve_in_place_with_schur`] lets them replace the Schur complement of chosen
//!   unknowns (LSCM's complex boundary block on a real factor).
//! - [`MinQuadWithFixed`]: libigl's `min_quad_with_fixed`, `min ½xᵀAx + xᵀb` with fixed values
//!   on chosen rows and optional linear equalities, factored once.
//! - [`LuSolver`]: sparse LU for square systems that are not SPD.
//! - [`add_scaled`], [`scaled`], [`negated`], [`submatrix`]: the matrix arithmetic they need.
//!
//! How the Cholesky works:
//!
//! - **Ordering** ([`FillOrdering`]): faer's approximate minimum degree, or from 200,000
//!   unknowns our [`nested_dissection`] (about half the factorisation flops on mesh graphs of
//!   that size, and cheaper to find); [`order_last`] puts chosen unknowns last.
//! - **Analysis**: faer's, supernodal from 2,000 unknowns (faer would keep mesh Laplacians of
//!   ~40k vertices simplicial, where the supernodal factor is faster), faer's choice below.
//! - **Numeric factorisation**: ours, into faer's supernodal value layout (the `cholesky`
//!   module): left-looking with CHOLMOD-style lists of pending descendants, so that the pairs of
//!   a supernode and the descendants updating it are found without search; independent
//!   subtrees of the elimination tree in parallel, their updates of the top separators summed
//!   per subtree in a fixed order (the factor's bits do not depend on the thread count); small
//!   updates and panels as loops compiled for AVX2/FMA where the CPU has them, large ones
//!   through faer's dense kernels. Factor buffers of 4–64 MiB ask for transparent huge pages.
//! - **Solves** take `n × k` right-hand sides. With fewer than 8 columns a supernodal factor is
//!   swept by plain loops (each supernode's rows below its diagonal block gathered or scattered
//!   once for all columns), independent subtrees in parallel, and the forward sweep of a
//!   right-hand side with few non-zeros (a heat source) only along its elimination-tree paths;
//!   with more, faer's blocked kernels amortise their per-supernode call overhead. (faer's own
//!   supernodal solve pays two dense-kernel calls per supernode, most of a solve on meshes, and
//!   its multi-column solve under rayon was far slower: see the workspace dependency notes;
//!   measured timings are in `docs/benchmarks.md`.)
//!
//! Failures are typed ([`crate::OperatorsError::NotPositiveDefinite`],
//! [`crate::OperatorsError::Singular`]); a solve never returns NaN or infinity.

mod buffer;
pub(crate) mod cholesky;
mod fixed;
mod free_block;
mod lu;
mod ops;
mod ordering;
mod quadratic;
mod spd;

pub(crate) use buffer::factor_values;
pub use cholesky::Scalar;
pub use fixed::FixedSystem;
pub use free_block::FreeBlock;
pub use lu::LuSolver;
pub use ops::{add_scaled, negated, scale_rows, scaled, sparse_product, submatrix};
pub use ordering::{nested_dissection, order_last};
pub use quadratic::MinQuadWithFixed;
pub use spd::{FillOrdering, SpdSolver, SpdSymbolic};

use faer::sparse::SparseColMat;
use faer::{MatMut, MatRef};

use crate::error::{OperatorsError, Result};
use cholesky::FactorScalar;

pub(crate) fn check_finite_mat<T: FactorScalar>(
    what: &'static str,
    m: MatRef<'_, T>,
) -> Result<()> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            if !FactorScalar::is_finite(m[(i, j)]) {
                return Err(OperatorsError::NonFinite { what });
            }
        }
    }
    Ok(())
}

/// Turns a non-finite solution into a typed error.
pub(crate) fn check_solution<T: FactorScalar>(x: MatMut<'_, T>) -> Result<()> {
    let x = x.as_ref();
    for j in 0..x.ncols() {
        for i in 0..x.nrows() {
            if !FactorScalar::is_finite(x[(i, j)]) {
                return Err(OperatorsError::Singular {
                    reason: format!("the solution is not finite (row {i}, column {j})"),
                });
            }
        }
    }
    Ok(())
}

pub(crate) fn check_square<T: FactorScalar>(a: &SparseColMat<u32, T>) -> Result<()> {
    if a.nrows() != a.ncols() {
        return Err(OperatorsError::LengthMismatch {
            what: "square matrix columns",
            expected: a.nrows(),
            got: a.ncols(),
        });
    }
    if a.val().iter().any(|v| !FactorScalar::is_finite(*v)) {
        return Err(OperatorsError::NonFinite { what: "matrix values" });
    }
    Ok(())
}
