//! The [`TriMesh`] value type.

use std::sync::{Arc, OnceLock};

use nalgebra::{Point3, Vector3};

use crate::edges::Edges;
use crate::error::{MeshError, Result};
use crate::topology::{HalfedgeFailure, Halfedges, Topology, VertexFaces, VertexNeighbours};

/// Optional per-vertex attributes that mesh files carry.
///
/// Every present array has one entry per vertex; [`TriMesh::with_attributes`] checks it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VertexAttributes {
    /// Unit (or at least non-zero) vertex normals.
    pub normals: Option<Vec<Vector3<f64>>>,
    /// Texture coordinates.
    pub uvs: Option<Vec<[f64; 2]>>,
    /// Linear RGBA colours in `[0, 1]`.
    pub colors: Option<Vec<[f32; 4]>>,
}

impl VertexAttributes {
    fn check(&self, n: usize) -> Result<()> {
        let check = |name, got: Option<usize>| match got {
            Some(got) if got != n => {
                Err(MeshError::LengthMismatch { what: name, expected: n, got })
            }
            _ => Ok(()),
        };
        check("normals", self.normals.as_ref().map(Vec::len))?;
        check("uvs", self.uvs.as_ref().map(Vec::len))?;
        check("colors", self.colors.as_ref().map(Vec::len))
    }

    /// True when no attribute is present.
    pub fn is_empty(&self) -> bool {
        self.normals.is_none() && self.uvs.is_none() && self.colors.is_none()
    }
}

/// Data derived from connectivity alone, built on first use and shared by clones and by meshes
/// that only moved their vertices ([`TriMesh::with_positions`]).
#[derive(Debug, Default)]
pub(crate) struct ConnectivityCache {
    pub(crate) edges: OnceLock<Edges>,
    pub(crate) vertex_faces: OnceLock<VertexFaces>,
    pub(crate) vertex_neighbours: OnceLock<VertexNeighbours>,
    pub(crate) topology: OnceLock<Topology>,
    pub(crate) halfedges: OnceLock<std::result::Result<Halfedges, HalfedgeFailure>>,
}

/// A triangle mesh: `f64` vertex positions and `u32` triangles, counter-clockwise seen from the
/// outside for outward normals (libigl's and trimesh's convention).
///
/// A `TriMesh` is valid by construction: every index is in range, no triangle repeats a vertex,
/// every coordinate is finite and there is at least one face. Unreferenced vertices are allowed
/// (scans have them; [`crate::topology::Topology`] reports them). Cloning is cheap: the arrays and
/// the cached connectivity are reference-counted.
///
/// ```
/// use meridian_mesh_core::{TriMesh, nalgebra::Point3};
/// let mesh = TriMesh::new(
///     vec![Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0)],
///     vec![[0, 1, 2]],
/// )?;
/// assert_eq!(mesh.n_faces(), 1);
/// assert_eq!(mesh.edges().len(), 3);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
#[derive(Clone, Debug)]
pub struct TriMesh {
    positions: Arc<Vec<Point3<f64>>>,
    faces: Arc<Vec<[u32; 3]>>,
    attributes: Arc<VertexAttributes>,
    cache: Arc<ConnectivityCache>,
}

impl PartialEq for TriMesh {
    fn eq(&self, other: &Self) -> bool {
        self.positions == other.positions
            && self.faces == other.faces
            && self.attributes == other.attributes
    }
}

impl TriMesh {
    /// Builds a mesh after checking every invariant.
    ///
    /// # Errors
    /// [`MeshError::Empty`] without faces, [`MeshError::NonFinitePosition`],
    /// [`MeshError::IndexOutOfRange`], [`MeshError::RepeatedIndex`],
    /// [`MeshError::TooManyVertices`].
    pub fn new(positions: Vec<Point3<f64>>, faces: Vec<[u32; 3]>) -> Result<Self> {
        Self::with_attributes(positions, faces, VertexAttributes::default())
    }

    /// Builds a mesh with per-vertex attributes.
    ///
    /// # Errors
    /// As [`TriMesh::new`], plus [`MeshError::LengthMismatch`].
    pub fn with_attributes(
        positions: Vec<Point3<f64>>,
        faces: Vec<[u32; 3]>,
        attributes: VertexAttributes,
    ) -> Result<Self> {
        validate_positions(&positions)?;
        validate_faces(&faces, positions.len())?;
        attributes.check(positions.len())?;
        Ok(Self {
            positions: Arc::new(positions),
            faces: Arc::new(faces),
            attributes: Arc::new(attributes),
            cache: Arc::default(),
        })
    }

    /// The same connectivity with new positions; cached connectivity is kept.
    ///
    /// # Errors
    /// [`MeshError::LengthMismatch`] when the count differs, [`MeshError::NonFinitePosition`].
    pub fn with_positions(&self, positions: Vec<Point3<f64>>) -> Result<Self> {
        if positions.len() != self.positions.len() {
            return Err(MeshError::LengthMismatch {
                what: "positions",
                expected: self.positions.len(),
                got: positions.len(),
            });
        }
        validate_positions(&positions)?;
        Ok(Self { positions: Arc::new(positions), ..self.clone() })
    }

    /// The same mesh with other attributes.
    ///
    /// # Errors
    /// [`MeshError::LengthMismatch`].
    pub fn with_vertex_attributes(&self, attributes: VertexAttributes) -> Result<Self> {
        attributes.check(self.positions.len())?;
        Ok(Self { attributes: Arc::new(attributes), ..self.clone() })
    }

    /// Vertex positions.
    pub fn positions(&self) -> &[Point3<f64>] {
        &self.positions
    }

