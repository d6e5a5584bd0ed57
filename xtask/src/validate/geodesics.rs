//! Geodesics area: heat-method distances against potpourri3d and libigl, exact distances against
//! pygeodesic and libigl, from one source vertex per mesh (dumps by `xtask/py/refs_geodesics.py`),
//! and the accuracy table of the approximate methods ([`super::geodesic_table`]).
//!
//! potpourri3d (geometry-central, `use_robust=False`) differs from the textbook method in one
//! place: its Poisson step solves `(L + 1e-6·I) φ = ∇·X` (`L` positive semi-definite there)
//! instead of pinning the constant. The shift damps every eigenmode `k` of the solution by
//! `λ_k / (λ_k + 1e-6)`; the smallest non-zero eigenvalue of the (unnormalised) cotangent
//! stiffness matrix is about `λ₁·A/n` (continuous `λ₁`, area `A`, `n` vertices), so their
//! distances come out short by a relative amount growing with `n`: measured 2e-5 (icosphere3),
//! 1.1e-4 (spot: the 8.9e-5 seen earlier, from another source), 1.3e-3 (icosphere6), 4.2e-3
//! (armadillo), 5.0e-3 (igea). With the shift reproduced, every mesh agrees to 3e-11 or better. Their float64 Cholesky, barycentric mass, `t = h²` over unique
//! edges, δ right-hand side and source shift are ours. So `heat_pp3d` compares our distances with
//! that shift applied afterwards, `φ_ε = (L + εI)⁻¹ L φ`, which is exactly their Poisson
//! solution when `L φ = ∇·X` (it is: the divergence sums to zero per component), and
//! `heat_pp3d (ours unshifted)` reports the raw difference with the shift's own effect in its
//! note. potpourri3d has Neumann boundaries only: on meshes with boundary we compare our
//! `Boundary::Neumann` and report our default (the Neumann/Dirichlet average) beside it.
//!
//! libigl uses the Voronoi mass, extrinsic gradients (the same per-face field as our intrinsic
//! one), averaged boundary conditions and a Poisson solve constrained by `Σ M_i φ_i = 0`
//! (a constant away from our pinned one, removed by the source shift): no emulation needed.

use std::path::Path;

use anyhow::{Context, Result};
use faer::Mat;
use meridian_geodesics::{
    Boundary, ExactGeodesics, ExactParams, HeatParams, HeatSolver, SurfacePoint, heat::MassKind,
};
use meridian_mesh_core::TriMesh;
use meridian_operators::{
    laplacian, mass, solver::SpdSolver, solver::add_scaled, solver::submatrix,
};

use super::compare::{self, Outcome};
use super::reference::Quantity;
use super::{Ctx, MeshCase, Status, Tol, geodesic_table};

/// Heat method against a peer with the same settings: the two Cholesky solves and the Poisson
/// solve each lose about `cond · 1e-16` (condition numbers 1e4 to 1e8 at 1e-6 shifts), and far
/// from the source the heat is small enough that its gradient direction carries the solves'
/// relative rounding.
const HEAT: Tol = Tol::rel(1e-6);
/// The raw difference to potpourri3d (see the module docs): the shift's effect, up to 1e-3.
const HEAT_RAW: Tol = Tol::rel(1e-2);
/// Exact distances: the same algorithm, rounding of unfoldings only (pygeodesic: within 1e-14 on
/// every dev mesh it ran on).
const EXACT: Tol = Tol::rel(1e-9);
/// libigl's copy of Kirsanov's exact code differs from pygeodesic's copy of the same code by
/// 6.2e-9 (5.8e-9 relative) at 2 of the 3,596 vertices of `3holes.off` (vertices 1214 and 2304,
/// everywhere else within 2e-15); ours agrees with pygeodesic there to 1e-14, so the bound for
/// libigl is the peers' own disagreement, not ours.
const EXACT_IGL: Tol = Tol::rel(1e-8);
/// geometry-central's Poisson shift.
pub const GC_POISSON_SHIFT: f64 = 1e-6;

