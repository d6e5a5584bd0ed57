//! An editable half-edge triangle mesh: edge split, half-edge collapse and edge flip, the three
//! local operations of isotropic remeshing and of hole-patch refinement.
//!
//! mesh-core's [`Halfedges`](meridian_mesh_core::topology::Halfedges) is immutable (it indexes
//! half-edges by face corner); remeshing changes connectivity thousands of times per pass, so it
//! needs the classic mutable layout: twin half-edges stored in pairs (`twin(h) = h ^ 1`, edge
//! `h >> 1`), explicit `next`/`prev`, a face per half-edge (`NONE` on the boundary) and one
//! outgoing half-edge per vertex, a boundary one for boundary vertices so that `is_boundary` is a
//! single lookup. Deleted elements stay in place (marked `NONE`) until [`EditMesh::to_trimesh`]
//! compacts them, so indices held by a pass stay valid.

mod ops;

use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_mesh_core::{MeshError, TriMesh};

use crate::error::{RemeshError, Result};

/// Marks a missing element (a boundary half-edge's face, a deleted vertex's half-edge).
pub(crate) const NONE: u32 = u32::MAX;

/// Bytes per face of an editable mesh and the passes that refine it (three half-edges of five
/// `u32`s, a lock flag per edge, a position, a stamp, the smoothing buffers), generously rounded
/// up: the memory check of isotropic remeshing and of a hole patch's refinement.
pub(crate) const BYTES_PER_FACE: usize = 192;

/// The mutable half-edge mesh (see the module docs).
#[derive(Clone, Debug)]
pub(crate) struct EditMesh {
    /// Vertex positions (deleted vertices keep a stale one).
    pub(crate) pos: Vec<Point3<f64>>,
    /// One outgoing half-edge per vertex; a boundary one on the boundary; `NONE` when deleted or
    /// isolated.
    v_out: Vec<u32>,
    /// Head vertex of every half-edge; `NONE` when its edge is deleted.
    he_to: Vec<u32>,
    he_next: Vec<u32>,
    he_prev: Vec<u32>,
    /// Face of every half-edge; `NONE` for boundary half-edges.
    he_face: Vec<u32>,
    /// One half-edge per face; `NONE` when deleted.
    f_he: Vec<u32>,
    /// Per edge: kept by every operation (a crease or a boundary edge).
    e_locked: Vec<bool>,
    /// Per-vertex stamps of the link-condition and ring tests (no allocation per query).
    stamp: Vec<u32>,
    stamp_now: u32,
}

impl EditMesh {
    /// Builds the editable mesh of `mesh`; `locked(e)` says which edges (indexed like
    /// [`TriMesh::edges`]) are creases to keep. Boundary edges are always locked.
    ///
    /// # Errors
    /// [`MeshError::NotEdgeManifold`] and [`MeshError::InconsistentOrientation`] (through
    /// mesh-core's half-edges), [`RemeshError::NonManifoldVertices`] for pinched vertices.
    pub(crate) fn new(mesh: &TriMesh, locked: impl Fn(usize) -> bool) -> Result<Self> {
        let mh = mesh.halfedges()?;
        let topo = mesh.topology();
        if !topo.non_manifold_vertices().is_empty() {
            return Err(RemeshError::NonManifoldVertices {
                count: topo.non_manifold_vertices().len(),
                first: topo.non_manifold_vertices()[0],
            });
        }
        let edges = mesh.edges();
        let n_he = mh.len();
        debug_assert_eq!(n_he, 2 * edges.len());
        // Our index of mesh-core's half-edge h: 2e for the direction of the edge's first vertex.
        let ours = |h: u32| -> u32 {
            let e = mh.edge(h);
            2 * e + u32::from(mh.vertex(h) != edges.vertices()[e as usize][0])
        };
        let mut he_to = vec![NONE; n_he];
        let mut he_next = vec![NONE; n_he];
        let mut he_prev = vec![NONE; n_he];
        let mut he_face = vec![NONE; n_he];
        let mut v_out = vec![NONE; mesh.n_vertices()];
        for h in 0..n_he as u32 {
            let o = ours(h) as usize;
            he_to[o] = mh.head(h);
            let nx = ours(mh.next(h));
            he_next[o] = nx;
            he_prev[nx as usize] = o as u32;
            he_face[o] = mh.face(h).unwrap_or(NONE);
            let tail = mh.vertex(h) as usize;
            if v_out[tail] == NONE || mh.is_boundary(h) {
                v_out[tail] = o as u32;
            }
        }
        let f_he = (0..mesh.n_faces() as u32).map(|f| ours(3 * f)).collect();
        let e_locked = (0..edges.len()).map(|e| edges.valence(e) == 1 || locked(e)).collect();
        Ok(Self {
            pos: mesh.positions().to_vec(),
            stamp: vec![0; mesh.n_vertices()],
            stamp_now: 0,
            v_out,
            he_to,
            he_next,
            he_prev,
            he_face,
            f_he,
            e_locked,
        })
    }

    /// The mesh of the live faces. With `keep_isolated`, every vertex keeps its index (deleted
    /// and isolated ones stay as unreferenced vertices); without, live vertices are renumbered
    /// in order.
    ///
    /// # Errors
    /// [`MeshError::Empty`] when no face is left.
    pub(crate) fn to_trimesh(&self, keep_isolated: bool) -> Result<TriMesh> {
        let mut map: Vec<u32> = (0..self.pos.len() as u32).collect();
        let mut positions = self.pos.clone();
        if !keep_isolated {
            positions.clear();
            for ((slot, &out), p) in map.iter_mut().zip(&self.v_out).zip(&self.pos) {
                if out != NONE {
                    *slot = positions.len() as u32;
                    positions.push(*p);
                }
            }
        }
        let faces: Vec<[u32; 3]> = self
            .f_he
            .iter()
            .filter(|&&h| h != NONE)
            .map(|&h| self.face_vertices_of(h).map(|v| map[v as usize]))
            .collect();
        if faces.is_empty() {
            return Err(MeshError::Empty { what: "no faces" }.into());
        }
        Ok(TriMesh::new(positions, faces)?)
    }

