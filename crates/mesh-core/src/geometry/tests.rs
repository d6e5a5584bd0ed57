use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{Isometry3, Matrix4, Point3, Similarity3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

use super::*;
use crate::{TriMesh, shapes};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

#[test]
fn closed_forms() {
    // Icosphere area and volume converge to 4π and 4π/3 (inscribed: slightly below).
    let s = shapes::icosphere(5).unwrap();
    let a = total_area(&s);
    assert!(a < 4.0 * PI && close(a, 4.0 * PI, 2e-3), "{a}");
    let v = signed_volume(&s);
    assert!(v < 4.0 * PI / 3.0 && close(v, 4.0 * PI / 3.0, 3e-3), "{v}");
    // Cube.
    let c = shapes::cube().unwrap();
    assert!(close(signed_volume(&c), 1.0, 1e-15) && close(total_area(&c), 6.0, 1e-15));
    // Torus area 4π²Rr (polygonal: error O(h²)).
    let t = shapes::torus(1.0, 0.25, 256, 128).unwrap();
    assert!(close(total_area(&t), 4.0 * PI * PI * 0.25, 1e-3));
    assert!(close(signed_volume(&t), 2.0 * PI * PI * 0.25 * 0.25, 1e-3));
    // Double torus: plate area (2 − π/8) × thickness, up to the polygonal holes.
    let d = shapes::double_torus(64, 4, 0.1).unwrap();
    assert!(close(signed_volume(&d), 0.1 * (2.0 - PI / 8.0), 2e-3));
    // Cylinder lateral area 2πrh.
    let cy = shapes::cylinder(0.5, 2.0, 256, 3).unwrap();
    assert!(close(total_area(&cy), 2.0 * PI * 0.5 * 2.0, 1e-4));
    // Disk area πr².
    assert!(close(total_area(&shapes::disk(2.0, 8, 512).unwrap()), 4.0 * PI, 1e-4));
    assert!(close(total_area(&shapes::grid(3, 7).unwrap()), 1.0, 1e-14));
}

#[test]
fn normals_of_a_closed_convex_shape_point_outward() {
    for m in [shapes::icosphere(2).unwrap(), shapes::uv_sphere(16, 9).unwrap()] {
        for w in [NormalWeighting::Uniform, NormalWeighting::Area, NormalWeighting::Angle] {
            let n = vertex_normals(&m, w);
            for (p, n) in m.positions().iter().zip(&n) {
                assert!(close(n.norm(), 1.0, 1e-12));
                assert!(p.coords.dot(n) > 0.99, "{w:?}");
            }
        }
    }
}

#[test]
fn normal_weightings_differ_as_libigl() {
    // Corner of the cube: three faces meet at vertex 0; with two triangles on each face the
    // weights differ per scheme, and by symmetry the area and angle sums differ too.
    let c = shapes::cube().unwrap();
    let a = vertex_normals(&c, NormalWeighting::Area)[0];
    let u = vertex_normals(&c, NormalWeighting::Uniform)[0];
    let g = vertex_normals(&c, NormalWeighting::Angle)[0];
    // Angle weights: every face contributes π/2 in total at a cube corner, so the angle normal
    // is the diagonal; vertex 0 is in two triangles of x=−½ and z=−½ and one of y=−½.
    let diag = -Vector3::new(1.0, 1.0, 1.0).normalize();
    assert!((g - diag).norm() < 1e-12);
    // Area: faces [0,2,3],[0,3,1] (−z), [0,1,5],[0,5,4] (−y), [0,4,6],[0,6,2] (−x): each area ½.
    assert!((a - diag).norm() < 1e-12);
    // Uniform: same counts per axis (two each) → diagonal too.
    assert!((u - diag).norm() < 1e-12);
    // A vertex where the weighting matters: a fan with one large and one tiny face.
    let p = vec![
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(0.0, 1.0, 0.0),
        Point3::new(0.0, 0.0, 0.01),
    ];
    let m = TriMesh::new(p, vec![[0, 1, 2], [0, 3, 1]]).unwrap();
    let area = vertex_normals(&m, NormalWeighting::Area)[0];
    let unif = vertex_normals(&m, NormalWeighting::Uniform)[0];
    let expect_u = (Vector3::z() + Vector3::new(0.0, 1.0, 0.0)).normalize();
    assert!((unif - expect_u).norm() < 1e-12);
    let expect_a = (Vector3::z() * 0.5 + Vector3::y() * 0.005).normalize();
    assert!((area - expect_a).norm() < 1e-12);
}

#[test]
fn zero_area_and_unreferenced_get_nothing() {
    let p = vec![
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(0.0, 1.0, 0.0),
        Point3::new(2.0, 0.0, 0.0),
        Point3::new(5.0, 5.0, 5.0),
    ];
    let m = TriMesh::new(p, vec![[0, 1, 2], [0, 1, 3]]).unwrap();
    for w in [NormalWeighting::Uniform, NormalWeighting::Area, NormalWeighting::Angle] {
        let n = vertex_normals(&m, w);
        assert_eq!(n[0], Vector3::z());
        assert_eq!(n[3], Vector3::zeros());
        assert_eq!(n[4], Vector3::zeros());
    }
    assert_eq!(face_normals(&m)[1], Vector3::zeros());
}

#[test]
fn angles_lengths_dihedrals() {
    let s = shapes::icosphere(2).unwrap();
    let angles = corner_angles(&s);
    // Gauss–Bonnet: Σ (2π − Σθ) = 2πχ.
    let total: f64 = angles.iter().flatten().sum();
    assert!(close(2.0 * PI * s.n_vertices() as f64 - total, 4.0 * PI, 1e-12));
    let l = corner_edge_lengths(&s);
    let e = edge_lengths(&s);
    for (f, fe) in s.edges().face_edges().iter().enumerate() {
        for k in 0..3 {
            assert_eq!(l[f][k], e[fe[k] as usize]);
        }
        // Law of cosines at corner 0.
        let (a, b, c) = (l[f][0], l[f][1], l[f][2]);
        assert!(close(a * a, b * b + c * c - 2.0 * b * c * angles[f][0].cos(), 1e-12));
    }
    // Convex shape: every dihedral positive; cube creases π/2 and flat diagonals 0.
    assert!(dihedral_angles(&s).iter().all(|d| d.is_some_and(|d| d > 0.0)));
    let c = shapes::cube().unwrap();
    let d = dihedral_angles(&c);
    assert_eq!(d.iter().flatten().filter(|t| t.abs() < 1e-12).count(), 6);
    assert_eq!(d.iter().flatten().filter(|t| (**t - FRAC_PI_2).abs() < 1e-12).count(), 12);
    // Boundary edges have none; a concave fold is negative.
    let g = shapes::grid(2, 1).unwrap();
    let folded = g
        .with_positions(
            g.positions().iter().map(|p| Point3::new(p.x, p.y, (p.x - 0.5).abs())).collect(),
        )
        .unwrap();
    let d = dihedral_angles(&folded);
    assert_eq!(d.iter().filter(|x| x.is_none()).count(), folded.edges().boundary().count());
    assert!(d.iter().flatten().any(|&t| t < -0.1));
}

#[test]
fn bbox_centroids() {
    let t = shapes::torus(2.0, 0.5, 32, 16).unwrap();
    let b = bounding_box(&t);
    assert!(close(b.extent().z, 1.0, 1e-12) && close(b.max.x, 2.5, 1e-12));
    assert!(surface_centroid(&t).coords.norm() < 1e-12);
    assert!(vertex_centroid(&t).coords.norm() < 1e-12);
    let g = shapes::grid(4, 4).unwrap();
    assert!((surface_centroid(&g) - Point3::new(0.5, 0.5, 0.0)).norm() < 1e-14);
}

#[test]
fn transforms() {
    let s = shapes::icosphere(2).unwrap();
    let v0 = signed_volume(&s);
    let iso = Isometry3::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.3, -0.2, 0.5));
    let m = transform_isometry(&s, &iso).unwrap();
    assert!(close(signed_volume(&m), v0, 1e-12));
    assert!(std::ptr::eq(m.edges(), s.edges()), "connectivity is shared");
    let sim =
        Similarity3::from_parts(Translation3::new(0.0, 1.0, 0.0), UnitQuaternion::identity(), 2.0);
    assert!(close(signed_volume(&transform_similarity(&s, &sim).unwrap()), 8.0 * v0, 1e-12));
    // A mirror keeps the volume positive by reversing faces.
    let mirror = Matrix4::new_nonuniform_scaling(&Vector3::new(1.0, -1.0, 1.0));
    let r = transform(&s, &mirror).unwrap();
    assert!(close(signed_volume(&r), v0, 1e-12));
    assert!(transform(&s, &Matrix4::zeros()).is_err());
    let u = normalize_to_unit_box(&shapes::torus(3.0, 1.0, 16, 8).unwrap()).unwrap();
    assert!(close(bounding_box(&u).extent().max(), 1.0, 1e-12));
    assert!(bounding_box(&u).center().coords.norm() < 1e-12);
    let n = normalize_to_volume(&s, 2.5).unwrap();
    assert!(close(signed_volume(&n), 2.5, 1e-12));
    assert!(normalize_to_volume(&shapes::grid(2, 2).unwrap(), 1.0).is_err());
    assert!(normalize_to_volume(&s, -1.0).is_err());
}

