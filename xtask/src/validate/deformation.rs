//! Deformation area: k-harmonic displacements (k = 1, 2, 3) and plain ARAP (spokes and rims, 10
//! iterations) against libigl (`xtask/py/refs_deformation.py`), on the few meshes it lists
//! (others have no deformation references and are skipped here, not reported missing). The
//! handles and their targets come from the dump, so both sides solve the same problem.

use anyhow::{Result, bail};
use faer::Mat;
use meridian_deformation::harmonic::k_harmonic_matrix;
use meridian_deformation::{ArapParams, ArapSolver, KHarmonic, KHarmonicParams};
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_operators::mass::MassKind;

use super::{Ctx, MeshCase, Tol};

/// One factorisation and solve of a k-harmonic system each side (our supernodal Cholesky
/// against Eigen's SimplicialLLT): rounding amplified by the condition number of `Q_uu`, which
/// grows with `k`. k = 1 meets the 1e-8 with room (1e-13); k = 2 does not on the camel
/// head, whose Voronoi masses reach 1.3e-7: there libigl and scipy's spsolve, both with
/// residuals near 3e-12, differ by 3.8e-8 of the largest displacement (ours: 7e-8), so the
/// bound is what the conditioning allows. k = 3 fields are compared through their energy only
/// (see `refs_deformation.py`).
const HARMONIC: [Tol; 2] = [Tol::rel(1e-8), Tol::rel(1e-6)];
/// The energy `Σ dᵀQd` of the field, per k: 1e-8 wherever the system allows it (every k on
/// the bar and the armadillo, 2e-9 at worst); on the camel head the sliver-driven conditioning
/// leaves 5e-8 (k = 2) and 1.5e-4 (k = 3) between libigl's minimiser and ours, as it leaves 6%
/// between libigl's k = 3 field and scipy's.
const HARMONIC_ENERGY: [Tol; 3] = [Tol::rel(1e-8), Tol::rel(1e-6), Tol::rel(1e-3)];
/// The energy after each of 10 plain ARAP iterations against the double-precision replay of
/// libigl's loop: the bound.
const ARAP_ENERGY: Tol = Tol::rel(1e-6);
/// Against libigl itself: libigl fits its rotations in single precision
/// (`fit_rotations(S, true, R)`) from covariances divided by the largest entry of all of them,
/// so the rotations of small neighbourhoods carry errors far above float precision; measured
/// 5e-8 on the bar, 1.1e-5 on the camel head, 4.1e-5 on the armadillo, while the double replay
/// agrees with us far more closely (see the `_f64` row).
const ARAP_ENERGY_IGL: Tol = Tol::rel(1e-4);
/// Positions after those 10 iterations against libigl, for the same reason.
const ARAP_POSITIONS: Tol = Tol::rel(1e-4);

/// Compares the deformation quantities on one mesh.
pub fn validate(ctx: &mut Ctx, case: &MeshCase) -> Result<()> {
    if !case.refs.quantities.contains_key("deform_handles") {
        return Ok(());
    }
    let m = &case.mesh;
    let handles: Vec<u32> =
        ctx.small_array(case, "deform_handles")?.iter().map(|&v| v as u32).collect();
    let t = ctx.small_array(case, "deform_targets")?;
    if t.len() != 3 * handles.len() {
        bail!("deform_targets has {} values for {} handles", t.len(), handles.len());
    }
    let targets: Vec<Point3<f64>> =
        t.chunks_exact(3).map(|c| Point3::new(c[0], c[1], c[2])).collect();
    for k in 1..=3u32 {
        let solver = KHarmonic::new(m, &handles, &KHarmonicParams::with_k(k))?;
        let moved = solver.deform(&targets)?;
        let d: Vec<Vector3<f64>> = moved.iter().zip(m.positions()).map(|(p, q)| p - q).collect();
        if k < 3 {
            ctx.compare_per_element(
                &format!("harmonic_k{k}"),
                case,
                &d[..],
                HARMONIC[k as usize - 1],
            );
        }
        let q = k_harmonic_matrix(m, k, MassKind::Voronoi)?;
        let dm = Mat::from_fn(d.len(), 3, |i, j| d[i][j]);
        let qd = &q * &dm;
        let energy: f64 =
            (0..3).map(|j| (0..d.len()).map(|i| dm[(i, j)] * qd[(i, j)]).sum::<f64>()).sum();
        ctx.compare_scalar(
            &format!("harmonic_k{k}_energy"),
            case,
            energy,
            HARMONIC_ENERGY[k as usize - 1],
        );
    }
    let out = ArapSolver::new(m, &handles, &ArapParams::plain(10))?.deform(&targets)?;
    ctx.compare_array("arap_sr_energies", case, &out.energies, ARAP_ENERGY_IGL);
    ctx.compare_array("arap_sr_energies_f64", case, &out.energies, ARAP_ENERGY);
    ctx.compare_per_element("arap_sr_positions", case, &out.positions[..], ARAP_POSITIONS);
    Ok(())
}
