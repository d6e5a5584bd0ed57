use proptest::prelude::*;

use super::*;
use crate::geometry::{signed_volume, total_area};
use crate::subdivide::midpoint;

#[test]
fn closed_shapes_face_outward() {
    for m in [
        icosphere(1).unwrap(),
        uv_sphere(10, 6).unwrap(),
        cube().unwrap(),
        torus(1.0, 0.3, 12, 6).unwrap(),
        double_torus(8, 1, 0.3).unwrap(),
        bevelled_cube(6, 1).unwrap(),
        bracket(1).unwrap(),
    ] {
        assert!(signed_volume(&m) > 0.0);
        assert!(m.topology().is_closed());
    }
}

#[test]
fn bevelled_cube_volume_and_creases() {
    for (n, k) in [(4u32, 1u32), (8, 1), (8, 3), (12, 2)] {
        let m = bevelled_cube(n, k).unwrap();
        assert_eq!(m.topology().euler_characteristic(), 2);
        assert_eq!(m.n_faces(), 12 * (n * n) as usize);
        let c = f64::from(k) / f64::from(n);
        let v = 1.0 - 6.0 * c * c + 6.0 * c.powi(3);
        assert!((signed_volume(&m) - v).abs() < 1e-12, "n {n} bevel {k}");
        // 45° creases around each face square, 60° ones where three strips meet; the rest flat.
        let d: Vec<f64> = crate::geometry::dihedral_angles(&m).into_iter().flatten().collect();
        let near = |deg: f64| d.iter().filter(|t| (t.to_degrees() - deg).abs() < 1e-6).count();
        assert_eq!(near(45.0), 24 * (n - 2 * k) as usize);
        assert_eq!(near(60.0), 24 * k as usize);
        assert_eq!(near(0.0), d.len() - 24 * (n - k) as usize);
    }
}

#[test]
fn bracket_volume_and_creases() {
    for rings in [1, 2, 4] {
        let b = bracket(rings).unwrap();
        let t = b.topology();
        assert!(t.is_closed() && t.is_edge_manifold());
        assert_eq!(t.genus(), Some(2));
        let v = 21.0 - 4.0 * 2f64.sqrt() * 0.09;
        assert!((signed_volume(&b) - v).abs() < 1e-9, "rings {rings}");
        // Every edge is flat, a 90° crease (convex, or concave inside the L) or a 45° bend of
        // a hole wall (8 per hole).
        let d: Vec<f64> = crate::geometry::dihedral_angles(&b).into_iter().flatten().collect();
        let near = |deg: f64| d.iter().filter(|t| (t.to_degrees() - deg).abs() < 1e-6).count();
        assert_eq!(near(-45.0), 16);
        assert_eq!(near(0.0) + near(90.0) + near(-90.0) + near(-45.0), d.len());
    }
}

#[test]
fn planar_shapes_face_up() {
    for m in [grid(3, 2).unwrap(), disk(1.0, 2, 9).unwrap(), pants(8, 1, 0.0).unwrap()] {
        let n = crate::geometry::face_normals(&m);
        assert!(n.iter().all(|n| (n.z - 1.0).abs() < 1e-12));
    }
}

#[test]
fn pants_loops() {
    let p = pants(16, 2, 0.0).unwrap();
    let mut lens: Vec<usize> =
        p.topology().boundary_loops().iter().map(|l| l.vertices.len()).collect();
    lens.sort_unstable();
    // Two holes of 16 vertices; the outer rectangle: 2·16 − 2·(16/4 + 1) + 2 shared corners.
    assert_eq!(lens, vec![16, 16, 2 * 16 - (16 / 4 + 1) - (16 / 4 + 1) + 2]);
    assert!(total_area(&p) < 2.0);
}

#[test]
fn bad_arguments_are_errors() {
    assert!(uv_sphere(2, 5).is_err());
    assert!(cylinder(-1.0, 1.0, 8, 1).is_err());
    assert!(grid(0, 3).is_err());
    assert!(disk(1.0, 0, 8).is_err());
    assert!(pants(12, 1, 0.0).is_err());
    assert!(pants(16, 1, f64::NAN).is_err());
    assert!(double_torus(16, 1, 0.0).is_err());
    assert!(bevelled_cube(5, 1).is_err());
    assert!(bevelled_cube(8, 0).is_err());
    assert!(bevelled_cube(8, 4).is_err());
    assert!(bracket(0).is_err());
    let s = icosphere(0).unwrap();
    assert!(add_noise(&s, -1.0, NoiseDirection::Isotropic, 0).is_err());
    assert!(add_noise(&s, f64::INFINITY, NoiseDirection::Isotropic, 0).is_err());
}

