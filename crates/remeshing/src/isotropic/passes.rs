//! The five passes of one remeshing iteration.

use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_mesh_core::spatial::MeshBvh;
use rayon::prelude::*;

use crate::editable::{EditMesh, NONE};
use crate::error::Result;

/// Buffers reused across iterations (no allocation per pass once grown).
#[derive(Default)]
pub(crate) struct Work {
    moved: Vec<Point3<f64>>,
    live: Vec<u32>,
}

/// Sweeps over the edges of a split pass (PMP's bound): enough to take edges 1000× longer than
/// the target down to it, and a stop for inputs where halving never makes edges short.
const SPLIT_SWEEPS: usize = 10;

/// Splits the edges longer than `hi` at their midpoints: sweeps over the edges that exist at
/// the start of each sweep, each split once per sweep, until a sweep splits nothing, after
/// [`SPLIT_SWEEPS`] sweeps, or once the mesh has `max_edges` edge slots. Returns the number
/// of splits.
///
/// Why sweeps and not "split until short": splitting in index order rather than longest edge
/// first can cut a sliver's short edge again and again, so the count of triangles grows with
/// how thin they are, not with the area; on a hole patch of a 512-edge loop that ran out of
/// memory. The cap bounds the work whatever the shapes; the flips between passes repair them.
pub(crate) fn split_long_edges(mesh: &mut EditMesh, hi: f64, max_edges: usize) -> usize {
    split_edges(mesh, hi, true, max_edges, SPLIT_SWEEPS)
}

/// One sweep of [`split_long_edges`] over the edges that are not locked (a hole patch's
/// interior): the patch's refinement flips and relaxes between sweeps, which keeps the splits
/// from cutting slivers.
pub(crate) fn split_unlocked_edges(mesh: &mut EditMesh, hi: f64, max_edges: usize) -> usize {
    split_edges(mesh, hi, false, max_edges, 1)
}

fn split_edges(
    mesh: &mut EditMesh,
    hi: f64,
    locked_too: bool,
    max_edges: usize,
    sweeps: usize,
) -> usize {
    let hi2 = hi * hi;
    let mut splits = 0;
    for _ in 0..sweeps {
        let before = splits;
        let n = mesh.n_edge_slots() as u32;
        for e in 0..n {
            if mesh.n_edge_slots() >= max_edges {
                return splits;
            }
            if mesh.edge_alive(e)
                && (locked_too || !mesh.is_locked(e))
                && mesh.length_squared(e) > hi2
            {
                let h = 2 * e;
                let (a, b) = (mesh.pos[mesh.from(h) as usize], mesh.pos[mesh.to(h) as usize]);
                mesh.split(e, Point3::from((a.coords + b.coords) * 0.5));
                splits += 1;
            }
        }
        if splits == before {
            break;
        }
    }
    splits
}

/// May vertex `v` move along `h` (one of its edges)? Free vertices (no locked edge) may; a
/// vertex on a feature line (exactly two locked edges) only along that line; the ends of a
/// lone locked edge along it; corners and the ends of longer creases never.
///
/// Why lone edges: on a scanned surface the dihedral threshold also marks noise, single edges
/// at the input's resolution with both ends "corners". Pinned, they kept input-sized edges
/// inside a mesh of the target size and made slivers (armadillo at 1% of the diagonal: 4,406
/// locked edges, 3% of the output triangles under 10°). A lone locked edge shorter than the
/// target cannot be a feature at that size; collapsing it to its midpoint frees its vertex.
/// Longer fragments shrink to lone edges as their interior vertices collapse along them.
fn movable_along(mesh: &EditMesh, v: u32, h: u32) -> bool {
    match mesh.locked_valence(v) {
        0 => true,
        1 => {
            let other = if mesh.from(h) == v { mesh.to(h) } else { mesh.from(h) };
            mesh.is_locked(h >> 1) && mesh.locked_valence(other) == 1
        }
        2 => mesh.is_locked(h >> 1),
        _ => false,
    }
}

/// Where collapsing `h` (its tail into its head) puts the merged vertex: the edge's midpoint,
/// as in Botsch & Kobbelt, when both ends may move along it; the head when only the tail may;
/// `None` when the tail is pinned. Midpoints matter: collapsing into an endpoint of an edge of
/// length 4/5·L in a regular region creates edges of 8/5·L, above the 4/3·L bound, so such
/// collapses would all be refused and the mesh would stay at 4/5 of the target length.
fn collapse_point(mesh: &EditMesh, h: u32) -> Option<Point3<f64>> {
    if !movable_along(mesh, mesh.from(h), h) {
        return None;
    }
    let (a, b) = (mesh.pos[mesh.from(h) as usize], mesh.pos[mesh.to(h) as usize]);
    Some(if movable_along(mesh, mesh.to(h), h) {
        Point3::from((a.coords + b.coords) * 0.5)
    } else {
        b
    })
}

