//! Inside-outside quantities: exact winding numbers (libigl `winding_number`), fast winding
//! numbers of meshes and of vertex clouds (libigl `fast_winding_number`), inside labels (trimesh
//! `contains`, closed meshes only). The dump side is `xtask/py/refs_inside.py`; only the meshes
//! it lists have references here.
//!
//! Besides the direct comparisons, three derived rows: `fast_vs_exact` (our fast winding number
//! at the default β against libigl's exact one, each query within our stated per-query error
//! bound; the note gives our mean error and libigl's fast max/mean), `cloud_vs_exact` (the
//! same for the vertex cloud, for information: a cloud is not the mesh) and `contains_away`
//! (our exact-winding-number labels against trimesh's at queries farther than 10⁻³ of the box
//! diagonal from the surface).

use anyhow::{Context, Result, bail};
use meridian_inside_outside::{
    FastParams, FastWindingNumber, InsideOutside, OrientedPoints, WindingNumber,
};
use meridian_mesh_core::TriMesh;
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_mesh_core::spatial::MeshBvh;

use super::reference::Quantity;
use super::spatial::queries_n;
use super::{Ctx, MeshCase, Row, Status, Tol};

/// Query points per mesh (the same number in `refs_inside.py`).
pub const N_QUERIES: usize = 10_000;
/// Exact against exact.
const EXACT: Tol = Tol::abs(1e-10);
/// Two approximations of the same field at β = 2 (each within a few 10⁻³ on the dev meshes).
const FAST: Tol = Tol::abs(2e-2);
/// Point clouds: two order-2 approximations of a dipole sum that is singular at every point, so
/// where the two trees split near and far differently the values part more than for meshes (up
/// to 7.7e-2 on the dev set, mean a few 1e-3).
const CLOUD: Tol = Tol::abs(1e-1);
/// Queries this close to the surface (relative to the box diagonal) have no label claim.
const AWAY: f64 = 1e-3;

/// The rows compared of a per-element reference (all, or the sample) and their values.
fn reference(case: &MeshCase, name: &str) -> Result<Option<(Vec<usize>, Vec<f64>)>> {
    let Some(Quantity::PerElement { n, width, file, index_file, .. }) =
        case.refs.quantities.get(name)
    else {
        return Ok(None);
    };
    let values = case.refs.array(file).with_context(|| name.to_owned())?.data;
    let rows: Vec<usize> = match index_file {
        Some(ix) => case.refs.array(ix)?.data.iter().map(|&i| i as usize).collect(),
        None => (0..*n).collect(),
    };
    if *width != 1 || values.len() != rows.len() || rows.iter().any(|&r| r >= *n) {
        bail!("{name}: {} values for {} rows of width {width}", values.len(), rows.len());
    }
    Ok(Some((rows, values)))
}

/// The vertex cloud of `refs_inside.py`'s `vertex_cloud`: used vertices, area-weighted normals,
/// a third of the incident face areas.
pub fn vertex_cloud(mesh: &TriMesh) -> Result<OrientedPoints> {
    let pos = mesh.positions();
    let mut n = vec![Vector3::zeros(); pos.len()];
    let mut a = vec![0.0; pos.len()];
    for f in mesh.faces() {
        let [p, q, r] = f.map(|v| pos[v as usize]);
        let cr = (q - p).cross(&(r - p));
        for &v in f {
            n[v as usize] += 0.5 * cr;
            a[v as usize] += 0.5 * cr.norm() / 3.0;
        }
    }
    let used: Vec<usize> = (0..pos.len()).filter(|&i| n[i].norm() > 0.0).collect();
    Ok(OrientedPoints::new(
        used.iter().map(|&i| pos[i]).collect(),
        Some(used.iter().map(|&i| n[i]).collect()),
        Some(used.iter().map(|&i| a[i]).collect()),
    )?)
}

/// Max and mean of `|ours[row] − reference|`.
fn errors(rows: &[usize], reference: &[f64], ours: &[f64]) -> (f64, f64) {
    let e: Vec<f64> = rows.iter().zip(reference).map(|(&r, v)| (ours[r] - v).abs()).collect();
    (e.iter().fold(0.0, |a: f64, &b| a.max(b)), e.iter().sum::<f64>() / e.len().max(1) as f64)
}

