//! The crate's error type.

use std::path::PathBuf;

use meridian_inside_outside::InsideOutsideError;
use meridian_mesh_core::MeshError;

/// Errors of the DeepSDF pipeline. Messages are lowercase, name the cause and what to change.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum NeuralSdfError {
    /// A mesh-core operation failed (IO, sampling, marching cubes, an empty or degenerate mesh).
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// The winding number (the sign on open meshes) failed.
    #[error(transparent)]
    InsideOutside(#[from] InsideOutsideError),
    /// An input that cannot be used as given (no meshes, data and model that disagree,
    /// endpoints of different topology, a value that cannot be serialised).
    #[error("invalid argument: {0}")]
    InvalidArgument(String),
    /// A named parameter is out of its valid range (the shape shared by every crate).
    #[error("invalid parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter (a field of the `…Params` or the architecture; the CLI's flag of the
        /// same name).
        name: &'static str,
        /// What is wrong and what would be accepted.
        reason: String,
    },
    /// Training diverged.
    #[error(
        "training diverged at epoch {epoch}: the loss is {loss}; lower the learning rates or check the data"
    )]
    NonFinite {
        /// Zero-based epoch in which the loss stopped being finite.
        epoch: usize,
        /// The loss of that step.
        loss: f64,
    },
    /// A shape index out of range.
    #[error("shape {index} is out of range: the model has {count} shapes (0..{count})")]
    ShapeOutOfRange {
        /// The index asked for.
        index: usize,
        /// Shapes in the model.
        count: usize,
    },
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A model or data file that is truncated, malformed or of another architecture.
    #[error("{path}: {reason}")]
    BadFile {
        /// The file.
        path: PathBuf,
        /// What is wrong and what was expected.
        reason: String,
    },
    /// A request that would need more memory than allowed.
    #[error(
        "{what} needs {bytes} bytes, more than the limit of {limit}; lower the resolution or batch"
    )]
    TooLarge {
        /// What was asked for.
        what: String,
        /// Bytes it would take.
        bytes: u128,
        /// The limit.
        limit: u128,
    },
}

/// Result with [`NeuralSdfError`].
pub type Result<T, E = NeuralSdfError> = std::result::Result<T, E>;
