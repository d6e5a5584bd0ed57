use meridian_mesh_core::nalgebra::Point3;
use meridian_mesh_core::{TriMesh, shapes};

use super::{EditMesh, NONE};

/// Every half-edge invariant of the module docs.
pub(crate) fn check(m: &EditMesh) {
    for h in 0..m.he_to.len() as u32 {
        if m.to(h) == NONE {
            continue;
        }
        assert_eq!(m.prev(m.next(h)), h, "prev(next({h}))");
        assert_eq!(m.from(m.next(h)), m.to(h), "chain at {h}");
        assert_eq!(m.face(m.next(h)), m.face(h), "face of next({h})");
        if m.face(h) != NONE {
            assert_eq!(m.next(m.next(m.next(h))), h, "triangle at {h}");
            assert_ne!(m.f_he[m.face(h) as usize], NONE);
        }
    }
    for v in 0..m.pos.len() as u32 {
        let h = m.v_out[v as usize];
        if h == NONE {
            continue;
        }
        assert_eq!(m.from(h), v, "outgoing of {v}");
        let any_boundary = m.ring(v).any(|g| m.is_boundary_he(g));
        assert_eq!(m.is_boundary_vertex(v), any_boundary, "boundary flag of {v}");
        assert!(m.valence(v) >= 2);
    }
}

fn checked_mesh(m: &EditMesh) -> TriMesh {
    check(m);
    let out = m.to_trimesh(false).unwrap();
    let t = out.topology();
    assert!(t.is_manifold() && t.is_consistently_oriented());
    out
}

fn chi(m: &TriMesh) -> i64 {
    m.topology().euler_characteristic()
}

#[test]
fn round_trip_keeps_the_faces() {
    let s = shapes::icosphere(2).unwrap();
    let e = EditMesh::new(&s, |_| false).unwrap();
    check(&e);
    let back = e.to_trimesh(true).unwrap();
    assert_eq!(back.positions(), s.positions());
    let mut a: Vec<[u32; 3]> = back.faces().iter().map(|f| canonical(*f)).collect();
    let mut b: Vec<[u32; 3]> = s.faces().iter().map(|f| canonical(*f)).collect();
    a.sort_unstable();
    b.sort_unstable();
    assert_eq!(a, b);
}

/// The rotation of a face starting at its lowest vertex (orientation kept).
fn canonical(f: [u32; 3]) -> [u32; 3] {
    let k = (0..3).min_by_key(|&k| f[k]).unwrap_or(0);
    [f[k], f[(k + 1) % 3], f[(k + 2) % 3]]
}

#[test]
fn splits_flips_and_collapses_keep_a_closed_sphere() {
    let s = shapes::icosphere(2).unwrap();
    let mut e = EditMesh::new(&s, |_| false).unwrap();
    let n = e.n_edge_slots() as u32;
    for k in (0..n).step_by(7) {
        let h = 2 * k;
        let p =
            Point3::from((e.pos[e.from(h) as usize].coords + e.pos[e.to(h) as usize].coords) / 2.0);
        e.split(k, p);
    }
    let out = checked_mesh(&e);
    assert_eq!(chi(&out), 2);
    assert!(out.topology().is_closed());
    let mut flips = 0;
    for k in 0..e.n_edge_slots() as u32 {
        if e.edge_alive(k) && e.can_flip(k) && k % 3 == 0 {
            e.flip(k);
            flips += 1;
        }
    }
    assert!(flips > 10);
    assert_eq!(chi(&checked_mesh(&e)), 2);
    let mut collapses = 0;
    for k in 0..e.n_edge_slots() as u32 {
        if e.edge_alive(k) && k % 2 == 0 && e.can_collapse(2 * k) {
            e.collapse(2 * k);
            collapses += 1;
        }
    }
    assert!(collapses > 10);
    let out = checked_mesh(&e);
    assert_eq!(chi(&out), 2);
    assert!(out.topology().is_closed());
}

#[test]
fn boundary_operations_keep_the_disk_a_disk() {
    let d = shapes::disk(1.0, 4, 16).unwrap();
    let mut e = EditMesh::new(&d, |_| false).unwrap();
    let boundary: Vec<u32> =
        (0..e.n_edge_slots() as u32).filter(|&k| e.is_boundary_edge(k)).collect();
    assert_eq!(boundary.len(), 16);
    for &k in &boundary {
        assert!(e.is_locked(k) && !e.can_flip(k));
        let h = 2 * k;
        let p =
            Point3::from((e.pos[e.from(h) as usize].coords + e.pos[e.to(h) as usize].coords) / 2.0);
        e.split(k, p);
    }
    let out = checked_mesh(&e);
    assert_eq!(out.topology().boundary_loops()[0].vertices.len(), 32);
    let mut collapses = 0;
    for k in 0..e.n_edge_slots() as u32 {
        for h in [2 * k, 2 * k + 1] {
            if e.edge_alive(k) && e.can_collapse(h) {
                e.collapse(h);
                collapses += 1;
            }
        }
    }
    assert!(collapses > 5);
    let out = checked_mesh(&e);
    assert_eq!(chi(&out), 1);
    assert_eq!(out.topology().boundary_loops().len(), 1);
}
