//! Spectral conformal parameterisation (Mullen et al. 2008): the smallest non-trivial
//! generalised eigenvector of `Q x = λ B x`, `Q` the conformal energy and `B` the boundary mass,
//! with no pins.
//!
//! Shift-invert on one Cholesky factorisation of `K = Q + σB` (σ small; `K` is definite because
//! `B` is positive on the null space of `Q`, the two translations), handed to faer's partial
//! self-adjoint eigensolver (Krylov–Schur). `B` is zero off the boundary, so the symmetric
//! operator lives on the `2·n_b` boundary unknowns: `S y = B_b^½ [K⁻¹ (B^½ y)]_b`, whose
//! eigenvalues are `1 / (λ + σ)` (largest ↔ smallest λ). The two trivial eigenvectors
//! (`B_b^½ · 1` on the u half, on the v half) are projected out of `S`, so the largest eigenpair
//! of the projected operator is the wanted one; the interior follows from one more solve,
//! `x = K⁻¹ B^½ y / μ`. The smallest non-trivial eigenvalue is double (a map and its 90°
//! rotation): any vector of that plane is the same map up to a rotation.

use std::sync::atomic::{AtomicBool, Ordering};

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::matrix_free::LinOp;
use faer::matrix_free::eigen::{
    PartialEigenParams, partial_self_adjoint_eigen, partial_self_adjoint_eigen_scratch,
};
use faer::{Col, Mat, MatMut, MatRef, Par};
use meridian_mesh_core::TriMesh;
use meridian_operators::solver::{SpdSolver, add_scaled};

use crate::check::patches;
use crate::error::{ParameterizationError, Result};
use crate::lscm::conformal_energy;

/// Restart cap of the Krylov–Schur eigensolver in [`spectral_conformal`].
pub const MAX_ITERATIONS: usize = 1000;

/// faer's Krylov–Schur needs an operator larger than twice its minimal subspace (32); smaller
/// boundaries are solved densely.
const KRYLOV_MIN: usize = 64;

/// Eigenpairs asked for: the double smallest non-trivial one and a guard.
const N_EIG: usize = 3;

/// The projected shift-invert operator on the boundary unknowns.
struct ShiftInvert<'a> {
    solver: &'a SpdSolver,
    /// `2n` unknowns of `K`.
    n2: usize,
    /// Boundary unknowns (indices into `0..2n`) and `B^½` on them.
    dofs: Vec<usize>,
    sqrt_b: Vec<f64>,
    /// Unit trivial vectors (u translation, v translation) in boundary coordinates.
    trivial: [Vec<f64>; 2],
    failed: AtomicBool,
}

impl std::fmt::Debug for ShiftInvert<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ShiftInvert").field("n_boundary_dofs", &self.dofs.len()).finish()
    }
}

impl ShiftInvert<'_> {
    fn project(&self, y: &mut [f64]) {
        for t in &self.trivial {
            let c: f64 = t.iter().zip(y.iter()).map(|(a, b)| a * b).sum();
            y.iter_mut().zip(t).for_each(|(v, a)| *v -= c * a);
        }
    }

    /// `K⁻¹ B^½ y` on all `2n` unknowns.
    fn lift(&self, y: &[f64]) -> Option<Mat<f64>> {
        let mut full = Mat::<f64>::zeros(self.n2, 1);
        for ((&d, &s), &v) in self.dofs.iter().zip(&self.sqrt_b).zip(y) {
            full[(d, 0)] = s * v;
        }
        self.solver.solve_in_place(full.as_mut()).ok()?;
        Some(full)
    }
}

impl LinOp<f64> for ShiftInvert<'_> {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }

    fn nrows(&self) -> usize {
        self.dofs.len()
    }

    fn ncols(&self) -> usize {
        self.dofs.len()
    }

    fn apply(&self, mut out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, _par: Par, _: &mut MemStack) {
        for j in 0..rhs.ncols() {
            let mut y: Vec<f64> = (0..rhs.nrows()).map(|i| rhs[(i, j)]).collect();
            self.project(&mut y);
            let Some(x) = self.lift(&y) else {
                self.failed.store(true, Ordering::Relaxed);
                (0..out.nrows()).for_each(|i| out[(i, j)] = 0.0);
                continue;
            };
            let mut z: Vec<f64> =
                self.dofs.iter().zip(&self.sqrt_b).map(|(&d, &s)| s * x[(d, 0)]).collect();
            self.project(&mut z);
            for (i, v) in z.into_iter().enumerate() {
                out[(i, j)] = v;
            }
        }
    }

    fn conj_apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, par: Par, s: &mut MemStack) {
        // Real and symmetric.
        self.apply(out, rhs, par, s);
    }
}

