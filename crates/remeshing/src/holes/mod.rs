//! Hole filling (Liepa 2003, "Filling holes in meshes"): every boundary loop of at most
//! [`FillParams::max_edges`] edges is closed by its minimum-weight triangulation
//! (`triangulate`), the patch is refined to the edge length around the hole (splits of its
//! interior edges, valence flips and tangential relaxation, the loop itself untouched), and the
//! new vertices are faired by the fairing crate's bi-Laplacian with every other vertex fixed, so
//! the patch continues the surrounding surface's curvature.
//!
//! Longer loops are kept as the real boundaries of an open surface; loops that pass a vertex
//! twice (two holes touching at a pinched vertex) or whose every triangulation would repeat an
//! existing edge are left open, each with its reason in [`Filled::holes`]. The original vertices
//! keep their indices; new ones follow.
//!
//! ```
//! use meridian_remeshing::holes::{fill_holes, FillParams};
//! let sphere = meridian_mesh_core::shapes::icosphere(3)?;
//! // Punch a hole: drop the faces around the north pole.
//! let faces: Vec<[u32; 3]> = sphere.faces().iter().copied()
//!     .filter(|f| f.iter().all(|&v| sphere.positions()[v as usize].z < 0.9)).collect();
//! let holed = meridian_mesh_core::TriMesh::new(sphere.positions().to_vec(), faces)?;
//! let out = fill_holes(&holed, &FillParams::default())?;
//! assert!(out.mesh.topology().is_closed() && out.mesh.topology().is_manifold());
//! assert_eq!(out.filled(), 1);
//! # Ok::<(), meridian_remeshing::RemeshError>(())
//! ```

#[cfg(test)]
mod tests;
mod triangulate;

use meridian_fairing::bilaplacian::{BiLaplacianParams, bilaplacian_fairing};
use meridian_mesh_core::TriMesh;
use meridian_mesh_core::memory::MemoryNeed;
use meridian_mesh_core::nalgebra::Point3;

use crate::editable::{BYTES_PER_FACE, EditMesh};
use crate::error::{RemeshError, Result};
use crate::isotropic::passes;
use crate::report::QualityReport;
use triangulate::{NoTriangulation, table_bytes, triangulate_loop};

/// Parameters of [`fill_holes`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FillParams {
    /// Loops with more boundary edges than this stay open (the real boundaries of an open
    /// surface). The triangulation costs O(n³) time and O(n²) memory per loop of n edges.
    pub max_edges: usize,
    /// Refine each patch to the surrounding edge length (else keep the coarse triangulation).
    pub refine: bool,
    /// Fair the new vertices by the bi-Laplacian (else leave them where refinement put them).
    pub fair: bool,
}

impl Default for FillParams {
    /// Loops up to 1000 edges, refined and faired.
    fn default() -> Self {
        Self { max_edges: 1000, refine: true, fair: true }
    }
}

/// Why a boundary loop was left open.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum SkipReason {
    /// More edges than [`FillParams::max_edges`]: kept as a boundary of the surface.
    TooLarge,
    /// The loop passes this vertex more than once (holes touching at a pinched vertex); split
    /// the vertex to fill them separately.
    NotSimple {
        /// The repeated vertex.
        vertex: u32,
    },
    /// The loop is not closed (only on non-manifold input).
    Open,
    /// Every triangulation of the loop would repeat an edge the mesh already has.
    ExistingEdges,
}

/// What happened to one boundary loop.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HoleOutcome {
    /// Closed by a patch.
    Filled {
        /// Faces of the patch.
        faces: usize,
        /// Vertices the refinement added inside it.
        new_vertices: usize,
    },
    /// Left open.
    Skipped(SkipReason),
}

/// One boundary loop of the input and its outcome.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Hole {
    /// Boundary edges of the loop.
    pub edges: usize,
    /// Its lowest vertex index (to find it in the input).
    pub first_vertex: u32,
    /// Filled or why not.
    pub outcome: HoleOutcome,
}

/// The result of [`fill_holes`].
#[derive(Clone, Debug)]
pub struct Filled {
    /// The mesh with its patches (input vertices first, in their order).
    pub mesh: TriMesh,
    /// Every boundary loop of the input, in mesh-core's loop order.
    pub holes: Vec<Hole>,
    /// Faces, angles and distances against the input.
    pub report: QualityReport,
}

