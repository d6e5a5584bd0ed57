//! The input checks of [`crate::check`] in one cheap pass over the edges, for valid input.
//!
//! The maps need only a few facts: every edge has one or two faces traversing it in opposite
//! directions, every vertex is referenced and has a single fan of faces, every component has a
//! boundary. The full [`meridian_mesh_core::topology::Topology`] computes far more (orientation
//! propagation, duplicate faces, genus, ...) and was about a tenth of a harmonic map's time on
//! a 90k-face cap. Here those facts are checked locally from [`TriMesh::edges`] (which the
//! weights need anyway), and the boundary loops and components are built as the topology builds
//! them, so the result is the same. Anything unusual returns `None`: the caller then runs the
//! full checks, which name the defect with the same error as before.

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::topology::UnionFind;
use rayon::prelude::*;

/// The boundary loops of every component (loop order of the topology's boundary loops) and
/// every vertex's component (numbered by first face, as the topology numbers them).
pub(crate) struct QuickPatches {
    /// Per component, in component order: its loops (vertex lists), in the topology's order.
    pub loops: Vec<Vec<Vec<u32>>>,
    /// Component of every vertex.
    pub vertex_component: Vec<u32>,
}

/// The global corner index `3f + k` of `(face, corner)` as [`meridian_mesh_core::Edges`] gives it.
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

/// The loops and components when the mesh is a set of oriented manifold surfaces with
/// boundary, no unreferenced vertex and no vertex on two boundary arcs; `None` otherwise.
pub(crate) fn quick_patches(mesh: &TriMesh) -> Option<QuickPatches> {
    let n = mesh.n_vertices();
    let edges = mesh.edges();
    let faces = mesh.faces();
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
    // One fan per vertex: rotating from one corner reaches all of the vertex's corners (from
    // the entering boundary edge to the leaving one, or round to the start).
    let single_fan = (0..n).into_par_iter().all(|v| {
        let deg = degree[v] as usize;
        match n_boundary[v] {
            _ if deg == 0 => false,
            0 => walk_fan(&opp, a_corner[v] as usize, deg) == Some((deg, false)),
            2 if into[v] != u32::MAX => walk_fan(&opp, into[v] as usize, deg) == Some((deg, true)),
            _ => false,
        }
    });
    if !single_fan {
        return None;
    }
    // Manifold vertices: vertex-connected is face-connected. Components are numbered by their
    // first face.
    let mut uf = UnionFind::new(n);
    for &[a, b] in edges.vertices() {
        uf.union(a, b);
    }
    let mut label = vec![u32::MAX; n];
    let mut n_comp = 0u32;
    for t in faces {
        let r = uf.find(t[0]) as usize;
        if label[r] == u32::MAX {
            label[r] = n_comp;
            n_comp += 1;
        }
    }
    let vertex_component: Vec<u32> = (0..n as u32).map(|v| label[uf.find(v) as usize]).collect();
    // Loops from the lowest-numbered unused boundary edge, along the outgoing edges.
    let mut loops = vec![Vec::new(); n_comp as usize];
    let mut used = vec![false; n];
    for e in edges.boundary() {
        let c = corner_id(edges.first_corner(e));
        let v0 = faces[c / 3][(c + 1) % 3];
        if used[v0 as usize] {
            continue;
        }
        let mut lp = Vec::new();
        let mut v = v0;
        loop {
            used[v as usize] = true;
            lp.push(v);
            let [p, q] = edges.vertices()[out[v as usize] as usize];
            v = if p == v { q } else { p };
            if v == v0 {
                break;
            }
            // Every boundary vertex has one edge in and one out, so the walk closes at `v0`.
            if used[v as usize] {
                return None;
            }
        }
        loops[vertex_component[v0 as usize] as usize].push(lp);
    }
    if loops.iter().any(Vec::is_empty) {
        return None;
    }
    Some(QuickPatches { loops, vertex_component })
}

#[cfg(test)]
mod tests {
    use meridian_mesh_core::{TriMesh, shapes};

    use crate::check::{full_patches, patches_and_components};

    /// The cheap checks and the full topology give the same loops, components and errors.
    fn agree(mesh: &TriMesh) -> bool {
        let fast = super::quick_patches(mesh).is_some();
        let full = full_patches(mesh);
        let ours = patches_and_components(mesh);
        match (&ours, &full) {
            (Ok((a, ca)), Ok((b, cb))) => {
                let (la, lb): (Vec<_>, Vec<_>) = (
                    a.iter().map(|p| p.boundary.clone()).collect(),
                    b.iter().map(|p| p.boundary.clone()).collect(),
                );
                assert_eq!((la, ca), (lb, cb));
            }
            (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string()),
            _ => panic!("cheap checks {:?} vs full {:?}", ours.is_ok(), full.is_ok()),
        }
        fast
    }

