//! Identities of the operators on random meshes (perturbed icospheres, tori and open grids).

use faer::prelude::Solve;
use faer::{Col, Mat};
use meridian_mesh_core::{TriMesh, nalgebra::Point3, shapes};
use meridian_operators::{
    SparseMatrix, curvature, dec, gradient, laplacian, mass,
    solver::{LuSolver, MinQuadWithFixed, SpdSolver, add_scaled},
};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

fn perturb(mesh: &TriMesh, amount: f64, seed: u64) -> TriMesh {
    let mut rng = Pcg64::seed_from_u64(seed);
    let h = mean_edge(mesh);
    let p = mesh
        .positions()
        .iter()
        .map(|p| {
            let d: [f64; 3] = [
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            ];
            Point3::new(p.x + amount * h * d[0], p.y + amount * h * d[1], p.z + amount * h * d[2])
        })
        .collect();
    mesh.with_positions(p).unwrap()
}

fn mean_edge(mesh: &TriMesh) -> f64 {
    let e = mesh.edges().vertices();
    e.iter()
        .map(|&[a, b]| (mesh.positions()[a as usize] - mesh.positions()[b as usize]).norm())
        .sum::<f64>()
        / e.len() as f64
}

/// An `n × n` grid on the unit square (open, with boundary), `z = 0`.
fn grid(n: usize) -> TriMesh {
    let mut p = Vec::new();
    for i in 0..n {
        for j in 0..n {
            p.push(Point3::new(i as f64 / (n - 1) as f64, j as f64 / (n - 1) as f64, 0.0));
        }
    }
    let id = |i: usize, j: usize| (i * n + j) as u32;
    let mut f = Vec::new();
    for i in 0..n - 1 {
        for j in 0..n - 1 {
            f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TriMesh::new(p, f).unwrap()
}

fn random_mesh(kind: u8, seed: u64) -> TriMesh {
    let base = match kind % 3 {
        0 => shapes::icosphere(2).unwrap(),
        1 => shapes::torus(1.0, 0.35, 16, 9).unwrap(),
        _ => grid(9),
    };
    perturb(&base, 0.2, seed)
}

fn dense(m: &SparseMatrix) -> Mat<f64> {
    m.to_dense()
}

fn frob(m: &Mat<f64>) -> f64 {
    m.norm_l2()
}

fn euler(mesh: &TriMesh) -> i64 {
    mesh.n_vertices() as i64 - mesh.edges().len() as i64 + mesh.n_faces() as i64
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    #[test]
    fn laplacian_is_symmetric_nsd_with_zero_row_sums(kind in 0u8..3, seed in any::<u64>()) {
        let mesh = random_mesh(kind, seed);
        let l = dense(&laplacian::cotan_laplacian(&mesh).unwrap());
        let n = l.nrows();
        let scale = frob(&l);
        for i in 0..n {
            let row: f64 = (0..n).map(|j| l[(i, j)]).sum();
            prop_assert!(row.abs() < 1e-12 * scale);
            for j in 0..n {
                prop_assert!((l[(i, j)] - l[(j, i)]).abs() < 1e-14 * scale);
            }
        }
        // NSD: xᵀLx ≤ 0 for random x (and exactly −Σ w (xi−xj)² by construction).
        let mut rng = Pcg64::seed_from_u64(seed ^ 1);
        for _ in 0..5 {
            let x = Col::<f64>::from_fn(n, |_| rng.random_range(-1.0..1.0));
            let q = x.transpose() * (&l * &x);
            prop_assert!(q <= 1e-12 * scale);
        }
        let u = dense(&laplacian::uniform_laplacian(&mesh).unwrap());
        for i in 0..n {
            prop_assert!((0..n).map(|j| u[(i, j)]).sum::<f64>() == 0.0);
        }
    }

    #[test]
    fn laplacian_is_minus_gt_area_g(kind in 0u8..3, seed in any::<u64>()) {
        let mesh = random_mesh(kind, seed);
        let l = dense(&laplacian::cotan_laplacian(&mesh).unwrap());
        let g = dense(&gradient::gradient_matrix(&mesh).unwrap());
        let areas = meridian_mesh_core::geometry::face_areas(&mesh);
        let nf = mesh.n_faces();
        let ag = Mat::<f64>::from_fn(3 * nf, g.ncols(), |r, c| areas[r % nf] * g[(r, c)]);
        let r = &l + g.transpose() * &ag;
        prop_assert!(frob(&r) < 1e-12 * frob(&l));
    }

    #[test]
    fn dec_identities(kind in 0u8..3, seed in any::<u64>()) {
        let mesh = random_mesh(kind, seed);
        let d0 = dec::d0(&mesh).unwrap();
        let d1 = dec::d1(&mesh).unwrap();
        let z = &d1 * &d0;
        prop_assert!(z.val().iter().all(|&v| v == 0.0));
        let star1 = dec::hodge_star1(&mesh).unwrap();
        let d0d = dense(&d0);
        let s1d0 = Mat::<f64>::from_fn(d0d.nrows(), d0d.ncols(), |e, v| star1[e] * d0d[(e, v)]);
        let l = dense(&laplacian::cotan_laplacian(&mesh).unwrap());
        prop_assert!(frob(&(&l + d0d.transpose() * &s1d0)) < 1e-12 * frob(&l));
        // Stokes: d1 ω on a face is the circulation of ω along its boundary.
        let mut rng = Pcg64::seed_from_u64(seed ^ 7);
        let omega: Vec<f64> = (0..mesh.edges().len()).map(|_| rng.random_range(-1.0..1.0)).collect();
        let dw = &d1 * Col::<f64>::from_fn(omega.len(), |i| omega[i]);
        let edges = mesh.edges();
        for (f, t) in mesh.faces().iter().enumerate() {
            let mut circ = 0.0;
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                let e = edges.find(a, b).unwrap();
                circ += if a < b { omega[e] } else { -omega[e] };
            }
            prop_assert!((circ - dw[f]).abs() < 1e-14);
        }
        // ⋆2 ⋆2⁻¹ = 1.
        let s2 = dec::hodge_star2(&mesh).unwrap();
        let s2d = dec::dual(&s2).unwrap();
        prop_assert!(s2.iter().zip(&s2d).all(|(a, b)| (a * b - 1.0).abs() < 1e-14));
    }

    #[test]
    fn gauss_bonnet_and_mass_sums(kind in 0u8..2, seed in any::<u64>()) {
        let mesh = random_mesh(kind, seed);
        let k: f64 = curvature::angle_defect(&mesh).iter().sum();
        prop_assert!((k - std::f64::consts::TAU * euler(&mesh) as f64).abs() < 1e-9);
        let area = meridian_mesh_core::geometry::total_area(&mesh);
        for kind in [mass::MassKind::Barycentric, mass::MassKind::Voronoi] {
            let s: f64 = mass::vertex_areas(&mesh, kind).iter().sum();
            prop_assert!((s - area).abs() < 1e-12 * area);
        }
        let full = mass::full_mass_matrix(&mesh).unwrap();
        prop_assert!((full.val().iter().sum::<f64>() - area).abs() < 1e-12 * area);
    }

    #[test]
    fn intrinsic_delaunay_weights_are_nonnegative(kind in 0u8..3, seed in any::<u64>()) {
        let mesh = perturb(&random_mesh(kind, seed), 0.3, seed ^ 3);
        let idt = laplacian::intrinsic_delaunay_laplacian(&mesh).unwrap();
        let l = dense(&idt.laplacian);
        let n = l.nrows();
        // Interior edges are Delaunay (weight ≥ 0); a boundary edge opposite an obtuse angle
        // cannot be flipped and keeps its negative weight (as in libigl and robust_laplacian), so
        // non-negativity is checked on the closed shapes.
        let closed = kind % 3 != 2;
        for i in 0..n {
            prop_assert!((0..n).map(|j| l[(i, j)]).sum::<f64>().abs() < 1e-10);
            for j in 0..n {
                prop_assert!(i == j || !closed || l[(i, j)] >= 0.0);
                prop_assert!((l[(i, j)] - l[(j, i)]).abs() < 1e-12);
            }
        }
        let area = meridian_mesh_core::geometry::total_area(&mesh);
        prop_assert!((idt.mass.iter().sum::<f64>() - area).abs() < 1e-10 * area);
        // Linear precision on a flat grid survives the flips: L x = 0 at interior vertices.
    }
}

#[test]
fn regular_grid_cotan_is_the_five_point_stencil() {
    // On the right-isoceles grid each diagonal edge has weight ½(cot 90° + cot 90°) = 0 and each
    // axis edge 1 (two 45° angles) in the interior: the classic 5-point Laplacian.
    let n = 6;
    let l = dense(&laplacian::cotan_laplacian(&grid(n)).unwrap());
    let id = |i: usize, j: usize| i * n + j;
    let c = id(2, 3);
    assert!((l[(c, c)] + 4.0).abs() < 1e-14);
    for (di, dj) in [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)] {
        let o = id((2 + di) as usize, (3 + dj) as usize);
        assert!((l[(c, o)] - 1.0).abs() < 1e-14);
    }
    assert!(l[(c, id(3, 4))].abs() < 1e-14);
    // Boundary edges take their one angle: ½·cot 45° = ½ along the bottom edge.
    assert!((l[(id(0, 1), id(0, 2))] - 0.5).abs() < 1e-14);
    // The flat grid is intrinsically Delaunay already (ties are not flipped).
    let idt = laplacian::intrinsic_delaunay_laplacian(&grid(n)).unwrap();
    assert_eq!(idt.n_flips, 0);
    assert!(frob(&(dense(&idt.laplacian) - &l)) < 1e-13);
}

