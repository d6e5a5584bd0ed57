//! Median time of the numeric refactorisation (real heat system and a complex Hermitian variant
//! on the same pattern) on a mesh:
//! `cargo run --release -p meridian-operators --example factor_timing -- MESH`.

use std::time::Instant;

use faer::c64;
use meridian_operators::{
    laplacian, mass,
    solver::{FillOrdering, Scalar, SpdSolver, SpdSymbolic, add_scaled},
};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Median milliseconds of 21 refactorisations of `vals`, every buffer kept between them.
fn median_factor<T: Scalar>(
    sym: &SpdSymbolic,
    vals: &[T],
) -> Result<f64, Box<dyn std::error::Error>> {
    let mut solver = SpdSolver::with_values(sym, vals)?;
    let mut times = Vec::new();
    for _ in 0..21 {
        let t = Instant::now();
        solver.refactor_values(vals)?;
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
        let sym = SpdSymbolic::with_ordering(&a, FillOrdering::Amd)?;
        let p = a.symbolic();
        let vals = a.val().to_vec();
        // A diagonally dominant Hermitian matrix on the same pattern (only the lower triangle
        // is read, so the upper one need not hold the conjugates).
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
        let tr = median_factor(&sym, &vals)?;
        let tc = median_factor(&sym, &cvals)?;
        eprintln!(
            "{path}: n {} nnz(L) {} real median {:.2} ms, complex median {:.2} ms",
            p.nrows(),
            sym.factor_nnz(),
            tr,
            tc
        );
    }
    Ok(())
}