/// The smallest non-trivial eigenpair `(λ, x)` of `Q x = λ B x` (`x` of length `2n`, `[u; v]`).
pub(crate) fn smallest_nontrivial(mesh: &TriMesh) -> Result<(f64, Vec<f64>)> {
    let n = mesh.n_vertices();
    let q = conformal_energy(mesh)?;
    let bm = boundary_mass(mesh);
    let bmat = meridian_operators::mass::diagonal(&bm);
    let tq: f64 = q.triplet_iter().filter(|e| e.row == e.col).map(|e| *e.val).sum();
    let tb: f64 = bm.iter().sum();
    let sigma = 1e-6 * tq / tb;
    let solver = SpdSolver::new(&add_scaled(&q, &bmat, sigma)?)?;

    let dofs: Vec<usize> = (0..2 * n).filter(|&i| bm[i] > 0.0).collect();
    let sqrt_b: Vec<f64> = dofs.iter().map(|&i| bm[i].sqrt()).collect();
    let trivial = [0, 1].map(|half| {
        let mut t: Vec<f64> = dofs
            .iter()
            .zip(&sqrt_b)
            .map(|(&d, &s)| if (d >= n) == (half == 1) { s } else { 0.0 })
            .collect();
        let norm = t.iter().map(|x| x * x).sum::<f64>().sqrt();
        t.iter_mut().for_each(|x| *x /= norm);
        t
    });
    let op =
        ShiftInvert { solver: &solver, n2: 2 * n, dofs, sqrt_b, trivial, failed: false.into() };
    let m = op.dofs.len();
    if m < 2 + N_EIG {
        return Err(ParameterizationError::NoConvergence(0));
    }
    let (mu, y) = if m > KRYLOV_MIN { krylov(&op, n, mesh.positions())? } else { dense(&op)? };
    if !(mu.is_finite() && mu > 0.0) {
        return Err(ParameterizationError::NoConvergence(MAX_ITERATIONS));
    }
    let mut y = y;
    op.project(&mut y);
    let x = op.lift(&y).ok_or(ParameterizationError::NoConvergence(MAX_ITERATIONS))?;
    let x: Vec<f64> = (0..2 * n).map(|i| x[(i, 0)] / mu).collect();
    Ok((1.0 / mu - sigma, x))
}

/// Largest eigenpair of the projected operator by faer's partial self-adjoint eigensolver.
fn krylov(op: &ShiftInvert<'_>, n: usize, p: &[nalgebra::Point3<f64>]) -> Result<(f64, Vec<f64>)> {
    let m = op.dofs.len();
    // A deterministic start: the surface's own coordinates on the boundary, projected.
    let mut v0: Vec<f64> = op
        .dofs
        .iter()
        .map(|&d| if d < n { p[d].x + 0.3 * p[d].z } else { p[d - n].y - 0.1 * p[d - n].z })
        .collect();
    op.project(&mut v0);
    let v0 = Col::from_fn(m, |i| v0[i]);
    let params = PartialEigenParams { max_restarts: MAX_ITERATIONS, ..Default::default() };
    let mut vecs = Mat::<f64>::zeros(m, N_EIG);
    let mut vals = vec![0.0; N_EIG];
    let mut mem = MemBuffer::new(partial_self_adjoint_eigen_scratch(op, N_EIG, Par::Seq, params));
    let info = partial_self_adjoint_eigen(
        vecs.as_mut(),
        &mut vals,
        op,
        v0.as_ref(),
        1e-12,
        Par::Seq,
        MemStack::new(&mut mem),
        params,
    );
    if op.failed.load(Ordering::Relaxed) || info.n_converged_eigen == 0 {
        return Err(ParameterizationError::NoConvergence(MAX_ITERATIONS));
    }
    let best =
        (0..info.n_converged_eigen).max_by(|&a, &b| vals[a].total_cmp(&vals[b])).unwrap_or(0);
    check_mu(vals[best])?;
    Ok((vals[best], (0..m).map(|i| vecs[(i, best)]).collect()))
}

