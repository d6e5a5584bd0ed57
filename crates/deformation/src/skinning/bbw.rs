//! Bounded biharmonic weights (Jacobson, Baran, Popović & Sorkine 2011), as libigl's `bbw`
//! computes them.
//!
//! For each handle `h` (a bone), the weight `w_h` minimises the biharmonic energy `½ wᵀ Q w`
//! (`Q = (−L) M⁻¹ (−L)`, [`k_harmonic_matrix`] with k = 2, libigl's `harmonic(V, F, 2)`)
//! subject to `w_h = bc_h` at the handle vertices and `0 ≤ w_h ≤ 1`. libigl solves the
//! unconstrained problem for all handles first, then each handle's QP by its active-set method
//! ([`ActiveSetParams`]) from that start, independently (in parallel here, one rayon task per
//! handle, so the answer does not depend on the thread count). Partition of unity is not a
//! constraint of the QP — libigl's `bbw` refuses `partition_unity` — but the per-handle weights
//! nearly sum to one, and [`normalize_rows`] divides each row by its sum afterwards, as libigl's
//! tutorial does; the bounds survive that division.
//!
//! The active set can cycle without converging: on the camel head one of six handles runs
//! libigl's 99 iterations and leaves weights 3.6e-6 below zero (libigl's `bbw` returns the same
//! excursion). The returned weights are therefore clamped to `[0, 1]` at the end, a change far
//! below the QP tolerance (1e-4 against libigl); [`BbwWeights::clamped`] says how much was cut.

use faer::{Mat, MatRef};
use meridian_mesh_core::TriMesh;
use meridian_operators::mass::MassKind;
use meridian_operators::solver::FixedSystem;
use rayon::prelude::*;

use super::active_set::{ActiveSetParams, ActiveSetStatus, box_qp};
use crate::error::{DeformError, Result};
use crate::handles::{FixedSet, Unhandled};
use crate::harmonic::k_harmonic_matrix;

/// Options of [`bounded_biharmonic_weights`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BbwParams {
    /// The active-set iterations (libigl's defaults).
    pub active_set: ActiveSetParams,
    /// Lumped mass of `M⁻¹` (libigl's default: Voronoi).
    pub mass: MassKind,
    /// Components without a handle vertex: their weights are zero (the vertices stay under
    /// skinning), or they are refused.
    pub unhandled: Unhandled,
}

impl Default for BbwParams {
    fn default() -> Self {
        Self {
            active_set: ActiveSetParams::default(),
            mass: MassKind::Voronoi,
            unhandled: Unhandled::Stay,
        }
    }
}

/// The result of [`bounded_biharmonic_weights`].
#[derive(Clone, Debug)]
pub struct BbwWeights {
    /// `n × handles`, as the QP returns them clamped to `[0, 1]` (not normalised; see
    /// [`normalize_rows`]).
    pub weights: Mat<f64>,
    /// How each handle's active-set iterations ended.
    pub status: Vec<ActiveSetStatus>,
    /// The largest excursion outside `[0, 1]` the final clamp removed (0 when every handle's
    /// iterations converged inside the bounds).
    pub clamped: f64,
}

