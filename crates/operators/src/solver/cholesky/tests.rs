use faer::c64;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::solvers::Solve;
use faer::perm::PermRef;
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, SymbolicCholesky, SymmetricOrdering, factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Par, Side};

use super::{FactorScalar, FactorScratch, SupernodalNumeric};
use crate::error::OperatorsError;
use crate::solver::{add_scaled, nested_dissection};
use crate::{laplacian::cotan_laplacian, mass};

/// A heat system `M − tL` on a torus (7,200 vertices): its pattern and values.
fn heat_system() -> (SymbolicSparseColMat<u32>, Vec<f64>) {
    let s = meridian_mesh_core::shapes::torus(1.0, 0.3, 120, 60).unwrap();
    let l = cotan_laplacian(&s).unwrap();
    let m = mass::diagonal(&mass::vertex_areas(&s, mass::MassKind::Voronoi));
    let a = add_scaled(&m, &l, -1e-3).unwrap();
    (a.symbolic().to_owned().unwrap(), a.val().to_vec())
}

fn analyse(
    p: &SymbolicSparseColMat<u32>,
    nd: Option<&(Vec<u32>, Vec<u32>)>,
) -> SymbolicCholesky<u32> {
    let ord = match nd {
        Some((f, i)) => SymmetricOrdering::Custom(PermRef::new_checked(f, i, p.nrows())),
        None => SymmetricOrdering::Amd,
    };
    factorize_symbolic_cholesky(
        p.as_ref(),
        Side::Lower,
        ord,
        CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        },
    )
    .unwrap()
}

/// faer's numeric factor of the same analysis.
fn faer_factor<T: FactorScalar>(
    sym: &SymbolicCholesky<u32>,
    p: &SymbolicSparseColMat<u32>,
    vals: &[T],
) -> Vec<T> {
    let mut l = vec![T::ZERO; sym.len_val()];
    let req = sym.factorize_numeric_llt_scratch::<T>(Par::Seq, Default::default());
    let mut mem = MemBuffer::new(req);
    sym.factorize_numeric_llt::<T>(
        &mut l,
        SparseColMatRef::new(p.as_ref(), vals),
        Side::Lower,
        Default::default(),
        Par::Seq,
        MemStack::new(&mut mem),
        Default::default(),
    )
    .unwrap();
    l
}

/// The largest difference on the factor's lower triangles, relative to its largest entry.
fn lower_difference<T: FactorScalar>(sym: &SymbolicCholesky<u32>, a: &[T], b: &[T]) -> f64 {
    let faer::sparse::linalg::cholesky::SymbolicCholeskyRaw::Supernodal(s) = sym.raw() else {
        panic!("supernodal expected")
    };
    let (begin, end, cp) = (s.supernode_begin(), s.supernode_end(), s.col_ptr_for_val());
    let (mut diff, mut big) = (0.0f64, 0.0f64);
    for k in 0..s.n_supernodes() {
        let m = (end[k] - begin[k]) as usize;
        let nr = (cp[k + 1] - cp[k]) as usize / m;
        for j in 0..m {
            for i in j..nr {
                let at = cp[k] as usize + j * nr + i;
                diff = diff.max(a[at].minus(b[at]).abs2().sqrt());
                big = big.max(a[at].abs2().sqrt());
            }
        }
    }
    diff / big
}

