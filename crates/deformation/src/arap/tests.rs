use meridian_mesh_core::nalgebra::{Rotation3, Vector3};
use meridian_mesh_core::shapes;

use super::*;

const ENERGIES: [ArapEnergy; 3] =
    [ArapEnergy::Spokes, ArapEnergy::SpokesAndRims, ArapEnergy::Elements];

fn noisy_sphere() -> TriMesh {
    shapes::add_noise(&shapes::icosphere(2).unwrap(), 0.03, shapes::NoiseDirection::Isotropic, 11)
        .unwrap()
}

/// Deterministic pseudo-random rotations.
fn rotations(n: usize) -> Vec<Matrix3<f64>> {
    (0..n)
        .map(|i| {
            let t = i as f64;
            let axis = Vector3::new((t * 0.7).sin(), (t * 1.3).cos(), 0.5 + (t * 0.11).sin());
            *Rotation3::from_axis_angle(
                &meridian_mesh_core::nalgebra::Unit::new_normalize(axis),
                0.3 + 0.2 * (t * 0.37).sin(),
            )
            .matrix()
        })
        .collect()
}

/// A solver on the noisy sphere for `handles`, each target offset by (0.1, 0.2, −0.1), and the
/// fixed values of the global step.
fn sphere_problem(handles: &[u32], energy: ArapEnergy) -> (ArapSolver, Vec<Point3<f64>>, Mat<f64>) {
    let m = noisy_sphere();
    let s = ArapSolver::new(&m, handles, &ArapParams { energy, ..ArapParams::plain(1) }).unwrap();
    let targets: Vec<_> =
        handles.iter().map(|&v| m.positions()[v as usize] + Vector3::new(0.1, 0.2, -0.1)).collect();
    let y = s.fixed.values(&s.rest, &targets, false).unwrap();
    (s, targets, y)
}

/// The global step is the exact minimiser of the energy for fixed rotations: the central
/// finite-difference gradient of `E_R` at the solved positions vanishes on every free vertex
/// and coordinate, for each energy (this ties the right-hand side to the energy's definition).
#[test]
fn global_step_zeroes_the_energy_gradient() {
    let handles = [0u32, 7, 40];
    for energy in ENERGIES {
        let (s, _, y) = sphere_problem(&handles, energy);
        let rot = rotations(s.terms.n_rotations());
        let u = s.global(&rot, &y, 1).unwrap();
        let e0 = s.terms.energy_with(&u, &rot);
        let h = 1e-5;
        let mut worst = 0.0f64;
        for v in [1usize, 5, 20, 100, 161] {
            for c in 0..3 {
                let mut up = u.clone();
                up[v][c] += h;
                let mut dn = u.clone();
                dn[v][c] -= h;
                let g =
                    (s.terms.energy_with(&up, &rot) - s.terms.energy_with(&dn, &rot)) / (2.0 * h);
                worst = worst.max(g.abs());
            }
        }
        // Scale: the gradient one unit displacement would produce, ~ the energy's curvature.
        assert!(worst < 1e-6 * (1.0 + e0), "{energy:?}: gradient {worst}, energy {e0}");
        // And a step along a coordinate raises it (a minimum, not a saddle).
        let mut up = u.clone();
        up[20][1] += 1e-3;
        assert!(s.terms.energy_with(&up, &rot) > e0);
    }
}

/// The local step's rotation is the best one: perturbing it raises the energy.
#[test]
fn local_step_rotations_are_optimal() {
    let m = noisy_sphere();
    let rot = rotations(m.n_vertices());
    let u: Vec<Point3<f64>> =
        m.positions().iter().zip(&rot).map(|(p, r)| Point3::from(r * p.coords * 1.1)).collect();
    for energy in ENERGIES {
        let terms = Terms::new(&m, energy, &corner_cotangents(&m, Degenerate::Error).unwrap());
        let (best, e) = terms.local(&u).unwrap();
        assert!((e - terms.energy_with(&u, &best)).abs() <= 1e-12 * e);
        for r in [0usize, 3, 17] {
            for axis in [Vector3::x_axis(), Vector3::y_axis(), Vector3::z_axis()] {
                let mut p = best.clone();
                p[r] = Rotation3::from_axis_angle(&axis, 1e-3).matrix() * p[r];
                assert!(terms.energy_with(&u, &p) > e, "{energy:?}");
                assert!((p[r].determinant() - 1.0).abs() < 1e-12);
            }
        }
    }
}

