//! The one error type of `meridian-remeshing`.

use meridian_fairing::FairingError;
use meridian_mesh_core::MeshError;

/// Everything that can go wrong while decimating, refining, remeshing or filling holes.
///
/// Messages are lowercase and say what to change, so that the CLI can print them as one line.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RemeshError {
    /// Building, reading or validating a mesh failed.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// A named parameter is out of its valid range (the shape every crate's parameter errors
    /// share: the parameter's name and what is wrong with its value).
    #[error("invalid parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter (a field of a `…Params`, or a command-line option).
        name: &'static str,
        /// What is wrong and what would be accepted.
        reason: String,
    },
    /// An array has the wrong length (every crate names this condition
    /// `LengthMismatch { what, expected, got }`).
    #[error("`{what}` has {got} entries, expected {expected}")]
    LengthMismatch {
        /// Which array.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// The operation edits half-edge connectivity, which needs every vertex's faces to form one
    /// fan; these vertices join several (pinched vertices).
    #[error(
        "the mesh has {count} non-manifold (pinched) vertex(es), the first is vertex {first}; \
         duplicate each such vertex per fan of faces, or remove the \
         faces meeting there, before remeshing"
    )]
    NonManifoldVertices {
        /// Number of pinched vertices.
        count: usize,
        /// The lowest one.
        first: u32,
    },
    /// Fairing a hole patch failed (the fairing crate's error).
    #[error("fairing the hole patches failed: {0}")]
    Fairing(#[from] FairingError),
}

/// `Result` with [`RemeshError`].
pub type Result<T> = std::result::Result<T, RemeshError>;