/// The same for a small boundary: the projected operator applied to the identity, then a dense
/// symmetric eigensolve.
fn dense(op: &ShiftInvert<'_>) -> Result<(f64, Vec<f64>)> {
    let m = op.dofs.len();
    let id = Mat::<f64>::identity(m, m);
    let mut s = Mat::<f64>::zeros(m, m);
    op.apply(
        s.as_mut(),
        id.as_ref(),
        Par::Seq,
        MemStack::new(&mut MemBuffer::new(StackReq::EMPTY)),
    );
    if op.failed.load(Ordering::Relaxed) {
        return Err(ParameterizationError::NoConvergence(0));
    }
    let sym = nalgebra::DMatrix::from_fn(m, m, |i, j| 0.5 * (s[(i, j)] + s[(j, i)]));
    let eig = nalgebra::SymmetricEigen::new(sym);
    let best = eig.eigenvalues.imax();
    check_mu(eig.eigenvalues[best])?;
    Ok((eig.eigenvalues[best], eig.eigenvectors.column(best).iter().copied().collect()))
}

fn check_mu(mu: f64) -> Result<()> {
    if mu.is_finite() && mu > 0.0 { Ok(()) } else { Err(ParameterizationError::NoConvergence(0)) }
}

/// The spectral conformal map of a single-component disk-like mesh, scaled so that its UV area
/// equals the surface area and centred at the origin.
///
/// ```
/// let disk = meridian_mesh_core::shapes::disk(1.0, 5, 20)?;
/// let uv = meridian_parameterization::spectral_conformal(&disk)?;
/// let s = meridian_parameterization::summarize(&disk, &uv)?;
/// assert_eq!(s.flipped, 0);
/// assert!(s.angle_mean < 1e-6);
/// # Ok::<(), meridian_parameterization::ParameterizationError>(())
/// ```
///
/// # Errors
/// The checks of [`crate::lscm`]; [`ParameterizationError::InvalidPins`] for several components
/// (each would need its own eigenproblem: use LSCM); [`ParameterizationError::NoConvergence`].
pub fn spectral_conformal(mesh: &TriMesh) -> Result<Vec<[f64; 2]>> {
    let patches = patches(mesh)?;
    if patches.len() != 1 {
        return Err(ParameterizationError::InvalidPins(format!(
            "the spectral map handles one component, the mesh has {}",
            patches.len()
        )));
    }
    let (_, x) = smallest_nontrivial(mesh)?;
    Ok(finish(mesh, &x))
}

/// Centres, scales to the surface area and makes the orientation positive.
fn finish(mesh: &TriMesh, x: &[f64]) -> Vec<[f64; 2]> {
    let n = mesh.n_vertices();
    let mut uv: Vec<[f64; 2]> = (0..n).map(|i| [x[i], x[i + n]]).collect();
    let signed: f64 = mesh
        .faces()
        .iter()
        .map(|t| {
            let (a, b, c) = (uv[t[0] as usize], uv[t[1] as usize], uv[t[2] as usize]);
            0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
        })
        .sum();
    let a3 = meridian_mesh_core::geometry::total_area(mesh);
    let s = (a3 / signed.abs()).sqrt();
    let flip = if signed < 0.0 { -1.0 } else { 1.0 };
    let (mut cu, mut cv) = (0.0, 0.0);
    for q in &uv {
        cu += q[0];
        cv += q[1];
    }
    cu /= n as f64;
    cv /= n as f64;
    for q in &mut uv {
        *q = [s * (q[0] - cu), flip * s * (q[1] - cv)];
    }
    uv
}

