//! Registration area: known rigid motions of whole and partial scans recovered by both ICP
//! methods. The motions are dumped by `xtask/py/refs_registration.py` (numpy, Rodrigues'
//! formula) and compared with our builder first; the recovered motions are then compared with
//! the truth (no peer needed: the tolerances, rotation error under 0.01° and translation
//! error under 1e-4 of the diagonal).
//!
//! Kept small for CI: three meshes, 1000 samples onto the mesh target, four motions per scan.

use anyhow::Result;
use meridian_mesh_core::geometry::transform_isometry;
use meridian_mesh_core::nalgebra::Vector3;
use meridian_registration::testing::synthetic::{extent, motion, motion_error, partial};
use meridian_registration::{IcpParams, Method, Sampling, Source, Target, register};

use super::compare::Outcome;
use super::{Ctx, MeshCase, Tol};

/// The meshes of this area (as in refs_registration.py).
const MESHES: &[&str] = &["spot", "fandisk", "camelhead"];
/// (degrees, shift in diagonals), as in refs_registration.py.
const MOTIONS: &[(f64, f64)] = &[(5.0, 0.05), (20.0, 0.1), (40.0, 0.2), (60.0, 0.2)];
/// Our motion builder against numpy's matrices (entries of order 1 and of the coordinates).
const MATRIX: Tol = Tol { abs: 1e-12, rel: 1e-12 };
/// Recovered rotation, degrees (the bound).
const ROTATION: Tol = Tol::abs(0.01);
/// Recovered translation at the moved centre, over the diagonal (the bound).
const TRANSLATION: Tol = Tol::abs(1e-4);

/// Checks the known motions on one mesh.
pub fn validate(ctx: &mut Ctx, case: &MeshCase) -> Result<()> {
    if !MESHES.contains(&case.name.as_str()) {
        return Ok(());
    }
    let mesh = &case.mesh;
    let (diag, centre) = extent(mesh);
    let axis = Vector3::new(0.3, 1.0, 0.2);
    let shift_dir = Vector3::new(1.0, -0.5, 0.5).normalize();
    let motions: Vec<_> = MOTIONS
        .iter()
        .map(|&(deg, shift)| (deg, motion(&axis, deg, &centre, &(shift_dir * shift * diag))))
        .collect();
    for (deg, g) in &motions {
        let m = g.to_homogeneous();
        let row_major: Vec<f64> = (0..16).map(|k| m[(k / 4, k % 4)]).collect();
        ctx.compare_array(&format!("motion_{deg}deg"), case, &row_major, MATRIX);
    }
    let target = Target::mesh(mesh)?;
    let cut = Vector3::new(1.0, 0.2, 0.4).normalize();
    for (scan, part) in [("whole", mesh.clone()), ("partial", partial(mesh, &cut, -0.05 * diag)?)] {
        for (label, method) in [("point", Method::PointToPoint), ("plane", Method::PointToPlane)] {
            let (mut rot, mut tr, mut worst_iters, mut all_converged) = (0.0f64, 0.0f64, 0, true);
            for (_, g) in &motions {
                let source =
                    Source::mesh(&transform_isometry(&part, g)?, 1000, Sampling::Fixed, 1)?;
                let opts = IcpParams { method, max_iterations: 300, ..IcpParams::default() };
                let r = register(&source, &target, &opts)?;
                let (a, t) = motion_error(&r.transform, &g.inverse(), &(g * centre));
                rot = rot.max(a);
                tr = tr.max(t / diag);
                worst_iters = worst_iters.max(r.iterations);
                all_converged &= r.converged;
            }
            let note = format!(
                "worst of 4 motions (5°–60°, ≤0.2 diag) vs truth; ≤{worst_iters} iterations{}",
                if all_converged { "" } else { ", NOT all converged" }
            );
            let n = motions.len();
            let q = format!("icp_{label}_{scan}");
            let o = |e: f64| Outcome { n, max_abs: e, rel: e, note: None };
            ctx.derived(case, &format!("{q}_rotation_error_deg"), o(rot), ROTATION, &note);
            ctx.derived(
                case,
                &format!("{q}_translation_error_over_diag"),
                o(tr),
                TRANSLATION,
                &note,
            );
        }
    }
    Ok(())
}
