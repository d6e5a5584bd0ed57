//! Isotropic remeshing (Botsch & Kobbelt 2004, "A remeshing approach to multiresolution
//! modeling"): every iteration splits the edges longer than 4/3·L, collapses those shorter than
//! 4/5·L (never creating an edge longer than 4/3·L), flips edges towards valence 6 (4 on the
//! boundary), moves vertices by tangential area-weighted Laplacian smoothing and projects them
//! back onto the input through mesh-core's BVH.
//!
//! Feature edges (a dihedral angle above [`IsotropicParams::feature_angle`]) and boundary edges
//! are *locked*: never flipped, never collapsed across; they may be split, and their halves stay
//! locked. A vertex on exactly two locked edges slides along its feature line; a vertex on one
//! or more than two (a corner, a crease's end) stays where it is.
//!
//! Every pass is sequential over edges in index order, or parallel with one output per vertex,
//! so the result is the same for any thread count.
//!
//! ```
//! use meridian_remeshing::isotropic::{isotropic_remesh, IsotropicParams, Target};
//! let sphere = meridian_mesh_core::shapes::icosphere(3)?;
//! let out = isotropic_remesh(&sphere, &IsotropicParams::new(Target::EdgeLength(0.2)))?;
//! assert!(out.mesh.topology().is_closed() && out.mesh.topology().is_manifold());
//! let q = out.quality.expect("measured by default");
//! assert!(q.min_angle > 20.0 && q.faces_after < q.faces_before);
//! # Ok::<(), meridian_remeshing::RemeshError>(())
//! ```

pub(crate) mod passes;
#[cfg(test)]
mod tests;

use meridian_mesh_core::geometry::{dihedral_angles, total_area};
use meridian_mesh_core::memory::MemoryNeed;
use meridian_mesh_core::spatial::MeshBvh;
use meridian_mesh_core::{MeshError, TriMesh};

use crate::editable::{BYTES_PER_FACE, EditMesh};
use crate::error::{RemeshError, Result};
use crate::report::QualityReport;

/// The target density of [`isotropic_remesh`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Target {
    /// Target edge length L, in the units of the mesh.
    EdgeLength(f64),
    /// About this many faces: L is that of equilateral triangles tiling the input's area.
    Faces(usize),
}

/// Parameters of [`isotropic_remesh`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IsotropicParams {
    /// Target edge length or face count.
    pub target: Target,
    /// Split–collapse–flip–smooth–project rounds (PyMeshLab's default is 10, CGAL's 1).
    pub iterations: usize,
    /// Edges whose faces' normals differ by more than this many degrees are kept as features
    /// (PyMeshLab's `featuredeg` default, 30°); `None` locks only the boundary.
    pub feature_angle: Option<f64>,
    /// Measure the output against the input ([`Remeshed::quality`]; default on): two BVHs and
    /// a closest-point query per vertex and face centroid, both ways.
    pub measure: bool,
}

impl IsotropicParams {
    /// 10 iterations, 30° features, measured.
    pub fn new(target: Target) -> Self {
        Self { target, iterations: 10, feature_angle: Some(30.0), measure: true }
    }
}

/// The result of [`isotropic_remesh`].
#[derive(Clone, Debug)]
pub struct Remeshed {
    /// The remeshed surface (manifold and consistently oriented as its input).
    pub mesh: TriMesh,
    /// The edge length that was targeted (from [`Target::Faces`], the converted one).
    pub edge_length: f64,
    /// Locked (feature and boundary) edges of the input.
    pub feature_edges: usize,
    /// Faces, angles and distances to the input (with [`IsotropicParams::measure`]).
    pub quality: Option<QualityReport>,
}

/// Remeshes `mesh` towards equilateral triangles of the target size (see the module docs).
///
/// # Errors
/// [`RemeshError::InvalidParameter`] for an edge length that is not positive and finite, a face
/// target of 0, 0 iterations or a feature angle outside [0°, 180°];
/// [`MeshError::OutOfMemory`] when the target would need more faces than memory allows;
/// [`MeshError::NotEdgeManifold`], [`MeshError::InconsistentOrientation`] and
/// [`RemeshError::NonManifoldVertices`] for input whose connectivity cannot be edited (repair
/// it first; unreferenced vertices are dropped, boundaries are kept).
pub fn isotropic_remesh(mesh: &TriMesh, params: &IsotropicParams) -> Result<Remeshed> {
    let area = total_area(mesh);
    let length = target_length(params.target, area)?;
    if params.iterations == 0 {
        return Err(RemeshError::InvalidParameter {
            name: "iterations",
            reason: "must be at least 1".into(),
        });
    }
    if let Some(a) = params.feature_angle
        && !(0.0..=180.0).contains(&a)
    {
        return Err(RemeshError::InvalidParameter {
            name: "feature_angle",
            reason: format!("{a}° is not an angle between 0° and 180°"),
        });
    }
    // Also catches a NaN area (non-finite positions are refused by `TriMesh` already).
    if area.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return Err(MeshError::Empty { what: "no face has a positive area" }.into());
    }
    // Equilateral triangles of side 4/5·L (the shortest edge kept) bound the face count.
    let faces = area / (3f64.sqrt() / 4.0 * (0.8 * length).powi(2));
    let budget = (faces.max(mesh.n_faces() as f64) * 2.0).min(1e30);
    MemoryNeed::new(
        format!("isotropic remeshing to edge length {length}"),
        "raise the edge length or lower the face target",
    )
    .items(budget as u128, BYTES_PER_FACE)
    .check()?;
    // The split pass stops at the checked budget: 3 edges per 2 faces on a closed surface.
    let max_edges = (budget * 1.5) as usize;

    let dihedral = dihedral_angles(mesh);
    let threshold = params.feature_angle.map(f64::to_radians);
    let locked = |e: usize| match (threshold, dihedral[e]) {
        (Some(t), Some(d)) => d.abs() > t,
        _ => false,
    };
    let mut edit = EditMesh::new(mesh, locked)?;
    let feature_edges = (0..edit.n_edge_slots() as u32).filter(|&e| edit.is_locked(e)).count();
    let reference = MeshBvh::new(mesh);
    let mut work = passes::Work::default();
    for _ in 0..params.iterations {
        passes::split_long_edges(&mut edit, 4.0 / 3.0 * length, max_edges);
        passes::collapse_short_edges(&mut edit, 0.8 * length, 4.0 / 3.0 * length);
        passes::equalize_valences(&mut edit);
        passes::tangential_relaxation(&mut edit, &mut work);
        passes::project(&mut edit, &reference, &mut work)?;
    }
    let out = edit.to_trimesh(false)?;
    let quality = if params.measure { Some(QualityReport::measure(mesh, &out)?) } else { None };
    Ok(Remeshed { mesh: out, edge_length: length, feature_edges, quality })
}

/// The edge length of `target` on a surface of `area`.
fn target_length(target: Target, area: f64) -> Result<f64> {
    match target {
        Target::EdgeLength(l) if l.is_finite() && l > 0.0 => Ok(l),
        Target::EdgeLength(l) => Err(RemeshError::InvalidParameter {
            name: "edge_length",
            reason: format!("{l} is not a positive finite length"),
        }),
        Target::Faces(0) => Err(RemeshError::InvalidParameter {
            name: "faces",
            reason: "a face target of 0 leaves no surface; ask for at least 1 face".into(),
        }),
        // N equilateral triangles of side L cover N·√3/4·L².
        Target::Faces(n) => Ok((4.0 * area / (3f64.sqrt() * n as f64)).sqrt()),
    }
}
