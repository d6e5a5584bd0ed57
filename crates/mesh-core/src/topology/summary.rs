//! The [`Topology`] summary of a mesh.

use super::boundary::{BoundaryLoop, boundary_loops};
use super::components::Components;
use super::defects::{duplicate_faces, unreferenced_vertices};
use super::manifold::{non_manifold_edges, non_manifold_vertices, pinched_components};
use super::orientation::Orientation;
use super::oriented_manifold::oriented_manifold;
use super::vertex_faces::VertexFaces;
use crate::edges::Edges;

/// Counts and invariants of one connected component.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ComponentTopology {
    /// Faces in the component.
    pub faces: usize,
    /// Edges in the component.
    pub edges: usize,
    /// Vertices used by the component's faces (a pinch vertex counts in each component it
    /// touches).
    pub vertices: usize,
    /// Boundary loops whose edges belong to the component.
    pub boundary_loops: usize,
    /// χ = V − E + F of the component.
    pub euler_characteristic: i64,
    /// The component on its own is manifold: no edge with more than two faces and no vertex with
    /// more than one fan *of this component* (a vertex shared with another component only does
    /// not count).
    pub manifold: bool,
    /// Orientation propagates without contradiction.
    pub orientable: bool,
    /// Genus g from χ = 2 − 2g − b; `None` unless the component is manifold and orientable (and
    /// the formula gives a non-negative integer).
    pub genus: Option<u32>,
}

/// Connectivity summary: components, boundary loops, manifoldness, orientability, defects and
/// Euler characteristic. Depends on the faces only (not on positions), is built once by
/// [`crate::TriMesh::topology`] and shared by clones and by [`crate::TriMesh::with_positions`].
///
/// **Vertex count convention:** χ = V − E + F counts *referenced* vertices only (as trimesh's
/// `euler_number` and the usual libigl usage on cleaned meshes); unreferenced vertices are
/// listed separately by [`Topology::unreferenced_vertices`].
///
/// ```
/// let t = meridian_mesh_core::shapes::torus(1.0, 0.3, 24, 12)?;
/// let topo = t.topology();
/// assert_eq!(topo.euler_characteristic(), 0);
/// assert_eq!(topo.genus(), Some(1));
/// assert!(topo.is_closed() && topo.is_manifold() && topo.is_orientable());
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Topology {
    n_vertices: usize,
    n_edges: usize,
    n_faces: usize,
    components: Components,
    per_component: Vec<ComponentTopology>,
    boundary_loops: Vec<BoundaryLoop>,
    non_manifold_edges: Vec<u32>,
    non_manifold_vertices: Vec<u32>,
    unreferenced_vertices: Vec<u32>,
    duplicate_faces: Vec<[u32; 2]>,
    orientation: Orientation,
}

impl Topology {
    /// Builds the summary from faces, their edges and the vertex–face incidence.
    pub fn build(faces: &[[u32; 3]], edges: &Edges, vf: &VertexFaces) -> Self {
        Self::build_with(faces, edges, vf.n_vertices(), || vf)
    }

