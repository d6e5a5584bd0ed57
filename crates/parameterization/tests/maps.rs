//! Closed forms and invariants of the maps.

use meridian_mesh_core::{TriMesh, nalgebra::Point3, shapes};
use meridian_parameterization::{
    BoundaryShape, ParameterizationError, Weights, fixed_boundary, fixed_boundary_with, lscm,
    lscm_with_pins, spectral_conformal, summarize,
};
use proptest::prelude::*;

/// Largest deviation of `uv` from a similarity of the mesh's (x, y), fitted by least squares
/// as a complex affine map `z ↦ a z + b` (or its reflection).
fn similarity_residual(mesh: &TriMesh, uv: &[[f64; 2]]) -> f64 {
    let p = mesh.positions();
    let n = p.len() as f64;
    let best = [1.0, -1.0].map(|r: f64| {
        let (mut cx, mut cy, mut cu, mut cv) = (0.0, 0.0, 0.0, 0.0);
        for (q, w) in p.iter().zip(uv) {
            cx += q.x;
            cy += r * q.y;
            cu += w[0];
            cv += w[1];
        }
        let (cx, cy, cu, cv) = (cx / n, cy / n, cu / n, cv / n);
        let (mut re, mut im, mut den) = (0.0, 0.0, 0.0);
        for (q, w) in p.iter().zip(uv) {
            let (x, y, u, v) = (q.x - cx, r * q.y - cy, w[0] - cu, w[1] - cv);
            // a = Σ w conj(z) / Σ |z|²
            re += u * x + v * y;
            im += v * x - u * y;
            den += x * x + y * y;
        }
        let (ar, ai) = (re / den, im / den);
        p.iter()
            .zip(uv)
            .map(|(q, w)| {
                let (x, y) = (q.x - cx, r * q.y - cy);
                let (u, v) = (ar * x - ai * y + cu, ai * x + ar * y + cv);
                (u - w[0]).hypot(v - w[1])
            })
            .fold(0.0, f64::max)
    });
    best[0].min(best[1])
}

#[test]
fn flat_disk_is_its_own_lscm_and_scp() {
    let disk = shapes::disk(1.0, 8, 40).expect("disk");
    let uv = lscm(&disk).expect("lscm");
    assert!(similarity_residual(&disk, &uv) < 1e-9);
    let uv = spectral_conformal(&disk).expect("scp");
    assert!(similarity_residual(&disk, &uv) < 1e-7);
}

#[test]
fn flat_disk_with_own_boundary_reproduces_itself_harmonic_and_mvc() {
    let disk = shapes::disk(1.0, 6, 30).expect("disk");
    let loop0 = &disk.topology().boundary_loops()[0].vertices;
    let fixed: Vec<(u32, [f64; 2])> = loop0
        .iter()
        .map(|&v| (v, [disk.positions()[v as usize].x, disk.positions()[v as usize].y]))
        .collect();
    for w in [Weights::Cotangent, Weights::MeanValue] {
        let uv = fixed_boundary_with(&disk, w, &fixed).expect("map");
        for (q, p) in uv.iter().zip(disk.positions()) {
            assert!((q[0] - p.x).abs() < 1e-10 && (q[1] - p.y).abs() < 1e-10, "{w:?}");
        }
    }
}

#[test]
fn circle_boundary_is_on_the_circle_by_arc_length() {
    let g = shapes::grid(8, 8).expect("grid");
    let uv = fixed_boundary(&g, Weights::Cotangent, &BoundaryShape::Circle).expect("map");
    let lp = &g.topology().boundary_loops()[0].vertices;
    assert_eq!(uv[lp[0] as usize], [1.0, 0.0]);
    for &v in lp {
        let q = uv[v as usize];
        assert!((q[0].hypot(q[1]) - 1.0).abs() < 1e-14);
    }
    // 32 boundary edges of equal length: the quarter is at angle π/2.
    let q = uv[lp[8] as usize];
    assert!(q[0].abs() < 1e-12 && (q[1] - 1.0).abs() < 1e-12);
    let s = summarize(&g, &uv).expect("summary");
    assert_eq!(s.flipped, 0);
}

#[test]
fn square_and_polygon_boundaries() {
    let d = shapes::disk(1.0, 4, 24).expect("disk");
    for shape in
        [BoundaryShape::Square, BoundaryShape::Polygon(vec![[0.0, 0.0], [2.0, 0.0], [1.0, 1.5]])]
    {
        let uv = fixed_boundary(&d, Weights::MeanValue, &shape).expect("map");
        assert_eq!(summarize(&d, &uv).expect("summary").flipped, 0);
    }
    let bad = BoundaryShape::Polygon(vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0]]);
    assert!(matches!(
        fixed_boundary(&d, Weights::Uniform, &bad),
        Err(ParameterizationError::NotConvex(_))
    ));
}

