//! Spectral conformal parameterisation (Mullen et al. 2008): the smallest non-trivial
//! generalised eigenvector of `Q x = λ B x`, `Q` the conformal energy and `B` the boundary mass,
//! with no pins.
//!
//! Solved by inverse (power) iteration on one factorisation of `Q + σB` (σ a tiny shift that
//! makes it definite), deflating the two translations (the trivial, λ = 0 solutions) by
//! `B`-orthogonal projection at every step. faer's partial self-adjoint eigensolver on the same
//! factored operator is the planned replacement; the smallest non-trivial eigenvalue is double
//! (a map and its 90° rotation), which inverse iteration handles: it converges to that plane.

use faer::Mat;
use meridian_mesh_core::TriMesh;
use meridian_operators::solver::{SpdSolver, add_scaled};

use crate::check::patches;
use crate::error::{ParameterizationError, Result};
use crate::lscm::conformal_energy;

/// Iteration cap of [`spectral_conformal`].
pub const MAX_ITERATIONS: usize = 1000;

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
    let n = mesh.n_vertices();
    let q = conformal_energy(mesh)?;
    // Boundary mass: half the length of both boundary edges at each boundary vertex.
    let mut bm = vec![0.0; 2 * n];
    let p = mesh.positions();
    for lp in mesh.topology().boundary_loops() {
        let k = lp.vertices.len();
        for i in 0..k {
            let (a, b) = (lp.vertices[i] as usize, lp.vertices[(i + 1) % k] as usize);
            let h = 0.5 * (p[a] - p[b]).norm();
            for (v, s) in [(a, 0), (b, 0), (a, n), (b, n)] {
                bm[v + s] += h;
            }
        }
    }
    let bmat = meridian_operators::mass::diagonal(&bm);
    let tq: f64 = q.triplet_iter().filter(|e| e.row == e.col).map(|e| *e.val).sum();
    let tb: f64 = bm.iter().sum();
    let sigma = 1e-8 * tq / tb;
    let solver = SpdSolver::new(&add_scaled(&q, &bmat, sigma)?)?;

    let deflate = |x: &mut Mat<f64>| {
        for half in [0..n, n..2 * n] {
            let (num, den) =
                half.clone().fold((0.0, 0.0), |(a, b), i| (a + bm[i] * x[(i, 0)], b + bm[i]));
            let c = num / den;
            for i in half {
                x[(i, 0)] -= c;
            }
        }
    };
    let bnorm =
        |x: &Mat<f64>| (0..2 * n).map(|i| bm[i] * x[(i, 0)] * x[(i, 0)]).sum::<f64>().sqrt();
    // Start from the surface's own coordinates, which already look like a map.
    let mut x = Mat::from_fn(2 * n, 1, |i, _| {
        if i < n { p[i].x + 0.3 * p[i].z } else { p[i - n].y - 0.1 * p[i - n].z }
    });
    deflate(&mut x);
    let mut lambda_prev = f64::INFINITY;
    for it in 0..MAX_ITERATIONS {
        let nb = bnorm(&x);
        if nb.is_nan() || nb <= 0.0 {
            return Err(ParameterizationError::NoConvergence(it));
        }
        let bx = Mat::from_fn(2 * n, 1, |i, _| bm[i] * x[(i, 0)] / nb);
        x = solver.solve(bx.as_ref())?;
        deflate(&mut x);
        let qx = &q * &x;
        let num: f64 = (0..2 * n).map(|i| x[(i, 0)] * qx[(i, 0)]).sum();
        let nb2 = bnorm(&x);
        let lambda = num / (nb2 * nb2);
        if (lambda_prev - lambda).abs() <= 1e-12 * lambda.abs() + 1e-6 * sigma {
            return Ok(finish(mesh, &x));
        }
        lambda_prev = lambda;
    }
    Err(ParameterizationError::NoConvergence(MAX_ITERATIONS))
}

/// Centres, scales to the surface area and makes the orientation positive.
fn finish(mesh: &TriMesh, x: &Mat<f64>) -> Vec<[f64; 2]> {
    let n = mesh.n_vertices();
    let mut uv: Vec<[f64; 2]> = (0..n).map(|i| [x[(i, 0)], x[(i + n, 0)]]).collect();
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