/// The diagonal of the boundary mass `B` over `[u; v]` (length `2n`): half the length of both
/// boundary edges at each boundary vertex, zero inside.
fn boundary_mass(mesh: &TriMesh) -> Vec<f64> {
    let n = mesh.n_vertices();
    let mut bm = vec![0.0; 2 * n];
    let p = mesh.positions();
    for lp in mesh.topology().boundary_loops() {
        let k = lp.vertices.len();
        for i in 0..k {
            let (a, b) = (lp.vertices[i] as usize, lp.vertices[(i + 1) % k] as usize);
            let h = 0.5 * (p[a] - p[b]).norm();
            for v in [a, b, a + n, b + n] {
                bm[v] += h;
            }
        }
    }
    bm
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, SymmetricEigen};

    /// Dense reference: `Q x = λ B x` reduced to the boundary by the Schur complement of the
    /// interior block (B vanishes there), then symmetrised by `B_b^{-½}`.
    fn dense_spectrum(mesh: &TriMesh) -> (Vec<f64>, DMatrix<f64>, Vec<usize>, Vec<f64>) {
        let n = mesh.n_vertices();
        let q = conformal_energy(mesh).expect("Q");
        let mut qd = DMatrix::<f64>::zeros(2 * n, 2 * n);
        for e in q.triplet_iter() {
            qd[(e.row, e.col)] += *e.val;
        }
        let bm = boundary_mass(mesh);
        let bd: Vec<usize> = (0..2 * n).filter(|&i| bm[i] > 0.0).collect();
        let id: Vec<usize> = (0..2 * n).filter(|&i| bm[i] == 0.0).collect();
        let sub =
            |r: &[usize], c: &[usize]| DMatrix::from_fn(r.len(), c.len(), |i, j| qd[(r[i], c[j])]);
        let qii = sub(&id, &id);
        let qib = sub(&id, &bd);
        let schur = sub(&bd, &bd) - qib.transpose() * qii.lu().solve(&qib).expect("interior solve");
        let w: Vec<f64> = bd.iter().map(|&i| 1.0 / bm[i].sqrt()).collect();
        let sym = DMatrix::from_fn(bd.len(), bd.len(), |i, j| w[i] * schur[(i, j)] * w[j]);
        let sym = (&sym + sym.transpose()) * 0.5;
        let eig = SymmetricEigen::new(sym);
        let mut order: Vec<usize> = (0..bd.len()).collect();
        order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
        let vals = order.iter().map(|&k| eig.eigenvalues[k]).collect();
        let vecs =
            DMatrix::from_fn(bd.len(), bd.len(), |i, j| eig.eigenvectors[(i, order[j])] * w[i]);
        (vals, vecs, bd, bm)
    }

    #[test]
    fn matches_a_dense_generalised_eigensolve() {
        // 40 boundary vertices: 80 boundary unknowns, faer's Krylov–Schur path.
        check_against_dense(40);
    }

    #[test]
    fn small_boundary_takes_the_dense_path_and_agrees() {
        check_against_dense(18);
    }

    fn check_against_dense(boundary: u32) {
        // A bent, irregular disk so the spectrum is not that of a flat round one.
        let disk = meridian_mesh_core::shapes::disk(1.0, 4, boundary).expect("disk");
        let bent: Vec<_> = disk
            .positions()
            .iter()
            .map(|p| nalgebra::Point3::new(p.x * (1.0 + 0.3 * p.y), p.y, 0.4 * p.x * p.x))
            .collect();
        let mesh = disk.with_positions(bent).expect("mesh");
        let (vals, vecs, bd, bm) = dense_spectrum(&mesh);
        // Two trivial (translations), then the double smallest non-trivial one. It is small
        // (~1e-7: the surface is nearly developable) and the dense solve resolves it to ~1e-14
        // absolute, hence the relative bounds of 1e-6.
        assert!(vals[0].abs() < 1e-9 && vals[1].abs() < 1e-9, "{:?}", &vals[..4]);
        let (lambda, x) = smallest_nontrivial(&mesh).expect("eigenpair");
        assert!((lambda - vals[2]).abs() < 1e-6 * vals[2], "{lambda} vs {}", vals[2]);
        assert!((vals[3] - vals[2]).abs() < 1e-6 * vals[2], "double: {:?}", &vals[2..4]);
        // Our boundary values lie in the dense eigenplane (B-orthogonal projection).
        let xb: Vec<f64> = bd.iter().map(|&i| x[i]).collect();
        let dot = |a: &[f64], b: &[f64]| -> f64 {
            a.iter().zip(b).zip(&bd).map(|((x, y), &i)| x * y * bm[i]).sum()
        };
        let mut r = xb.clone();
        for k in 0..4 {
            let e: Vec<f64> = (0..bd.len()).map(|i| vecs[(i, k)]).collect();
            let c = dot(&r, &e) / dot(&e, &e);
            r.iter_mut().zip(&e).for_each(|(a, b)| *a -= c * b);
        }
        let rel = (dot(&r, &r) / dot(&xb, &xb)).sqrt();
        assert!(rel < 1e-6, "off the eigenplane by {rel}");
    }
}
