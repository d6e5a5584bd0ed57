use nalgebra::Point3;
use proptest::prelude::*;

use super::*;
use crate::geometry::signed_volume;
use crate::{MeshError, TriMesh, shapes};

fn mesh(p: &[[f64; 3]], f: &[[u32; 3]]) -> TriMesh {
    TriMesh::new(p.iter().map(|&[x, y, z]| Point3::new(x, y, z)).collect(), f.to_vec()).unwrap()
}

#[test]
fn euler_and_genus_of_every_shape() {
    let cases: Vec<(&str, TriMesh, i64, usize, Option<u32>)> = vec![
        ("icosphere", shapes::icosphere(2).unwrap(), 2, 0, Some(0)),
        ("uv sphere", shapes::uv_sphere(12, 7).unwrap(), 2, 0, Some(0)),
        ("cube", shapes::cube().unwrap(), 2, 0, Some(0)),
        ("torus", shapes::torus(1.0, 0.3, 16, 8).unwrap(), 0, 0, Some(1)),
        ("double torus", shapes::double_torus(16, 2, 0.2).unwrap(), -2, 0, Some(2)),
        ("cylinder", shapes::cylinder(1.0, 1.0, 12, 3).unwrap(), 0, 2, Some(0)),
        ("grid", shapes::grid(5, 4).unwrap(), 1, 1, Some(0)),
        ("disk", shapes::disk(1.0, 3, 10).unwrap(), 1, 1, Some(0)),
        ("pants", shapes::pants(16, 3, 0.3).unwrap(), -1, 3, Some(0)),
    ];
    for (name, m, chi, loops, genus) in cases {
        let t = m.topology();
        assert_eq!(t.euler_characteristic(), chi, "{name}");
        assert_eq!(t.boundary_loops().len(), loops, "{name}");
        assert_eq!(t.genus(), genus, "{name}");
        assert_eq!(t.components().len(), 1, "{name}");
        assert!(t.is_manifold() && t.is_orientable() && t.is_consistently_oriented(), "{name}");
        assert!(t.unreferenced_vertices().is_empty() && t.duplicate_faces().is_empty(), "{name}");
        assert!(t.boundary_loops().iter().all(|l| l.closed), "{name}");
        assert!(m.halfedges().is_ok(), "{name}");
    }
}

#[test]
fn boundary_loop_follows_face_direction() {
    // Disk with +z normals: the loop turns counter-clockwise seen from +z.
    let d = shapes::disk(1.0, 2, 8).unwrap();
    let l = &d.topology().boundary_loops()[0];
    let p = d.positions();
    let area2: f64 = (0..l.vertices.len())
        .map(|i| {
            let (a, b) =
                (p[l.vertices[i] as usize], p[l.vertices[(i + 1) % l.vertices.len()] as usize]);
            a.x * b.y - a.y * b.x
        })
        .sum();
    assert!(area2 > 0.0);
    let e = d.edges();
    for (i, &edge) in l.edges.iter().enumerate() {
        let [a, b] = e.vertices()[edge as usize];
        let (u, v) = (l.vertices[i], l.vertices[(i + 1) % l.vertices.len()]);
        assert!((a, b) == (u.min(v), u.max(v)));
    }
}

#[test]
fn components_pinches_and_unreferenced() {
    // Two triangles sharing only vertex 0 (a bow-tie), plus an unreferenced vertex 5.
    let m = mesh(
        &[[0., 0., 0.], [1., 0., 0.], [0., 1., 0.], [-1., 0., 0.], [0., -1., 0.], [9., 9., 9.]],
        &[[0, 1, 2], [0, 3, 4]],
    );
    let t = m.topology();
    assert_eq!(t.components().len(), 2);
    assert_eq!(t.components().face_component(), &[0, 1]);
    assert_eq!(t.components().vertex_component()[5], None);
    assert_eq!(t.non_manifold_vertices(), &[0]);
    assert!(t.is_edge_manifold());
    assert_eq!(t.unreferenced_vertices(), &[5]);
    assert_eq!(t.n_referenced_vertices(), 5);
    assert_eq!(t.euler_characteristic(), 5 - 6 + 2);
    assert_eq!(t.genus(), None);
    // Each triangle alone is a manifold disk: the shared vertex pinches neither.
    assert!(t.per_component().iter().all(|c| c.manifold && c.genus == Some(0)));
    assert_eq!(t.boundary_loops().len(), 2);
}

