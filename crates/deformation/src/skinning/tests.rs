//! Tests of the skinning module: skeleton files, bone conditions, the bounded weights' QP
//! conditions, and the two blends.

use faer::Mat;
use meridian_mesh_core::geometry::signed_volume;
use meridian_mesh_core::nalgebra::{Matrix3, Point3, UnitQuaternion, Vector3};
use meridian_mesh_core::{TriMesh, shapes};

use super::*;
use crate::error::DeformError;
use crate::harmonic::{KHarmonic, KHarmonicParams, k_harmonic_matrix};
use meridian_operators::mass::MassKind;

/// A T-shaped skeleton on the unit square: two bones along y = 0.5 and one up from the middle.
fn t_skeleton() -> Skeleton {
    Skeleton::new(
        vec![
            Point3::new(0.1, 0.5, 0.0),
            Point3::new(0.5, 0.5, 0.0),
            Point3::new(0.9, 0.5, 0.0),
            Point3::new(0.5, 0.9, 0.0),
        ],
        vec![[0, 1], [1, 2], [1, 3]],
    )
    .unwrap()
}

#[test]
fn tgf_round_trip_and_errors_name_the_line() {
    let s = t_skeleton();
    let text = s.to_tgf();
    assert_eq!(Skeleton::from_tgf(&text).unwrap(), s);
    // Flagged and flagless edges, extra joint columns, a face section.
    let s =
        Skeleton::from_tgf("1 0 0 0 x\n2 0 0 1\n3 0 1 1\n#\n1 2 1 0 0\n2 3 0 1 0\n3 1\n#\n1 2 3\n")
            .unwrap();
    assert_eq!(s.bones(), [[0, 1], [2, 0]]);
    for (text, line) in [
        ("1 0 0\n#\n", 1),
        ("1 0 0 0\n2 0 0 nan\n#\n", 2),
        ("1 0 0 0\n2 0 0 1\n#\n1 3\n", 4),
        ("1 0 0 0\n2 0 0 1\n#\n1 1\n", 4),
        ("1 0 0 0\n2 0 0 1\n#\n1\n", 4),
        ("1 0 0 0\n2 0 0 1\n#\n1 2 x\n", 4),
        ("1 0 0 0\n2 0 0 1\n#\n1 2 0\n", 0),
    ] {
        let e = Skeleton::from_tgf(text).unwrap_err();
        assert!(
            matches!(e, DeformError::SkeletonFile { line: l, .. } if l == line),
            "{text:?}: {e}"
        );
    }
}

#[test]
fn bone_conditions_share_joints_and_refuse_bones_off_the_mesh() {
    let grid = shapes::grid(20, 20).unwrap();
    let c = bone_conditions(&grid, &t_skeleton(), LIBIGL_BONE_TOLERANCE).unwrap();
    // 9 + 9 vertices along y = 0.5 (x = 0.1..0.9), 8 more up to y = 0.9.
    assert_eq!(c.vertices.len(), 17 + 8);
    for r in 0..c.vertices.len() {
        let p = grid.positions()[c.vertices[r] as usize];
        let row: Vec<f64> = (0..3).map(|b| c.values[(r, b)]).collect();
        let sum: f64 = row.iter().sum();
        assert!((sum - 1.0).abs() < 1e-15);
        if (p.x - 0.5).abs() < 1e-9 && (p.y - 0.5).abs() < 1e-9 {
            assert!(row.iter().all(|&x| (x - 1.0 / 3.0).abs() < 1e-15), "{row:?}");
        }
    }
    let off = Skeleton::new(
        vec![Point3::new(0.1, 0.5, 0.0), Point3::new(0.5, 0.5, 0.0), Point3::new(0.5, 0.5, 0.3)],
        vec![[0, 1], [1, 2]],
    )
    .unwrap();
    let e = bone_conditions(&grid, &off, LIBIGL_BONE_TOLERANCE);
    assert!(e.is_ok(), "the second bone touches the grid at its first joint");
    let off = Skeleton::new(
        vec![
            Point3::new(0.1, 0.5, 0.0),
            Point3::new(0.5, 0.5, 0.0),
            Point3::new(0.5, 0.5, 0.3),
            Point3::new(0.7, 0.5, 0.3),
        ],
        vec![[0, 1], [2, 3]],
    )
    .unwrap();
    let e = bone_conditions(&grid, &off, LIBIGL_BONE_TOLERANCE).unwrap_err();
    assert!(matches!(e, DeformError::BoneOffMesh { bone: 1, from: 2, to: 3, .. }), "{e}");
    assert!(bone_conditions(&grid, &off, -1.0).is_err());
}

