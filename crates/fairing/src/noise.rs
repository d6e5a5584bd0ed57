//! Seeded Gaussian noise on vertex positions, for tests, benches and the demo.

use meridian_mesh_core::TriMesh;
use nalgebra::{Point3, Vector3};
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};

use crate::error::{FairingError, Result};

/// Diagonal of the axis-aligned bounding box of the vertices.
pub fn bbox_diagonal(mesh: &TriMesh) -> f64 {
    let p = mesh.positions();
    let (mut lo, mut hi) = (p[0].coords, p[0].coords);
    for q in p {
        lo = lo.inf(&q.coords);
        hi = hi.sup(&q.coords);
    }
    (hi - lo).norm()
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
        return Err(FairingError::InvalidParameter(format!(
            "the noise level must be finite and non-negative, got {fraction}"
        )));
    }
    let sigma = fraction * bbox_diagonal(mesh);
    let normal = Normal::new(0.0, sigma)
        .map_err(|e| FairingError::InvalidParameter(format!("noise level: {e}")))?;
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let pos: Vec<Point3<f64>> = mesh
        .positions()
        .iter()
        .map(|p| {
            let d = Vector3::new(
                normal.sample(&mut rng),
                normal.sample(&mut rng),
                normal.sample(&mut rng),
            );
            p + d
        })
        .collect();
    Ok(mesh.with_positions(pos)?)
}