/// Would merging both ends of `h` at `p` keep every edge at most `hi` long and every remaining
/// face around them unflipped and far from degenerate?
fn collapse_keeps_shape(mesh: &EditMesh, h: u32, p: Point3<f64>, hi2: f64) -> bool {
    let (v0, v1) = (mesh.from(h), mesh.to(h));
    for (v, other) in [(v0, v1), (v1, v0)] {
        for g in mesh.ring(v) {
            let w = mesh.to(g);
            if w == other {
                continue;
            }
            if (mesh.pos[w as usize] - p).norm_squared() > hi2 {
                return false;
            }
            // The face of g (v → w → x) unless it contains the edge (it disappears).
            if mesh.is_boundary_he(g) {
                continue;
            }
            let x = mesh.to(mesh.next(g));
            if x == other {
                continue;
            }
            let (pw, px) = (mesh.pos[w as usize], mesh.pos[x as usize]);
            let before = mesh.face_normal_of(g);
            let after = (pw - p).cross(&(px - p));
            // Reject flips and near-degenerate results (the cosine between old and new normal).
            if after.norm() == 0.0 || before.dot(&after) <= 0.2 * before.norm() * after.norm() {
                return false;
            }
        }
    }
    true
}

/// Collapses every edge shorter than `lo` (see [`collapse_point`]) when the topology, the
/// feature rules and the shape checks allow.
pub(crate) fn collapse_short_edges(mesh: &mut EditMesh, lo: f64, hi: f64) {
    let (lo2, hi2) = (lo * lo, hi * hi);
    for e in 0..mesh.n_edge_slots() as u32 {
        if !mesh.edge_alive(e) || mesh.length_squared(e) >= lo2 {
            continue;
        }
        for h in [2 * e, 2 * e + 1] {
            let Some(p) = collapse_point(mesh, h) else { continue };
            if collapse_keeps_shape(mesh, h, p, hi2) && mesh.can_collapse(h) {
                let head = mesh.to(h);
                mesh.collapse(h);
                mesh.pos[head as usize] = p;
                break;
            }
        }
    }
}

fn target_valence(mesh: &EditMesh, v: u32) -> i32 {
    if mesh.is_boundary_vertex(v) { 4 } else { 6 }
}

/// Flips every edge whose flip brings its four vertices' valences closer to their targets and
/// keeps the two faces' orientation.
pub(crate) fn equalize_valences(mesh: &mut EditMesh) {
    for e in 0..mesh.n_edge_slots() as u32 {
        if !mesh.edge_alive(e) || !mesh.can_flip(e) {
            continue;
        }
        let (h, o) = (2 * e, 2 * e + 1);
        let (a, b) = (mesh.from(h), mesh.to(h));
        let (c, d) = (mesh.to(mesh.next(h)), mesh.to(mesh.next(o)));
        let dev = |v: u32, delta: i32| {
            let x = mesh.valence(v) as i32 + delta - target_valence(mesh, v);
            x * x
        };
        let before = dev(a, 0) + dev(b, 0) + dev(c, 0) + dev(d, 0);
        let after = dev(a, -1) + dev(b, -1) + dev(c, 1) + dev(d, 1);
        if after >= before {
            continue;
        }
        // New faces (d, c, a) and (c, d, b) must face the way the old pair did.
        let p = |v: u32| mesh.pos[v as usize];
        let n_old = mesh.face_normal_of(h) + mesh.face_normal_of(o);
        let n1 = (p(c) - p(d)).cross(&(p(a) - p(d)));
        let n2 = (p(d) - p(c)).cross(&(p(b) - p(c)));
        if n1.dot(&n_old) > 0.0 && n2.dot(&n_old) > 0.0 && n1.dot(&n2) > 0.0 {
            mesh.flip(e);
        }
    }
}

/// The area-weighted centroid of the faces around `v` and the area-weighted normal.
fn centroid_and_normal(mesh: &EditMesh, v: u32) -> (Vector3<f64>, Vector3<f64>) {
    let mut c = Vector3::zeros();
    let mut n = Vector3::zeros();
    let mut w = 0.0;
    for g in mesh.ring(v) {
        if mesh.is_boundary_he(g) {
            continue;
        }
        let [a, b, x] = mesh.face_vertices_of(g).map(|u| mesh.pos[u as usize].coords);
        let cross = (b - a).cross(&(x - a));
        let area = cross.norm();
        c += area * (a + b + x) / 3.0;
        n += cross;
        w += area;
    }
    (if w > 0.0 { c / w } else { mesh.pos[v as usize].coords }, n)
}

