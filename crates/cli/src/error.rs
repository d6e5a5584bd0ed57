//! The CLI's error: every failure becomes one line on stderr.

use meridian_mesh_core::MeshError;

/// A failed subcommand.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// An error from the mesh layer (its message names the file and the place).
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// A geodesic computation failed on the mesh read from `path`.
    #[error("{}: {source}", path.display())]
    Geodesics {
        /// The mesh file.
        path: std::path::PathBuf,
        /// What went wrong.
        #[source]
        source: meridian_geodesics::GeodesicsError,
    },
}

/// Shorthand for subcommand results.
pub type CliResult<T = ()> = Result<T, CliError>;