/// Compares the geodesic distances on one mesh.
pub fn validate(ctx: &mut Ctx, case: &MeshCase) -> Result<()> {
    let m = &case.mesh;
    if let Some(why) = skipped(case, "geodesics_skipped")? {
        ctx.note(&case.name, "geodesics", Status::NoPeer, &why);
        return Ok(());
    }
    let Some(Quantity::Count { value: Some(s) }) = case.refs.quantities.get("geodesic_source")
    else {
        ctx.note(&case.name, "geodesic_source", Status::Missing, "run `cargo xtask refs`");
        return Ok(());
    };
    let src = *s as u32;
    ctx.compare_count("geodesic_source", case, i64::from(source_vertex(m)));
    let boundary = m.edges().boundary().next().is_some();

    let neumann = HeatParams { boundary: Boundary::Neumann, ..Default::default() };
    let solver = HeatSolver::new(m, &neumann)?;
    ctx.compare_scalar("heat_time", case, solver.time_step(), Tol::rel(1e-12));
    let ours = solver.distance(&[SurfacePoint::Vertex(src)])?;
    if let Some(why) = skipped(case, "heat_pp3d")? {
        ctx.note(&case.name, "heat_pp3d", Status::NoPeer, &why);
    } else {
        let shifted = gc_shifted(m, &ours, src)?;
        ctx.compare_per_element("heat_pp3d", case, &shifted[..], HEAT);
        let effect = compare::per_element(&ours[..], ours.len(), 1, None, &shifted).rel;
        labelled(
            ctx,
            case,
            "heat_pp3d",
            "heat_pp3d (ours unshifted)",
            &ours,
            HEAT_RAW,
            &format!("the 1e-6·I shift alone accounts for {effect:.1e}"),
        )?;
        if boundary {
            let avg = HeatSolver::new(m, &HeatParams::default())?
                .distance(&[SurfacePoint::Vertex(src)])?;
            labelled(
                ctx,
                case,
                "heat_pp3d",
                "heat_pp3d (ours averaged BCs)",
                &gc_shifted(m, &avg, src)?,
                Tol::rel(f64::INFINITY),
                "report only: peer is Neumann-only, ours averages Neumann and Dirichlet",
            )?;
        }
    }

    if let Some(why) = skipped(case, "heat_igl")? {
        ctx.note(&case.name, "heat_igl", Status::NoPeer, &why);
    } else {
        let igl = HeatParams { mass: MassKind::Voronoi, ..Default::default() };
        let d = HeatSolver::new(m, &igl)?.distance(&[SurfacePoint::Vertex(src)])?;
        ctx.compare_per_element("heat_igl", case, &d[..], HEAT);
    }

    let exact =
        ExactGeodesics::new(m)?.propagate(&[SurfacePoint::Vertex(src)], &ExactParams::default())?;
    for (peer, tol) in [("exact_pygeodesic", EXACT), ("exact_igl", EXACT_IGL)] {
        match skipped(case, peer)? {
            Some(why) => ctx.note(&case.name, peer, Status::NoPeer, &why),
            None => ctx.compare_per_element(peer, case, exact.distances(), tol),
        }
    }
    let line = geodesic_table::line(&case.name, m, src, exact.distances());
    ctx.section(TABLE_TITLE, &geodesic_table::header(), line);
    Ok(())
}

/// Title of the accuracy table section in the validate output.
pub const TABLE_TITLE: &str = "Geodesics: approximate methods against exact (one source vertex)";

/// The source rule of `refs_geodesics.py`: the referenced interior vertex of smallest index, else
/// the referenced vertex of smallest index (a boundary source would zero the Dirichlet heat).
pub fn source_vertex(mesh: &TriMesh) -> u32 {
    let mut on_boundary = vec![false; mesh.n_vertices()];
    let edges = mesh.edges();
    for e in edges.boundary() {
        for v in edges.vertices()[e] {
            on_boundary[v as usize] = true;
        }
    }
    let referenced = || mesh.faces().iter().flatten().copied();
    referenced()
        .filter(|&v| !on_boundary[v as usize])
        .min()
        .or_else(|| referenced().min())
        .unwrap_or(0)
}

/// The reason a peer was skipped (a count without value), from `geodesics.json`'s `peer` field.
fn skipped(case: &MeshCase, name: &str) -> Result<Option<String>> {
    match case.refs.quantities.get(name) {
        Some(Quantity::Count { value: None }) => Ok(Some(peer_field(&case.refs.dir, name)?)),
        _ => Ok(None),
    }
}

fn peer_field(dir: &Path, name: &str) -> Result<String> {
    let path = dir.join("geodesics.json");
    let text = std::fs::read_to_string(&path).with_context(|| format!("{}", path.display()))?;
    let v: serde_json::Value = serde_json::from_str(&text)?;
    Ok(v["quantities"][name]["peer"].as_str().unwrap_or("skipped").to_owned())
}