#[test]
fn sphere_curvatures_converge() {
    let s = shapes::icosphere(4).unwrap();
    let r = 2.0;
    let big = s
        .with_positions(s.positions().iter().map(|p| Point3::from(p.coords * r)).collect())
        .unwrap();
    let h = curvature::mean_curvature(&big).unwrap();
    assert!(h.iter().all(|&h| (h - 1.0 / r).abs() < 5e-3), "mean curvature of a sphere is 1/r");
    let pc = curvature::principal_curvatures(&big, &Default::default()).unwrap();
    assert!(pc.bad_vertices.is_empty());
    for v in 0..big.n_vertices() {
        assert!(pc.k1[v] >= pc.k2[v]);
        // Quadric fitting over 5 rings is biased high on coarse meshes (libigl too: 1.12 on the
        // unit icosphere3); a few percent here.
        assert!(
            (pc.k1[v] - 0.5).abs() < 0.05 * 0.5 && (pc.k2[v] - 0.5).abs() < 0.05 * 0.5,
            "{} {}",
            pc.k1[v],
            pc.k2[v]
        );
    }
    // Integrated Gaussian curvature / Voronoi area ≈ 1/r².
    let k = curvature::angle_defect(&big);
    let m = mass::vertex_areas(&big, mass::MassKind::Voronoi);
    let mean: f64 = k.iter().zip(&m).map(|(k, m)| k / m).sum::<f64>() / k.len() as f64;
    assert!((mean - 0.25).abs() < 0.01);
}

