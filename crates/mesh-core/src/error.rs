//! The one error type of `meridian-mesh-core`.

use std::path::PathBuf;

/// Everything that can go wrong when building, reading, writing or querying a mesh.
///
/// Messages are lowercase and name the offending element, so that the CLI can print one line.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MeshError {
    /// The mesh has no faces (or no vertices).
    #[error("the mesh is empty: {what}")]
    Empty {
        /// What was empty ("no faces", "no vertices").
        what: &'static str,
    },
    /// A vertex position is NaN or infinite.
    #[error("vertex {vertex} has a non-finite coordinate")]
    NonFinitePosition {
        /// Index of the vertex.
        vertex: usize,
    },
    /// A face refers to a vertex that does not exist.
    #[error("face {face} refers to vertex {index}, but the mesh has {n_vertices} vertices")]
    IndexOutOfRange {
        /// Index of the face.
        face: usize,
        /// The bad vertex index.
        index: i64,
        /// Number of vertices.
        n_vertices: usize,
    },
    /// A face uses the same vertex twice (a combinatorially degenerate triangle).
    #[error("face {face} uses vertex {vertex} more than once")]
    RepeatedIndex {
        /// Index of the face.
        face: usize,
        /// The repeated vertex.
        vertex: u32,
    },
    /// An array has the wrong length (a per-vertex attribute, per-point normals, new positions).
    /// Every crate names this condition `LengthMismatch { what, expected, got }`.
    #[error("`{what}` has {got} entries, expected {expected}")]
    LengthMismatch {
        /// Which array (the attribute's name).
        what: &'static str,
        /// Expected length (the vertex count).
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// More vertices than a `u32` index can address.
    #[error("{n} vertices do not fit in u32 indices")]
    TooManyVertices {
        /// Number of vertices.
        n: usize,
    },
    /// A polygon could not be triangulated (fewer than three vertices).
    #[error("polygon {polygon} has {n} vertices; a face needs at least 3")]
    PolygonTooSmall {
        /// Index of the polygon in the input.
        polygon: usize,
        /// Its vertex count.
        n: usize,
    },
    /// An operation needs an edge-manifold mesh; these edges have more than two faces.
    #[error(
        "the mesh is not edge-manifold: {} edge(s) have more than two faces{}",
        edges.len(),
        first_edge(edges)
    )]
    NotEdgeManifold {
        /// Offending edges as vertex pairs.
        edges: Vec<[u32; 2]>,
    },
    /// An operation needs consistently oriented faces; these edges are traversed in the same
    /// direction by both of their faces.
    #[error(
        "the faces are not consistently oriented: {} edge(s) are traversed the same way by both \
         faces{}; re-orient the mesh (topology::reorient, `meridian convert --reorient`)",
        edges.len(),
        first_edge(edges)
    )]
    InconsistentOrientation {
        /// Offending edges as vertex pairs.
        edges: Vec<[u32; 2]>,
    },
    /// Reading or writing a file failed at the operating-system level.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A file's content is malformed.
    #[error("{}: {location}: {message}", path.display())]
    Parse {
        /// The file (or a stand-in name for in-memory data).
        path: PathBuf,
        /// Where: "line 12", "face 3", "byte 1024", ...
        location: String,
        /// What is wrong.
        message: String,
    },
    /// The file extension or content names no format we read or write.
    #[error("{}: unsupported format: {message}", path.display())]
    UnsupportedFormat {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// A query point (or ray origin) has a NaN or infinite coordinate.
    #[error("query {index} has a non-finite coordinate")]
    NonFiniteQuery {
        /// Index of the query in the batch (0 for a single query).
        index: usize,
    },
    /// A coordinate beyond the safe range of [`crate::geometry::range`].
    #[error(
        "{what} {index} has a coordinate of magnitude {magnitude:e}, beyond the safe range \
         |x| <= 1e75 (where squared lengths, areas and volumes stay finite); rescale the input"
    )]
    OutOfRange {
        /// "vertex", "query" or "point".
        what: &'static str,
        /// Its index.
        index: usize,
        /// Its largest coordinate magnitude.
        magnitude: f64,
    },
    /// A mesh or point set so small that squared areas underflow ([`crate::geometry::range`]).
    #[error(
        "the input spans only {extent:e}, below the safe extent 1e-75 (where squared areas \
         underflow to zero); rescale the input"
    )]
    TooSmall {
        /// The largest side of its bounding box.
        extent: f64,
    },
    /// A point set given to a spatial index or sampler is empty.
    #[error("the point set is empty")]
    EmptyPointSet,
    /// A normal of a point cloud (or given for one) is zero, NaN or infinite, so it has no
    /// direction to normalise to.
    #[error(
        "normal {index} is zero or non-finite; give a non-zero finite normal or estimate normals"
    )]
    InvalidNormal {
        /// Index of the point.
        index: usize,
    },
    /// An operation needs a point cloud with normals, and this one has none.
    #[error(
        "the point cloud has no normals: read them from the file or estimate them \
         (point_cloud::PointCloud::with_estimated_normals, `meridian normals`)"
    )]
    MissingNormals,
    /// A colour of a point cloud has a NaN or infinite component.
    #[error("colour {index} has a non-finite component")]
    NonFiniteColor {
        /// Index of the point.
        index: usize,
    },
    /// The neighbourhood of a point does not define a plane (fewer than three neighbours, or all
    /// of them coincident), so its normal cannot be estimated.
    #[error(
        "point {index}: its {neighbours} neighbour(s) do not span a plane, so its normal is \
         undefined (use more neighbours or a larger radius)"
    )]
    DegenerateNeighbourhood {
        /// Index of the point.
        index: usize,
        /// Neighbours found (the point itself included).
        neighbours: usize,
    },
    /// A ray has a zero (or non-finite) direction.
    #[error("ray {index} has a zero or non-finite direction")]
    ZeroDirection {
        /// Index of the ray in the batch (0 for a single ray).
        index: usize,
    },
    /// A regular grid has a zero dimension (or is too small to hold a cell).
    #[error("a grid of {}×{}×{} points has a dimension below 2", dims[0], dims[1], dims[2])]
    GridDimension {
        /// Points along x, y and z.
        dims: [usize; 3],
    },
    /// A scalar field sample is NaN or infinite.
    #[error("field value {index} is not finite")]
    NonFiniteValue {
        /// Flat index of the sample (x + nx·(y + ny·z)).
        index: usize,
    },
    /// An operation needs a closed mesh (every edge with exactly two faces).
    #[error(
        "the mesh is not closed: {boundary_edges} boundary edge(s), {non_manifold_edges} non-manifold edge(s)"
    )]
    NotClosed {
        /// Edges with one face.
        boundary_edges: usize,
        /// Edges with more than two faces.
        non_manifold_edges: usize,
    },
    /// The mesh has zero total area, so area-weighted sampling is undefined.
    #[error("the mesh has zero total area")]
    ZeroArea,
    /// An argument is out of its valid range.
    #[error("invalid argument: {0}")]
    InvalidArgument(String),
    /// A named parameter is out of its valid range (the shape every crate's parameter errors
    /// share: the parameter's name and what is wrong with its value).
    #[error("invalid parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter (a field of a `…Params`, or a command-line option).
        name: &'static str,
        /// What is wrong and what would be accepted.
        reason: String,
    },
    /// A computation would need more memory than the limit; nothing was allocated
    /// (see [`crate::memory`]).
    #[error(
        "{what} needs about {}, more than {limit_source} ({}); {remedy}, or raise the limit \
         ({knob}) if the memory is there",
        crate::memory::human(u128::from(*needed)),
        crate::memory::human(u128::from(*limit))
    )]
    OutOfMemory {
        /// What needed it ("a 1000³ grid of queries").
        what: String,
        /// Bytes needed (an estimate of the peak arrays; `u64::MAX` for anything beyond).
        needed: u64,
        /// The limit in bytes.
        limit: u64,
        /// Where the limit comes from ("the memory available", "the limit set").
        limit_source: &'static str,
        /// What shrinks the need ("lower the grid resolution").
        remedy: &'static str,
        /// How to raise the limit in the caller's front end ([`crate::memory::set_limit_knob`]).
        knob: &'static str,
    },
}

/// `" (first: vertices 3–7)"` for a message about edges given as vertex pairs, empty for none.
pub fn first_edge(edges: &[[u32; 2]]) -> String {
    edges.first().map_or(String::new(), |[a, b]| format!(" (first: between vertices {a} and {b})"))
}

/// `" (first: 3, 8, 11)"` for a message about elements, up to `shown` of them, empty for none.
pub fn first_items<T: std::fmt::Display>(items: &[T], shown: usize) -> String {
    if items.is_empty() {
        return String::new();
    }
    let list: Vec<String> = items.iter().take(shown).map(ToString::to_string).collect();
    let more = if items.len() > shown { ", ..." } else { "" };
    format!(" (first: {}{more})", list.join(", "))
}

/// Shorthand for `Result<T, MeshError>`.
pub type Result<T, E = MeshError> = std::result::Result<T, E>;
