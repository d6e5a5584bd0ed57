//! Fairing area: one implicit-fairing step against libigl's `cotmatrix`/`massmatrix` with
//! scipy's `spsolve`, and the explicit baselines against trimesh's `filter_laplacian` and
//! `filter_taubin`. References written by `xtask/py/refs_fairing.py`, on the few closed meshes it
//! lists (others have no fairing references and are skipped here, not reported missing).

use anyhow::Result;
use meridian_fairing::descent::Boundary;
use meridian_fairing::energy::Laplacian;
use meridian_fairing::implicit::{ImplicitParams, Mass, TimeStep, implicit_fairing};
use meridian_fairing::smoothing::{
    LaplacianSmoothingParams, TaubinParams, VolumeRescale, laplacian_smoothing, taubin_smoothing,
};

use super::reference::Quantity;
use super::{Ctx, MeshCase, Tol};

/// One sparse solve of `M − λL`, ours a faer Cholesky, theirs SuperLU: rounding amplified by the
/// condition number (the brief's bound).
const STEP: Tol = Tol::rel(1e-8);
/// Explicit umbrella passes: the same averages summed in another order.
const EXPLICIT: Tol = Tol::rel(1e-12);
/// The mean edge length, summed in another order.
const LAMBDA: Tol = Tol::rel(1e-12);

/// Compares the fairing quantities on one mesh.
pub fn validate(ctx: &mut Ctx, case: &MeshCase) -> Result<()> {
    let Some(Quantity::Scalar { value: lambda }) = case.refs.quantities.get("implicit_lambda")
    else {
        return Ok(());
    };
    let m = &case.mesh;
    let edges = m.edges().vertices();
    let p = m.positions();
    let h = edges.iter().map(|&[a, b]| (p[a as usize] - p[b as usize]).norm()).sum::<f64>()
        / edges.len() as f64;
    ctx.compare_scalar("implicit_lambda", case, h * h, LAMBDA);
    for (name, mass) in
        [("implicit_barycentric", Mass::Barycentric), ("implicit_voronoi", Mass::Voronoi)]
    {
        let params = ImplicitParams {
            time: TimeStep::Absolute(*lambda),
            mass,
            boundary: Boundary::Free,
            ..Default::default()
        };
        ctx.compare_per_element(name, case, implicit_fairing(m, &params)?.positions(), STEP);
    }
    if !case.refs.quantities.contains_key("taubin") {
        return Ok(());
    }
    let lap = |volume| LaplacianSmoothingParams { volume, ..Default::default() };
    let out = laplacian_smoothing(m, &lap(VolumeRescale::AboutOrigin))?;
    ctx.compare_per_element("laplacian_volume", case, out.positions(), EXPLICIT);
    let out = laplacian_smoothing(m, &lap(VolumeRescale::Off))?;
    ctx.compare_per_element("laplacian_plain", case, out.positions(), EXPLICIT);
    let implicit = ImplicitParams {
        time: TimeStep::Absolute(0.5),
        iterations: 3,
        laplacian: Laplacian::Uniform,
        boundary: Boundary::Free,
        ..Default::default()
    };
    ctx.compare_per_element(
        "laplacian_implicit",
        case,
        implicit_fairing(m, &implicit)?.positions(),
        STEP,
    );
    let out = taubin_smoothing(m, &TaubinParams::default())?;
    ctx.compare_per_element("taubin", case, out.positions(), EXPLICIT);
    Ok(())
}
