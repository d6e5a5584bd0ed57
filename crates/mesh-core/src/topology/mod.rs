//! Topology: connectivity-only structure and invariants.
//!
//! Everything here depends on the faces alone and is computed once per connectivity:
//! [`crate::TriMesh::topology`] (the [`Topology`] summary), [`crate::TriMesh::halfedges`] and
//! [`crate::TriMesh::vertex_faces`] are cached and shared by clones and moved meshes. The one
//! geometric test, [`degenerate_faces`], takes the mesh and is not cached.
//!
//! Definitions:
//! - components are face-connected through shared edges;
//! - an edge is non-manifold with more than two faces; a vertex is non-manifold when its faces
//!   form more than one fan;
//! - χ = V − E + F counts referenced vertices; the genus of a component comes from
//!   χ = 2 − 2g − b (b its boundary loops) and is defined only for manifold, orientable
//!   components.

mod boundary;
mod components;
mod defects;
mod halfedges;
mod manifold;
mod orientation;
mod oriented_manifold;
mod summary;
mod union_find;
mod vertex_faces;
mod vertex_neighbours;

pub use boundary::{BoundaryLoop, boundary_loops};
pub use components::Components;
pub use defects::{DEGENERATE_TOLERANCE, degenerate_faces, duplicate_faces, unreferenced_vertices};
pub(crate) use halfedges::HalfedgeFailure;
pub use halfedges::Halfedges;
pub use manifold::{non_manifold_edges, non_manifold_vertices};
pub use orientation::{Orientation, Reorient, Reoriented, reorient};
pub use summary::{ComponentTopology, Topology};
pub use union_find::UnionFind;
pub use vertex_faces::VertexFaces;
pub use vertex_neighbours::VertexNeighbours;

#[cfg(test)]
mod oriented_manifold_tests;
#[cfg(test)]
mod tests;
