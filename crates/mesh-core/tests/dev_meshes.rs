//! Topology facts of the dev meshes (see `MANIFEST.md` in the data folder).
//!
//! Reads from `$MERIDIAN_DATA`, else `<workspace root>/../shared/meshes`; a missing folder or
//! file skips the test with a note on stderr (the meshes are not part of the repository).

use std::path::PathBuf;

use meridian_mesh_core::topology::{DEGENERATE_TOLERANCE, degenerate_faces};
use meridian_mesh_core::{MeshError, TriMesh, geometry};

fn data_dir() -> PathBuf {
    match std::env::var_os("MERIDIAN_DATA") {
        Some(d) => PathBuf::from(d),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/meshes"),
    }
}

/// The mesh, or `None` (with a note) when the data is absent.
fn load(name: &str) -> Option<TriMesh> {
    let path = data_dir().join(name);
    if !path.exists() {
        eprintln!("skipping {name}: {} not found (set MERIDIAN_DATA)", path.display());
        return None;
    }
    match meridian_mesh_core::io::read(&path) {
        Ok(m) => Some(m),
        Err(e) => panic!("{name}: {e}"),
    }
}

#[test]
fn halftunnel_is_a_pair_of_pants() {
    let Some(m) = load("halftunnel.off") else { return };
    let t = m.topology();
    assert_eq!((t.n_referenced_vertices(), t.n_faces()), (831, 1568));
    assert_eq!(t.euler_characteristic(), -1);
    assert_eq!(t.components().len(), 1);
    assert_eq!(t.boundary_loops().len(), 3);
    assert_eq!(t.genus(), Some(0));
    assert!(t.is_manifold() && t.is_orientable());
}

#[test]
fn closed_surfaces_of_known_genus() {
    for (name, genus) in [
        ("torus.obj", 1),
        ("cup.obj", 1),
        ("3holes.off", 3),
        ("fertility.off", 4),
        ("spot.obj", 0),
        ("fandisk.off", 0),
        ("armadillo.obj", 0),
        ("max-noisy.obj", 0),
        ("igea.ply", 0),
    ] {
        let Some(m) = load(name) else { continue };
        let t = m.topology();
        assert!(t.is_closed() && t.is_manifold() && t.is_orientable(), "{name}");
        assert_eq!(t.components().len(), 1, "{name}");
        assert_eq!(t.genus(), Some(genus), "{name}");
        assert_eq!(t.euler_characteristic(), 2 - 2 * i64::from(genus), "{name}");
        assert!(m.halfedges().is_ok(), "{name}");
        assert!(geometry::signed_volume(&m) > 0.0, "{name}: faces point outward");
    }
}

#[test]
fn surfaces_with_boundary() {
    for (name, loops) in [("camelhead.off", 1), ("beetle.off", 11), ("stanford-bunny.obj", 5)] {
        let Some(m) = load(name) else { continue };
        let t = m.topology();
        assert_eq!(t.boundary_loops().len(), loops, "{name}");
        assert!(t.boundary_loops().iter().all(|l| l.closed), "{name}");
        assert_eq!(t.genus(), Some(0), "{name}");
    }
    if let Some(m) = load("stanford-bunny.obj") {
        let t = m.topology();
        assert_eq!(t.unreferenced_vertices().len(), 1113);
        assert_eq!((t.n_vertices(), t.n_referenced_vertices()), (35947, 34834));
        assert_eq!(m.edges().boundary().count(), 223);
    }
}

#[test]
fn cow_has_one_pinched_vertex() {
    let Some(m) = load("cow.obj") else { return };
    let t = m.topology();
    assert_eq!(t.non_manifold_vertices().len(), 1);
    assert!(t.is_edge_manifold() && t.is_closed());
    assert_eq!(t.euler_characteristic(), 1);
    assert_eq!(t.genus(), None);
}

#[test]
fn teapot_is_messy() {
    let Some(m) = load("teapot.obj") else { return };
    let t = m.topology();
    assert_eq!(t.non_manifold_vertices().len(), 38);
    assert_eq!(t.genus(), None);
}

#[test]
fn edge_cases() {
    if let Some(m) = load("edge-cases/fan3.obj") {
        let t = m.topology();
        assert_eq!(t.non_manifold_edges().len(), 1);
        assert!(
            matches!(m.halfedges(), Err(MeshError::NotEdgeManifold { ref edges }) if edges.len() == 1)
        );
        assert_eq!(t.genus(), None);
    }
    if let Some(m) = load("edge-cases/moebius.obj") {
        let t = m.topology();
        assert!(!t.is_orientable());
        assert!(t.is_manifold());
        assert_eq!(t.boundary_loops().len(), 1);
        assert_eq!(t.genus(), None);
    }
    if let Some(m) = load("edge-cases/hourglass_ico.obj") {
        let t = m.topology();
        assert_eq!(t.non_manifold_vertices().len(), 1);
        assert!(t.is_closed() && t.is_edge_manifold());
        assert_eq!(t.euler_characteristic(), 3);
        assert_eq!(t.genus(), None);
        // Each sheet alone is a sphere.
        assert!(t.per_component().iter().all(|c| c.genus == Some(0)));
    }
}

#[test]
fn clean_meshes_have_no_defects() {
    for name in ["spot.obj", "torus.obj", "3holes.off", "fertility.off"] {
        let Some(m) = load(name) else { continue };
        let t = m.topology();
        assert!(t.duplicate_faces().is_empty() && t.unreferenced_vertices().is_empty(), "{name}");
        assert!(degenerate_faces(&m, DEGENERATE_TOLERANCE).is_empty(), "{name}");
    }
}
