//! The renderer's error.

use meridian_mesh_core::MeshError;

/// A render that cannot be made; the message says what to change.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// The image size is zero or too large.
    #[error("image size {width}x{height}: {reason}")]
    InvalidSize {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
        /// What is wrong and the allowed range.
        reason: String,
    },
    /// Per-vertex values (scalars, UVs) of another length than the vertex count.
    #[error("{what}: {found} values for a mesh of {expected} vertices; give one per vertex")]
    Length {
        /// What the values are (`scalars`, `UVs`).
        what: &'static str,
        /// The mesh's vertex count.
        expected: usize,
        /// The number given.
        found: usize,
    },
    /// Per-corner UVs whose face count is not the mesh's.
    #[error("UVs for {found} faces on a mesh of {expected} faces; give the mesh they belong to")]
    UvFaces {
        /// The mesh's face count.
        expected: usize,
        /// The UVs' face count.
        found: usize,
    },
    /// Every face has zero area: nothing can be drawn.
    #[error("degenerate mesh: all {faces} faces have zero area, there is no surface to draw")]
    Degenerate {
        /// The face count.
        faces: usize,
    },
    /// A parameter is out of its range.
    #[error("{name}: {reason}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// What is wrong and what to give.
        reason: String,
    },
    /// An error of the mesh layer (colour range, memory).
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// PNG encoding or decoding failed.
    #[error("PNG: {0}")]
    Png(String),
}

/// Shorthand for the renderer's results.
pub type Result<T, E = RenderError> = std::result::Result<T, E>;
