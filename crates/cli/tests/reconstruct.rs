//! End-to-end runs of `meridian normals` and `meridian reconstruct`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_meridian"))
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir()
        .join(format!("meridian-cli-reconstruct-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temporary folder");
    d
}

/// A sphere of `n` points as `x y z` rows.
fn write_sphere(path: &Path, n: usize) {
    let mut s = String::new();
    for i in 0..n {
        let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
        let t = i as f64 * 2.399_963_229_728_653;
        let r = (1.0 - z * z).sqrt();
        s.push_str(&format!("{} {} {}\n", r * t.cos(), r * t.sin(), z));
    }
    std::fs::write(path, s).expect("points file");
}

fn ok(o: &Output) -> String {
    assert!(o.status.success(), "stderr: {}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn fails(o: &Output, needle: &str) {
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!e.contains("panicked"), "{e}");
    assert!(e.contains(needle), "stderr `{e}` lacks `{needle}`");
}

#[test]
fn normals_are_estimated_and_oriented_outwards() {
    let d = dir("normals");
    let pts = d.join("sphere.txt");
    write_sphere(&pts, 1500);
    let out = d.join("normals.txt");
    let o = bin().args(["normals"]).arg(&pts).arg("--out").arg(&out).output().unwrap();
    let s = ok(&o);
    assert!(s.contains("1500 points") && s.contains("flipped"), "{s}");
    let text = std::fs::read_to_string(&out).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.split_whitespace().map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 1500);
    assert!(rows.iter().all(|r| r.len() == 6 && r[0] * r[3] + r[1] * r[4] + r[2] * r[5] > 0.9));
    // Towards the centre: all inward.
    let o = bin()
        .args(["normals"])
        .arg(&pts)
        .arg("--out")
        .arg(&out)
        .args(["--orient", "viewpoint", "0,0,0"])
        .output()
        .unwrap();
    ok(&o);
    let text = std::fs::read_to_string(&out).unwrap();
    let inward = text.lines().filter(|l| !l.starts_with('#')).all(|l| {
        let r: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
        r[0] * r[3] + r[1] * r[4] + r[2] * r[5] < 0.0
    });
    assert!(inward);
    let o = bin()
        .args(["normals"])
        .arg(&pts)
        .arg("--out")
        .arg(&out)
        .args(["--orient", "viewpoint", "1,2"])
        .output()
        .unwrap();
    fails(&o, "--orient");
}

#[test]
fn reconstruct_writes_a_closed_mesh_with_density() {
    let d = dir("rec");
    let pts = d.join("sphere.txt");
    write_sphere(&pts, 2000);
    let out = d.join("sphere.ply");
    let o =
        bin().args(["reconstruct"]).arg(&pts).arg(&out).args(["--depth", "5"]).output().unwrap();
    let s = ok(&o);
    assert!(s.contains("closed true") && s.contains("genus 0"), "{s}");
    let mesh = meridian_mesh_core::io::read(&out).unwrap();
    assert!(mesh.topology().is_closed());
    let header = std::fs::read(&out).unwrap();
    assert!(String::from_utf8_lossy(&header[..400.min(header.len())]).contains("density"));
    // Degree 1, Dirichlet, trimmed, into an OBJ.
    let obj = d.join("sphere.obj");
    let o = bin()
        .args(["reconstruct"])
        .arg(&pts)
        .arg(&obj)
        .args(["--depth", "5", "--degree", "1", "--boundary", "dirichlet", "--trim", "0.05"])
        .output()
        .unwrap();
    ok(&o);
    assert!(meridian_mesh_core::io::read(&obj).unwrap().n_faces() > 100);
    // A memory bound below what depth 6 needs: the depth is lowered and the report says so.
    let o = bin()
        .args(["reconstruct"])
        .arg(&pts)
        .arg(&out)
        .args(["--depth", "7", "--max-memory", "12M"])
        .output()
        .unwrap();
    let s = ok(&o);
    assert!(s.contains("note: depth") && s.contains("stopped at depth"), "{s}");
}

#[test]
fn reconstruct_rejects_bad_input_with_one_line() {
    let d = dir("bad");
    let pts = d.join("sphere.txt");
    write_sphere(&pts, 500);
    let out = d.join("o.ply");
    let run = |extra: &[&str]| {
        bin().args(["reconstruct"]).arg(&pts).arg(&out).args(extra).output().unwrap()
    };
    fails(&run(&["--depth", "17"]), "depth 17");
    fails(&run(&["--degree", "3"]), "--degree");
    fails(&run(&["--boundary", "open"]), "--boundary");
    fails(&run(&["--screening=-1"]), "screening");
    let missing =
        bin().args(["reconstruct", "/nonexistent/points.txt"]).arg(&out).output().unwrap();
    assert!(!missing.status.success());
    let nan = d.join("nan.txt");
    std::fs::write(&nan, "0 0 0\n1 0 0\nnan 1 0\n0 0 1\n").unwrap();
    let o = bin().args(["reconstruct"]).arg(&nan).arg(&out).output().unwrap();
    fails(&o, "nan.txt");
    let few = d.join("few.txt");
    std::fs::write(&few, "0 0 0\n1 0 0\n0 1 0\n0 0 1\n").unwrap();
    fails(&bin().args(["reconstruct"]).arg(&few).arg(&out).output().unwrap(), "at least");
    let same = d.join("same.txt");
    std::fs::write(&same, "1 1 1\n".repeat(50)).unwrap();
    let o = bin().args(["reconstruct"]).arg(&same).arg(&out).output().unwrap();
    fails(&o, "same.txt");
}
