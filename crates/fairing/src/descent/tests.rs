use meridian_mesh_core::{TriMesh, shapes};

use super::*;
use crate::noise::gaussian_noise;

fn noisy_sphere() -> TriMesh {
    gaussian_noise(&shapes::icosphere(2).unwrap(), 0.01, 42).unwrap()
}

fn open_patch() -> TriMesh {
    let s = noisy_sphere();
    let faces: Vec<[u32; 3]> = s
        .faces()
        .iter()
        .copied()
        .filter(|t| t.iter().all(|&v| s.positions()[v as usize].z < 0.5))
        .collect();
    TriMesh::new(s.positions().to_vec(), faces).unwrap()
}

fn params(weights: TermWeights, laplacian: Laplacian) -> EnergyFairingParams {
    EnergyFairingParams {
        weights,
        laplacian,
        stop: StopCriteria { max_iterations: 30, ..Default::default() },
        ..Default::default()
    }
}

#[test]
fn every_energy_decreases_monotonically_under_the_line_search() {
    let terms = [
        TermWeights { membrane: 1.0, bending: 0.0, angle: 0.0 },
        TermWeights { membrane: 0.0, bending: 1.0, angle: 0.0 },
        TermWeights { membrane: 0.0, bending: 0.0, angle: 1.0 },
        TermWeights { membrane: 1.0, bending: 0.01, angle: 0.05 },
    ];
    for mesh in [noisy_sphere(), open_patch()] {
        for lap in [Laplacian::Uniform, Laplacian::Cotangent] {
            for w in terms {
                let out = fair_energy(&mesh, &params(w, lap)).unwrap();
                assert!(out.history.len() > 5, "{lap:?} {w:?}: {:?}", out.stop);
                for pair in out.history.windows(2) {
                    assert!(pair[1].total <= pair[0].total, "{lap:?} {w:?}: {pair:?}");
                }
                let (first, last) = (out.history[0].total, out.history.last().unwrap().total);
                assert!(last < first, "{lap:?} {w:?}");
                assert!(
                    out.mesh.positions().iter().all(|p| p.coords.iter().all(|c| c.is_finite()))
                );
            }
        }
    }
}

#[test]
fn frozen_flow_decreases_its_energy_too() {
    let w = TermWeights { membrane: 0.0, bending: 1.0, angle: 0.0 };
    let p = EnergyFairingParams {
        linearisation: Linearisation::Frozen,
        ..params(w, Laplacian::Cotangent)
    };
    let out = fair_energy(&noisy_sphere(), &p).unwrap();
    let (first, last) = (out.history[0].total, out.history.last().unwrap().total);
    assert!(last < 0.8 * first, "{first} -> {last}");
}

#[test]
fn a_fixed_step_that_raises_the_energy_stops_cleanly() {
    let p = EnergyFairingParams {
        step: StepRule::Fixed(10.0),
        ..params(TermWeights::default(), Laplacian::Uniform)
    };
    let mesh = noisy_sphere();
    let out = fair_energy(&mesh, &p).unwrap();
    assert!(matches!(out.stop, StopReason::EnergyIncreased { iteration: 1, .. }), "{:?}", out.stop);
    assert!(out.stop.to_string().contains("lower the step"));
    assert_eq!(out.mesh.positions(), mesh.positions());
    // A small fixed step works.
    let p = EnergyFairingParams { step: StepRule::Fixed(0.05), ..p };
    let out = fair_energy(&mesh, &p).unwrap();
    assert_eq!(out.stop, StopReason::MaxIterations);
    assert_eq!(out.history.len(), 31);
}

#[test]
fn boundary_vertices_stay_fixed() {
    let mesh = open_patch();
    let out = fair_energy(&mesh, &params(TermWeights::default(), Laplacian::Cotangent)).unwrap();
    let corners = crate::topology::Corners::new(&mesh);
    let mut moved_inside = false;
    for v in 0..mesh.n_vertices() {
        let d = (out.mesh.positions()[v] - mesh.positions()[v]).norm();
        if corners.boundary[v] || !corners.referenced[v] {
            assert_eq!(d, 0.0);
        } else {
            moved_inside |= d > 0.0;
        }
    }
    assert!(moved_inside);
    let free = EnergyFairingParams {
        boundary: Boundary::Free,
        ..params(TermWeights::default(), Laplacian::Cotangent)
    };
    let out = fair_energy(&mesh, &free).unwrap();
    assert!(
        (0..mesh.n_vertices())
            .any(|v| corners.boundary[v] && out.mesh.positions()[v] != mesh.positions()[v])
    );
}

#[test]
fn stops_on_tolerances() {
    let mesh = noisy_sphere();
    let p = EnergyFairingParams {
        stop: StopCriteria {
            max_iterations: 1000,
            energy_tolerance: 1e-2,
            gradient_tolerance: 0.0,
        },
        ..params(TermWeights { membrane: 0.0, bending: 0.0, angle: 1.0 }, Laplacian::Uniform)
    };
    let out = fair_energy(&mesh, &p).unwrap();
    assert_eq!(out.stop, StopReason::EnergyConverged);
    assert!(out.history.len() < 1000);
    let p = EnergyFairingParams {
        stop: StopCriteria {
            max_iterations: 1000,
            energy_tolerance: 0.0,
            gradient_tolerance: 1e30,
        },
        ..p
    };
    let out = fair_energy(&mesh, &p).unwrap();
    assert_eq!(out.stop, StopReason::GradientConverged);
    assert_eq!(out.history.len(), 1);
}

#[test]
fn observer_sees_every_record_and_bad_steps_are_rejected() {
    let mut seen = 0;
    let out = fair_energy_with(
        &noisy_sphere(),
        &params(TermWeights::default(), Laplacian::Uniform),
        |_| seen += 1,
    )
    .unwrap();
    assert_eq!(seen, out.history.len());
    for step in [
        StepRule::Fixed(0.0),
        StepRule::Fixed(f64::NAN),
        StepRule::Armijo { shrink: 1.5, sufficient_decrease: 0.1, max_backtracks: 3 },
    ] {
        let p = EnergyFairingParams { step, ..Default::default() };
        assert!(matches!(
            fair_energy(&noisy_sphere(), &p),
            Err(FairingError::InvalidParameter { .. })
        ));
    }
}
