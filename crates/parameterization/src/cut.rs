//! Cutting a mesh open along user-given edges (seams), so that a closed surface becomes a disk
//! the maps accept. Choosing the seams automatically is not done here.

use std::collections::HashMap;

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::topology::UnionFind;

use crate::error::{ParameterizationError, Result};

/// A mesh cut open along seams, with the input vertex each of its vertices copies.
#[derive(Clone, Debug)]
pub struct CutMesh {
    /// The cut mesh: same faces (same order), vertices on the seams duplicated.
    pub mesh: TriMesh,
    /// For each vertex of [`CutMesh::mesh`], the vertex of the input it copies. The first
    /// `n` entries are `0..n` (every input vertex keeps its index; copies are appended).
    pub original: Vec<u32>,
}

/// Cuts `mesh` along `seams` (undirected edges `[a, b]` of the mesh, in any order and
/// direction): around every vertex, the faces that stay connected through edges that are not
/// seams share one copy of the vertex, so each seam edge becomes two boundary edges. A seam
/// that is a simple path of edges on a closed genus-0 surface turns it into a disk (its ends are
/// not split); seams that close a loop split the surface in two.
///
/// ```
/// use meridian_parameterization::{cut_along, lscm, ParameterizationError};
/// let sphere = meridian_mesh_core::shapes::icosphere(1)?;
/// assert!(matches!(lscm(&sphere), Err(ParameterizationError::Closed { .. })));
/// // Two edges of one face meet at a vertex: a path of length 2.
/// let [a, b, c] = sphere.faces()[0];
/// let cut = cut_along(&sphere, &[[a, b], [b, c]])?;
/// assert_eq!(cut.mesh.n_vertices(), sphere.n_vertices() + 1);
/// let uv = lscm(&cut.mesh)?;
/// assert_eq!(uv.len(), cut.mesh.n_vertices());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`ParameterizationError::InvalidCut`] for an edge that is not an edge of the mesh, is given
/// twice, or is already a boundary edge; [`ParameterizationError::NotManifold`] for edges with
/// more than two faces; [`ParameterizationError::Mesh`] if the cut mesh cannot be built.
pub fn cut_along(mesh: &TriMesh, seams: &[[u32; 2]]) -> Result<CutMesh> {
    let edges = mesh.edges();
    let topo = mesh.topology();
    if !topo.non_manifold_edges().is_empty() {
        return Err(ParameterizationError::NotManifold {
            n_edges: topo.non_manifold_edges().len(),
            n_vertices: topo.non_manifold_vertices().len(),
        });
    }
    let index: HashMap<[u32; 2], usize> =
        edges.vertices().iter().enumerate().map(|(e, &[a, b])| ([a.min(b), a.max(b)], e)).collect();
    let mut is_seam = vec![false; edges.len()];
    for &[a, b] in seams {
        let Some(&e) = index.get(&[a.min(b), a.max(b)]) else {
            return Err(ParameterizationError::InvalidCut(format!("[{a}, {b}] is not an edge")));
        };
        if is_seam[e] || edges.valence(e) != 2 {
            return Err(ParameterizationError::InvalidCut(format!(
                "edge [{a}, {b}] is repeated or not interior"
            )));
        }
        is_seam[e] = true;
    }
    // Corners (face, slot) joined across every interior edge that is not a seam.
    let faces = mesh.faces();
    let mut classes = UnionFind::new(3 * faces.len());
    let corner = |f: u32, v: u32| {
        let s = faces[f as usize].iter().position(|&w| w == v).unwrap_or(0);
        3 * f + s as u32
    };
    for (e, &[a, b]) in edges.vertices().iter().enumerate() {
        if is_seam[e] || edges.valence(e) != 2 {
            continue;
        }
        let (f, g) = (edges.faces_of(e)[0], edges.faces_of(e)[1]);
        for v in [a, b] {
            classes.union(corner(f, v), corner(g, v));
        }
    }
    // One vertex per corner class; the first class met at a vertex keeps its index.
    let n = mesh.n_vertices();
    let mut original: Vec<u32> = (0..n as u32).collect();
    let mut class_vertex: HashMap<u32, u32> = HashMap::new();
    let mut used = vec![false; n];
    let mut new_faces = faces.to_vec();
    for (f, t) in faces.iter().enumerate() {
        for s in 0..3 {
            let root = classes.find((3 * f + s) as u32);
            let v = t[s];
            let id = *class_vertex.entry(root).or_insert_with(|| {
                if used[v as usize] {
                    original.push(v);
                    (original.len() - 1) as u32
                } else {
                    used[v as usize] = true;
                    v
                }
            });
            new_faces[f][s] = id;
        }
    }
    let p = mesh.positions();
    let positions = original.iter().map(|&v| p[v as usize]).collect();
    Ok(CutMesh { mesh: TriMesh::new(positions, new_faces)?, original })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BoundaryShape, Weights, fixed_boundary, lscm, summarize};

    /// Edges of a shortest path (breadth first) from vertex 0 to the vertex farthest from it.
    fn path_to_farthest(mesh: &TriMesh) -> Vec<[u32; 2]> {
        let n = mesh.n_vertices();
        let mut adj = vec![Vec::new(); n];
        for &[a, b] in mesh.edges().vertices() {
            adj[a as usize].push(b);
            adj[b as usize].push(a);
        }
        let mut prev = vec![u32::MAX; n];
        let mut order = vec![0u32];
        prev[0] = 0;
        let mut k = 0;
        while k < order.len() {
            let v = order[k];
            for &w in &adj[v as usize] {
                if prev[w as usize] == u32::MAX {
                    prev[w as usize] = v;
                    order.push(w);
                }
            }
            k += 1;
        }
        let mut v = *order.last().expect("vertices");
        let mut path = Vec::new();
        while v != 0 {
            path.push([prev[v as usize], v]);
            v = prev[v as usize];
        }
        path
    }

    #[test]
    fn a_seam_path_opens_a_sphere_into_a_disk_that_every_map_accepts() {
        let sphere = meridian_mesh_core::shapes::icosphere(3).expect("sphere");
        assert!(matches!(lscm(&sphere), Err(ParameterizationError::Closed { .. })));
        let seam = path_to_farthest(&sphere);
        let cut = cut_along(&sphere, &seam).expect("cut");
        let m = &cut.mesh;
        // The path's inner vertices are split in two, its ends are not.
        assert_eq!(m.n_vertices(), sphere.n_vertices() + seam.len() - 1);
        assert_eq!(m.faces().len(), sphere.faces().len());
        let t = m.topology();
        assert_eq!((t.components().len(), t.boundary_loops().len()), (1, 1));
        assert_eq!(t.boundary_loops()[0].vertices.len(), 2 * seam.len());
        assert_eq!(t.euler_characteristic(), 1);
        for (v, &o) in cut.original.iter().enumerate() {
            assert_eq!(m.positions()[v], sphere.positions()[o as usize]);
        }
        let tutte = fixed_boundary(m, Weights::Uniform, &BoundaryShape::Circle).expect("tutte");
        assert_eq!(summarize(m, &tutte).expect("summary").flipped, 0);
        let mvc = fixed_boundary(m, Weights::MeanValue, &BoundaryShape::Circle).expect("mvc");
        assert_eq!(summarize(m, &mvc).expect("summary").flipped, 0);
        let conformal = lscm(m).expect("lscm");
        assert!(summarize(m, &conformal).expect("summary").angle_mean.is_finite());
    }

    #[test]
    fn bad_seams_are_typed_errors() {
        let sphere = meridian_mesh_core::shapes::icosphere(1).expect("sphere");
        let [a, b, _] = sphere.faces()[0];
        for seam in [vec![[a, a]], vec![[a, b], [b, a]], vec![[0, 9999]]] {
            assert!(matches!(cut_along(&sphere, &seam), Err(ParameterizationError::InvalidCut(_))));
        }
        let disk = meridian_mesh_core::shapes::disk(1.0, 2, 8).expect("disk");
        let lp = &disk.topology().boundary_loops()[0].vertices;
        assert!(matches!(
            cut_along(&disk, &[[lp[0], lp[1]]]),
            Err(ParameterizationError::InvalidCut(_))
        ));
    }
}
