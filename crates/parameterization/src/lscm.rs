//! Least-squares conformal maps (Lévy et al. 2002): the coupled `2n × 2n` energy, solved as its
//! `n × n` complex Hermitian form (see `lscm_solve`).

use faer::sparse::Triplet;
use meridian_mesh_core::TriMesh;
use meridian_operators::laplacian::{Degenerate, edge_cotan_weights};
use meridian_operators::{OperatorsError, SparseMatrix};

use crate::check::{Patch, patches, patches_and_components};
use crate::error::{ParameterizationError, Result};

/// The conformal energy's Hessian `Q = −L ⊕ −L − 2A` on `x = [u; v]` (`2n × 2n`), as libigl's
/// `lscm_hessian`: `½ xᵀQx = E_Dirichlet(u, v) − Area(u, v)`, zero exactly for conformal maps.
/// `L` is the cotangent Laplacian; `A` the vector area matrix of the boundary edges.
///
/// # Errors
/// [`ParameterizationError::Operators`] for degenerate faces.
pub fn conformal_energy(mesh: &TriMesh) -> Result<SparseMatrix> {
    let n = mesh.n_vertices();
    let edges = mesh.edges();
    let w = edge_cotan_weights(mesh, Degenerate::Error)?;
    let mut diag = vec![0.0; n];
    let mut t = Vec::with_capacity(4 * edges.len() + 2 * n);
    for (e, &[a, b]) in edges.vertices().iter().enumerate() {
        let we = w[e];
        diag[a as usize] += we;
        diag[b as usize] += we;
        for s in [0, n as u32] {
            t.push(Triplet::new(a + s, b + s, -we));
            t.push(Triplet::new(b + s, a + s, -we));
        }
        if edges.valence(e) == 1 {
            // Directed as its face traverses it: (i, j) with i → j counter-clockwise.
            let (f, k) = edges.first_corner(e);
            let tri = mesh.faces()[f];
            let (i, j) = (tri[(k + 1) % 3], tri[(k + 2) % 3]);
            let nn = n as u32;
            // −2A with A's entries ±¼.
            t.push(Triplet::new(i + nn, j, 0.5));
            t.push(Triplet::new(j, i + nn, 0.5));
            t.push(Triplet::new(i, j + nn, -0.5));
            t.push(Triplet::new(j + nn, i, -0.5));
        }
    }
    for (v, &d) in diag.iter().enumerate() {
        t.push(Triplet::new(v as u32, v as u32, d));
        t.push(Triplet::new((v + n) as u32, (v + n) as u32, d));
    }
    SparseMatrix::try_new_from_triplets(2 * n, 2 * n, &t)
        .map_err(|e| OperatorsError::from(e).into())
}

/// Two boundary vertices per component, far apart: the boundary vertex farthest from the loop's
/// first vertex, and the one farthest from it. They are pinned at `(0, 0)` and `(d, 0)`, `d` their
/// distance in space, so the map keeps the surface's scale; components are offset along u.
fn default_pins_of(mesh: &TriMesh, patches: &[Patch]) -> Vec<(u32, [f64; 2])> {
    let p = mesh.positions();
    let farthest = |from: u32, lp: &[u32]| {
        let mut best = (lp[0], -1.0);
        for &v in lp {
            let d = (p[v as usize] - p[from as usize]).norm_squared();
            if d > best.1 {
                best = (v, d);
            }
        }
        best.0
    };
    let mut pins = Vec::with_capacity(2 * patches.len());
    let mut offset = 0.0;
    for patch in patches {
        let a = farthest(patch.boundary[0], &patch.boundary);
        let b = farthest(a, &patch.boundary);
        let d = (p[a as usize] - p[b as usize]).norm();
        pins.push((a, [offset, 0.0]));
        pins.push((b, [offset + d, 0.0]));
        offset += 2.0 * d;
    }
    pins
}

/// The default pins of [`lscm`] (see there), after the input checks.
///
/// # Errors
/// As [`lscm`].
pub fn default_pins(mesh: &TriMesh) -> Result<Vec<(u32, [f64; 2])>> {
    Ok(default_pins_of(mesh, &patches(mesh)?))
}