#[test]
fn transform_maps_normal_attributes() {
    use crate::VertexAttributes;
    let s = shapes::icosphere(1).unwrap();
    let normals = vertex_normals(&s, NormalWeighting::Area);
    let s = s
        .with_vertex_attributes(VertexAttributes { normals: Some(normals), ..Default::default() })
        .unwrap();
    let squash = Matrix4::new_nonuniform_scaling(&Vector3::new(2.0, 1.0, 0.5));
    let m = transform(&s, &squash).unwrap();
    let got = m.attributes().normals.as_ref().unwrap();
    // The transformed attribute agrees with the normals recomputed on the transformed mesh
    // (exactly on an ellipsoid: the normal map is the inverse transpose).
    let recomputed = vertex_normals(&m, NormalWeighting::Area);
    let worst = got.iter().zip(&recomputed).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
    assert!(worst < 0.15, "{worst}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn volume_is_translation_invariant_and_scales_cubically(
        tx in -10.0..10.0f64, ty in -10.0..10.0f64, tz in -10.0..10.0f64, s in 0.1..5.0f64,
    ) {
        let m = shapes::torus(1.0, 0.3, 12, 8).unwrap();
        let v0 = signed_volume(&m);
        let mat = Matrix4::new_translation(&Vector3::new(tx, ty, tz)) * Matrix4::new_scaling(s);
        let t = transform(&m, &mat).unwrap();
        prop_assert!(close(signed_volume(&t), v0 * s * s * s, 1e-10));
        prop_assert!(close(total_area(&t), total_area(&m) * s * s, 1e-12));
    }
}

#[test]
fn reductions_do_not_depend_on_the_thread_count() {
    let m = crate::subdivide::midpoint_n(&shapes::torus(1.0, 0.3, 64, 32).unwrap(), 2).unwrap();
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            (
                signed_volume(&m).to_bits(),
                total_area(&m).to_bits(),
                surface_centroid(&m).coords.map(f64::to_bits),
                vertex_normals(&m, NormalWeighting::Angle)[123].map(f64::to_bits),
            )
        })
    };
    assert_eq!(run(1), run(3));
}
