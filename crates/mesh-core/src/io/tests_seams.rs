//! Per-corner attributes through every format: read → write → read keeps UVs and seams.

use std::path::{Path, PathBuf};

use nalgebra::Vector3;

use super::*;
use crate::seamed::CornerAttribute;
use crate::shapes;

/// 8 × 4 torus: its UVs are multiples of 1/8 and 1/4, exact in f32, so glTF keeps them bit for
/// bit.
const NU: u32 = 8;
const NV: u32 = 4;

fn torus() -> SeamedMesh {
    shapes::textured_torus(1.0, 0.25, NU, NV).expect("torus")
}

/// The UV of every face corner, in face order.
fn corner_uvs(s: &SeamedMesh) -> Vec<[f64; 2]> {
    let uv = s.uvs().expect("uvs");
    (0..s.mesh().n_faces()).flat_map(|f| (0..3).map(move |k| uv.at(f, k))).collect()
}

#[test]
fn obj_keeps_corner_tables_and_seams_exactly() {
    let t = torus();
    assert_eq!(t.uv_seam_edges().len(), (NU + NV) as usize);
    let (bytes, warnings) = write_seamed_bytes(&t, Format::Obj).expect("write");
    assert!(warnings.is_empty(), "{warnings:?}");
    let (back, warnings) = read_seamed_bytes(&bytes, Format::Obj, "t.obj").expect("read");
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(back.mesh().positions(), t.mesh().positions());
    assert_eq!(back.mesh().faces(), t.mesh().faces());
    assert_eq!(back.uvs(), t.uvs(), "same table, same corner indices");
    assert_eq!(back.uv_seam_edges(), t.uv_seam_edges());
    // The welded mesh has no per-vertex UVs (they have seams) but keeps its closed topology.
    assert!(back.mesh().attributes().uvs.is_none());
    assert!(back.mesh().topology().is_closed());
}

#[test]
fn ply_and_gltf_split_the_seams_and_keep_every_corner_uv() {
    let t = torus();
    let split_vertices = ((NU + 1) * (NV + 1)) as usize;
    for format in [Format::Ply, Format::Glb, Format::Gltf] {
        let (bytes, warnings) = write_seamed_bytes(&t, format).expect("write");
        assert!(warnings.is_empty(), "{format:?}: {warnings:?}");
        let (back, _) = read_seamed_bytes(&bytes, format, "t").expect("read");
        // One vertex per UV grid point; the seams become boundaries (two edges per seam edge).
        assert_eq!(back.mesh().n_vertices(), split_vertices, "{format:?}");
        assert_eq!(back.mesh().faces().len(), t.mesh().n_faces(), "{format:?}");
        let boundary: usize =
            back.mesh().topology().boundary_loops().iter().map(|l| l.edges.len()).sum();
        assert_eq!(boundary, 2 * (NU + NV) as usize, "{format:?}");
        assert_eq!(corner_uvs(&back), corner_uvs(&t), "{format:?}");
        for f in 0..t.mesh().n_faces() {
            let (a, b) = (back.mesh().triangle(f), t.mesh().triangle(f));
            for k in 0..3 {
                assert!((a[k] - b[k]).norm() < 1e-6, "{format:?} face {f}");
            }
        }
    }
}

#[test]
fn obj_polygons_carry_their_corner_attributes() {
    // A quad whose corners have distinct UVs and normals, then a triangle reusing vertex 1 with
    // another UV (a seam at vertex 1).
    let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n\
                vn 0 0 1\nvn 0 0 -1\nf 1/1/1 2/2/1 3/3/1 4/4/1\nf 3/5/2 2/5/2 4/5/2\n";
    let (m, warnings) = read_seamed_bytes(text.as_bytes(), Format::Obj, "q.obj").expect("read");
    assert!(warnings.is_empty());
    assert_eq!(m.mesh().n_faces(), 3);
    let uv = m.uvs().expect("uvs");
    let table = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
    for (f, face) in m.mesh().faces().iter().enumerate().take(2) {
        for k in 0..3 {
            // In the quad, vertex i has UV i.
            assert_eq!(uv.at(f, k), table[face[k] as usize], "face {f} corner {k}");
        }
    }
    assert_eq!(uv.at(2, 0), [0.5, 0.5]);
    let n = m.normals().expect("normals");
    assert_eq!(n.at(0, 1), Vector3::new(0.0, 0.0, 1.0));
    assert_eq!(n.at(2, 2), Vector3::new(0.0, 0.0, -1.0));
    // Per-vertex values only where a position has one: none here for UVs (every vertex of the
    // last face has two).
    assert!(m.mesh().attributes().uvs.is_none());
}

