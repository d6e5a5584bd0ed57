//! Exact polyhedral geodesic distances by window propagation: the MMP algorithm of Mitchell,
//! Mount and Papadimitriou (1987) in the practical form of Surazhsky, Surazhsky, Kirsanov, Gortler
//! and Hoppe (2005), "Fast exact and approximate geodesics on meshes".
//!
//! Distances along every edge are kept as *windows*: intervals over which the distance is the
//! length of a straight line, in the unfolded surface, to a pseudo-source (the source itself or a
//! saddle/boundary vertex that geodesics wrap around), plus that pseudo-source's distance. Windows
//! are propagated across faces in order of their smallest distance; where two windows overlap on
//! an edge, each keeps only the part where it is shorter. Vertex distances are the minimum over
//! windows reaching the vertex.
//!
//! Conventions: distances are in the mesh's units; vertices that no source reaches (other
//! components, or beyond [`ExactParams::max_distance`]) get `f64::INFINITY`. Meshes need not be
//! edge-manifold: a window on an edge shared by several faces enters every one of them, and
//! non-manifold and boundary vertices act as pseudo-sources. Faces of zero area are rejected
//! ([`GeodesicsError::DegenerateFace`]).
//!
//! Memory: all windows are kept by default, because paths and distances inside faces are read
//! from them. With [`ExactParams::distances_only`] (what [`exact_distance`] and the CLI use) an
//! edge's windows are freed as soon as the front has passed the whole edge — every window queued
//! later is at least as far as any point of that edge, so the edge could only reject it — and
//! memory follows the front instead of the whole field; [`ExactField::peak_windows`] reports it.

mod propagate;
mod queue;
mod slab;
mod trace;
mod window;

use std::sync::Arc;

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::nalgebra::Point3;

use crate::error::{GeodesicsError, Result};
use crate::point::{SurfacePoint, validate_sources};
use crate::surface::Surface;

use propagate::Propagation;
use window::Pool;

/// Options of an exact propagation.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ExactParams {
    /// Stop once every point closer than this is final; farther vertices get `f64::INFINITY`.
    pub max_distance: Option<f64>,
    /// Keep only the vertex distances: each edge's windows are freed as soon as the front has
    /// passed the whole edge, so memory follows the front rather than the whole field (on a
    /// 1M-face mesh, a fraction of the full run's). [`ExactField::path`] and
    /// [`ExactField::distance_at`] inside faces then return [`GeodesicsError::WindowsReleased`].
    pub distances_only: bool,
}

/// Mesh data for exact geodesics, built once and reused for any number of source sets.
///
/// ```
/// use meridian_geodesics::{ExactGeodesics, ExactParams, SurfacePoint};
/// let mesh = meridian_mesh_core::shapes::icosphere(2)?;
/// let exact = ExactGeodesics::new(&mesh)?;
/// let field = exact.propagate(&[SurfacePoint::Vertex(0)], &ExactParams::default())?;
/// let far = field.distances().iter().cloned().fold(0.0, f64::max);
/// assert!(far > 3.0 && far < std::f64::consts::PI); // slightly below the sphere's π
/// let path = field.path(&SurfacePoint::Vertex(5))?;
/// assert_eq!(path.first(), Some(&SurfacePoint::Vertex(0)));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct ExactGeodesics {
    surf: Arc<Surface>,
    positions: Arc<Vec<Point3<f64>>>,
}

impl ExactGeodesics {
    /// Precomputes edge lengths, adjacency and saddle vertices.
    ///
    /// # Errors
    /// [`GeodesicsError::DegenerateFace`] when a face has zero area.
    pub fn new(mesh: &TriMesh) -> Result<Self> {
        let surf = Surface::new(mesh);
        surf.require_nondegenerate()?;
        Ok(Self { surf: Arc::new(surf), positions: Arc::new(mesh.positions().to_vec()) })
    }