    /// Triangles as vertex index triples.
    pub fn faces(&self) -> &[[u32; 3]] {
        &self.faces
    }

    /// Per-vertex attributes read from a file or set by the user.
    pub fn attributes(&self) -> &VertexAttributes {
        &self.attributes
    }

    /// Number of vertices (including unreferenced ones).
    pub fn n_vertices(&self) -> usize {
        self.positions.len()
    }

    /// Number of triangles.
    pub fn n_faces(&self) -> usize {
        self.faces.len()
    }

    /// The three corner positions of face `f`.
    ///
    /// # Panics
    /// If `f` is out of range.
    #[inline]
    pub fn triangle(&self, f: usize) -> [Point3<f64>; 3] {
        let [a, b, c] = self.faces[f];
        [self.positions[a as usize], self.positions[b as usize], self.positions[c as usize]]
    }

    /// Unique undirected edges and face–edge incidence, built once and cached.
    pub fn edges(&self) -> &Edges {
        self.cache.edges.get_or_init(|| Edges::build(&self.faces, self.positions.len()))
    }

    /// Faces around every vertex, built once and cached.
    pub fn vertex_faces(&self) -> &VertexFaces {
        self.cache
            .vertex_faces
            .get_or_init(|| VertexFaces::build(&self.faces, self.positions.len()))
    }

    /// Neighbours of every vertex along edges (sorted, with the joining edge), built once and
    /// cached.
    pub fn vertex_neighbours(&self) -> &VertexNeighbours {
        self.cache
            .vertex_neighbours
            .get_or_init(|| VertexNeighbours::build(self.edges(), self.positions.len()))
    }

    /// Connectivity summary (components, boundary loops, manifoldness, orientability, χ, genus),
    /// built once on first use from [`TriMesh::edges`] and cached.
    pub fn topology(&self) -> &Topology {
        self.cache.topology.get_or_init(|| {
            Topology::build_with(&self.faces, self.edges(), self.positions.len(), || {
                self.vertex_faces()
            })
        })
    }

    /// Half-edge connectivity, built once and cached.
    ///
    /// # Errors
    /// [`MeshError::NotEdgeManifold`] listing the edges with more than two faces, or
    /// [`MeshError::InconsistentOrientation`] listing the edges whose two faces traverse them in
    /// the same direction (re-orient first with [`crate::topology::reorient`]).
    pub fn halfedges(&self) -> Result<&Halfedges> {
        self.cache
            .halfedges
            .get_or_init(|| Halfedges::build(&self.faces, self.edges()))
            .as_ref()
            .map_err(HalfedgeFailure::to_error)
    }
}

fn validate_positions(positions: &[Point3<f64>]) -> Result<()> {
    if positions.is_empty() {
        return Err(MeshError::Empty { what: "no vertices" });
    }
    if positions.len() > u32::MAX as usize {
        return Err(MeshError::TooManyVertices { n: positions.len() });
    }
    if let Some(vertex) = positions.iter().position(|p| !p.coords.iter().all(|c| c.is_finite())) {
        return Err(MeshError::NonFinitePosition { vertex });
    }
    crate::geometry::range::check_positions(positions)
}

fn validate_faces(faces: &[[u32; 3]], n_vertices: usize) -> Result<()> {
    if faces.is_empty() {
        return Err(MeshError::Empty { what: "no faces" });
    }
    for (face, t) in faces.iter().enumerate() {
        for &index in t {
            if index as usize >= n_vertices {
                return Err(MeshError::IndexOutOfRange { face, index: index.into(), n_vertices });
            }
        }
        if t[0] == t[1] || t[0] == t[2] {
            return Err(MeshError::RepeatedIndex { face, vertex: t[0] });
        }
        if t[1] == t[2] {
            return Err(MeshError::RepeatedIndex { face, vertex: t[1] });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri() -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
        (
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
            ],
            vec![[0, 1, 2]],
        )
    }

    #[test]
    fn rejects_bad_input() {
        let (p, _) = tri();
        assert!(matches!(TriMesh::new(p.clone(), vec![]), Err(MeshError::Empty { .. })));
        assert!(matches!(
            TriMesh::new(p.clone(), vec![[0, 1, 3]]),
            Err(MeshError::IndexOutOfRange { face: 0, index: 3, .. })
        ));
        assert!(matches!(
            TriMesh::new(p.clone(), vec![[0, 1, 1]]),
            Err(MeshError::RepeatedIndex { face: 0, vertex: 1 })
        ));
        let mut q = p;
        q[1].x = f64::NAN;
        assert!(matches!(
            TriMesh::new(q, vec![[0, 1, 2]]),
            Err(MeshError::NonFinitePosition { vertex: 1 })
        ));
    }

    #[test]
    fn clones_share_cache_and_moves_keep_connectivity() {
        let (p, f) = tri();
        let m = TriMesh::new(p.clone(), f).unwrap();
        let e = m.edges() as *const Edges;
        let c = m.clone();
        assert_eq!(e, c.edges() as *const Edges);
        let moved = m.with_positions(p.iter().map(|x| x * 2.0).collect()).unwrap();
        assert_eq!(e, moved.edges() as *const Edges);
        assert!(m.with_positions(vec![]).is_err());
    }

    #[test]
    fn attribute_lengths_are_checked() {
        let (p, f) = tri();
        let attrs = VertexAttributes { uvs: Some(vec![[0.0, 0.0]]), ..Default::default() };
        assert!(matches!(
            TriMesh::with_attributes(p, f, attrs),
            Err(MeshError::LengthMismatch { what: "uvs", expected: 3, got: 1 })
        ));
    }
}
