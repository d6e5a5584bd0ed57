//! Operators area: Laplacians, mass matrices, gradient, curvature, the fixed-value quadratic
//! solve and the intrinsic Delaunay Laplacian. References written by `xtask/py/refs_operators.py`
//! (libigl and robust_laplacian).

use anyhow::Result;
use meridian_operators::{
    OperatorsError, SparseMatrix, curvature, gradient,
    laplacian::{self, CotanParams, Degenerate},
    mass::{self, MassKind},
    solver::{MinQuadWithFixed, add_scaled},
};

use super::{Ctx, MeshCase, Status, Tol};

/// Matrices assembled from the same per-face formulas as libigl's (relative Frobenius error).
const MATRIX: Tol = Tol::rel(1e-10);
/// Per-vertex sums of angles or areas.
const PER_VERTEX: Tol = Tol::rel(1e-10);
/// A Cholesky (ours, faer) against libigl's simplicial LDLT: rounding amplified by the
/// condition number of `M − L` (about 1e4 on the dev meshes).
const SOLVE: Tol = Tol::rel(1e-9);
/// Principal curvatures: same neighbourhood, normal and quadric as libigl 2.6.3, but our least
/// squares is a Householder QR where libigl's is a Jacobi SVD; both are backward stable, so they
/// differ by the fit's condition number times rounding, which reaches ~1e-7 of the largest
/// curvature on nearly flat or nearly rank-deficient neighbourhoods (scans, CAD panels).
const PRINCIPAL: Tol = Tol::rel(1e-6);
/// The intrinsic Delaunay triangulation is not unique where a quad is cocircular to within the
/// flip tolerance (|weight| ≤ 1e-6, `IntrinsicDelaunay::near_ties`): geometry-central's edge order
/// (robust_laplacian) and ours may keep different diagonals there. The Laplacian then differs by
/// about that tolerance and the barycentric mass by the area split of the two diagonals (3.5e-3 of
/// the largest vertex area on `cup.obj`).
const TIED_L: Tol = Tol::rel(1e-5);
const TIED_MASS: Tol = Tol::rel(1e-2);
/// Principal directions, as `d dᵀ`: the curvature tolerance divided by the relative gap kept
/// (`UMBILIC`).
const PRINCIPAL_DIR: Tol = Tol::rel(1e-6);
/// Vertices with `k1 − k2 ≤ UMBILIC · max|k|` are (nearly) umbilic: no comparable direction.
const UMBILIC: f64 = 1e-3;
/// Vertices whose neighbourhood holds a normal perpendicular to theirs up to rounding (the exact
/// right-angle creases of `fandisk.off`) keep or drop that neighbour on the last bit of the
/// normals, in libigl as here: their curvatures are not comparable and are left out (counted).
const PLANE_CHECK_MARGIN: f64 = 1e-12;

fn triplets(m: &SparseMatrix) -> Vec<(usize, usize, f64)> {
    m.triplet_iter().map(|e| (e.row, e.col, *e.val)).collect()
}

fn shape(m: &SparseMatrix) -> [usize; 2] {
    [m.nrows(), m.ncols()]
}

/// Compares the operators on one mesh.
pub fn validate(ctx: &mut Ctx, case: &MeshCase) -> Result<()> {
    let m = &case.mesh;
    let name = case.name.as_str();
    let n_degenerate = match laplacian::corner_cotangents(m, Degenerate::Error) {
        Ok(_) => 0,
        Err(OperatorsError::DegenerateFaces { faces }) => faces.len(),
        Err(e) => return Err(e.into()),
    };
    ctx.compare_count("degenerate_faces", case, n_degenerate as i64);
    // The reference is libigl's cotmatrix on the non-degenerate faces: our opt-in Skip policy.
    let l = laplacian::cotan_laplacian_with(m, &CotanParams { degenerate: Degenerate::Skip })?;
    ctx.compare_sparse("cotmatrix", case, &triplets(&l), shape(&l), MATRIX);
    let bary = mass::vertex_areas(m, MassKind::Barycentric);
    ctx.compare_per_element("mass_barycentric", case, &bary[..], PER_VERTEX);
    ctx.compare_per_element("angle_defect", case, &curvature::angle_defect(m)[..], PER_VERTEX);
    if n_degenerate == 0 {
        let vor = mass::vertex_areas(m, MassKind::Voronoi);
        ctx.compare_per_element("mass_voronoi", case, &vor[..], PER_VERTEX);
        let g = gradient::gradient_matrix(m)?;
        ctx.compare_sparse("grad", case, &triplets(&g), shape(&g), MATRIX);
        if case.refs.quantities.contains_key("min_quad_with_fixed") {
            quadratic(ctx, case, &l, &bary)?;
        }
    }
    principal(ctx, case)?;
    intrinsic(ctx, case, name)?;
    Ok(())
}

