use meridian_mesh_core::{TriMesh, shapes};
use nalgebra::{Point3, Vector3};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};

use super::*;

/// A closed and an open mesh with random (non-degenerate) vertex jitter.
fn jittered(seed: u64, open: bool) -> TriMesh {
    let base = shapes::icosphere(1).unwrap();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let pos: Vec<Point3<f64>> = base
        .positions()
        .iter()
        .map(|p| p + Vector3::from_fn(|_, _| rng.random_range(-0.08..0.08)))
        .collect();
    let faces: Vec<[u32; 3]> = if open {
        // Drop the faces around vertex 0: a disk with a hole.
        base.faces().iter().copied().filter(|t| !t.contains(&0)).collect()
    } else {
        base.faces().to_vec()
    };
    TriMesh::new(pos, faces).unwrap()
}

/// Central differences of the weighted energy against the analytic gradient; returns the
/// relative error ‖g − g_fd‖ / ‖g‖.
fn fd_error(mesh: &TriMesh, w: &TermWeights, lap: Laplacian) -> f64 {
    let (_, g) = gradient(mesh, w, lap, Linearisation::Differentiated).unwrap();
    let mut ev = Evaluator::new(mesh, *w, lap).unwrap();
    let mut x = coords(mesh);
    let h = 1e-6;
    let (mut num, mut den) = (0.0f64, 0.0f64);
    for v in 0..x.len() {
        for c in 0..3 {
            let x0 = x[v][c];
            x[v][c] = x0 + h;
            let ep = ev.energy(&x, None).weighted(w);
            x[v][c] = x0 - h;
            let em = ev.energy(&x, None).weighted(w);
            x[v][c] = x0;
            let fd = (ep - em) / (2.0 * h);
            num += (fd - g[v][c]).powi(2);
            den += g[v][c].powi(2);
        }
    }
    (num / den).sqrt()
}

const TERMS: [TermWeights; 3] = [
    TermWeights { membrane: 1.0, bending: 0.0, angle: 0.0 },
    TermWeights { membrane: 0.0, bending: 1.0, angle: 0.0 },
    TermWeights { membrane: 0.0, bending: 0.0, angle: 1.0 },
];

#[test]
fn every_term_matches_finite_differences() {
    for seed in 0..3 {
        for open in [false, true] {
            let mesh = jittered(seed, open);
            for lap in [Laplacian::Uniform, Laplacian::Cotangent] {
                for w in
                    TERMS.iter().chain([&TermWeights { membrane: 0.3, bending: 2.0, angle: 0.7 }])
                {
                    let err = fd_error(&mesh, w, lap);
                    assert!(err < 1e-6, "seed {seed} open {open} {lap:?} {w:?}: rel error {err:e}");
                }
            }
        }
    }
}

#[test]
fn cotangent_membrane_is_area_and_linearisations_agree() {
    let mesh = jittered(11, true);
    let w = TERMS[0];
    let (e, gd) = gradient(&mesh, &w, Laplacian::Cotangent, Linearisation::Differentiated).unwrap();
    let (_, gf) = gradient(&mesh, &w, Laplacian::Cotangent, Linearisation::Frozen).unwrap();
    let area = meridian_mesh_core::geometry::total_area(&mesh);
    assert!((e.membrane - area).abs() < 1e-12 * area);
    for (a, b) in gd.iter().zip(&gf) {
        assert!((a - b).norm() < 1e-12 * (1.0 + a.norm()));
    }
}

#[test]
fn frozen_bending_gradient_is_the_bilaplacian() {
    // ∇ of ½ xᵀ L M⁻¹ L x with frozen L, M: check against finite differences of the frozen energy.
    let mesh = jittered(5, false);
    let w = TERMS[1];
    let mut ev = Evaluator::new(&mesh, w, Laplacian::Cotangent).unwrap();
    let mut x = coords(&mesh);
    let frozen = ev.freeze(&x);
    let mut g = vec![Vector3::zeros(); x.len()];
    ev.energy_gradient(&x, Some(&frozen), &mut g);
    let h = 1e-6;
    for v in [0, 7, 20] {
        for c in 0..3 {
            let x0 = x[v][c];
            x[v][c] = x0 + h;
            let ep = ev.energy(&x, Some(&frozen)).bending;
            x[v][c] = x0 - h;
            let em = ev.energy(&x, Some(&frozen)).bending;
            x[v][c] = x0;
            let fd = (ep - em) / (2.0 * h);
            assert!((fd - g[v][c]).abs() < 1e-6 * (1.0 + g[v][c].abs()));
        }
    }
    // And it differs from the differentiated gradient on a noisy mesh.
    let (_, gd) = gradient(&mesh, &w, Laplacian::Cotangent, Linearisation::Differentiated).unwrap();
    assert!(gd.iter().zip(&g).any(|(a, b)| (a - b).norm() > 1e-6));
}