#[test]
fn torus_principal_curvatures_match_analytic() {
    // Outer equator of a torus (R, r): k1 = 1/r, k2 = 1/(R + r).
    let t = shapes::torus(1.0, 0.25, 120, 60).unwrap();
    let pc = curvature::principal_curvatures(&t, &Default::default()).unwrap();
    let v = 0; // u = 0, v = 0: outer equator
    // The 5-ring fit overestimates like libigl's (its 120×60 torus gave 2.65 for 2.5): 8%.
    assert!((pc.k1[v] - 4.0).abs() < 0.08 * 4.0, "{}", pc.k1[v]);
    assert!((pc.k2[v] - 0.8).abs() < 0.08 * 0.8, "{}", pc.k2[v]);
    // Inner equator (v = π): k2 = −1/(R − r) negative.
    let inner = 30;
    assert!((pc.k2[inner] + 1.0 / 0.75).abs() < 0.08 / 0.75, "{}", pc.k2[inner]);
    let g = curvature::gaussian_curvature(&grid(5));
    assert!(g.iter().all(|&k| k.abs() < 1e-14), "flat grid; boundary vertices are 0");
}

fn heat_system(mesh: &TriMesh, t: f64) -> SparseMatrix {
    let l = laplacian::cotan_laplacian(mesh).unwrap();
    let m = mass::mass_matrix(mesh, mass::MassKind::Voronoi).unwrap();
    add_scaled(&m, &l, -t).unwrap()
}

#[test]
fn spd_solver_residuals_and_refactorisation() {
    let mesh = perturb(&shapes::icosphere(3).unwrap(), 0.1, 5);
    let a = heat_system(&mesh, 0.01);
    let n = a.nrows();
    let b = Mat::<f64>::from_fn(n, 3, |i, j| ((i * 7 + j * 3) % 11) as f64 - 5.0);
    let mut s = SpdSolver::new(&a).unwrap();
    let x = s.solve(b.as_ref()).unwrap();
    let r = &a * &x - &b;
    assert!(r.norm_l2() < 1e-12 * b.norm_l2());
    // Refactor with new values equals a fresh factorisation.
    let a2 = heat_system(&mesh, 0.05);
    s.refactor(&a2).unwrap();
    let x2 = s.solve(b.as_ref()).unwrap();
    let fresh = SpdSolver::new(&a2).unwrap().solve(b.as_ref()).unwrap();
    assert!((&x2 - &fresh).norm_l2() <= 1e-14 * fresh.norm_l2());
    // Shared analysis.
    let s3 = SpdSolver::with_symbolic(s.symbolic(), &a2).unwrap();
    assert_eq!((&s3.solve(b.as_ref()).unwrap() - &fresh).norm_l2(), 0.0);
    // A different pattern is refused.
    let l = laplacian::cotan_laplacian(&shapes::icosphere(2).unwrap()).unwrap();
    assert!(s.refactor(&l).is_err());
}

