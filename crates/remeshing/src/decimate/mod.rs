//! Quadric-error decimation (Garland & Heckbert 1997).
//!
//! Every vertex carries the quadric of its faces' planes (area weighted) and, with
//! [`DecimateParams::preserve_boundary`], of planes perpendicular to its boundary edges. Edges
//! are collapsed cheapest first to the point that minimises the sum of their endpoints'
//! quadrics (the best of the endpoints and the midpoint when that point is not unique), through a
//! priority queue whose entries are invalidated lazily by per-vertex stamps. A collapse is
//! refused when it would break the link condition (a non-manifold edge or vertex), pinch a
//! boundary, leave a vertex with a degenerate fan, flip a face or create a sliver.
//!
//! What is refused and what is handled: the input must be edge- and vertex-manifold and
//! consistently oriented (a non-orientable surface cannot be; re-orient an orientable one first);
//! open boundaries, several components, zero-area faces and unreferenced vertices (dropped from
//! the output) are handled. The run is sequential after a parallel set-up whose sums run in a
//! fixed order, and equal costs go to the lower vertex pair: the output does not depend on the
//! thread count.
//!
//! UVs and normals, per vertex or per corner with seams ([`decimate_seamed`]), enter the cost
//! through Hoppe's (1999) attribute quadrics over wedges (one attribute value per fan of corners
//! at a vertex) and get their optimal values at every new position; seam vertices collapse only
//! along their seam, so UV seams and normal creases survive (see `wedges.rs`). Colours are
//! interpolated along every collapsed edge.

mod engine;
mod heap;
mod quadric;
mod wedges;

use meridian_mesh_core::nalgebra::Vector3;
use meridian_mesh_core::seamed::{CornerAttribute, SeamedMesh};
use meridian_mesh_core::{TriMesh, VertexAttributes};

pub(crate) use engine::{Collapse, Engine, NONE};
pub use quadric::Quadric;

use crate::error::{RemeshError, Result};
use crate::report::QualityReport;

/// Settings of [`decimate`].
#[derive(Clone, Debug, PartialEq)]
pub struct DecimateParams {
    /// Stop once at most this many faces remain (at least 1, fewer than the input's).
    pub target_faces: usize,
    /// Refuse collapses whose RMS distance to their quadric's planes (`√(Q(p)/w)`, in mesh
    /// units) exceeds this; `f64::INFINITY` (the default) stops at the face count only.
    pub max_error: f64,
    /// Add a plane perpendicular to every boundary edge to its vertices' quadrics, so that open
    /// boundaries keep their shape (default on).
    pub preserve_boundary: bool,
    /// Weight of the boundary planes relative to the face planes (per squared edge length;
    /// default 1000).
    pub boundary_weight: f64,
    /// Weight of UV and normal differences against distances, attribute units per bounding-box
    /// diagonal (default 1: a change of the whole texture range costs as much as moving by the
    /// diagonal).
    pub attribute_weight: f64,
    /// Refuse a collapse that makes a face's quality `4√3·area/Σ edge²` (1 for an equilateral
    /// triangle) drop below this and below its value before (default 0.05; 0 disables).
    pub min_quality: f64,
    /// Measure the output against the input ([`Decimated::quality`]; default on): two BVHs
    /// and a closest-point query per vertex and face centroid, both ways.
    pub measure: bool,
}

impl Default for DecimateParams {
    fn default() -> Self {
        Self {
            target_faces: 1,
            max_error: f64::INFINITY,
            preserve_boundary: true,
            boundary_weight: 1000.0,
            attribute_weight: 1.0,
            min_quality: 0.05,
            measure: true,
        }
    }
}

impl DecimateParams {
    /// The default settings with a target face count.
    pub fn to_faces(target_faces: usize) -> Self {
        Self { target_faces, ..Self::default() }
    }

    /// Checks the settings against an input of `n_faces` faces.
    ///
    /// # Errors
    /// [`RemeshError::InvalidParameter`] naming the setting.
    pub fn check(&self, n_faces: usize) -> Result<()> {
        let bad = |name, reason: String| Err(RemeshError::InvalidParameter { name, reason });
        if self.target_faces == 0 {
            return bad("target_faces", "is 0; give at least 1 face".into());
        }
        if self.target_faces >= n_faces {
            return bad(
                "target_faces",
                format!(
                    "is {} but the input has {n_faces} faces; give fewer faces than the input",
                    self.target_faces
                ),
            );
        }
        if self.max_error.is_nan() || self.max_error < 0.0 {
            return bad("max_error", format!("is {}; give a distance ≥ 0", self.max_error));
        }
        if !(self.boundary_weight.is_finite() && self.boundary_weight >= 0.0) {
            return bad(
                "boundary_weight",
                format!("is {}; give a finite weight ≥ 0", self.boundary_weight),
            );
        }
        if !(self.attribute_weight.is_finite() && self.attribute_weight > 0.0) {
            return bad(
                "attribute_weight",
                format!("is {}; give a finite weight > 0", self.attribute_weight),
            );
        }
        if !(0.0..1.0).contains(&self.min_quality) {
            return bad("min_quality", format!("is {}; give a value in [0, 1)", self.min_quality));
        }
        Ok(())
    }
}