    /// [`Topology::build`], asking for the vertex–face incidence only when the mesh is not a
    /// consistently oriented manifold (the common case needs its edges alone).
    pub(crate) fn build_with<'a>(
        faces: &[[u32; 3]],
        edges: &Edges,
        n_vertices: usize,
        vf: impl FnOnce() -> &'a VertexFaces,
    ) -> Self {
        oriented_manifold(faces, edges, n_vertices)
            .unwrap_or_else(|| Self::general(faces, edges, vf()))
    }

    /// The summary from the pieces the oriented-manifold pass computed.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn from_parts(
        n_vertices: usize,
        n_edges: usize,
        n_faces: usize,
        components: Components,
        per_component: Vec<ComponentTopology>,
        boundary_loops: Vec<BoundaryLoop>,
        unreferenced_vertices: Vec<u32>,
        duplicate_faces: Vec<[u32; 2]>,
        orientation: Orientation,
    ) -> Self {
        Self {
            n_vertices,
            n_edges,
            n_faces,
            components,
            per_component,
            boundary_loops,
            non_manifold_edges: Vec::new(),
            non_manifold_vertices: Vec::new(),
            unreferenced_vertices,
            duplicate_faces,
            orientation,
        }
    }

    /// The general build, for any mesh: every check made in full.
    pub(crate) fn general(faces: &[[u32; 3]], edges: &Edges, vf: &VertexFaces) -> Self {
        let n_vertices = vf.n_vertices();
        // Four independent passes; the sequential ones (components, orientation) run beside the
        // parallel ones.
        let ((components, mut orientation), ((boundary, non_manifold_vertices), duplicate)) =
            rayon::join(
                || {
                    rayon::join(
                        || Components::build(edges, vf, faces.len()),
                        || Orientation::propagate(faces, edges),
                    )
                },
                || {
                    rayon::join(
                        || {
                            rayon::join(
                                || boundary_loops(faces, edges, n_vertices),
                                || non_manifold_vertices(edges, vf),
                            )
                        },
                        || duplicate_faces(faces),
                    )
                },
            );
        orientation.set_components(&components);
        let non_manifold_edges = non_manifold_edges(edges);
        let unreferenced = unreferenced_vertices(vf);

        let nc = components.len();
        let fc = components.face_component();
        let mut per: Vec<ComponentTopology> = (0..nc)
            .map(|c| ComponentTopology {
                faces: components.faces_in(c),
                edges: 0,
                vertices: 0,
                boundary_loops: 0,
                euler_characteristic: 0,
                manifold: true,
                orientable: orientation.orientable()[c],
                genus: None,
            })
            .collect();
        for e in 0..edges.len() {
            let c = fc[edges.faces_of(e)[0] as usize] as usize;
            per[c].edges += 1;
            if edges.valence(e) > 2 {
                per[c].manifold = false;
            }
        }
        let mut seen: Vec<u32> = Vec::new();
        for v in 0..n_vertices {
            let mut faces_at = vf.faces_of(v);
            let Some(first) = faces_at.next().map(|f| fc[f as usize]) else { continue };
            // The common case: every face at v is in one component.
            if faces_at.all(|f| fc[f as usize] == first) {
                per[first as usize].vertices += 1;
                continue;
            }
            seen.clear();
            seen.extend(vf.faces_of(v).map(|f| fc[f as usize]));
            seen.sort_unstable();
            seen.dedup();
            for &c in &seen {
                per[c as usize].vertices += 1;
            }
        }
        for &v in &non_manifold_vertices {
            for c in pinched_components(v as usize, edges, vf, fc) {
                per[c as usize].manifold = false;
            }
        }
        for l in &boundary {
            per[fc[edges.faces_of(l.edges[0] as usize)[0] as usize] as usize].boundary_loops += 1;
        }
        for c in &mut per {
            c.euler_characteristic = c.vertices as i64 - c.edges as i64 + c.faces as i64;
            let twice_g = 2 - c.euler_characteristic - c.boundary_loops as i64;
            c.genus = (c.manifold && c.orientable && twice_g >= 0 && twice_g % 2 == 0)
                .then_some((twice_g / 2) as u32);
        }
        Self {
            n_vertices,
            n_edges: edges.len(),
            n_faces: faces.len(),
            components,
            per_component: per,
            boundary_loops: boundary,
            non_manifold_edges,
            non_manifold_vertices,
            unreferenced_vertices: unreferenced,
            duplicate_faces: duplicate,
            orientation,
        }
    }

    /// All vertices, referenced or not.
    pub fn n_vertices(&self) -> usize {
        self.n_vertices
    }

    /// Vertices used by at least one face (the V of χ).
    pub fn n_referenced_vertices(&self) -> usize {
        self.n_vertices - self.unreferenced_vertices.len()
    }

    /// Unique undirected edges.
    pub fn n_edges(&self) -> usize {
        self.n_edges
    }

    /// Faces.
    pub fn n_faces(&self) -> usize {
        self.n_faces
    }

    /// χ = V − E + F with V the referenced vertices.
    pub fn euler_characteristic(&self) -> i64 {
        self.n_referenced_vertices() as i64 - self.n_edges as i64 + self.n_faces as i64
    }

    /// Total genus (sum over components), `None` when the mesh is not manifold (including
    /// vertices shared between components) or a component's genus is undefined.
    pub fn genus(&self) -> Option<u32> {
        if !self.is_manifold() {
            return None;
        }
        self.per_component.iter().map(|c| c.genus).sum()
    }

    /// Face-connected components.
    pub fn components(&self) -> &Components {
        &self.components
    }

    /// Counts, χ and genus per component, indexed like [`Topology::components`].
    pub fn per_component(&self) -> &[ComponentTopology] {
        &self.per_component
    }

    /// Boundary loops (see [`BoundaryLoop`]).
    pub fn boundary_loops(&self) -> &[BoundaryLoop] {
        &self.boundary_loops
    }

    /// True when no edge has exactly one face.
    pub fn is_closed(&self) -> bool {
        self.boundary_loops.is_empty()
    }

    /// Edges with more than two faces.
    pub fn non_manifold_edges(&self) -> &[u32] {
        &self.non_manifold_edges
    }

    /// Vertices whose faces form more than one fan.
    pub fn non_manifold_vertices(&self) -> &[u32] {
        &self.non_manifold_vertices
    }

    /// No edge has more than two faces.
    pub fn is_edge_manifold(&self) -> bool {
        self.non_manifold_edges.is_empty()
    }

    /// No vertex has more than one fan.
    pub fn is_vertex_manifold(&self) -> bool {
        self.non_manifold_vertices.is_empty()
    }

    /// Edge- and vertex-manifold.
    pub fn is_manifold(&self) -> bool {
        self.is_edge_manifold() && self.is_vertex_manifold()
    }

    /// Every component is orientable.
    pub fn is_orientable(&self) -> bool {
        self.orientation.is_orientable()
    }

    /// The faces already agree on orientation (every two-face edge is traversed in opposite
    /// directions).
    pub fn is_consistently_oriented(&self) -> bool {
        self.orientation.is_consistent()
    }

    /// The orientation propagation behind the flags (used by [`super::reorient`]).
    pub fn orientation(&self) -> &Orientation {
        &self.orientation
    }

    /// Vertices used by no face.
    pub fn unreferenced_vertices(&self) -> &[u32] {
        &self.unreferenced_vertices
    }

    /// Pairs `[face, earlier face with the same vertex set]`.
    pub fn duplicate_faces(&self) -> &[[u32; 2]] {
        &self.duplicate_faces
    }
}
