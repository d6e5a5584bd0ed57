//! End-to-end tests of the colour range of GLB outputs (`--range`, `--clip`, the printed map).
#![allow(clippy::unwrap_used)]

use std::ffi::OsStr;
use std::process::{Command, Output};

use meridian_mesh_core::{io, shapes};

fn meridian<S: AsRef<OsStr>>(args: &[S]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_meridian")).args(args).output().unwrap()
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "stderr: {}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn an_outlier_is_clipped_by_default_and_ranges_are_honoured() {
    let d = std::env::temp_dir().join(format!("meridian-colors-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    // A sphere with one vertex pulled far out: one huge mean curvature.
    let s = shapes::icosphere(3).unwrap();
    let mut p = s.positions().to_vec();
    p[0] *= 1.6;
    let mesh = d.join("spike.ply");
    io::write(&mesh, &s.with_positions(p).unwrap()).unwrap();
    let out = d.join("k.glb");
    let run = |extra: &[&str]| {
        let mut a: Vec<&OsStr> = vec![
            OsStr::new("curvature"),
            mesh.as_os_str(),
            OsStr::new("--out"),
            out.as_os_str(),
            OsStr::new("--json"),
        ];
        a.extend(extra.iter().map(OsStr::new));
        json(&meridian(&a))
    };
    let default = run(&[]);
    let c = &default["colormap"];
    assert_eq!(c["name"], "viridis");
    assert_eq!(c["column"], "mean");
    assert_eq!(c["chosen_by"], "percentiles 1 to 99");
    let true_max = default["curvatures"]["mean"]["max"].as_f64().unwrap();
    let (lo, hi) = (c["min"].as_f64().unwrap(), c["max"].as_f64().unwrap());
    assert!(hi < 0.5 * true_max, "the spike does not set the range: {hi} vs {true_max}");
    assert!(c["above"].as_u64().unwrap() > 0 && lo < hi);
    let full = run(&["--clip", "0"]);
    assert_eq!(full["colormap"]["max"].as_f64().unwrap(), true_max);
    assert_eq!(full["colormap"]["above"], 0);
    let fixed = run(&["--range", "-1,2"]);
    assert_eq!(
        (fixed["colormap"]["min"].as_f64(), fixed["colormap"]["max"].as_f64()),
        (Some(-1.0), Some(2.0))
    );
    // The table output names the map and the range.
    let o = meridian(&[
        OsStr::new("curvature"),
        mesh.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("colour map viridis: `mean` from"), "{text}");
    // Geodesic GLBs take the same flags.
    let g = json(&meridian(&[
        OsStr::new("geodesic"),
        mesh.as_os_str(),
        OsStr::new("--source"),
        OsStr::new("5"),
        OsStr::new("--method"),
        OsStr::new("heat"),
        OsStr::new("--out"),
        out.as_os_str(),
        OsStr::new("--clip"),
        OsStr::new("5"),
        OsStr::new("--json"),
    ]));
    assert_eq!(g["colormap"]["chosen_by"], "percentiles 5 to 95");
    // Bad ranges are usage errors naming the flag.
    for bad in [["--range", "2,1"], ["--clip", "60"]] {
        let mut a: Vec<&OsStr> =
            vec![OsStr::new("curvature"), mesh.as_os_str(), OsStr::new("--out"), out.as_os_str()];
        a.extend(bad.iter().map(OsStr::new));
        let o = meridian(&a);
        assert!(
            !o.status.success() && String::from_utf8_lossy(&o.stderr).contains(bad[0]),
            "{bad:?}"
        );
    }
    std::fs::remove_dir_all(&d).ok();
}