/// Bounds, interpolation, partition of unity after normalising, and the QP's optimality
/// (KKT) conditions: zero gradient where a weight is strictly inside (0, 1), a gradient
/// pushing outwards where it sits on a bound.
#[test]
fn bbw_satisfies_the_qp_conditions() {
    let grid = shapes::grid(20, 20).unwrap();
    let c = bone_conditions(&grid, &t_skeleton(), LIBIGL_BONE_TOLERANCE).unwrap();
    let r =
        bounded_biharmonic_weights(&grid, &c.vertices, c.values.as_ref(), &BbwParams::default())
            .unwrap();
    assert!(r.status.iter().all(|s| s.converged && s.iterations >= 1), "{:?}", r.status);
    // The unconstrained biharmonic weights leave [0, 1]: the bounds do work here.
    let k = KHarmonic::new(&grid, &c.vertices, &KHarmonicParams::with_k(2)).unwrap();
    let free = k.interpolate(c.values.as_ref()).unwrap();
    let lowest = free.col(0).iter().chain(free.col(2).iter()).fold(0.0f64, |a, &b| a.min(b));
    assert!(lowest < -1e-3, "{lowest}");
    let w = &r.weights;
    let q = k_harmonic_matrix(&grid, 2, MassKind::Voronoi).unwrap();
    let g = &q * w;
    let scale = g.norm_max();
    let is_handle: Vec<bool> = {
        let mut h = vec![false; grid.n_vertices()];
        for &v in &c.vertices {
            h[v as usize] = true;
        }
        h
    };
    for b in 0..3 {
        for v in 0..grid.n_vertices() {
            let x = w[(v, b)];
            assert!((-1e-12..=1.0 + 1e-12).contains(&x), "bone {b} vertex {v}: {x}");
            if is_handle[v] {
                continue;
            }
            let gv = g[(v, b)] / scale;
            if x > 1e-9 && x < 1.0 - 1e-9 {
                assert!(gv.abs() < 1e-8, "bone {b} vertex {v}: free but gradient {gv}");
            } else if x <= 1e-9 {
                assert!(gv > -1e-8, "bone {b} vertex {v}: at 0 with gradient {gv}");
            } else {
                assert!(gv < 1e-8, "bone {b} vertex {v}: at 1 with gradient {gv}");
            }
        }
    }
    for (r_, &v) in c.vertices.iter().enumerate() {
        for b in 0..3 {
            assert_eq!(w[(v as usize, b)], c.values[(r_, b)]);
        }
    }
    let mut n = w.clone();
    normalize_rows(n.as_mut());
    for v in 0..grid.n_vertices() {
        let s: f64 = (0..3).map(|b| n[(v, b)]).sum();
        assert!((s - 1.0).abs() < 1e-12, "vertex {v}: {s}");
        assert!((0..3).all(|b| (-1e-12..=1.0 + 1e-12).contains(&n[(v, b)])));
    }
    // The same weights for any thread count: each handle's QP is one task.
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let again = one
        .install(|| {
            bounded_biharmonic_weights(&grid, &c.vertices, c.values.as_ref(), &BbwParams::default())
        })
        .unwrap();
    assert!(again.weights == r.weights);
}

#[test]
fn bbw_refuses_bad_values() {
    let grid = shapes::grid(4, 4).unwrap();
    let p = BbwParams::default();
    let two = Mat::<f64>::identity(2, 2);
    assert!(matches!(
        bounded_biharmonic_weights(&grid, &[0], two.as_ref(), &p),
        Err(DeformError::LengthMismatch { .. })
    ));
    let big = Mat::from_fn(2, 1, |_, _| 1.5);
    assert!(matches!(
        bounded_biharmonic_weights(&grid, &[0, 4], big.as_ref(), &p),
        Err(DeformError::InvalidParameter { .. })
    ));
    assert!(matches!(
        bounded_biharmonic_weights(&grid, &[0, 99], two.as_ref(), &p),
        Err(DeformError::HandleOutOfRange { .. })
    ));
}

/// Weights in [0, 1] summing to one, varying over the mesh.
fn some_weights(n: usize, bones: usize) -> Mat<f64> {
    let mut w = Mat::from_fn(n, bones, |v, b| 1.0 + ((v * 7 + b * 13) % 11) as f64);
    normalize_rows(w.as_mut());
    w
}

