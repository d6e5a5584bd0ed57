//! End-to-end tests of `meridian simplify` and `meridian refine`.
#![allow(clippy::unwrap_used)]

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use meridian_mesh_core::{io, shapes};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("meridian-simplify-{name}-{}", std::process::id()));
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
    assert_eq!(j["hausdorff"].as_f64(), Some(0.0));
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