#[test]
fn real_factor_equals_faers_with_amd_and_nested_dissection() {
    let (p, vals) = heat_system();
    let nd = nested_dissection(p.as_ref()).unwrap();
    for order in [None, Some(&nd)] {
        let sym = analyse(&p, order);
        let num = SupernodalNumeric::new(&sym, p.as_ref()).unwrap();
        assert!(num.parallel(), "the torus factor is large enough for two subtrees");
        let mut l = vec![f64::NAN; sym.len_val()];
        num.factor(&sym, &vals, &mut l).unwrap();
        let reference = faer_factor(&sym, &p, &vals);
        let d = lower_difference(&sym, &l, &reference);
        assert!(d < 1e-12, "relative difference {d:e}");
        let n = p.nrows();
        let b = faer::Mat::<f64>::from_fn(n, 1, |i, _| (i % 11) as f64 - 5.0);
        let mut x = b.clone();
        num.solve_in_place(&sym, &l, x.as_mut()).unwrap();
        let a = faer::sparse::SparseColMatRef::new(p.as_ref(), &vals);
        // The stored pattern is symmetric (both triangles), so A x is the plain product.
        let r = a * &x - &b;
        assert!(r.norm_l2() < 1e-10 * b.norm_l2(), "residual {:e}", r.norm_l2() / b.norm_l2());
    }
}

/// `‖A x − b‖₂` for the Hermitian `A` whose lower triangle is stored on `p` as `vals`.
fn hermitian_residual(
    p: &SymbolicSparseColMat<u32>,
    vals: &[c64],
    x: &faer::Mat<c64>,
    b: &faer::Mat<c64>,
) -> f64 {
    let mut r = b.clone();
    for c in 0..p.ncols() {
        let (lo, hi) = (p.col_ptr()[c] as usize, p.col_ptr()[c + 1] as usize);
        for (&row, &v) in p.row_idx_of_col_raw(c).iter().zip(&vals[lo..hi]) {
            let row = row as usize;
            if row < c {
                continue;
            }
            for j in 0..b.ncols() {
                r[(row, j)] -= v * x[(c, j)];
                if row != c {
                    r[(c, j)] -= v.conj() * x[(row, j)];
                }
            }
        }
    }
    r.norm_l2()
}

#[test]
fn complex_hermitian_factor_equals_faers() {
    let (p, vals) = heat_system();
    // Lower entries l·(1 + 0.3i): Hermitian, and the diagonal kept dominant.
    let mut cvals: Vec<c64> = Vec::with_capacity(vals.len());
    for c in 0..p.ncols() {
        let rows = p.row_idx_of_col_raw(c);
        let (lo, hi) = (p.col_ptr()[c] as usize, p.col_ptr()[c + 1] as usize);
        let off: f64 = rows
            .iter()
            .zip(&vals[lo..hi])
            .filter(|(r, _)| **r as usize != c)
            .map(|(_, v)| 2.0 * v.abs())
            .sum();
        for (&r, &v) in rows.iter().zip(&vals[lo..hi]) {
            cvals.push(if r as usize == c { c64::new(v + off, 0.0) } else { c64::new(v, 0.3 * v) });
        }
    }
    let sym = analyse(&p, None);
    let num = SupernodalNumeric::new(&sym, p.as_ref()).unwrap();
    let mut l = vec![c64::new(0.0, 0.0); sym.len_val()];
    num.factor(&sym, &cvals, &mut l).unwrap();
    let reference = faer_factor(&sym, &p, &cvals);
    let d = lower_difference(&sym, &l, &reference);
    assert!(d < 1e-12, "relative difference {d:e}");
    // The sweeps solve the system: residual of A x = b with A's upper triangle the
    // conjugate of the stored lower one.
    let n = p.nrows();
    let b =
        faer::Mat::<c64>::from_fn(n, 2, |i, j| c64::new((i % 7) as f64 - 3.0, (j + i % 3) as f64));
    let mut x = b.clone();
    num.solve_in_place(&sym, &l, x.as_mut()).unwrap();
    let r = hermitian_residual(&p, &cvals, &x, &b);
    assert!(r < 1e-10 * b.norm_l2(), "residual {:e}", r / b.norm_l2());
    // One column at a time (its own specialised sweep), on one thread or two: the same bits
    // (the subtree sweeps' buffers are added in a fixed order).
    assert!(num.parallel());
    let single = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let mut y = b.subcols(1, 1).to_owned();
            num.solve_in_place(&sym, &l, y.as_mut()).unwrap();
            y
        })
    };
    let (one, two) = (single(1), single(2));
    assert!(one == two, "thread count changed the solve");
    let d = (0..n).map(|i| (one[(i, 0)] - x[(i, 1)]).abs2().sqrt()).fold(0.0, f64::max);
    assert!(d < 1e-12 * x.norm_max(), "one column vs two: {d:e}");
    // A right-hand side with three non-zero rows takes the forward sweep over its reach
    // alone: the same solution as the dense matrix's.
    let mut sparse = faer::Mat::<c64>::zeros(n, 1);
    for (i, v) in [(5, c64::new(1.0, -2.0)), (1000, c64::new(0.5, 0.0)), (4000, c64::new(0.0, 3.0))]
    {
        sparse[(i, 0)] = v;
    }
    let mut y = sparse.clone();
    num.solve_in_place(&sym, &l, y.as_mut()).unwrap();
    let r = hermitian_residual(&p, &cvals, &y, &sparse);
    assert!(r < 1e-10 * sparse.norm_l2(), "sparse residual {r:e}");
}

