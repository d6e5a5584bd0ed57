//! Hostile input, end to end (issue 23): every run either gives a right answer or fails with one
//! line naming the cause and what to change; none panics, aborts, allocates without bound or
//! writes a wrong number with exit status 0.
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use meridian_mesh_core::nalgebra::Point3;
use meridian_mesh_core::{TriMesh, io, shapes};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("meridian-hostile-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_meridian")).args(args).output().unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The run failed with exactly one line on stderr containing every needle, and no panic.
fn refused(o: &Output, needles: &[&str]) -> String {
    let e = stderr(o);
    assert!(!o.status.success(), "exit 0, stderr `{e}`");
    assert!(!e.contains("panicked") && !e.contains("memory allocation"), "{e}");
    assert_eq!(e.trim_end().lines().count(), 1, "not one line: `{e}`");
    for n in needles {
        assert!(e.contains(n), "stderr `{e}` lacks `{n}`");
    }
    e
}

fn succeeded(o: &Output) -> String {
    assert!(o.status.success(), "stderr: {}", stderr(o));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Rows of numbers of a `.txt` output (comment lines skipped).
fn rows(path: &Path) -> Vec<Vec<f64>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| l.split_whitespace().map(|x| x.parse().unwrap()).collect())
        .collect()
}

fn sphere(d: &Path, name: &str) -> PathBuf {
    let p = d.join(name);
    io::write(&p, &shapes::icosphere(2).unwrap()).unwrap();
    p
}

