use nalgebra::Vector3;
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};
use rand_pcg::Pcg64;

use crate::error::{MeshError, Result};
use crate::geometry::{NormalWeighting, vertex_normals};
use crate::mesh::TriMesh;

/// Direction of the displacement added by [`add_noise`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum NoiseDirection {
    /// Along the area-weighted vertex normal: one scalar N(0, σ²) per vertex.
    #[default]
    AlongNormals,
    /// Isotropic: an N(0, σ²) displacement per coordinate.
    Isotropic,
}

/// The mesh with seeded Gaussian noise of standard deviation `sigma` (in mesh units) added to
/// every vertex; connectivity is shared with the input. The same seed gives the same mesh on
/// every machine and thread count (the draws are sequential from a PCG64 stream).
///
/// ```
/// use meridian_mesh_core::shapes::{add_noise, icosphere, NoiseDirection};
/// let s = icosphere(2)?;
/// let a = add_noise(&s, 0.01, NoiseDirection::AlongNormals, 7)?;
/// let b = add_noise(&s, 0.01, NoiseDirection::AlongNormals, 7)?;
/// assert_eq!(a.positions(), b.positions());
/// assert_ne!(a.positions(), s.positions());
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// [`MeshError::InvalidArgument`] when `sigma` is negative or not finite.
pub fn add_noise(
    mesh: &TriMesh,
    sigma: f64,
    direction: NoiseDirection,
    seed: u64,
) -> Result<TriMesh> {
    let normal = Normal::new(0.0, sigma)
        .ok()
        .filter(|_| sigma.is_finite() && sigma >= 0.0)
        .ok_or_else(|| MeshError::InvalidParameter {
            name: "sigma",
            reason: format!("noise sigma must be finite and >= 0, got {sigma}"),
        })?;
    let mut rng = Pcg64::seed_from_u64(seed);
    let positions = match direction {
        NoiseDirection::AlongNormals => {
            let normals = vertex_normals(mesh, NormalWeighting::Area);
            mesh.positions()
                .iter()
                .zip(&normals)
                .map(|(p, n)| p + n * normal.sample(&mut rng))
                .collect()
        }
        NoiseDirection::Isotropic => mesh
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
            .collect(),
    };
    mesh.with_positions(positions)
}
