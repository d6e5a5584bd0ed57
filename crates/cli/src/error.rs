//! The CLI's error: every failure becomes one line on stderr.

use std::path::PathBuf;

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
    /// A step of `meridian demo` failed.
    #[error("demo step `{step}`: {message}")]
    Demo {
        /// The step.
        step: &'static str,
        /// What went wrong.
        message: String,
    },
    /// Creating an output folder or file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// Fairing failed (the message names the input file and the problem).
    #[error("{}: {source}", path.display())]
    Fairing {
        /// The input file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: meridian_fairing::FairingError,
    },
    /// An algorithm crate failed on the input read from `path`; `source` is that crate's own
    /// typed error (registration, parameterization, operators, ...), kept for callers that walk
    /// the error chain.
    #[error("{}: {source}", path.display())]
    Algorithm {
        /// The input file.
        path: PathBuf,
        /// The crate's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A command-line value is unusable (the message names the option and what to change).
    #[error("{0}")]
    Usage(String),
    /// ICP stopped at its iteration cap: the results were written and printed, and the exit
    /// status is [`EXIT_NOT_CONVERGED`] so scripts can tell.
    #[error("{0}")]
    NotConverged(String),
    /// Serialising a report failed (not expected for our plain data).
    #[error("could not serialise the report: {0}")]
    Json(String),
}

/// Exit status of `meridian register` when ICP did not converge (its results are still written).
pub const EXIT_NOT_CONVERGED: i32 = 3;

impl CliError {
    /// The process exit status for this error: [`EXIT_NOT_CONVERGED`] for a registration that
    /// did not converge, 1 for every other failure.
    pub fn exit_code(&self) -> i32 {
        match self {
            Self::NotConverged(_) => EXIT_NOT_CONVERGED,
            _ => 1,
        }
    }

    /// Wraps an algorithm error raised in a demo step.
    pub fn demo<E: std::fmt::Display>(step: &'static str) -> impl FnOnce(E) -> Self {
        move |e| Self::Demo { step, message: e.to_string() }
    }

    /// Wraps an algorithm crate's error with the input file it ran on.
    pub fn algorithm<E>(path: impl Into<PathBuf>) -> impl FnOnce(E) -> Self
    where
        E: std::error::Error + Send + Sync + 'static,
    {
        let path = path.into();
        move |e| Self::Algorithm { path, source: Box::new(e) }
    }

    /// Wraps a serde_json error.
    pub fn json(e: serde_json::Error) -> Self {
        Self::Json(e.to_string())
    }

    /// Wraps an IO error with its path.
    pub fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| Self::Io { path, source }
    }
}

/// Shorthand for subcommand results.
pub type CliResult<T = ()> = Result<T, CliError>;
