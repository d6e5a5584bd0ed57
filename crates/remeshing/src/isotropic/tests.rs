use meridian_mesh_core::geometry::{dihedral_angles, edge_lengths, mean_edge_length};
use meridian_mesh_core::nalgebra::Point3;
use meridian_mesh_core::{MeshError, TriMesh, shapes};
use proptest::prelude::*;

use super::*;

/// Manifold, consistently oriented, same Euler characteristic and boundary count as `input`.
fn assert_valid(input: &TriMesh, out: &TriMesh) {
    let (ti, to) = (input.topology(), out.topology());
    assert!(to.is_manifold(), "not manifold");
    assert!(to.is_consistently_oriented(), "not oriented");
    assert_eq!(to.euler_characteristic(), ti.euler_characteristic());
    assert_eq!(to.boundary_loops().len(), ti.boundary_loops().len());
    assert!(to.unreferenced_vertices().is_empty());
}

#[test]
fn a_sphere_gets_the_target_edge_length_and_good_angles() {
    let s = shapes::icosphere(4).unwrap();
    let out = isotropic_remesh(&s, &IsotropicParams::new(Target::EdgeLength(0.1))).unwrap();
    assert_valid(&s, &out.mesh);
    let mean = mean_edge_length(&out.mesh);
    assert!((mean - 0.1).abs() < 0.1 * 0.1, "mean edge {mean}");
    let lengths = edge_lengths(&out.mesh);
    let within = lengths.iter().filter(|&&l| (0.08..=0.1334).contains(&l)).count();
    assert!(within as f64 > 0.9 * lengths.len() as f64, "{within} of {}", lengths.len());
    // Every vertex lies on the input; the input's flat facets sit within the sagitta of the
    // unit sphere.
    for p in out.mesh.positions() {
        assert!((p.coords.norm() - 1.0).abs() < 2e-3);
    }
    let r = out.quality.expect("measured");
    assert!(r.min_angle > 20.0, "min angle {}", r.min_angle);
    assert_eq!(r.share_below_10, 0.0);
    // The vertices sit on the input, the faces between them cut chords: the face-centroid
    // samples of the mean see that (about L²/8 = 1.25e-3 deep for L = 0.1 on the unit sphere).
    assert!(r.hausdorff < 0.01 && r.mean_distance > 1e-4 && r.mean_distance < 2e-3, "{r:?}");
}

#[test]
fn a_face_target_converts_through_the_area() {
    let s = shapes::icosphere(3).unwrap();
    let out = isotropic_remesh(&s, &IsotropicParams::new(Target::Faces(2000))).unwrap();
    assert_valid(&s, &out.mesh);
    let n = out.mesh.n_faces() as f64;
    assert!((n - 2000.0).abs() < 0.25 * 2000.0, "{n} faces");
}

#[test]
fn cube_creases_and_corners_are_kept() {
    let c = shapes::bevelled_cube(8, 1).unwrap();
    let out = isotropic_remesh(&c, &IsotropicParams::new(Target::EdgeLength(0.06))).unwrap();
    assert_valid(&c, &out.mesh);
    assert_eq!(out.feature_edges, 24 * 7);
    // The volume of the bevelled solid survives (creases cut would lose it).
    let v = meridian_mesh_core::geometry::signed_volume(&out.mesh);
    let c8: f64 = 1.0 / 8.0;
    let exact = 1.0 - 6.0 * c8 * c8 + 6.0 * c8.powi(3);
    assert!((v - exact).abs() < 2e-3 * exact, "volume {v} vs {exact}");
    // Every corner of the input (a vertex on three creases) is still a vertex: the 24 corners
    // (±½, ±(½ − c), ±(½ − c)) and their permutations.
    let has = |p: Point3<f64>| out.mesh.positions().iter().any(|q| (q - p).norm() < 1e-9);
    let (h, k) = (0.5, 0.5 - c8);
    let mut corners = 0;
    for axis in 0..3 {
        for signs in 0..8 {
            let s = |b: u32| if signs >> b & 1 == 1 { -1.0 } else { 1.0 };
            let mut p = [s(1) * k, s(2) * k, s(2) * k];
            p[axis] = s(0) * h;
            p[(axis + 1) % 3] = s(1) * k;
            corners += usize::from(has(Point3::from(p)));
        }
    }
    assert_eq!(corners, 24);
    // The creases remain as chains of output edges: the output's sharp edges have the input's
    // total crease length (crease vertices only split, slide along and project onto their line).
    let crease_length = |m: &TriMesh| {
        let d = dihedral_angles(m);
        let l = edge_lengths(m);
        d.iter()
            .zip(&l)
            .filter(|(d, _)| d.is_some_and(|d| d.abs() > 0.5))
            .map(|(_, l)| l)
            .sum::<f64>()
    };
    let (before, after) = (crease_length(&c), crease_length(&out.mesh));
    assert!((before - after).abs() < 1e-9 * before, "crease length {before} → {after}");
    let q = out.quality.expect("measured");
    assert!(q.hausdorff < 0.01, "{q:?}");
}