#[test]
fn bits_do_not_depend_on_the_thread_count_and_scratch_is_reusable() {
    let (p, vals) = heat_system();
    let sym = analyse(&p, None);
    let num = SupernodalNumeric::new(&sym, p.as_ref()).unwrap();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let mut l = vec![0.0; sym.len_val()];
            let mut scratch = FactorScratch::default();
            num.factor_with(&sym, &vals, &mut l, &mut scratch).unwrap();
            let first = l.clone();
            num.factor_with(&sym, &vals, &mut l, &mut scratch).unwrap();
            assert_eq!(first, l, "refactoring with kept scratch");
            l
        })
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn indefinite_and_mismatched_input_are_errors() {
    let (p, vals) = heat_system();
    let sym = analyse(&p, None);
    let num = SupernodalNumeric::new(&sym, p.as_ref()).unwrap();
    let neg: Vec<f64> = vals.iter().map(|v| -v).collect();
    let mut l = vec![0.0; sym.len_val()];
    assert!(matches!(
        num.factor(&sym, &neg, &mut l),
        Err(OperatorsError::NotPositiveDefinite { .. })
    ));
    assert!(matches!(
        num.factor(&sym, &vals[1..], &mut l),
        Err(OperatorsError::LengthMismatch { .. })
    ));
    let small = SymbolicSparseColMat::<u32>::new_checked(2, 2, vec![0, 1, 2], None, vec![0, 1]);
    assert!(SupernodalNumeric::new(&sym, small.as_ref()).is_none());
}

/// A small heat system (a 24 × 12 torus, 288 unknowns) as a dense matrix too.
fn small_system() -> (SymbolicSparseColMat<u32>, Vec<f64>, faer::Mat<f64>) {
    let s = meridian_mesh_core::shapes::torus(1.0, 0.3, 24, 12).unwrap();
    let l = cotan_laplacian(&s).unwrap();
    let m = mass::diagonal(&mass::vertex_areas(&s, mass::MassKind::Voronoi));
    let a = add_scaled(&m, &l, -1e-2).unwrap();
    let n = a.nrows();
    let mut dense = faer::Mat::<f64>::zeros(n, n);
    for c in 0..n {
        let (lo, hi) = (a.col_ptr()[c] as usize, a.col_ptr()[c + 1] as usize);
        for (&r, &v) in a.row_idx_of_col_raw(c).iter().zip(&a.val()[lo..hi]) {
            dense[(r as usize, c)] = v;
        }
    }
    (a.symbolic().to_owned().unwrap(), a.val().to_vec(), dense)
}