/// A derived row (its status decided here, its numbers explained in the note).
fn derived(
    ctx: &mut Ctx,
    case: &MeshCase,
    quantity: &str,
    pass: bool,
    n: usize,
    max: f64,
    note: String,
) {
    ctx.rows.push(Row {
        mesh: case.name.clone(),
        quantity: quantity.to_owned(),
        form: "derived".to_owned(),
        status: if pass { Status::Pass } else { Status::Fail },
        n: Some(n),
        max_abs: Some(max),
        rel: None,
        tol: None,
        note,
    });
}

/// Compares one area's quantities on one mesh.
pub fn validate(ctx: &mut Ctx, case: &MeshCase) -> Result<()> {
    if !case.refs.quantities.contains_key("inside_queries") {
        return Ok(());
    }
    let m = &case.mesh;
    let (p, _) = queries_n(m, N_QUERIES);
    let flat: Vec<[f64; 3]> = p.iter().map(|q| [q.x, q.y, q.z]).collect();
    ctx.compare_per_element("inside_queries", case, &flat[..], Tol::exact());
    let exact = WindingNumber::new(m)?.values(&p)?;
    ctx.compare_per_element("winding_number", case, &exact[..], EXACT);
    let fast = FastWindingNumber::new(m, &FastParams::default())?;
    let bounded = fast.values_and_bounds(&p)?;
    let fw: Vec<f64> = bounded.iter().map(|b| b.0).collect();
    ctx.compare_per_element("fast_winding_number", case, &fw[..], FAST);
    if let Some((rows, wn)) = reference(case, "winding_number")? {
        let (max, mean) = errors(&rows, &wn, &fw);
        let held = rows
            .iter()
            .zip(&wn)
            .filter(|&(&r, v)| (fw[r] - v).abs() <= bounded[r].1 + 1e-12)
            .count();
        let peer = match reference(case, "fast_winding_number")? {
            Some((r2, igl)) => {
                let at: Vec<f64> = {
                    let mut full = vec![f64::NAN; N_QUERIES];
                    for (&r, v) in r2.iter().zip(&igl) {
                        full[r] = *v;
                    }
                    full
                };
                let (pm, pmean) = errors(&rows, &wn, &at);
                format!("; libigl fast: max {pm:.2e} mean {pmean:.2e}")
            }
            None => String::new(),
        };
        let note = format!(
            "ours β=2: mean {mean:.2e}, within the stated bound at {held}/{}{peer}",
            rows.len()
        );
        derived(ctx, case, "fast_vs_exact", held == rows.len(), rows.len(), max, note);
        let cloud = FastWindingNumber::from_points(&vertex_cloud(m)?, &FastParams::default())?;
        let cw = cloud.values(&p)?;
        ctx.compare_per_element("cloud_fast_winding_number", case, &cw[..], CLOUD);
        let (cmax, cmean) = errors(&rows, &wn, &cw);
        let note =
            format!("vertex cloud vs the mesh's exact field, for information: mean {cmean:.2e}");
        derived(ctx, case, "cloud_vs_exact", true, rows.len(), cmax, note);
    }
    if let Some((rows, labels)) = reference(case, "contains")? {
        ctx.seen.insert((case.name.clone(), "contains".to_owned()));
        let tree = MeshBvh::new(m);
        let sub: Vec<Point3<f64>> = rows.iter().map(|&r| p[r]).collect();
        let closest = tree.closest_points(&sub, None)?;
        let d2: Vec<f64> = closest.iter().flatten().map(|c| c.distance_squared).collect();
        let (lo, hi) = m.positions().iter().fold(
            ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]),
            |(mut lo, mut hi), q| {
                for k in 0..3 {
                    lo[k] = lo[k].min(q[k]);
                    hi[k] = hi[k].max(q[k]);
                }
                (lo, hi)
            },
        );
        let diag = (0..3).map(|k| (hi[k] - lo[k]).powi(2)).sum::<f64>().sqrt();
        let away: Vec<usize> = (0..rows.len()).filter(|&i| d2[i].sqrt() > AWAY * diag).collect();
        let wrong = away.iter().filter(|&&i| (exact[rows[i]] >= 0.5) != (labels[i] >= 0.5)).count();
        let note = format!("{wrong} of {} labels away from the surface differ", away.len());
        derived(ctx, case, "contains_away", wrong == 0, away.len(), wrong as f64, note);
    }
    Ok(())
}
