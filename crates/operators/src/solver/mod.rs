//! The sparse solver layer: the only place in Meridian that calls faer's sparse factorisations.
//!
//! - [`SpdSolver`]: sparse Cholesky `LLᵀ` for symmetric positive-definite systems. The symbolic
//!   analysis (fill-reducing ordering, elimination tree, supernodes) is done once and shared
//!   behind an [`std::sync::Arc`] ([`SpdSymbolic`]); [`SpdSolver::refactor`] recomputes only the
//!   numeric factor for new values on the same pattern, into buffers allocated once. The
//!   ordering ([`FillOrdering`]) is faer's AMD, or from [`ND_MIN_N`] unknowns our
//!   [`nested_dissection`] (also usable on its own, through faer's
//!   `SymmetricOrdering::Custom`). The numeric factorisation is [`SupernodalNumeric`]'s
//!   (ours, into faer's supernodal layout; also usable on its own with a faer analysis, real or
//!   complex). Solves take `n × k` right-hand sides: faer's supernodal
//!   multi-column solve under rayon was 14–25× slower on the reference machine (see the
//!   workspace dependency notes), and its sequential one pays a dense-kernel call per supernode,
//!   so supernodal factors with few right-hand sides are solved by `supernodal`'s plain loops
//!   instead: independent subtrees of the elimination tree in parallel (`sweep_plan`), and a
//!   right-hand side with few non-zeros only sweeps forward along its elimination-tree paths.
//! - [`LuSolver`]: sparse LU for square systems that are not SPD.
//! - [`MinQuadWithFixed`]: libigl's `min_quad_with_fixed`, `min ½xᵀAx + xᵀb` with fixed values
//!   on chosen rows and optional linear equalities, factored once.
//! - [`closest_rotation`]: the rotation nearest a 3 × 3 matrix (ARAP, ICP).
//!
//! Failures are typed ([`crate::OperatorsError::NotPositiveDefinite`],
//! [`crate::OperatorsError::Singular`]); a solve never returns NaN or infinity.

mod buffer;
mod lu;
mod numeric;
mod ops;
mod ordering;
mod quadratic;
mod rotation;
mod spd;
mod supernodal;
mod sweep_plan;

pub use buffer::factor_values;
pub use lu::LuSolver;
pub use numeric::{FactorScalar, FactorScratch, SupernodalNumeric};
pub use ops::{add_scaled, submatrix};
pub use ordering::{nested_dissection, order_last};
pub use quadratic::MinQuadWithFixed;
pub use rotation::closest_rotation;
pub use spd::{FillOrdering, ND_MIN_N, SUPERNODAL_MIN_N, SpdSolver, SpdSymbolic};

use faer::{MatMut, MatRef};

use crate::error::{OperatorsError, Result};

pub(crate) fn check_finite_mat(what: &'static str, m: MatRef<'_, f64>) -> Result<()> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            if !m[(i, j)].is_finite() {
                return Err(OperatorsError::NonFinite { what });
            }
        }
    }
    Ok(())
}

/// Turns a non-finite solution into a typed error.
pub(crate) fn check_solution(x: MatMut<'_, f64>) -> Result<()> {
    let x = x.as_ref();
    for j in 0..x.ncols() {
        for i in 0..x.nrows() {
            if !x[(i, j)].is_finite() {
                return Err(OperatorsError::Singular {
                    reason: format!("the solution is not finite (row {i}, column {j})"),
                });
            }
        }
    }
    Ok(())
}

pub(crate) fn check_square(a: &crate::SparseMatrix) -> Result<()> {
    if a.nrows() != a.ncols() {
        return Err(OperatorsError::DimensionMismatch {
            what: "square matrix columns",
            expected: a.nrows(),
            got: a.ncols(),
        });
    }
    if a.val().iter().any(|v| !v.is_finite()) {
        return Err(OperatorsError::NonFinite { what: "matrix values" });
    }
    Ok(())
}
