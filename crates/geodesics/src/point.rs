//! Points on the surface: sources, targets and the vertices of geodesic paths.

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::nalgebra::Point3;

use crate::error::{GeodesicsError, Result};

/// A point on the surface of a [`TriMesh`].
///
/// Edges are numbered as in [`meridian_mesh_core::Edges`]: edge `e` joins `[a, b]` with `a < b`
/// and `t` runs from `a` (`t = 0`) to `b` (`t = 1`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SurfacePoint {
    /// A mesh vertex.
    Vertex(u32),
    /// A point on an edge.
    Edge {
        /// The edge index.
        edge: u32,
        /// Position along the edge, in `[0, 1]`.
        t: f64,
    },
    /// A point inside (or on the border of) a face, by barycentric coordinates of its corners.
    Face {
        /// The face index.
        face: u32,
        /// Barycentric coordinates, non-negative, summing to one.
        bary: [f64; 3],
    },
}

impl SurfacePoint {
    /// The point in space.
    ///
    /// # Panics
    /// If the point refers to elements the mesh does not have (see [`SurfacePoint::validate`]).
    pub fn position(&self, mesh: &TriMesh) -> Point3<f64> {
        let p = mesh.positions();
        match *self {
            SurfacePoint::Vertex(v) => p[v as usize],
            SurfacePoint::Edge { edge, t } => {
                let [a, b] = mesh.edges().vertices()[edge as usize];
                p[a as usize] + (p[b as usize] - p[a as usize]) * t
            }
            SurfacePoint::Face { face, bary } => {
                let [a, b, c] = mesh.triangle(face as usize);
                Point3::from(a.coords * bary[0] + b.coords * bary[1] + c.coords * bary[2])
            }
        }
    }

    /// Checks that the point refers to existing elements with sane coordinates.
    ///
    /// # Errors
    /// [`GeodesicsError::SourceOutOfRange`], [`GeodesicsError::FaceOutOfRange`],
    /// [`GeodesicsError::EdgeOutOfRange`], [`GeodesicsError::InvalidBarycentric`].
    pub fn validate(&self, mesh: &TriMesh) -> Result<()> {
        match *self {
            SurfacePoint::Vertex(v) if v as usize >= mesh.n_vertices() => {
                Err(GeodesicsError::SourceOutOfRange { index: v, n_vertices: mesh.n_vertices() })
            }
            SurfacePoint::Edge { edge, .. } if edge as usize >= mesh.edges().len() => {
                Err(GeodesicsError::EdgeOutOfRange { index: edge, n_edges: mesh.edges().len() })
            }
            SurfacePoint::Edge { edge, t } if !(0.0..=1.0).contains(&t) => {
                Err(GeodesicsError::InvalidBarycentric { face: edge, bary: [1.0 - t, t, 0.0] })
            }
            SurfacePoint::Face { face, .. } if face as usize >= mesh.n_faces() => {
                Err(GeodesicsError::FaceOutOfRange { index: face, n_faces: mesh.n_faces() })
            }
            SurfacePoint::Face { face, bary } => {
                let ok = bary.iter().all(|b| b.is_finite() && *b >= -1e-12)
                    && (bary.iter().sum::<f64>() - 1.0).abs() < 1e-9;
                if ok { Ok(()) } else { Err(GeodesicsError::InvalidBarycentric { face, bary }) }
            }
            _ => Ok(()),
        }
    }
}

/// Validates a source set: non-empty, every point valid.
pub(crate) fn validate_sources(mesh: &TriMesh, sources: &[SurfacePoint]) -> Result<()> {
    if sources.is_empty() {
        return Err(GeodesicsError::EmptySources);
    }
    sources.iter().try_for_each(|s| s.validate(mesh))
}

/// Vertex sources from plain indices.
pub fn vertex_sources(indices: &[u32]) -> Vec<SurfacePoint> {
    indices.iter().map(|&v| SurfacePoint::Vertex(v)).collect()
}