/// The problem of `refs_operators.py`: A = M_bary − L, b = x, x fixed to y on every 50th vertex
/// and on unreferenced vertices; once without and once with `Σ x = n/4`.
fn quadratic(ctx: &mut Ctx, case: &MeshCase, l: &SparseMatrix, bary: &[f64]) -> Result<()> {
    let m = &case.mesh;
    let n = m.n_vertices();
    let a = add_scaled(&mass::diagonal(bary), l, -1.0)?;
    let mut used = vec![false; n];
    for t in m.faces() {
        for &v in t {
            used[v as usize] = true;
        }
    }
    let known: Vec<u32> = (0..n as u32).filter(|&i| i % 50 == 0 || !used[i as usize]).collect();
    let pos = m.positions();
    let b = faer::Mat::from_fn(n, 1, |i, _| pos[i].x);
    let y = faer::Mat::from_fn(known.len(), 1, |i, _| pos[known[i] as usize].y);
    let x = MinQuadWithFixed::new(&a, &known, None)?.solve(b.as_ref(), y.as_ref(), None)?;
    let xs: Vec<f64> = x.col(0).iter().copied().collect();
    ctx.compare_per_element("min_quad_with_fixed", case, &xs[..], SOLVE);
    let ones: Vec<faer::sparse::Triplet<u32, u32, f64>> =
        (0..n as u32).map(|j| faer::sparse::Triplet::new(0, j, 1.0)).collect();
    let aeq = SparseMatrix::try_new_from_triplets(1, n, &ones)
        .map_err(|e| anyhow::anyhow!("equality row: {e:?}"))?;
    let beq = faer::Mat::from_fn(1, 1, |_, _| 0.25 * n as f64);
    let x = MinQuadWithFixed::new(&a, &known, Some(&aeq))?.solve(
        b.as_ref(),
        y.as_ref(),
        Some(beq.as_ref()),
    )?;
    let xs: Vec<f64> = x.col(0).iter().copied().collect();
    ctx.compare_per_element("min_quad_with_fixed_eq", case, &xs[..], SOLVE);
    Ok(())
}

fn principal(ctx: &mut Ctx, case: &MeshCase) -> Result<()> {
    let pc = curvature::principal_curvatures(&case.mesh, &Default::default())?;
    let keep: Vec<bool> = pc.plane_check_margin.iter().map(|&m| m >= PLANE_CHECK_MARGIN).collect();
    let why = "projection-plane check decided by rounding (|n·n_p| < 1e-12)";
    ctx.compare_per_element_where("principal_k1", case, &pc.k1, 1, &keep, why, PRINCIPAL);
    ctx.compare_per_element_where("principal_k2", case, &pc.k2, 1, &keep, why, PRINCIPAL);
    // Directions up to sign, both sides flipped so that d · g ≥ 0 (refs_operators.py); left out:
    // vertices where d is nearly ⟂ g (the flip is ambiguous) and near umbilics, where the
    // direction is ill-conditioned (its error grows like rounding / (k1 − k2)).
    let g = meridian_mesh_core::nalgebra::Vector3::new(1.0, 2.0, 3.0) / 14f64.sqrt();
    let kmax = pc.k1.iter().chain(&pc.k2).fold(0.0f64, |m, k| m.max(k.abs()));
    for (q, d) in [("principal_d1", &pc.d1), ("principal_d2", &pc.d2)] {
        let flipped: Vec<f64> = d
            .iter()
            .flat_map(|v| {
                let s = if v.dot(&g) < 0.0 { -1.0 } else { 1.0 };
                [s * v.x, s * v.y, s * v.z]
            })
            .collect();
        let keep_dir: Vec<bool> = (0..d.len())
            .map(|v| keep[v] && (pc.k1[v] - pc.k2[v]) > UMBILIC * kmax && d[v].dot(&g).abs() > 1e-3)
            .collect();
        let why = "rounding-decided neighbourhood, umbilic (k1 − k2 ≤ 1e-3 max|k|) or d ⟂ g";
        ctx.compare_per_element_where(q, case, &flipped, 3, &keep_dir, why, PRINCIPAL_DIR);
    }
    // A vertex whose normal vanishes (the apex of `hourglass_ico`) is bad here; libigl fits it in
    // whatever frame rounding gives: compare the count on the comparable vertices only.
    let bad = pc.bad_vertices.iter().filter(|&&v| keep[v as usize]).count();
    ctx.compare_count("principal_bad_vertices", case, bad as i64);
    Ok(())
}

fn intrinsic(ctx: &mut Ctx, case: &MeshCase, name: &str) -> Result<()> {
    match laplacian::intrinsic_delaunay_laplacian(&case.mesh) {
        Ok(idt) => {
            ctx.compare_count("idt_rejected", case, 0);
            let l = &idt.laplacian;
            let compare = |ctx: &mut Ctx, (lt, mt): (Tol, Tol)| {
                ctx.compare_sparse("robust_laplacian", case, &triplets(l), shape(l), lt);
                ctx.compare_per_element("robust_laplacian_mass", case, &idt.mass[..], mt);
            };
            let first = ctx.rows().len();
            compare(ctx, (MATRIX, PER_VERTEX));
            let failed = ctx.rows()[first..].iter().any(|r| r.status == Status::Fail);
            if failed && idt.near_ties > 0 {
                ctx.truncate(first);
                compare(ctx, (TIED_L, TIED_MASS));
                let note = format!(
                    "{} near-tie edges (|w| ≤ 1e-6): tie tolerance, fails at 1e-10",
                    idt.near_ties
                );
                for q in ["robust_laplacian", "robust_laplacian_mass"] {
                    ctx.annotate(name, q, &note);
                }
            }
        }
        Err(
            OperatorsError::NotEdgeManifold { .. } | OperatorsError::InconsistentOrientation { .. },
        ) => {
            ctx.compare_count("idt_rejected", case, 1);
        }
        Err(e) => ctx.note(name, "robust_laplacian", Status::Error, &e.to_string()),
    }
    Ok(())
}