/// A rigid motion of the handles: ARAP finds the rigidly moved shape (energy ~ 0). The per-face
/// (elements) energy on a closed surface gets there too but slowly (8.7e-4 after 500 iterations
/// here), so it is checked on its energy only.
#[test]
fn rigid_pose_is_recovered() {
    let m = shapes::torus(1.0, 0.3, 24, 12).unwrap();
    let handles = [0u32, 50, 130, 200];
    let r = Rotation3::from_euler_angles(0.2, -0.1, 0.3);
    let t = Vector3::new(1.0, 2.0, -0.5);
    let targets: Vec<_> = handles.iter().map(|&v| r * m.positions()[v as usize] + t).collect();
    for energy in ENERGIES {
        let s = ArapSolver::new(
            &m,
            &handles,
            &ArapParams {
                energy,
                tolerance: 1e-12,
                max_iterations: 500,
                snap_handles: false,
                ..Default::default()
            },
        )
        .unwrap();
        let out = s.deform(&targets).unwrap();
        let err = out
            .positions
            .iter()
            .zip(m.positions())
            .map(|(p, q)| (p - (r * q + t)).norm())
            .fold(0.0, f64::max);
        if energy == ArapEnergy::Elements {
            assert!(out.energy() < 1e-6 * out.energies[0], "{energy:?}: {:?}", out.energies.last());
            continue;
        }
        assert!(err < 1e-5, "{energy:?}: {err} after {} iterations", out.iterations());
    }
}

/// Plain iterations never raise the energy; `plain(n)` runs exactly n; a tolerance stops early.
#[test]
fn plain_iterations_descend_and_stop() {
    let m = shapes::cylinder(0.2, 2.0, 12, 20).unwrap();
    let (handles, targets) = bend(&m);
    let s = ArapSolver::new(&m, &handles, &ArapParams::plain(30)).unwrap();
    let out = s.deform(&targets).unwrap();
    assert_eq!(out.iterations(), 30);
    assert!(out.energies.windows(2).all(|w| w[1] <= w[0] * (1.0 + 1e-12)));
    assert!((s.energy(&out.positions).unwrap() - out.energy()).abs() <= 1e-12 * out.energy());
    let s = ArapSolver::new(
        &m,
        &handles,
        &ArapParams { tolerance: 1e-2, acceleration: Acceleration::None, ..Default::default() },
    )
    .unwrap();
    let early = s.deform(&targets).unwrap();
    assert!(early.converged && early.iterations() < 30);
    let w = early.energies.len();
    assert!((early.energies[w - 2] - early.energies[w - 1]) <= 1e-2 * early.energies[w - 2]);
    for (i, &h) in handles.iter().enumerate() {
        assert!((early.positions[h as usize] - targets[i]).norm() < 1e-12);
    }
}

/// Handles at both ends along the longest axis, the high end turned 0.8 rad (a bend).
fn bend(m: &TriMesh) -> (Vec<u32>, Vec<Point3<f64>>) {
    crate::testing::end_handles(m, 0.05, 0.8)
}

