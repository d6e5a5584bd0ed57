//! End-to-end tests of `meridian skin`: the built binary on files.
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use meridian_mesh_core::nalgebra::{Point3, Rotation3, Vector3};
use meridian_mesh_core::{io, shapes};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("meridian-skin-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn meridian(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_meridian")).args(args).output().unwrap()
}

/// A strip with a two-bone skeleton along its middle line y = 0.5.
fn setup(d: &Path) -> (PathBuf, PathBuf) {
    let strip = shapes::grid(20, 2).unwrap();
    let mesh = d.join("strip.obj");
    io::write(&mesh, &strip).unwrap();
    let tgf = d.join("arm.tgf");
    std::fs::write(&tgf, "1 0 0.5 0\n2 0.5 0.5 0\n3 1 0.5 0\n#\n1 2 1 0 0\n2 3 1 0 0\n#\n")
        .unwrap();
    (mesh, tgf)
}

/// A 4x4 row-major pose row.
fn row(r: &Rotation3<f64>, t: Vector3<f64>) -> Vec<f64> {
    let m = r.matrix();
    let mut v = Vec::new();
    for i in 0..3 {
        v.extend([m[(i, 0)], m[(i, 1)], m[(i, 2)], t[i]]);
    }
    v.extend([0.0, 0.0, 0.0, 1.0]);
    v
}

fn skin(mesh: &Path, tgf: &Path, pose: &Path, extra: &[&str], out: &Path) -> Output {
    let mut args: Vec<&std::ffi::OsStr> = vec![
        "skin".as_ref(),
        mesh.as_os_str(),
        "--skeleton".as_ref(),
        tgf.as_os_str(),
        "--pose".as_ref(),
        pose.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ];
    args.extend(extra.iter().map(std::ffi::OsStr::new));
    meridian(&args)
}

