//! Normal orientation: MST propagation, winding-number sign, viewpoints, bad input.

use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_reconstruction::{
    OrientParams, ReconstructionError, orient_mst, orient_towards, orient_towards_cameras,
};

fn sphere(n: usize, c: Vector3<f64>, r: f64) -> (Vec<Point3<f64>>, Vec<Vector3<f64>>) {
    let pts: Vec<Point3<f64>> = (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let t = i as f64 * 2.399_963_229_728_653;
            let s = (1.0 - z * z).sqrt();
            Point3::from(c + Vector3::new(s * t.cos(), s * t.sin(), z) * r)
        })
        .collect();
    let nrm = pts.iter().map(|p| (p.coords - c) / r).collect();
    (pts, nrm)
}

/// A deterministic pseudo-random sign pattern.
fn scramble(n: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
    let mut s = 0x9e37_79b9_7f4a_7c15u64;
    n.iter()
        .map(|v| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            if s & 1 == 1 { -v } else { *v }
        })
        .collect()
}

#[test]
fn two_spheres_come_out_outward_with_full_confidence() {
    let (mut p, mut n) = sphere(1500, Vector3::zeros(), 1.0);
    let (p2, n2) = sphere(800, Vector3::new(4.0, 0.0, 0.0), 0.5);
    p.extend(p2);
    n.extend(n2);
    let scrambled = scramble(&n);
    let o = orient_mst(&p, &scrambled, &OrientParams::default()).unwrap();
    let agree = o.normals.iter().zip(&n).filter(|(a, b)| a.dot(b) > 0.0).count();
    assert_eq!(agree, n.len());
    assert_eq!(o.components.len(), 2);
    assert!(o.components.iter().all(|c| c.confidence > 0.9), "{:?}", o.components);
    let expected = scrambled.iter().zip(&n).filter(|(a, b)| a.dot(b) < 0.0).count();
    assert_eq!(o.flipped, expected);
    // All inward in: every part is reversed as a whole.
    let inward: Vec<_> = n.iter().map(|v| -v).collect();
    let o = orient_mst(&p, &inward, &OrientParams::default()).unwrap();
    assert!(o.components.iter().all(|c| c.reversed));
    assert_eq!(o.flipped, n.len());
}

#[test]
fn viewpoint_and_cameras() {
    let (p, n) = sphere(300, Vector3::zeros(), 1.0);
    let o = orient_towards(&p, &scramble(&n), Point3::origin()).unwrap();
    assert!(o.normals.iter().zip(&n).all(|(a, b)| a.dot(b) < 0.0));
    let cams: Vec<Point3<f64>> = p.iter().map(|q| Point3::from(q.coords * 3.0)).collect();
    let o = orient_towards_cameras(&p, &scramble(&n), &cams).unwrap();
    assert!(o.normals.iter().zip(&n).all(|(a, b)| a.dot(b) > 0.0));
    assert!(orient_towards(&p, &n, Point3::new(f64::NAN, 0.0, 0.0)).is_err());
    assert!(orient_towards_cameras(&p, &n, &cams[1..]).is_err());
}

#[test]
fn deterministic_across_thread_counts() {
    let (p, n) = sphere(3000, Vector3::zeros(), 1.0);
    let s = scramble(&n);
    let run = |t| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .unwrap()
            .install(|| orient_mst(&p, &s, &OrientParams::default()).unwrap())
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn bad_input() {
    let (p, n) = sphere(50, Vector3::zeros(), 1.0);
    let k = OrientParams::default();
    assert!(matches!(orient_mst(&[], &[], &k), Err(ReconstructionError::Empty)));
    assert!(matches!(
        orient_mst(&p[..5], &n[..5], &k),
        Err(ReconstructionError::TooFewPoints { got: 5, .. })
    ));
    let mut z = n.clone();
    z[4] = Vector3::zeros();
    assert!(matches!(orient_mst(&p, &z, &k), Err(ReconstructionError::InvalidNormal { index: 4 })));
    let mut q = p.clone();
    q[2].x = f64::NAN;
    assert!(matches!(
        orient_mst(&q, &n, &k),
        Err(ReconstructionError::NonFinitePoint { index: 2 })
    ));
    assert!(orient_mst(&p, &n, &OrientParams { k: 0, ..k.clone() }).is_err());
    // Duplicate points: a result, not a panic.
    let pp: Vec<_> = p.iter().chain(&p).copied().collect();
    let nn: Vec<_> = n.iter().chain(&n).copied().collect();
    let o = orient_mst(&pp, &nn, &k).unwrap();
    assert_eq!(o.normals.len(), pp.len());
}
