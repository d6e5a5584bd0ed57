//! Median time of the supernodal numeric factorisation (real heat system and a complex Hermitian
//! variant) on a mesh: `cargo run --release -p meridian-operators --example factor_timing -- MESH`.

use std::time::Instant;

use faer::Side;
use faer::c64;
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, SymbolicCholesky, SymmetricOrdering, factorize_symbolic_cholesky,
};
use meridian_operators::{
    laplacian, mass,
    solver::{FactorScalar, FactorScratch, SupernodalNumeric, add_scaled},
};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Median milliseconds of 21 factorisations of `vals`, scratch kept between them.
fn median_factor<T: FactorScalar>(
    num: &SupernodalNumeric,
    sym: &SymbolicCholesky<u32>,
    vals: &[T],
) -> Result<f64, Box<dyn std::error::Error>> {
    let mut l = vec![T::ZERO; sym.len_val()];
    let mut scratch = FactorScratch::default();
    let mut times = Vec::new();
    for _ in 0..21 {
        let t = Instant::now();
        num.factor_with(sym, vals, &mut l, &mut scratch)?;
        times.push(t.elapsed().as_secs_f64() * 1e3);
    }
    Ok(median(times))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for path in std::env::args().skip(1) {
        let mut mesh = meridian_mesh_core::io::read(std::path::Path::new(&path))?;
        if std::env::var("SUBDIV").is_ok() {
            mesh = meridian_mesh_core::subdivide::midpoint(&mesh)?;
        }
        let l = laplacian::cotan_laplacian(&mesh)?;
        let m = mass::diagonal(&mass::vertex_areas(&mesh, mass::MassKind::Barycentric));
        let a = add_scaled(&m, &l, -1e-4)?;
        let p = a.symbolic();
        let sym = factorize_symbolic_cholesky(
            p,
            Side::Lower,
            SymmetricOrdering::Amd,
            CholeskySymbolicParams {
                supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
                ..Default::default()
            },
        )?;
        let num = SupernodalNumeric::new(&sym, p).ok_or("not supernodal")?;
        let vals = a.val().to_vec();
        let mut cvals = Vec::with_capacity(vals.len());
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
                cvals.push(if r as usize == c {
                    c64::new(v + off, 0.0)
                } else {
                    c64::new(v, 0.3 * v)
                });
            }
        }
        let tr = median_factor(&num, &sym, &vals)?;
        let tc = median_factor(&num, &sym, &cvals)?;
        eprintln!(
            "{path}: n {} nnz(L) {} real median {:.2} ms, complex median {:.2} ms",
            p.nrows(),
            sym.len_val(),
            tr,
            tc
        );
    }
    Ok(())
}