    /// Propagates from `sources` (any number, vertices or points on edges and faces).
    ///
    /// # Errors
    /// [`GeodesicsError::EmptySources`], out-of-range or invalid points,
    /// [`GeodesicsError::InvalidParameter`] for a negative or NaN cutoff;
    /// [`GeodesicsError::Mesh`] with [`meridian_mesh_core::MeshError::OutOfMemory`] when the
    /// windows outgrow the memory limit of [`meridian_mesh_core::memory`] (checked as they grow).
    pub fn propagate(&self, sources: &[SurfacePoint], params: &ExactParams) -> Result<ExactField> {
        self.check_sources(sources)?;
        let cutoff = match params.max_distance {
            Some(d) if d.is_nan() || d < 0.0 => {
                return Err(GeodesicsError::InvalidParameter {
                    name: "max_distance",
                    reason: format!("must be non-negative, got {d}"),
                });
            }
            Some(d) => d,
            None => f64::INFINITY,
        };
        let mut prop =
            Propagation::new(&self.surf, self.positions.len(), cutoff, params.distances_only);
        for (i, s) in sources.iter().enumerate() {
            match self.normalise(s) {
                SurfacePoint::Vertex(v) => prop.seed_vertex(v, 0.0, i as u32),
                SurfacePoint::Face { face, bary } => prop.seed_face_point(face, bary, i as u32),
                SurfacePoint::Edge { .. } => unreachable!("normalise turns edge points into faces"),
            }
        }
        prop.memory_limit = Some(meridian_mesh_core::memory::limit());
        prop.run();
        if let Some(e) = prop.out_of_memory.take() {
            return Err(e.into());
        }
        let Propagation { mut pool, mut dist, nearest, .. } = prop;
        // Slots are recycled, so the pool's length is the most windows alive at any one time.
        let peak_windows = pool.w.len();
        if params.distances_only {
            // Give the window storage back to the caller rather than carry its peak capacity.
            pool = Pool::released();
        }
        for d in &mut dist {
            if *d > cutoff {
                *d = f64::INFINITY;
            }
        }
        Ok(ExactField {
            surf: Arc::clone(&self.surf),
            positions: Arc::clone(&self.positions),
            sources: sources.iter().map(|s| self.normalise(s)).collect(),
            pool,
            dist,
            nearest,
            peak_windows,
        })
    }

    fn check_sources(&self, sources: &[SurfacePoint]) -> Result<()> {
        if sources.is_empty() {
            return Err(GeodesicsError::EmptySources);
        }
        for s in sources {
            self.check_point(s)?;
            if let SurfacePoint::Vertex(v) = *s {
                if self.surf.faces_of_vertex(v).is_empty() {
                    return Err(GeodesicsError::IsolatedSource { vertex: v });
                }
            }
        }
        Ok(())
    }

    fn check_point(&self, p: &SurfacePoint) -> Result<()> {
        let nv = self.positions.len();
        let (nf, ne) = (self.surf.faces.len(), self.surf.edge_len.len());
        match *p {
            SurfacePoint::Vertex(v) if v as usize >= nv => {
                Err(GeodesicsError::SourceOutOfRange { index: v, n_vertices: nv })
            }
            SurfacePoint::Face { face, .. } if face as usize >= nf => {
                Err(GeodesicsError::FaceOutOfRange { index: face, n_faces: nf })
            }
            SurfacePoint::Edge { edge, .. } if edge as usize >= ne => {
                Err(GeodesicsError::EdgeOutOfRange { index: edge, n_edges: ne })
            }
            SurfacePoint::Edge { edge, t } if !(0.0..=1.0).contains(&t) => {
                Err(GeodesicsError::InvalidBarycentric { face: edge, bary: [1.0 - t, t, 0.0] })
            }
            SurfacePoint::Face { face, bary } => {
                let ok = bary.iter().all(|b| b.is_finite() && *b >= -1e-12)
                    && (bary.iter().sum::<f64>() - 1.0).abs() < 1e-9;
                if ok { Ok(()) } else { Err(GeodesicsError::InvalidBarycentric { face, bary }) }
            }
            _ => Ok(()),
        }
    }

