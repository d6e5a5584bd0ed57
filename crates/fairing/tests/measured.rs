//! Measured quality on noised procedural shapes (σ = 1% of the bounding-box diagonal, seed 1):
//! the claims of the crate docs, as assertions. `cargo test -p meridian-fairing --test measured
//! -- --nocapture` prints the numbers.

#![allow(clippy::unwrap_used, clippy::print_stdout)]

use meridian_fairing::descent::{EnergyFairingParams, StopCriteria, fair_energy};
use meridian_fairing::energy::{Laplacian, TermWeights};
use meridian_fairing::noise::gaussian_noise;
use meridian_fairing::quality::triangle_quality;
use meridian_fairing::testing::{demo_shapes, fairing_demo};

#[test]
fn three_terms_leave_triangles_closer_to_equilateral_than_membrane_only() {
    for (name, clean, _) in demo_shapes().unwrap() {
        let noisy = gaussian_noise(&clean, 0.01, 1).unwrap();
        for lap in [Laplacian::Uniform, Laplacian::Cotangent] {
            let run = |weights| {
                let p = EnergyFairingParams {
                    weights,
                    laplacian: lap,
                    stop: StopCriteria { max_iterations: 30, ..Default::default() },
                    ..Default::default()
                };
                triangle_quality(&fair_energy(&noisy, &p).unwrap().mesh)
            };
            let membrane = run(TermWeights { membrane: 1.0, bending: 0.0, angle: 0.0 });
            let all = run(TermWeights { membrane: 1.0, bending: 0.01, angle: 0.05 });
            println!(
                "{name} {lap:?}: mean |θ−60°| membrane-only {:.2}°, all three {:.2}°; min angle {:.2}° vs {:.2}°; mean aspect {:.4} vs {:.4}",
                membrane.mean_angle_deviation,
                all.mean_angle_deviation,
                membrane.min_angle,
                all.min_angle,
                membrane.mean_aspect_ratio,
                all.mean_aspect_ratio
            );
            // Measured (30 iterations, seed 1): icosphere uniform 2.61° → 1.18°, cotangent
            // 9.43° → 1.03°; torus uniform 32.17° → 12.32°, cotangent 36.78° → 7.24°.
            assert!(
                all.mean_angle_deviation < 0.6 * membrane.mean_angle_deviation,
                "{name} {lap:?}: {} vs {}",
                all.mean_angle_deviation,
                membrane.mean_angle_deviation
            );
            assert!(all.mean_aspect_ratio < membrane.mean_aspect_ratio);
        }
    }
}

#[test]
fn fairing_brings_the_noised_shapes_closer_to_the_clean_surface() {
    for r in fairing_demo(0.01, 1).unwrap() {
        println!(
            "{} / {}: RMS {:.5} -> {:.5}, max {:.5} -> {:.5}, mean |θ−60°| {:.2}° -> {:.2}°, volume {:+.2}%",
            r.shape,
            r.method,
            r.before.rms,
            r.after.rms,
            r.before.max,
            r.after.max,
            r.quality_before.mean_angle_deviation,
            r.quality_after.mean_angle_deviation,
            100.0 * r.volume_change
        );
        if r.method.starts_with("taubin")
            || r.method.starts_with("implicit")
            || r.method.contains("bending")
        {
            assert!(r.after.rms < 0.8 * r.before.rms, "{} / {}", r.shape, r.method);
        }
        assert!(r.after.rms.is_finite() && r.quality_after.min_angle.is_finite());
    }
}