#[test]
fn lbs_and_dqs_reproduce_a_rigid_pose() {
    let m = shapes::icosphere(2).unwrap();
    let w = some_weights(m.n_vertices(), 3);
    let r = UnitQuaternion::from_axis_angle(
        &meridian_mesh_core::nalgebra::Unit::new_normalize(Vector3::new(1.0, 2.0, -0.5)),
        2.1,
    );
    let t = BoneTransform::rigid(&r, Vector3::new(0.3, -1.0, 4.0));
    let pose = [t; 3];
    let lbs = linear_blend_skinning(m.positions(), w.as_ref(), &pose).unwrap();
    let dqs = dual_quaternion_skinning(m.positions(), w.as_ref(), &pose).unwrap();
    for (v, p) in m.positions().iter().enumerate() {
        let want = t.apply(p);
        assert!((lbs[v] - want).norm() < 1e-13, "lbs {v}");
        assert!((dqs[v] - want).norm() < 1e-13, "dqs {v}");
    }
    // A quaternion and its negation are one rotation: DQS must not care which a pose uses.
    let neg = BoneTransform::from_row(&[-r.w, -r.i, -r.j, -r.k, 0.3, -1.0, 4.0]).unwrap();
    let mixed = [t, neg, t];
    let dqs = dual_quaternion_skinning(m.positions(), w.as_ref(), &mixed).unwrap();
    for (v, p) in m.positions().iter().enumerate() {
        assert!((dqs[v] - t.apply(p)).norm() < 1e-12, "dqs with a negated quaternion {v}");
    }
}

/// A closed tube along z (radius 0.5, length 2): the open cylinder plus two cap fans.
fn closed_tube() -> TriMesh {
    let n_around = 24;
    let tube = shapes::cylinder(0.5, 2.0, n_around, 24).unwrap();
    let mut p = tube.positions().to_vec();
    let mut f = tube.faces().to_vec();
    for top in [false, true] {
        let z = if top { 1.0 } else { -1.0 };
        let mut ring: Vec<u32> =
            (0..p.len() as u32).filter(|&v| (p[v as usize].z - z).abs() < 1e-12).collect();
        assert_eq!(ring.len(), n_around as usize);
        ring.sort_by(|&a, &b| {
            let (a, b) = (p[a as usize], p[b as usize]);
            a.y.atan2(a.x).total_cmp(&b.y.atan2(b.x))
        });
        let c = p.len() as u32;
        p.push(Point3::new(0.0, 0.0, z));
        for i in 0..ring.len() {
            let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
            f.push(if top { [c, a, b] } else { [c, b, a] });
        }
    }
    TriMesh::new(p, f).unwrap()
}

#[test]
fn dqs_keeps_the_volume_of_a_twisted_tube_better_than_lbs() {
    let tube = closed_tube();
    let v0 = signed_volume(&tube);
    // The inscribed 24-gon's area times the length: the construction is closed and outward.
    let polygon = 12.0 * 0.25 * (std::f64::consts::TAU / 24.0).sin();
    assert!((v0 - 2.0 * polygon).abs() < 1e-12, "{v0}");
    // Bone 0 holds the bottom, bone 1 the top, blended smoothly along z; twist the top 120°.
    let w = Mat::from_fn(tube.n_vertices(), 2, |v, b| {
        let s = (tube.positions()[v].z + 1.0) / 2.0;
        let up = s * s * (3.0 - 2.0 * s);
        if b == 1 { up } else { 1.0 - up }
    });
    let twist =
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 2.0 * std::f64::consts::PI / 3.0);
    let pose = [BoneTransform::identity(), BoneTransform::rigid(&twist, Vector3::zeros())];
    let volume = |p: Vec<Point3<f64>>| signed_volume(&tube.with_positions(p).unwrap()) / v0;
    let lbs = volume(linear_blend_skinning(tube.positions(), w.as_ref(), &pose).unwrap());
    let dqs = volume(dual_quaternion_skinning(tube.positions(), w.as_ref(), &pose).unwrap());
    assert!(lbs < 0.8, "LBS collapses the middle (candy wrapper): {lbs}");
    assert!((dqs - 1.0).abs() < 0.02, "DQS keeps the volume: {dqs}");
}

