//! The per-patch Poisson step: the heat method's `L φ = ∇·X` on one patch, with the cut vertices
//! pinned (Dirichlet) at their band distances instead of the heat method's single global shift.
//!
//! `−L` of the patch's own cotangent Laplacian is factored once, with the cut vertices as the
//! known rows ([`MinQuadWithFixed`]). At a free vertex every incident face belongs to the patch,
//! so the patch Laplacian's row equals the whole mesh's and the divergence computed on the whole
//! mesh is the right right-hand side.
//!
//! Sources inside the patch (away from the cuts) add point constraints `φ(c) = g` (zero at a
//! vertex source, the straight-line distance at the corners of a face-point source). The known
//! rows are fixed at factorisation time, so each constraint is a Lagrange multiplier instead:
//! `φ = φ₀ + Σ λⱼ ψⱼ` with `−L ψⱼ = e_cⱼ` (zero on the cuts), solved in the same multi-column
//! solve, and the small dense system `G λ = g − φ₀(c)`, `G_ij = ψⱼ(cᵢ)`, gives the multipliers.
//! The `ψⱼ` and the LU factors of `G` depend on the sources only, so they are computed once per
//! source set ([`Lagrange`]) and every round costs one single-column solve per patch.

use faer::Mat;
use meridian_mesh_core::TriMesh;
use meridian_mesh_core::nalgebra::{DMatrix, DVector, Dyn, LU};
use meridian_operators::laplacian::cotan_laplacian;
use meridian_operators::solver::{MinQuadWithFixed, negated};

use super::patches::Patch;
use crate::error::{GeodesicsError, Result};
use crate::heat::op_err;

/// One patch's factored Dirichlet Poisson problem.
#[derive(Debug)]
pub(crate) struct PatchPoisson {
    /// Local indices of the pinned (cut) vertices, in the order of the fixed values.
    known: Vec<u32>,
    /// Local vertex → is it pinned.
    pinned: Vec<bool>,
    /// `None` when every vertex of the patch is pinned.
    solver: Option<MinQuadWithFixed>,
}

impl PatchPoisson {
    /// Factors the patch's problem, or `None` when the patch has no cut vertex (it is then a
    /// whole component, where the plain heat method is the answer).
    ///
    /// # Errors
    /// [`GeodesicsError::DegenerateFace`] for a zero-area face, or a failed factorisation.
    pub fn new(mesh: &TriMesh, patch: &Patch, is_cut: &[bool]) -> Result<Option<Self>> {
        let pinned: Vec<bool> = patch.vertices.iter().map(|&v| is_cut[v as usize]).collect();
        if !pinned.iter().any(|&p| p) {
            return Ok(None);
        }
        let known: Vec<u32> = (0..pinned.len() as u32).filter(|&i| pinned[i as usize]).collect();
        if known.len() == pinned.len() {
            return Ok(Some(Self { known, pinned, solver: None }));
        }
        let pos = mesh.positions();
        let faces = mesh.faces();
        let local = |v: u32| patch.local(v).unwrap_or(0) as u32;
        let sub = TriMesh::new(
            patch.vertices.iter().map(|&v| pos[v as usize]).collect(),
            patch.faces.iter().map(|&f| faces[f as usize].map(local)).collect(),
        )
        .map_err(|_| GeodesicsError::DegenerateFace { face: patch.faces[0] as usize })?;
        let l = cotan_laplacian(&sub).map_err(op_err)?;
        let solver = MinQuadWithFixed::new(&negated(&l), &known, None).map_err(op_err)?;
        Ok(Some(Self { known, pinned, solver: Some(solver) }))
    }

    /// Whether local vertex `i` is pinned.
    pub fn is_pinned(&self, i: usize) -> bool {
        self.pinned[i]
    }

    /// The point constraints' part of the solution, independent of the pinned values and of
    /// the round: the columns `ψⱼ` (`−L ψⱼ = e_cⱼ`, zero on the cuts) and the LU factors of
    /// `G`. `None` without constraints (or for a fully pinned patch).
    pub fn lagrange(&self, n: usize, constraints: &[(u32, f64)]) -> Result<Option<Lagrange>> {
        let (Some(solver), false) = (&self.solver, constraints.is_empty()) else {
            return Ok(None);
        };
        let m = constraints.len();
        let b = Mat::<f64>::from_fn(
            n,
            m,
            |i, j| if constraints[j].0 as usize == i { -1.0 } else { 0.0 },
        );
        let y = Mat::<f64>::zeros(self.known.len(), m);
        let psi = solver.solve(b.as_ref(), y.as_ref(), None).map_err(op_err)?;
        let g = DMatrix::from_fn(m, m, |i, j| psi[(constraints[i].0 as usize, j)]);
        Ok(Some(Lagrange {
            psi,
            g: g.lu(),
            at: constraints.iter().map(|c| c.0).collect(),
            target: constraints.iter().map(|c| c.1).collect(),
        }))
    }

    /// Solves for the patch's distances (local order). `div` is the divergence at every input
    /// vertex, `value` the current distance at every input vertex (read at the cut vertices),
    /// `lagrange` the point constraints prepared by [`PatchPoisson::lagrange`].
    ///
    /// Returns `None` when a pinned value is not finite (the patch is unreachable).
    pub fn solve(
        &self,
        patch: &Patch,
        div: &[f64],
        value: &[f64],
        lagrange: Option<&Lagrange>,
    ) -> Result<Option<Vec<f64>>> {
        let y_vals: Vec<f64> =
            self.known.iter().map(|&i| value[patch.vertices[i as usize] as usize]).collect();
        if y_vals.iter().any(|y| !y.is_finite()) {
            return Ok(None);
        }
        let Some(solver) = &self.solver else {
            return Ok(Some(patch.vertices.iter().map(|&v| value[v as usize]).collect()));
        };
        let n = patch.vertices.len();
        let b = Mat::<f64>::from_fn(n, 1, |i, _| div[patch.vertices[i] as usize]);
        let y = Mat::<f64>::from_fn(self.known.len(), 1, |i, _| y_vals[i]);
        let x = solver.solve(b.as_ref(), y.as_ref(), None).map_err(op_err)?;
        let mut phi: Vec<f64> = (0..n).map(|i| x[(i, 0)]).collect();
        if let Some(lg) = lagrange {
            let m = lg.at.len();
            let r = DVector::from_fn(m, |i, _| lg.target[i] - phi[lg.at[i] as usize]);
            if let Some(lambda) = lg.g.solve(&r) {
                for (j, l) in lambda.iter().enumerate() {
                    for (i, p) in phi.iter_mut().enumerate() {
                        *p += l * lg.psi[(i, j)];
                    }
                }
            }
        }
        Ok(Some(phi))
    }
}

/// A patch's point constraints for one source set (see [`PatchPoisson::lagrange`]).
pub(crate) struct Lagrange {
    psi: Mat<f64>,
    g: LU<f64, Dyn, Dyn>,
    at: Vec<u32>,
    target: Vec<f64>,
}
