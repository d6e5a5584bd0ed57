//! Deformation area: k-harmonic displacements (k = 1, 2, 3) and plain ARAP (spokes and rims, 10
//! iterations) against libigl (`xtask/py/refs_deformation.py`), on the few meshes it lists
//! (others have no deformation references and are skipped here, not reported missing). The
//! handles and their targets come from the dump, so both sides solve the same problem.
//! Skinning (on the meshes whose dump has `bbw_handles`): bounded biharmonic weights against
//! `igl.bbw`, their bounds and partition of unity, and linear blend skinning against
//! `igl.lbs_matrix`. Biharmonic coordinates (on the meshes whose dump has `bihcoord_region`:
//! a flat disk, as libigl takes triangles only in 2D) against `igl.biharmonic_coordinates`.

use anyhow::{Result, bail};
use faer::Mat;
use meridian_deformation::biharmonic_coordinates::BiharmonicCoordinates;
use meridian_deformation::harmonic::k_harmonic_matrix;
use meridian_deformation::skinning::{
    BbwParams, BoneTransform, bounded_biharmonic_weights, linear_blend_skinning, normalize_rows,
};
use meridian_deformation::{ArapParams, ArapSolver, KHarmonic, KHarmonicParams, Unhandled};
use meridian_mesh_core::nalgebra::Matrix3;
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_operators::mass::MassKind;

use super::compare::{Outcome, Rows};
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

/// BBW against igl.bbw: the same QP by the same active-set rule, stopped when the squared
/// change of an iteration falls below 1e-14; what is left is the QP tolerance (the 1e-4).
const BBW: Tol = Tol::rel(1e-4);
/// Our raw weights' excursion outside [0, 1], and the normalised rows' distance from summing to
/// one: rounding only.
const BBW_BOUNDS: Tol = Tol::abs(1e-12);
/// Linear blend skinning is a weighted sum of affine maps: rounding only (the 1e-10).
const LBS: Tol = Tol::rel(1e-10);

/// Biharmonic coordinates against `igl.biharmonic_coordinates`: the same sparse energy and
/// one dense solve per side (the module docs of `biharmonic_coordinates` measured 9.3e-14).
const BIHCOORD: Tol = Tol::abs(1e-10);

/// Compares the deformation quantities on one mesh.
pub fn validate(ctx: &mut Ctx, case: &MeshCase) -> Result<()> {
    if case.refs.quantities.contains_key("bihcoord_region") {
        biharmonic_coordinates(ctx, case)?;
    }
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
    if case.refs.quantities.contains_key("bbw_handles") {
        skinning(ctx, case)?;
    }
    Ok(())
}

/// The region's x, y, 1 columns and the point columns, in libigl's order (its 2D region
/// handles have three columns; ours have four, x, y, z, 1, and z is zero on a flat mesh).
fn biharmonic_coordinates(ctx: &mut Ctx, case: &MeshCase) -> Result<()> {
    let index = |x: &f64| *x as u32;
    let region: Vec<u32> = ctx.small_array(case, "bihcoord_region")?.iter().map(index).collect();
    let points: Vec<u32> = ctx.small_array(case, "bihcoord_points")?.iter().map(index).collect();
    let handles: Vec<Vec<u32>> =
        std::iter::once(region).chain(points.iter().map(|&p| vec![p])).collect();
    let bc = BiharmonicCoordinates::new(&case.mesh, &handles, 2, Unhandled::Error)?;
    let w = bc.weights();
    let r = bc.columns(0);
    let columns: Vec<usize> = [r.start, r.start + 1, r.end - 1]
        .into_iter()
        .chain((1..handles.len()).map(|h| bc.columns(h).start))
        .collect();
    let flat: Vec<f64> =
        (0..w.nrows()).flat_map(|v| columns.iter().map(move |&c| w[(v, c)])).collect();
    ctx.compare_per_element("bihcoord_weights_k2", case, &Rows(&flat, columns.len()), BIHCOORD);
    Ok(())
}

/// BBW weights, their bounds and partition of unity, and LBS (see the module docs).
fn skinning(ctx: &mut Ctx, case: &MeshCase) -> Result<()> {
    let m = &case.mesh;
    let n = m.n_vertices();
    let b: Vec<u32> = ctx.small_array(case, "bbw_handles")?.iter().map(|&v| v as u32).collect();
    let values = Mat::<f64>::identity(b.len(), b.len());
    let r = bounded_biharmonic_weights(m, &b, values.as_ref(), &BbwParams::default())?;
    let w = &r.weights;
    let flat: Vec<f64> = (0..n).flat_map(|v| (0..b.len()).map(move |h| w[(v, h)])).collect();
    ctx.compare_per_element("bbw_weights", case, &Rows(&flat, b.len()), BBW);
    let worst = r.status.iter().map(|s| s.iterations).max().unwrap_or(0);
    let excursion = flat.iter().fold(0.0f64, |e, &x| e.max(-x).max(x - 1.0));
    let o = |e: f64, count: usize| Outcome { n: count, max_abs: e, rel: e, note: None };
    ctx.derived(
        case,
        "bbw_bounds",
        o(excursion, flat.len()),
        BBW_BOUNDS,
        &format!(
            "largest excursion of our weights outside [0, 1]; active set: at most {worst} \
             iterations, {} of {} handles converged, final clamp {:.1e}",
            r.status.iter().filter(|s| s.converged).count(),
            b.len(),
            r.clamped
        ),
    );
    let mut normalized = w.clone();
    normalize_rows(normalized.as_mut());
    let partition = (0..n)
        .map(|v| ((0..b.len()).map(|h| normalized[(v, h)]).sum::<f64>() - 1.0).abs())
        .fold(0.0f64, f64::max);
    ctx.derived(
        case,
        "bbw_partition",
        o(partition, n),
        BBW_BOUNDS,
        "largest |row sum - 1| of our weights after normalize_rows",
    );
    // LBS with weights both sides compute from V: a smoothstep along the longest axis.
    let t = ctx.small_array(case, "lbs_transforms")?;
    if t.len() != 24 {
        bail!("lbs_transforms has {} values, expected two 3x4 rows", t.len());
    }
    let transforms: Vec<BoneTransform> = t
        .chunks_exact(12)
        .map(|a| BoneTransform {
            linear: Matrix3::from_fn(|i, j| a[4 * i + j]),
            translation: Vector3::new(a[3], a[7], a[11]),
        })
        .collect();
    let p = m.positions();
    let (lo, hi) = p
        .iter()
        .fold((Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY)), |(l, h), q| {
            (l.inf(&q.coords), h.sup(&q.coords))
        });
    let ext = hi - lo;
    let a = ext.imax();
    let sw = Mat::from_fn(n, 2, |v, bone| {
        let t = (p[v][a] - lo[a]) / ext[a];
        let s = t * t * (3.0 - 2.0 * t);
        if bone == 0 { 1.0 - s } else { s }
    });
    let u = linear_blend_skinning(p, sw.as_ref(), &transforms)?;
    ctx.compare_per_element("lbs_positions", case, &u[..], LBS);
    Ok(())
}
