//! The registration error.

use meridian_mesh_core::MeshError;

/// Which input an error is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// The shape that is moved.
    Source,
    /// The shape it is moved onto.
    Target,
}

impl std::fmt::Display for Role {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Role::Source => "source",
            Role::Target => "target",
        })
    }
}

/// Why a registration could not run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RegistrationError {
    /// The input has no points (or no faces).
    #[error("{0} is empty")]
    Empty(Role),
    /// Fewer than three points: a rigid motion is not determined.
    #[error("{role} has {n} points; registration needs at least 3")]
    TooFewPoints {
        /// Which input.
        role: Role,
        /// How many points it has.
        n: usize,
    },
    /// Every point lies on one line: the rotation about that line is not determined.
    #[error("all points of the {0} are collinear")]
    Collinear(Role),
    /// A coordinate (or normal) is NaN or infinite.
    #[error("{role} point {index} has a NaN or infinite coordinate")]
    NonFinite {
        /// Which input.
        role: Role,
        /// Index of the first bad point.
        index: usize,
    },
    /// Point-to-plane needs target normals, the target cloud has none and estimation is off.
    #[error(
        "point-to-plane needs target normals: the target cloud has none and normal estimation is disabled"
    )]
    MissingNormals,
    /// The normals do not match the points one to one.
    #[error("{what} has {got} entries, expected {expected} (one per point)")]
    LengthMismatch {
        /// Which array (`target normals`).
        what: &'static str,
        /// Expected length (the point count).
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// A parameter is out of its valid range (the shape shared by every crate).
    #[error("invalid parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter (a field of the `…Params`).
        name: &'static str,
        /// What is wrong and what would be accepted.
        reason: String,
    },
    /// No source point has a correspondence within the maximum distance.
    #[error("no correspondences within the maximum distance at iteration {iteration}")]
    NoCorrespondences {
        /// The iteration (0 = the initial pose).
        iteration: usize,
    },
    /// An error of the mesh layer (sampling, spatial queries).
    #[error(transparent)]
    Mesh(#[from] MeshError),
}

/// Shorthand for registration results.
pub type Result<T, E = RegistrationError> = std::result::Result<T, E>;
