//! Volume restoration in implicit fairing: the regression for the inflating torus (a uniform
//! rescale about the centroid kept the volume by growing the ring, step after step).

#![allow(clippy::unwrap_used)]

use meridian_fairing::implicit::{ImplicitParams, OperatorUpdate, implicit_fairing};
use meridian_fairing::noise::gaussian_noise;
use meridian_fairing::quality::{AnalyticSurface, analytic_distances, volume};
use meridian_fairing::smoothing::VolumeRescale;
use meridian_mesh_core::TriMesh;

fn mean_ring_radius(m: &TriMesh) -> f64 {
    m.positions().iter().map(|p| p.x.hypot(p.y)).sum::<f64>() / m.n_vertices() as f64
}

#[test]
fn normal_offset_keeps_the_torus_volume_without_inflating_it() {
    let clean = meridian_mesh_core::shapes::torus(1.0, 0.3, 48, 24).unwrap();
    let noisy = gaussian_noise(&clean, 0.01, 1).unwrap();
    let surface = AnalyticSurface::Torus { major: 1.0, minor: 0.3 };
    let before = analytic_distances(&noisy, &surface).rms;
    let v0 = volume(&noisy);
    for update in [OperatorUpdate::Frozen, OperatorUpdate::Reassembled] {
        // k steps in one call = the state after step k (the restoration runs after every step).
        for steps in 1..=2 {
            let p = ImplicitParams {
                iterations: steps,
                update,
                volume: VolumeRescale::AlongNormals,
                ..Default::default()
            };
            let out = implicit_fairing(&noisy, &p).unwrap();
            let rel = (volume(&out) / v0 - 1.0).abs();
            assert!(rel < 1e-9, "{update:?} step {steps}: volume off by {rel:e}");
            let after = analytic_distances(&out, &surface).rms;
            assert!(after < 0.7 * before, "{update:?} step {steps}: RMS {before} -> {after}");
            // No inflation: the ring radius stays at the clean one (within the flow's own drift).
            let r = mean_ring_radius(&out);
            assert!((r - 1.0).abs() < 0.03, "{update:?} step {steps}: ring radius {r}");
        }
    }
}

#[test]
fn centroid_scaling_still_suits_a_sphere() {
    let clean = meridian_mesh_core::shapes::icosphere(3).unwrap();
    let noisy = gaussian_noise(&clean, 0.01, 1).unwrap();
    let sphere = AnalyticSurface::Sphere { radius: 1.0 };
    let before = analytic_distances(&noisy, &sphere).rms;
    for volume_mode in [VolumeRescale::AboutCentroid, VolumeRescale::AlongNormals] {
        let p = ImplicitParams { iterations: 3, volume: volume_mode, ..Default::default() };
        let out = implicit_fairing(&noisy, &p).unwrap();
        assert!((volume(&out) / volume(&noisy) - 1.0).abs() < 1e-9);
        assert!(analytic_distances(&out, &sphere).rms < 0.7 * before, "{volume_mode:?}");
    }
}
