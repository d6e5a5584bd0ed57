//! End-to-end tests of `meridian deform`: the built binary on files.
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use meridian_mesh_core::{io, shapes};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("meridian-deform-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn meridian(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_meridian")).args(args).output().unwrap()
}

/// `meridian deform MESH --handles H --method M [extra…] --out OUT`.
fn deform(mesh: &Path, handles: &Path, method: &str, extra: &[&str], out: &Path) -> Output {
    let mut args: Vec<&std::ffi::OsStr> = vec![
        "deform".as_ref(),
        mesh.as_os_str(),
        "--handles".as_ref(),
        handles.as_os_str(),
        "--method".as_ref(),
        method.as_ref(),
    ];
    args.extend(extra.iter().map(|e| std::ffi::OsStr::new(*e)));
    args.extend(["--out".as_ref(), out.as_os_str()]);
    meridian(&args)
}

/// A bar (tube along z) and a handle file: the bottom ring fixed, the top ring shifted by 0.5 in x.
fn setup(d: &Path) -> (PathBuf, PathBuf, Vec<(u32, [f64; 3])>) {
    let bar = shapes::cylinder(0.2, 2.0, 12, 16).unwrap();
    let mesh = d.join("bar.obj");
    io::write(&mesh, &bar).unwrap();
    let mut text = String::from("# vertex x y z\n");
    let mut rows = Vec::new();
    for (v, p) in bar.positions().iter().enumerate() {
        if p.z.abs() > 0.99 {
            let dx = if p.z > 0.0 { 0.5 } else { 0.0 };
            rows.push((v as u32, [p.x + dx, p.y, p.z]));
            text.push_str(&format!("{v} {} {} {}\n", p.x + dx, p.y, p.z));
        }
    }
    let handles = d.join("handles.txt");
    std::fs::write(&handles, text).unwrap();
    (mesh, handles, rows)
}

#[test]
fn every_method_moves_the_handles_onto_their_targets() {
    let d = dir("methods");
    let (mesh, handles, rows) = setup(&d);
    for method in ["harmonic", "biharmonic", "triharmonic", "biharmonic-coordinates", "arap"] {
        let out = d.join(format!("{method}.obj"));
        let o = deform(&mesh, &handles, method, &[], &out);
        assert!(o.status.success(), "{method}: {}", String::from_utf8_lossy(&o.stderr));
        let moved = io::read(&out).unwrap();
        for (v, t) in &rows {
            let p = moved.positions()[*v as usize];
            assert!(
                (p.x - t[0]).abs() + (p.y - t[1]).abs() + (p.z - t[2]).abs() < 1e-6,
                "{method}"
            );
        }
        // A middle vertex moved part of the way.
        let mid = moved.positions().iter().position(|p| p.z.abs() < 0.07).unwrap();
        let dx = moved.positions()[mid].x - io::read(&mesh).unwrap().positions()[mid].x;
        assert!(dx > 0.05 && dx < 0.45, "{method}: {dx}");
    }
    std::fs::remove_dir_all(&d).unwrap();
}

