//! Test fixtures (feature `testing`, not library API): the fairing step of `meridian demo`,
//! built-in shapes noised with a fixed seed and faired by each method, with the distances to the
//! clean shape. The tests, the `measure` example and the CLI's demo use it.

use meridian_mesh_core::{TriMesh, shapes};

use crate::descent::{EnergyFairingParams, StopCriteria};
use crate::energy::{Laplacian, TermWeights};
use crate::error::Result;
use crate::implicit::{ImplicitParams, TimeStep};
use crate::method::{Method, fair};
use crate::noise::gaussian_noise;
use crate::quality::{
    AnalyticSurface, Distances, TriangleQuality, analytic_distances, triangle_quality, volume,
};
use crate::smoothing::{LaplacianSmoothingParams, TaubinParams, VolumeRescale};

/// One shape × method result.
#[derive(Clone, Debug, PartialEq)]
pub struct DemoRow {
    /// Shape name (`icosphere`, `torus`).
    pub shape: &'static str,
    /// Method label.
    pub method: &'static str,
    /// Distances of the noised mesh's vertices to the clean surface.
    pub before: Distances,
    /// Distances of the faired mesh's vertices to the clean surface.
    pub after: Distances,
    /// Triangle quality before.
    pub quality_before: TriangleQuality,
    /// Triangle quality after.
    pub quality_after: TriangleQuality,
    /// Relative volume change `V_after / V_before − 1`.
    pub volume_change: f64,
}

/// The demo's shapes: a unit icosphere (3 subdivisions) and a torus (R = 1, r = 0.3, 48 × 24),
/// with their analytic surfaces.
pub fn demo_shapes() -> Result<Vec<(&'static str, TriMesh, AnalyticSurface)>> {
    Ok(vec![
        ("icosphere", shapes::icosphere(3)?, AnalyticSurface::Sphere { radius: 1.0 }),
        (
            "torus",
            shapes::torus(1.0, 0.3, 48, 24)?,
            AnalyticSurface::Torus { major: 1.0, minor: 0.3 },
        ),
    ])
}

/// The demo's methods, with fixed parameters (labels as printed).
pub fn demo_methods() -> Vec<(&'static str, Method)> {
    let energy = |weights, iterations| {
        Method::Energy(EnergyFairingParams {
            weights,
            laplacian: Laplacian::Cotangent,
            stop: StopCriteria { max_iterations: iterations, ..Default::default() },
            ..Default::default()
        })
    };
    vec![
        ("energy: membrane", energy(TermWeights { membrane: 1.0, bending: 0.0, angle: 0.0 }, 20)),
        (
            "energy: membrane+bending+angle",
            energy(TermWeights { membrane: 0.01, bending: 1.0, angle: 0.1 }, 50),
        ),
        (
            "implicit (λ = h², 2 steps, volume kept)",
            Method::Implicit(ImplicitParams {
                time: TimeStep::EdgeScaled(1.0),
                iterations: 2,
                volume: VolumeRescale::AlongNormals,
                ..Default::default()
            }),
        ),
        ("laplacian (trimesh defaults)", Method::Laplacian(LaplacianSmoothingParams::default())),
        (
            "taubin (λ 0.5, ν 0.53, 20)",
            Method::Taubin(TaubinParams { nu: 0.53, iterations: 20, ..Default::default() }),
        ),
    ]
}

/// Noises every demo shape with σ = `noise` × bounding-box diagonal and `seed`, fairs it with
/// every demo method and measures the result against the clean analytic surface.
///
/// ```
/// let rows = meridian_fairing::testing::fairing_demo(0.01, 7)?;
/// assert!(rows.iter().any(|r| r.after.rms < r.before.rms));
/// # Ok::<(), meridian_fairing::FairingError>(())
/// ```
///
/// # Errors
/// Only if a method fails (it does not on these shapes).
pub fn fairing_demo(noise: f64, seed: u64) -> Result<Vec<DemoRow>> {
    let mut rows = Vec::new();
    for (shape, clean, surface) in demo_shapes()? {
        let noisy = gaussian_noise(&clean, noise, seed)?;
        let before = analytic_distances(&noisy, &surface);
        let quality_before = triangle_quality(&noisy);
        for (method, m) in demo_methods() {
            let out = fair(&noisy, &m)?;
            rows.push(DemoRow {
                shape,
                method,
                before,
                after: analytic_distances(&out.mesh, &surface),
                quality_before,
                quality_after: triangle_quality(&out.mesh),
                volume_change: volume(&out.mesh) / volume(&noisy) - 1.0,
            });
        }
    }
    Ok(rows)
}
