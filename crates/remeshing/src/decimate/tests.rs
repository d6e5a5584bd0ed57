#![allow(clippy::unwrap_used)]

use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_mesh_core::seamed::SeamedMesh;
use meridian_mesh_core::shapes::NoiseDirection;
use meridian_mesh_core::{MeshError, TriMesh, geometry, shapes};

use super::*;

/// What every output must be: manifold, consistently oriented, no zero-area face, no more faces
/// than asked, and the input's topology (Euler characteristic, boundary loops, components).
pub(crate) fn assert_valid(input: &TriMesh, out: &TriMesh) {
    let (ti, to) = (input.topology(), out.topology());
    assert!(to.is_manifold(), "non-manifold output");
    assert!(to.is_consistently_oriented(), "inconsistently oriented output");
    out.halfedges().unwrap();
    assert_eq!(to.euler_characteristic(), ti.euler_characteristic());
    assert_eq!(to.boundary_loops().len(), ti.boundary_loops().len());
    assert_eq!(to.components().len(), ti.components().len());
    assert!(to.unreferenced_vertices().is_empty());
    assert!(geometry::face_areas(out).iter().all(|&a| a > 0.0), "a degenerate face");
}

fn params(target: usize) -> DecimateParams {
    DecimateParams::to_faces(target)
}

#[test]
fn a_decimated_sphere_stays_a_closed_oriented_sphere_near_the_unit_sphere() {
    let sphere = shapes::icosphere(4).unwrap(); // 5120 faces on the unit sphere
    let out = decimate(&sphere, &params(500)).unwrap();
    assert_valid(&sphere, &out.mesh);
    assert!(out.mesh.topology().is_closed());
    assert!((499..=500).contains(&out.mesh.n_faces()));
    // Vertices stay near the sphere (the chords of 500 faces sag by about 0.015).
    let worst =
        out.mesh.positions().iter().map(|p| (p.coords.norm() - 1.0).abs()).fold(0.0, f64::max);
    assert!(worst < 0.02, "{worst}");
    // Outward normals: the signed volume stays positive and close to the ball's.
    let volume = meridian_fairing::quality::volume(&out.mesh);
    let ball = 4.0 / 3.0 * std::f64::consts::PI;
    assert!(volume > 0.95 * ball && volume < ball, "{volume}");
    let q = out.quality.unwrap();
    assert_eq!((q.faces_before, q.faces_after), (5120, out.mesh.n_faces()));
    assert!(q.hausdorff < 0.03 && q.mean_distance < q.hausdorff, "{q:?}");
    assert_eq!(q.degenerate, 0);
    assert_eq!(out.report.collapses * 2, 5120 - out.mesh.n_faces());
}

#[test]
fn the_boundary_of_a_grid_keeps_the_unit_square() {
    let grid = shapes::grid(16, 16).unwrap();
    let out = decimate(&grid, &params(60)).unwrap();
    assert_valid(&grid, &out.mesh);
    assert!(out.mesh.n_faces() <= 60);
    // Flat stays flat, and the outline stays the unit square: the area is still 1 and every
    // boundary vertex lies on the square's sides; its four corners are still vertices.
    assert!(out.mesh.positions().iter().all(|p| p.z == 0.0));
    let area: f64 = geometry::face_areas(&out.mesh).iter().sum();
    assert!((area - 1.0).abs() < 1e-9, "{area}");
    let boundary = out.mesh.edges().boundary_vertices(out.mesh.n_vertices());
    for (p, _) in out.mesh.positions().iter().zip(&boundary).filter(|(_, b)| **b) {
        let on_side = [p.x, 1.0 - p.x, p.y, 1.0 - p.y].iter().any(|d| d.abs() < 1e-9);
        assert!(on_side, "{p:?}");
    }
    for c in [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]] {
        let found =
            out.mesh.positions().iter().any(|p| (p.x - c[0]).abs() + (p.y - c[1]).abs() < 1e-9);
        assert!(found, "corner {c:?} lost");
    }
}

#[test]
fn the_target_is_met_exactly_up_to_the_last_collapse() {
    let torus = shapes::torus(1.0, 0.4, 24, 12).unwrap();
    let disk = shapes::disk(1.0, 6, 16).unwrap();
    for mesh in [&torus, &disk] {
        for target in [30, 101, mesh.n_faces() - 1] {
            let out = decimate(mesh, &params(target)).unwrap();
            assert_valid(mesh, &out.mesh);
            let n = out.mesh.n_faces();
            // A collapse removes one face on a boundary and two inside.
            assert!(n == target || n + 1 == target, "target {target}: {n}");
            assert_eq!(out.report.faces_after, n);
        }
    }
}