#[test]
fn negative_numbers_after_a_space_are_values_not_flags() {
    let d = dir("negative");
    let mesh = sphere(&d, "s.obj");
    let out = d.join("o.obj");
    // Before: "unexpected argument '-0' found" and six lines of usage. Now the value reaches the
    // check that judges it.
    let o = run(&["fair", s(&mesh), s(&out), "--method", "taubin", "--nu", "-0.6"]);
    refused(&o, &["`nu`", "-0.6"]);
    let o = run(&["fair", s(&mesh), s(&out), "--method", "energy", "--step", "-1"]);
    refused(&o, &["`step`", "-1"]);
    // A negative vertex index is a usage error naming the option, in one line.
    let o = run(&["geodesic", s(&mesh), "--source", "-1", "--out", s(&d.join("d.txt"))]);
    refused(&o, &["--source", "-1", "(see `meridian geodesic --help`)"]);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn usage_errors_are_one_line_with_a_pointer_to_help() {
    for args in [
        &["fair"][..],
        &["inside", "m.obj", "--grid", "ten", "--out", "x.txt"],
        &["sample", "m.obj", "1e12", "--out", "x.ply"],
        &["register", "a.ply", "b.ply", "--samples", "1e12"],
        &["info", "m.obj", "--max-memory", "lots"],
        &["nonsense"],
    ] {
        let o = run(args);
        let e = refused(&o, &["--help`)"]);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(!e.contains("Usage:"), "{e}");
    }
}

#[test]
fn no_message_shows_an_internal_type_name() {
    let d = dir("names");
    let mesh = sphere(&d, "s.obj");
    let out = d.join("o.obj");
    // Implicit fairing with a zero step used to say "got EdgeScaled(0.0)".
    let o = run(&["fair", s(&mesh), s(&out), "--method", "implicit", "--lambda", "0"]);
    let e = refused(&o, &["`lambda`", "positive"]);
    assert!(!e.contains("EdgeScaled") && !e.contains("Some("), "{e}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn sizes_from_the_user_are_checked_before_allocating() {
    let d = dir("sizes");
    let mesh = sphere(&d, "s.obj");
    let out = s(&d.join("o.txt")).to_string();
    let start = Instant::now();
    // 2097152³ overflowed usize ("capacity overflow"), 100000³ aborted, 1000³ took 24 GB.
    for n in ["2097152", "100000", "1000"] {
        let o = run(&["inside", s(&mesh), "--grid", n, "--out", &out, "--max-memory", "1G"]);
        refused(&o, &["query grid", "lower --grid", "--max-memory"]);
    }
    let o = run(&["sample", s(&mesh), "1000000000000", "--out", &out]);
    refused(&o, &["lower N"]);
    // The output fits in 20 GB, blue noise's 5·10⁸ candidates do not.
    let o = run(&[
        "sample",
        s(&mesh),
        "100000000",
        "--blue-noise",
        "--out",
        &out,
        "--max-memory",
        "20G",
    ]);
    refused(&o, &["blue-noise", "lower the sample count"]);
    let o = run(&["register", s(&mesh), s(&mesh), "--samples", "1000000000000"]);
    refused(&o, &["lower --samples"]);
    assert!(start.elapsed() < Duration::from_secs(20), "{:?}", start.elapsed());
    // Exact geodesics cannot count their windows up front: they are checked as they grow.
    let big = d.join("big.obj");
    io::write(&big, &shapes::icosphere(5).unwrap()).unwrap();
    let o = run(&[
        "geodesic",
        s(&big),
        "--source",
        "0",
        "--method",
        "exact",
        "--out",
        &out,
        "--max-memory",
        "100K",
    ]);
    refused(&o, &["exact geodesics", "windows", "heat or hybrid method"]);
    // Every network size is bounded, but together they can ask for 17 GB of parameters (and
    // ten times that to train them): refused before allocating, naming the flags.
    let start = Instant::now();
    let model = d.join("m.safetensors");
    let train = |hidden: &str, layers: &str, limit: &str| {
        let (m, o) = (s(&mesh), s(&model));
        let args = ["sdf", "train", m, "--hidden", hidden, "--layers", layers, "--epochs", "1"];
        run(&[&args[..], &["--out", o, "--max-memory", limit]].concat())
    };
    for limit in ["1G", "4G"] {
        refused(&train("8192", "64", limit), &["parameters", "fewer or narrower hidden layers"]);
    }
    // Parameters that fit, but not their training state (a gradient per lane, Adam's moments).
    refused(&train("2048", "16", "1G"), &["training a network", "fewer or narrower hidden layers"]);
    assert!(start.elapsed() < Duration::from_secs(20), "{:?}", start.elapsed());
    // Zero points: refused, not a file the readers then refuse.
    let o = run(&["sample", s(&mesh), "0", "--out", &out]);
    refused(&o, &["at least 1"]);
    // Within the limit the same command works.
    let o = run(&["inside", s(&mesh), "--grid", "8", "--out", &out, "--max-memory", "1G"]);
    succeeded(&o);
    assert_eq!(rows(Path::new(&out)).len(), 512);
    std::fs::remove_dir_all(&d).ok();
}

/// The icosphere with face 3 flipped: closed, orientable, misoriented.
fn one_flipped_face(d: &Path) -> PathBuf {
    let m = shapes::icosphere(2).unwrap();
    let mut faces = m.faces().to_vec();
    faces[3].swap(1, 2);
    let p = d.join("flipped.obj");
    io::write(&p, &TriMesh::new(m.positions().to_vec(), faces).unwrap()).unwrap();
    p
}

#[test]
fn a_misoriented_closed_mesh_is_reoriented_before_signs_are_computed() {
    let d = dir("orient");
    let mesh = one_flipped_face(&d);
    let queries = d.join("q.txt");
    std::fs::write(&queries, "0 0 0\n0.2 0.1 -0.3\n2 0 0\n0 -3 1\n").unwrap();
    let out = d.join("o.txt");
    let o = run(&["distance", s(&mesh), s(&queries), "--out", s(&out)]);
    succeeded(&o);
    assert!(stderr(&o).contains("re-oriented"), "{}", stderr(&o));
    let r = rows(&out);
    assert!(r[0][4] < -0.9 && r[1][4] < 0.0 && r[2][4] > 0.9 && r[3][4] > 2.0, "{r:?}");
    // Winding numbers were 0.18 inside and 0.66 outside.
    for method in ["gwn", "fast"] {
        let o = run(&[
            "inside",
            s(&mesh),
            "--points",
            s(&queries),
            "--method",
            method,
            "--out",
            s(&out),
        ]);
        succeeded(&o);
        assert!(stderr(&o).contains("re-oriented"), "{}", stderr(&o));
        let r = rows(&out);
        assert!((r[0][0] - 1.0).abs() < 0.01 && (r[1][0] - 1.0).abs() < 0.01, "{method} {r:?}");
        assert!(r[2][0].abs() < 0.01 && r[3][0].abs() < 0.01, "{method} {r:?}");
    }
    // Mean curvature follows the faces: on the sphere it is positive everywhere once the
    // flipped face is turned back (the vertices of that face had the wrong sign before).
    let out = d.join("k.csv");
    let o = run(&["curvature", s(&mesh), "--out", s(&out)]);
    succeeded(&o);
    assert!(stderr(&o).contains("re-oriented"), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let mean = header.iter().position(|h| h.trim() == "mean").unwrap();
    for line in text.lines().skip(1) {
        let v: f64 = line.split(',').nth(mean).unwrap().trim().parse().unwrap();
        assert!(v > 0.0, "mean curvature {v} on a sphere");
    }
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn ray_tests_on_an_open_mesh_warn_and_point_to_the_winding_number() {
    let d = dir("open");
    // An open fan of three triangles.
    let fan = TriMesh::new(
        vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
            Point3::new(0.0, 0.0, 1.0),
        ],
        vec![[0, 2, 1], [0, 1, 3], [0, 3, 2]],
    )
    .unwrap();
    let mesh = d.join("fan.obj");
    io::write(&mesh, &fan).unwrap();
    let out = d.join("o.txt");
    for method in ["parity", "rays"] {
        let o = run(&["inside", s(&mesh), "--grid", "5", "--method", method, "--out", s(&out)]);
        succeeded(&o);
        let e = stderr(&o);
        assert!(e.contains("warning") && e.contains("open") && e.contains("gwn"), "{e}");
    }
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn explicit_steps_outside_the_stable_range_are_refused_unless_forced() {
    let d = dir("steps");
    let mesh = sphere(&d, "s.obj");
    let out = d.join("o.obj");
    for lambda in ["2", "1e10", "-1"] {
        let o = run(&["fair", s(&mesh), s(&out), "--method", "laplacian", "--lambda", lambda]);
        refused(&o, &["`lambda`", "(0, 1]"]);
    }
    let o = run(&["fair", s(&mesh), s(&out), "--method", "taubin", "--nu", "1e10"]);
    refused(&o, &["`nu`", "must lie in"]);
    assert!(!out.exists(), "a refused run wrote its output");
    // Forced, it runs (and the user asked for what they get).
    let o =
        run(&["fair", s(&mesh), s(&out), "--method", "laplacian", "--lambda", "1.2", "--force"]);
    succeeded(&o);
    // A billion Taubin passes on a small mesh end once nothing moves, quickly.
    let start = Instant::now();
    let o = run(&["fair", s(&mesh), s(&out), "--method", "taubin", "--iterations", "1000000000"]);
    assert!(start.elapsed() < Duration::from_secs(30), "{:?}", start.elapsed());
    // (λ = ν shrinks the mesh to a speck by then: a result, or one line if a measure refuses.)
    if !o.status.success() {
        refused(&o, &[]);
    }
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn coordinates_beyond_the_safe_range_are_refused_naming_it() {
    let d = dir("range");
    let m = shapes::icosphere(1).unwrap();
    for (scale, needle) in [(1e80, "1e75"), (1e-100, "1e-75")] {
        // Written by hand: the writer would refuse the mesh too.
        let mut text = String::new();
        for p in m.positions() {
            text.push_str(&format!("v {:e} {:e} {:e}\n", p.x * scale, p.y * scale, p.z * scale));
        }
        for f in m.faces() {
            text.push_str(&format!("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1));
        }
        let path = d.join("scaled.obj");
        std::fs::write(&path, text).unwrap();
        let o = run(&["info", s(&path)]);
        refused(&o, &["scaled.obj", needle, "rescale"]);
    }
    // A query near 1e300 against a unit sphere: refused, not ±inf with a wrong face.
    let mesh = sphere(&d, "s.obj");
    let queries = d.join("far.txt");
    std::fs::write(&queries, "1e300 0 0\n").unwrap();
    let o = run(&["distance", s(&mesh), s(&queries), "--out", s(&d.join("o.txt"))]);
    refused(&o, &["1e300", "1e75"]);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn readers_skip_a_byte_order_mark_and_escape_control_bytes() {
    let d = dir("readers");
    // Before: the BOM hid the first vertex, every index shifted, area 18.03 instead of 2.
    let bom = d.join("bom.obj");
    std::fs::write(&bom, "\u{feff}v 0 0 0\nv 2 0 0\nv 0 2 0\nf 1 2 3\n").unwrap();
    let off = d.join("bom.off");
    succeeded(&run(&["convert", s(&bom), s(&off)]));
    let m = io::read(&off).unwrap();
    assert_eq!(m.n_vertices(), 3);
    assert!((meridian_mesh_core::geometry::total_area(&m) - 2.0).abs() < 1e-12);
    // A token with an escape sequence and a bell: echoed escaped, on one line.
    let bad = d.join("bad.obj");
    std::fs::write(&bad, "v 0 0 0\nv 1 0 0\nv 0 \x1b[2J\x07 0\nf 1 2 3\n").unwrap();
    let o = run(&["info", s(&bad)]);
    let e = refused(&o, &["bad.obj", "\\u{1b}[2J"]);
    assert!(!e.trim_end().chars().any(char::is_control), "{e:?}");
    std::fs::remove_dir_all(&d).ok();
}
