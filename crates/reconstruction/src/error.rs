//! The one error type of `meridian-reconstruction`.

use meridian_inside_outside::InsideOutsideError;
use meridian_mesh_core::MeshError;

/// Everything that can go wrong in orientation, reconstruction and trimming.
///
/// Messages are lowercase and name the offending element and what to change.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReconstructionError {
    /// The cloud has no points.
    #[error("the point cloud is empty: nothing to reconstruct")]
    Empty,
    /// Fewer points than the method needs.
    #[error("the point cloud has {got} points, {what} needs at least {need}")]
    TooFewPoints {
        /// Points given.
        got: usize,
        /// Points needed.
        need: usize,
        /// What needs them.
        what: &'static str,
    },
    /// A point has a NaN or infinite coordinate.
    #[error("point {index} has a non-finite coordinate: remove or fix it")]
    NonFinitePoint {
        /// Index of the point.
        index: usize,
    },
    /// A normal is zero, NaN or infinite.
    #[error("normal {index} is zero or non-finite: re-estimate normals or drop the point")]
    InvalidNormal {
        /// Index of the point.
        index: usize,
    },
    /// The point cloud has no normals where oriented ones are needed.
    #[error("the point cloud has no normals: estimate them (PCA) and orient them first")]
    MissingNormals,
    /// Normals and points differ in number.
    #[error("{what} has {got} entries, expected {expected} (one per point)")]
    LengthMismatch {
        /// Which array (`normals`).
        what: &'static str,
        /// Expected length (the point count).
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// The points span no volume (all on one point, a line or a plane) where one is needed.
    #[error("the points are degenerate: {0}")]
    Degenerate(String),
    /// A parameter is out of its valid range (the shape shared by every crate).
    #[error("invalid parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter (a field of the `…Params`).
        name: &'static str,
        /// What is wrong and what would be accepted.
        reason: String,
    },
    /// Even the coarsest octree would not fit in the memory bound.
    #[error(
        "the memory bound of {max_bytes} bytes is below what depth {depth} needs ({needed} bytes): raise max_memory"
    )]
    MemoryBound {
        /// The bound.
        max_bytes: u64,
        /// The depth tried.
        depth: u32,
        /// Estimated need.
        needed: u64,
    },
    /// The indicator function has no level set inside the octree's band.
    #[error(
        "the reconstructed indicator has no surface near the samples: check the normals' orientation"
    )]
    NoSurface,
    /// An error of mesh-core.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// An error of inside-outside.
    #[error(transparent)]
    InsideOutside(#[from] InsideOutsideError),
}

/// `Result` with [`ReconstructionError`].
pub type Result<T> = std::result::Result<T, ReconstructionError>;