#[test]
fn partial_and_unstorable_attributes_are_warnings() {
    let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nf 1/1 2/1 3/1\nf 2 4 3\n";
    let (m, warnings) = read_seamed_bytes(text.as_bytes(), Format::Obj, "p.obj").expect("read");
    assert!(m.uvs().is_none());
    assert_eq!(warnings.len(), 1);
    assert!(warnings[0].contains("1 of 6 face corners have no `vt`"), "{}", warnings[0]);
    // Corners without `vt` whose vertex has one value elsewhere take it.
    let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nf 1/1 2/2 3/1\nf 2 4/2 3\n";
    let (m, warnings) = read_seamed_bytes(text.as_bytes(), Format::Obj, "p.obj").expect("read");
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(m.uvs().expect("uvs").indices()[1], [1, 1, 0]);
    let t = torus();
    let (_, w) = write_seamed_bytes(&t, Format::Off).expect("off");
    assert_eq!(w, vec!["off files cannot store texture coordinates: not written".to_string()]);
    let (_, w) = write_seamed_bytes(&t, Format::Stl).expect("stl");
    assert_eq!(w.len(), 1);
    // Nothing to lose, nothing said.
    let plain = SeamedMesh::from_mesh(shapes::icosphere(1).expect("ico"));
    assert!(write_seamed_bytes(&plain, Format::Stl).expect("stl").1.is_empty());
}

#[test]
fn colours_survive_obj_ply_and_glb() {
    let m = shapes::icosphere(1).expect("ico");
    let colors: Vec<[f32; 4]> =
        (0..m.n_vertices()).map(|i| [i as f32 / 64.0, 0.5, 1.0 - i as f32 / 64.0, 1.0]).collect();
    let m = m
        .with_vertex_attributes(VertexAttributes {
            colors: Some(colors.clone()),
            ..Default::default()
        })
        .expect("attrs");
    for format in [Format::Obj, Format::Ply, Format::Glb] {
        let back = read_bytes(&write_bytes(&m, format).expect("w"), format, "c").expect("r");
        let got = back.attributes().colors.as_ref().unwrap_or_else(|| panic!("{format:?}"));
        // PLY stores uchar: within half a step of 1/255.
        for (a, b) in got.iter().zip(&colors) {
            assert!((0..4).all(|k| (a[k] - b[k]).abs() <= 0.5 / 255.0 + 1e-6), "{format:?}");
        }
    }
}

#[test]
fn corner_tables_are_checked() {
    let m = shapes::icosphere(0).expect("ico");
    let bad =
        CornerAttribute::new(vec![[0.0, 0.0]; 3], vec![[0, 1, 2]; m.n_faces() - 1]).expect("ok");
    assert!(SeamedMesh::new(m, Some(bad), None).is_err());
}

fn data_dir() -> Option<PathBuf> {
    let d = std::env::var_os("MERIDIAN_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/meshes"));
    d.is_dir().then_some(d)
}

#[test]
fn spot_keeps_all_its_uvs_through_obj_and_glb() {
    let Some(d) = data_dir() else {
        eprintln!(
            "dev meshes absent ($MERIDIAN_DATA or ../shared/meshes); spot round trip skipped"
        );
        return;
    };
    let (spot, warnings) = read_seamed(d.join("spot.obj")).expect("spot");
    assert!(warnings.is_empty(), "{warnings:?}");
    let uv = spot.uvs().expect("spot has UVs");
    assert_eq!(uv.values().len(), 3_225);
    assert!(!spot.uv_seam_edges().is_empty(), "spot has seams");
    let (bytes, _) = write_seamed_bytes(&spot, Format::Obj).expect("write");
    let (back, _) = read_seamed_bytes(&bytes, Format::Obj, "spot.obj").expect("read");
    assert_eq!(back.uvs(), spot.uvs());
    assert_eq!(back.uv_seam_edges(), spot.uv_seam_edges());
    assert_eq!(back.mesh().faces(), spot.mesh().faces());
    // GLB: one vertex per distinct (vertex, UV), every corner's UV within f32 precision.
    let (bytes, _) = write_seamed_bytes(&spot, Format::Glb).expect("glb");
    let (glb, _) = read_seamed_bytes(&bytes, Format::Glb, "spot.glb").expect("read glb");
    assert_eq!(glb.mesh().n_vertices(), spot.split().expect("split").mesh.n_vertices());
    for (a, b) in corner_uvs(&glb).iter().zip(corner_uvs(&spot)) {
        assert!((a[0] - b[0]).abs() < 1e-6 && (a[1] - b[1]).abs() < 1e-6);
    }
}
