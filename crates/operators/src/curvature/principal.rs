//! Principal curvatures and directions by local quadric fitting, as libigl 2.6.3's
//! `principal_curvature` (its defaults: `radius = 5`, `useKring = true`).
//!
//! For every vertex `p`: gather its `rings`-ring neighbourhood (breadth-first over edges, `p`
//! included); keep only the vertices whose unit vertex normal (area-weighted, libigl's default)
//! makes an acute angle with `p`'s, if at least 6 remain and some were dropped (libigl's
//! "projection plane check"); take `p`'s own unit normal `n` ("local mode"), a tangent frame
//! `(x, y, n)` with `x` towards the first neighbour (smallest index), fit
//! `z = a x² + b xy + c y² + d x + e y` by least squares to the neighbours' local coordinates,
//! and take the eigen-decomposition of the Weingarten matrix of that graph at the origin.
//!
//! Differences from libigl, all within rounding on well-posed fits: the least squares is a
//! Householder QR of the (rescaled) design matrix where libigl uses a Jacobi SVD; a rank-deficient
//! fit (all neighbours on a conic through `p`) makes the vertex bad here, where libigl returns the
//! minimum-norm solution. The tangent-frame choice does not matter: the fit is equivariant under
//! rotations of the frame.
//!
//! Conventions: `k1 ≥ k2`, positive curvature where the surface bends away from the outward
//! normal (a sphere of radius `r` gives `k1 = k2 = 1/r`). Vertices whose neighbourhood has fewer
//! than 6 vertices, whose normal vanishes or whose fit is singular are listed in
//! [`PrincipalCurvatures::bad_vertices`] and get zero curvatures and directions.

use meridian_mesh_core::{
    TriMesh,
    nalgebra::{Matrix2, Vector3},
};
use rayon::prelude::*;

use crate::error::{OperatorsError, Result};
use meridian_mesh_core::geometry::{NormalWeighting, vertex_normals};

/// Options of [`principal_curvatures`].
#[derive(Clone, Debug, PartialEq)]
pub struct PrincipalParams {
    /// Neighbourhood size in edge rings (libigl's default `radius = 5` with `useKring = true`).
    pub rings: u32,
}

impl Default for PrincipalParams {
    fn default() -> Self {
        Self { rings: 5 }
    }
}

/// Principal curvatures and directions at every vertex.
#[derive(Clone, Debug, PartialEq)]
pub struct PrincipalCurvatures {
    /// Maximal curvature `k1`.
    pub k1: Vec<f64>,
    /// Minimal curvature `k2 ≤ k1`.
    pub k2: Vec<f64>,
    /// Unit direction of `k1`.
    pub d1: Vec<Vector3<f64>>,
    /// Unit direction of `k2`.
    pub d2: Vec<Vector3<f64>>,
    /// Vertices where the fit was not possible (too few neighbours, singular fit).
    pub bad_vertices: Vec<u32>,
    /// Per vertex `p`, the smallest `|n_x · n_p|` over the other vertices `x` of its
    /// neighbourhood (unit normals; 1 when there are none). The projection-plane check keeps `x` when `n_x · n_p > 0`, so a
    /// margin near rounding (≲ 1e-12, e.g. across the exact right-angle creases of CAD meshes)
    /// means the neighbourhood, and hence the curvatures, are decided by the last bits of the
    /// normals: another implementation may keep a different set and get a different answer.
    pub plane_check_margin: Vec<f64>,
}

struct Fit {
    k: [f64; 2],
    d: [Vector3<f64>; 2],
}

