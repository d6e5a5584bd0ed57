//! Edge- and vertex-manifold checks.

use rayon::prelude::*;

use super::union_find::UnionFind;
use super::vertex_faces::VertexFaces;
use crate::edges::Edges;

/// Edges with more than two incident faces, in increasing edge order.
pub fn non_manifold_edges(edges: &Edges) -> Vec<u32> {
    edges.non_manifold().map(|e| e as u32).collect()
}

/// Number of fans around vertex `v`: groups of its incident faces that are connected through
/// edges containing `v`. A manifold vertex has one (0 when unreferenced).
///
/// `scratch` is reused between calls to avoid allocating per vertex.
fn fan_count(
    v: usize,
    edges: &Edges,
    vf: &VertexFaces,
    scratch: &mut (Vec<(u32, u32)>, UnionFind),
) -> usize {
    let corners = vf.corners_of(v);
    let (pairs, uf) = scratch;
    pairs.clear();
    for (i, &c) in corners.iter().enumerate() {
        let (f, k) = (c as usize / 3, c as usize % 3);
        let fe = edges.face_edges()[f];
        // The two edges of face f that contain corner k are those opposite the other corners.
        pairs.push((fe[(k + 1) % 3], i as u32));
        pairs.push((fe[(k + 2) % 3], i as u32));
    }
    pairs.sort_unstable();
    uf.reset(corners.len());
    let mut fans = corners.len();
    for w in pairs.windows(2) {
        if w[0].0 == w[1].0 && uf.union(w[0].1, w[1].1) {
            fans -= 1;
        }
    }
    fans
}

/// Vertices whose incident faces form more than one fan (pinched, "bow-tie" vertices), in
/// increasing order.
///
/// Faces around a vertex are grouped through shared edges at the vertex; an edge with more than
/// two faces joins all of them, so the vertices of a non-manifold edge are not reported here
/// unless they are also pinched (the edge itself is reported by [`non_manifold_edges`]).
/// Unreferenced vertices are not reported.
pub fn non_manifold_vertices(edges: &Edges, vf: &VertexFaces) -> Vec<u32> {
    (0..vf.n_vertices())
        .into_par_iter()
        .map_init(
            || (Vec::new(), UnionFind::new(0)),
            |scratch, v| (fan_count(v, edges, vf, scratch) > 1).then_some(v as u32),
        )
        .flatten_iter()
        .collect()
}

/// Components (labels from `face_component`) that have more than one fan at vertex `v`: the
/// components that `v` pinches on their own, as opposed to a vertex merely shared by two
/// components (which leaves each of them manifold).
pub(crate) fn pinched_components(
    v: usize,
    edges: &Edges,
    vf: &VertexFaces,
    face_component: &[u32],
) -> Vec<u32> {
    let mut scratch = (Vec::new(), UnionFind::new(0));
    fan_count(v, edges, vf, &mut scratch);
    let uf = &mut scratch.1;
    let mut fans: Vec<(u32, u32)> = vf
        .corners_of(v)
        .iter()
        .enumerate()
        .map(|(i, &c)| (face_component[c as usize / 3], uf.find(i as u32)))
        .collect();
    fans.sort_unstable();
    fans.dedup();
    let mut out: Vec<u32> = fans.windows(2).filter(|w| w[0].0 == w[1].0).map(|w| w[0].0).collect();
    out.dedup();
    out
}