    fn join(a: &TriMesh, b: &TriMesh) -> TriMesh {
        let nv = a.n_vertices() as u32;
        let mut positions = a.positions().to_vec();
        positions.extend(b.positions().iter().map(|p| p + nalgebra::Vector3::new(3.0, 0.0, 0.0)));
        let mut faces = a.faces().to_vec();
        faces.extend(b.faces().iter().map(|f| [f[0] + nv, f[1] + nv, f[2] + nv]));
        TriMesh::new(positions, faces).unwrap()
    }

    fn with_faces(m: &TriMesh, faces: Vec<[u32; 3]>) -> TriMesh {
        TriMesh::new(m.positions().to_vec(), faces).unwrap()
    }

    #[test]
    fn valid_inputs_take_the_cheap_path_with_the_same_result() {
        let disk = shapes::disk(1.0, 5, 20).unwrap();
        let grid = shapes::grid(7, 5).unwrap();
        // Shuffled vertex numbers: loops start elsewhere and buckets are unsorted.
        let n = disk.n_vertices() as u32;
        let relabel = |v: u32| (v * 37 + 11) % n;
        let mut pos = disk.positions().to_vec();
        for v in 0..n {
            pos[relabel(v) as usize] = disk.positions()[v as usize];
        }
        let shuffled = TriMesh::new(
            pos,
            disk.faces().iter().map(|t| [relabel(t[0]), relabel(t[1]), relabel(t[2])]).collect(),
        )
        .unwrap();
        // An annulus (the cylinder's two open ends), a pair of pants (three loops), two
        // components in either order, a single triangle.
        let cylinder = shapes::cylinder(1.0, 2.0, 16, 4).unwrap();
        let pants = shapes::pants(16, 4, 0.5).unwrap();
        let tri = TriMesh::new(
            vec![
                nalgebra::Point3::new(0.0, 0.0, 0.0),
                nalgebra::Point3::new(1.0, 0.0, 0.0),
                nalgebra::Point3::new(0.0, 1.0, 0.0),
            ],
            vec![[0, 1, 2]],
        )
        .unwrap();
        for m in [disk.clone(), grid.clone(), shuffled, cylinder, pants, tri] {
            assert!(agree(&m));
        }
        assert!(agree(&join(&disk, &grid)));
        assert!(agree(&join(&grid, &disk)));
    }

    #[test]
    fn defects_fall_back_to_the_full_checks() {
        let disk = shapes::disk(1.0, 4, 16).unwrap();
        let f = disk.faces().to_vec();
        // Closed.
        assert!(!agree(&shapes::icosphere(1).unwrap()));
        // One face flipped: inconsistent orientation.
        let mut flipped = f.clone();
        flipped[5] = [flipped[5][0], flipped[5][2], flipped[5][1]];
        assert!(!agree(&with_faces(&disk, flipped)));
        // A third face on an interior edge (vertex 0 is the centre, vertex 1 on the first ring).
        let mut fin = f.clone();
        let apex = disk.faces().iter().flatten().copied().max().unwrap();
        fin.push([0, 1, apex]);
        assert!(!agree(&with_faces(&disk, fin)));
        // An unreferenced vertex: the centre's fan removed (the disk becomes an annulus).
        let holed: Vec<_> = f.iter().copied().filter(|t| !t.contains(&0)).collect();
        assert!(!agree(&with_faces(&disk, holed)));
        // Two disks sharing one boundary vertex (a bow tie).
        let two = join(&disk, &disk);
        let nv = disk.n_vertices() as u32;
        let b0 = disk.topology().boundary_loops()[0].vertices[0];
        let glued: Vec<_> =
            two.faces().iter().map(|t| t.map(|v| if v == b0 + nv { b0 } else { v })).collect();
        let mut positions = two.positions().to_vec();
        // Keep vertex `b0 + nv` referenced by a tiny extra triangle so no vertex is unreferenced.
        positions.push(nalgebra::Point3::new(9.0, 9.0, 0.0));
        positions.push(nalgebra::Point3::new(9.5, 9.0, 0.0));
        let extra = positions.len() as u32;
        let mut faces = glued;
        faces.push([b0 + nv, extra - 2, extra - 1]);
        assert!(!agree(&TriMesh::new(positions, faces).unwrap()));
        // Two closed fans at one interior vertex: two disks glued at their centres.
        let centres: Vec<_> =
            two.faces().iter().map(|t| t.map(|v| if v == nv { 0 } else { v })).collect();
        let mut positions = two.positions().to_vec();
        positions.push(nalgebra::Point3::new(9.0, 9.0, 0.0));
        positions.push(nalgebra::Point3::new(9.5, 9.0, 0.0));
        let extra = positions.len() as u32;
        let mut faces = centres;
        faces.push([nv, extra - 2, extra - 1]);
        assert!(!agree(&TriMesh::new(positions, faces).unwrap()));
    }
}
