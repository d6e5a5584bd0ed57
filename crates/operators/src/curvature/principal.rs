//! Principal curvatures and directions by local quadric fitting.
//!
//! For every vertex `p`: gather its `rings`-ring neighbourhood (breadth-first over edges, `p`
//! included), take the normal `n` = the normalised sum of the unit area-weighted vertex normals
//! over that neighbourhood, a tangent frame `(x, y, n)` with `x` towards the first neighbour
//! (smallest index), fit `z = a x² + b xy + c y² + d x + e y` by least squares to the
//! neighbours' local coordinates, and take the eigen-decomposition of the second fundamental form
//! over the first at the origin. This follows libigl's `principal_curvature` (k-ring search,
//! radius 5, "projection plane" normal); libigl computes that normal in single precision, so
//! the two agree to about 1e-6 relative, not to rounding. The tangent-frame choice does not
//! matter: the fit is equivariant under rotations of the frame.
//!
//! Conventions: `k1 ≥ k2`, positive curvature where the surface bends away from the outward
//! normal (a sphere of radius `r` gives `k1 = k2 = 1/r`). Vertices whose neighbourhood has fewer
//! than 6 vertices or whose fit is singular are listed in
//! [`PrincipalCurvatures::bad_vertices`] and get zero curvatures and directions.

use meridian_mesh_core::{
    TriMesh,
    nalgebra::{Matrix2, Matrix5, Vector3, Vector5},
};
use rayon::prelude::*;

use super::mean::vertex_normals;
use crate::error::{OperatorsError, Result};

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
}

/// Sorted neighbour lists in CSR form.
fn adjacency(mesh: &TriMesh) -> (Vec<u32>, Vec<u32>) {
    let n = mesh.n_vertices();
    let ev = mesh.edges().vertices();
    let mut off = vec![0u32; n + 1];
    for &[a, b] in ev {
        off[a as usize + 1] += 1;
        off[b as usize + 1] += 1;
    }
    for i in 0..n {
        off[i + 1] += off[i];
    }
    let mut cur = off.clone();
    let mut adj = vec![0u32; off[n] as usize];
    // Lower neighbours first (edges [a, v] arrive by increasing a), then upper ones: sorted.
    for &[a, b] in ev {
        adj[cur[b as usize] as usize] = a;
        cur[b as usize] += 1;
    }
    for &[a, b] in ev {
        adj[cur[a as usize] as usize] = b;
        cur[a as usize] += 1;
    }
    (off, adj)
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
/// [`OperatorsError::InvalidArgument`] when `rings` is 0.
pub fn principal_curvatures(
    mesh: &TriMesh,
    params: &PrincipalParams,
) -> Result<PrincipalCurvatures> {
    if params.rings == 0 {
        return Err(OperatorsError::InvalidArgument("principal curvatures need rings >= 1".into()));
    }
    let (off, adj) = adjacency(mesh);
    let normals = vertex_normals(mesh);
    let pos = mesh.positions();
    let n = mesh.n_vertices();
    let fits: Vec<Option<Fit>> = (0..n)
        .into_par_iter()
        .map_init(
            || (vec![u32::MAX; n], Vec::<u32>::new(), Vec::<(u32, u32)>::new()),
            |(stamp, ring, queue), v| {
                // Breadth-first k-ring; `stamp` marks visits by the current vertex id, so it is
                // never cleared.
                ring.clear();
                queue.clear();
                queue.push((v as u32, 0));
                stamp[v] = v as u32;
                let mut head = 0;
                while head < queue.len() {
                    let (x, dist) = queue[head];
                    head += 1;
                    ring.push(x);
                    if dist < params.rings {
                        for &y in &adj[off[x as usize] as usize..off[x as usize + 1] as usize] {
                            if stamp[y as usize] != v as u32 {
                                stamp[y as usize] = v as u32;
                                queue.push((y, dist + 1));
                            }
                        }
                    }
                }
                if ring.len() < 6 || off[v] == off[v + 1] {
                    return None;
                }
                fit_vertex(v, ring, pos, &normals, adj[off[v] as usize])
            },
        )
        .collect();
    let mut out = PrincipalCurvatures {
        k1: vec![0.0; n],
        k2: vec![0.0; n],
        d1: vec![Vector3::zeros(); n],
        d2: vec![Vector3::zeros(); n],
        bad_vertices: Vec::new(),
    };
    for (v, fit) in fits.into_iter().enumerate() {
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

fn fit_vertex(
    v: usize,
    ring: &[u32],
    pos: &[meridian_mesh_core::nalgebra::Point3<f64>],
    normals: &[Vector3<f64>],
    first_neighbour: u32,
) -> Option<Fit> {
    let p = pos[v];
    let nsum: Vector3<f64> = ring.iter().map(|&x| normals[x as usize]).sum();
    let nz = nsum.try_normalize(0.0)?;
    let to_first = pos[first_neighbour as usize] - p;
    let xa = (to_first - nz * to_first.dot(&nz)).try_normalize(0.0)?;
    let ya = nz.cross(&xa).normalize();
    // Local coordinates scaled to unit size: the normal equations stay well conditioned.
    let local: Vec<Vector3<f64>> = ring
        .iter()
        .map(|&x| {
            let d = pos[x as usize] - p;
            Vector3::new(d.dot(&xa), d.dot(&ya), d.dot(&nz))
        })
        .collect();
    let scale = local.iter().map(|q| q.x.hypot(q.y)).fold(0.0, f64::max);
    if !(scale > 0.0) {
        return None;
    }
    let s = 1.0 / scale;
    let mut ata = Matrix5::<f64>::zeros();
    let mut atb = Vector5::<f64>::zeros();
    for q in &local {
        let (u, w, z) = (q.x * s, q.y * s, q.z * s);
        let row = Vector5::new(u * u, u * w, w * w, u, w);
        ata += row * row.transpose();
        atb += row * z;
    }
    let sol = ata.cholesky()?.solve(&atb);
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
