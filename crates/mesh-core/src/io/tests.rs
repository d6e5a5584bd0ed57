//! Round trips, dev meshes, the bad-input corpus and fuzzing of every reader.

use std::path::{Path, PathBuf};

use nalgebra::{Point3, Vector3};
use proptest::prelude::*;

use super::*;
use crate::shapes;

/// A small mesh whose coordinates are exactly representable in f32 (STL and glTF store f32).
fn f32_mesh() -> TriMesh {
    let m = shapes::icosphere(1).expect("icosphere");
    let p = m.positions().iter().map(|p| p.map(|c| f64::from(c as f32))).collect();
    m.with_positions(p).expect("positions")
}

fn with_attrs(m: &TriMesh) -> TriMesh {
    let n = m.n_vertices();
    let attrs = VertexAttributes {
        normals: Some(m.positions().iter().map(|p| p.coords.normalize()).collect()),
        uvs: Some((0..n).map(|i| [i as f64 / 7.0, 1.0 / (i as f64 + 3.0)]).collect()),
        colors: None,
    };
    m.with_vertex_attributes(attrs).expect("attrs")
}

#[test]
fn round_trip_exact_for_every_format() {
    let ico = shapes::icosphere(2).expect("icosphere");
    for format in [Format::Obj, Format::Ply, Format::Off] {
        let bytes = write_bytes(&ico, format).expect("write");
        let back = read_bytes(&bytes, format, "t").expect("read");
        assert_eq!(back.positions(), ico.positions(), "{format:?}");
        assert_eq!(back.faces(), ico.faces(), "{format:?}");
    }
    let m = f32_mesh();
    // STL renumbers vertices by first appearance: the triangles must match corner for corner.
    let stl = read_bytes(&write_bytes(&m, Format::Stl).expect("w"), Format::Stl, "t").expect("r");
    assert_eq!(stl.n_vertices(), m.n_vertices());
    assert!((0..m.n_faces()).all(|f| stl.triangle(f) == m.triangle(f)));
    for format in [Format::Glb, Format::Gltf] {
        let bytes = write_bytes(&m, format).expect("write");
        let back = read_bytes(&bytes, format, "t").expect("read");
        assert_eq!(back.positions(), m.positions(), "{format:?}");
        assert_eq!(back.faces(), m.faces(), "{format:?}");
    }
}

#[test]
fn attributes_round_trip() {
    let m = with_attrs(&shapes::icosphere(1).expect("ico"));
    for format in [Format::Obj, Format::Ply] {
        let back = read_bytes(&write_bytes(&m, format).expect("w"), format, "t").expect("r");
        assert_eq!(back.attributes().normals, m.attributes().normals, "{format:?}");
        assert_eq!(back.attributes().uvs, m.attributes().uvs, "{format:?}");
    }
    let ascii =
        ply::write_ply(&m, &PlyWriteOptions { ascii: true, extra: vec![], ..Default::default() })
            .expect("w");
    assert!(ascii.starts_with(b"ply\nformat ascii"));
    let back = read_bytes(&ascii, Format::Ply, "t").expect("r");
    assert_eq!(back, m);
    // Colours: PLY stores uchar, OFF floats.
    let cols: Vec<[f32; 4]> =
        (0..m.n_vertices()).map(|i| [(i % 256) as f32 / 255.0, 0.0, 1.0, 1.0]).collect();
    let c = m
        .with_vertex_attributes(VertexAttributes {
            colors: Some(cols.clone()),
            ..Default::default()
        })
        .expect("c");
    for format in [Format::Ply, Format::Off] {
        let back = read_bytes(&write_bytes(&c, format).expect("w"), format, "t").expect("r");
        let got = back.attributes().colors.as_ref().expect("colours");
        assert!(
            got.iter().zip(&cols).all(|(a, b)| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-6)),
            "{format:?}"
        );
    }
}

