//! End-to-end runs of `meridian sdf` with tiny settings.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use meridian_mesh_core::{io, shapes};

fn meridian(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_meridian")).args(args).output().expect("run meridian")
}

fn ok(args: &[&str]) -> String {
    let out = meridian(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn fails(args: &[&str]) -> String {
    let out = meridian(args);
    assert!(!out.status.success(), "{args:?} should fail");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("meridian-cli-sdf-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

#[test]
fn train_mesh_interpolate_path() {
    let d = temp("all");
    let (a, b) = (d.join("sphere.obj"), d.join("torus.obj"));
    io::write(&a, &shapes::icosphere(2).expect("sphere")).expect("write");
    io::write(&b, &shapes::torus(1.0, 0.4, 24, 12).expect("torus")).expect("write");
    let model = d.join("m.safetensors");
    let tiny =
        ["--latent", "4", "--hidden", "24", "--layers", "4", "--skip", "2", "--radius", "0.12"];
    let mut args =
        vec!["sdf", "train", s(&a), s(&b), "--out", s(&model), "--epochs", "40", "--batch", "2048"];
    args.extend(tiny);
    let data_dir = d.join("data");
    args.extend(["--data", s(&data_dir)]);
    let out = ok(&args);
    assert!(
        out.contains("sphere:") && out.contains("PseudoNormal") && out.contains("final loss"),
        "{out}"
    );
    assert!(model.exists() && d.join("m.json").exists() && d.join("data/points.npy").exists());

    let mesh = d.join("s0.obj");
    let out = ok(&["sdf", "mesh", s(&model), "--shape", "0", "--res", "24", "--out", s(&mesh)]);
    assert!(out.contains("genus") && mesh.exists(), "{out}");
    let err = fails(&["sdf", "mesh", s(&model), "--shape", "5", "--out", s(&mesh)]);
    assert!(err.contains("shape 5 is out of range"), "{err}");

    let it = d.join("interp");
    let out = ok(&[
        "sdf",
        "interpolate",
        s(&model),
        "--from",
        "0",
        "--to",
        "1",
        "--steps",
        "3",
        "--res",
        "20",
        "--out",
        s(&it),
    ]);
    assert!(out.contains("chi") && out.contains("genus"), "{out}");
    let table = std::fs::read_to_string(it.join("genus.txt")).expect("table");
    assert_eq!(table.lines().count(), 4, "header and 3 steps:\n{table}");
    assert!(it.join("genus.json").exists());

    let p = d.join("path");
    let out = ok(&[
        "sdf",
        "path",
        s(&model),
        "--from",
        "0",
        "--to",
        "0",
        "--keep-genus",
        "--res",
        "20",
        "--out",
        s(&p),
    ]);
    assert!(out.contains("found a path"), "{out}");
    assert!(p.join("path.json").exists() && p.join("path.txt").exists());
    let err = fails(&["sdf", "path", s(&model), "--from", "0", "--to", "1", "--out", s(&p)]);
    assert!(err.contains("--keep-genus"), "{err}");

    // A truncated model file is refused with the file named.
    let bytes = std::fs::read(&model).expect("read");
    std::fs::write(&model, &bytes[..bytes.len() / 2]).expect("truncate");
    let err = fails(&["sdf", "mesh", s(&model), "--out", s(&mesh)]);
    assert!(err.contains("m.safetensors") && err.contains("truncated"), "{err}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bad_inputs_are_named() {
    let d = temp("bad");
    let a = d.join("sphere.obj");
    io::write(&a, &shapes::icosphere(1).expect("sphere")).expect("write");
    let m = d.join("m.safetensors");
    let err = fails(&["sdf", "train", s(&a), "--out", s(&m), "--dropout", "1.5"]);
    assert!(err.contains("dropout"), "{err}");
    let err =
        fails(&["sdf", "mesh", s(&d.join("missing.safetensors")), "--out", s(&d.join("x.obj"))]);
    assert!(err.contains("missing.json"), "{err}");
    std::fs::remove_dir_all(&d).ok();
}