/// `phi` after geometry-central's Poisson shift: `(L + εI)⁻¹ L φ` on the referenced vertices
/// (`L` positive semi-definite), then shifted to zero at `src`; unreferenced vertices stay as
/// they are (infinite).
pub fn gc_shifted(mesh: &TriMesh, phi: &[f64], src: u32) -> Result<Vec<f64>> {
    let n = mesh.n_vertices();
    let l = laplacian::cotan_laplacian(mesh)?; // negative semi-definite (libigl's sign)
    let mut used = vec![false; n];
    for t in mesh.faces() {
        for &v in t {
            used[v as usize] = true;
        }
    }
    let mut k = 0u32;
    let rows: Vec<Option<u32>> = used
        .iter()
        .map(|&u| {
            u.then(|| {
                k += 1;
                k - 1
            })
        })
        .collect();
    let k = k as usize;
    let a = add_scaled(&mass::diagonal(&vec![GC_POISSON_SHIFT; n]), &l, -1.0)?;
    let a = submatrix(&a, &rows, &rows, k, k);
    // Right-hand side (−L) φ, column by column (L is symmetric).
    let mut rhs = Mat::<f64>::zeros(k, 1);
    for (j, rj) in rows.iter().enumerate() {
        if rj.is_none() {
            continue;
        }
        for (&i, &v) in l.row_idx_of_col_raw(j).iter().zip(l.val_of_col(j)) {
            if let Some(r) = rows[i as usize] {
                // Unreachable components carry +∞ in φ; give them zero (they do not couple).
                let p = if phi[j].is_finite() { phi[j] } else { 0.0 };
                rhs[(r as usize, 0)] -= v * p;
            }
        }
    }
    SpdSolver::new(&a)?.solve_in_place(rhs.as_mut())?;
    let zero = rows[src as usize].map_or(0.0, |r| rhs[(r as usize, 0)]);
    Ok((0..n)
        .map(|v| match rows[v] {
            Some(r) if phi[v].is_finite() => rhs[(r as usize, 0)] - zero,
            _ => phi[v],
        })
        .collect())
}

/// Compares `ours` with the reference `quantity` under another row label, with a note.
fn labelled(
    ctx: &mut Ctx,
    case: &MeshCase,
    quantity: &str,
    label: &str,
    ours: &[f64],
    tol: Tol,
    note: &str,
) -> Result<()> {
    let Some(Quantity::PerElement { n, width, form, file, index_file, .. }) =
        case.refs.quantities.get(quantity)
    else {
        return Ok(());
    };
    let values = case.refs.array(file)?;
    let o: Outcome = match index_file {
        None => compare::per_element(ours, *n, *width, None, &values.data),
        Some(ix) => {
            let idx: Vec<usize> = case.refs.array(ix)?.data.iter().map(|&i| i as usize).collect();
            compare::per_element(ours, *n, *width, Some(&idx), &values.data)
        }
    };
    ctx.push(case, label, form, Ok(o), tol);
    if let Some(r) = ctx.rows.last_mut() {
        r.note = note.to_owned();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use meridian_mesh_core::shapes;

    #[test]
    fn the_source_is_the_first_interior_vertex() -> Result<()> {
        assert_eq!(source_vertex(&shapes::icosphere(1)?), 0);
        let grid = shapes::grid(4, 3)?; // (4+1)×(3+1) vertices, row by row
        let s = source_vertex(&grid);
        assert!(grid.edges().boundary().all(|e| !grid.edges().vertices()[e].contains(&s)));
        assert_eq!(s, 6);
        Ok(())
    }

    #[test]
    fn the_shift_solves_the_regularised_poisson_problem() -> Result<()> {
        let mesh = shapes::icosphere(2)?;
        let phi =
            HeatSolver::new(&mesh, &HeatParams::default())?.distance(&[SurfacePoint::Vertex(3)])?;
        let shifted = gc_shifted(&mesh, &phi, 3)?;
        assert_eq!(shifted[3], 0.0);
        // (−L + εI) φ_ε = −L φ up to the constant removed by the shift: −L kills constants, so
        // the residual is ε times that constant, the same at every vertex.
        let l = laplacian::cotan_laplacian(&mesh)?;
        let n = mesh.n_vertices();
        let mut res = vec![0.0; n];
        for j in 0..n {
            for (&i, &v) in l.row_idx_of_col_raw(j).iter().zip(l.val_of_col(j)) {
                res[i as usize] -= v * (shifted[j] - phi[j]);
            }
        }
        let c = res[0] + GC_POISSON_SHIFT * shifted[0];
        for v in 0..n {
            assert!((res[v] + GC_POISSON_SHIFT * shifted[v] - c).abs() < 1e-12, "vertex {v}");
        }
        // The shift shortens distances, by a small relative amount on this small mesh.
        let far = phi.iter().cloned().fold(0.0, f64::max);
        let diff = phi.iter().zip(&shifted).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(diff > 0.0 && diff < 1e-3 * far, "{diff}");
        Ok(())
    }
}
