//! The one error type of `meridian-operators`.

use meridian_mesh_core::MeshError;

/// Everything that can go wrong when building an operator or solving a system.
///
/// Messages are lowercase and name the offending elements so that the CLI can print one line.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OperatorsError {
    /// Zero-area (or numerically zero-area) triangles: their cotangents or gradients are
    /// infinite. Remove them, take the opt-in [`crate::laplacian::Degenerate::Skip`], or use
    /// [`crate::laplacian::intrinsic_delaunay_laplacian`], which has no negative weights and
    /// tolerates needles (but not zero-length edges).
    #[error(
        "{} degenerate (zero-area) face(s){}; remove them, opt into Degenerate::Skip, or use the intrinsic Delaunay Laplacian",
        faces.len(),
        meridian_mesh_core::error::first_items(faces, 8)
    )]
    DegenerateFaces {
        /// Offending face indices, increasing.
        faces: Vec<usize>,
    },
    /// The operator needs edge-manifold input; these edges have more than two faces.
    #[error(
        "the mesh is not edge-manifold: {} edge(s) have more than two faces{}",
        edges.len(),
        meridian_mesh_core::error::first_edge(edges)
    )]
    NotEdgeManifold {
        /// Offending edges as vertex pairs `[a < b]`.
        edges: Vec<[u32; 2]>,
    },
    /// The two faces of an edge traverse it in the same direction (inconsistent orientation or a
    /// non-orientable mesh), which the operator cannot handle.
    #[error(
        "the faces are not consistently oriented: {} edge(s) are traversed the same way by both faces{}; re-orient the mesh (mesh_core::topology::reorient)",
        edges.len(),
        meridian_mesh_core::error::first_edge(edges)
    )]
    InconsistentOrientation {
        /// Offending edges as vertex pairs `[a < b]`.
        edges: Vec<[u32; 2]>,
    },
    /// The Cholesky factorisation met a non-positive pivot: the matrix is not (numerically)
    /// positive definite (indefinite, negative definite or singular).
    #[error("the matrix is not positive definite (non-positive pivot at elimination step {pivot})")]
    NotPositiveDefinite {
        /// Elimination step (in the fill-reducing order) of the failing pivot.
        pivot: usize,
    },
    /// The system is singular: a zero pivot or a non-finite solution.
    #[error("the system is singular: {reason}")]
    Singular {
        /// What revealed it.
        reason: String,
    },
    /// Array or matrix dimensions do not match (the name every crate gives a wrong length).
    #[error("{what}: expected {expected}, got {got}")]
    LengthMismatch {
        /// What was checked.
        what: &'static str,
        /// Expected size.
        expected: usize,
        /// Actual size.
        got: usize,
    },
    /// An index (vertex, row) is out of range or repeated.
    #[error("invalid index {index} for {what} (size {len})")]
    InvalidIndex {
        /// What was indexed.
        what: &'static str,
        /// The bad index.
        index: usize,
        /// Valid range size.
        len: usize,
    },
    /// An input value is NaN or infinite.
    #[error("non-finite value in {what}")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// An iterative procedure did not converge.
    #[error("{what} did not converge after {iterations} iterations")]
    NoConvergence {
        /// Which procedure.
        what: &'static str,
        /// Iterations performed.
        iterations: usize,
    },
    /// Arguments that are wrong together (a request the object was not built for, an edge list
    /// that is not sorted and unique); one bad setting is [`OperatorsError::InvalidParameter`].
    #[error("invalid argument: {0}")]
    InvalidArgument(String),
    /// A named parameter is out of its valid range (the shape every crate's parameter errors
    /// share: the parameter's name and what is wrong with its value).
    #[error("invalid parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// What is wrong and what would be accepted.
        reason: String,
    },
    /// A matrix given to a reusable object (a factorisation to refactor, a free block to gather
    /// from) has another sparsity pattern than the one the object was built for.
    #[error(
        "the matrix does not have the sparsity pattern {what} was built for; build a new one for this pattern"
    )]
    PatternMismatch {
        /// The object ("the solver", "the free block").
        what: &'static str,
    },
    /// Sparse assembly met a triplet outside the matrix (an index past the vertex or element
    /// count of the operator being built).
    #[error("sparse assembly met an entry at row {row}, column {col}, outside the matrix")]
    TripletOutOfBounds {
        /// Row of the entry.
        row: usize,
        /// Column of the entry.
        col: usize,
    },
    /// The matrix has more non-zeros than `u32` indices can address.
    #[error("{nnz} non-zeros do not fit in u32 sparse indices")]
    TooLarge {
        /// The non-zero count.
        nnz: usize,
    },
    /// faer ran out of memory or overflowed its index type.
    #[error("sparse linear algebra failed: {}", resource_message(.0))]
    Resource(faer::sparse::FaerError),
    /// A mesh-level error.
    #[error(transparent)]
    Mesh(#[from] MeshError),
}

impl From<faer::sparse::CreationError> for OperatorsError {
    /// Sparse assembly from triplets: an index past the matrix size, or faer's resource error.
    fn from(e: faer::sparse::CreationError) -> Self {
        match e {
            faer::sparse::CreationError::Generic(e) => Self::Resource(e),
            faer::sparse::CreationError::OutOfBounds { row, col } => {
                Self::TripletOutOfBounds { row, col }
            }
        }
    }
}

impl From<faer::sparse::FaerError> for OperatorsError {
    fn from(e: faer::sparse::FaerError) -> Self {
        Self::Resource(e)
    }
}

/// faer's resource errors in words (their `Debug` form is a type name).
fn resource_message(e: &faer::sparse::FaerError) -> &'static str {
    match e {
        faer::sparse::FaerError::IndexOverflow => "the matrix is too large for its index type",
        faer::sparse::FaerError::OutOfMemory => "out of memory; try a smaller mesh",
        _ => "an unexpected resource error",
    }
}

/// Shorthand for `Result<T, OperatorsError>`.
pub type Result<T, E = OperatorsError> = std::result::Result<T, E>;
