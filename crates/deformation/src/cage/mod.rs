//! Cage deformation with mean value coordinates (Floater, Kós & Reimers 2005; Ju, Schaefer &
//! Warren 2005): every point is an affine combination of the vertices of a closed triangle
//! cage, `x = Σ_j λ_j(x) c_j` with `Σ_j λ_j = 1`; moving the cage vertices to `c'_j` moves the
//! point to `Σ_j λ_j(x) c'_j`. The coordinates are smooth inside the cage, positive inside a
//! convex one, and reproduce linear functions exactly (linear precision), so an affine map of
//! the cage moves the mesh by the same map.
//!
//! - [`Cage`]: a checked cage (closed, edge-manifold, consistently oriented, positive volume).
//! - [`mean_value_coordinates`]: the dense `points × cage vertices` matrix, for repeated poses;
//!   [`cage_deform`]: one pose, computed point by point without storing the matrix.
//!
//! Points outside the cage have coordinates too (mean value coordinates extend to all of
//! space), but the deformation there is rarely what the user wants, so they are refused unless
//! [`Outside::Allow`] is asked for. Inside or outside is decided by the cage's winding number,
//! computed in the same pass (the triangles' solid angles).
//!
//! - [`HarmonicCage`]: harmonic coordinates (Joshi et al. 2007) on a grid inside the cage, the
//!   alternative for non-convex cages (non-negative, no reach across gaps).

mod check;
mod harmonic;
mod mvc;
#[cfg(test)]
mod tests;

pub use check::Cage;
pub use harmonic::{HarmonicCage, RESOLUTIONS};
pub use mvc::{MAX_COORDINATES, Outside, cage_deform, mean_value_coordinates};
