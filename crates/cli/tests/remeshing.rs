//! End-to-end tests of the remeshing verbs: `meridian simplify`, `refine`, `remesh` and
//! `fill-holes`.
#![allow(clippy::unwrap_used)]

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use meridian_mesh_core::{TriMesh, io, shapes};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("meridian-remeshing-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn meridian<S: AsRef<OsStr>>(args: &[S]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_meridian")).args(args).output().unwrap()
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "stderr: {}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

fn failure(o: &Output) -> String {
    assert!(!o.status.success(), "stdout: {}", String::from_utf8_lossy(&o.stdout));
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn p(path: &Path) -> &OsStr {
    path.as_os_str()
}

#[test]
fn simplify_writes_the_mesh_and_a_progressive_mesh_that_refine_reads() {
    let d = dir("pm");
    let (input, out, pm) = (d.join("sphere.obj"), d.join("small.ply"), d.join("sphere.pm"));
    let sphere = shapes::icosphere(3).unwrap(); // 1280 faces
    io::write(&input, &sphere).unwrap();
    let j = json(&meridian(&[
        OsStr::new("simplify"),
        p(&input),
        OsStr::new("--faces"),
        OsStr::new("300"),
        OsStr::new("--out"),
        p(&out),
        OsStr::new("--progressive"),
        p(&pm),
        OsStr::new("--json"),
    ]));
    assert_eq!(j["faces_before"], 1280);
    let after = j["faces_after"].as_u64().unwrap();
    assert!((299..=300).contains(&after), "{j}");
    let h = j["hausdorff"].as_f64().unwrap();
    assert!(h > 0.0 && h < 0.05 && j["mean_distance"].as_f64().unwrap() < h, "{j}");
    assert!(j["min_angle_deg"].as_f64().unwrap() > 10.0, "{j}");
    let small = io::read(&out).unwrap();
    assert_eq!(small.n_faces() as u64, after);
    assert!(small.topology().is_closed() && small.topology().is_manifold());
    assert!(small.topology().is_consistently_oriented());
    // Refined to the full level: the input surface again, at distance 0.
    let full = d.join("full.obj");
    let args = |faces: &str, out: &Path| {
        meridian(&[
            OsStr::new("refine"),
            p(&pm),
            OsStr::new("--faces"),
            OsStr::new(faces),
            OsStr::new("--out"),
            p(out),
            OsStr::new("--json"),
        ])
    };
    let j = json(&args("1280", &full));
    assert_eq!((j["faces_after"].as_u64(), j["base_faces"].as_u64()), (Some(1280), Some(after)));
    assert!(j["hausdorff"].as_f64().unwrap() < 1e-12, "{j}");
    assert_eq!(io::read(&full).unwrap().n_faces(), 1280);
    // A level in between.
    let mid = d.join("mid.obj");
    let j = json(&args("700", &mid));
    let faces = j["faces_after"].as_u64().unwrap();
    assert!((699..=700).contains(&faces), "{j}");
    // Outside the levels: an error naming the range.
    let e = failure(&args("10", &mid));
    assert!(e.contains("faces") && e.contains(&format!("from {after}")), "{e}");
    // A corrupt file: an error naming it.
    std::fs::write(&pm, b"MERIDPM\0\x01\0\0\0").unwrap();
    let e = failure(&args("700", &mid));
    assert!(e.contains("sphere.pm"), "{e}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn simplify_keeps_uv_seams_of_an_obj_and_takes_a_ratio() {
    let d = dir("uv");
    let (input, out) = (d.join("torus.obj"), d.join("small.obj"));
    let torus = shapes::textured_torus(1.0, 0.4, 24, 12).unwrap(); // 576 faces, 36 seam edges
    io::write_seamed(&input, &torus).unwrap();
    let o = meridian(&[
        OsStr::new("simplify"),
        p(&input),
        OsStr::new("--ratio"),
        OsStr::new("0.25"),
        OsStr::new("--out"),
        p(&out),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("576 faces -> 144") && text.contains("UV seam edges: 36 ->"), "{text}");
    assert!(text.contains("Hausdorff") && text.contains("angle < 10°"), "{text}");
    let (back, _) = io::read_seamed(&out).unwrap();
    assert_eq!(back.mesh().n_faces(), 144);
    assert!(back.uvs().is_some() && !back.uv_seam_edges().is_empty());
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bad_targets_and_inputs_are_one_line_errors() {
    let d = dir("bad");
    let (input, out) = (d.join("s.off"), d.join("o.off"));
    io::write(&input, &shapes::icosphere(1).unwrap()).unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec![OsStr::new("simplify"), p(&input), OsStr::new("--out"), p(&out)];
        args.extend(extra.iter().map(OsStr::new));
        meridian(&args)
    };
    assert!(failure(&run(&["--faces", "0"])).contains("target_faces"));
    assert!(failure(&run(&["--faces", "80"])).contains("input has 80 faces"));
    assert!(failure(&run(&["--ratio", "1.5"])).contains("--ratio"));
    assert!(failure(&run(&["--faces", "10", "--max-error", "NaN"])).contains("max_error"));
    assert!(!failure(&run(&[])).is_empty());
    // A pinched vertex: refused, naming it.
    let bowtie = d.join("bowtie.obj");
    std::fs::write(&bowtie, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv -1 0 0\nv -1 -1 0\nf 1 2 3\nf 1 4 5\n")
        .unwrap();
    let e = failure(&meridian(&[
        OsStr::new("simplify"),
        p(&bowtie),
        OsStr::new("--faces"),
        OsStr::new("1"),
        OsStr::new("--out"),
        p(&out),
    ]));
    assert!(e.contains("bowtie.obj") && e.contains("pinched"), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
    std::fs::remove_dir_all(&d).ok();
}

fn s(path: &Path) -> &str {
    path.to_str().unwrap()
}

fn assert_closed_manifold(m: &TriMesh) {
    let t = m.topology();
    assert!(t.is_closed() && t.is_manifold() && t.is_consistently_oriented());
}

#[test]
fn remesh_reaches_the_target_and_improves_the_triangles() {
    let d = dir("iso");
    let (input, out) = (d.join("sphere.obj"), d.join("iso.ply"));
    // A sphere of stretched triangles: scaled in z, so its angles are poor.
    let sphere = shapes::icosphere(3).unwrap();
    let squashed = sphere
        .with_positions(
            sphere
                .positions()
                .iter()
                .map(|p| meridian_mesh_core::nalgebra::Point3::new(p.x, p.y, 0.3 * p.z))
                .collect(),
        )
        .unwrap();
    io::write(&input, &squashed).unwrap();
    let j = json(&meridian(&[
        "remesh",
        s(&input),
        "--faces",
        "2000",
        "--features",
        "off",
        "--out",
        s(&out),
        "--json",
    ]));
    let after = j["faces_after"].as_u64().unwrap();
    assert!((1400..=2800).contains(&after), "{j}");
    let (before_angle, after_angle) =
        (j["min_angle_before_deg"].as_f64().unwrap(), j["min_angle_after_deg"].as_f64().unwrap());
    assert!(after_angle > 25.0 && after_angle > before_angle, "{j}");
    assert!(j["hausdorff"].as_f64().unwrap() < 0.02, "{j}");
    let m = io::read(&out).unwrap();
    assert_eq!(m.n_faces() as u64, after);
    assert_closed_manifold(&m);

    // The text summary names the target and the angles.
    let o = meridian(&["remesh", s(&input), "--edge-length", "0.1", "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("edge length 0.1") && text.contains("min angle"), "{text}");
}

#[test]
fn fill_holes_closes_small_loops_and_keeps_large_ones() {
    let d = dir("holes");
    let (input, out) = (d.join("holed.obj"), d.join("filled.obj"));
    let sphere = shapes::icosphere(4).unwrap();
    let p = sphere.positions();
    // Two holes: a small one at +x, a large one around -z.
    let faces: Vec<[u32; 3]> = sphere
        .faces()
        .iter()
        .copied()
        .filter(|f| {
            let all = |g: &dyn Fn(usize) -> bool| f.iter().all(|&v| g(v as usize));
            !all(&|v| p[v].x > 0.93) && !all(&|v| p[v].z < -0.6)
        })
        .collect();
    let holed = TriMesh::new(p.to_vec(), faces).unwrap();
    let loops: Vec<usize> =
        holed.topology().boundary_loops().iter().map(|l| l.edges.len()).collect();
    assert_eq!(loops.len(), 2, "{loops:?}");
    io::write(&input, &holed).unwrap();
    let small = *loops.iter().min().unwrap();
    let large = *loops.iter().max().unwrap();
    let max = ((small + large) / 2).to_string();
    let j = json(&meridian(&[
        "fill-holes",
        s(&input),
        "--max-edges",
        &max,
        "--out",
        s(&out),
        "--json",
    ]));
    assert_eq!(
        (j["loops"].as_u64(), j["filled"].as_u64(), j["closed"].as_bool()),
        (Some(2), Some(1), Some(false)),
        "{j}"
    );
    let m = io::read(&out).unwrap();
    assert_eq!(m.topology().boundary_loops().len(), 1);
    assert_eq!(m.topology().boundary_loops()[0].edges.len(), large);

    // With the default limit both close, and the surface is a sphere again.
    let j = json(&meridian(&["fill-holes", s(&input), "--out", s(&out), "--json"]));
    assert_eq!((j["filled"].as_u64(), j["closed"].as_bool()), (Some(2), Some(true)), "{j}");
    let m = io::read(&out).unwrap();
    assert_closed_manifold(&m);
    assert_eq!(m.topology().euler_characteristic(), 2);
    let off = m.positions().iter().map(|q| (q.coords.norm() - 1.0).abs()).fold(0.0, f64::max);
    // The bi-Laplacian patch bulges like the sphere: far closer than the flat cap (0.4 off).
    assert!(off < 0.1, "patch {off} off the sphere");
}

#[test]
fn remesh_and_fill_holes_refuse_bad_targets_in_one_line() {
    let d = dir("bad-targets");
    let (input, out) = (d.join("sphere.obj"), d.join("out.obj"));
    io::write(&input, &shapes::icosphere(2).unwrap()).unwrap();
    for (args, expect) in [
        (vec!["remesh", s(&input), "--edge-length", "0", "--out", s(&out)], "edge_length"),
        (vec!["remesh", s(&input), "--edge-length", "NaN", "--out", s(&out)], "edge_length"),
        (vec!["remesh", s(&input), "--faces", "0", "--out", s(&out)], "faces"),
        (
            vec![
                "remesh",
                s(&input),
                "--edge-length",
                "0.1",
                "--features",
                "200",
                "--out",
                s(&out),
            ],
            "feature",
        ),
        (vec!["remesh", s(&input), "--edge-length", "1e-9", "--out", s(&out)], "edge length"),
        (vec!["fill-holes", s(&input), "--max-edges", "2", "--out", s(&out)], "max_edges"),
    ] {
        let e = failure(&meridian(&args));
        assert!(e.starts_with("meridian: ") && e.trim_end().lines().count() == 1, "{args:?}: {e}");
        assert!(e.contains(expect), "{args:?}: {e}");
        assert!(!e.contains("panicked"), "{e}");
    }
    // Neither verb needs a remedy for a missing input beyond naming it.
    let e = failure(&meridian(&["remesh", "no-such.obj", "--faces", "10", "--out", s(&out)]));
    assert!(e.contains("no-such.obj"), "{e}");
    // Remeshing needs exactly one target.
    let e = failure(&meridian(&["remesh", s(&input), "--out", s(&out)]));
    assert!(e.contains("--edge-length") || e.contains("--faces"), "{e}");
}
