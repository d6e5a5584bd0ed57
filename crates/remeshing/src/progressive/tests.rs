#![allow(clippy::unwrap_used)]

use std::collections::HashMap;
use std::path::Path;

use meridian_mesh_core::{MeshError, TriMesh, shapes};

use super::*;
use crate::decimate::tests::assert_valid;

fn torus_pm() -> (TriMesh, ProgressiveMesh, Decimated) {
    let torus = shapes::torus(1.0, 0.4, 20, 10).unwrap(); // 400 faces
    let (pm, out) = ProgressiveMesh::build(&torus, &DecimateParams::to_faces(40)).unwrap();
    (torus, pm, out)
}

/// `mesh`'s faces renamed into `reference`'s vertex numbering by position (the torus's
/// positions are distinct), sorted; corner order is kept.
fn faces_by_position(mesh: &TriMesh, reference: &TriMesh) -> Vec<[u32; 3]> {
    let key = |p: &Point3<f64>| p.coords.map(f64::to_bits);
    let index: HashMap<_, u32> =
        reference.positions().iter().enumerate().map(|(i, p)| (key(p), i as u32)).collect();
    assert_eq!(index.len(), reference.n_vertices());
    let map: Vec<u32> = mesh.positions().iter().map(|p| index[&key(p)]).collect();
    let mut faces: Vec<[u32; 3]> =
        mesh.faces().iter().map(|t| t.map(|v| map[v as usize])).collect();
    faces.sort_unstable();
    faces
}

#[test]
fn refining_to_the_full_level_gives_the_input_back() {
    let (torus, pm, out) = torus_pm();
    assert_eq!(pm.base_mesh().unwrap(), out.mesh);
    assert_eq!(pm.n_full_faces(), torus.n_faces());
    assert_eq!(pm.n_base_vertices() + pm.splits().len(), torus.n_vertices());
    let full = pm.mesh_at(torus.n_faces()).unwrap();
    let mut input = torus.faces().to_vec();
    input.sort_unstable();
    assert_eq!(faces_by_position(&full, &torus), input);
}

#[test]
fn coarsening_and_refining_walk_the_same_levels() {
    let (torus, pm, _) = torus_pm();
    let mut level = pm.level();
    let mut seen = vec![level.mesh().unwrap()];
    while level.refine() {
        seen.push(level.mesh().unwrap());
    }
    assert_eq!(level.level(), pm.splits().len());
    // Every level is a valid torus.
    for m in seen.iter().step_by(17) {
        assert_valid(&torus, m);
    }
    // Back down, the same meshes in reverse.
    for expected in seen.iter().rev() {
        assert_eq!(&level.mesh().unwrap(), expected);
        level.coarsen();
    }
    assert!(!level.coarsen() && level.level() == 0);
    // Jumping to a face count from either end gives the same mesh.
    for faces in [40, 41, 150, 399, 400] {
        let mut from_top = pm.level();
        from_top.to_faces(400).unwrap();
        from_top.to_faces(faces).unwrap();
        let from_base = pm.mesh_at(faces).unwrap();
        assert_eq!(from_top.mesh().unwrap(), from_base);
        assert!(from_base.n_faces() <= faces && from_base.n_faces() + 1 >= faces);
    }
}

#[test]
fn face_counts_outside_the_levels_are_refused() {
    let (_, pm, _) = torus_pm();
    for faces in [0, 39, 401] {
        assert!(matches!(
            pm.mesh_at(faces),
            Err(RemeshError::InvalidParameter { name: "faces", .. })
        ));
    }
}

#[test]
fn a_file_round_trips_and_costs_its_records_only() {
    let (_, pm, _) = torus_pm();
    let bytes = write_bytes(&pm);
    assert_eq!(&bytes[..8], &MAGIC);
    let moved: usize = pm.splits().iter().map(|s| s.moved.len()).sum();
    let new: usize = pm.splits().iter().map(|s| s.new_faces.len()).sum();
    let expected = 24
        + 24 * pm.n_base_vertices()
        + 12 * pm.n_base_faces()
        + (4 + 1 + 4 + 72) * pm.splits().len()
        + 12 * new
        + 4 * moved;
    assert_eq!(bytes.len(), expected);
    assert_eq!(read_bytes(&bytes, Path::new("t.pm")).unwrap(), pm);
    let dir = std::env::temp_dir().join(format!("meridian-pm-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("torus.pm");
    write(&path, &pm).unwrap();
    assert_eq!(read(&path).unwrap(), pm);
    assert!(matches!(read(dir.join("missing.pm")), Err(RemeshError::Mesh(MeshError::Io { .. }))));
    std::fs::remove_dir_all(&dir).ok();
}

fn parse_error(bytes: &[u8]) -> String {
    match read_bytes(bytes, Path::new("bad.pm")) {
        Err(RemeshError::Mesh(e @ MeshError::Parse { .. })) => e.to_string(),
        other => panic!("{other:?}"),
    }
}

#[test]
fn corrupt_files_give_parse_errors() {
    let (_, pm, _) = torus_pm();
    let bytes = write_bytes(&pm);
    // Every truncation fails cleanly.
    for n in (0..bytes.len()).step_by(7).chain([bytes.len() - 1]) {
        parse_error(&bytes[..n]);
    }
    let mut b = bytes.clone();
    b[0] = b'X';
    assert!(parse_error(&b).contains("magic"));
    let mut b = bytes.clone();
    b[8..12].copy_from_slice(&7u32.to_le_bytes());
    assert!(parse_error(&b).contains("version 7"));
    // Counts larger than the file are refused before allocating.
    for at in [12, 16, 20] {
        let mut b = bytes.clone();
        b[at..at + 4].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(parse_error(&b).contains("need more bytes"), "{}", parse_error(&b));
    }
    // An index out of range: the first base face's first vertex.
    let faces_at = 24 + 24 * pm.n_base_vertices();
    let mut b = bytes.clone();
    b[faces_at..faces_at + 4].copy_from_slice(&1_000_000u32.to_le_bytes());
    assert!(parse_error(&b).contains("base face 0"));
    // A split vertex out of range.
    let splits_at = faces_at + 12 * pm.n_base_faces();
    let mut b = bytes.clone();
    b[splits_at..splits_at + 4].copy_from_slice(&1_000_000u32.to_le_bytes());
    assert!(parse_error(&b).contains("split 0"));
    // A non-finite position.
    let mut b = bytes.clone();
    b[24..32].copy_from_slice(&f64::NAN.to_le_bytes());
    assert!(parse_error(&b).contains("non-finite"));
    // Trailing bytes.
    let mut b = bytes;
    b.push(0);
    assert!(parse_error(&b).contains("after the last split"));
}

#[test]
fn hand_built_progressive_meshes_are_checked() {
    let (_, pm, _) = torus_pm();
    let mut splits = pm.splits().to_vec();
    splits[0].moved.push(1_000_000);
    let err = ProgressiveMesh::new(pm.base_positions.clone(), pm.base_faces.clone(), splits);
    assert!(matches!(err, Err(RemeshError::InvalidParameter { name: "progressive mesh", .. })));
    let ok =
        ProgressiveMesh::new(pm.base_positions.clone(), pm.base_faces.clone(), pm.splits.clone());
    assert_eq!(ok.unwrap(), pm);
}
