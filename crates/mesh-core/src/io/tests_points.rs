//! Point-cloud IO: round trips through every format, malformed input, mesh files as clouds.

use std::path::Path;

use nalgebra::{Point3, Vector3};
use proptest::prelude::*;

use super::ply::{PlyWriteOptions, write_ply_cloud};
use super::points::{
    PointFormat, parse_text, read_points, read_points_bytes, write_points, write_points_bytes,
};
use super::{Format, write_bytes};
use crate::error::MeshError;
use crate::point_cloud::PointCloud;

const WRITABLE: [PointFormat; 6] = [
    PointFormat::Ply,
    PointFormat::Obj,
    PointFormat::Xyz,
    PointFormat::Pts,
    PointFormat::Csv,
    PointFormat::Npy,
];

fn cloud(n: usize) -> PointCloud {
    let p: Vec<_> = (0..n)
        .map(|i| {
            let t = i as f64 * 0.731;
            Point3::new(t.sin() * 1e3, (t * 1.3).cos() / 7.0, -t * 1e-9)
        })
        .collect();
    PointCloud::new(p).expect("cloud")
}

fn with_normals(c: &PointCloud) -> PointCloud {
    let n = (0..c.len()).map(|i| Vector3::new(1.0, i as f64 * 0.1, -0.3)).collect();
    c.with_normals(n).expect("normals")
}

/// Colours on the 1/255 grid (PLY stores `uchar`), alpha 1 (OBJ stores none).
fn with_colors(c: &PointCloud) -> PointCloud {
    let col = (0..c.len())
        .map(|i| [(i % 256) as f32 / 255.0, ((i * 7) % 256) as f32 / 255.0, 1.0, 1.0])
        .collect();
    c.with_colors(col).expect("colours")
}

