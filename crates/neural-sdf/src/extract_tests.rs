//! Grid evaluation and Chamfer distance.

use meridian_mesh_core::geometry::transform_similarity;
use meridian_mesh_core::nalgebra::{Similarity3, Vector3};
use meridian_mesh_core::shapes;

use super::*;
use crate::data::DataParams;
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
    let (_, dense) = sdf_grid(&model, &z, &Extraction::dense(33)).expect("dense");
    let (_, banded) = sdf_grid(&model, &z, &Extraction { resolution: 33, ..Extraction::default() })
        .expect("banded");
    let h = 2.0 / 32.0;
    let mut exact = 0;
    for (d, b) in dense.iter().zip(&banded) {
        assert_eq!(d.signum(), b.signum(), "filled blocks keep the sign");
        if d.abs() < 4.0 * h {
            assert_eq!(d, b, "values near the surface are evaluated");
            exact += 1;
        }
    }
    assert!(exact > 0);
    let mesh = extract(&model, &z, &Extraction { resolution: 33, ..Extraction::default() });
    let dense_mesh = marching_cubes(&grid(&Extraction::dense(33)).expect("grid"), &dense, 0.0);
    assert_eq!(mesh.expect("mesh").faces(), dense_mesh.expect("mesh").faces());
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
