//! One-shot sparse Cholesky of a free block ([`crate::free_block::FreeBlock`]), real or complex.
//!
//! The maps factor once and solve once, so the analysis, the factor and the solve are fused
//! here, on faer's low-level API: the analysis depends only on the pattern, so the callers run
//! it beside the weight computation ([`rayon::join`]); the factor and the solve run with
//! `Par::Seq` (see the workspace dependency notes on the multi-column supernodal solve).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltError;
use faer::perm::PermRef;
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, SymbolicCholesky, SymmetricOrdering, factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};
use meridian_mesh_core::TriMesh;
use meridian_operators::OperatorsError;
use meridian_operators::solver::{
    FactorScalar, ND_MIN_N, SupernodalNumeric, nested_dissection, order_last,
};

use crate::error::Result;
use crate::free_block::FreeBlock;

/// The free block of the vertices not flagged in `is_fixed`, and its analysis (AMD, or nested
/// dissection from `ND_MIN_N` free vertices). With `last`, the free vertices it flags are
/// ordered after all the others ([`order_last`]), so the factor's trailing block is their
/// Schur complement.
pub(crate) fn analysed_block(
    mesh: &TriMesh,
    is_fixed: &[bool],
    last: Option<&[bool]>,
) -> Result<(FreeBlock, SymbolicCholesky<u32>)> {
    let block = FreeBlock::new(mesh, is_fixed)?;
    let symbolic = analyse(&block, last)?;
    Ok((block, symbolic))
}

fn analyse(block: &FreeBlock, last: Option<&[bool]>) -> Result<SymbolicCholesky<u32>> {
    // faer's default picks the supernodal factor for these meshes; the simplicial one was about
    // 3× slower on the 90k-face cap. Large blocks take the operators' nested dissection, as
    // `SpdSolver` does (less fill and fewer flops than AMD on mesh graphs, and cheaper to find;
    // on the 45k-unknown cap it cost CPU time, so AMD stays below `ND_MIN_N`).
    let pattern = block.pattern.as_ref();
    let n = pattern.nrows();
    let perm = match last {
        Some(last) => {
            let flags: Vec<bool> = block.free.iter().map(|&v| last[v as usize]).collect();
            Some(order_last(pattern, &flags)?)
        }
        None if n >= ND_MIN_N => Some(nested_dissection(pattern)?),
        None => None,
    };
    let ordering = match &perm {
        Some((fwd, inv)) => SymmetricOrdering::Custom(PermRef::new_checked(fwd, inv, n)),
        None => SymmetricOrdering::Amd,
    };
    // The trailing Schur complement is read from a supernodal factor, so a `last` analysis is
    // supernodal at any size.
    let params = match last {
        Some(_) => CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        },
        None => CholeskySymbolicParams::default(),
    };
    Ok(factorize_symbolic_cholesky(pattern, Side::Lower, ordering, params)
        .map_err(OperatorsError::from)?)
}

/// Factors the Hermitian positive-definite matrix with lower triangle `values` on `pattern`
/// (analysed by `symbolic`) and solves `A X = B` in place in `rhs`. `l` holds the factor: any
/// `symbolic.len_val()` values (every value is overwritten; the callers take
/// `meridian_operators::solver::factor_values`, huge pages for a large factor). With
/// `numeric`, the plan [`SupernodalNumeric::new`] gives for a supernodal analysis (the callers
/// build it beside the values), the operators' factor (independent subtrees in parallel, far
/// less overhead per supernode than faer's) and its plain sweeps are used; without, faer's
/// simplicial factor.
pub(crate) fn factor_solve<T: FactorScalar>(
    symbolic: &SymbolicCholesky<u32>,
    pattern: SymbolicSparseColMatRef<'_, u32>,
    numeric: Option<&SupernodalNumeric>,
    values: &[T],
    mut l: Vec<T>,
    rhs: MatMut<'_, T>,
) -> Result<()> {
    l.resize(symbolic.len_val(), T::ZERO);
    if let Some(numeric) = numeric {
        numeric.factor(symbolic, values, &mut l)?;
        numeric.solve_in_place(symbolic, &l, rhs)?;
        return Ok(());
    }
    let req = symbolic
        .factorize_numeric_llt_scratch::<T>(Par::Seq, Default::default())
        .or(symbolic.solve_in_place_scratch::<T>(rhs.ncols(), Par::Seq));
    let mut mem = MemBuffer::try_new(req)
        .map_err(|_| OperatorsError::Resource(faer::sparse::FaerError::OutOfMemory))?;
    let a = SparseColMatRef::new(pattern, values);
    let llt = symbolic
        .factorize_numeric_llt::<T>(
            &mut l,
            a,
            Side::Lower,
            Default::default(),
            Par::Seq,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .map_err(|e| match e {
            LltError::NonPositivePivot { index } => {
                OperatorsError::NotPositiveDefinite { pivot: index }
            }
        })?;
    llt.solve_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(&mut mem));
    Ok(())
}