/// Where vertex `v` moves: free vertices by the tangential part of the area-weighted Laplacian;
/// feature-line vertices along the line towards the midpoint of their two line neighbours;
/// corners nowhere.
fn relaxed(mesh: &EditMesh, v: u32, slide: bool) -> Point3<f64> {
    let p = mesh.pos[v as usize];
    let mut line = [NONE; 2];
    let mut k = 0;
    for g in mesh.ring(v) {
        if mesh.is_locked(g >> 1) {
            if k < 2 {
                line[k] = mesh.to(g);
            }
            k += 1;
        }
    }
    match k {
        0 => {
            let (c, n) = centroid_and_normal(mesh, v);
            let d = c - p.coords;
            let nn = n.norm_squared();
            if nn > 0.0 { p + (d - n * (n.dot(&d) / nn)) } else { p }
        }
        2 if slide => {
            let (q0, q1) = (mesh.pos[line[0] as usize], mesh.pos[line[1] as usize]);
            let t = q1 - q0;
            let tt = t.norm_squared();
            if tt == 0.0 {
                return p;
            }
            let d = Point3::from((q0.coords + q1.coords) * 0.5) - p;
            p + t * (t.dot(&d) / tt)
        }
        _ => p,
    }
}

/// One Jacobi step of tangential relaxation (every vertex reads the old positions, so the
/// parallel result does not depend on the schedule).
pub(crate) fn tangential_relaxation(mesh: &mut EditMesh, work: &mut Work) {
    relax(mesh, work, true);
}

/// [`tangential_relaxation`] of the vertices on no locked edge only (a hole patch's interior).
pub(crate) fn relax_free_vertices(mesh: &mut EditMesh, work: &mut Work) {
    relax(mesh, work, false);
}

fn relax(mesh: &mut EditMesh, work: &mut Work, slide: bool) {
    live_vertices(mesh, &mut work.live);
    let m: &EditMesh = mesh;
    work.live.par_iter().map(|&v| relaxed(m, v, slide)).collect_into_vec(&mut work.moved);
    for (&v, p) in work.live.iter().zip(&work.moved) {
        mesh.pos[v as usize] = *p;
    }
}

/// Moves every live vertex to its closest point on the input surface.
pub(crate) fn project(mesh: &mut EditMesh, reference: &MeshBvh, work: &mut Work) -> Result<()> {
    live_vertices(mesh, &mut work.live);
    work.moved.clear();
    work.moved.extend(work.live.iter().map(|&v| mesh.pos[v as usize]));
    let closest = reference.closest_points(&work.moved, None)?;
    for (&v, c) in work.live.iter().zip(&closest) {
        if let Some(c) = c {
            mesh.pos[v as usize] = c.point;
        }
    }
    Ok(())
}

fn live_vertices(mesh: &EditMesh, out: &mut Vec<u32>) {
    out.clear();
    out.extend((0..mesh.n_vertex_slots() as u32).filter(|&v| mesh.vertex_alive(v)));
}

#[cfg(test)]
mod tests {
    use meridian_mesh_core::shapes;

    use super::*;

    fn locked_edges(m: &EditMesh) -> usize {
        (0..m.n_edge_slots() as u32).filter(|&e| m.edge_alive(e) && m.is_locked(e)).count()
    }

    #[test]
    fn a_lone_locked_edge_collapses_and_a_two_edge_crease_keeps_its_ends() {
        let s = shapes::icosphere(3).unwrap();
        // Every edge is shorter than 0.2: a collapse pass at lo = 1 tries them all.
        let (lo, hi) = (1.0, 10.0);
        let mut lone = EditMesh::new(&s, |e| e == 0).unwrap();
        assert_eq!(locked_edges(&lone), 1);
        collapse_short_edges(&mut lone, lo, hi);
        assert_eq!(locked_edges(&lone), 0, "the lone locked edge stayed");

        let ends = s.edges().vertices();
        let [a, b] = ends[0];
        let e1 = (1..ends.len())
            .find(|&e| ends[e].contains(&b) && !ends[e].contains(&a))
            .expect("b has other edges");
        let c = if ends[e1][0] == b { ends[e1][1] } else { ends[e1][0] };
        // Shorter than lo: each of its edges (about 0.17), not the two together.
        let crease_lo = 0.2;
        let mut crease = EditMesh::new(&s, |e| e == 0 || e == e1).unwrap();
        let (pa, pc) = (crease.pos[a as usize], crease.pos[c as usize]);
        collapse_short_edges(&mut crease, crease_lo, hi);
        assert!(crease.vertex_alive(a) && crease.vertex_alive(c), "a crease end was removed");
        assert_eq!((crease.pos[a as usize], crease.pos[c as usize]), (pa, pc), "an end moved");
        // The interior vertex went into an end: one locked edge from a to c is left.
        assert_eq!(locked_edges(&crease), 1);
    }
}
