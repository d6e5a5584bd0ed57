//! The numeric phase of a supernodal Cholesky factorisation `A = P⁻¹ L Lᴴ P`, written into
//! faer's supernodal value layout (so faer's and our solves read the result unchanged).
//!
//! faer's own numeric phase pays, for every pair of a supernode and a descendant that updates
//! it, a binary search, two scratch index lists and a call of a general sparse-indexed matrix
//! product; mesh Laplacians have about ten thousand supernodes of a few columns and many
//! times more such pairs, and there that overhead, not the arithmetic, set the time
//! (`examples/factor_timing.rs` measures it; the numbers are in `docs/benchmarks.md`). Here the factorisation is
//! left-looking with CHOLMOD's linked lists: each finished supernode waits in the list of the
//! next supernode its rows reach, so the pairs are found without search. Small updates and
//! panels are plain loops compiled for AVX2 with fused multiply-adds where the CPU has them;
//! large ones go to faer's dense kernels.
//!
//! Independent subtrees of the elimination tree (a [`SweepPlan`] cut weighted by flops)
//! factor in parallel, then the rest (their ancestors) in order. Every update is summed in an
//! order fixed by the structure alone: the factor's bits do not depend on the thread count.
//!
//! One concern per file: `scalar` (the scalar types), `scatter` (where `A`'s entries land in
//! the factor), `structure` (views of a factor's supernodes), `factor` (the parallel driver and
//! its lists), `kernels` (one worker's update and panel loops), `sweeps` and `sweeps_real` (the
//! triangular solves: plain loops for any scalar, tuned ones for real factors), `plan` (their
//! schedule over the elimination tree) and `schur` (the trailing Schur complement).

mod factor;
mod kernels;
pub(super) mod plan;
mod scalar;
mod scatter;
mod schur;
mod structure;
pub(super) mod sweeps;
pub(super) mod sweeps_real;
#[cfg(test)]
mod tests;

pub(crate) use factor::FactorScratch;
pub(crate) use plan::SweepPlan;
pub use scalar::{FactorScalar, Scalar};
pub(crate) use scatter::SupernodalNumeric;

use self::{factor::*, kernels::*, structure::*};

use crate::error::{OperatorsError, Result};

/// No supernode (list terminator).
const NONE: u32 = u32::MAX;

/// Marks a stored entry that the permutation moves above the diagonal: its conjugate lands in
/// the factor's lower triangle.
const CONJ: u32 = 1 << 31;

fn check_length(what: &'static str, expected: usize, got: usize) -> Result<()> {
    if expected == got {
        Ok(())
    } else {
        Err(OperatorsError::LengthMismatch { what, expected, got })
    }
}