#[test]
fn ply_big_endian_types_and_extra_properties() {
    let text = "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty int16 x\nproperty uchar y\nproperty float64 z\nproperty char junk\nelement face 1\nproperty uchar flags\nproperty list ushort uint16 vertex_index\nend_header\n";
    let mut b = text.as_bytes().to_vec();
    for (x, y, z) in [(0i16, 0u8, 0.0f64), (-2, 0, 0.5), (0, 9, -1.0)] {
        b.extend_from_slice(&x.to_be_bytes());
        b.push(y);
        b.extend_from_slice(&z.to_be_bytes());
        b.push(0x80);
    }
    b.push(7);
    b.extend_from_slice(&3u16.to_be_bytes());
    for i in [0u16, 1, 2] {
        b.extend_from_slice(&i.to_be_bytes());
    }
    let m = read_bytes(&b, Format::Ply, "be.ply").expect("read");
    assert_eq!(m.positions()[1], Point3::new(-2.0, 0.0, 0.5));
    assert_eq!(m.positions()[2], Point3::new(0.0, 9.0, -1.0));
    assert_eq!(m.faces(), &[[0, 1, 2]]);
    let ico = shapes::icosphere(0).expect("ico");
    let vals: Vec<f64> = (0..ico.n_vertices()).map(|i| i as f64 * 0.25).collect();
    let opts =
        PlyWriteOptions { ascii: false, extra: vec![("dist".into(), vals)], ..Default::default() };
    let bytes = ply::write_ply(&ico, &opts).expect("w");
    assert!(String::from_utf8_lossy(&bytes[..400]).contains("property double dist"));
    assert_eq!(read_bytes(&bytes, Format::Ply, "t").expect("r").faces(), ico.faces());
}

#[test]
fn tristrips_restart_and_alternate() {
    let text = "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\nproperty float z\nelement tristrips 1\nproperty list int int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 2 0\n1 2 0\n9 0 1 2 3 -1 2 3 4 5\n";
    let m = read_bytes(text.as_bytes(), Format::Ply, "s.ply").expect("read");
    assert_eq!(m.faces(), &[[0, 1, 2], [2, 1, 3], [2, 3, 4], [4, 3, 5]]);
    // All four triangles face +z: the strip's winding is kept.
    for f in 0..4 {
        let [a, b, c] = m.triangle(f);
        assert!((b - a).cross(&(c - a)).z > 0.0);
    }
}

#[test]
fn obj_features() {
    let text = "# c\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 5 5 5\nvn 0 0 1\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1/1 2/2/1 3/3/1 4/4/1\nf -5 -3 -2\n";
    let m = read_bytes(text.as_bytes(), Format::Obj, "o.obj").expect("read");
    assert_eq!(m.n_vertices(), 5, "unreferenced vertices are kept");
    assert_eq!(m.n_faces(), 3);
    assert_eq!(m.faces()[2], [0, 2, 3]);
    let n = m.attributes().normals.as_ref().expect("normals");
    assert_eq!(n[0], Vector3::new(0.0, 0.0, 1.0));
    assert_eq!(m.attributes().uvs.as_ref().expect("uvs")[2], [1.0, 1.0]);
    // A seam (one position with two UVs): no per-vertex UVs, the corners keep both.
    let seam = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nf 1/1 2/1 3/1\nf 1/2 3/1 2/1\n";
    let m = read_bytes(seam.as_bytes(), Format::Obj, "s.obj").expect("read");
    assert!(m.attributes().uvs.is_none());
    let (s, _) = read_seamed_bytes(seam.as_bytes(), Format::Obj, "s.obj").expect("read");
    assert_eq!(
        (s.uvs().expect("uvs").at(0, 0), s.uvs().expect("uvs").at(1, 0)),
        ([0.0, 0.0], [1.0, 0.0])
    );
}

#[test]
fn stl_ascii_welds_and_binary_solid_header_is_binary() {
    let text = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\nvertex -0 1 0\nendloop\nendfacet\nendsolid t\n";
    let m = read_bytes(text.as_bytes(), Format::Stl, "a.stl").expect("read");
    assert_eq!(m.n_vertices(), 4);
    assert_eq!(m.faces(), &[[0, 1, 2], [1, 3, 2]]);
    let mut bin = write_bytes(&m, Format::Stl).expect("write");
    bin[..6].copy_from_slice(b"solid ");
    assert_eq!(read_bytes(&bin, Format::Stl, "b.stl").expect("read"), m);
}

#[test]
fn glb_bakes_values_into_colors() {
    let m = f32_mesh();
    let v: Vec<f64> = m.positions().iter().map(|p| p.z).collect();
    let glb = write_glb(&m, Some(&v)).expect("w");
    let g = gltf::Gltf::from_slice(&glb).expect("valid glb");
    let prim = g.document.meshes().next().and_then(|m| m.primitives().next()).expect("prim");
    assert!(prim.get(&gltf::Semantic::Colors(0)).is_some());
    assert!(write_glb(&m, Some(&v[1..])).is_err());
}

