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

use faer::Mat;
use meridian_mesh_core::TriMesh;
use meridian_mesh_core::nalgebra::{DMatrix, DVector};
use meridian_operators::laplacian::cotan_laplacian;
use meridian_operators::mass;
use meridian_operators::solver::{MinQuadWithFixed, add_scaled};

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
        let zero = mass::diagonal(&vec![0.0; sub.n_vertices()]);
        let neg_l = add_scaled(&zero, &l, -1.0).map_err(op_err)?;
        let solver = MinQuadWithFixed::new(&neg_l, &known, None).map_err(op_err)?;
        Ok(Some(Self { known, pinned, solver: Some(solver) }))
    }

    /// Whether local vertex `i` is pinned.
    pub fn is_pinned(&self, i: usize) -> bool {
        self.pinned[i]
    }

    /// Solves for the patch's distances (local order). `div` is the divergence at every input
    /// vertex, `value` the current distance at every input vertex (read at the cut vertices),
    /// `constraints` local free vertices with target values.
    ///
    /// Returns `None` when a pinned value is not finite (the patch is unreachable).
    pub fn solve(
        &self,
        patch: &Patch,
        div: &[f64],
        value: &[f64],
        constraints: &[(u32, f64)],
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
        let m = constraints.len();
        let b = Mat::<f64>::from_fn(n, 1 + m, |i, j| {
            if j == 0 {
                div[patch.vertices[i] as usize]
            } else if constraints[j - 1].0 as usize == i {
                -1.0
            } else {
                0.0
            }
        });
        let y = Mat::<f64>::from_fn(
            self.known.len(),
            1 + m,
            |i, j| if j == 0 { y_vals[i] } else { 0.0 },
        );
        let x = solver.solve(b.as_ref(), y.as_ref(), None).map_err(op_err)?;
        let mut phi: Vec<f64> = (0..n).map(|i| x[(i, 0)]).collect();
        if m > 0 {
            let g = DMatrix::from_fn(m, m, |i, j| x[(constraints[i].0 as usize, 1 + j)]);
            let r = DVector::from_fn(m, |i, _| constraints[i].1 - phi[constraints[i].0 as usize]);
            if let Some(lambda) = g.lu().solve(&r) {
                for (j, l) in lambda.iter().enumerate() {
                    for (i, p) in phi.iter_mut().enumerate() {
                        *p += l * x[(i, 1 + j)];
                    }
                }
            }
        }
        Ok(Some(phi))
    }
}
