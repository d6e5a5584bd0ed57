//! End-to-end tests of `meridian render`: pictures written at the asked size, the summary, and
//! every refusal naming the file and the problem.
#![allow(clippy::unwrap_used)]

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use meridian_mesh_core::{io, shapes};
use meridian_render::Image;

fn meridian<S: AsRef<OsStr>>(args: &[S]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_meridian")).args(args).output().unwrap()
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("meridian-render-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "stderr: {}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

fn fails(o: &Output) -> String {
    assert!(
        !o.status.success(),
        "expected a failure; stdout: {}",
        String::from_utf8_lossy(&o.stdout)
    );
    let e = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(e.lines().count(), 1, "one line: {e}");
    e
}

fn sphere(d: &Path) -> PathBuf {
    let p = d.join("sphere.ply");
    io::write(&p, &shapes::icosphere(1).unwrap()).unwrap();
    p
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn renders_plain_scalar_curvature_and_grids_at_the_asked_size() {
    let d = dir("ok");
    let mesh = sphere(&d);
    let out = d.join("a.png");
    let j = json(&meridian(&["render", s(&mesh), "--out", s(&out), "--size", "120x90", "--json"]));
    assert_eq!(
        (j["width"].as_u64(), j["height"].as_u64(), j["paint"].as_str()),
        (Some(120), Some(90), Some("plain"))
    );
    let img = Image::from_png(&std::fs::read(&out).unwrap()).unwrap();
    assert_eq!((img.width(), img.height()), (120, 90));
    // The sphere is drawn: the centre is not background.
    assert_ne!(img.pixel(50, 45), [255, 255, 255]);
    assert!(j["meshes"][0]["coverage"].as_f64().unwrap() > 0.2);

    // Per-vertex values from a table, with isolines and the colour summary.
    let values = d.join("v.txt");
    let rows: String = (0..42).map(|i| format!("{}\n", f64::from(i) / 41.0)).collect();
    std::fs::write(&values, format!("# height\n{rows}")).unwrap();
    let j = json(&meridian(&[
        "render",
        s(&mesh),
        "--scalar",
        s(&values),
        "--isolines",
        "4",
        "--out",
        s(&out),
        "--size",
        "160x120",
        "--clip",
        "0",
        "--json",
    ]));
    let c = &j["colormap"];
    assert_eq!((c["name"].as_str(), c["column"].as_str()), (Some("viridis"), Some("height")));
    assert_eq!(
        (c["min"].as_f64(), c["max"].as_f64(), c["nan"].as_u64()),
        (Some(0.0), Some(1.0), Some(0))
    );

    // A curvature of both signs (a torus's Gaussian curvature: positive outside, negative
    // inside) takes the diverging map; two meshes side by side.
    let torus = d.join("torus.obj");
    io::write(&torus, &shapes::torus(1.0, 0.4, 24, 12).unwrap()).unwrap();
    let j = json(&meridian(&[
        "render",
        s(&torus),
        s(&torus),
        "--grid",
        "--curvature",
        "gaussian",
        "--out",
        s(&out),
        "--size",
        "100x80",
        "--json",
    ]));
    assert_eq!((j["width"].as_u64(), j["height"].as_u64()), (Some(200), Some(80)));
    assert_eq!(j["colormap"]["name"], "coolwarm");
    let (lo, hi) = (j["colormap"]["min"].as_f64().unwrap(), j["colormap"]["max"].as_f64().unwrap());
    assert!(lo == -hi && hi > 0.0);
    let j = json(&meridian(&[
        "render",
        s(&torus),
        s(&torus),
        s(&torus),
        "--grid",
        "2",
        "--out",
        s(&out),
        "--size",
        "100x80",
        "--json",
    ]));
    assert_eq!((j["width"].as_u64(), j["height"].as_u64()), (Some(200), Some(160)));

    // With --same-frame a sphere of half the radius covers about a quarter of what the big one
    // does; without it, each fills its cell.
    let half = d.join("half.ply");
    let big = shapes::icosphere(3).unwrap();
    let p = big
        .positions()
        .iter()
        .map(|p| meridian_mesh_core::nalgebra::Point3::from(0.5 * p.coords))
        .collect();
    io::write(&half, &big.with_positions(p).unwrap()).unwrap();
    let bigp = d.join("big.ply");
    io::write(&bigp, &big).unwrap();
    let coverage = |extra: &[&str]| {
        let mut a = vec!["render", s(&bigp), s(&half), "--grid", "--out", s(&out), "--json"];
        a.extend(extra);
        let j = json(&meridian(&a));
        j["meshes"][1]["coverage"].as_f64().unwrap() / j["meshes"][0]["coverage"].as_f64().unwrap()
    };
    assert!((coverage(&[]) - 1.0).abs() < 0.02);
    assert!((coverage(&["--same-frame"]) - 0.25).abs() < 0.03);
}

#[test]
fn nan_values_are_drawn_counted_and_warned_about() {
    let d = dir("nan");
    let mesh = sphere(&d);
    let values = d.join("v.csv");
    let rows: String =
        (0..42).map(|i| if i % 10 == 0 { "nan\n".to_string() } else { format!("{i}\n") }).collect();
    std::fs::write(&values, rows).unwrap();
    let o = meridian(&[
        "render",
        s(&mesh),
        "--scalar",
        s(&values),
        "--out",
        s(&d.join("n.png")),
        "--json",
    ]);
    let j = json(&o);
    assert_eq!(j["meshes"][0]["nan_vertices"], 5);
    assert_eq!(j["colormap"]["nan"], 5);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("v.csv") && e.contains("5 of 42 values are NaN"), "{e}");
}

#[test]
fn bad_input_is_refused_naming_the_file_and_the_problem() {
    let d = dir("bad");
    let mesh = sphere(&d);
    let out = d.join("x.png");
    // Values of another length than the vertex count.
    let short = d.join("short.txt");
    std::fs::write(&short, "1\n2\n3\n4\n5\n").unwrap();
    let e = fails(&meridian(&["render", s(&mesh), "--scalar", s(&short), "--out", s(&out)]));
    assert!(e.contains("short.txt") && e.contains("5 values for a mesh of 42 vertices"), "{e}");
    // A malformed table names its line.
    let bad = d.join("bad.txt");
    std::fs::write(&bad, "1\nx\n").unwrap();
    let e = fails(&meridian(&["render", s(&mesh), "--scalar", s(&bad), "--out", s(&out)]));
    assert!(e.contains("bad.txt") && e.contains("line 2"), "{e}");
    // Sizes of zero and beyond 16k pixels.
    for size in ["0x10", "10x0", "20000x100", "big"] {
        let e = fails(&meridian(&["render", s(&mesh), "--size", size, "--out", s(&out)]));
        assert!(e.contains("--size") && (e.contains("16384") || e.contains("WIDTHxHEIGHT")), "{e}");
    }
    // An empty file and a mesh whose faces have no area.
    let empty = d.join("empty.obj");
    std::fs::write(&empty, "").unwrap();
    let e = fails(&meridian(&["render", s(&empty), "--out", s(&out)]));
    assert!(e.contains("empty.obj"), "{e}");
    let flat = d.join("line.obj");
    std::fs::write(&flat, "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n").unwrap();
    let e = fails(&meridian(&["render", s(&flat), "--out", s(&out)]));
    assert!(e.contains("line.obj") && e.contains("degenerate mesh"), "{e}");
    // A mesh without UVs for --uv; UVs of another length.
    let e = fails(&meridian(&["render", s(&mesh), "--uv", "--out", s(&out)]));
    assert!(e.contains("sphere.ply") && e.contains("no UVs"), "{e}");
    let uv = d.join("uv.txt");
    std::fs::write(&uv, "0 0\n1 1\n").unwrap();
    let e = fails(&meridian(&["render", s(&mesh), "--uv", s(&uv), "--out", s(&out)]));
    assert!(e.contains("uv.txt") && e.contains("2 values for a mesh of 42 vertices"), "{e}");
    // Usage: another output format, several meshes without --grid, a zero view.
    let e = fails(&meridian(&["render", s(&mesh), "--out", s(&d.join("x.jpg"))]));
    assert!(e.contains(".png"), "{e}");
    let e = fails(&meridian(&["render", s(&mesh), s(&mesh), "--out", s(&out)]));
    assert!(e.contains("--grid"), "{e}");
    let e = fails(&meridian(&["render", s(&mesh), "--view", "0,0,0", "--out", s(&out)]));
    assert!(e.contains("view"), "{e}");
    let e = fails(&meridian(&["render", s(&mesh), "--supersample", "9", "--out", s(&out)]));
    assert!(e.contains("supersample"), "{e}");
    // A picture larger than the memory allowed is refused before it is allocated.
    let e = fails(&meridian(&[
        "render",
        s(&mesh),
        "--size",
        "16000x16000",
        "--max-memory",
        "100M",
        "--out",
        s(&out),
    ]));
    assert!(e.contains("the render needs") && e.contains("image size"), "{e}");
    assert!(!out.exists(), "nothing is written when the input is refused");
}