#[test]
fn pinch_within_one_component() {
    // Two triangles at vertex 0 joined through two more faces away from it: one component
    // pinched at vertex 0 (like cow.obj).
    let m = mesh(
        &[[0., 0., 0.], [1., 0., 0.], [0., 1., 0.], [-1., 0., 1.], [0., -1., 1.]],
        &[[0, 1, 2], [0, 3, 4], [1, 4, 3], [2, 1, 3]],
    );
    let t = m.topology();
    assert_eq!(t.components().len(), 1);
    assert_eq!(t.non_manifold_vertices(), &[0]);
    assert!(!t.per_component()[0].manifold);
    assert_eq!(t.per_component()[0].genus, None);
}

#[test]
fn non_manifold_edge_is_listed_and_blocks_halfedges() {
    let m = mesh(
        &[[0., 0., 0.], [1., 0., 0.], [0., 1., 0.], [0., -1., 0.], [0., 0., 1.]],
        &[[0, 1, 2], [1, 0, 3], [0, 1, 4]],
    );
    let t = m.topology();
    assert_eq!(t.non_manifold_edges().len(), 1);
    assert_eq!(m.edges().vertices()[t.non_manifold_edges()[0] as usize], [0, 1]);
    assert!(t.non_manifold_vertices().is_empty());
    match m.halfedges() {
        Err(MeshError::NotEdgeManifold { edges }) => assert_eq!(edges, vec![[0, 1]]),
        other => panic!("expected NotEdgeManifold, got {other:?}"),
    }
    assert_eq!(t.genus(), None);
}

#[test]
fn duplicate_and_degenerate_faces() {
    let m = mesh(
        &[[0., 0., 0.], [1., 0., 0.], [0., 1., 0.], [2., 0., 0.]],
        &[[0, 1, 2], [0, 2, 1], [0, 1, 3], [1, 2, 0]],
    );
    assert_eq!(m.topology().duplicate_faces(), &[[1, 0], [3, 0]]);
    assert_eq!(degenerate_faces(&m, DEGENERATE_TOLERANCE), vec![2]);
    // Scale invariance: the same shape a million times smaller gives the same answer.
    let small = m.with_positions(m.positions().iter().map(|p| p * 1e-6).collect()).unwrap();
    assert_eq!(degenerate_faces(&small, DEGENERATE_TOLERANCE), vec![2]);
}

/// A Möbius strip: a band of `n` quads whose ends are glued with a half twist.
fn moebius(n: usize) -> TriMesh {
    let mut p = Vec::new();
    for i in 0..n {
        let u = std::f64::consts::TAU * i as f64 / n as f64;
        for s in [-0.3, 0.3] {
            let r = 1.0 + s * (u / 2.0).cos();
            p.push([r * u.cos(), r * u.sin(), s * (u / 2.0).sin()]);
        }
    }
    let mut f = Vec::new();
    for i in 0..n {
        let (a, b) = (2 * i as u32, 2 * i as u32 + 1);
        let (c, d) = if i + 1 < n { (2 * i as u32 + 2, 2 * i as u32 + 3) } else { (1, 0) };
        f.push([a, c, d]);
        f.push([a, d, b]);
    }
    mesh(&p, &f)
}

#[test]
fn moebius_is_not_orientable() {
    let m = moebius(12);
    let t = m.topology();
    assert!(t.is_manifold());
    assert!(!t.is_orientable());
    assert_eq!(t.boundary_loops().len(), 1);
    assert_eq!(t.euler_characteristic(), 0);
    assert_eq!(t.genus(), None);
    assert!(matches!(m.halfedges(), Err(MeshError::InconsistentOrientation { .. })));
    let r = reorient(&m, Reorient::FewestFlips).unwrap();
    assert_eq!(r.non_orientable_components, vec![0]);
}

#[test]
fn halfedges_are_consistent_with_boundary() {
    let p = shapes::pants(8, 2, 0.0).unwrap();
    let h = p.halfedges().unwrap();
    let nb = p.edges().boundary().count();
    assert_eq!(h.len(), 3 * p.n_faces() + nb);
    let mut seen = vec![false; h.len()];
    for i in 0..h.len() as u32 {
        assert_eq!(h.twin(h.twin(i)), i);
        assert_ne!(h.twin(i), i);
        assert_eq!(h.head(i), h.vertex(h.next(i)));
        assert_eq!(h.edge(i), h.edge(h.twin(i)));
        assert_eq!(h.is_boundary(i), h.face(i).is_none());
        assert!(!seen[h.next(i) as usize], "next is a permutation");
        seen[h.next(i) as usize] = true;
    }
    // Following boundary next from a boundary half-edge gives a loop of the right length.
    let mut lengths: Vec<usize> =
        p.topology().boundary_loops().iter().map(|l| l.vertices.len()).collect();
    let mut walked = Vec::new();
    let mut done = vec![false; h.len()];
    for b in h.n_interior() as u32..h.len() as u32 {
        if done[b as usize] {
            continue;
        }
        let (mut c, mut n) = (b, 0);
        loop {
            done[c as usize] = true;
            n += 1;
            c = h.next(c);
            if c == b {
                break;
            }
        }
        walked.push(n);
    }
    lengths.sort_unstable();
    walked.sort_unstable();
    assert_eq!(lengths, walked);
}