/// What [`decimate`] did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DecimationReport {
    /// Faces of the input.
    pub faces_before: usize,
    /// Faces of the output (the target, one less when the last collapse removed two, or more
    /// when no valid collapse within the error bound was left).
    pub faces_after: usize,
    /// Edge collapses applied.
    pub collapses: usize,
    /// Largest RMS quadric distance `√(Q(p)/w)` of an applied collapse, in mesh units.
    pub max_quadric_error: f64,
}

/// The decimated mesh (a [`TriMesh`] from [`decimate`], a [`SeamedMesh`] from
/// [`decimate_seamed`]) and its report.
#[derive(Clone, Debug)]
pub struct Decimated<M = TriMesh> {
    /// The output: the input's surviving vertices in their input order, then nothing else
    /// (unreferenced vertices are dropped); faces in input order.
    pub mesh: M,
    /// Counts and the largest error.
    pub report: DecimationReport,
    /// Distances to the input and the smallest angle (with [`DecimateParams::measure`]).
    pub quality: Option<QualityReport>,
}

/// Checks that `mesh` is something a collapse sequence keeps manifold.
pub(crate) fn check_input(mesh: &TriMesh) -> Result<()> {
    // Edge-manifold and consistently oriented (mesh-core's own errors name the edges).
    mesh.halfedges()?;
    let pinched = mesh.topology().non_manifold_vertices();
    if !pinched.is_empty() {
        let first = pinched.iter().copied().min().unwrap_or(0);
        return Err(RemeshError::NonManifoldVertices { count: pinched.len(), first });
    }
    Ok(())
}

/// Decimates `mesh` to `params.target_faces` faces by quadric-error edge collapses; its
/// per-vertex UVs and normals steer the collapses (attribute quadrics) and are carried over.
///
/// ```
/// use meridian_remeshing::decimate::{decimate, DecimateParams};
/// let sphere = meridian_mesh_core::shapes::icosphere(3)?; // 1280 faces
/// let out = decimate(&sphere, &DecimateParams::to_faces(200))?;
/// assert!(out.mesh.n_faces() <= 200 && out.mesh.n_faces() >= 199);
/// assert!(out.mesh.topology().is_closed() && out.mesh.topology().is_manifold());
/// assert!(out.quality.expect("measured").hausdorff < 0.05);
/// # Ok::<(), meridian_remeshing::RemeshError>(())
/// ```
///
/// # Errors
/// [`RemeshError::InvalidParameter`] for a bad setting ([`DecimateParams::check`]) or a
/// non-finite UV or normal; [`RemeshError::Mesh`] with `NotEdgeManifold` or
/// `InconsistentOrientation` (which includes non-orientable surfaces),
/// [`RemeshError::NonManifoldVertices`] for pinched vertices.
pub fn decimate(mesh: &TriMesh, params: &DecimateParams) -> Result<Decimated> {
    let (out, _) = run(&SeamedMesh::from_mesh(mesh.clone()), params, false)?;
    Ok(Decimated { mesh: out.mesh.into_mesh(), report: out.report, quality: out.quality })
}

/// [`decimate`] for a mesh with per-corner UVs and normals: the seams stay seams (their
/// vertices collapse only along them) and the output keeps its corner tables.
///
/// ```
/// use meridian_remeshing::decimate::{decimate_seamed, DecimateParams};
/// let torus = meridian_mesh_core::shapes::textured_torus(1.0, 0.4, 24, 12)?; // 576 faces
/// let out = decimate_seamed(&torus, &DecimateParams::to_faces(150))?;
/// assert!(out.mesh.mesh().n_faces() <= 150);
/// // The two seam circles (24 + 12 edges on the input) are still there, coarser.
/// assert!(!out.mesh.uv_seam_edges().is_empty());
/// # Ok::<(), meridian_remeshing::RemeshError>(())
/// ```
///
/// # Errors
/// As [`decimate`].
pub fn decimate_seamed(
    mesh: &SeamedMesh,
    params: &DecimateParams,
) -> Result<Decimated<SeamedMesh>> {
    let (out, _) = run(mesh, params, false)?;
    Ok(out)
}

