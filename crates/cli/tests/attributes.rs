//! End-to-end tests of attribute keeping: `convert`, `param`, `fair` on files with UV seams.
#![allow(clippy::unwrap_used)]

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use meridian_mesh_core::seamed::SeamedMesh;
use meridian_mesh_core::{io, shapes};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("meridian-attrs-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn meridian<S: AsRef<OsStr>>(args: &[S]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_meridian")).args(args).output().unwrap()
}

fn ok(o: &Output) -> String {
    assert!(o.status.success(), "stderr: {}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The UV of every face corner, in face order.
fn corner_uvs(s: &SeamedMesh) -> Vec<[f64; 2]> {
    let uv = s.uvs().unwrap();
    (0..s.mesh().n_faces()).flat_map(|f| (0..3).map(move |k| uv.at(f, k))).collect()
}

/// A textured torus (UV seams along two circles) written as OBJ.
fn torus_obj(d: &Path) -> (PathBuf, SeamedMesh) {
    let t = shapes::textured_torus(1.0, 0.25, 16, 8).unwrap();
    let path = d.join("torus.obj");
    assert!(io::write_seamed(&path, &t).unwrap().is_empty());
    (path, t)
}

#[test]
fn convert_keeps_uvs_and_seams_in_every_format_that_can() {
    let d = dir("convert");
    let (input, t) = torus_obj(&d);
    for name in ["out.obj", "out.glb", "out.gltf", "out.ply"] {
        let out = d.join(name);
        let o = meridian(&[
            OsStr::new("convert"),
            input.as_os_str(),
            OsStr::new("--out"),
            out.as_os_str(),
        ]);
        let stdout = ok(&o);
        assert!(stdout.contains("153 UVs (24 seam edges)"), "{name}: {stdout}");
        assert!(o.stderr.is_empty(), "{name}: {}", String::from_utf8_lossy(&o.stderr));
        let (back, warnings) = io::read_seamed(&out).unwrap();
        assert!(warnings.is_empty());
        assert_eq!(corner_uvs(&back), corner_uvs(&t), "{name}");
        if name == "out.obj" {
            assert_eq!(back.uvs(), t.uvs());
            assert_eq!(back.uv_seam_edges(), t.uv_seam_edges());
        }
    }
    // The positional output still works, and `--json` gives the same summary.
    let out = d.join("pos.obj");
    let o = meridian(&[
        OsStr::new("convert"),
        input.as_os_str(),
        out.as_os_str(),
        OsStr::new("--json"),
    ]);
    let json: serde_json::Value = serde_json::from_str(&ok(&o)).unwrap();
    assert_eq!(json["uvs"], 153);
    assert_eq!(json["uv_seam_edges"], 24);
    assert_eq!(json["attributes"], serde_json::json!(["uvs"]));
    // Giving neither, or both, is a usage error.
    assert!(!meridian(&[OsStr::new("convert"), input.as_os_str()]).status.success());
    let both = [
        OsStr::new("convert"),
        input.as_os_str(),
        out.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
    ];
    assert!(!meridian(&both).status.success());
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn convert_warns_about_what_a_format_cannot_store() {
    let d = dir("lossy");
    let (input, _) = torus_obj(&d);
    for (name, what) in [
        ("out.stl", "stl files cannot store texture coordinates"),
        ("out.off", "off files cannot store texture coordinates"),
    ] {
        let out = d.join(name);
        let o = meridian(&[
            OsStr::new("convert"),
            input.as_os_str(),
            OsStr::new("--out"),
            out.as_os_str(),
        ]);
        ok(&o);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(stderr.contains("warning") && stderr.contains(what), "{name}: {stderr}");
    }
    std::fs::remove_dir_all(&d).ok();
}

fn data_dir() -> Option<PathBuf> {
    let d = std::env::var_os("MERIDIAN_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/meshes"));
    d.is_dir().then_some(d)
}

#[test]
fn convert_spot_keeps_all_3225_uvs() {
    let Some(data) = data_dir() else {
        eprintln!("dev meshes absent ($MERIDIAN_DATA or ../shared/meshes); spot convert skipped");
        return;
    };
    let d = dir("spot");
    let spot = data.join("spot.obj");
    let (orig, _) = io::read_seamed(&spot).unwrap();
    for name in ["spot.obj", "spot.glb"] {
        let out = d.join(name);
        let stdout = ok(&meridian(&[OsStr::new("convert"), spot.as_os_str(), out.as_os_str()]));
        assert!(stdout.contains("3225 UVs"), "{stdout}");
        let (back, _) = io::read_seamed(&out).unwrap();
        if name == "spot.obj" {
            assert_eq!(back.uvs().unwrap().values().len(), 3_225);
            assert_eq!(back.uvs(), orig.uvs());
            assert_eq!(back.uv_seam_edges(), orig.uv_seam_edges());
        } else {
            for (a, b) in corner_uvs(&back).iter().zip(corner_uvs(&orig)) {
                assert!((a[0] - b[0]).abs() < 1e-6 && (a[1] - b[1]).abs() < 1e-6);
            }
        }
    }
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn param_writes_uvs_normalised_and_a_checkerboard() {
    let d = dir("param");
    let disk = d.join("disk.obj");
    io::write(&disk, &shapes::disk(2.0, 6, 24).unwrap()).unwrap();
    for name in ["uv.glb", "uv.obj", "uv.ply"] {
        let out = d.join(name);
        let args = [
            OsStr::new("param"),
            disk.as_os_str(),
            OsStr::new("--method"),
            OsStr::new("lscm"),
            OsStr::new("--normalize"),
            OsStr::new("--texture"),
            OsStr::new("--out"),
            out.as_os_str(),
        ];
        ok(&meridian(&args));
        let (m, _) = io::read_seamed(&out).unwrap();
        let uv = m.uvs().unwrap().values();
        let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
        for q in uv {
            for k in 0..2 {
                lo[k] = lo[k].min(q[k]);
                hi[k] = hi[k].max(q[k]);
            }
        }
        // Normalised: in [0, 1]², touching 0 on both axes and 1 on the longer one (f32 in glTF).
        assert!(lo.iter().all(|&x| x.abs() < 1e-6), "{name}: {lo:?}");
        assert!(
            ((hi[0].max(hi[1])) - 1.0).abs() < 1e-6 && hi.iter().all(|&x| x <= 1.0 + 1e-6),
            "{name}: {hi:?}"
        );
        let png = out.with_extension("png");
        assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"), "{name}");
        let text = std::fs::read(&out).unwrap();
        let has = |needle: &[u8]| text.windows(needle.len()).any(|w| w == needle);
        match name {
            "uv.glb" => assert!(has(b"\"images\":[{\"uri\":\"uv.png\"}]")),
            "uv.obj" => {
                assert!(has(b"mtllib uv.mtl"));
                let mtl = std::fs::read_to_string(d.join("uv.mtl")).unwrap();
                assert!(mtl.contains("map_Kd uv.png"));
            }
            _ => assert!(has(b"comment TextureFile uv.png")),
        }
    }
    // `--texture` with a table output is a usage error naming the flag.
    let o = meridian(&[
        OsStr::new("param"),
        disk.as_os_str(),
        OsStr::new("--method"),
        OsStr::new("lscm"),
        OsStr::new("--texture"),
        OsStr::new("--out"),
        d.join("uv.txt").as_os_str(),
    ]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("--texture"));
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn param_with_a_cut_writes_the_welded_mesh_with_uv_seams() {
    let d = dir("cut");
    let sphere = shapes::icosphere(2).unwrap();
    let mesh = d.join("sphere.obj");
    io::write(&mesh, &sphere).unwrap();
    // A path of three edges from vertex 0.
    let nb = sphere.vertex_neighbours();
    let (a, b) = (0u32, nb.of(0)[0]);
    let c = nb.of(b as usize).iter().copied().find(|&x| x != a && !nb.of(0).contains(&x)).unwrap();
    let e = nb
        .of(c as usize)
        .iter()
        .copied()
        .find(|&x| x != a && x != b && !nb.of(0).contains(&x))
        .unwrap();
    let cut = d.join("cut.txt");
    std::fs::write(&cut, format!("{a} {b}\n{b} {c}\n{c} {e}\n")).unwrap();
    let out = d.join("flat.obj");
    ok(&meridian(&[
        OsStr::new("param"),
        mesh.as_os_str(),
        OsStr::new("--method"),
        OsStr::new("lscm"),
        OsStr::new("--cut"),
        cut.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
    ]));
    let (m, _) = io::read_seamed(&out).unwrap();
    assert_eq!(m.mesh().n_vertices(), sphere.n_vertices(), "welded");
    assert!(m.mesh().topology().is_closed());
    let mut expect = vec![[a.min(b), a.max(b)], [b.min(c), b.max(c)], [c.min(e), c.max(e)]];
    expect.sort_unstable();
    assert_eq!(m.uv_seam_edges(), expect);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn fair_keeps_the_uvs_of_its_input() {
    let d = dir("fair");
    let (input, t) = torus_obj(&d);
    let out = d.join("faired.obj");
    ok(&meridian(&[
        OsStr::new("fair"),
        input.as_os_str(),
        out.as_os_str(),
        OsStr::new("--method"),
        OsStr::new("taubin"),
    ]));
    let (back, _) = io::read_seamed(&out).unwrap();
    assert_eq!(back.uvs(), t.uvs());
    assert_ne!(back.mesh().positions(), t.mesh().positions(), "fairing moved the vertices");
    std::fs::remove_dir_all(&d).ok();
}