    /// Vertices stay vertices; a point at a corner becomes that vertex; edge points become points
    /// of the edge's first face.
    fn normalise(&self, p: &SurfacePoint) -> SurfacePoint {
        let (face, bary) = match *p {
            SurfacePoint::Vertex(v) => return SurfacePoint::Vertex(v),
            SurfacePoint::Face { face, bary } => (face, bary),
            SurfacePoint::Edge { edge, t } => {
                let [a, b] = self.surf.edge_vertices[edge as usize];
                let f = self.surf.faces_of_edge(edge)[0];
                let tri = self.surf.faces[f as usize];
                (
                    f,
                    tri.map(|v| {
                        if v == a {
                            1.0 - t
                        } else if v == b {
                            t
                        } else {
                            0.0
                        }
                    }),
                )
            }
        };
        let s: f64 = bary.iter().map(|b| b.max(0.0)).sum();
        let bary = bary.map(|b| b.max(0.0) / s);
        match bary.iter().position(|&b| b >= 1.0 - 1e-12) {
            Some(k) => SurfacePoint::Vertex(self.surf.faces[face as usize][k]),
            None => SurfacePoint::Face { face, bary },
        }
    }
}

/// One-off exact distances from vertex sources (see [`ExactGeodesics`] to reuse the setup).
///
/// # Errors
/// As [`ExactGeodesics::new`] and [`ExactGeodesics::propagate`].
pub fn exact_distance(mesh: &TriMesh, sources: &[u32]) -> Result<Vec<f64>> {
    let sources: Vec<SurfacePoint> = sources.iter().map(|&v| SurfacePoint::Vertex(v)).collect();
    validate_sources(mesh, &sources)?;
    let params = ExactParams { distances_only: true, ..Default::default() };
    Ok(ExactGeodesics::new(mesh)?.propagate(&sources, &params)?.dist)
}

/// Exact propagation on `surf` from vertices with initial distances (`seeds`) and from face
/// points at distance zero: the band solve of the crease-aware hybrid, which seeds the vertices
/// where its band meets the patches with their current values.
pub(crate) fn propagate_seeded(
    surf: &Surface,
    n_vertices: usize,
    seeds: &[(u32, f64)],
    points: &[(u32, [f64; 3])],
) -> Vec<f64> {
    let mut prop = Propagation::new(surf, n_vertices, f64::INFINITY, true);
    for (i, &(v, d)) in seeds.iter().enumerate() {
        prop.seed_vertex(v, d, i as u32);
    }
    for (i, &(f, bary)) in points.iter().enumerate() {
        prop.seed_face_point(f, bary, (seeds.len() + i) as u32);
    }
    prop.run();
    prop.dist
}

/// The result of a propagation: vertex distances, the nearest source of each vertex, and the
/// windows, from which distances at any surface point and exact paths are recovered.
#[derive(Clone, Debug)]
pub struct ExactField {
    surf: Arc<Surface>,
    positions: Arc<Vec<Point3<f64>>>,
    sources: Vec<SurfacePoint>,
    pool: Pool,
    dist: Vec<f64>,
    nearest: Vec<u32>,
    peak_windows: usize,
}

impl ExactField {
    /// Distance of every vertex (`f64::INFINITY` where unreachable).
    pub fn distances(&self) -> &[f64] {
        &self.dist
    }

    /// Consumes the field, returning the vertex distances.
    pub fn into_distances(self) -> Vec<f64> {
        self.dist
    }

    /// For each vertex, the index (into the source slice) of its nearest source, or `None` where
    /// unreachable.
    pub fn nearest_source(&self, v: u32) -> Option<usize> {
        self.nearest.get(v as usize).filter(|&&s| s != u32::MAX).map(|&s| s as usize)
    }

    /// The most windows alive at any one time during the propagation: the memory it needed
    /// (one window is 64 bytes in the pool and 16 in its edge's sorted list).
    pub fn peak_windows(&self) -> usize {
        self.peak_windows
    }

    /// Number of windows alive at the end (a measure of the work and memory used; zero after a
    /// `distances_only` propagation).
    pub fn n_windows(&self) -> usize {
        self.pool.w.iter().filter(|w| w.alive).count()
    }
}