/// Runs the engine and builds the output; returns the engine too when recording.
pub(crate) fn run<'p>(
    mesh: &SeamedMesh,
    params: &'p DecimateParams,
    record: bool,
) -> Result<(Decimated<SeamedMesh>, Engine<'p>)> {
    let welded = mesh.mesh();
    params.check(welded.n_faces())?;
    check_input(welded)?;
    let wedges = wedges::Wedges::new(mesh, params.attribute_weight);
    if let Some(w) = &wedges {
        if let Some(i) = w.values.iter().position(|v| v.iter().any(|x| !x.is_finite())) {
            return Err(RemeshError::InvalidParameter {
                name: "mesh attributes",
                reason: format!(
                    "attribute value {i} (a UV or normal) is not finite; fix or drop the \
                     file's UVs and normals"
                ),
            });
        }
    }
    let mut engine = Engine::new(welded, wedges, params, record);
    engine.run(params.target_faces);
    let output = output_mesh(welded, &engine)?;
    let report = DecimationReport {
        faces_before: welded.n_faces(),
        faces_after: output.mesh().n_faces(),
        collapses: engine.merges.len(),
        max_quadric_error: engine.max_error,
    };
    let quality =
        if params.measure { Some(QualityReport::measure(welded, output.mesh())?) } else { None };
    Ok((Decimated { mesh: output, report, quality }, engine))
}

/// The surviving vertices (input order) and faces (input order), the wedges' values as corner
/// UVs and normals, the colours interpolated along the collapse sequence.
fn output_mesh(mesh: &TriMesh, engine: &Engine<'_>) -> Result<SeamedMesh> {
    let (map, kept) = engine.vertex_numbering();
    let positions = kept.iter().map(|&v| engine.positions[v as usize]).collect();
    let alive: Vec<usize> = (0..engine.faces.len()).filter(|&f| engine.face_alive[f]).collect();
    let faces = alive.iter().map(|&f| engine.faces[f].map(|v| map[v as usize])).collect();
    let colors = replay(&mesh.attributes().colors, &engine.merges, &kept, |a, b, t| {
        let t = t as f32;
        std::array::from_fn(|i| a[i] + (b[i] - a[i]) * t)
    });
    let attributes = VertexAttributes { normals: None, uvs: None, colors };
    let welded = TriMesh::with_attributes(positions, faces, attributes)?;
    let Some(w) = &engine.wedges else { return Ok(SeamedMesh::from_mesh(welded)) };
    // Wedges renumbered in order of first use by the output faces.
    let mut number = vec![u32::MAX; w.values.len()];
    let mut used = Vec::new();
    let indices: Vec<[u32; 3]> = alive
        .iter()
        .map(|&f| {
            w.corners[f].map(|c| {
                if number[c as usize] == u32::MAX {
                    number[c as usize] = used.len() as u32;
                    used.push(c);
                }
                number[c as usize]
            })
        })
        .collect();
    let uvs = w.has_uv.then(|| {
        let values = used.iter().map(|&c| [w.values[c as usize][0], w.values[c as usize][1]]);
        CornerAttribute::new(values.collect(), indices.clone())
    });
    let normals = w.has_normal.then(|| {
        let i = if w.has_uv { 2 } else { 0 };
        let values = used.iter().map(|&c| {
            let v = &w.values[c as usize];
            Vector3::new(v[i], v[i + 1], v[i + 2])
        });
        CornerAttribute::new(values.collect(), indices.clone())
    });
    Ok(SeamedMesh::new(welded, uvs.transpose()?, normals.transpose()?)?)
}

/// Replays the collapses on a per-vertex attribute and keeps the surviving vertices' values.
fn replay<T: Copy>(
    values: &Option<Vec<T>>,
    merges: &[(u32, u32, f64)],
    kept: &[u32],
    lerp: impl Fn(T, T, f64) -> T,
) -> Option<Vec<T>> {
    let mut v = values.clone()?;
    for &(a, b, t) in merges {
        v[a as usize] = lerp(v[a as usize], v[b as usize], t);
    }
    Some(kept.iter().map(|&k| v[k as usize]).collect())
}

impl Engine<'_> {
    /// The map from input vertices to output vertices (`u32::MAX` for removed and
    /// unreferenced ones) and the surviving input vertices in order.
    pub(crate) fn vertex_numbering(&self) -> (Vec<u32>, Vec<u32>) {
        let mut map = vec![u32::MAX; self.vertex_alive.len()];
        let mut kept = Vec::new();
        for (v, _) in self.vertex_alive.iter().enumerate().filter(|(_, a)| **a) {
            map[v] = kept.len() as u32;
            kept.push(v as u32);
        }
        (map, kept)
    }
}

#[cfg(test)]
pub(crate) mod tests;