impl Filled {
    /// Number of loops closed.
    pub fn filled(&self) -> usize {
        self.holes.iter().filter(|h| matches!(h.outcome, HoleOutcome::Filled { .. })).count()
    }
}

/// Fills the holes of `mesh` (see the module docs).
///
/// # Errors
/// [`RemeshError::InvalidParameter`] for `max_edges < 3`;
/// [`meridian_mesh_core::MeshError::NotEdgeManifold`] and
/// [`meridian_mesh_core::MeshError::InconsistentOrientation`] for input whose loops have no
/// consistent direction; [`meridian_mesh_core::MeshError::OutOfMemory`] when a loop's tables
/// would not fit; [`RemeshError::Fairing`] when the fairing solve fails.
pub fn fill_holes(mesh: &TriMesh, params: &FillParams) -> Result<Filled> {
    if params.max_edges < 3 {
        return Err(RemeshError::InvalidParameter {
            name: "max_edges",
            reason: format!("{} cannot hold a hole (the smallest has 3 edges)", params.max_edges),
        });
    }
    // Half-edges exist only for edge-manifold, consistently oriented meshes: then every loop has
    // one direction to continue.
    mesh.halfedges()?;
    let mut positions = mesh.positions().to_vec();
    let mut faces = mesh.faces().to_vec();
    let mut new_vertices: Vec<u32> = Vec::new();
    let mut holes = Vec::new();
    let mut seen = vec![false; mesh.n_vertices()];
    for l in mesh.topology().boundary_loops() {
        let first_vertex = l.vertices.iter().copied().min().unwrap_or(0);
        let mut hole = |outcome| holes.push(Hole { edges: l.edges.len(), first_vertex, outcome });
        if !l.closed {
            hole(HoleOutcome::Skipped(SkipReason::Open));
            continue;
        }
        if l.edges.len() > params.max_edges {
            hole(HoleOutcome::Skipped(SkipReason::TooLarge));
            continue;
        }
        if let Some(v) = repeated(&l.vertices, &mut seen) {
            hole(HoleOutcome::Skipped(SkipReason::NotSimple { vertex: v }));
            continue;
        }
        let (count, each) = table_bytes(l.vertices.len());
        MemoryNeed::new(
            format!("triangulating a hole of {} edges", l.edges.len()),
            "lower max_edges",
        )
        .items(count, each)
        .check()?;
        let patch = match triangulate_loop(mesh, &l.vertices) {
            Ok(p) => p,
            Err(NoTriangulation::ExistingEdges) => {
                hole(HoleOutcome::Skipped(SkipReason::ExistingEdges));
                continue;
            }
        };
        let (patch_faces, added) = if params.refine {
            refine_patch(mesh, &l.vertices, &patch, &mut positions)?
        } else {
            (patch, Vec::new())
        };
        hole(HoleOutcome::Filled { faces: patch_faces.len(), new_vertices: added.len() });
        faces.extend(patch_faces);
        new_vertices.extend(added);
    }
    let mut out = TriMesh::new(positions, faces)?;
    if params.fair && !new_vertices.is_empty() {
        out = bilaplacian_fairing(&out, &new_vertices, &BiLaplacianParams::default())?;
    }
    let report = QualityReport::measure(mesh, &out)?;
    Ok(Filled { mesh: out, holes, report })
}

/// The first vertex that appears twice in `vertices` (`seen` is all false on entry and on exit).
fn repeated(vertices: &[u32], seen: &mut [bool]) -> Option<u32> {
    let mut found = None;
    for &v in vertices {
        if seen[v as usize] {
            found = Some(v);
            break;
        }
        seen[v as usize] = true;
    }
    for &v in vertices {
        seen[v as usize] = false;
    }
    found
}

/// Split–flip–relax rounds of a patch's refinement (each splits every long edge once, so 2³²
/// is more than any hole of a few thousand edges needs).
const PATCH_ROUNDS: usize = 32;

