//! Grid evaluation and Chamfer distance.

use meridian_mesh_core::geometry::transform_similarity;
use meridian_mesh_core::nalgebra::{Similarity3, Vector3};
use meridian_mesh_core::shapes;

use super::*;
use crate::data::DataParams;
use crate::interpolate::MeshTopology;
use crate::network::{Architecture, Decoder};
use crate::train::tests::{tiny_arch, tiny_data};
use crate::train::{TrainParams, train};

#[test]
fn coarse_to_fine_keeps_every_value_near_the_surface() {
    let data = tiny_data();
    let params = TrainParams { epochs: 15, batch_size: 2048, ..TrainParams::default() };
    let mut model = Model::new(&tiny_arch(), data.shapes.clone(), &params, &DataParams::default())
        .expect("model");
    train(&mut model, &data, &params, |_| {}).expect("train");
    let z = model.latent(1).expect("torus").to_vec();
    // 33: two top blocks per axis; 70: the last block of every level cut short by the grid's end.
    for n in [33, 70] {
        let (_, dense) = sdf_grid(&model, &z, &Extraction::dense(n)).expect("dense");
        let banded = Extraction { resolution: n, ..Extraction::default() };
        let (_, fast) = sdf_grid(&model, &z, &banded).expect("banded");
        let h = 2.0 / (n - 1) as f64;
        let mut exact = 0;
        for (d, b) in dense.iter().zip(&fast) {
            assert_eq!(d.signum(), b.signum(), "filled blocks keep the sign");
            if d.abs() < 4.0 * h {
                assert_eq!(d, b, "values near the surface are evaluated");
                exact += 1;
            }
        }
        assert!(exact > 0);
        let mesh = extract(&model, &z, &banded).expect("mesh");
        let dense_mesh =
            marching_cubes(&grid(&Extraction::dense(n)).expect("grid"), &dense, 0.0).expect("mesh");
        assert_eq!(mesh.faces(), dense_mesh.faces());
        assert_eq!(mesh.positions(), dense_mesh.positions());
    }
}

#[test]
fn chamfer_of_concentric_spheres() {
    let a = shapes::icosphere(4).expect("sphere");
    let b = transform_similarity(&a, &Similarity3::new(Vector3::zeros(), Vector3::zeros(), 1.1))
        .expect("scaled");
    // Each way about 0.1², summed.
    let c = chamfer(&a, &b, 30_000, 1).expect("chamfer");
    assert!((c - 0.02).abs() < 2e-3, "{c}");
    assert!(chamfer(&a, &a, 30_000, 1).expect("chamfer") < 1e-3);
}

#[test]
fn oversized_grids_are_refused() {
    let e = grid(&Extraction { resolution: 100_000, ..Extraction::default() }).expect_err("huge");
    assert!(matches!(e, NeuralSdfError::TooLarge { .. }));
    assert!(grid(&Extraction::dense(1)).is_err());
}

/// `f(z, x) = tanh(|x₀| + |x₁| + |x₂| − 0.6)`: an octahedron, a field whose values away from
/// the surface are large enough for the coarse-to-fine rule to skip most of the grid.
fn octahedron_model() -> Model {
    let arch =
        Architecture { latent_dim: 1, hidden: 6, layers: 1, skip: None, ..Architecture::default() };
    let mut p = vec![0.0f32; arch.n_params()];
    // Layer 0 (inputs z x0 x1 x2, weight [6, 4]): relu(±x_i).
    for i in 0..3 {
        p[(2 * i) * 4 + 1 + i] = 1.0;
        p[(2 * i + 1) * 4 + 1 + i] = -1.0;
    }
    // Output (weight [1, 6] after the 6 biases): their sum − 0.6.
    p[30..36].fill(1.0);
    p[36] = -0.6;
    let mut m =
        Model::new(&arch, tiny_data().shapes, &TrainParams::default(), &DataParams::default())
            .expect("model");
    m.decoder = Decoder::from_params(&arch, p).expect("params");
    m
}

#[test]
fn coarse_to_fine_skips_the_far_field_and_keeps_the_mesh() {
    let model = octahedron_model();
    let z = [0.0f32];
    for n in [50, 97] {
        let (g, dense) = sdf_grid(&model, &z, &Extraction::dense(n)).expect("dense");
        let x = g.point(n / 3, n / 2, n / 5);
        let f = (x.x.abs() + x.y.abs() + x.z.abs() - 0.6).tanh();
        assert!((dense[n / 3 + n * (n / 2 + n * (n / 5))] - f).abs() < 1e-6, "the field is built");
        let banded = Extraction { resolution: n, ..Extraction::default() };
        let (_, fast) = sdf_grid(&model, &z, &banded).expect("banded");
        let evaluated = dense.iter().zip(&fast).filter(|(d, b)| d == b).count();
        assert!(evaluated < dense.len() / 2, "{n}: {evaluated} of {} evaluated", dense.len());
        for (d, b) in dense.iter().zip(&fast) {
            assert_eq!(d.signum(), b.signum(), "filled blocks keep the sign");
        }
        let mesh = marching_cubes(&g, &fast, 0.0).expect("mesh");
        let dense_mesh = marching_cubes(&g, &dense, 0.0).expect("mesh");
        assert_eq!(mesh.faces(), dense_mesh.faces());
        assert_eq!(mesh.positions(), dense_mesh.positions());
        assert_eq!(MeshTopology::of(&mesh).genus, Some(0));
    }
}
