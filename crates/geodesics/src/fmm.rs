//! Fast marching on triangle meshes (Kimmel & Sethian 1998, "Computing geodesic paths on
//! manifolds"): a Dijkstra-like sweep whose vertex update solves for a planar wavefront across each
//! triangle, first-order accurate.
//!
//! Obtuse triangles break the causality of the update (the upwind direction may leave the
//! triangle); as in the paper, the corner at an obtuse angle is updated instead from two virtual
//! triangles, formed with a vertex found by unfolding neighbouring faces into the plane until one
//! falls inside the section where both virtual angles are acute.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use meridian_mesh_core::TriMesh;

use crate::dijkstra::Key;
use crate::error::{GeodesicsError, Result};
use crate::surface::Surface;

/// How many faces the obtuse-angle unfolding may cross before it gives up (and the plain
/// triangle update is used).
const MAX_UNFOLD: usize = 16;

/// A (possibly virtual) triangle with corner `c` at the origin: the other corners and their
/// planar positions relative to `c`.
#[derive(Clone, Copy, Debug)]
struct Stencil {
    p: u32,
    q: u32,
    /// Inverse Gram matrix `[[P·P, P·Q], [P·Q, Q·Q]]⁻¹` as `(g00, g01, g11)`.
    ginv: (f64, f64, f64),
}

/// Fast-marching distances from vertex `sources`; unreachable vertices get `f64::INFINITY`.
///
/// ```
/// let mesh = meridian_mesh_core::shapes::icosphere(3)?;
/// let d = meridian_geodesics::fmm_distance(&mesh, &[0])?;
/// let far = d.iter().cloned().fold(0.0, f64::max);
/// assert!((far - std::f64::consts::PI).abs() < 0.05);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`GeodesicsError::EmptySources`], [`GeodesicsError::SourceOutOfRange`],
/// [`GeodesicsError::DegenerateFace`].
pub fn fmm_distance(mesh: &TriMesh, sources: &[u32]) -> Result<Vec<f64>> {
    let n = mesh.n_vertices();
    if sources.is_empty() {
        return Err(GeodesicsError::EmptySources);
    }
    if let Some(&s) = sources.iter().find(|&&s| s as usize >= n) {
        return Err(GeodesicsError::SourceOutOfRange { index: s, n_vertices: n });
    }
    let surf = Surface::new(mesh);
    surf.require_nondegenerate()?;
    // Per face corner (3f + k), the stencils that update it.
    let stencils: Vec<[Option<Stencil>; 2]> =
        (0..surf.faces.len() * 3).map(|i| corner_stencils(&surf, (i / 3) as u32, i % 3)).collect();

    let mut dist = vec![f64::INFINITY; n];
    let mut alive = vec![false; n];
    let mut heap = BinaryHeap::new();
    for &s in sources {
        dist[s as usize] = 0.0;
        heap.push(Reverse((Key(0.0), s)));
    }
    while let Some(Reverse((Key(d), v))) = heap.pop() {
        if alive[v as usize] || d > dist[v as usize] {
            continue;
        }
        alive[v as usize] = true;
        for &e in surf.edges_of_vertex(v) {
            let w = surf.other_end(e, v);
            let nd = d + surf.edge_len[e as usize];
            if !alive[w as usize] && nd < dist[w as usize] {
                dist[w as usize] = nd;
                heap.push(Reverse((Key(nd), w)));
            }
        }
        for &f in surf.faces_of_vertex(v) {
            let t = surf.faces[f as usize];
            for (k, &c) in t.iter().enumerate() {
                if alive[c as usize] {
                    continue;
                }
                for st in stencils[f as usize * 3 + k].iter().flatten() {
                    if (st.p != v && st.q != v) || !alive[st.p as usize] || !alive[st.q as usize] {
                        continue;
                    }
                    if let Some(nd) = solve(st, dist[st.p as usize], dist[st.q as usize]) {
                        if nd < dist[c as usize] {
                            dist[c as usize] = nd;
                            heap.push(Reverse((Key(nd), c)));
                        }
                    }
                }
            }
        }
    }
    Ok(dist)
}

/// The planar-wavefront update: the value at the origin for a plane wave taking the values `dp`,
/// `dq` at the stencil's corners, if the wave arrives from inside the stencil's angle.
fn solve(st: &Stencil, dp: f64, dq: f64) -> Option<f64> {
    let (g00, g01, g11) = st.ginv;
    // |n|² = (d − c·1)ᵀ G⁻¹ (d − c·1) = 1, a quadratic in the value c at the origin.
    let a = g00 + 2.0 * g01 + g11;
    let b = g00 * dp + g01 * (dp + dq) + g11 * dq;
    let cc = g00 * dp * dp + 2.0 * g01 * dp * dq + g11 * dq * dq - 1.0;
    let disc = b * b - a * cc;
    if disc < 0.0 || a <= 0.0 {
        return None;
    }
    let c = (b + disc.sqrt()) / a;
    // Upwind direction −n = Eᵀ G⁻¹ (c·1 − d) must lie in the cone of the two corners.
    let (rp, rq) = (c - dp, c - dq);
    let alpha = g00 * rp + g01 * rq;
    let beta = g01 * rp + g11 * rq;
    (alpha >= 0.0 && beta >= 0.0 && c >= dp.max(dq)).then_some(c)
}

