//! Seeded Gaussian noise on vertex positions, for tests, benches and the demo: mesh-core's
//! isotropic [`add_noise`] with σ given relative to the bounding box.

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::geometry::bounding_box;
use meridian_mesh_core::shapes::{NoiseDirection, add_noise};

use crate::error::{FairingError, Result};

/// Diagonal of the axis-aligned bounding box of the vertices (zero for an empty mesh).
pub fn bbox_diagonal(mesh: &TriMesh) -> f64 {
    if mesh.n_vertices() == 0 { 0.0 } else { bounding_box(mesh).diagonal() }
}

/// `mesh` with i.i.d. Gaussian noise of standard deviation `fraction · bbox diagonal` added to
/// every coordinate, drawn from a PCG stream seeded with `seed` (the same output on every
/// machine and thread count).
///
/// ```
/// let s = meridian_mesh_core::shapes::icosphere(2)?;
/// let a = meridian_fairing::noise::gaussian_noise(&s, 0.01, 3)?;
/// let b = meridian_fairing::noise::gaussian_noise(&s, 0.01, 3)?;
/// assert_eq!(a.positions(), b.positions());
/// # Ok::<(), meridian_fairing::FairingError>(())
/// ```
///
/// # Errors
/// [`FairingError::InvalidParameter`] unless `fraction` is finite and non-negative.
pub fn gaussian_noise(mesh: &TriMesh, fraction: f64, seed: u64) -> Result<TriMesh> {
    if !(fraction >= 0.0 && fraction.is_finite()) {
        return Err(FairingError::InvalidParameter {
            name: "fraction",
            reason: format!("the noise level must be finite and non-negative, got {fraction}"),
        });
    }
    let sigma = fraction * bbox_diagonal(mesh);
    Ok(add_noise(mesh, sigma, NoiseDirection::Isotropic, seed)?)
}
