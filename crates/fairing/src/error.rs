//! The one error type of `meridian-fairing`.

use meridian_mesh_core::MeshError;
use meridian_operators::OperatorsError;

/// Everything that can go wrong while fairing a mesh or smoothing a signal.
///
/// Messages are lowercase and name the offending element, so that the CLI can print one line.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FairingError {
    /// Building or validating a mesh failed.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// Nothing to work on: an empty selection, an empty signal, no free vertex.
    #[error("nothing to fair: {what}")]
    Empty {
        /// What was empty.
        what: String,
    },
    /// A term or method that needs an edge-manifold surface met edges with more than two faces.
    ///
    /// The membrane term (a sum over edges) and the angle term (a sum over triangles) are defined
    /// on any triangle mesh; the Laplacian-based pieces (bending term, implicit fairing, signal
    /// smoothing) are not, because a Laplacian summed over three or more sheets approximates no
    /// Laplace–Beltrami operator.
    #[error(
        "{what} needs an edge-manifold mesh, but {} edge(s) have more than two faces{}; the membrane and angle terms are still defined there",
        edges.len(), meridian_mesh_core::error::first_edge(edges)
    )]
    NotEdgeManifold {
        /// The term or method that refused the mesh.
        what: &'static str,
        /// Offending edges as vertex pairs.
        edges: Vec<[u32; 2]>,
    },
    /// The mesh has zero total area, so no mass matrix or Laplacian is meaningful.
    #[error("the mesh is degenerate: {what}")]
    Degenerate {
        /// What is degenerate.
        what: String,
    },
    /// A parameter is out of its valid range (a negative weight, a non-positive step, an
    /// explicit step outside the stable range, ...).
    #[error("invalid parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter (field of the method's `…Params`; the CLI option of the same name).
        name: &'static str,
        /// What is wrong and what would be accepted.
        reason: String,
    },
    /// An input signal holds a NaN or an infinite value.
    #[error("the input signal is not finite at vertex {vertex}")]
    NonFiniteSignal {
        /// First offending vertex.
        vertex: usize,
    },
    /// A per-vertex input has the wrong length.
    #[error("{what} has {got} entries, expected one per vertex ({expected})")]
    LengthMismatch {
        /// Which input.
        what: &'static str,
        /// Expected length (the vertex count).
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// A computation produced a non-finite value (energy, position), e.g. after a step far too
    /// large; the positions are not returned rather than returned as NaN.
    #[error(
        "{what} became non-finite at iteration {iteration}; lower the step or use the line search"
    )]
    NonFinite {
        /// What became non-finite.
        what: &'static str,
        /// Iteration at which it happened.
        iteration: usize,
    },
    /// A computed vertex position is not finite (e.g. an explicit step far beyond its stability
    /// limit); the mesh is not returned rather than returned with NaN.
    #[error("vertex {vertex} got a non-finite position; lower the step")]
    NonFinitePosition {
        /// First offending vertex.
        vertex: usize,
    },
    /// Assembling an operator or solving with it failed in `meridian-operators` (a system that is
    /// singular or not positive definite, a non-finite right-hand side, indices beyond `u32`).
    #[error("operator or linear solve failed: {0}")]
    Operators(#[from] OperatorsError),
}

/// Shorthand for `Result<T, FairingError>`.
pub type Result<T, E = FairingError> = std::result::Result<T, E>;