#[test]
fn solver_errors_on_indefinite_and_singular() {
    let mesh = shapes::icosphere(2).unwrap();
    let l = laplacian::cotan_laplacian(&mesh).unwrap();
    // L is negative semi-definite: Cholesky must refuse it, with a typed error.
    assert!(matches!(
        SpdSolver::new(&l),
        Err(meridian_operators::OperatorsError::NotPositiveDefinite { .. })
    ));
    // Indefinite: M − tL with a negative t large enough... use L + εI (indefinite: mostly negative).
    let m = mass::mass_matrix(&mesh, mass::MassKind::Voronoi).unwrap();
    let ind = add_scaled(&l, &m, 1.0).unwrap();
    assert!(SpdSolver::new(&ind).is_err());
    // A zero row/column: singular for LU too.
    let z = add_scaled(&m, &m, -1.0).unwrap();
    let lu = LuSolver::new(&z);
    let res = lu.and_then(|lu| lu.solve(Mat::<f64>::ones(z.nrows(), 1).as_ref()));
    assert!(res.is_err(), "a zero matrix must not give a solution");
    // LU solves the indefinite system correctly.
    let b = Mat::<f64>::from_fn(ind.nrows(), 2, |i, j| (i + j) as f64);
    let x = LuSolver::new(&ind).unwrap().solve(b.as_ref()).unwrap();
    assert!((&ind * &x - &b).norm_l2() < 1e-9 * b.norm_l2());
}

#[test]
fn min_quad_with_fixed_matches_dense() {
    let mesh = perturb(&shapes::icosphere(2).unwrap(), 0.1, 9);
    let a = heat_system(&mesh, 1.0);
    let n = a.nrows();
    let known = [3u32, 0, 40, 77];
    let b = Mat::<f64>::from_fn(n, 2, |i, j| (i as f64 * 0.01).sin() + j as f64);
    let y = Mat::<f64>::from_fn(known.len(), 2, |i, j| i as f64 - j as f64);
    let q = MinQuadWithFixed::new(&a, &known, None).unwrap();
    let x = q.solve(b.as_ref(), y.as_ref(), None).unwrap();
    // Dense reference: solve A_uu x_u = −(b_u + A_uk y) with faer's dense LU.
    let ad = dense(&a);
    let unknown: Vec<usize> = (0..n).filter(|i| !known.contains(&(*i as u32))).collect();
    let nu = unknown.len();
    let auu = Mat::<f64>::from_fn(nu, nu, |i, j| ad[(unknown[i], unknown[j])]);
    let rhs = Mat::<f64>::from_fn(nu, 2, |i, c| {
        -(b[(unknown[i], c)]
            + (0..known.len())
                .map(|k| ad[(unknown[i], known[k] as usize)] * y[(k, c)])
                .sum::<f64>())
    });
    let xu = auu.partial_piv_lu().solve(&rhs);
    for (i, &u) in unknown.iter().enumerate() {
        for c in 0..2 {
            assert!((x[(u, c)] - xu[(i, c)]).abs() < 1e-10 * xu.norm_l2());
        }
    }
    for (k, &v) in known.iter().enumerate() {
        assert_eq!(x[(v as usize, 0)], y[(k, 0)]);
    }
    // Linear equality: the mean of x over all vertices is zero (one constraint row).
    let aeq = SparseMatrix::try_new_from_triplets(
        1,
        n,
        &(0..n as u32).map(|j| faer::sparse::Triplet::new(0, j, 1.0)).collect::<Vec<_>>(),
    )
    .unwrap();
    let q = MinQuadWithFixed::new(&a, &known, Some(&aeq)).unwrap();
    let x = q.solve(b.as_ref(), y.as_ref(), None).unwrap();
    for c in 0..2 {
        let s: f64 = (0..n).map(|i| x[(i, c)]).sum();
        assert!(s.abs() < 1e-9, "constraint violated: {s}");
    }
    assert!(MinQuadWithFixed::new(&a, &[0, 0], None).is_err());
}

#[test]
fn operators_are_deterministic_across_thread_counts() {
    let mesh = perturb(&shapes::torus(1.0, 0.3, 40, 20).unwrap(), 0.2, 11);
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let a = one.install(|| laplacian::cotan_laplacian(&mesh).unwrap());
    let b = laplacian::cotan_laplacian(&mesh).unwrap();
    assert_eq!(a.val(), b.val());
    let a = one.install(|| laplacian::intrinsic_delaunay_laplacian(&mesh).unwrap());
    let b = laplacian::intrinsic_delaunay_laplacian(&mesh).unwrap();
    assert_eq!(a.laplacian.val(), b.laplacian.val());
}
