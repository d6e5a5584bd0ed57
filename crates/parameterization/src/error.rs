//! The one error type of `meridian-parameterization`.

use meridian_mesh_core::MeshError;
use meridian_operators::OperatorsError;

/// Everything that can go wrong when flattening a mesh.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ParameterizationError {
    /// The mesh has no faces.
    #[error("the mesh has no faces")]
    Empty,
    /// A component has no boundary: it must be cut into a disk first.
    #[error(
        "component {component} is closed (no boundary); cut it open along seams first (`cut_along`)"
    )]
    Closed {
        /// Index into [`meridian_mesh_core::TriMesh::topology`]'s components.
        component: usize,
    },
    /// Edges with more than two faces or vertices with several fans.
    #[error(
        "the mesh is not manifold: {n_edges} non-manifold edge(s), {n_vertices} non-manifold vertex(es)"
    )]
    NotManifold {
        /// Number of edges with more than two faces.
        n_edges: usize,
        /// Number of vertices with more than one fan.
        n_vertices: usize,
    },
    /// Neighbouring faces traverse a shared edge in the same direction: the mesh is not
    /// orientable (a Möbius strip) or not consistently oriented (reorient it first, see
    /// `meridian_mesh_core::topology::reorient`).
    #[error(
        "the faces are not consistently oriented: {n_edges} edge(s) are traversed the same way \
         by both faces; {}",
        if *orientable {
            "re-orient the mesh first (mesh_core::topology::reorient)"
        } else {
            "the mesh is not orientable (a Möbius-like twist), so no orientation fixes it"
        }
    )]
    InconsistentOrientation {
        /// Edges whose two faces traverse them in the same direction.
        n_edges: usize,
        /// Whether reorienting can fix it.
        orientable: bool,
    },
    /// A boundary loop passes twice through a vertex.
    #[error("boundary loop {boundary_loop} touches itself at vertex {vertex}")]
    BoundaryTouchesItself {
        /// Loop index (into the topology's boundary loops).
        boundary_loop: usize,
        /// The vertex visited twice.
        vertex: u32,
    },
    /// Vertices referenced by no face get no UV.
    #[error("{} unreferenced vertex(es), first: {}; remove them first", count, first)]
    UnreferencedVertices {
        /// How many.
        count: usize,
        /// The lowest one.
        first: u32,
    },
    /// Two pinned vertices are the same vertex or sit at the same position.
    #[error("pinned vertices {0} and {1} coincide")]
    CoincidentPins(u32, u32),
    /// The surface or the computed map has zero total area: every triangle is degenerate (or
    /// collapsed by the map), so no distortion is defined.
    #[error("{0} has zero total area: every triangle is degenerate")]
    ZeroArea(&'static str),
    /// A parameter is out of its valid range (the shape shared by every crate).
    #[error("invalid parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// What is wrong and what would be accepted.
        reason: String,
    },
    /// A pin (or a vertex list) is out of range or wrongly sized.
    #[error("invalid pins: {0}")]
    InvalidPins(String),
    /// A seam that is not an interior edge of the mesh, or is given twice.
    #[error("invalid cut: {0}")]
    InvalidCut(String),
    /// A target polygon that is not strictly convex and counter-clockwise.
    #[error("the boundary polygon is not strictly convex and counter-clockwise: {0}")]
    NotConvex(String),
    /// The operators or the solver failed (degenerate faces, singular system).
    #[error(transparent)]
    Operators(#[from] OperatorsError),
    /// Mesh-level failure (building the output mesh).
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// The spectral solver did not converge.
    #[error("the spectral eigen-solver did not converge in {0} iterations")]
    NoConvergence(usize),
}

/// `Result` with [`ParameterizationError`].
pub type Result<T> = std::result::Result<T, ParameterizationError>;
