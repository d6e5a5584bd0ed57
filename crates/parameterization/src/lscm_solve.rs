//! The LSCM solve with a structure-aware fill-reducing ordering.
//!
//! The conformal energy couples `u` and `v` only on the boundary: on interior unknowns its two
//! diagonal blocks are the same cotangent Laplacian `−L_II`. Ordering the `2n` unknowns as
//! `u_I` (AMD order of `L_II`), `v_I` (the same order), then every boundary unknown, makes the
//! factor two copies of `chol(L_II)` plus a dense boundary block, and the fill-reducing
//! analysis runs on the `n_I`-vertex graph instead of the `2n`-unknown one (AMD was about half
//! of the time of a default-ordered solve). The dense block costs `(2 n_B)³ / 3`, so long
//! boundaries keep the default AMD ordering of the whole system.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::perm::PermRef;
use faer::sparse::Triplet;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LltRef, SymmetricOrdering, factorize_symbolic_cholesky,
};
use faer::{Conj, Mat, Par, Side};
use meridian_operators::{OperatorsError, SparseMatrix};

use crate::error::Result;

/// Free boundary unknowns up to which the structured ordering is used.
pub(crate) const MAX_DENSE_BOUNDARY: usize = 1_500;

fn assembly(e: impl std::fmt::Debug) -> OperatorsError {
    OperatorsError::InvalidArgument(format!("LSCM assembly failed: {e:?}"))
}

/// Minimises `½ xᵀQx` with `x[known[i]] = y[i]` (`Q` is `2n × 2n`, `[u; v]`), with the
/// structured ordering; `on_boundary[v]` flags boundary vertices. `None` when the boundary is
/// too long for it (the caller then uses the default ordering).
pub(crate) fn solve_structured(
    q: &SparseMatrix,
    n: usize,
    on_boundary: &[bool],
    known: &[u32],
    y: &[f64],
) -> Result<Option<Vec<f64>>> {
    let mut value = vec![None; 2 * n];
    for (&k, &v) in known.iter().zip(y) {
        value[k as usize] = Some(v);
    }
    // Free unknowns: interior u, interior v (same vertices, same order), then boundary ones.
    let interior: Vec<usize> = (0..n).filter(|&v| !on_boundary[v] && value[v].is_none()).collect();
    let boundary: Vec<usize> = (0..2 * n)
        .filter(|&i| value[i].is_none() && on_boundary[if i < n { i } else { i - n }])
        .collect();
    if boundary.len() > MAX_DENSE_BOUNDARY {
        return Ok(None);
    }
    let ni = interior.len();
    let m = 2 * ni + boundary.len();
    let mut local = vec![u32::MAX; 2 * n];
    for (k, &v) in interior.iter().enumerate() {
        local[v] = k as u32;
        local[v + n] = (ni + k) as u32;
    }
    for (k, &i) in boundary.iter().enumerate() {
        local[i] = (2 * ni + k) as u32;
    }
    let mut t = Vec::with_capacity(q.compute_nnz());
    let mut ti = Vec::new();
    let mut rhs = Mat::<f64>::zeros(m, 1);
    for e in q.triplet_iter() {
        let (r, c) = (local[e.row], local[e.col]);
        if r == u32::MAX {
            continue;
        }
        match value[e.col] {
            Some(yc) => rhs[(r as usize, 0)] -= *e.val * yc,
            None => {
                t.push(Triplet::new(r, c, *e.val));
                if e.row < n && e.col < n && (r as usize) < ni && (c as usize) < ni {
                    ti.push(Triplet::new(r, c, *e.val));
                }
            }
        }
    }
    let a = SparseMatrix::try_new_from_triplets(m, m, &t).map_err(assembly)?;
    let lii = SparseMatrix::try_new_from_triplets(ni, ni, &ti).map_err(assembly)?;
    let inner = factorize_symbolic_cholesky(
        lii.symbolic(),
        Side::Lower,
        SymmetricOrdering::Amd,
        CholeskySymbolicParams::default(),
    )
    .map_err(OperatorsError::from)?;
    let order: Vec<u32> = match inner.perm() {
        Some(p) => p.arrays().0.to_vec(),
        None => (0..ni as u32).collect(),
    };
    let mut fwd: Vec<u32> = Vec::with_capacity(m);
    fwd.extend(order.iter().copied());
    fwd.extend(order.iter().map(|&k| k + ni as u32));
    fwd.extend((2 * ni as u32)..(m as u32));
    let mut inv = vec![0u32; m];
    for (k, &i) in fwd.iter().enumerate() {
        inv[i as usize] = k as u32;
    }
    let perm = PermRef::new_checked(&fwd, &inv, m);
    let symbolic = factorize_symbolic_cholesky(
        a.symbolic(),
        Side::Lower,
        SymmetricOrdering::Custom(perm),
        CholeskySymbolicParams::default(),
    )
    .map_err(OperatorsError::from)?;
    let mut l = vec![0.0; symbolic.len_val()];
    let mut mem = MemBuffer::new(
        symbolic
            .factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default())
            .or(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq)),
    );
    symbolic
        .factorize_numeric_llt::<f64>(
            &mut l,
            a.as_ref(),
            Side::Lower,
            Default::default(),
            Par::Seq,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .map_err(|e| match e {
            faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index } => {
                OperatorsError::NotPositiveDefinite { pivot: index }
            }
        })?;
    LltRef::<'_, u32, f64>::new(&symbolic, &l).solve_in_place_with_conj(
        Conj::No,
        rhs.as_mut(),
        Par::Seq,
        MemStack::new(&mut mem),
    );
    let mut x = vec![0.0; 2 * n];
    for i in 0..2 * n {
        x[i] = match value[i] {
            Some(v) => v,
            None => rhs[(local[i] as usize, 0)],
        };
    }
    if x.iter().any(|v| !v.is_finite()) {
        return Err(OperatorsError::Singular { reason: "non-finite LSCM solution".into() }.into());
    }
    Ok(Some(x))
}