#[test]
fn reorient_modes() {
    let s = shapes::icosphere(1).unwrap();
    let mut faces = s.faces().to_vec();
    for t in faces.iter_mut().take(60) {
        t.swap(1, 2);
    }
    let m = TriMesh::new(s.positions().to_vec(), faces).unwrap();
    // 60 of 80 flipped: the fewest flips keeps the majority (inward), Outward fixes it.
    let few = reorient(&m, Reorient::FewestFlips).unwrap();
    assert_eq!(few.flipped_faces.len(), 20);
    assert!(signed_volume(&few.mesh) < 0.0);
    let low = reorient(&m, Reorient::LowestFace).unwrap();
    assert!(low.mesh.topology().is_consistently_oriented());
    assert!(signed_volume(&low.mesh) < 0.0);
    let out = reorient(&m, Reorient::Outward).unwrap();
    assert_eq!(out.mesh.faces(), s.faces());
    assert_eq!(out.flipped_faces.len(), 60);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn reorientation_fixes_random_flips(seed in any::<u64>(), level in 0u32..3) {
        let s = shapes::icosphere(level).unwrap();
        let mut faces = s.faces().to_vec();
        let mut x = seed | 1;
        for t in &mut faces {
            x ^= x << 13; x ^= x >> 7; x ^= x << 17;
            if x % 2 == 0 { t.swap(1, 2); }
        }
        let m = TriMesh::new(s.positions().to_vec(), faces).unwrap();
        prop_assert!(m.topology().is_orientable());
        let r = reorient(&m, Reorient::Outward).unwrap();
        prop_assert!(r.mesh.topology().is_consistently_oriented());
        prop_assert!(signed_volume(&r.mesh) > 0.0);
        prop_assert_eq!(r.mesh.faces(), s.faces());
    }

    #[test]
    fn fewest_flips_is_at_most_half(seed in any::<u64>()) {
        let s = shapes::torus(1.0, 0.4, 10, 6).unwrap();
        let mut faces = s.faces().to_vec();
        let mut x = seed | 1;
        for t in &mut faces {
            x ^= x << 13; x ^= x >> 7; x ^= x << 17;
            if x % 3 == 0 { t.swap(1, 2); }
        }
        let m = TriMesh::new(s.positions().to_vec(), faces).unwrap();
        let r = reorient(&m, Reorient::FewestFlips).unwrap();
        prop_assert!(2 * r.flipped_faces.len() <= m.n_faces());
        prop_assert!(r.mesh.topology().is_consistently_oriented());
    }
}

#[test]
fn halfedges_at_a_pinched_boundary_vertex() {
    // The bow-tie: vertex 0 has two incoming and two outgoing boundary half-edges.
    let m = mesh(
        &[[0., 0., 0.], [1., 0., 0.], [0., 1., 0.], [-1., 0., 0.], [0., -1., 0.]],
        &[[0, 1, 2], [0, 3, 4]],
    );
    let h = m.halfedges().unwrap();
    assert_eq!(h.len(), 12);
    let mut seen = [false; 12];
    for i in 0..12u32 {
        assert_eq!(h.head(i), h.vertex(h.next(i)));
        assert!(!std::mem::replace(&mut seen[h.next(i) as usize], true));
    }
}

#[test]
fn inconsistent_orientation_blocks_halfedges() {
    let s = shapes::icosphere(0).unwrap();
    let mut faces = s.faces().to_vec();
    faces[0].swap(1, 2);
    let m = TriMesh::new(s.positions().to_vec(), faces).unwrap();
    match m.halfedges() {
        Err(MeshError::InconsistentOrientation { edges }) => assert_eq!(edges.len(), 3),
        other => panic!("expected InconsistentOrientation, got {other:?}"),
    }
    assert!(m.topology().is_orientable() && !m.topology().is_consistently_oriented());
}