    /// Number of vertex slots (live or not).
    pub(crate) fn n_vertex_slots(&self) -> usize {
        self.pos.len()
    }

    /// Number of edge slots (live or not).
    pub(crate) fn n_edge_slots(&self) -> usize {
        self.he_to.len() / 2
    }

    /// True when vertex `v` is live (has an outgoing half-edge).
    #[inline]
    pub(crate) fn vertex_alive(&self, v: u32) -> bool {
        self.v_out[v as usize] != NONE
    }

    /// True when edge `e` is live.
    #[inline]
    pub(crate) fn edge_alive(&self, e: u32) -> bool {
        self.he_to[2 * e as usize] != NONE
    }

    /// Head vertex of `h`.
    #[inline]
    pub(crate) fn to(&self, h: u32) -> u32 {
        self.he_to[h as usize]
    }

    /// Tail vertex of `h`.
    #[inline]
    pub(crate) fn from(&self, h: u32) -> u32 {
        self.he_to[(h ^ 1) as usize]
    }

    /// Next half-edge in the face (or along the boundary).
    #[inline]
    pub(crate) fn next(&self, h: u32) -> u32 {
        self.he_next[h as usize]
    }

    /// Previous half-edge in the face (or along the boundary).
    #[inline]
    pub(crate) fn prev(&self, h: u32) -> u32 {
        self.he_prev[h as usize]
    }

    /// Face of `h`, `NONE` on the boundary.
    #[inline]
    pub(crate) fn face(&self, h: u32) -> u32 {
        self.he_face[h as usize]
    }

    /// True for a boundary half-edge (no face).
    #[inline]
    pub(crate) fn is_boundary_he(&self, h: u32) -> bool {
        self.he_face[h as usize] == NONE
    }

    /// True when edge `e` has a boundary side.
    #[inline]
    pub(crate) fn is_boundary_edge(&self, e: u32) -> bool {
        self.is_boundary_he(2 * e) || self.is_boundary_he(2 * e + 1)
    }

    /// True for a vertex on the boundary (its outgoing half-edge is a boundary one).
    #[inline]
    pub(crate) fn is_boundary_vertex(&self, v: u32) -> bool {
        let h = self.v_out[v as usize];
        h != NONE && self.is_boundary_he(h)
    }

    /// True when edge `e` must be kept (a crease or a boundary).
    #[inline]
    pub(crate) fn is_locked(&self, e: u32) -> bool {
        self.e_locked[e as usize]
    }

    /// The half-edges leaving `v`, around the vertex (starting at its boundary one, if any).
    pub(crate) fn ring(&self, v: u32) -> Ring<'_> {
        let h = self.v_out[v as usize];
        Ring { mesh: self, start: h, cur: h }
    }

    /// Number of edges at `v`.
    pub(crate) fn valence(&self, v: u32) -> usize {
        self.ring(v).count()
    }

    /// Number of locked edges at `v` (creases and boundary edges).
    pub(crate) fn locked_valence(&self, v: u32) -> usize {
        self.ring(v).filter(|&h| self.is_locked(h >> 1)).count()
    }

    /// Vertices of the face of `h`, starting at the tail of `h`.
    #[inline]
    pub(crate) fn face_vertices_of(&self, h: u32) -> [u32; 3] {
        [self.from(h), self.to(h), self.to(self.next(h))]
    }

    /// Vector along `h`.
    #[inline]
    pub(crate) fn vector(&self, h: u32) -> Vector3<f64> {
        self.pos[self.to(h) as usize] - self.pos[self.from(h) as usize]
    }

    /// Squared length of edge `e`.
    #[inline]
    pub(crate) fn length_squared(&self, e: u32) -> f64 {
        self.vector(2 * e).norm_squared()
    }

    /// Unnormalised normal (twice the area) of the face of `h`.
    pub(crate) fn face_normal_of(&self, h: u32) -> Vector3<f64> {
        let [a, b, c] = self.face_vertices_of(h).map(|v| self.pos[v as usize]);
        (b - a).cross(&(c - a))
    }

    /// The half-edge from `a` to `b`, if they are joined.
    pub(crate) fn find_halfedge(&self, a: u32, b: u32) -> Option<u32> {
        self.ring(a).find(|&h| self.to(h) == b)
    }

    /// A fresh stamp for marking vertices (wraps by clearing the array).
    fn next_stamp(&mut self) -> u32 {
        self.stamp_now = self.stamp_now.wrapping_add(1);
        if self.stamp_now == 0 {
            self.stamp.iter_mut().for_each(|s| *s = 0);
            self.stamp_now = 1;
        }
        self.stamp_now
    }
}

/// Iterator over the outgoing half-edges of a vertex (see [`EditMesh::ring`]).
pub(crate) struct Ring<'a> {
    mesh: &'a EditMesh,
    start: u32,
    cur: u32,
}

impl Iterator for Ring<'_> {
    type Item = u32;

    fn next(&mut self) -> Option<u32> {
        if self.cur == NONE {
            return None;
        }
        let h = self.cur;
        // next(twin(h)) leaves the same vertex in the neighbouring face.
        let n = self.mesh.next(h ^ 1);
        self.cur = if n == self.start { NONE } else { n };
        Some(h)
    }
}

#[cfg(test)]
mod tests;