/// Principal curvatures by quadric fitting (see the module docs).
///
/// ```
/// use meridian_operators::curvature::{principal_curvatures, PrincipalParams};
/// let s = meridian_mesh_core::shapes::icosphere(4)?;
/// let pc = principal_curvatures(&s, &PrincipalParams::default())?;
/// assert!(pc.k1.iter().zip(&pc.k2).all(|(a, b)| a >= b && (b - 1.0).abs() < 0.05));
/// # Ok::<(), meridian_operators::OperatorsError>(())
/// ```
///
/// # Errors
/// [`OperatorsError::InvalidParameter`] when `rings` is 0.
pub fn principal_curvatures(
    mesh: &TriMesh,
    params: &PrincipalParams,
) -> Result<PrincipalCurvatures> {
    if params.rings == 0 {
        return Err(OperatorsError::InvalidParameter {
            name: "rings",
            reason: "principal curvatures need rings >= 1".into(),
        });
    }
    let nb = mesh.vertex_neighbours();
    let (off, adj) = (nb.offsets(), nb.neighbours());
    let normals = vertex_normals(mesh, NormalWeighting::Area);
    let pos = mesh.positions();
    let n = mesh.n_vertices();
    let fits: Vec<(Option<Fit>, f64)> = (0..n)
        .into_par_iter()
        .map_init(
            || Scratch { stamp: vec![u32::MAX; n], ..Scratch::default() },
            |sc, v| {
                // Breadth-first k-ring; `stamp` marks visits by the current vertex id, so it is
                // never cleared.
                sc.ring.clear();
                sc.queue.clear();
                sc.queue.push((v as u32, 0));
                sc.stamp[v] = v as u32;
                let mut head = 0;
                while head < sc.queue.len() {
                    let (x, dist) = sc.queue[head];
                    head += 1;
                    sc.ring.push(x);
                    if dist < params.rings {
                        for &y in &adj[off[x as usize] as usize..off[x as usize + 1] as usize] {
                            if sc.stamp[y as usize] != v as u32 {
                                sc.stamp[y as usize] = v as u32;
                                sc.queue.push((y, dist + 1));
                            }
                        }
                    }
                }
                let nv = normals[v];
                let margin = sc
                    .ring
                    .iter()
                    .filter(|&&x| x as usize != v)
                    .map(|&x| normals[x as usize].dot(&nv).abs())
                    .fold(1.0, f64::min);
                if sc.ring.len() < 6 || off[v] == off[v + 1] {
                    return (None, margin);
                }
                // libigl's projection-plane check, against the vertex's own normal.
                let kept = sc.ring.iter().filter(|&&x| normals[x as usize].dot(&nv) > 0.0).count();
                if kept >= 6 && kept < sc.ring.len() {
                    sc.ring.retain(|&x| normals[x as usize].dot(&nv) > 0.0);
                }
                (fit_vertex(v, sc, pos, &normals, adj[off[v] as usize]), margin)
            },
        )
        .collect();
    let mut out = PrincipalCurvatures {
        k1: vec![0.0; n],
        k2: vec![0.0; n],
        d1: vec![Vector3::zeros(); n],
        d2: vec![Vector3::zeros(); n],
        bad_vertices: Vec::new(),
        plane_check_margin: vec![1.0; n],
    };
    for (v, (fit, margin)) in fits.into_iter().enumerate() {
        out.plane_check_margin[v] = margin;
        match fit {
            Some(f) => {
                out.k1[v] = f.k[0];
                out.k2[v] = f.k[1];
                out.d1[v] = f.d[0];
                out.d2[v] = f.d[1];
            }
            None => out.bad_vertices.push(v as u32),
        }
    }
    Ok(out)
}

/// Per-thread buffers of [`principal_curvatures`].
#[derive(Default)]
struct Scratch {
    stamp: Vec<u32>,
    ring: Vec<u32>,
    queue: Vec<(u32, u32)>,
    /// Design matrix, column-major `ring.len() × 5`, and right-hand side.
    a: Vec<f64>,
    b: Vec<f64>,
}

