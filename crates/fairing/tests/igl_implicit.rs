//! One implicit-fairing step against libigl's `cotmatrix`/`massmatrix` and scipy's `spsolve`
//! (both mass types), and the uniform implicit step against trimesh's implicit
//! `filter_laplacian`; dumps made by `tests/refs/make_refs.py`.

#![allow(clippy::unwrap_used)]

use meridian_fairing::descent::Boundary;
use meridian_fairing::energy::Laplacian;
use meridian_fairing::implicit::{ImplicitParams, Mass, TimeStep, implicit_fairing};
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

fn mesh(e: &Value) -> TriMesh {
    let faces: Vec<[u32; 3]> = e["faces"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| {
            let t = t.as_array().unwrap();
            [0, 1, 2].map(|k| t[k].as_u64().unwrap() as u32)
        })
        .collect();
    TriMesh::new(points(&e["vertices"]), faces).unwrap()
}

/// ‖x − y‖_F / ‖y‖_F over all coordinates.
fn rel(a: &TriMesh, b: &[Point3<f64>]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for (p, q) in a.positions().iter().zip(b) {
        num += (p - q).norm_squared();
        den += q.coords.norm_squared();
    }
    (num / den).sqrt()
}

#[test]
fn one_step_matches_libigl_and_scipy() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/refs/igl_implicit.json"
    ))
    .unwrap();
    let refs: Value = serde_json::from_str(&text).unwrap();
    for name in ["icosphere", "torus"] {
        let e = &refs[name];
        let m = mesh(e);
        let lambda = e["lambda"].as_f64().unwrap();
        for (mass, key) in
            [(Mass::Barycentric, "step_barycentric"), (Mass::Voronoi, "step_voronoi")]
        {
            let p = ImplicitParams {
                time: TimeStep::Absolute(lambda),
                mass,
                boundary: Boundary::Free,
                ..Default::default()
            };
            let err = rel(&implicit_fairing(&m, &p).unwrap(), &points(&e[key]));
            assert!(err < 1e-8, "{name} {key}: {err:e}");
        }
        let p = ImplicitParams {
            time: TimeStep::Absolute(0.5),
            iterations: 3,
            laplacian: Laplacian::Uniform,
            boundary: Boundary::Free,
            ..Default::default()
        };
        let err = rel(&implicit_fairing(&m, &p).unwrap(), &points(&e["trimesh_implicit"]));
        assert!(err < 1e-8, "{name} trimesh implicit: {err:e}");
    }
}