#[test]
fn values_and_points_round_trip() {
    let dir = std::env::temp_dir().join(format!("meridian-io-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let m = shapes::icosphere(1).expect("ico");
    let a: Vec<f64> = (0..m.n_vertices()).map(|i| i as f64 / 3.0).collect();
    let b: Vec<f64> = a.iter().map(|x| -x).collect();
    let cols = [values::Column { name: "a", values: &a }, values::Column { name: "b", values: &b }];
    for ext in ["txt", "csv", "npy", "ply", "glb"] {
        let p = dir.join(format!("v.{ext}"));
        values::write_values(&p, &cols, Some(&m)).expect("write values");
    }
    let txt = std::fs::read_to_string(dir.join("v.csv")).expect("csv");
    assert!(txt.starts_with("# a,b\n0,-0\n"));
    let arr = npy::NpyArray::read(dir.join("v.npy")).expect("npy");
    assert_eq!(arr.shape, vec![m.n_vertices(), 2]);
    assert_eq!(arr.data.to_f64()[3], b[1]);
    // Points from every source give the mesh's vertices.
    write(dir.join("m.obj"), &m).expect("obj");
    write(dir.join("m.off"), &m).expect("off");
    write(dir.join("m.ply"), &m).expect("ply");
    let mut xyz = String::from("# x y z\n");
    let mut flat = Vec::new();
    for p in m.positions() {
        xyz.push_str(&format!("{}, {} {}\n", p.x, p.y, p.z));
        flat.extend_from_slice(&[p.x, p.y, p.z]);
    }
    std::fs::write(dir.join("p.txt"), xyz).expect("txt");
    npy::NpyArray { shape: vec![m.n_vertices(), 3], data: npy::NpyData::F64(flat) }
        .write(dir.join("p.npy"))
        .expect("npy");
    for f in ["m.obj", "m.off", "m.ply", "p.txt", "p.npy"] {
        let s = points::read_points(dir.join(f)).expect(f);
        assert_eq!(s.positions(), m.positions(), "{f}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

fn data_dir() -> Option<PathBuf> {
    let d = std::env::var_os("MERIDIAN_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/meshes"));
    d.is_dir().then_some(d)
}

#[test]
fn dev_meshes_read_with_manifest_counts() {
    let Some(d) = data_dir() else {
        eprintln!("dev meshes absent; skipped");
        return;
    };
    for (file, v, f) in [
        ("igea.ply", 134_345, 268_686),
        ("stanford-bunny.obj", 35_947, 69_451),
        ("halftunnel.off", 831, 1_568),
        ("fandisk.off", 7_229, 14_454),
        ("spot.obj", 2_930, 5_856),
        ("edge-cases/moebius.obj", 280, 448),
    ] {
        let m = read(d.join(file)).expect(file);
        assert_eq!((m.n_vertices(), m.n_faces()), (v, f), "{file}");
    }
    // Every dev mesh reads, and survives a write/read round trip through every lossless format.
    let mut files: Vec<PathBuf> = Vec::new();
    for dir in [d.clone(), d.join("edge-cases")] {
        for e in std::fs::read_dir(dir).expect("dir").flatten() {
            if Format::from_path(e.path()).is_ok() {
                files.push(e.path());
            }
        }
    }
    assert!(files.len() >= 17, "{} dev meshes", files.len());
    for path in files {
        let m = read(&path).unwrap_or_else(|e| panic!("{e}"));
        for format in [Format::Obj, Format::Ply, Format::Off] {
            let back = read_bytes(&write_bytes(&m, format).expect("w"), format, "t").expect("r");
            assert_eq!(back.positions(), m.positions(), "{} {format:?}", path.display());
            assert_eq!(back.faces(), m.faces(), "{} {format:?}", path.display());
        }
    }
}

fn bad_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testdata/bad")
}

#[test]
fn bad_corpus_gives_parse_errors() {
    let mut n = 0;
    for dir in std::fs::read_dir(bad_dir()).expect("testdata/bad") {
        for file in std::fs::read_dir(dir.expect("entry").path()).expect("format dir") {
            let path = file.expect("file").path();
            let result = if path.to_string_lossy().contains("/points/") {
                points::read_points(&path).map(|_| ())
            } else if matches!(path.extension().and_then(|e| e.to_str()), Some("npy")) {
                npy::NpyArray::read(&path).map(|_| ())
            } else {
                read(&path).map(|_| ())
            };
            match result {
                Err(MeshError::Parse { path: p, location, message }) => {
                    assert_eq!(p, path);
                    assert!(!location.is_empty() && !message.is_empty());
                }
                other => panic!("{}: expected a parse error, got {other:?}", path.display()),
            }
            n += 1;
        }
    }
    assert!(n >= 40, "corpus has only {n} files");
}

fn samples() -> Vec<(Format, Vec<u8>)> {
    let m = with_attrs(&f32_mesh());
    let mut v: Vec<(Format, Vec<u8>)> =
        Format::ALL.iter().map(|&f| (f, write_bytes(&m, f).expect("write"))).collect();
    v.push((
        Format::Ply,
        ply::write_ply(&m, &PlyWriteOptions { ascii: true, extra: vec![], ..Default::default() })
            .expect("w"),
    ));
    let mut stl_ascii = String::from("solid x\n");
    for f in 0..m.n_faces().min(6) {
        stl_ascii.push_str("facet normal 0 0 0\nouter loop\n");
        for p in m.triangle(f) {
            stl_ascii.push_str(&format!("vertex {} {} {}\n", p.x, p.y, p.z));
        }
        stl_ascii.push_str("endloop\nendfacet\n");
    }
    v.push((Format::Stl, stl_ascii.into_bytes()));
    v
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, .. ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..512), f in 0usize..6) {
        // Errors are one printable line: tokens echoed from the file have their control bytes
        // escaped.
        if let Err(e) = read_bytes(&bytes, Format::ALL[f], "fuzz") {
            prop_assert!(!e.to_string().chars().any(char::is_control), "{:?}", e.to_string());
        }
        let _ = npy::NpyArray::from_bytes(&bytes, "fuzz.npy");
        if let Err(e) = points::parse_text(&bytes, Path::new("fuzz.txt")) {
            prop_assert!(!e.to_string().chars().any(char::is_control), "{:?}", e.to_string());
        }
    }

    #[test]
    fn mutated_files_never_panic(
        which in 0usize..8,
        flips in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 0..6),
        cut in any::<prop::sample::Index>(),
        truncate in any::<bool>(),
    ) {
        let samples = samples();
        let (format, mut bytes) = samples[which % samples.len()].clone();
        for (i, b) in flips {
            let k = i.index(bytes.len());
            bytes[k] = b;
        }
        if truncate {
            bytes.truncate(cut.index(bytes.len()));
        }
        match read_bytes(&bytes, format, "fuzz") {
            // Whatever is accepted is a valid mesh.
            Ok(m) => prop_assert!(m.n_faces() > 0),
            Err(e) => prop_assert!(!e.to_string().chars().any(char::is_control), "{:?}", e.to_string()),
        }
        let npy_bytes = npy::NpyArray { shape: vec![2, 3], data: npy::NpyData::F64(vec![1.0; 6]) }.to_bytes();
        let k = cut.index(npy_bytes.len());
        let _ = npy::NpyArray::from_bytes(&npy_bytes[..k], "fuzz.npy");
    }
}