#[test]
fn equilateral_triangle_has_zero_angle_energy() {
    let mesh = TriMesh::new(
        vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.5, 0.75f64.sqrt(), 0.0),
        ],
        vec![[0, 1, 2]],
    )
    .unwrap();
    let e = energies(&mesh, Laplacian::Uniform).unwrap();
    assert!(e.angle < 1e-28);
    assert!((e.membrane - 1.5).abs() < 1e-14);
}

#[test]
fn degenerate_triangles_give_finite_energy_and_gradient() {
    // A flat triangle, a zero-area needle and a collapsed edge inside a small strip.
    let pos = vec![
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(2.0, 0.0, 0.0),
        Point3::new(1.0, 1.0, 0.0),
        Point3::new(1.0, 1.0, 0.0),
    ];
    let mesh = TriMesh::new(pos, vec![[0, 1, 3], [1, 2, 3], [0, 2, 1], [2, 4, 3]]).unwrap();
    let w = TermWeights { membrane: 1.0, bending: 1.0, angle: 1.0 };
    for lap in [Laplacian::Uniform, Laplacian::Cotangent] {
        for lin in [Linearisation::Differentiated, Linearisation::Frozen] {
            let (e, g) = gradient(&mesh, &w, lap, lin).unwrap();
            assert!(e.is_finite(), "{e:?}");
            assert!(g.iter().all(|v| v.iter().all(|c| c.is_finite())));
        }
    }
}

#[test]
fn non_manifold_meshes_keep_membrane_and_angle() {
    let pos = vec![
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(0.5, 1.0, 0.0),
        Point3::new(0.5, -1.0, 0.0),
        Point3::new(0.5, 0.0, 1.0),
    ];
    let mesh = TriMesh::new(pos, vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]]).unwrap();
    let w = TermWeights { membrane: 1.0, bending: 0.0, angle: 1.0 };
    assert!(gradient(&mesh, &w, Laplacian::Cotangent, Linearisation::Differentiated).is_ok());
    let err = gradient(
        &mesh,
        &TermWeights { bending: 1.0, ..w },
        Laplacian::Cotangent,
        Linearisation::Frozen,
    )
    .unwrap_err();
    assert!(matches!(err, FairingError::NotEdgeManifold { .. }));
    assert!(err.to_string().contains("membrane and angle terms are still defined"));
}

#[test]
fn bad_weights_are_rejected() {
    let mesh = shapes::icosphere(0).unwrap();
    for w in [
        TermWeights { membrane: -1.0, bending: 0.0, angle: 0.0 },
        TermWeights { membrane: f64::NAN, bending: 0.0, angle: 0.0 },
        TermWeights { membrane: 0.0, bending: 0.0, angle: 0.0 },
    ] {
        assert!(matches!(
            gradient(&mesh, &w, Laplacian::Uniform, Linearisation::Frozen),
            Err(FairingError::InvalidParameter { .. })
        ));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]
    #[test]
    fn gradient_matches_fd_on_random_meshes(
        seed in 0u64..10_000,
        wm in 0.0f64..2.0, wb in 0.0f64..2.0, wa in 0.01f64..2.0,
        cot in any::<bool>(), open in any::<bool>(),
    ) {
        let mesh = jittered(seed, open);
        let lap = if cot { Laplacian::Cotangent } else { Laplacian::Uniform };
        let err = fd_error(&mesh, &TermWeights { membrane: wm, bending: wb, angle: wa }, lap);
        prop_assert!(err < 1e-6, "relative error {err:e}");
    }
}
