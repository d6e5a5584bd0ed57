//! The one error type of `meridian-inside-outside`.

use meridian_mesh_core::MeshError;

/// Everything that can go wrong when building an inside-outside query structure or evaluating it.
///
/// Messages are lowercase and name the offending element, so that the CLI can print one line.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum InsideOutsideError {
    /// The mesh has no faces, or the point cloud no points.
    #[error("nothing to query against: {what}")]
    Empty {
        /// What was empty ("the mesh has no faces", "the point cloud has no points").
        what: &'static str,
    },
    /// A query point has a NaN or infinite coordinate.
    #[error("query point {index} has a non-finite coordinate")]
    NonFiniteQuery {
        /// Index of the query.
        index: usize,
    },
    /// A point of a point cloud has a NaN or infinite coordinate.
    #[error("point {index} of the point cloud has a non-finite coordinate")]
    NonFinitePoint {
        /// Index of the point.
        index: usize,
    },
    /// A point cloud came without normals: the winding number of a point cloud needs oriented
    /// points.
    #[error(
        "the point cloud has no normals: estimate consistently oriented normals first \
         (e.g. PCA normals over k nearest neighbours, oriented by a minimum spanning tree)"
    )]
    MissingNormals,
    /// A normal is zero, NaN or infinite.
    #[error("normal {index} of the point cloud is zero or non-finite")]
    InvalidNormal {
        /// Index of the point.
        index: usize,
    },
    /// A per-point area is negative, NaN or infinite.
    #[error("area {index} of the point cloud is negative or non-finite")]
    InvalidArea {
        /// Index of the point.
        index: usize,
    },
    /// A per-point array has the wrong length.
    #[error("{what} has {got} entries, expected {expected} (one per point)")]
    LengthMismatch {
        /// Which array ("normals", "areas").
        what: &'static str,
        /// Expected length (the point count).
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// A parameter is out of its valid range (the shape shared by every crate).
    #[error("invalid parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// What is wrong and what would be accepted.
        reason: String,
    },
    /// An error of the mesh layer.
    #[error(transparent)]
    Mesh(#[from] MeshError),
}

/// Shorthand for `Result<T, InsideOutsideError>`.
pub type Result<T, E = InsideOutsideError> = std::result::Result<T, E>;