/// Least squares `min |A x − b|` for a column-major `m × 5` `A` by Householder QR, in place.
/// `None` when a column is (numerically) dependent on the previous ones.
fn least_squares_5(a: &mut [f64], b: &mut [f64], m: usize) -> Option<[f64; 5]> {
    let sq = |c: &[f64]| c.iter().map(|x| x * x).sum::<f64>();
    let norm0 = a.chunks(m).map(sq).fold(0.0, f64::max).sqrt();
    let mut diag = [0.0; 5];
    for j in 0..5 {
        let (col, rest) = a[j * m..].split_at_mut(m);
        let alpha = sq(&col[j..]).sqrt();
        if !(alpha > 1e-12 * norm0) {
            return None;
        }
        let r = if col[j] > 0.0 { -alpha } else { alpha };
        // Householder vector v = col[j..] − r e_j, stored in place; H = I − 2 v vᵀ / vᵀv.
        col[j] -= r;
        let v = &col[j..];
        let vtv = sq(v);
        diag[j] = r;
        let apply = |c: &mut [f64]| {
            let t = 2.0 * v.iter().zip(&c[j..]).map(|(x, y)| x * y).sum::<f64>() / vtv;
            for (ci, vi) in c[j..].iter_mut().zip(v) {
                *ci -= t * vi;
            }
        };
        for c in rest.chunks_mut(m) {
            apply(c);
        }
        apply(b);
    }
    // Back substitution with R: its diagonal in `diag`, the rest above the columns' diagonal.
    let mut x = [0.0; 5];
    for j in (0..5).rev() {
        let s: f64 = (j + 1..5).map(|k| a[k * m + j] * x[k]).sum();
        x[j] = (b[j] - s) / diag[j];
    }
    Some(x)
}

fn fit_vertex(
    v: usize,
    sc: &mut Scratch,
    pos: &[meridian_mesh_core::nalgebra::Point3<f64>],
    normals: &[Vector3<f64>],
    first_neighbour: u32,
) -> Option<Fit> {
    let p = pos[v];
    let nz = normals[v].try_normalize(0.0)?;
    let to_first = pos[first_neighbour as usize] - p;
    let xa = (to_first - nz * to_first.dot(&nz)).try_normalize(0.0)?;
    let ya = nz.cross(&xa).normalize();
    let m = sc.ring.len();
    // Local coordinates scaled to unit size: the fit stays well conditioned.
    let scale = sc
        .ring
        .iter()
        .map(|&x| {
            let d = pos[x as usize] - p;
            d.dot(&xa).hypot(d.dot(&ya))
        })
        .fold(0.0, f64::max);
    if !(scale > 0.0) {
        return None;
    }
    let s = 1.0 / scale;
    sc.a.clear();
    sc.a.resize(5 * m, 0.0);
    sc.b.clear();
    for (i, &x) in sc.ring.iter().enumerate() {
        let d = pos[x as usize] - p;
        let (u, w, z) = (d.dot(&xa) * s, d.dot(&ya) * s, d.dot(&nz) * s);
        for (j, val) in [u * u, u * w, w * w, u, w].into_iter().enumerate() {
            sc.a[j * m + i] = val;
        }
        sc.b.push(z);
    }
    let sol = least_squares_5(&mut sc.a, &mut sc.b, m)?;
    // Undo the scaling: quadratic coefficients scale by s, linear ones are scale-free.
    let (a, b, c, d, e) = (sol[0] * s, sol[1] * s, sol[2] * s, sol[3], sol[4]);
    if ![a, b, c, d, e].iter().all(|x| x.is_finite()) {
        return None;
    }
    let (ee, ff, gg) = (1.0 + d * d, d * e, 1.0 + e * e);
    let n_z = 1.0 / (d * d + e * e + 1.0).sqrt();
    let (l, m, nn) = (2.0 * a * n_z, b * n_z, 2.0 * c * n_z);
    let det = ee * gg - ff * ff;
    // libigl's (symmetrised) Weingarten matrix.
    let w = Matrix2::new(l * gg - m * ff, m * ee - l * ff, m * ee - l * ff, nn * ee - m * ff) / det;
    let eig = w.symmetric_eigen();
    // Curvature = −eigenvalue (the surface bends away from +n for convex shapes).
    let (c0, c1) = (-eig.eigenvalues[0], -eig.eigenvalues[1]);
    let dir = |i: usize| {
        let ev = eig.eigenvectors.column(i);
        (xa * ev[0] + ya * ev[1]).normalize()
    };
    let (k, dd) =
        if c0 >= c1 { ([c0, c1], [dir(0), dir(1)]) } else { ([c1, c0], [dir(1), dir(0)]) };
    Some(Fit { k, d: dd })
}
