//! Triangular solves with a supernodal Cholesky factor, as plain loops.
//!
//! faer's supernodal solve calls a dense triangular solve and a matrix product per supernode;
//! mesh Laplacians have tens of thousands of small supernodes (a few columns each), where that
//! per-call overhead made a single-column solve about 3× slower than a simplicial one. Here each
//! supernode column is one contiguous slice of the factor, swept once for all right-hand sides:
//! the work is held row-major (`x[i·k + j]`), so every factor entry updates `k` contiguous values.
//! Sequential, fixed order: deterministic.

use faer::MatMut;
use faer::sparse::linalg::cholesky::supernodal::SymbolicSupernodalCholesky;

/// Solves `A X = B` in place, with `A = P⁻¹ L Lᵀ P` given by the supernodal `symbolic`
/// structure, the factor `values` and the fill-reducing permutation `perm` (forward, inverse).
pub(crate) fn solve(
    symbolic: &SymbolicSupernodalCholesky<u32>,
    perm: Option<(&[u32], &[u32])>,
    values: &[f64],
    mut rhs: MatMut<'_, f64>,
) {
    let (n, k) = (rhs.nrows(), rhs.ncols());
    if n == 0 || k == 0 {
        return;
    }
    let mut x = vec![0.0; n * k];
    for j in 0..k {
        for i in 0..n {
            let src = perm.map_or(i, |(fwd, _)| fwd[i] as usize);
            x[i * k + j] = rhs[(src, j)];
        }
    }
    // Constant propagation gives the single-column case its own scalar loops.
    if k == 1 {
        sweep(symbolic, values, &mut x, 1)
    } else {
        sweep(symbolic, values, &mut x, k)
    }
    for j in 0..k {
        for i in 0..n {
            let src = perm.map_or(i, |(_, inv)| inv[i] as usize);
            rhs[(i, j)] = x[src * k + j];
        }
    }
}

/// Forward (`L y = b`) then backward (`Lᵀ x = y`) substitution on the row-major work `x`.
#[inline(always)]
fn sweep(symbolic: &SymbolicSupernodalCholesky<u32>, values: &[f64], x: &mut [f64], k: usize) {
    let begin = symbolic.supernode_begin();
    let end = symbolic.supernode_end();
    let col_ptr_rows = symbolic.col_ptr_for_row_idx();
    let col_ptr_vals = symbolic.col_ptr_for_val();
    let row_idx = symbolic.row_idx();
    let ns = symbolic.n_supernodes();
    let mut tmp = vec![0.0; k];
    // Supernode s: columns b..e, a dense column-major block of (m + r) × m values whose first m
    // rows are the diagonal block and whose last r rows are the rows `pattern`.
    let block = |s: usize| {
        let (b, m) = (begin[s] as usize, (end[s] - begin[s]) as usize);
        let vals = &values[col_ptr_vals[s] as usize..col_ptr_vals[s + 1] as usize];
        let nr = vals.len() / m;
        let p0 = col_ptr_rows[s] as usize;
        (b, m, nr, vals, &row_idx[p0..p0 + (nr - m)])
    };
    for s in 0..ns {
        let (b, m, nr, vals, pattern) = block(s);
        for c in 0..m {
            let col = &vals[c * nr..(c + 1) * nr];
            let d = col[c];
            let xc = &mut x[(b + c) * k..(b + c + 1) * k];
            for (t, v) in tmp.iter_mut().zip(xc.iter_mut()) {
                *v /= d;
                *t = *v;
            }
            for (i, &l) in col[c + 1..m].iter().enumerate() {
                let row = b + c + 1 + i;
                for (v, t) in x[row * k..(row + 1) * k].iter_mut().zip(&tmp) {
                    *v -= l * t;
                }
            }
            for (&l, &row) in col[m..].iter().zip(pattern) {
                let row = row as usize;
                for (v, t) in x[row * k..(row + 1) * k].iter_mut().zip(&tmp) {
                    *v -= l * t;
                }
            }
        }
    }
    for s in (0..ns).rev() {
        let (b, m, nr, vals, pattern) = block(s);
        for c in (0..m).rev() {
            let col = &vals[c * nr..(c + 1) * nr];
            tmp.copy_from_slice(&x[(b + c) * k..(b + c + 1) * k]);
            for (i, &l) in col[c + 1..m].iter().enumerate() {
                let row = b + c + 1 + i;
                for (t, v) in tmp.iter_mut().zip(&x[row * k..(row + 1) * k]) {
                    *t -= l * v;
                }
            }
            for (&l, &row) in col[m..].iter().zip(pattern) {
                let row = row as usize;
                for (t, v) in tmp.iter_mut().zip(&x[row * k..(row + 1) * k]) {
                    *t -= l * v;
                }
            }
            let d = col[c];
            for (v, t) in x[(b + c) * k..(b + c + 1) * k].iter_mut().zip(&tmp) {
                *v = t / d;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use faer::Mat;

    use crate::solver::{SUPERNODAL_MIN_N, SpdSolver, add_scaled};
    use crate::{laplacian::cotan_laplacian, mass};

    #[test]
    fn supernodal_solve_matches_the_system() {
        // icosphere(4): 2,562 vertices, above the supernodal threshold.
        let s = meridian_mesh_core::shapes::icosphere(4).unwrap();
        assert!(s.n_vertices() >= SUPERNODAL_MIN_N);
        let l = cotan_laplacian(&s).unwrap();
        let m = mass::diagonal(&mass::vertex_areas(&s, mass::MassKind::Voronoi));
        let a = add_scaled(&m, &l, -1e-2).unwrap();
        let solver = SpdSolver::new(&a).unwrap();
        let n = s.n_vertices();
        for k in [1, 3] {
            let b = Mat::<f64>::from_fn(n, k, |i, j| ((i * 7 + j * 13) % 11) as f64 - 5.0);
            let x = solver.solve(b.as_ref()).unwrap();
            let r = &a * &x - &b;
            let rel = r.norm_l2() / b.norm_l2();
            assert!(rel < 1e-12, "k = {k}: relative residual {rel}");
        }
    }
}