/// Refines one patch to the mean edge length at its loop: the patch alone becomes an editable
/// disk (loop vertices first), its interior edges are split, flipped and relaxed, and its faces
/// come back in mesh indices with the new vertices appended to `positions`.
fn refine_patch(
    mesh: &TriMesh,
    loop_vertices: &[u32],
    patch: &[[u32; 3]],
    positions: &mut Vec<Point3<f64>>,
) -> Result<(Vec<[u32; 3]>, Vec<u32>)> {
    let n = loop_vertices.len();
    // The loop's vertices by mesh index, with their place in the loop (a lookup sized by the
    // loop, not by the mesh: the patch's faces use loop vertices only).
    let mut local: Vec<(u32, u32)> =
        loop_vertices.iter().enumerate().map(|(i, &v)| (v, i as u32)).collect();
    local.sort_unstable();
    let sorted: Vec<u32> = local.iter().map(|&(v, _)| v).collect();
    let length = surrounding_edge_length(mesh, loop_vertices, &sorted);
    // A vertex off the loop (never made by the triangulation) maps out of range, which
    // `TriMesh::new` below refuses with a typed error.
    let place = |v: u32| sorted.binary_search(&v).map_or(u32::MAX, |i| local[i].1);
    let local_faces: Vec<[u32; 3]> = patch.iter().map(|f| f.map(place)).collect();
    let local_positions: Vec<Point3<f64>> =
        loop_vertices.iter().map(|&v| mesh.positions()[v as usize]).collect();
    let disk = TriMesh::new(local_positions, local_faces)?;
    // Faces of the target size covering the coarse patch, and a budget of four times that for
    // the split passes (they also make the slivers that the flips then remove).
    let area = meridian_mesh_core::geometry::total_area(&disk);
    let faces = (area / (3f64.sqrt() / 4.0 * length * length)).min(1e30);
    let budget = (4.0 * faces).max(2.0 * patch.len() as f64);
    MemoryNeed::new(
        format!("refining the patch of a hole of {n} edges"),
        "lower max_edges or fill without refinement",
    )
    .items(budget as u128, BYTES_PER_FACE)
    .check()?;
    let max_edges = (budget * 1.5) as usize;
    let mut edit = EditMesh::new(&disk, |_| false)?;
    let mut work = passes::Work::default();
    // The loop's edges are boundary edges of the disk, hence locked: refinement leaves them.
    // Split, then flip and relax, until a round splits nothing: flips between rounds keep the
    // triangles from thinning, so the count follows the area (Liepa's refinement alternates
    // subdivision and edge relaxation the same way).
    for _ in 0..PATCH_ROUNDS {
        let splits = passes::split_unlocked_edges(&mut edit, 4.0 / 3.0 * length, max_edges);
        passes::equalize_valences(&mut edit);
        passes::relax_free_vertices(&mut edit, &mut work);
        if splits == 0 || edit.n_edge_slots() >= max_edges {
            break;
        }
    }
    // Three more smoothing rounds settle the last splits.
    for _ in 0..3 {
        passes::equalize_valences(&mut edit);
        passes::relax_free_vertices(&mut edit, &mut work);
    }
    let refined = edit.to_trimesh(true)?;
    let base = positions.len() as u32;
    positions.extend_from_slice(&refined.positions()[n..]);
    let to_mesh =
        |v: u32| if (v as usize) < n { loop_vertices[v as usize] } else { base + v - n as u32 };
    let faces = refined.faces().iter().map(|f| f.map(to_mesh)).collect();
    let added = (base..base + (refined.n_vertices() - n) as u32).collect();
    Ok((faces, added))
}

/// Mean length of the mesh edges at the loop's vertices (the density the patch should match),
/// each edge once. `sorted` is the loop's vertices in increasing order: the work is that of
/// the loop's neighbourhood, not of the mesh (a scan with thousands of small holes).
fn surrounding_edge_length(mesh: &TriMesh, loop_vertices: &[u32], sorted: &[u32]) -> f64 {
    let on_loop = |w: u32| sorted.binary_search(&w).is_ok();
    let p = mesh.positions();
    let (mut sum, mut count) = (0.0, 0usize);
    for &v in loop_vertices {
        for &w in mesh.vertex_neighbours().of(v as usize) {
            if !on_loop(w) || v < w {
                sum += (p[v as usize] - p[w as usize]).norm();
                count += 1;
            }
        }
    }
    sum / count.max(1) as f64
}