#[cfg(test)]
mod tests {
    use super::*;
    use meridian_operators::solver::MinQuadWithFixed;

    #[test]
    fn structured_ordering_agrees_with_the_default_one_with_an_interior_pin() {
        let disk = meridian_mesh_core::shapes::disk(1.0, 6, 24).expect("disk");
        let bent: Vec<_> = disk
            .positions()
            .iter()
            .map(|p| nalgebra::Point3::new(p.x, p.y * (1.0 + 0.2 * p.x), 0.5 * p.x * p.y))
            .collect();
        let mesh = disk.with_positions(bent).expect("mesh");
        let n = mesh.n_vertices();
        let q = crate::lscm::conformal_energy(&mesh).expect("Q");
        let mut on_boundary = vec![false; n];
        for lp in mesh.topology().boundary_loops() {
            lp.vertices.iter().for_each(|&v| on_boundary[v as usize] = true);
        }
        let b = mesh.topology().boundary_loops()[0].vertices[3];
        // Vertex 0 is the disk's centre: an interior pin.
        assert!(!on_boundary[0] && on_boundary[b as usize]);
        let known = [0, b, n as u32, b + n as u32];
        let y = [0.0, 1.0, 0.0, 0.25];
        let ours = solve_structured(&q, n, &on_boundary, &known, &y).expect("solve").expect("used");
        let mq = MinQuadWithFixed::new(&q, &known, None).expect("factor");
        let reference = mq
            .solve(
                Mat::<f64>::zeros(2 * n, 1).as_ref(),
                Mat::from_fn(4, 1, |i, _| y[i]).as_ref(),
                None,
            )
            .expect("solve");
        let err = (0..2 * n).map(|i| (ours[i] - reference[(i, 0)]).abs()).fold(0.0, f64::max);
        assert!(err < 1e-10, "max difference {err}");
    }
}