#[test]
fn skinning_refuses_bad_input() {
    let m = shapes::icosphere(1).unwrap();
    let w = some_weights(m.n_vertices(), 2);
    let id = BoneTransform::identity();
    assert!(matches!(
        linear_blend_skinning(m.positions(), w.as_ref(), &[id]),
        Err(DeformError::LengthMismatch { expected: 1, got: 2, .. })
    ));
    let mut raw = w.clone();
    raw[(5, 0)] += 0.5;
    let e = linear_blend_skinning(m.positions(), raw.as_ref(), &[id, id]).unwrap_err();
    assert!(e.to_string().contains("vertex 5"), "{e}");
    let scale =
        BoneTransform { linear: 2.0 * meridian_mesh_core::nalgebra::Matrix3::identity(), ..id };
    assert!(linear_blend_skinning(m.positions(), w.as_ref(), &[id, scale]).is_ok());
    let e = dual_quaternion_skinning(m.positions(), w.as_ref(), &[id, scale]).unwrap_err();
    assert!(matches!(e, DeformError::NonRigidTransform { bone: 1, .. }), "{e}");
    let mirror = BoneTransform {
        linear: meridian_mesh_core::nalgebra::Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0)),
        ..id
    };
    let e = dual_quaternion_skinning(m.positions(), w.as_ref(), &[mirror, id]).unwrap_err();
    assert!(matches!(e, DeformError::NonRigidTransform { bone: 0, .. }), "{e}");
    for (text, line) in [
        ("1 0 0 0 0 0 0\n1 0 0\n", 2),
        ("# c\n\n1 0 0 0 1 0 0 0 1 0 0 0 0 0 1 1\n", 3),
        ("0.5 0 0 0 0 0 0\n", 1),
        ("1 0 0 0 0 0 x\n", 1),
    ] {
        let e = parse_pose(text).unwrap_err();
        assert!(matches!(e, DeformError::PoseFile { line: l, .. } if l == line), "{text:?}: {e}");
    }
}

/// Bone regions on a bar along z with two bones on its axis: disjoint, each at least
/// `REGION_MIN_VERTICES` vertices of that bone's nearest ring; driven by biharmonic
/// coordinates, each region lands on its bone's map exactly, a common translation moves the
/// whole bar, and a bone off to one side of a mesh is refused.
#[test]
fn bone_regions_drive_biharmonic_coordinates() {
    use crate::biharmonic_coordinates::{BiharmonicCoordinates, HandleMotion};
    let bar = shapes::cylinder(0.2, 2.0, 12, 20).unwrap();
    let s = Skeleton::new(
        vec![Point3::new(0.0, 0.0, -1.0), Point3::new(0.0, 0.0, 0.0), Point3::new(0.0, 0.0, 1.0)],
        vec![[0, 1], [1, 2]],
    )
    .unwrap();
    let regions = bone_regions(&bar, &s, REGION_SLACK).unwrap();
    assert_eq!(regions.len(), 2);
    let mut seen = vec![false; bar.n_vertices()];
    for (b, r) in regions.iter().enumerate() {
        assert!(r.len() >= REGION_MIN_VERTICES, "bone {b}: {} vertices", r.len());
        for &v in r {
            assert!(!std::mem::replace(&mut seen[v as usize], true), "vertex {v} in two regions");
            // Bone 0 holds z < 0, bone 1 z > 0.
            let z = bar.positions()[v as usize].z;
            assert!(if b == 0 { z <= 0.0 } else { z >= 0.0 }, "bone {b}: vertex at z = {z}");
        }
    }
    let bc = BiharmonicCoordinates::new(&bar, &regions, 2, crate::Unhandled::Stay).unwrap();
    let t = Vector3::new(0.3, -0.2, 0.5);
    let shifted = bc.deform(&[HandleMotion::Affine(Matrix3::identity(), t); 2]).unwrap();
    for (p, q) in shifted.iter().zip(bar.positions()) {
        assert!(
            (p - (q + t)).norm() < 1e-9,
            "translation not reproduced: {}",
            (p - (q + t)).norm()
        );
    }
    let turn = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.6);
    let bend = BoneTransform::rotation_about(&turn, &s.joints()[1]);
    let posed = bc
        .deform(&[
            HandleMotion::Affine(Matrix3::identity(), Vector3::zeros()),
            HandleMotion::Affine(bend.linear, bend.translation),
        ])
        .unwrap();
    for &v in &regions[1] {
        let want = bend.apply(&bar.positions()[v as usize]);
        assert!((posed[v as usize] - want).norm() < 1e-9);
    }
    for &v in &regions[0] {
        assert!((posed[v as usize] - bar.positions()[v as usize]).norm() < 1e-9);
    }
    assert!(posed.iter().all(|p| p.iter().all(|x| x.is_finite())));
    // A third bone far outside the bar is the nearest bone of no vertex.
    let off = Skeleton::new(
        vec![
            Point3::new(0.0, 0.0, -1.0),
            Point3::new(0.0, 0.0, 1.0),
            Point3::new(5.0, 0.0, 0.0),
            Point3::new(6.0, 0.0, 0.0),
        ],
        vec![[0, 1], [2, 3]],
    )
    .unwrap();
    let err = bone_regions(&bar, &off, REGION_SLACK).unwrap_err();
    assert!(err.to_string().contains("bone 1 (joints 2-3)"), "{err}");
    assert!(bone_regions(&bar, &s, f64::NAN).is_err());
}