fn stencil(p: u32, q: u32, pp: (f64, f64), qq: (f64, f64)) -> Option<Stencil> {
    let (a, b, d) =
        (pp.0 * pp.0 + pp.1 * pp.1, pp.0 * qq.0 + pp.1 * qq.1, qq.0 * qq.0 + qq.1 * qq.1);
    let det = a * d - b * b;
    (det > 0.0).then(|| Stencil { p, q, ginv: (d / det, -b / det, a / det) })
}

/// The stencils of corner `k` of face `f`: the face itself when the angle there is not obtuse,
/// otherwise two virtual triangles through an unfolded vertex.
fn corner_stencils(surf: &Surface, f: u32, k: usize) -> [Option<Stencil>; 2] {
    let t = surf.faces[f as usize];
    let fe = surf.face_edges[f as usize];
    let (pa, pb) = (t[(k + 1) % 3], t[(k + 2) % 3]);
    let la = surf.edge_len[fe[(k + 2) % 3] as usize]; // |c pa|: the edge opposite pb
    let lb = surf.edge_len[fe[(k + 1) % 3] as usize]; // |c pb|
    let lab = surf.edge_len[fe[k] as usize];
    let cos = (la * la + lb * lb - lab * lab) / (2.0 * la * lb);
    let sin = (1.0 - cos * cos).max(0.0).sqrt();
    let a2 = (la, 0.0);
    let b2 = (lb * cos, lb * sin);
    if cos >= 0.0 {
        return [stencil(pa, pb, a2, b2), None];
    }
    // Unfold across the edge opposite c, keeping `p` on the side of a and `q` on the side of b.
    let dot = |x: (f64, f64), y: (f64, f64)| x.0 * y.0 + x.1 * y.1;
    let (mut p, mut q, mut p2, mut q2) = (pa, pb, a2, b2);
    let (mut edge, mut face) = (fe[k], f);
    for _ in 0..MAX_UNFOLD {
        let Some(&g) = surf.faces_of_edge(edge).iter().find(|&&g| g != face) else { break };
        if surf.faces_of_edge(edge).len() != 2 {
            break;
        }
        let kg = surf.slot(g, edge);
        let r = surf.faces[g as usize][kg];
        let fg = surf.face_edges[g as usize];
        let e_pr = fg.iter().copied().find(|&e| {
            let [x, y] = surf.edge_vertices[e as usize];
            (x == p && y == r) || (x == r && y == p)
        });
        let e_qr = fg.iter().copied().find(|&e| {
            let [x, y] = surf.edge_vertices[e as usize];
            (x == q && y == r) || (x == r && y == q)
        });
        let (Some(e_pr), Some(e_qr)) = (e_pr, e_qr) else { break };
        let r2 = apex(p2, q2, surf.edge_len[e_pr as usize], surf.edge_len[e_qr as usize]);
        if dot(r2, a2) >= 0.0 && dot(r2, b2) >= 0.0 {
            return [stencil(pa, r, a2, r2), stencil(r, pb, r2, b2)];
        }
        if dot(r2, a2) < 0.0 {
            // r lies beyond the section on b's side: the section is between p and r.
            (q, q2, edge) = (r, r2, e_pr);
        } else {
            (p, p2, edge) = (r, r2, e_qr);
        }
        face = g;
    }
    [stencil(pa, pb, a2, b2), None]
}

/// The apex of the triangle on edge `p → q` with sides `lp` (to p) and `lq` (to q), on the side
/// away from the origin.
fn apex(p: (f64, f64), q: (f64, f64), lp: f64, lq: f64) -> (f64, f64) {
    let d = (q.0 - p.0, q.1 - p.1);
    let l = d.0.hypot(d.1);
    let (ux, uy) = (d.0 / l, d.1 / l);
    let x = (l * l + lp * lp - lq * lq) / (2.0 * l);
    let y = (lp * lp - x * x).max(0.0).sqrt();
    // Normal pointing away from the origin (the side of the current triangle's corner c).
    let (mut nx, mut ny) = (-uy, ux);
    if nx * (-p.0) + ny * (-p.1) > 0.0 {
        nx = -nx;
        ny = -ny;
    }
    (p.0 + x * ux + y * nx, p.1 + x * uy + y * ny)
}