#[test]
fn an_open_cylinder_keeps_its_two_rims() {
    let c = shapes::cylinder(1.0, 2.0, 48, 4).unwrap();
    let out = isotropic_remesh(&c, &IsotropicParams::new(Target::EdgeLength(0.12))).unwrap();
    assert_valid(&c, &out.mesh);
    for p in out.mesh.positions() {
        assert!(p.z.abs() <= 1.0 + 1e-12);
        assert!((p.x.hypot(p.y) - 1.0).abs() < 3e-3);
    }
    // Rim vertices stay on the rims.
    let rim = out.mesh.topology().boundary_loops();
    for l in rim {
        let z0 = out.mesh.positions()[l.vertices[0] as usize].z;
        assert!(
            l.vertices.iter().all(|&v| (out.mesh.positions()[v as usize].z - z0).abs() < 1e-12)
        );
    }
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let t = shapes::torus(1.0, 0.35, 40, 16).unwrap();
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| isotropic_remesh(&t, &IsotropicParams::new(Target::EdgeLength(0.09))))
            .unwrap()
            .mesh
    };
    assert_eq!(run(1), run(3));
}

#[test]
fn bad_parameters_and_input_are_typed_errors() {
    let s = shapes::icosphere(1).unwrap();
    for l in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let r = isotropic_remesh(&s, &IsotropicParams::new(Target::EdgeLength(l)));
        assert!(matches!(r, Err(RemeshError::InvalidParameter { name: "edge_length", .. })));
    }
    let r = isotropic_remesh(&s, &IsotropicParams::new(Target::Faces(0)));
    assert!(matches!(r, Err(RemeshError::InvalidParameter { name: "faces", .. })));
    let mut p = IsotropicParams::new(Target::EdgeLength(0.3));
    p.iterations = 0;
    assert!(matches!(isotropic_remesh(&s, &p), Err(RemeshError::InvalidParameter { .. })));
    p.iterations = 1;
    p.feature_angle = Some(f64::NAN);
    assert!(matches!(isotropic_remesh(&s, &p), Err(RemeshError::InvalidParameter { .. })));
    // A length that would need more faces than memory holds is refused before allocating.
    let r = isotropic_remesh(&s, &IsotropicParams::new(Target::EdgeLength(1e-12)));
    assert!(matches!(r, Err(RemeshError::Mesh(MeshError::OutOfMemory { .. }))), "{r:?}");
    // Three faces on one edge; two faces sharing only a vertex; a flipped face.
    let p3 = |x, y, z| meridian_mesh_core::nalgebra::Point3::new(x, y, z);
    let fin = TriMesh::new(
        vec![p3(0., 0., 0.), p3(1., 0., 0.), p3(0., 1., 0.), p3(0., -1., 0.), p3(0., 0., 1.)],
        vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]],
    )
    .unwrap();
    let r = isotropic_remesh(&fin, &IsotropicParams::new(Target::EdgeLength(0.3)));
    assert!(matches!(r, Err(RemeshError::Mesh(MeshError::NotEdgeManifold { .. }))), "{r:?}");
    let bow = TriMesh::new(
        vec![p3(0., 0., 0.), p3(1., 0., 0.), p3(0., 1., 0.), p3(-1., 0., 0.), p3(0., -1., 0.)],
        vec![[0, 1, 2], [0, 3, 4]],
    )
    .unwrap();
    let r = isotropic_remesh(&bow, &IsotropicParams::new(Target::EdgeLength(0.3)));
    assert!(matches!(r, Err(RemeshError::NonManifoldVertices { count: 1, first: 0 })), "{r:?}");
    let flipped = TriMesh::new(
        vec![p3(0., 0., 0.), p3(1., 0., 0.), p3(0., 1., 0.), p3(1., 1., 0.)],
        vec![[0, 1, 2], [1, 2, 3]],
    )
    .unwrap();
    let r = isotropic_remesh(&flipped, &IsotropicParams::new(Target::EdgeLength(0.3)));
    assert!(matches!(r, Err(RemeshError::Mesh(MeshError::InconsistentOrientation { .. }))));
    // A mesh whose faces all have zero area.
    let flat = TriMesh::new(vec![p3(0., 0., 0.), p3(1., 0., 0.), p3(2., 0., 0.)], vec![[0, 1, 2]])
        .unwrap();
    let r = isotropic_remesh(&flat, &IsotropicParams::new(Target::EdgeLength(0.3)));
    assert!(matches!(r, Err(RemeshError::Mesh(MeshError::Empty { .. }))));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]
    /// Any target between a quarter and twice the input's edge length, on closed and open
    /// surfaces, with or without features, gives a valid mesh of the same topology.
    #[test]
    fn every_output_is_manifold_and_oriented(
        scale in 0.25f64..2.0,
        shape in 0usize..4,
        features in proptest::bool::ANY,
        iterations in 1usize..4,
    ) {
        let m = match shape {
            0 => shapes::icosphere(2).unwrap(),
            1 => shapes::torus(1.0, 0.4, 24, 10).unwrap(),
            2 => shapes::cylinder(0.5, 1.0, 20, 4).unwrap(),
            _ => shapes::bevelled_cube(4, 1).unwrap(),
        };
        let mut p = IsotropicParams::new(Target::EdgeLength(scale * mean_edge_length(&m)));
        p.iterations = iterations;
        p.feature_angle = features.then_some(30.0);
        let out = isotropic_remesh(&m, &p).unwrap();
        assert_valid(&m, &out.mesh);
    }
}
