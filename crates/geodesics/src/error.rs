//! The one error type of `meridian-geodesics`.

/// Everything that can go wrong when computing geodesic distances.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum GeodesicsError {
    /// No source was given.
    #[error("the source set is empty")]
    EmptySources,
    /// A vertex source does not exist.
    #[error("source vertex {index} is out of range: the mesh has {n_vertices} vertices")]
    SourceOutOfRange {
        /// The bad vertex index.
        index: u32,
        /// Number of vertices.
        n_vertices: usize,
    },
    /// A face source does not exist.
    #[error("source face {index} is out of range: the mesh has {n_faces} faces")]
    FaceOutOfRange {
        /// The bad face index.
        index: u32,
        /// Number of faces.
        n_faces: usize,
    },
    /// An edge point refers to an edge that does not exist.
    #[error("edge {index} is out of range: the mesh has {n_edges} edges")]
    EdgeOutOfRange {
        /// The bad edge index.
        index: u32,
        /// Number of edges.
        n_edges: usize,
    },
    /// Barycentric coordinates that are not finite, negative or do not sum to one.
    #[error(
        "the point in face {face} has barycentric coordinates {}, {}, {}; they must be finite, \
         non-negative and sum to 1",
        bary[0], bary[1], bary[2]
    )]
    InvalidBarycentric {
        /// The face.
        face: u32,
        /// The coordinates given.
        bary: [f64; 3],
    },
    /// A source vertex is used by no face, so no distance can spread from it.
    #[error("source vertex {vertex} belongs to no face")]
    IsolatedSource {
        /// The vertex.
        vertex: u32,
    },
    /// A triangle with (numerically) zero area: the exact method and fast marching cannot unfold it.
    #[error("face {face} is degenerate (zero area); Dijkstra still applies, or remesh first")]
    DegenerateFace {
        /// The face.
        face: usize,
    },
    /// A parameter outside its domain (non-positive time step, negative cutoff, ...).
    #[error("invalid parameter `{name}`: {reason}")]
    InvalidParameter {
        /// Name of the parameter.
        name: &'static str,
        /// Why it is invalid.
        reason: String,
    },
    /// An operator or a factorisation failed (e.g. the intrinsic Delaunay Laplacian on
    /// non-manifold input).
    #[error(transparent)]
    Operators(#[from] meridian_operators::OperatorsError),
    /// A mesh-level failure (the windows of an exact propagation outgrew the memory limit).
    #[error(transparent)]
    Mesh(#[from] meridian_mesh_core::MeshError),
    /// A path was asked for a point that no source reaches (another component, or beyond the cutoff).
    #[error("the target is unreachable from the sources")]
    Unreachable,
    /// Paths and distances inside faces need the windows, which a propagation with
    /// `ExactParams::distances_only` released.
    #[error(
        "this exact field kept only vertex distances (`distances_only`); propagate again without it for paths and point distances"
    )]
    WindowsReleased,
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, GeodesicsError>;
