//! End-to-end tests of `meridian register` (robust options, `--init`, the non-convergence exit
//! status) and `meridian transform`.
#![allow(clippy::unwrap_used)]

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use meridian_mesh_core::geometry::transform_isometry;
use meridian_mesh_core::nalgebra::{Isometry3, Vector3};
use meridian_mesh_core::{PointCloud, io};
use meridian_registration::testing::synthetic::lumpy;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("meridian-reg-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn meridian<S: AsRef<OsStr>>(args: &[S]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_meridian")).args(args).output().unwrap()
}

fn stdout_json(o: &Output) -> serde_json::Value {
    serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&o.stdout)))
}

/// The lumpy target and a source turned 120° about a tilted axis and moved.
fn pair(d: &Path) -> (PathBuf, PathBuf, Isometry3<f64>) {
    let target = lumpy(3).unwrap();
    let g = Isometry3::new(
        Vector3::new(0.3, -0.2, 0.1),
        Vector3::new(1.0, 0.4, 0.2).normalize() * 120f64.to_radians(),
    );
    let source = transform_isometry(&target, &g).unwrap();
    let (s, t) = (d.join("source.ply"), d.join("target.ply"));
    io::write(&s, &source).unwrap();
    io::write(&t, &target).unwrap();
    (s, t, g)
}

fn arg(s: &str) -> &OsStr {
    OsStr::new(s)
}

#[test]
fn non_convergence_has_its_own_exit_status_and_a_reason() {
    let d = dir("cap");
    let (s, t, _) = pair(&d);
    let o = meridian(&[
        arg("register"),
        s.as_os_str(),
        t.as_os_str(),
        arg("--iterations"),
        arg("2"),
        arg("--json"),
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", String::from_utf8_lossy(&o.stderr));
    let j = stdout_json(&o);
    assert_eq!(j["converged"], false);
    assert!(j["reason"].as_str().unwrap().contains("iteration cap (2 iterations)"), "{j}");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("did not converge") && stderr.lines().count() == 1, "{stderr}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn multi_start_recovers_a_120_degree_start_and_init_and_transform_reuse_it() {
    let d = dir("multi");
    let (s, t, g) = pair(&d);
    let moved = d.join("moved.ply");
    let o = meridian(&[
        arg("register"),
        s.as_os_str(),
        t.as_os_str(),
        arg("--multi-start"),
        arg("--samples"),
        arg("2000"),
        arg("--kernel"),
        arg("huber"),
        arg("--trim"),
        arg("0.05"),
        arg("--max-distance"),
        arg("0.5"),
        arg("--out"),
        moved.as_os_str(),
        arg("--json"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j = stdout_json(&o);
    assert_eq!(j["converged"], true);
    assert!(j["rmse"].as_f64().unwrap() < 1e-6, "{j}");
    // The transform found is the inverse of the one applied.
    let inv = g.inverse().to_homogeneous();
    for r in 0..4 {
        for c in 0..4 {
            assert!((j["transform"][r][c].as_f64().unwrap() - inv[(r, c)]).abs() < 1e-5, "{j}");
        }
    }
    let target = io::read(&t).unwrap();
    let back = io::read(&moved).unwrap();
    let worst = back
        .positions()
        .iter()
        .zip(target.positions())
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    assert!(worst < 1e-5, "{worst}");
    // The JSON is a valid --init: from it, plain ICP converges at once.
    let init = d.join("t.json");
    std::fs::write(&init, &o.stdout).unwrap();
    let again = meridian(&[
        arg("register"),
        s.as_os_str(),
        t.as_os_str(),
        arg("--init"),
        init.as_os_str(),
        arg("--json"),
    ]);
    assert!(again.status.success(), "{}", String::from_utf8_lossy(&again.stderr));
    assert!(stdout_json(&again)["iterations"].as_u64().unwrap() <= 3);
    // ... and `transform --matrix` applies it to the source file.
    let applied = d.join("applied.obj");
    let o = meridian(&[
        arg("transform"),
        s.as_os_str(),
        arg("--matrix"),
        init.as_os_str(),
        arg("--out"),
        applied.as_os_str(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let a = io::read(&applied).unwrap();
    let worst = a
        .positions()
        .iter()
        .zip(target.positions())
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    assert!(worst < 1e-5, "{worst}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn transform_composes_scale_rotate_translate_mirrors_and_moves_clouds() {
    let d = dir("transform");
    let cube = meridian_mesh_core::shapes::cube().unwrap();
    let input = d.join("cube.obj");
    io::write(&input, &cube).unwrap();
    let out = d.join("out.obj");
    let o = meridian(&[
        arg("transform"),
        input.as_os_str(),
        arg("--scale"),
        arg("2"),
        arg("--rotate"),
        arg("0,0,90"),
        arg("--translate"),
        arg("1,-2,3"),
        arg("--out"),
        out.as_os_str(),
        arg("--json"),
    ]);
    let j = stdout_json(&o);
    assert!((j["determinant"].as_f64().unwrap() - 8.0).abs() < 1e-12);
    let m = io::read(&out).unwrap();
    for (p, q) in m.positions().iter().zip(cube.positions()) {
        // (x, y, z) → (−2y, 2x, 2z) + (1, −2, 3).
        let e = Vector3::new(-2.0 * q.y + 1.0, 2.0 * q.x - 2.0, 2.0 * q.z + 3.0);
        assert!((p.coords - e).norm() < 1e-12);
    }
    // A mirror keeps the faces outward: the volume stays positive.
    let mirrored = d.join("mirror.obj");
    let o = meridian(&[
        arg("transform"),
        input.as_os_str(),
        arg("--scale"),
        arg("-1,1,1"),
        arg("--out"),
        mirrored.as_os_str(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = meridian_mesh_core::geometry::signed_volume(&io::read(&mirrored).unwrap());
    assert!((v - 1.0).abs() < 1e-12, "{v}");
    // A singular map and no map at all are refused.
    for bad in [vec![arg("--scale"), arg("0")], vec![]] {
        let mut a = vec![arg("transform"), input.as_os_str(), arg("--out"), out.as_os_str()];
        a.extend(bad);
        assert_eq!(meridian(&a).status.code(), Some(1));
    }
    // A point cloud: normals turn with it.
    let cloud = PointCloud::new(vec![[1.0, 0.0, 0.0].into()])
        .unwrap()
        .with_normals(vec![Vector3::x()])
        .unwrap();
    let (c_in, c_out) = (d.join("c.ply"), d.join("c2.ply"));
    io::points::write_points(&c_in, &cloud).unwrap();
    let o = meridian(&[
        arg("transform"),
        c_in.as_os_str(),
        arg("--rotate"),
        arg("0,0,90"),
        arg("--out"),
        c_out.as_os_str(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let c = io::points::read_points(&c_out).unwrap();
    assert!((c.positions()[0].coords - Vector3::y()).norm() < 1e-12);
    assert!((c.normals().unwrap()[0] - Vector3::y()).norm() < 1e-12);
    std::fs::remove_dir_all(&d).ok();
}
