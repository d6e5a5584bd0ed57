//! Discrete curvatures.
//!
//! - [`angle_defect`] / [`gaussian_curvature`]: the **integrated** Gaussian curvature
//!   `2π − Σθ` (libigl `gaussian_curvature`); divide by a vertex area for pointwise values.
//!   Gauss–Bonnet holds exactly: on a closed mesh the sum is `2πχ`.
//! - [`mean_curvature_normal`] / [`mean_curvature`]: from the cotangent Laplacian,
//!   `Hn = −½ M⁻¹ L x` (Voronoi `M`, libigl-sign `L`), pointwise `H = ½|M⁻¹Lx|` signed positive
//!   where `Hn` agrees with the outward (area-weighted) vertex normal: `1/r` on a sphere of radius
//!   `r` with outward normals.
//! - [`principal_curvatures`]: `k1 ≥ k2` and their directions by local quadric fitting, as
//!   libigl's `principal_curvature` (Panozzo et al. 2010) with its default 5-ring neighbourhood.

mod gaussian;
mod mean;
mod principal;

pub use gaussian::{angle_defect, gaussian_curvature};
pub use mean::{mean_curvature, mean_curvature_normal};
pub use principal::{PrincipalCurvatures, PrincipalParams, principal_curvatures};