/// LSCM with default pins: two far-apart boundary vertices per component.
///
/// ```
/// let disk = meridian_mesh_core::shapes::disk(1.0, 6, 24)?;
/// let uv = meridian_parameterization::lscm(&disk)?;
/// // A flat disk is its own conformal map: all edge lengths are kept up to one similarity.
/// let (p, f) = (disk.positions(), disk.faces()[0]);
/// let d3 = (p[f[0] as usize] - p[f[1] as usize]).norm();
/// let d2 = ((uv[f[0] as usize][0] - uv[f[1] as usize][0]).powi(2)
///     + (uv[f[0] as usize][1] - uv[f[1] as usize][1]).powi(2)).sqrt();
/// assert!((d2 / d3 - 1.0).abs() < 1e-9);
/// # Ok::<(), meridian_parameterization::ParameterizationError>(())
/// ```
///
/// # Errors
/// The checks of [`crate::fixed_boundary`]; [`ParameterizationError::CoincidentPins`].
pub fn lscm(mesh: &TriMesh) -> Result<Vec<[f64; 2]>> {
    let (patches, vcomp) = patches_and_components(mesh)?;
    let pins = default_pins_of(mesh, &patches);
    solve(mesh, &patches, &vcomp, &pins)
}

/// LSCM with given pins `(vertex, uv)`: at least two per component, at distinct positions. With
/// the same pins it equals libigl's `lscm(V, F, b, bc)`.
///
/// # Errors
/// [`ParameterizationError::InvalidPins`] for out-of-range or repeated pins or fewer than two on
/// some component, [`ParameterizationError::CoincidentPins`], and the checks of [`lscm`].
pub fn lscm_with_pins(mesh: &TriMesh, pins: &[(u32, [f64; 2])]) -> Result<Vec<[f64; 2]>> {
    let n = mesh.n_vertices();
    if mesh.n_faces() == 0 || pins.iter().any(|&(v, _)| v as usize >= n) {
        let (patches, vcomp) = patches_and_components(mesh)?;
        return solve(mesh, &patches, &vcomp, pins);
    }
    // The pattern work needs the pins' vertices alone, so it runs beside the input checks;
    // a failed check is reported first, as without the overlap.
    let (checked, prepared) = rayon::join(
        || {
            let (patches, vcomp) = patches_and_components(mesh)?;
            check_pins(mesh, &patches, &vcomp, pins)
        },
        || crate::lscm_solve::prepare(mesh, pins, None),
    );
    checked?;
    Ok(crate::lscm_solve::finish(mesh, prepared?)?.0)
}

fn check_pins(
    mesh: &TriMesh,
    patches: &[Patch],
    vcomp: &[u32],
    pins: &[(u32, [f64; 2])],
) -> Result<()> {
    let n = mesh.n_vertices();
    let mut count = vec![0usize; patches.len()];
    for (k, &(v, q)) in pins.iter().enumerate() {
        if v as usize >= n || !q.iter().all(|x| x.is_finite()) {
            return Err(ParameterizationError::InvalidPins(format!(
                "vertex {v} is out of range (n = {n}) or has a non-finite target"
            )));
        }
        for &(w, r) in &pins[..k] {
            let p = mesh.positions();
            if w == v || p[w as usize] == p[v as usize] || q == r {
                return Err(ParameterizationError::CoincidentPins(w, v));
            }
        }
        count[vcomp[v as usize] as usize] += 1;
    }
    if let Some(c) = count.iter().position(|&k| k < 2) {
        return Err(ParameterizationError::InvalidPins(format!(
            "component {c} has {} pin(s); LSCM needs two per component",
            count[c]
        )));
    }
    Ok(())
}

fn solve(
    mesh: &TriMesh,
    patches: &[Patch],
    vcomp: &[u32],
    pins: &[(u32, [f64; 2])],
) -> Result<Vec<[f64; 2]>> {
    check_pins(mesh, patches, vcomp, pins)?;
    crate::lscm_solve::solve(mesh, pins)
}