/// [`small_system`] factored: its pattern, dense matrix, analysis, plan and factor.
fn small_factored()
-> (SymbolicSparseColMat<u32>, faer::Mat<f64>, SymbolicCholesky<u32>, SupernodalNumeric, Vec<f64>) {
    let (p, vals, dense) = small_system();
    let sym = analyse(&p, None);
    let num = SupernodalNumeric::new(&sym, p.as_ref()).unwrap();
    let mut l = vec![0.0; sym.len_val()];
    num.factor(&sym, &vals, &mut l).unwrap();
    (p, dense, sym, num, l)
}

#[test]
fn trailing_schur_is_the_dense_schur_complement() {
    let (p, dense, sym, num, l) = small_factored();
    let (n, t) = (p.nrows(), 20);
    let fwd = sym.perm().unwrap().arrays().0;
    let pa = faer::Mat::from_fn(n, n, |i, j| dense[(fwd[i] as usize, fwd[j] as usize)]);
    let a11 = pa.submatrix(0, 0, n - t, n - t).to_owned();
    let a12 = pa.submatrix(0, n - t, n - t, t).to_owned();
    let x = a11.llt(Side::Lower).unwrap().solve(&a12);
    let expected = pa.submatrix(n - t, n - t, t, t) - a12.transpose() * &x;
    let s = num.trailing_schur(&sym, &l, t).unwrap();
    let d = (&s - &expected).norm_max() / expected.norm_max();
    assert!(d < 1e-12, "relative difference {d:e}");
    assert!(num.trailing_schur(&sym, &l, n + 1).is_err());
}

/// A Schur hook that solves with the dense factor `llt` in place.
fn solving_with(
    llt: &faer::linalg::solvers::Llt<f64>,
) -> impl FnOnce(faer::MatMut<'_, f64>) -> crate::error::Result<()> + '_ {
    move |mut w| {
        let z = llt.solve(&w);
        w.copy_from(&z);
        Ok(())
    }
}

#[test]
fn schur_solve_solves_the_corrected_system() {
    let (p, dense, sym, num, l) = small_factored();
    let (n, t) = (p.nrows(), 17);
    let fwd = sym.perm().unwrap().arrays().0;
    let b = faer::Mat::<f64>::from_fn(n, 2, |i, j| ((i * 5 + j * 3) % 13) as f64 - 6.0);
    // S' = S + D with D symmetric positive definite: M = A + Pᵀ [0 0; 0 D] P.
    let d = faer::Mat::<f64>::from_fn(t, t, |i, j| {
        if i == j { 2.0 + i as f64 } else { 0.5 / (1.0 + (i + j) as f64) }
    });
    let s = num.trailing_schur(&sym, &l, t).unwrap();
    let sp = (&s + &d).llt(Side::Lower).unwrap();
    let mut x = b.clone();
    num.solve_in_place_with_schur(&sym, &l, x.as_mut(), t, solving_with(&sp)).unwrap();
    let mut m = dense.clone();
    for i in 0..t {
        for j in 0..t {
            m[(fwd[n - t + i] as usize, fwd[n - t + j] as usize)] += d[(i, j)];
        }
    }
    let r = &m * &x - &b;
    assert!(r.norm_l2() < 1e-10 * b.norm_l2(), "residual {:e}", r.norm_l2() / b.norm_l2());
    // Solving with S itself is the plain solve; an error of the hook ends the solve.
    let exact = s.llt(Side::Lower).unwrap();
    let mut y = b.clone();
    num.solve_in_place_with_schur(&sym, &l, y.as_mut(), t, solving_with(&exact)).unwrap();
    let mut plain = b.clone();
    num.solve_in_place(&sym, &l, plain.as_mut()).unwrap();
    assert!((&y - &plain).norm_max() < 1e-10 * plain.norm_max());
    let failed = num.solve_in_place_with_schur(&sym, &l, y.as_mut(), t, |_| {
        Err(OperatorsError::InvalidArgument("hook".into()))
    });
    assert!(matches!(failed, Err(OperatorsError::InvalidArgument(_))));
}