fn parse_err_at(r: Result<PointCloud, MeshError>) -> String {
    match r {
        Err(MeshError::Parse { location, message, .. }) => format!("{location}: {message}"),
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn every_format_round_trips_bit_for_bit() {
    let plain = cloud(300);
    for c in [plain.clone(), with_normals(&plain)] {
        for format in WRITABLE {
            let bytes = write_points_bytes(&c, format).expect("write");
            let back = read_points_bytes(&bytes, format, "t").expect("read");
            assert_eq!(back, c, "{format:?} normals: {}", c.normals().is_some());
        }
        let ascii = write_ply_cloud(
            &c,
            &PlyWriteOptions { ascii: true, extra: vec![], ..Default::default() },
        )
        .expect("w");
        assert!(ascii.starts_with(b"ply\nformat ascii"));
        assert_eq!(read_points_bytes(&ascii, PointFormat::Ply, "a.ply").expect("r"), c);
    }
    // Colours: PLY (ascii and binary) and OBJ keep them.
    for c in [with_colors(&plain), with_colors(&with_normals(&plain))] {
        for ascii in [false, true] {
            let b = write_ply_cloud(
                &c,
                &PlyWriteOptions { ascii, extra: vec![], ..Default::default() },
            )
            .expect("w");
            assert_eq!(read_points_bytes(&b, PointFormat::Ply, "c.ply").expect("r"), c);
        }
        let b = write_points_bytes(&c, PointFormat::Obj).expect("w");
        assert_eq!(read_points_bytes(&b, PointFormat::Obj, "c.obj").expect("r"), c);
        // Text and npy drop colours (documented), keep the rest.
        let b = write_points_bytes(&c, PointFormat::Csv).expect("w");
        assert_eq!(
            read_points_bytes(&b, PointFormat::Csv, "c.csv").expect("r"),
            c.without_colors()
        );
    }
}

#[test]
fn files_on_disk_choose_their_format_by_extension() {
    let dir = std::env::temp_dir().join(format!("meridian-points-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let c = with_normals(&cloud(50));
    for ext in ["ply", "obj", "xyz", "pts", "txt", "csv", "npy", "PLY"] {
        let path = dir.join(format!("c.{ext}"));
        write_points(&path, &c).expect(ext);
        assert_eq!(read_points(&path).expect(ext), c, "{ext}");
    }
    let pts = std::fs::read_to_string(dir.join("c.pts")).expect("pts");
    assert!(pts.starts_with("50\n"));
    assert!(matches!(
        write_points(dir.join("c.stl"), &c),
        Err(MeshError::UnsupportedFormat { .. })
    ));
    assert!(matches!(read_points(dir.join("c.las")), Err(MeshError::UnsupportedFormat { .. })));
    // A mesh file read as a point cloud gives its vertices (and vertex normals when present).
    let mesh = crate::shapes::icosphere(2).expect("sphere");
    let normals = crate::geometry::vertex_normals(&mesh, crate::geometry::NormalWeighting::Area);
    let attrs = crate::VertexAttributes { normals: Some(normals.clone()), ..Default::default() };
    let mesh = mesh.with_vertex_attributes(attrs).expect("attrs");
    for f in [Format::Ply, Format::Obj, Format::Off, Format::Stl, Format::Glb] {
        let path = dir.join(format!("m.{}", f.extension()));
        std::fs::write(&path, write_bytes(&mesh, f).expect("mesh")).expect("write");
        let c = read_points(&path).expect("points");
        assert_eq!(c.len(), mesh.n_vertices(), "{f:?}");
        if f == Format::Stl {
            // Triangle soup: its corners are welded back, numbered in order of first use.
            continue;
        }
        // glTF stores f32 coordinates.
        let tol = if f == Format::Glb { 1e-6 } else { 0.0 };
        assert!(
            c.positions().iter().zip(mesh.positions()).all(|(a, b)| (a - b).norm() <= tol),
            "{f:?}"
        );
        if matches!(f, Format::Ply | Format::Obj) {
            let n = c.normals().expect("vertex normals");
            assert!(n.iter().zip(&normals).all(|(a, b)| (a - b).norm() < 1e-15), "{f:?}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn text_conventions() {
    let t = |s: &str| parse_text(s.as_bytes(), Path::new("t.xyz"));
    // BOM, CRLF, tabs, commas, comments, blank lines, and a count line.
    let c = t("\u{feff}# scan\r\n2\r\n1\t2\t3\r\n\r\n 4, 5, 6 # trailing text is not a comment\n");
    assert!(c.is_err());
    let c = t("\u{feff}# scan\r\n2\r\n1\t2\t3\r\n\r\n 4, 5, 6\n").expect("read");
    assert_eq!(c.positions(), &[Point3::new(1.0, 2.0, 3.0), Point3::new(4.0, 5.0, 6.0)]);
    assert!(c.normals().is_none());
    let c = t("0 0 0 0 0 3\n1 0 0 0 0 -2\n").expect("normals");
    assert_eq!(c.normals().expect("n"), &[Vector3::z(), -Vector3::z()]);
    assert_eq!(
        parse_err_at(t("3\n1 2 3\n")),
        "line 1: the count line says 3 points, the file has 1"
    );
    assert_eq!(
        parse_err_at(t("1 2 3\n# c\n0 0 0 0 0 0\n")),
        "line 3: 6 columns; earlier rows have 3"
    );
    assert_eq!(parse_err_at(t("1 2 3 0 0 1\n4 5 6 0 0 0\n")), "line 2: zero or non-finite normal");
    assert!(parse_err_at(t("1 2 3 4 5 6 7\n")).starts_with("line 1: more than 6 columns"));
    assert!(parse_err_at(t("1 2\n")).starts_with("line 1: 2 columns"));
    assert!(parse_err_at(t("1 2 x\n")).contains("`x`"));
    assert_eq!(parse_err_at(t("1 2 inf\n")), "line 1: non-finite value");
    assert_eq!(parse_err_at(t("# nothing\n\n")), "file: no points");
}

#[test]
fn malformed_clouds_are_parse_errors_naming_the_element() {
    let ply = b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n\
property float z\nproperty float nx\nproperty float ny\nproperty float nz\nend_header\n\
0 0 0 0 0 1\n1 0 0 0 0 0\n";
    assert_eq!(
        parse_err_at(read_points_bytes(ply, PointFormat::Ply, "z.ply")),
        "vertex 1: zero or non-finite normal"
    );
    let mut bom = super::source::BOM.to_vec();
    bom.extend_from_slice(&ply[..ply.len() - 12]);
    bom.extend_from_slice(b"1 0 0 0 1 0\n");
    assert_eq!(read_points_bytes(&bom, PointFormat::Ply, "bom.ply").expect("bom").len(), 2);
    // A binary header promising more vertices than the file holds: an error, not an allocation.
    let huge =
        b"ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n\
property float y\nproperty float z\nend_header\n\0\0\0\0";
    assert!(parse_err_at(read_points_bytes(huge, PointFormat::Ply, "h.ply")).contains("truncated"));
    let empty = b"ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    assert_eq!(
        parse_err_at(read_points_bytes(empty, PointFormat::Ply, "e.ply")),
        "file: no points"
    );
    let npy = super::npy::NpyArray { shape: vec![0, 3], data: super::npy::NpyData::F64(vec![]) };
    assert!(
        parse_err_at(read_points_bytes(&npy.to_bytes(), PointFormat::Npy, "e.npy"))
            .contains("no points")
    );
    let npy =
        super::npy::NpyArray { shape: vec![1, 6], data: super::npy::NpyData::F64(vec![0.0; 6]) };
    assert_eq!(
        parse_err_at(read_points_bytes(&npy.to_bytes(), PointFormat::Npy, "z.npy")),
        "row 0: zero or non-finite normal"
    );
    // OBJ without faces pairs vn with v only when the counts agree.
    let obj = b"v 0 0 0\nv 1 0 0\nvn 0 0 1\n";
    assert!(read_points_bytes(obj, PointFormat::Obj, "o.obj").expect("obj").normals().is_none());
    let obj = b"v 0 0 0\nv 1 0 0\nvn 0 0 1\nvn 0 1 0\n";
    let c = read_points_bytes(obj, PointFormat::Obj, "o.obj").expect("obj");
    assert_eq!(c.normals().expect("paired"), &[Vector3::z(), Vector3::y()]);
    assert!(matches!(
        write_points_bytes(&c, PointFormat::Mesh(Format::Stl)),
        Err(MeshError::InvalidArgument(_))
    ));
}

fn arb_cloud() -> impl Strategy<Value = PointCloud> {
    let point = (-1e6f64..1e6, -1e-6f64..1e-6, any::<i32>());
    (proptest::collection::vec(point, 1..40), any::<bool>()).prop_map(|(v, normals)| {
        let p = v.iter().map(|&(a, b, c)| Point3::new(a, b, f64::from(c))).collect();
        let c = PointCloud::new(p).expect("finite");
        if normals {
            let n = v.iter().map(|&(a, b, _)| Vector3::new(b, 1.0, a)).collect();
            c.with_normals(n).expect("non-zero")
        } else {
            c
        }
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]

    #[test]
    fn random_clouds_round_trip(c in arb_cloud(), f in 0usize..WRITABLE.len()) {
        let bytes = write_points_bytes(&c, WRITABLE[f]).expect("write");
        prop_assert_eq!(read_points_bytes(&bytes, WRITABLE[f], "p").expect("read"), c);
    }

    #[test]
    fn random_bytes_never_panic_as_points(bytes in proptest::collection::vec(any::<u8>(), 0..256), f in 0usize..WRITABLE.len()) {
        if let Ok(c) = read_points_bytes(&bytes, WRITABLE[f], "fuzz") {
            prop_assert!(!c.is_empty());
        }
    }
}
