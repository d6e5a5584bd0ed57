//! The topology of a consistently oriented manifold mesh in one cheap pass over its edges.
//!
//! Most meshes that reach an algorithm are oriented manifolds (with or without boundary), and
//! for them most of [`Topology`]'s work is confirming the absence of defects: orientation
//! propagation, the vertex–face incidence for fans and components, a sort for duplicate faces.
//! Here the same facts are checked locally from [`Edges`] alone, which every caller has built
//! already: every edge has one face, or two running it in opposite directions; every referenced
//! vertex has a single fan of faces (rotating across twin corners from one corner reaches all of
//! them); boundary vertices have one boundary edge in and one out. Under those conditions
//! vertex-connected is face-connected, patches are components, and the only duplicate faces
//! are two-face closed components. Anything else returns `None` and the general build runs,
//! so the result is always the same [`Topology`] (the tests compare both on every fixture).

use rayon::prelude::*;

use super::boundary::BoundaryLoop;
use super::components::Components;
use super::orientation::Orientation;
use super::summary::{ComponentTopology, Topology};
use super::union_find::UnionFind;
use crate::edges::Edges;

/// The global corner index `3f + k` of `(face, corner)` as [`Edges`] gives it.
fn corner_id((f, k): (usize, usize)) -> usize {
    3 * f + k
}

/// The number of corners of one vertex reached from corner `c0` by rotating across the edge
/// leaving the vertex (`opp` the twin corners), until a boundary (`true`) or `c0` again
/// (`false`); `None` past `limit`.
fn walk_fan(opp: &[u32], c0: usize, limit: usize) -> Option<(usize, bool)> {
    let (mut c, mut count) = (c0, 1usize);
    loop {
        // Corner k of v: the edge v → t[k + 1] is the one opposite corner k + 2. Its twin is
        // opposite corner j of the next face, which runs it t[j + 1] → t[j + 2] = v (consistent
        // orientation), so v is that face's corner j + 2.
        let (f, k) = (c / 3, c % 3);
        let o = opp[3 * f + (k + 2) % 3];
        if o == u32::MAX {
            return Some((count, true));
        }
        let (g, j) = (o as usize / 3, o as usize % 3);
        c = 3 * g + (j + 2) % 3;
        if c == c0 {
            return Some((count, false));
        }
        count += 1;
        if count > limit {
            return None;
        }
    }
}

