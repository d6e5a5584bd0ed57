//! Fill, flops and times of AMD against nested dissection on the heat system of a mesh:
//! `cargo run --release -p meridian-operators --example ordering -- MESH...`.

use std::time::Instant;

use faer::Mat;
use meridian_operators::{
    laplacian, mass,
    solver::{FillOrdering, SpdSolver, SpdSymbolic, add_scaled, nested_dissection},
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for path in std::env::args().skip(1) {
        let mesh = meridian_mesh_core::io::read(std::path::Path::new(&path))?;
        let l = laplacian::cotan_laplacian(&mesh)?;
        let m = mass::diagonal(&mass::vertex_areas(&mesh, mass::MassKind::Barycentric));
        let a = add_scaled(&m, &l, -1e-4)?;
        let n = a.nrows();
        let b = Mat::<f64>::from_fn(n, 1, |i, _| (i % 7) as f64);
        eprintln!("{path}: n = {n}, nnz(A) = {}", a.compute_nnz());
        if std::env::var("REFACTOR").is_ok() {
            let mut s = SpdSolver::new(&a)?;
            let mut v = Vec::new();
            for _ in 0..21 {
                let t = Instant::now();
                s.refactor(&a)?;
                v.push(t.elapsed().as_secs_f64() * 1e3);
            }
            v.sort_by(f64::total_cmp);
            eprintln!("refactor: min {:.2} / median {:.2} ms", v[0], v[10]);
            continue;
        }
        if std::env::var("SOLVE_ONLY").is_ok() {
            let s = SpdSolver::new(&a)?;
            let mut v = Vec::new();
            for _ in 0..20 {
                let t = Instant::now();
                std::hint::black_box(s.solve(b.as_ref())?);
                v.push(t.elapsed().as_secs_f64() * 1e3);
            }
            v.sort_by(f64::total_cmp);
            eprintln!(
                "split {}: min {:.2} / median {:.2} ms",
                s.symbolic().parallel_solve(),
                v[0],
                v[10]
            );
            continue;
        }
        if std::env::var("ND_ONLY").is_ok() {
            for _ in 0..2 {
                let t = Instant::now();
                let p = nested_dissection(a.symbolic().as_ref())?;
                let t_nd = t.elapsed().as_secs_f64() * 1e3;
                std::hint::black_box(p);
                let sym = SpdSymbolic::with_ordering(&a, FillOrdering::NestedDissection)?;
                eprintln!(
                    "nd {t_nd:.1} ms, nnz(L) {:.2}M, flops {:.3}G",
                    sym.factor_nnz() as f64 / 1e6,
                    sym.factor_flops() / 1e9
                );
            }
            continue;
        }
        for _ in 0..2 {
            let t = Instant::now();
            let p = nested_dissection(a.symbolic().as_ref())?;
            let t_nd = t.elapsed().as_secs_f64();
            std::hint::black_box(p);
            for ord in [FillOrdering::Amd, FillOrdering::NestedDissection] {
                let t = Instant::now();
                let sym = SpdSymbolic::with_ordering(&a, ord)?;
                let t_sym = t.elapsed().as_secs_f64();
                let t = Instant::now();
                let s = SpdSolver::with_symbolic(&sym, &a)?;
                let t_num = t.elapsed().as_secs_f64();
                let mut t_solve = f64::MAX;
                let mut x = b.clone();
                for _ in 0..5 {
                    let t = Instant::now();
                    x = s.solve(b.as_ref())?;
                    t_solve = t_solve.min(t.elapsed().as_secs_f64());
                }
                let res = (&a * &x - &b).norm_l2() / b.norm_l2();
                eprintln!(
                    "  {ord:?}: nnz(L) {:.2}M, flops {:.3}G, ordering+symbolic {:.1} ms (nd alone {:.1}), numeric {:.1} ms, solve (best of 5) {:.1} ms, split {}, residual {res:.1e}",
                    sym.factor_nnz() as f64 / 1e6,
                    sym.factor_flops() / 1e9,
                    t_sym * 1e3,
                    t_nd * 1e3,
                    t_num * 1e3,
                    t_solve * 1e3,
                    sym.parallel_solve()
                );
            }
        }
    }
    Ok(())
}
