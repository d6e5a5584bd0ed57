//! Minimum-weight triangulation of one boundary loop (Liepa 2003, after Barequet & Sharir 1995):
//! dynamic programming over the loop's sub-polygons `(i, k)`, each closed by the best triangle
//! `(i, m, k)`. The weight of a triangulation is the pair (largest dihedral angle between
//! adjacent triangles, including the mesh faces along the loop; total area), compared
//! lexicographically, so the patch first avoids folds, then prefers small area.

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::nalgebra::{Point3, Vector3};

/// The weight of a (partial) triangulation.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
struct Weight {
    angle: f64,
    area: f64,
}

const INFINITE: Weight = Weight { angle: f64::INFINITY, area: f64::INFINITY };

/// Why a loop could not be triangulated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum NoTriangulation {
    /// Every triangulation would repeat an edge the mesh already has.
    ExistingEdges,
}

/// Faces (mesh vertex indices, oriented to continue the mesh) closing the loop `loop_vertices`,
/// which runs in the direction the mesh's faces traverse it (mesh-core's boundary loops).
pub(crate) fn triangulate_loop(
    mesh: &TriMesh,
    loop_vertices: &[u32],
) -> Result<Vec<[u32; 3]>, NoTriangulation> {
    let n = loop_vertices.len();
    let p: Vec<Point3<f64>> = loop_vertices.iter().map(|&v| mesh.positions()[v as usize]).collect();
    let edges = mesh.edges();
    // The normal of the mesh face on loop edge (i, i + 1 mod n).
    let outside: Vec<Vector3<f64>> = (0..n)
        .map(|i| {
            let (a, b) = (loop_vertices[i], loop_vertices[(i + 1) % n]);
            edges
                .find(a, b)
                .map(|e| {
                    let [x, y, z] = mesh.triangle(edges.faces_of(e)[0] as usize);
                    (y - x).cross(&(z - x))
                })
                .unwrap_or_else(Vector3::zeros)
        })
        .collect();
    // Patch triangle (i, m, k), i < m < k, is emitted as (k, m, i): it traverses the loop edges
    // against the mesh's faces.
    let normal = |i: usize, m: usize, k: usize| (p[m] - p[k]).cross(&(p[i] - p[k]));
    let at = |i: usize, k: usize| i * n + k;
    let mut w = vec![INFINITE; n * n];
    let mut best = vec![u32::MAX; n * n];
    for i in 0..n - 1 {
        w[at(i, i + 1)] = Weight { angle: 0.0, area: 0.0 };
    }
    // A diagonal the mesh already has would make that edge non-manifold.
    let forbidden = |i: usize, k: usize| {
        k - i >= 2
            && !(i == 0 && k == n - 1)
            && edges.find(loop_vertices[i], loop_vertices[k]).is_some()
    };
    // Normal of the triangle on the far side of sub-polygon edge (i, m): the mesh face when
    // (i, m) is a loop edge, else the triangle chosen for the sub-polygon.
    let side = |best: &[u32], i: usize, m: usize| -> Vector3<f64> {
        if m == i + 1 { outside[i] } else { normal(i, best[at(i, m)] as usize, m) }
    };
    for len in 2..n {
        for i in 0..n - len {
            let k = i + len;
            if forbidden(i, k) {
                continue;
            }
            let mut choice = INFINITE;
            let mut arg = u32::MAX;
            for m in i + 1..k {
                let (a, b) = (w[at(i, m)], w[at(m, k)]);
                if a.angle == f64::INFINITY || b.angle == f64::INFINITY {
                    continue;
                }
                let t = normal(i, m, k);
                let mut angle = a.angle.max(b.angle);
                angle = angle.max(between(&t, &side(&best, i, m)));
                angle = angle.max(between(&t, &side(&best, m, k)));
                if i == 0 && k == n - 1 {
                    angle = angle.max(between(&t, &outside[n - 1]));
                }
                let cand = Weight { angle, area: a.area + b.area + 0.5 * t.norm() };
                if cand < choice {
                    choice = cand;
                    arg = m as u32;
                }
            }
            w[at(i, k)] = choice;
            best[at(i, k)] = arg;
        }
    }
    if best[at(0, n - 1)] == u32::MAX {
        return Err(NoTriangulation::ExistingEdges);
    }
    let mut faces = Vec::with_capacity(n - 2);
    let mut stack = vec![(0usize, n - 1)];
    while let Some((i, k)) = stack.pop() {
        if k - i < 2 {
            continue;
        }
        let m = best[at(i, k)] as usize;
        faces.push([loop_vertices[k], loop_vertices[m], loop_vertices[i]]);
        stack.push((i, m));
        stack.push((m, k));
    }
    Ok(faces)
}

/// Angle between two normals; π when either is degenerate (a zero-area triangle counts as the
/// worst fold, so a triangulation avoids it when it can).
fn between(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let d = a.norm() * b.norm();
    if d == 0.0 { std::f64::consts::PI } else { (a.dot(b) / d).clamp(-1.0, 1.0).acos() }
}

/// Bytes the tables of a loop of `n` vertices take (weights and choices).
pub(crate) fn table_bytes(n: usize) -> (u128, usize) {
    ((n as u128) * (n as u128), std::mem::size_of::<Weight>() + 4)
}