#[test]
fn isometric_map_has_no_distortion() {
    let g = shapes::grid(5, 4).expect("grid");
    // A rotated, translated copy of the plane.
    let (c, s) = (0.6_f64, 0.8_f64);
    let uv: Vec<[f64; 2]> =
        g.positions().iter().map(|p| [c * p.x - s * p.y + 3.0, s * p.x + c * p.y - 1.0]).collect();
    let d = summarize(&g, &uv).expect("summary");
    assert_eq!(d.flipped, 0);
    assert!(d.angle_max < 1e-12 && d.area_max < 1e-12);
    assert!((d.stretch_l2 - 1.0).abs() < 1e-12 && (d.stretch_linf - 1.0).abs() < 1e-12);
    // A reflection flips every face.
    let refl: Vec<[f64; 2]> = uv.iter().map(|q| [q[0], -q[1]]).collect();
    assert_eq!(summarize(&g, &refl).expect("summary").flipped, g.n_faces());
}

#[test]
fn errors_are_typed() {
    let sphere = shapes::icosphere(1).expect("sphere");
    assert!(matches!(lscm(&sphere), Err(ParameterizationError::Closed { .. })));
    let g = shapes::grid(3, 3).expect("grid");
    assert!(matches!(
        lscm_with_pins(&g, &[(0, [0.0, 0.0]), (0, [1.0, 0.0])]),
        Err(ParameterizationError::CoincidentPins(0, 0))
    ));
    assert!(matches!(
        lscm_with_pins(&g, &[(0, [0.0, 0.0])]),
        Err(ParameterizationError::InvalidPins(_))
    ));
    // Unreferenced vertex.
    let mut p = g.positions().to_vec();
    p.push(Point3::new(9.0, 9.0, 9.0));
    let extra = TriMesh::new(p, g.faces().to_vec()).expect("mesh");
    assert!(matches!(
        lscm(&extra),
        Err(ParameterizationError::UnreferencedVertices { count: 1, .. })
    ));
    // Two triangles sharing only a vertex: the boundary touches itself (a non-manifold vertex).
    let bow = TriMesh::new(
        vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
            Point3::new(-1.0, 0.0, 0.0),
            Point3::new(0.0, -1.0, 0.0),
        ],
        vec![[0, 1, 2], [0, 3, 4]],
    )
    .expect("mesh");
    assert!(matches!(
        fixed_boundary(&bow, Weights::Uniform, &BoundaryShape::Circle),
        Err(ParameterizationError::NotManifold { .. }
            | ParameterizationError::BoundaryTouchesItself { .. })
    ));
    // Three faces on one edge.
    let fin = TriMesh::new(
        vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
            Point3::new(0.0, -1.0, 0.0),
            Point3::new(0.0, 0.0, 1.0),
        ],
        vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]],
    )
    .expect("mesh");
    assert!(matches!(lscm(&fin), Err(ParameterizationError::NotManifold { .. })));
    // One face of a disk turned over: orientable, but not consistently oriented.
    let d = shapes::disk(1.0, 3, 12).expect("disk");
    let mut faces = d.faces().to_vec();
    faces[5].swap(1, 2);
    let turned = TriMesh::new(d.positions().to_vec(), faces).expect("mesh");
    assert!(matches!(
        fixed_boundary(&turned, Weights::Cotangent, &BoundaryShape::Circle),
        Err(ParameterizationError::InconsistentOrientation { orientable: true, .. })
    ));
    // A Möbius strip: a 12 × 1 strip whose ends are glued with a half twist.
    let k = 12u32;
    let mut p = Vec::new();
    for i in 0..k {
        let a = std::f64::consts::TAU * f64::from(i) / f64::from(k);
        for s in [-0.3, 0.3] {
            let (h, w) = (a / 2.0, 1.0 + s * (a / 2.0).cos());
            p.push(Point3::new(w * a.cos(), w * a.sin(), s * h.sin()));
        }
    }
    let mut faces = Vec::new();
    for i in 0..k {
        let (a, b) = (2 * i, 2 * i + 1);
        // The last quad joins the top of the end to the bottom of the start.
        let (c, d) = if i + 1 < k { (2 * i + 2, 2 * i + 3) } else { (1, 0) };
        faces.push([a, c, d]);
        faces.push([a, d, b]);
    }
    let strip = TriMesh::new(p, faces).expect("mesh");
    assert!(matches!(
        lscm(&strip),
        Err(ParameterizationError::InconsistentOrientation { orientable: false, .. })
    ));
}