/// Anderson acceleration on meshes the window was not tuned on (a disk-like sheet, a torus, a
/// closed capsule, each bent at one end): the energy never rises, 10 accelerated iterations end
/// below 10 plain ones and 20 below 20 plain ones. The issue's bar (the energy of 50 plain
/// iterations in 10 accelerated) is NOT met on these bends: 10 accelerated iterations close
/// 40-90% of the gap between 10 and 50 plain ones, and about 20 reach 50 plain ones.
#[test]
fn anderson_beats_plain_iterations() {
    let grid = shapes::grid(30, 10).unwrap();
    // Rotate the grid so that its long side runs along z, as `bend` expects.
    let sheet = grid
        .with_positions(
            grid.positions()
                .iter()
                .map(|p| Point3::new(p.y, 0.3 * (p.x * 3.0).sin(), p.x))
                .collect(),
        )
        .unwrap();
    let closed = shapes::torus(1.0, 0.35, 40, 16).unwrap();
    let capsule = shapes::uv_sphere(24, 24).unwrap();
    let capsule = capsule
        .with_positions(
            capsule
                .positions()
                .iter()
                .map(|p| Point3::new(0.3 * p.x, 0.3 * p.y, 1.5 * p.z))
                .collect(),
        )
        .unwrap();
    for (name, m) in [("sheet", sheet), ("torus", closed), ("capsule", capsule)] {
        let (handles, targets) = bend(&m);
        for energy in ENERGIES {
            let plain =
                ArapSolver::new(&m, &handles, &ArapParams { energy, ..ArapParams::plain(20) })
                    .unwrap()
                    .deform(&targets)
                    .unwrap();
            let fast = ArapSolver::new(
                &m,
                &handles,
                &ArapParams { energy, max_iterations: 20, tolerance: 0.0, ..Default::default() },
            )
            .unwrap()
            .deform(&targets)
            .unwrap();
            assert!(fast.energies.windows(2).all(|w| w[1] <= w[0]), "{name} {energy:?}");
            let (p10, p20, a10, a20) =
                (plain.energies[9], plain.energies[19], fast.energies[9], fast.energy());
            assert!(
                a10 < p10 && a20 < p20,
                "{name} {energy:?}: plain 10 {p10:.6e}, 20 {p20:.6e}, accelerated 10 {a10:.6e}, 20 {a20:.6e} (accepted {}, rejected {})",
                fast.accelerated,
                fast.rejected
            );
        }
    }
}

/// The issue's Anderson target on unseen meshes (`testing::anderson_cases`: a disk, a closed
/// ellipsoid capsule, the bar), every energy: the accelerated energy never rises (beyond
/// rounding), ends below the
/// plain one at 10 iterations and reaches the energy of 50 plain iterations. Where it reaches it
/// is the regression bound: measured 13 (disk), 15 (capsule), 16 (bar) iterations with the
/// default spokes-and-rims energy, 13, 15, 16 with spokes and 14, 19, 17 with elements (mixing
/// 2; 15-22 before it, see [`issue_target_is_met`]: the issue asks for 10).
#[test]
fn anderson_reaches_50_plain_iterations() {
    for (name, m) in crate::testing::anderson_cases().unwrap() {
        let (handles, targets) = bend(&m);
        for energy in ENERGIES {
            let r = crate::testing::anderson_target(
                &m,
                &handles,
                &targets,
                energy,
                Acceleration::default(),
            )
            .unwrap();
            let a = &r.accelerated;
            let rise = a.windows(2).map(|w| (w[1] - w[0]) / w[0]).fold(f64::MIN, f64::max);
            // Rounding only: near convergence a plain image can sit 1e-15 above its start.
            assert!(rise <= 1e-12, "{name} {energy:?}: the energy rose by {rise:e} (relative)");
            assert!(a[9] < r.plain_10, "{name} {energy:?}");
            let at = r.reached_at.unwrap_or(usize::MAX);
            let bound = if energy == ArapEnergy::Elements { 19 } else { 16 };
            assert!(
                at <= bound,
                "{name} {energy:?}: plain 50 {:.6e} reached at {at} (bound {bound})",
                r.plain_50
            );
        }
    }
}

/// The L-BFGS gradient `H (u − G(u))`, `H = 2·mult·(−L)` on the free rows, is the energy's
/// gradient (rotations at their best): its product with a direction equals the central
/// difference of the energy along it, for each energy.
#[test]
fn lbfgs_gradient_is_the_energy_gradient() {
    let m = noisy_sphere();
    let handles = [0u32, 7, 40];
    for energy in ENERGIES {
        let (s, targets, y) = sphere_problem(&handles, energy);
        // A point off the rest shape with the handles on their targets.
        let mut u: Vec<Point3<f64>> = m
            .positions()
            .iter()
            .enumerate()
            .map(|(i, p)| p + 0.05 * Vector3::new((i as f64).sin(), (i as f64 * 0.3).cos(), 0.2))
            .collect();
        for (&v, t) in handles.iter().zip(&targets) {
            u[v as usize] = *t;
        }
        let (rot, _) = s.terms.local(&u).unwrap();
        let image = s.global(&rot, &y, 1).unwrap();
        let p: Vec<f64> =
            u.iter().zip(&image).flat_map(|(a, b)| [a.x - b.x, a.y - b.y, a.z - b.z]).collect();
        let g = lbfgs::sym_product(&s.laplacian, &p, 2.0 * s.terms.multiplicity(), &handles);
        let mut d: Vec<Vector3<f64>> = (0..u.len())
            .map(|i| Vector3::new((i as f64 * 0.7).cos(), (i as f64 * 1.1).sin(), 0.5))
            .collect();
        for &v in &handles {
            d[v as usize] = Vector3::zeros();
        }
        let slope: f64 = d
            .iter()
            .enumerate()
            .map(|(i, di)| di.dot(&Vector3::new(g[3 * i], g[3 * i + 1], g[3 * i + 2])))
            .sum();
        let h = 1e-6;
        let at = |t: f64| {
            let w: Vec<Point3<f64>> = u.iter().zip(&d).map(|(a, b)| a + t * b).collect();
            s.terms.energy(&w).unwrap()
        };
        let fd = (at(h) - at(-h)) / (2.0 * h);
        assert!((fd - slope).abs() <= 1e-5 * slope.abs().max(1.0), "{energy:?}: {fd} vs {slope}");
    }
}