#[test]
fn control_bytes_of_a_bad_token_are_escaped() {
    let e = read_bytes(b"v 0 0 0\nv 1 0 0\nv 0 \x1b[31mred\x07 0\nf 1 2 3\n", Format::Obj, "c.obj")
        .unwrap_err()
        .to_string();
    assert!(!e.chars().any(char::is_control), "{e:?}");
    assert!(e.contains("\\u{1b}[31mred\\u{7}"), "{e}");
}

#[test]
fn a_byte_order_mark_is_skipped_in_every_text_mesh_format() {
    // The same 2×2 square (area 4) in each text format.
    let files: [(Format, &str); 4] = [
        (Format::Obj, "v 0 0 0\nv 2 0 0\nv 2 2 0\nv 0 2 0\nf 1 2 3\nf 1 3 4\n"),
        (Format::Off, "OFF\n4 2 0\n0 0 0\n2 0 0\n2 2 0\n0 2 0\n3 0 1 2\n3 0 2 3\n"),
        (
            Format::Ply,
            "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n\
             property float z\nelement face 2\nproperty list uchar int vertex_indices\n\
             end_header\n0 0 0\n2 0 0\n2 2 0\n0 2 0\n3 0 1 2\n3 0 2 3\n",
        ),
        (
            Format::Stl,
            "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 2 0 0\n\
             vertex 2 2 0\nendloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n\
             vertex 2 2 0\nvertex 0 2 0\nendloop\nendfacet\nendsolid s\n",
        ),
    ];
    for (format, text) in files {
        let mut bom = b"\xEF\xBB\xBF".to_vec();
        bom.extend_from_slice(text.as_bytes());
        let m = read_bytes(&bom, format, "bom").unwrap();
        assert_eq!(m.n_faces(), 2, "{format:?}");
        assert!((crate::geometry::total_area(&m) - 4.0).abs() < 1e-12, "{format:?}");
    }
}