#[test]
fn the_error_bound_stops_the_collapses_and_is_respected() {
    let sphere = shapes::icosphere(3).unwrap();
    let mut last = 0;
    for bound in [0.02, 0.01, 0.005] {
        let p = DecimateParams { max_error: bound, ..params(1) };
        let out = decimate(&sphere, &p).unwrap();
        assert_valid(&sphere, &out.mesh);
        assert!(out.report.max_quadric_error <= bound);
        // A tighter bound leaves more faces; no bound goes much further.
        assert!(out.mesh.n_faces() > last, "{bound}: {}", out.mesh.n_faces());
        last = out.mesh.n_faces();
    }
    assert!(last < sphere.n_faces());
    // A plane has zero error: a zero bound still removes every interior vertex it can.
    let grid = shapes::grid(8, 8).unwrap();
    let out = decimate(&grid, &DecimateParams { max_error: 0.0, ..params(1) }).unwrap();
    assert_valid(&grid, &out.mesh);
    assert_eq!(out.report.max_quadric_error, 0.0);
    assert!(out.mesh.n_faces() < 40, "{}", out.mesh.n_faces());
}

/// The torus's own texture map at a point: the two angles over 2π.
fn torus_uv(p: &Point3<f64>) -> [f64; 2] {
    let u = p.y.atan2(p.x) / std::f64::consts::TAU;
    let v = p.z.atan2(p.x.hypot(p.y) - 1.0) / std::f64::consts::TAU;
    [u.rem_euclid(1.0), v.rem_euclid(1.0)]
}

#[test]
fn uv_seams_and_the_texture_survive_on_a_textured_torus() {
    let torus = shapes::textured_torus(1.0, 0.4, 32, 16).unwrap();
    let out = decimate_seamed(&torus, &params(200)).unwrap();
    let (m, uvs) = (out.mesh.mesh(), out.mesh.uvs().unwrap());
    assert_valid(torus.mesh(), m);
    assert!(m.n_faces() <= 200);
    // Every corner's UV is the texture map at its vertex (the seam sides at 0 and 1).
    let mut worst: f64 = 0.0;
    for (f, t) in m.faces().iter().enumerate() {
        let uv = [0, 1, 2].map(|k| uvs.at(f, k));
        for k in 0..3 {
            let a = torus_uv(&m.positions()[t[k] as usize]);
            for j in 0..2 {
                let d = uv[k][j] - a[j];
                worst = worst.max((d - d.round()).abs());
            }
        }
        // No face wraps across the texture, and none flips in UV space (the input's are
        // counter-clockwise).
        for j in 0..2 {
            let (lo, hi) = uv.iter().fold((1.0f64, 0.0f64), |(l, h), x| (l.min(x[j]), h.max(x[j])));
            assert!(hi - lo < 0.5, "face {f} wraps: {uv:?}");
        }
        let area = (uv[1][0] - uv[0][0]) * (uv[2][1] - uv[0][1])
            - (uv[2][0] - uv[0][0]) * (uv[1][1] - uv[0][1]);
        assert!(area > 0.0, "face {f} flips in UV: {uv:?}");
    }
    assert!(worst < 0.03, "{worst}");
    // The two seam circles are still closed loops of seam edges: every seam vertex has an
    // even number of seam edges (2, or 4 where the circles cross).
    let seams = out.mesh.uv_seam_edges();
    assert!(seams.len() >= 8, "{}", seams.len());
    let mut degree = vec![0; m.n_vertices()];
    for [a, b] in &seams {
        degree[*a as usize] += 1;
        degree[*b as usize] += 1;
    }
    assert!(degree.iter().all(|d| d % 2 == 0), "{degree:?}");
    assert_eq!(degree.iter().filter(|&&d| d == 4).count(), 1);
}

#[test]
fn per_vertex_normals_follow_the_surface() {
    let sphere = shapes::icosphere(3).unwrap();
    let normals = sphere.positions().iter().map(|p| p.coords.normalize()).collect();
    let attrs = VertexAttributes { normals: Some(normals), ..Default::default() };
    let sphere = sphere.with_vertex_attributes(attrs).unwrap();
    let out = decimate(&sphere, &params(200)).unwrap();
    assert_valid(&sphere, &out.mesh);
    let n = out.mesh.attributes().normals.as_ref().unwrap();
    for (p, n) in out.mesh.positions().iter().zip(n) {
        assert!((n.norm() - 1.0).abs() < 1e-12);
        assert!(n.dot(&p.coords.normalize()) > 0.995, "{n:?} at {p:?}");
    }
}