#[test]
fn bones_carry_their_vertices_and_a_rigid_pose_moves_everything_rigidly() {
    let d = dir("pose");
    let (mesh, tgf) = setup(&d);
    let rest = io::read(&mesh).unwrap();
    // Bend the second bone 40° about y around the middle joint.
    let joint = Vector3::new(0.5, 0.5, 0.0);
    let bend = Rotation3::from_axis_angle(&Vector3::y_axis(), -0.7);
    let bent = [row(&Rotation3::identity(), Vector3::zeros()), row(&bend, joint - bend * joint)];
    let json = d.join("bend.json");
    std::fs::write(&json, serde_json::to_string(&bent).unwrap()).unwrap();
    for (method, weights) in [("lbs", "bbw"), ("dqs", "bbw"), ("dqs", "harmonic")] {
        let out = d.join(format!("{method}-{weights}.obj"));
        let o = skin(&mesh, &tgf, &json, &["--method", method, "--weights", weights], &out);
        assert!(o.status.success(), "{method}: {}", String::from_utf8_lossy(&o.stderr));
        let posed = io::read(&out).unwrap();
        for (v, p) in rest.positions().iter().enumerate() {
            if (p.y - 0.5).abs() > 1e-12 {
                continue;
            }
            let want = if p.x <= 0.5 - 1e-9 {
                *p
            } else if p.x >= 0.5 + 1e-9 {
                Point3::from(bend * (p.coords - joint) + joint)
            } else {
                continue;
            };
            assert!((posed.positions()[v] - want).norm() < 1e-9, "{method}/{weights} vertex {v}");
        }
    }
    // The same rigid motion for both bones, as quaternion rows in a text file.
    let text = d.join("rigid.txt");
    std::fs::write(&text, "# w x y z tx ty tz\n0.6 0 0.8 0 1 2 3\n0.6,0,0.8,0,1,2,3\n").unwrap();
    let r = Rotation3::from_axis_angle(&Vector3::y_axis(), 2.0 * 0.8f64.atan2(0.6));
    let out = d.join("rigid.obj");
    let o = skin(
        &mesh,
        &tgf,
        &text,
        &["--method", "dqs", "--weights-out", d.join("w.csv").to_str().unwrap()],
        &out,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let posed = io::read(&out).unwrap();
    for (p, q) in rest.positions().iter().zip(posed.positions()) {
        assert!((r * p + Vector3::new(1.0, 2.0, 3.0) - q).norm() < 1e-9);
    }
    let csv = std::fs::read_to_string(d.join("w.csv")).unwrap();
    assert_eq!(csv.lines().count(), rest.n_vertices());
    for line in csv.lines() {
        let s: f64 = line.split(',').map(|x| x.parse::<f64>().unwrap()).sum();
        assert!((s - 1.0).abs() < 1e-12);
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn bad_skeletons_and_poses_are_named() {
    let d = dir("bad");
    let (mesh, _) = setup(&d);
    let out = d.join("out.obj");
    let pose = d.join("pose.txt");
    std::fs::write(&pose, "1 0 0 0 0 0 0\n1 0 0 0 0 0 0\n").unwrap();
    let off = d.join("off.tgf");
    std::fs::write(&off, "1 0 0.5 0\n2 0.5 0.5 0\n3 0.5 0.5 1\n4 1 1 1\n#\n1 2\n3 4\n#\n").unwrap();
    let o = skin(&mesh, &off, &pose, &[], &out);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("bone 1") && err.contains("touches no mesh vertex"),
        "{err}"
    );
    let (_, tgf) = setup(&d);
    let scaled = d.join("scaled.txt");
    std::fs::write(&scaled, "1 0 0 0 0 0 0\n2 0 0 0 0 2 0 0 0 0 2 0 0 0 0 1\n").unwrap();
    let o = skin(&mesh, &tgf, &scaled, &["--method", "dqs"], &out);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("bone 1") && err.contains("not rigid"), "{err}");
    assert!(skin(&mesh, &tgf, &scaled, &["--method", "lbs"], &out).status.success());
    let short = d.join("short.txt");
    std::fs::write(&short, "1 0 0 0 0 0 0\n").unwrap();
    let o = skin(&mesh, &tgf, &short, &[], &out);
    assert!(
        !o.status.success()
            && String::from_utf8_lossy(&o.stderr).contains("1 transforms for 2 bones")
    );
    std::fs::remove_dir_all(&d).unwrap();
}

/// `--weights biharmonic-coordinates` on a tube with two bones along its axis (which passes
/// through no vertex): the vertices around each bone's middle move by its map, the joint
/// blends, the coordinates are written four columns per bone, and `--method dqs` is refused.
#[test]
fn biharmonic_coordinates_move_the_regions_by_their_bones() {
    let d = dir("bc");
    let tube = shapes::cylinder(0.2, 2.0, 12, 20).unwrap();
    let mesh = d.join("tube.obj");
    io::write(&mesh, &tube).unwrap();
    let tgf = d.join("tube.tgf");
    std::fs::write(&tgf, "1 0 0 -1\n2 0 0 0\n3 0 0 1\n#\n1 2\n2 3\n#\n").unwrap();
    let rest = io::read(&mesh).unwrap();
    let bend = Rotation3::from_axis_angle(&Vector3::y_axis(), 0.6);
    let pose = d.join("bend.json");
    let rows = [row(&Rotation3::identity(), Vector3::zeros()), row(&bend, Vector3::zeros())];
    std::fs::write(&pose, serde_json::to_string(&rows).unwrap()).unwrap();
    let out = d.join("posed.obj");
    let csv = d.join("bc.csv");
    let extra = ["--weights", "biharmonic-coordinates", "--weights-out", csv.to_str().unwrap()];
    let o = skin(&mesh, &tgf, &pose, &extra, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("biharmonic coordinates (k = 2): 2 bones"));
    let posed = io::read(&out).unwrap();
    let mut moved_between = 0.0f64;
    for (p, q) in rest.positions().iter().zip(posed.positions()) {
        if p.z >= 0.3 {
            assert!((bend * p - q).norm() < 1e-9, "bone 1 region at z = {}", p.z);
        } else if p.z <= -0.3 {
            assert!((p - q).norm() < 1e-9, "bone 0 region at z = {}", p.z);
        } else {
            moved_between = moved_between.max((p - q).norm());
        }
    }
    // The joint blends: its vertices move, less than the far end does.
    assert!(moved_between > 1e-3 && moved_between < 0.6, "{moved_between}");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), rest.n_vertices());
    assert!(text.lines().all(|l| l.split(',').count() == 8));
    let o =
        skin(&mesh, &tgf, &pose, &["--weights", "biharmonic-coordinates", "--method", "dqs"], &out);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("drop --method dqs"), "{err}");
    std::fs::remove_dir_all(&d).unwrap();
}