#[test]
fn noise_is_seeded_and_scaled() {
    let s = icosphere(3).unwrap();
    let a = add_noise(&s, 0.01, NoiseDirection::AlongNormals, 1).unwrap();
    let b = add_noise(&s, 0.01, NoiseDirection::AlongNormals, 2).unwrap();
    assert_ne!(a.positions(), b.positions());
    // Along normals on the unit sphere: the radius changes, the direction does not.
    let d: Vec<f64> = a.positions().iter().map(|p| p.coords.norm() - 1.0).collect();
    let rms = (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt();
    assert!((rms - 0.01).abs() < 0.002, "{rms}");
    let worst = a
        .positions()
        .iter()
        .zip(s.positions())
        .map(|(p, q)| 1.0 - p.coords.normalize().dot(&q.coords))
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "{worst}");
    let iso = add_noise(&s, 0.01, NoiseDirection::Isotropic, 1).unwrap();
    let d2: f64 =
        iso.positions().iter().zip(s.positions()).map(|(p, q)| (p - q).norm_squared()).sum();
    let rms3 = (d2 / (3.0 * s.n_vertices() as f64)).sqrt();
    assert!((rms3 - 0.01).abs() < 0.002, "{rms3}");
    assert!(std::ptr::eq(iso.edges(), s.edges()));
}

#[test]
fn subdivision_counts_and_geometry() {
    let t = torus(1.0, 0.3, 8, 6).unwrap();
    let s = midpoint(&t).unwrap();
    assert_eq!(s.n_vertices(), t.n_vertices() + t.edges().len());
    assert_eq!(s.edges().len(), 2 * t.edges().len() + 3 * t.n_faces());
    assert!((total_area(&s) - total_area(&t)).abs() < 1e-12);
    assert!(s.topology().is_consistently_oriented());
    let p = crate::subdivide::midpoint_n(&pants(8, 1, 0.0).unwrap(), 2).unwrap();
    assert_eq!(p.topology().boundary_loops().len(), 3);
    assert_eq!(p.topology().euler_characteristic(), -1);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    #[test]
    fn subdivision_keeps_chi_and_quadruples_faces(which in 0usize..6, levels in 1u32..3) {
        let m = match which {
            0 => icosphere(0).unwrap(),
            1 => torus(1.0, 0.3, 6, 4).unwrap(),
            2 => double_torus(8, 1, 0.2).unwrap(),
            3 => pants(8, 1, 0.1).unwrap(),
            4 => cylinder(1.0, 1.0, 5, 2).unwrap(),
            _ => disk(1.0, 2, 5).unwrap(),
        };
        let s = crate::subdivide::midpoint_n(&m, levels).unwrap();
        prop_assert_eq!(s.n_faces(), m.n_faces() * 4usize.pow(levels));
        prop_assert_eq!(s.topology().euler_characteristic(), m.topology().euler_characteristic());
        prop_assert_eq!(s.topology().genus(), m.topology().genus());
        prop_assert_eq!(s.topology().boundary_loops().len(), m.topology().boundary_loops().len());
        prop_assert!((signed_volume(&s) - signed_volume(&m)).abs() < 1e-9 * (1.0 + signed_volume(&m).abs()) || !m.topology().is_closed());
    }
}

#[test]
fn loop_subdivision_converges_towards_a_smooth_surface() {
    use crate::subdivide::loop_subdivide;
    // A regular (valence-6) flat grid stays flat; a sphere stays closed and shrinks a little.
    let g = grid(4, 4).unwrap();
    let lg = loop_subdivide(&g).unwrap();
    assert!(lg.positions().iter().all(|p| p.z == 0.0));
    assert_eq!(lg.topology().euler_characteristic(), 1);
    // Boundary corners of the grid move along the boundary rule but the square stays inside.
    assert!(
        lg.positions().iter().all(|p| (0.0..=1.0).contains(&p.x) && (0.0..=1.0).contains(&p.y))
    );
    let s = icosphere(2).unwrap();
    let mut l = s.clone();
    for _ in 0..2 {
        l = loop_subdivide(&l).unwrap();
    }
    let r: Vec<f64> = l.positions().iter().map(|p| p.coords.norm()).collect();
    let (lo, hi) = r.iter().fold((f64::MAX, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(lo > 0.97 && hi <= 1.0 + 1e-12 && hi - lo < 0.01, "{lo} {hi}");
    assert!(l.topology().is_consistently_oriented() && signed_volume(&l) > 0.0);
    // The torus keeps its genus.
    let t = loop_subdivide(&torus(1.0, 0.3, 8, 6).unwrap()).unwrap();
    assert_eq!(t.topology().genus(), Some(1));
}