#[test]
fn several_components_pin_per_component() {
    let a = shapes::disk(1.0, 4, 16).expect("disk");
    let n = a.n_vertices() as u32;
    let mut p = a.positions().to_vec();
    p.extend(a.positions().iter().map(|q| Point3::new(q.x + 5.0, q.y, q.z)));
    let mut f = a.faces().to_vec();
    f.extend(a.faces().iter().map(|t| [t[0] + n, t[1] + n, t[2] + n]));
    let two = TriMesh::new(p, f).expect("mesh");
    let uv = lscm(&two).expect("lscm");
    let s = summarize(&two, &uv).expect("summary");
    assert_eq!(s.flipped, 0);
    assert!(s.angle_max < 1e-8);
    let uv = fixed_boundary(&two, Weights::Uniform, &BoundaryShape::Circle).expect("tutte");
    assert_eq!(summarize(&two, &uv).expect("summary").flipped, 0);
}

/// A disk whose boundary is a random convex polygon (sorted angles, radii on a convex curve
/// would not be convex in general: use points on an ellipse) with random interior vertices.
fn convex_disk(angles: &[f64], ax: f64, ay: f64, rings: u32) -> TriMesh {
    let d = shapes::disk(1.0, rings, angles.len() as u32).expect("disk");
    // Warp the unit disk by a smooth radial-angular map that keeps the boundary convex:
    // boundary vertex k at ellipse angle angles[k].
    let n_s = angles.len();
    let pos: Vec<_> = d
        .positions()
        .iter()
        .map(|q| {
            let r = q.x.hypot(q.y);
            let th = q.y.atan2(q.x).rem_euclid(std::f64::consts::TAU);
            let s = th / std::f64::consts::TAU * n_s as f64;
            let k = (s.floor() as usize) % n_s;
            let t = s - s.floor();
            let (a0, mut a1) = (angles[k], angles[(k + 1) % n_s]);
            if a1 <= a0 {
                a1 += std::f64::consts::TAU;
            }
            let a = a0 + t * (a1 - a0);
            Point3::new(r * ax * a.cos(), r * ay * a.sin(), 0.1 * r * r)
        })
        .collect();
    d.with_positions(pos).expect("warp")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn tutte_and_mvc_never_flip(
        mut angles in proptest::collection::vec(0.0..std::f64::consts::TAU, 8..24),
        ax in 0.3..3.0f64,
        ay in 0.3..3.0f64,
        rings in 2u32..6,
    ) {
        angles.sort_by(f64::total_cmp);
        angles.dedup_by(|a, b| (*a - *b).abs() < 1e-3);
        prop_assume!(angles.len() >= 8);
        let mesh = convex_disk(&angles, ax, ay, rings);
        for w in [Weights::Uniform, Weights::MeanValue] {
            match fixed_boundary(&mesh, w, &BoundaryShape::Circle) {
                Ok(uv) => prop_assert_eq!(summarize(&mesh, &uv).expect("summary").flipped, 0),
                // Extreme warps can make needle faces; those must be reported, not garbage.
                Err(e) => prop_assert!(matches!(e, ParameterizationError::Operators(_))),
            }
        }
    }
}

#[test]
fn fixed_boundary_equals_its_explicit_form_with_and_without_holes() {
    // A disk (every boundary vertex fixed: the pattern work started beside the checks is
    // kept) and pants (two of three loops are holes, free: that work is redone).
    let pants = shapes::pants(16, 6, 0.3).expect("pants");
    assert_eq!(pants.topology().boundary_loops().len(), 3);
    for mesh in [shapes::disk(1.0, 5, 20).expect("disk"), pants] {
        let loops = meridian_parameterization::flattening_loops(&mesh).expect("loops");
        assert_eq!(loops.len(), 1, "one component");
        let on_circle =
            meridian_parameterization::map_to_shape(&mesh, &loops[0], &BoundaryShape::Circle)
                .expect("circle");
        let fixed: Vec<(u32, [f64; 2])> = loops[0].iter().copied().zip(on_circle).collect();
        for w in [Weights::Uniform, Weights::Cotangent] {
            let ours = fixed_boundary(&mesh, w, &BoundaryShape::Circle).expect("map");
            let explicit = fixed_boundary_with(&mesh, w, &fixed).expect("explicit");
            assert_eq!(
                ours,
                explicit,
                "{w:?}, {} boundary loops",
                mesh.topology().boundary_loops().len()
            );
        }
    }
}