/// `--json` prints one JSON object (and nothing else) on stdout; a flat disk moved affinely by
/// its handles moves affinely under biharmonic coordinates (linear precision).
#[test]
fn json_summary_and_biharmonic_coordinates_linear_precision() {
    let d = dir("json");
    let disk = shapes::disk(1.0, 5, 20).unwrap();
    let mesh = d.join("disk.obj");
    io::write(&mesh, &disk).unwrap();
    let map = |p: &meridian_mesh_core::nalgebra::Point3<f64>| {
        [1.1 * p.x - 0.3 * p.y + 0.2, 0.4 * p.x + 0.8 * p.y - 1.0, 0.5 * p.x + 0.1]
    };
    let mut text = String::new();
    for v in [0usize, 30, 47, 64, 90] {
        let t = map(&disk.positions()[v]);
        text.push_str(&format!("{v} {:.17e} {:.17e} {:.17e}\n", t[0], t[1], t[2]));
    }
    let handles = d.join("h.txt");
    std::fs::write(&handles, text).unwrap();
    let out = d.join("out.obj");
    let o = deform(&mesh, &handles, "biharmonic-coordinates", &["--json"], &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["method"], "biharmonic-coordinates");
    assert_eq!(j["handles"], 5);
    let moved = io::read(&out).unwrap();
    for (p, q) in moved.positions().iter().zip(disk.positions()) {
        let t = map(q);
        assert!((p.x - t[0]).abs() + (p.y - t[1]).abs() + (p.z - t[2]).abs() < 1e-9);
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn arap_history_has_one_row_per_iteration() {
    let d = dir("history");
    let (mesh, handles, _) = setup(&d);
    let (out, csv) = (d.join("out.ply"), d.join("h.csv"));
    let o = meridian(&[
        "deform".as_ref(),
        mesh.as_os_str(),
        "--handles".as_ref(),
        handles.as_os_str(),
        "--iterations".as_ref(),
        "7".as_ref(),
        "--tolerance".as_ref(),
        "0".as_ref(),
        "--no-acceleration".as_ref(),
        "--history".as_ref(),
        csv.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    let e: Vec<f64> =
        text.lines().skip(1).map(|l| l.split(',').nth(1).unwrap().parse().unwrap()).collect();
    assert_eq!(e.len(), 7);
    assert!(e.windows(2).all(|w| w[1] <= w[0]));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("7 iterations"), "{stdout}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn bad_handle_files_fail_with_one_line_naming_the_cause() {
    let d = dir("bad");
    let (mesh, _, _) = setup(&d);
    let out = d.join("out.obj");
    let cases = [
        ("", "no handles"),
        ("0 0 0 0\n999999 1 2 3\n", "vertex 999999"),
        ("3 0 0 0\n3 1 0 0\n", "vertex 3 is given twice"),
        ("0 0 0\n", "line 1"),
        ("# ok\n0 0 zero 0\n", "line 2"),
    ];
    for (text, expected) in cases {
        let h = d.join("h.txt");
        std::fs::write(&h, text).unwrap();
        let o = meridian(&[
            "deform".as_ref(),
            mesh.as_os_str(),
            "--handles".as_ref(),
            h.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{text:?}");
        assert!(err.contains(expected), "{text:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_cage_moved_by_an_affine_map_moves_the_mesh_by_it() {
    let d = dir("cage");
    let (mesh, _, _) = setup(&d);
    let cube = shapes::cube().unwrap();
    let box_of = |scale: f64| {
        let p = cube
            .positions()
            .iter()
            .map(|p| meridian_mesh_core::nalgebra::Point3::new(p.x * scale, p.y * scale, p.z * 3.0))
            .collect();
        cube.with_positions(p).unwrap()
    };
    let cage = box_of(1.0);
    let shear = |p: &meridian_mesh_core::nalgebra::Point3<f64>| {
        meridian_mesh_core::nalgebra::Point3::new(p.x + 0.5 * p.z, p.y, 1.2 * p.z + 0.1)
    };
    let moved = cage.with_positions(cage.positions().iter().map(shear).collect()).unwrap();
    let (cage_path, moved_path, out) = (d.join("cage.obj"), d.join("cage2.obj"), d.join("out.obj"));
    io::write(&cage_path, &cage).unwrap();
    io::write(&moved_path, &moved).unwrap();
    let args = |cage: &Path| -> Vec<std::ffi::OsString> {
        vec![
            "deform".into(),
            mesh.clone().into(),
            "--cage".into(),
            cage.into(),
            "--cage-to".into(),
            moved_path.clone().into(),
            "--out".into(),
            out.clone().into(),
        ]
    };
    let a = args(&cage_path);
    let o = meridian(&a.iter().map(|s| s.as_os_str()).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rest = io::read(&mesh).unwrap();
    let posed = io::read(&out).unwrap();
    for (p, q) in rest.positions().iter().zip(posed.positions()) {
        assert!((shear(p) - q).norm() < 1e-9);
    }
    // Harmonic coordinates keep linear precision too.
    let mut a = args(&cage_path);
    a.extend(["--coordinates".into(), "harmonic".into(), "--resolution".into(), "24".into()]);
    let o = meridian(&a.iter().map(|s| s.as_os_str()).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("harmonic coordinates"));
    let posed = io::read(&out).unwrap();
    for (p, q) in rest.positions().iter().zip(posed.positions()) {
        assert!((shear(p) - q).norm() < 1e-9, "{}", (shear(p) - q).norm());
    }
    // A cage that does not hold the bar is refused, naming a vertex outside it.
    let small = d.join("small.obj");
    io::write(&small, &box_of(0.2)).unwrap();
    let a = args(&small);
    let o = meridian(&a.iter().map(|s| s.as_os_str()).collect::<Vec<_>>());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("outside the cage"), "{err}");
    std::fs::remove_dir_all(&d).unwrap();
}
