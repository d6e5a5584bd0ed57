//! Laplacian and Taubin smoothing against trimesh 4.x `filter_laplacian` / `filter_taubin`
//! (dump made by `tests/refs/make_refs.py`), on closed meshes where the operators coincide.

#![allow(clippy::unwrap_used)]

use meridian_fairing::smoothing::{
    LaplacianSmoothingParams, TaubinParams, VolumeRescale, laplacian_smoothing, taubin_smoothing,
};
use meridian_mesh_core::{TriMesh, nalgebra::Point3};
use serde_json::Value;

fn points(v: &Value) -> Vec<Point3<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let c: Vec<f64> = p.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
            Point3::new(c[0], c[1], c[2])
        })
        .collect()
}

fn refs() -> Value {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/refs/trimesh_smoothing.json"
    ))
    .unwrap();
    serde_json::from_str(&text).unwrap()
}

/// Largest vertex deviation relative to the bounding-box diagonal.
fn rel_max_diff(a: &TriMesh, b: &[Point3<f64>]) -> f64 {
    let diag = meridian_fairing::noise::bbox_diagonal(a);
    a.positions().iter().zip(b).map(|(p, q)| (p - q).norm()).fold(0.0, f64::max) / diag
}

#[test]
fn matches_trimesh() {
    let refs = refs();
    for name in ["icosphere", "torus"] {
        let e = &refs[name];
        let faces: Vec<[u32; 3]> = e["faces"]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| {
                let t = t.as_array().unwrap();
                [0, 1, 2].map(|k| t[k].as_u64().unwrap() as u32)
            })
            .collect();
        let mesh = TriMesh::new(points(&e["vertices"]), faces).unwrap();
        let lap = laplacian_smoothing(&mesh, &LaplacianSmoothingParams::default()).unwrap();
        let err = rel_max_diff(&lap, &points(&e["laplacian_volume"]));
        assert!(err < 1e-12, "{name} laplacian with volume: {err:e}");
        let plain = LaplacianSmoothingParams { volume: VolumeRescale::Off, ..Default::default() };
        let err = rel_max_diff(
            &laplacian_smoothing(&mesh, &plain).unwrap(),
            &points(&e["laplacian_plain"]),
        );
        assert!(err < 1e-12, "{name} laplacian: {err:e}");
        let err = rel_max_diff(
            &taubin_smoothing(&mesh, &TaubinParams::default()).unwrap(),
            &points(&e["taubin"]),
        );
        assert!(err < 1e-12, "{name} taubin: {err:e}");
    }
}
