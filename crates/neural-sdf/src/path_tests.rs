//! The path search on a hand-built network whose topology is known in closed form.

use super::*;
use crate::data::DataParams;
use crate::interpolate::interpolate;
use crate::network::{Architecture, Decoder};
use crate::train::TrainParams;

/// `f(z, x) = tanh(|x₀| − r(z))` with `r = 0.25 − max(0, 0.5 − |z₀| − |z₁|)`: a slab `|x₀| < r`
/// (two planes clipped by the cube: 2 components, 2 boundary loops) except inside the pyramid
/// around `z = 0`, where `r < 0` and the level set is empty. The straight path from `(−1, 0)` to
/// `(1, 0)` crosses the pyramid; a bend to `z₁ = ±0.5` goes round it.
fn pyramid_model() -> Model {
    let arch =
        Architecture { latent_dim: 2, hidden: 6, layers: 2, skip: None, ..Architecture::default() };
    let mut p = vec![0.0f32; arch.n_params()];
    // Layer 0 (inputs z0 z1 x0 x1 x2): relu(x0), relu(−x0), relu(z0), relu(−z0), relu(z1), relu(−z1).
    let l0 = [(0, 2, 1.0), (1, 2, -1.0), (2, 0, 1.0), (3, 0, -1.0), (4, 1, 1.0), (5, 1, -1.0)];
    for (row, col, w) in l0 {
        p[row * 5 + col] = w;
    }
    // Layer 1: u0 = relu(h0 + h1) = |x0|, u1 = relu(0.5 − h2 − h3 − h4 − h5) = the pyramid.
    let w1 = 36;
    p[w1] = 1.0;
    p[w1 + 1] = 1.0;
    for c in 2..6 {
        p[w1 + 6 + c] = -1.0;
    }
    p[72 + 1] = 0.5;
    // Output: |x0| + pyramid − 0.25.
    p[78] = 1.0;
    p[79] = 1.0;
    p[84] = -0.25;
    let decoder = Decoder::from_params(&arch, p).expect("params");
    let shapes = crate::train::tests::tiny_data().shapes;
    let mut m =
        Model::new(&arch, shapes, &TrainParams::default(), &DataParams::default()).expect("model");
    m.decoder = decoder;
    m
}

fn params() -> PathParams {
    PathParams {
        extraction: Extraction { resolution: 17, ..Extraction::default() },
        ..PathParams::default()
    }
}

#[test]
fn the_straight_interpolation_loses_the_slab() {
    let m = pyramid_model();
    let e = Extraction { resolution: 17, ..Extraction::default() };
    let it = interpolate(&m, &[-1.0, 0.0], &[1.0, 0.0], 11, &e).expect("interpolate");
    let t = &it.steps;
    assert_eq!(
        (t[0].topology.components, t[0].topology.boundary_loops, t[0].topology.genus),
        (2, 2, Some(0))
    );
    assert_eq!(t[5].topology, MeshTopology::EMPTY, "z = 0 is inside the pyramid");
    assert_eq!(it.genus_changes().len(), 2, "{}", it.table());
    assert!(it.table().contains("<- genus changes"));
}

#[test]
fn a_bend_goes_round_the_pyramid() {
    let m = pyramid_model();
    let path = keep_genus_path(&m, &[-1.0, 0.0], &[1.0, 0.0], &params()).expect("search");
    assert!(path.found, "{:?}", path.reason);
    assert!(path.waypoints.len() >= 3, "the straight segment fails, so there is a bend");
    assert!(path.steps.iter().all(|s| s.topology.same_kind(&path.target)), "{}", path.table());
    assert!(path.length > path.straight_length);
    assert!(!path.table().contains("differs"));
    // Smoothing never breaks the guarantee, and the re-measured steps are all there.
    assert_eq!(path.steps.len(), 1 + (path.waypoints.len() - 1) * 5);
}

#[test]
fn an_honest_failure() {
    let m = pyramid_model();
    let no_depth = PathParams { max_depth: 0, ..params() };
    let path = keep_genus_path(&m, &[-1.0, 0.0], &[1.0, 0.0], &no_depth).expect("search");
    assert!(!path.found);
    assert!(
        path.reason.as_deref().is_some_and(|r| r.contains("subdivisions")),
        "{:?}",
        path.reason
    );
    assert!(path.table().contains("<- topology differs"));
    let poor = PathParams { budget: 4, ..params() };
    let path = keep_genus_path(&m, &[-1.0, 0.0], &[1.0, 0.0], &poor).expect("search");
    assert!(!path.found && path.reason.as_deref().is_some_and(|r| r.contains("budget")));
    // Endpoints of different topology are refused.
    assert!(keep_genus_path(&m, &[-1.0, 0.0], &[0.0, 0.0], &params()).is_err());
}