/// Bounded biharmonic weights for handle vertices `vertices` (distinct) with values `values`
/// (`|vertices| × handles`, each in `[0, 1]`; e.g. [`bone_conditions`](super::bone_conditions)).
///
/// ```
/// use meridian_deformation::skinning::{bounded_biharmonic_weights, normalize_rows, BbwParams};
/// use faer::Mat;
/// let grid = meridian_mesh_core::shapes::grid(8, 8)?;
/// // Two handles: the corners (0, 0) and (1, 0).
/// let vertices = [0u32, 8];
/// let values = Mat::<f64>::identity(2, 2);
/// let mut w = bounded_biharmonic_weights(&grid, &vertices, values.as_ref(), &BbwParams::default())?
///     .weights;
/// normalize_rows(w.as_mut());
/// assert!(w.col(0).iter().all(|&x| (0.0..=1.0).contains(&x)));
/// assert!((w[(4, 0)] + w[(4, 1)] - 1.0).abs() < 1e-12);
/// # Ok::<(), meridian_deformation::DeformError>(())
/// ```
///
/// # Errors
/// As [`FixedSet`]'s checks ([`DeformError::NoHandles`], [`DeformError::HandleOutOfRange`],
/// [`DeformError::DuplicateHandle`], [`DeformError::UnhandledComponent`]),
/// [`DeformError::SizeMismatch`] when `values` has not one row per vertex,
/// [`DeformError::InvalidParameter`] for a value outside `[0, 1]` or no handle column,
/// [`DeformError::Operators`] from the operators and the solves.
pub fn bounded_biharmonic_weights(
    mesh: &TriMesh,
    vertices: &[u32],
    values: MatRef<'_, f64>,
    params: &BbwParams,
) -> Result<BbwWeights> {
    let fixed = FixedSet::new(mesh, vertices, params.unhandled)?;
    if values.nrows() != vertices.len() {
        return Err(DeformError::SizeMismatch {
            what: "rows of the handle values (one per handle vertex)",
            expected: vertices.len(),
            got: values.nrows(),
        });
    }
    let m = values.ncols();
    if m == 0 {
        return Err(DeformError::InvalidParameter { name: "values", reason: "no handle: the values have no column".into() });
    }
    for r in 0..values.nrows() {
        for h in 0..m {
            let x = values[(r, h)];
            if !(0.0..=1.0).contains(&x) {
                return Err(DeformError::InvalidParameter { name: "values", reason: format!(
                    "the value of handle {h} at vertex {} is {x}; bounded weights need values \
                     in [0, 1]",
                    vertices[r]
                ) });
            }
        }
    }
    let n = mesh.n_vertices();
    let q = k_harmonic_matrix(mesh, 2, params.mass)?;
    let nk = fixed.known.len();
    // Staying vertices (components without a handle) are fixed at weight zero.
    let y = Mat::from_fn(nk, m, |r, h| if r < vertices.len() { values[(r, h)] } else { 0.0 });
    let start =
        FixedSystem::new(&q, &fixed.known)?.solve(Mat::<f64>::zeros(n, m).as_ref(), y.as_ref())?;
    // libigl's bbw counts the unconstrained solve as the first iteration.
    let mut qp = params.active_set;
    qp.max_iterations = qp.max_iterations.saturating_sub(1);
    let columns: Vec<(Vec<f64>, ActiveSetStatus)> = (0..m)
        .into_par_iter()
        .map(|h| {
            let mut z: Vec<f64> = start.col(h).iter().copied().collect();
            let yh: Vec<f64> = y.col(h).iter().copied().collect();
            box_qp(&q, &fixed.known, &yh, (0.0, 1.0), &mut z, &qp).map(|s| (z, s))
        })
        .collect::<Result<_>>()?;
    let raw = Mat::from_fn(n, m, |v, h| columns[h].0[v]);
    if !raw.as_ref().is_all_finite() {
        return Err(DeformError::NonFinite { what: "a bounded biharmonic weight", iteration: 0 });
    }
    let clamped = raw
        .col_iter()
        .flat_map(|c| c.iter().copied().collect::<Vec<_>>())
        .fold(0.0f64, |e, x| e.max(-x).max(x - 1.0));
    let weights = Mat::from_fn(n, m, |v, h| raw[(v, h)].clamp(0.0, 1.0));
    Ok(BbwWeights { weights, status: columns.into_iter().map(|c| c.1).collect(), clamped })
}

/// Divides every row by its sum so the weights form a partition of unity; rows summing to zero
/// (vertices no handle reaches) are left at zero.
pub fn normalize_rows(mut w: faer::MatMut<'_, f64>) {
    for r in 0..w.nrows() {
        let s: f64 = (0..w.ncols()).map(|c| w[(r, c)]).sum();
        if s != 0.0 {
            for c in 0..w.ncols() {
                w[(r, c)] /= s;
            }
        }
    }
}