/// The topology when the mesh is a set of consistently oriented manifold surfaces (unreferenced
/// vertices allowed); `None` otherwise.
pub(crate) fn oriented_manifold(
    faces: &[[u32; 3]],
    edges: &Edges,
    n_vertices: usize,
) -> Option<Topology> {
    let n = n_vertices;
    // Twin corners (the corner opposite the same edge in the other face; `u32::MAX` on the
    // boundary), and boundary edges directed as their face runs them: `out[v]` leaves `v`,
    // `into[v]` is the corner of `v` in the face of the edge entering it.
    let mut opp = vec![u32::MAX; 3 * faces.len()];
    let mut out = vec![u32::MAX; n];
    let mut into = vec![u32::MAX; n];
    let mut n_boundary = vec![0u8; n];
    for e in 0..edges.len() {
        let mut corners = edges.corners_of(e).map(corner_id);
        match (corners.len(), corners.next(), corners.next()) {
            (1, Some(c), _) => {
                let t = faces[c / 3];
                let (a, b) = (t[(c + 1) % 3] as usize, t[(c + 2) % 3] as usize);
                if out[a] != u32::MAX || into[b] != u32::MAX {
                    return None;
                }
                out[a] = e as u32;
                into[b] = (3 * (c / 3) + (c + 2) % 3) as u32;
                n_boundary[a] = n_boundary[a].saturating_add(1);
                n_boundary[b] = n_boundary[b].saturating_add(1);
            }
            (2, Some(c), Some(d)) => {
                // Consistent orientation: the two faces run the edge in opposite directions.
                if faces[c / 3][(c + 1) % 3] == faces[d / 3][(d + 1) % 3] {
                    return None;
                }
                opp[c] = d as u32;
                opp[d] = c as u32;
            }
            _ => return None,
        }
    }
    let mut degree = vec![0u32; n];
    let mut a_corner = vec![u32::MAX; n];
    for (f, t) in faces.iter().enumerate() {
        for (k, &v) in t.iter().enumerate() {
            degree[v as usize] += 1;
            a_corner[v as usize] = (3 * f + k) as u32;
        }
    }
    // One fan per referenced vertex: rotating from one corner reaches all of the vertex's
    // corners (from the entering boundary edge to the leaving one, or round to the start).
    let single_fan = (0..n).into_par_iter().all(|v| {
        let deg = degree[v] as usize;
        match n_boundary[v] {
            _ if deg == 0 => true,
            0 => walk_fan(&opp, a_corner[v] as usize, deg) == Some((deg, false)),
            2 if into[v] != u32::MAX => walk_fan(&opp, into[v] as usize, deg) == Some((deg, true)),
            _ => false,
        }
    });
    if !single_fan {
        return None;
    }
    // Manifold vertices: vertex-connected is face-connected. Components are numbered by their
    // first face, as the general build numbers them.
    let mut uf = UnionFind::new(n);
    for &[a, b] in edges.vertices() {
        uf.union(a, b);
    }
    let mut label = vec![u32::MAX; n];
    let mut face_counts: Vec<usize> = Vec::new();
    let face_component: Vec<u32> = faces
        .iter()
        .map(|t| {
            let r = uf.find(t[0]) as usize;
            if label[r] == u32::MAX {
                label[r] = face_counts.len() as u32;
                face_counts.push(0);
            }
            face_counts[label[r] as usize] += 1;
            label[r]
        })
        .collect();
    let vertex_component: Vec<Option<u32>> =
        (0..n).map(|v| (degree[v] > 0).then(|| label[uf.find(v as u32) as usize])).collect();
    let unreferenced: Vec<u32> = (0..n as u32).filter(|&v| degree[v as usize] == 0).collect();
    // Loops from the lowest-numbered unused boundary edge, along the outgoing edges: the walk of
    // the general build, which has a single choice at every vertex here.
    let mut loops = Vec::new();
    let mut used = vec![false; n];
    for e in edges.boundary() {
        let c = corner_id(edges.first_corner(e));
        let v0 = faces[c / 3][(c + 1) % 3];
        if used[v0 as usize] {
            continue;
        }
        let (mut vertices, mut loop_edges) = (Vec::new(), Vec::new());
        let mut v = v0;
        loop {
            used[v as usize] = true;
            vertices.push(v);
            let e = out[v as usize];
            loop_edges.push(e);
            let [p, q] = edges.vertices()[e as usize];
            v = if p == v { q } else { p };
            if v == v0 {
                break;
            }
            // Every boundary vertex has one edge in and one out, so the walk closes at `v0`.
            if used[v as usize] {
                return None;
            }
        }
        loops.push(BoundaryLoop { vertices, edges: loop_edges, closed: true });
    }
    let nc = face_counts.len();
    let mut per: Vec<ComponentTopology> = face_counts
        .iter()
        .map(|&faces| ComponentTopology {
            faces,
            edges: 0,
            vertices: 0,
            boundary_loops: 0,
            euler_characteristic: 0,
            manifold: true,
            orientable: true,
            genus: None,
        })
        .collect();
    for e in 0..edges.len() {
        per[face_component[edges.faces_of(e)[0] as usize] as usize].edges += 1;
    }
    for c in vertex_component.iter().flatten() {
        per[*c as usize].vertices += 1;
    }
    for l in &loops {
        per[vertex_component[l.vertices[0] as usize].unwrap_or(0) as usize].boundary_loops += 1;
    }
    for c in &mut per {
        c.euler_characteristic = c.vertices as i64 - c.edges as i64 + c.faces as i64;
        let twice_g = 2 - c.euler_characteristic - c.boundary_loops as i64;
        c.genus = (twice_g >= 0 && twice_g % 2 == 0).then_some((twice_g / 2) as u32);
    }
    // Two faces on the same three vertices share all three edges, which then have no other
    // face: the pair is a closed two-face component.
    let mut first_of = vec![u32::MAX; nc];
    let mut duplicate_faces = Vec::new();
    for (f, &c) in face_component.iter().enumerate() {
        if face_counts[c as usize] != 2 {
            continue;
        }
        let g = first_of[c as usize];
        if g == u32::MAX {
            first_of[c as usize] = f as u32;
            continue;
        }
        let (mut a, mut b) = (faces[f], faces[g as usize]);
        a.sort_unstable();
        b.sort_unstable();
        if a == b {
            duplicate_faces.push([f as u32, g]);
        }
    }
    let orientation = Orientation::consistent(face_component.clone(), nc);
    Some(Topology::from_parts(
        n,
        edges.len(),
        faces.len(),
        Components::from_labels(face_component, vertex_component, face_counts),
        per,
        loops,
        unreferenced,
        duplicate_faces,
        orientation,
    ))
}
