//! The one error type of `meridian-deformation`.

use meridian_mesh_core::MeshError;
use meridian_operators::OperatorsError;

/// Everything that can go wrong while deforming a mesh.
///
/// Messages are lowercase and name the offending element (vertex, line, iteration), so that the
/// CLI can print them as one line.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DeformError {
    /// Building or validating a mesh failed.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// Assembling an operator or solving with it failed in `meridian-operators` (degenerate
    /// faces in the cotangent Laplacian, a factorisation that broke down).
    #[error(transparent)]
    Operators(#[from] OperatorsError),
    /// No handle vertex was given: every vertex would be free and the problem has no unique
    /// answer.
    #[error("no handles: give at least one handle vertex")]
    NoHandles,
    /// A handle names a vertex the mesh does not have.
    #[error("handle {index} names vertex {vertex}, but the mesh has {n_vertices} vertices")]
    HandleOutOfRange {
        /// Position of the handle in the caller's list.
        index: usize,
        /// The vertex it names.
        vertex: u64,
        /// Vertex count of the mesh.
        n_vertices: usize,
    },
    /// One vertex is given twice with different targets.
    #[error(
        "vertex {vertex} is given twice with different targets ({} {} {} and {} {} {}); keep one",
        first[0], first[1], first[2], second[0], second[1], second[2]
    )]
    ConflictingHandle {
        /// The vertex.
        vertex: u32,
        /// The first target.
        first: [f64; 3],
        /// The second target.
        second: [f64; 3],
    },
    /// A solver was built with one handle vertex listed twice (deduplicate first, e.g. with
    /// [`crate::handles::split_handles`]).
    #[error(
        "vertex {vertex} is listed twice among the handle vertices (positions {first} and {second})"
    )]
    DuplicateHandle {
        /// The vertex.
        vertex: u32,
        /// First position in the list.
        first: usize,
        /// Second position in the list.
        second: usize,
    },
    /// A handle target is NaN or infinite.
    #[error("the target of handle {index} (vertex {vertex}) is not finite")]
    NonFiniteTarget {
        /// Position of the handle in the caller's list.
        index: usize,
        /// The vertex.
        vertex: u32,
    },
    /// The number of targets differs from the number of handles the solver was built for.
    #[error("{got} targets given for {expected} handles")]
    TargetCount {
        /// Handles of the solver.
        expected: usize,
        /// Targets given.
        got: usize,
    },
    /// A connected component has no handle and [`Unhandled::Error`](crate::Unhandled::Error)
    /// was asked for.
    #[error(
        "the mesh component containing vertex {vertex} ({n_vertices} vertices) has no handle: \
         add a handle there, or let it stay in place (Unhandled::Stay)"
    )]
    UnhandledComponent {
        /// Lowest vertex of the component.
        vertex: u32,
        /// Vertices of the component.
        n_vertices: usize,
    },
    /// A line of a handle file could not be read.
    #[error("handle file line {line}: {reason}")]
    HandleFile {
        /// 1-based line number.
        line: usize,
        /// What is wrong, and what is expected (`vertex x y z`).
        reason: String,
    },
    /// A line of a skeleton (`.tgf`) file could not be read.
    #[error("skeleton file line {line}: {reason}")]
    SkeletonFile {
        /// 1-based line number (0 for the file as a whole).
        line: usize,
        /// What is wrong, and what is expected.
        reason: String,
    },
    /// A line of a pose file could not be read.
    #[error("pose file line {line}: {reason}")]
    PoseFile {
        /// 1-based line number.
        line: usize,
        /// What is wrong, and what is expected.
        reason: String,
    },
    /// A bone has no mesh vertex within the tolerance, so nothing ties the mesh to it.
    #[error(
        "bone {bone} (joints {from} to {to}) touches no mesh vertex within {tolerance:e}: move \
         the skeleton onto the mesh's vertices or raise the bone tolerance"
    )]
    BoneOffMesh {
        /// Bone index (0-based, file order).
        bone: usize,
        /// Its first joint (0-based).
        from: u32,
        /// Its second joint (0-based).
        to: u32,
        /// The distance tolerance used.
        tolerance: f64,
    },
    /// A bone transform is not a rotation plus a translation, which dual quaternion skinning
    /// needs.
    #[error(
        "the transform of bone {bone} is not rigid ({reason}); dual quaternion skinning needs \
         rotations, use linear blend skinning for general affine maps"
    )]
    NonRigidTransform {
        /// Bone index.
        bone: usize,
        /// What is wrong (deviation from orthonormality, a reflection, a non-unit quaternion).
        reason: String,
    },
    /// Two inputs disagree in size (weights and vertices, transforms and bones, cage and its
    /// deformed copy).
    #[error("{what}: expected {expected}, got {got}")]
    LengthMismatch {
        /// What was counted.
        what: &'static str,
        /// The count the other input implies.
        expected: usize,
        /// The count given.
        got: usize,
    },
    /// A cage mesh cannot enclose anything: it has holes, non-manifold edges, flipped faces.
    #[error("invalid cage: {reason}")]
    InvalidCage {
        /// What is wrong and what to change.
        reason: String,
    },
    /// A point lies outside the cage and points outside were not allowed.
    #[error(
        "point {point} lies outside the cage (winding number {winding:.3}): enlarge the cage, or \
         allow points outside (mean value coordinates extend there)"
    )]
    OutsideCage {
        /// Index of the point (mesh vertex).
        point: usize,
        /// The cage's winding number at the point (1 inside, 0 outside).
        winding: f64,
    },
    /// A parameter is out of its valid range (the shape shared by every crate).
    #[error("invalid parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter (a field of the `…Params`).
        name: &'static str,
        /// What is wrong and what would be accepted.
        reason: String,
    },
    /// A computation produced a non-finite value; the positions are not returned.
    #[error("{what} became non-finite at iteration {iteration}")]
    NonFinite {
        /// What became non-finite.
        what: &'static str,
        /// Iteration at which it happened (0 for a direct solve).
        iteration: usize,
    },
}

/// Shorthand for `Result<T, DeformError>`.
pub type Result<T, E = DeformError> = std::result::Result<T, E>;