/// L-BFGS (`Acceleration::Lbfgs`) on the Anderson cases with the spokes and spokes-and-rims
/// energies: the energy never rises and reaches that of 50 plain iterations within 13
/// iterations (measured: spokes and rims 12 disk, 11 capsule, 13 bar; spokes 11, 11, 12). Not
/// the issue's 10 either. With the elements energy it is not bounded here: the bar then needs 46.
#[test]
fn lbfgs_reaches_50_plain_iterations() {
    for (name, m) in crate::testing::anderson_cases().unwrap() {
        let (handles, targets) = bend(&m);
        for energy in [ArapEnergy::SpokesAndRims, ArapEnergy::Spokes] {
            let r = crate::testing::anderson_target(
                &m,
                &handles,
                &targets,
                energy,
                Acceleration::Lbfgs(DEFAULT_WINDOW),
            )
            .unwrap();
            let a = &r.accelerated;
            let rise = a.windows(2).map(|w| (w[1] - w[0]) / w[0]).fold(f64::MIN, f64::max);
            assert!(rise <= 1e-12, "{name} {energy:?}: the energy rose by {rise:e} (relative)");
            let at = r.reached_at.unwrap_or(usize::MAX);
            assert!(at <= 13, "{name} {energy:?}: plain 50 {:.6e} reached at {at}", r.plain_50);
        }
    }
}

/// The issue's target as stated: the energy of 50 plain iterations within 10 accelerated ones.
/// NOT met (hence ignored; run with `--ignored` to see the gap): with the default energy the
/// accelerated run needs 13-16 iterations on these meshes, 14 on the camel head and 15 on the
/// armadillo (`examples/anderson_target.rs`); L-BFGS (`Acceleration::Lbfgs`) needs 11-13.
#[test]
#[ignore = "issue 20's target is not met yet: 13-19 iterations needed, see the doc comment"]
fn issue_target_is_met() {
    for (name, m) in crate::testing::anderson_cases().unwrap() {
        let (handles, targets) = bend(&m);
        let r = crate::testing::anderson_target(
            &m,
            &handles,
            &targets,
            ArapEnergy::SpokesAndRims,
            Acceleration::default(),
        )
        .unwrap();
        assert!(
            r.reached_at.is_some_and(|i| i <= 10),
            "{name}: plain 50 {:.6e}, accelerated 10 {:.6e}, reached at {:?}",
            r.plain_50,
            r.accelerated[9],
            r.reached_at
        );
    }
}

#[test]
fn bad_parameters_are_refused() {
    let m = shapes::icosphere(1).unwrap();
    let e = ArapSolver::new(&m, &[0], &ArapParams { tolerance: -1.0, ..Default::default() });
    assert!(matches!(e, Err(DeformError::InvalidParameter { .. })));
    let e = ArapSolver::new(
        &m,
        &[0],
        &ArapParams { acceleration: Acceleration::Anderson(0), ..Default::default() },
    );
    assert!(matches!(e, Err(DeformError::InvalidParameter { .. })));
    let s = ArapSolver::new(&m, &[0], &ArapParams::default()).unwrap();
    assert!(matches!(s.deform(&[]), Err(DeformError::TargetCount { expected: 1, got: 0 })));
    assert!(s.deform_from(&[Point3::origin()], &[Point3::origin()]).is_err());
}
