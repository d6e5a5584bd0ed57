use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_mesh_core::{MeshError, TriMesh, shapes};

use super::*;

fn punch(mesh: &TriMesh, holes: &[(Vector3<f64>, f64)]) -> TriMesh {
    crate::testing::punch(mesh, holes).unwrap()
}

fn assert_closed(out: &TriMesh) {
    let t = out.topology();
    assert!(t.is_closed(), "{} loops left", t.boundary_loops().len());
    assert!(t.is_manifold() && t.is_consistently_oriented());
}

#[test]
fn punched_sphere_holes_are_closed_near_the_sphere() {
    let s = shapes::icosphere(4).unwrap();
    let holed = punch(&s, &[(Vector3::z(), 0.5), (-Vector3::x(), 0.35)]);
    assert_eq!(holed.topology().boundary_loops().len(), 2);
    let out = fill_holes(&holed, &FillParams::default()).unwrap();
    assert_eq!(out.filled(), 2);
    assert_closed(&out.mesh);
    assert_eq!(out.mesh.topology().euler_characteristic(), 2);
    // The original vertices are untouched and keep their indices.
    assert_eq!(&out.mesh.positions()[..s.n_vertices()], s.positions());
    let new = &out.mesh.positions()[s.n_vertices()..];
    assert!(new.len() > 20, "{} new vertices", new.len());
    // The faired patch follows the sphere: far closer than the flat cap's 0.13 sagitta.
    let worst = new.iter().map(|p| (p.coords.norm() - 1.0).abs()).fold(0.0, f64::max);
    assert!(worst < 0.02, "patch off the sphere by {worst}");
    // Refinement matched the surrounding density: no patch edge much longer than the mesh's.
    let mean = meridian_mesh_core::geometry::mean_edge_length(&s);
    let longest =
        meridian_mesh_core::geometry::edge_lengths(&out.mesh).into_iter().fold(0.0, f64::max);
    assert!(longest < 2.5 * mean, "longest edge {longest} vs mean {mean}");
}

#[test]
fn without_refinement_the_patch_is_the_triangulation() {
    let s = shapes::icosphere(3).unwrap();
    let holed = punch(&s, &[(Vector3::z(), 0.4)]);
    let n_loop = holed.topology().boundary_loops()[0].vertices.len();
    let p = FillParams { refine: false, fair: false, ..FillParams::default() };
    let out = fill_holes(&holed, &p).unwrap();
    assert_eq!(out.mesh.n_faces(), holed.n_faces() + n_loop - 2);
    assert_eq!(out.mesh.n_vertices(), holed.n_vertices());
    assert_closed(&out.mesh);
}

#[test]
fn large_loops_stay_open_as_real_boundaries() {
    let c = shapes::cylinder(1.0, 2.0, 32, 4).unwrap();
    let out = fill_holes(&c, &FillParams { max_edges: 31, ..FillParams::default() }).unwrap();
    assert_eq!(out.filled(), 0);
    assert!(out.holes.iter().all(|h| h.outcome == HoleOutcome::Skipped(SkipReason::TooLarge)));
    assert_eq!(out.mesh.faces(), c.faces());
    let out = fill_holes(&c, &FillParams { max_edges: 32, ..FillParams::default() }).unwrap();
    assert_eq!(out.filled(), 2);
    assert_closed(&out.mesh);
}

#[test]
fn holes_touching_at_a_vertex_are_skipped_or_filled_cleanly() {
    // A 4 × 4 grid without two triangles of diagonal squares that share one corner.
    let g = shapes::grid(4, 4).unwrap();
    let centre = Point3::new(0.5, 0.5, 0.0);
    let near = |f: &[u32; 3], dx: f64, dy: f64| {
        let c = f.iter().map(|&v| g.positions()[v as usize].coords).sum::<Vector3<f64>>() / 3.0;
        (c.x - centre.x - dx).abs() < 0.125 && (c.y - centre.y - dy).abs() < 0.125
    };
    let faces: Vec<[u32; 3]> = g
        .faces()
        .iter()
        .copied()
        .filter(|f| !near(f, 0.125, 0.125) && !near(f, -0.125, -0.125))
        .collect();
    let holed = TriMesh::new(g.positions().to_vec(), faces).unwrap();
    let out = fill_holes(&holed, &FillParams { max_edges: 12, ..FillParams::default() }).unwrap();
    let t = out.mesh.topology();
    assert!(t.is_edge_manifold() && t.is_consistently_oriented());
    // The outer boundary (16 edges) stays; whatever touches the pinch is filled or reported.
    assert!(out.holes.iter().any(|h| h.outcome == HoleOutcome::Skipped(SkipReason::TooLarge)));
    for h in &out.holes {
        if let HoleOutcome::Skipped(SkipReason::NotSimple { vertex }) = h.outcome {
            assert!((g.positions()[vertex as usize] - centre).norm() < 1e-12);
        }
    }
}

#[test]
fn fill_is_deterministic_and_bad_input_is_typed() {
    let s = shapes::icosphere(3).unwrap();
    let holed = punch(&s, &[(Vector3::y(), 0.45)]);
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| fill_holes(&holed, &FillParams::default()))
            .unwrap()
            .mesh
    };
    assert_eq!(run(1), run(2));
    let r = fill_holes(&holed, &FillParams { max_edges: 2, ..FillParams::default() });
    assert!(matches!(r, Err(RemeshError::InvalidParameter { name: "max_edges", .. })));
    let p3 = Point3::new;
    let flipped = TriMesh::new(
        vec![p3(0., 0., 0.), p3(1., 0., 0.), p3(0., 1., 0.), p3(1., 1., 0.)],
        vec![[0, 1, 2], [1, 2, 3]],
    )
    .unwrap();
    let r = fill_holes(&flipped, &FillParams::default());
    assert!(matches!(r, Err(RemeshError::Mesh(MeshError::InconsistentOrientation { .. }))));
    // A closed mesh has nothing to fill and comes back as it was.
    let out = fill_holes(&s, &FillParams::default()).unwrap();
    assert!(out.holes.is_empty() && out.mesh == s);
}

#[test]
fn a_large_hole_is_refined_in_proportion_to_its_area() {
    // A loop of a few hundred edges: its minimum-weight triangulation is a web of slivers, which
    // splitting alone (no flips between passes) cut into ever thinner triangles until memory ran
    // out (beetle.off's 512-edge loop). Now the patch's face count follows its area.
    let s = shapes::icosphere(6).unwrap();
    let holed = punch(&s, &[(Vector3::z(), 1.2)]);
    let edges = holed.topology().boundary_loops()[0].edges.len();
    assert!(edges > 200, "{edges} edges");
    let out = fill_holes(&holed, &FillParams::default()).unwrap();
    assert_closed(&out.mesh);
    let patch_faces = out.mesh.n_faces() - holed.n_faces();
    // The removed cap had about as many faces as a patch of the same density should.
    let removed = s.n_faces() - holed.n_faces();
    assert!(
        patch_faces < 3 * removed && patch_faces > removed / 3,
        "{patch_faces} patch faces for a hole of {removed}"
    );
}
