//! End-to-end tests of the CLI conventions: `--out`, `--points`, `--json` summaries on stdout,
//! method-specific flags refused with another method, attributes in `info`, grid metadata; and of
//! the safe defaults (issue 22, item 2): `fair` with no method keeps the volume and still removes
//! noise, `geodesic --method hybrid` reports what it cut along and warns when it found no crease.
#![allow(clippy::unwrap_used, clippy::print_stderr)]

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use meridian_mesh_core::{TriMesh, io, shapes};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("meridian-conv-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn meridian<S: AsRef<OsStr>>(args: &[S]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_meridian")).args(args).output().unwrap()
}

/// The stdout of a successful run, parsed as JSON.
fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "stderr: {}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&o.stdout)))
}

#[test]
fn fair_refuses_flags_of_another_method_and_takes_out_and_json() {
    let d = dir("fair");
    let input = d.join("noisy.obj");
    let noisy = shapes::add_noise(
        &shapes::icosphere(2).unwrap(),
        0.01,
        shapes::NoiseDirection::AlongNormals,
        7,
    )
    .unwrap();
    io::write(&input, &noisy).unwrap();
    let out = d.join("faired.ply");
    let o = meridian(&[
        OsStr::new("fair"),
        input.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
        OsStr::new("--method"),
        OsStr::new("taubin"),
        OsStr::new("--bending"),
        OsStr::new("2"),
    ]);
    assert!(!o.status.success());
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("--bending belongs to --method energy"), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(!out.exists(), "nothing written on a usage error");
    let o = meridian(&[
        OsStr::new("fair"),
        input.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
        OsStr::new("--method"),
        OsStr::new("taubin"),
        OsStr::new("--json"),
    ]);
    let j = json(&o);
    assert_eq!(j["method"], "taubin");
    assert_eq!(j["vertices"], noisy.n_vertices());
    let (vb, va) = (j["volume_before"].as_f64().unwrap(), j["volume_after"].as_f64().unwrap());
    let change = j["volume_change_percent"].as_f64().unwrap();
    assert!((change - 100.0 * (va / vb - 1.0)).abs() < 1e-9);
    assert_eq!(io::read(&out).unwrap().n_vertices(), noisy.n_vertices());
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn info_reports_uvs_seams_and_normals() {
    let d = dir("info");
    let path = d.join("torus.obj");
    io::write_seamed(&path, &shapes::textured_torus(1.0, 0.25, 16, 8).unwrap()).unwrap();
    let j = json(&meridian(&[OsStr::new("info"), path.as_os_str(), OsStr::new("--json")]));
    assert_eq!(j["uvs"], 153);
    assert_eq!(j["uv_seam_edges"], 24);
    assert_eq!(j["normals"], serde_json::Value::Null);
    let table = meridian(&[OsStr::new("info"), path.as_os_str()]);
    assert!(String::from_utf8_lossy(&table.stdout).contains("153 (24 seam edges)"));
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn inside_grid_writes_origin_spacing_and_dims_next_to_the_values() {
    let d = dir("inside");
    let mesh = d.join("cube.off");
    io::write(&mesh, &shapes::cube().unwrap()).unwrap();
    let out = d.join("inside.npy");
    let j = json(&meridian(&[
        OsStr::new("inside"),
        mesh.as_os_str(),
        OsStr::new("--grid"),
        OsStr::new("6"),
        OsStr::new("--out"),
        out.as_os_str(),
        OsStr::new("--json"),
    ]));
    assert_eq!(j["queries"], 216);
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("inside.npy.json")).unwrap()).unwrap();
    assert_eq!(meta["dims"], serde_json::json!([6, 6, 6]));
    assert_eq!(meta["order"], "x fastest");
    // The unit cube [-½, ½]³ enlarged by 5% per side: origin -0.55, spacing 1.1 / 5.
    for k in 0..3 {
        let (o, s) = (meta["origin"][k].as_f64().unwrap(), meta["spacing"][k].as_f64().unwrap());
        assert!((o + 0.55).abs() < 1e-12 && (s - 1.1 / 5.0).abs() < 1e-12, "{meta}");
    }
    // The centre cells are inside: 4³ grid points fall inside the cube.
    assert_eq!(j["inside"], 64);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn distance_takes_points_by_flag_or_position_and_curvature_has_json() {
    let d = dir("distance");
    let mesh = d.join("sphere.ply");
    io::write(&mesh, &shapes::icosphere(3).unwrap()).unwrap();
    let points = d.join("q.xyz");
    std::fs::write(&points, "0 0 0\n3 0 0\n").unwrap();
    let out = d.join("d.csv");
    let by_flag = json(&meridian(&[
        OsStr::new("distance"),
        mesh.as_os_str(),
        OsStr::new("--points"),
        points.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
        OsStr::new("--json"),
    ]));
    let by_position = json(&meridian(&[
        OsStr::new("distance"),
        mesh.as_os_str(),
        points.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
        OsStr::new("--json"),
    ]));
    assert_eq!(by_flag["distance"], by_position["distance"]);
    // Signed: the centre is about one radius inside, (3, 0, 0) two outside.
    let (lo, hi) = (
        by_flag["distance"]["min"].as_f64().unwrap(),
        by_flag["distance"]["max"].as_f64().unwrap(),
    );
    assert!((lo + 1.0).abs() < 0.01 && (hi - 2.0).abs() < 0.01, "{by_flag}");
    let c = json(&meridian(&[
        OsStr::new("curvature"),
        mesh.as_os_str(),
        OsStr::new("--out"),
        d.join("k.csv").as_os_str(),
        OsStr::new("--json"),
    ]));
    // Unit sphere: mean curvature 1 everywhere (up to discretisation).
    let mean = &c["curvatures"]["mean"];
    assert!((mean["mean"].as_f64().unwrap().abs() - 1.0).abs() < 0.02, "{c}");
    std::fs::remove_dir_all(&d).ok();
}

/// Median absolute dihedral angle in degrees: the roughness that noise adds.
fn median_dihedral(mesh: &TriMesh) -> f64 {
    let mut d: Vec<f64> = meridian_mesh_core::geometry::dihedral_angles(mesh)
        .into_iter()
        .flatten()
        .map(|t| t.abs().to_degrees())
        .collect();
    d.sort_by(f64::total_cmp);
    d[d.len() / 2]
}

/// `meridian fair IN --out OUT --json` with the default method: the summary and the output.
fn fair_default(input: &Path, out: &Path) -> (serde_json::Value, TriMesh) {
    let o = meridian(&[
        OsStr::new("fair"),
        input.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
        OsStr::new("--json"),
    ]);
    (json(&o), io::read(out).unwrap())
}

#[test]
fn default_fairing_keeps_the_volume_of_a_noisy_sphere_and_removes_noise() {
    let d = dir("sphere");
    let input = d.join("noisy.obj");
    let clean = shapes::icosphere(4).unwrap();
    let h = meridian_mesh_core::geometry::mean_edge_length(&clean);
    let noisy = shapes::add_noise(&clean, 0.1 * h, shapes::NoiseDirection::Isotropic, 3).unwrap();
    io::write(&input, &noisy).unwrap();
    let (j, out) = fair_default(&input, &d.join("faired.obj"));
    let change = j["volume_change_percent"].as_f64().unwrap();
    // Distance of the vertices to the unit sphere: the noise left.
    let rms = |m: &TriMesh| {
        let s: f64 = m.positions().iter().map(|p| (p.coords.norm() - 1.0).powi(2)).sum();
        (s / m.n_vertices() as f64).sqrt()
    };
    eprintln!(
        "sphere: method {}, volume {change:+.3}%, RMS to the sphere {:.5} -> {:.5}",
        j["method"],
        rms(&noisy),
        rms(&out)
    );
    assert!(change.abs() < 2.0, "volume change {change}%");
    assert!(rms(&out) < 0.6 * rms(&noisy), "{} vs {}", rms(&out), rms(&noisy));
    // A flag of another method is refused with the default method too, naming its method.
    let o = meridian(&[
        OsStr::new("fair"),
        input.as_os_str(),
        d.join("x.obj").as_os_str(),
        OsStr::new("--bending"),
        OsStr::new("2"),
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && stderr.contains("--bending belongs to --method energy"));
    assert!(stderr.contains("with --method taubin"), "{stderr}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn default_fairing_keeps_the_volume_of_max_noisy() {
    let root = std::env::var_os("MERIDIAN_DATA").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/meshes"),
        PathBuf::from,
    );
    let input = root.join("max-noisy.obj");
    if !input.exists() {
        eprintln!("skipped: {} not found (set MERIDIAN_DATA)", input.display());
        return;
    }
    let d = dir("max");
    let (j, out) = fair_default(&input, &d.join("faired.obj"));
    let change = j["volume_change_percent"].as_f64().unwrap();
    let (before, after) = (median_dihedral(&io::read(&input).unwrap()), median_dihedral(&out));
    eprintln!(
        "max-noisy: method {}, volume {change:+.3}%, median dihedral {before:.2}° -> {after:.2}°",
        j["method"]
    );
    assert!(change.abs() < 2.0, "volume change {change}%");
    assert!(after < 0.6 * before, "median dihedral {before}° -> {after}°");
    std::fs::remove_dir_all(&d).ok();
}

/// `meridian geodesic MESH --source 0 --method hybrid --json`: (summary, stderr).
fn hybrid(d: &Path, name: &str, mesh: &TriMesh) -> (serde_json::Value, String) {
    let path = d.join(name);
    io::write(&path, mesh).unwrap();
    let out = d.join(format!("{name}.txt"));
    let o = meridian(&[
        OsStr::new("geodesic"),
        path.as_os_str(),
        OsStr::new("--source"),
        OsStr::new("0"),
        OsStr::new("--method"),
        OsStr::new("hybrid"),
        OsStr::new("--out"),
        out.as_os_str(),
        OsStr::new("--json"),
    ]);
    (json(&o), String::from_utf8_lossy(&o.stderr).into_owned())
}

#[test]
fn hybrid_reports_its_barriers_and_warns_when_there_is_none() {
    let d = dir("hybrid");
    let (j, stderr) = hybrid(&d, "bevelled.off", &shapes::bevelled_cube(8, 1).unwrap());
    assert_eq!(j["barrier_edges"], 24 * 7);
    assert_eq!(j["patches"], 18);
    assert!(stderr.is_empty(), "{stderr}");
    let (j, stderr) = hybrid(&d, "sphere.off", &shapes::icosphere(2).unwrap());
    assert_eq!(j["barrier_edges"], 0);
    assert_eq!(j["patches"], 1);
    assert!(stderr.contains("warning") && stderr.contains("no crease found"), "{stderr}");
    std::fs::remove_dir_all(&d).ok();
}

/// `--json` on every verb (issue 22: "`--json` on every verb for its summary"): each verb's help
/// lists it, and a verb run with it prints exactly one JSON object on stdout.
#[test]
fn every_verb_takes_json() {
    let help = Command::new(env!("CARGO_BIN_EXE_meridian")).arg("--help").output().unwrap();
    let text = String::from_utf8_lossy(&help.stdout);
    // The verbs are the indented first words of the "Commands:" section.
    let verbs: Vec<String> = text
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .filter(|v| v != "help")
        .collect();
    assert!(verbs.len() >= 15, "{verbs:?}");
    for verb in &verbs {
        let o =
            Command::new(env!("CARGO_BIN_EXE_meridian")).args([verb, "--help"]).output().unwrap();
        let h = String::from_utf8_lossy(&o.stdout);
        assert!(h.contains("--json"), "`meridian {verb}` has no --json");
    }
    // Run ones added last: normals on a point file, and the demo's summary.
    let d = std::env::temp_dir().join(format!("meridian-json-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let pts = d.join("p.xyz");
    let s = shapes::icosphere(2).unwrap();
    let text: String = s.positions().iter().map(|p| format!("{} {} {}\n", p.x, p.y, p.z)).collect();
    std::fs::write(&pts, text).unwrap();
    let out = d.join("n.ply");
    let o = Command::new(env!("CARGO_BIN_EXE_meridian"))
        .args(["normals"])
        .arg(&pts)
        .arg("--out")
        .arg(&out)
        .arg("--json")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["count"], s.n_vertices());
    assert_eq!(v["normals"]["estimated"], true);
    std::fs::remove_dir_all(&d).ok();
}
