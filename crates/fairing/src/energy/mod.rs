//! The three fairing energies and their exact gradients.
//!
//! With positions `x` (one point per vertex), edge weights `w_ij` and barycentric vertex areas
//! `A_i` (a third of the incident triangle areas):
//!
//! - **membrane** `E_mem = ½ Σ_{edges ij} w_ij ‖x_i − x_j‖²`, with `w_ij = 1` ([`Laplacian::Uniform`])
//!   or `w_ij = ½ (cot α_ij + cot β_ij)` ([`Laplacian::Cotangent`]). With cotangent weights the
//!   energy equals the surface area (Σ_k cot θ_k ℓ_k² = 4A per triangle), and its fully
//!   differentiated gradient equals the frozen-weight gradient `−L x` (the mean-curvature normal):
//!   the derivative of the weights contributes nothing. Both linearisations are offered anyway and
//!   tested to agree.
//! - **bending** `E_bend = ½ Σ_i A_i ‖Δx_i‖²` with `Δ = M⁻¹ L`, `M = diag(A_i)` and `L` the
//!   Laplacian of the same weights (libigl's sign: negative semi-definite), i.e.
//!   `E_bend = ½ Σ_i ‖(L x)_i‖² / A_i`. Here the two linearisations differ:
//!   [`Linearisation::Frozen`] keeps `L` and `M` fixed, giving `∇E = L M⁻¹ L x` (the classic
//!   bi-Laplacian fairing flow); [`Linearisation::Differentiated`] adds the derivatives of the
//!   areas and of the cotangent weights, which is the exact gradient of `E_bend` as a function of
//!   the positions (the one the finite-difference tests check).
//! - **angle** `E_angle = Σ_triangles Σ_k (θ_k − π/3)²`, angles in radians; no weights, so no
//!   linearisation choice.
//!
//! Degenerate triangles: cotangents are clamped (see the crate's `geom` kernels) and vertex areas
//! are floored at `1e-12` times the mean vertex area of the mesh the evaluator was built on (a
//! floored area is a constant, so its derivative is zero), so energies and gradients are always
//! finite. Unreferenced vertices carry no energy and get a zero gradient.

mod eval;
mod face;

use meridian_mesh_core::TriMesh;
use nalgebra::Vector3;

use crate::error::{FairingError, Result};
pub(crate) use eval::{Evaluator, Frozen};

/// Edge weights of the membrane term and of the Laplacian in the bending term.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Laplacian {
    /// `w_ij = 1` for every edge (the umbrella / graph Laplacian).
    Uniform,
    /// `w_ij = ½ (cot α_ij + cot β_ij)` (the cotangent Laplacian).
    #[default]
    Cotangent,
}

/// Whether the weights and areas that depend on the positions are differentiated or frozen.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Linearisation {
    /// Exact gradient of the energy as a function of the positions.
    #[default]
    Differentiated,
    /// Weights and areas are evaluated at the start of each descent step and held constant during
    /// it (the classic fairing flow); the line search then works on that frozen energy.
    Frozen,
}

/// Non-negative weight of each term in the total energy `E = Σ weight · E_term`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TermWeights {
    /// Weight of `E_mem`.
    pub membrane: f64,
    /// Weight of `E_bend`.
    pub bending: f64,
    /// Weight of `E_angle`.
    pub angle: f64,
}

impl Default for TermWeights {
    /// Membrane only.
    fn default() -> Self {
        Self { membrane: 1.0, bending: 0.0, angle: 0.0 }
    }
}

impl TermWeights {
    pub(crate) fn check(&self) -> Result<()> {
        for (name, w) in
            [("membrane", self.membrane), ("bending", self.bending), ("angle", self.angle)]
        {
            if !(w >= 0.0 && w.is_finite()) {
                return Err(FairingError::InvalidParameter {
                    name,
                    reason: format!("the weight must be finite and non-negative, got {w}"),
                });
            }
        }
        if self.membrane + self.bending + self.angle == 0.0 {
            return Err(FairingError::InvalidParameter {
                name: "membrane",
                reason: "every term weight (membrane, bending, angle) is zero; give one a \
                         positive weight"
                    .into(),
            });
        }
        Ok(())
    }
}

/// Value of each (unweighted) term.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energies {
    /// `E_mem`.
    pub membrane: f64,
    /// `E_bend`.
    pub bending: f64,
    /// `E_angle`.
    pub angle: f64,
}

impl Energies {
    /// `Σ weight · E_term`.
    pub fn weighted(&self, w: &TermWeights) -> f64 {
        w.membrane * self.membrane + w.bending * self.bending + w.angle * self.angle
    }

    pub(crate) fn is_finite(&self) -> bool {
        self.membrane.is_finite() && self.bending.is_finite() && self.angle.is_finite()
    }
}

/// The three energies of `mesh`.
///
/// ```
/// use meridian_fairing::energy::{energies, Laplacian};
/// let sphere = meridian_mesh_core::shapes::icosphere(3)?;
/// let e = energies(&sphere, Laplacian::Cotangent)?;
/// // With cotangent weights the membrane energy is the surface area.
/// let area = meridian_mesh_core::geometry::total_area(&sphere);
/// assert!((e.membrane - area).abs() < 1e-12 * area);
/// # Ok::<(), meridian_fairing::FairingError>(())
/// ```
///
/// # Errors
/// [`FairingError::NotEdgeManifold`] (bending needs an edge-manifold mesh),
/// [`FairingError::Degenerate`] when the total area is zero.
pub fn energies(mesh: &TriMesh, laplacian: Laplacian) -> Result<Energies> {
    let w = TermWeights { membrane: 1.0, bending: 1.0, angle: 1.0 };
    let mut ev = Evaluator::new(mesh, w, laplacian)?;
    Ok(ev.energy(&coords(mesh), None))
}

/// The three energies of `mesh` and the gradient of `Σ weight · E_term` with respect to every
/// vertex position, with weights and areas differentiated or frozen at the current positions
/// (for the frozen variant the energies are the true ones and the gradient is that of the frozen
/// energy at the same point).
///
/// ```
/// use meridian_fairing::energy::{gradient, Laplacian, Linearisation, TermWeights};
/// let sphere = meridian_mesh_core::shapes::icosphere(2)?;
/// let w = TermWeights { membrane: 1.0, bending: 0.1, angle: 0.01 };
/// let (_, g) = gradient(&sphere, &w, Laplacian::Cotangent, Linearisation::Differentiated)?;
/// assert_eq!(g.len(), sphere.n_vertices());
/// # Ok::<(), meridian_fairing::FairingError>(())
/// ```
///
/// # Errors
/// As [`energies`], plus [`FairingError::InvalidParameter`] for negative or all-zero weights.
pub fn gradient(
    mesh: &TriMesh,
    weights: &TermWeights,
    laplacian: Laplacian,
    linearisation: Linearisation,
) -> Result<(Energies, Vec<Vector3<f64>>)> {
    weights.check()?;
    let mut ev = Evaluator::new(mesh, *weights, laplacian)?;
    let x = coords(mesh);
    let mut g = vec![Vector3::zeros(); x.len()];
    let frozen = match linearisation {
        Linearisation::Differentiated => None,
        Linearisation::Frozen => Some(ev.freeze(&x)),
    };
    let e = ev.energy_gradient(&x, frozen.as_ref(), &mut g);
    Ok((e, g))
}

/// Positions as vectors.
pub(crate) fn coords(mesh: &TriMesh) -> Vec<Vector3<f64>> {
    mesh.positions().iter().map(|p| p.coords).collect()
}

#[cfg(test)]
mod tests;