#[test]
fn several_components_and_unreferenced_vertices_are_handled() {
    let a = shapes::icosphere(2).unwrap();
    let mut positions = a.positions().to_vec();
    let mut faces = a.faces().to_vec();
    let off = positions.len() as u32;
    positions.extend(a.positions().iter().map(|p| p + Vector3::new(3.0, 0.0, 0.0)));
    faces.extend(a.faces().iter().map(|t| t.map(|v| v + off)));
    positions.push(Point3::new(9.0, 9.0, 9.0)); // unreferenced
    let two = TriMesh::new(positions, faces).unwrap();
    let out = decimate(&two, &params(200)).unwrap();
    assert_eq!(out.mesh.topology().components().len(), 2);
    assert!(out.mesh.topology().unreferenced_vertices().is_empty());
    assert!(out.mesh.topology().is_manifold() && out.mesh.topology().is_consistently_oriented());
    assert!(out.mesh.n_faces() <= 200);
}

#[test]
fn bad_settings_are_refused_by_name() {
    let s = shapes::icosphere(1).unwrap(); // 80 faces
    let name = |p: DecimateParams| match decimate(&s, &p) {
        Err(RemeshError::InvalidParameter { name, .. }) => name,
        other => panic!("{other:?}"),
    };
    assert_eq!(name(params(0)), "target_faces");
    assert_eq!(name(params(80)), "target_faces");
    assert_eq!(name(params(1000)), "target_faces");
    assert_eq!(name(DecimateParams { max_error: f64::NAN, ..params(10) }), "max_error");
    assert_eq!(name(DecimateParams { max_error: -1.0, ..params(10) }), "max_error");
    assert_eq!(
        name(DecimateParams { boundary_weight: f64::INFINITY, ..params(10) }),
        "boundary_weight"
    );
    assert_eq!(name(DecimateParams { attribute_weight: 0.0, ..params(10) }), "attribute_weight");
    assert_eq!(name(DecimateParams { min_quality: 1.0, ..params(10) }), "min_quality");
    // A NaN UV is refused, not propagated.
    let uvs = vec![[f64::NAN, 0.0]; s.n_vertices()];
    let bad = s.with_vertex_attributes(VertexAttributes { uvs: Some(uvs), ..Default::default() });
    assert!(matches!(
        decimate(&bad.unwrap(), &params(10)),
        Err(RemeshError::InvalidParameter { name: "mesh attributes", .. })
    ));
}

#[test]
fn non_manifold_input_is_refused() {
    // Two triangles sharing only vertex 0: a pinched vertex.
    let p = |x: f64, y: f64, z: f64| Point3::new(x, y, z);
    let bowtie = TriMesh::new(
        vec![p(0., 0., 0.), p(1., 0., 0.), p(1., 1., 0.), p(-1., 0., 0.), p(-1., -1., 0.)],
        vec![[0, 1, 2], [0, 3, 4]],
    )
    .unwrap();
    assert!(matches!(
        decimate(&bowtie, &params(1)),
        Err(RemeshError::NonManifoldVertices { count: 1, first: 0 })
    ));
    // Three triangles on one edge.
    let fin = TriMesh::new(
        vec![p(0., 0., 0.), p(1., 0., 0.), p(0., 1., 0.), p(0., -1., 0.), p(0., 0., 1.)],
        vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]],
    )
    .unwrap();
    assert!(matches!(
        decimate(&fin, &params(1)),
        Err(RemeshError::Mesh(MeshError::NotEdgeManifold { .. }))
    ));
    // Two faces of a strip wound against each other.
    let flipped = TriMesh::new(
        vec![p(0., 0., 0.), p(1., 0., 0.), p(0., 1., 0.), p(1., 1., 0.)],
        vec![[0, 1, 2], [1, 2, 3]],
    )
    .unwrap();
    assert!(matches!(
        decimate(&flipped, &params(1)),
        Err(RemeshError::Mesh(MeshError::InconsistentOrientation { .. }))
    ));
}

#[test]
fn the_output_does_not_depend_on_the_thread_count() {
    let torus = shapes::torus(1.0, 0.4, 24, 12).unwrap();
    let mesh = shapes::add_noise(&torus, 0.01, NoiseDirection::Isotropic, 7).unwrap();
    let torus = SeamedMesh::from_mesh(mesh);
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| decimate_seamed(&torus, &params(120)).unwrap().mesh)
    };
    assert_eq!(run(1), run(3));
}

mod property {
    use proptest::prelude::*;

    use super::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]
        /// Any target on a noisy open surface gives a valid mesh with at most that many faces
        /// (or stops only where no valid collapse is left).
        #[test]
        fn any_target_gives_a_valid_mesh(target in 1usize..360, seed in 0u64..1000) {
            let disk = shapes::disk(1.0, 8, 24).unwrap();
            let disk = shapes::add_noise(&disk, 0.02, NoiseDirection::AlongNormals, seed).unwrap();
            let out = decimate(&disk, &params(target)).unwrap();
            assert_valid(&disk, &out.mesh);
            let n = out.mesh.n_faces();
            // Only the last few faces of a disk may be impossible to collapse validly.
            prop_assert!(n <= target.max(8) && n + 1 >= target, "target {}: {}", target, n);
        }
    }
}
