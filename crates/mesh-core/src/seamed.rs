//! Per-corner attributes: UVs and normals indexed per face corner, as OBJ and glTF store them.
//!
//! A textured mesh has seams: one position carries two UVs (or two normals, along a crease).
//! [`TriMesh`] stays a welded value type with at most one attribute value per vertex, so every
//! geometry algorithm keeps working on the connected surface; [`SeamedMesh`] is its companion
//! for IO: the welded mesh plus, per attribute, a table of values and for each face the value
//! index of each of its three corners ([`CornerAttribute`]), exactly OBJ's `f v/vt/vn`.
//!
//! Formats that store one attribute value per vertex (PLY, glTF) get the seams by splitting:
//! [`SeamedMesh::split`] gives a mesh whose vertices are the distinct (vertex, UV, normal)
//! combinations, with the map back to the welded vertex. The first copy of every vertex keeps its
//! index, so a mesh without seams splits into itself.
//!
//! ```
//! use meridian_mesh_core::seamed::{CornerAttribute, SeamedMesh};
//! let quad = meridian_mesh_core::TriMesh::new(
//!     vec![[0.0, 0.0, 0.0].into(), [1.0, 0.0, 0.0].into(), [1.0, 1.0, 0.0].into(), [0.0, 1.0, 0.0].into()],
//!     vec![[0, 1, 2], [0, 2, 3]],
//! )?;
//! // Vertex 0 and 2 carry a different UV in each face: a seam along the diagonal.
//! let uv = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.5, 0.0], [0.5, 1.0], [0.0, 1.0]];
//! let uvs = CornerAttribute::new(uv, vec![[0, 1, 2], [3, 4, 5]])?;
//! let seamed = SeamedMesh::new(quad, Some(uvs), None)?;
//! assert_eq!(seamed.uv_seam_edges(), vec![[0, 2]]);
//! let split = seamed.split()?;
//! assert_eq!(split.mesh.n_vertices(), 6);
//! assert_eq!(split.original, vec![0, 1, 2, 3, 0, 2]);
//! # Ok::<(), meridian_mesh_core::MeshError>(())
//! ```

use std::collections::HashMap;

use nalgebra::Vector3;

use crate::error::{MeshError, Result};
use crate::mesh::{TriMesh, VertexAttributes};

/// One per-corner attribute: a table of values and, for every face, the index of the value of
/// each of its corners (corner `k` of face `f` has `values[indices[f][k]]`).
#[derive(Clone, Debug, PartialEq)]
pub struct CornerAttribute<T> {
    values: Vec<T>,
    indices: Vec<[u32; 3]>,
}

impl<T: Copy> CornerAttribute<T> {
    /// Builds the attribute after checking that every index is in range.
    ///
    /// # Errors
    /// [`MeshError::InvalidArgument`] naming the face whose index is out of range, or when the
    /// table has more than `u32::MAX` values.
    pub fn new(values: Vec<T>, indices: Vec<[u32; 3]>) -> Result<Self> {
        if values.len() > u32::MAX as usize {
            return Err(MeshError::InvalidArgument(format!(
                "{} corner attribute values; at most {} fit u32 indices",
                values.len(),
                u32::MAX
            )));
        }
        if let Some((f, t)) =
            indices.iter().enumerate().find(|(_, t)| t.iter().any(|&i| i as usize >= values.len()))
        {
            return Err(MeshError::InvalidArgument(format!(
                "corner attribute of face {f}: index {t:?} out of range ({} values)",
                values.len()
            )));
        }
        Ok(Self { values, indices })
    }

    /// One value per vertex, indexed by the faces themselves (no seams).
    pub fn per_vertex(values: &[T], faces: &[[u32; 3]]) -> Self {
        Self { values: values.to_vec(), indices: faces.to_vec() }
    }

    /// The table of values.
    pub fn values(&self) -> &[T] {
        &self.values
    }

    /// For each face, the value index of each corner.
    pub fn indices(&self) -> &[[u32; 3]] {
        &self.indices
    }

    /// The value at corner `k` of face `f`.
    ///
    /// # Panics
    /// If `f` or `k` is out of range.
    pub fn at(&self, f: usize, k: usize) -> T {
        self.values[self.indices[f][k] as usize]
    }
}

impl<T: Copy + PartialEq> CornerAttribute<T> {
    /// One value per vertex when every corner of a vertex has the same value (`None` at a seam);
    /// vertices no face uses get `default`.
    pub fn to_per_vertex(
        &self,
        faces: &[[u32; 3]],
        n_vertices: usize,
        default: T,
    ) -> Option<Vec<T>> {
        let mut out: Vec<Option<T>> = vec![None; n_vertices];
        for (f, t) in faces.iter().enumerate() {
            for k in 0..3 {
                let value = self.at(f, k);
                match &mut out[t[k] as usize] {
                    slot @ None => *slot = Some(value),
                    Some(v) if *v == value => {}
                    Some(_) => return None,
                }
            }
        }
        Some(out.into_iter().map(|v| v.unwrap_or(default)).collect())
    }
}

/// A welded [`TriMesh`] with per-corner UVs and normals: what OBJ and glTF files hold.
///
/// The corner tables are the truth for UVs and normals. [`SeamedMesh::new`] also sets the
/// mesh's per-vertex UVs and normals from them where they have no seam (and clears them where
/// they have one), so geometry code reading [`TriMesh::attributes`] never sees a value that
/// disagrees with the corners. Colours stay per vertex, on the mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct SeamedMesh {
    mesh: TriMesh,
    uvs: Option<CornerAttribute<[f64; 2]>>,
    normals: Option<CornerAttribute<Vector3<f64>>>,
}

/// A seamed mesh split into one vertex per distinct (vertex, UV, normal) combination.
#[derive(Clone, Debug)]
pub struct Split {
    /// The split mesh with per-vertex UVs and normals (and the colours of the welded vertices).
    pub mesh: TriMesh,
    /// For each split vertex, the welded vertex it copies; the first `n` entries are `0..n`.
    pub original: Vec<u32>,
}

impl SeamedMesh {
    /// Combines a welded mesh with its per-corner attributes.
    ///
    /// # Errors
    /// [`MeshError::LengthMismatch`] when an attribute does not have one index triple per face.
    pub fn new(
        mesh: TriMesh,
        uvs: Option<CornerAttribute<[f64; 2]>>,
        normals: Option<CornerAttribute<Vector3<f64>>>,
    ) -> Result<Self> {
        let check = |name, got: Option<usize>| match got {
            Some(got) if got != mesh.n_faces() => {
                Err(MeshError::LengthMismatch { what: name, expected: mesh.n_faces(), got })
            }
            _ => Ok(()),
        };
        check("corner uvs", uvs.as_ref().map(|a| a.indices.len()))?;
        check("corner normals", normals.as_ref().map(|a| a.indices.len()))?;
        let (faces, n) = (mesh.faces(), mesh.n_vertices());
        let mut attributes = mesh.attributes().clone();
        if let Some(a) = &uvs {
            attributes.uvs = a.to_per_vertex(faces, n, [0.0, 0.0]);
        }
        if let Some(a) = &normals {
            attributes.normals = a.to_per_vertex(faces, n, Vector3::zeros());
        }
        let mesh = if &attributes == mesh.attributes() {
            mesh
        } else {
            mesh.with_vertex_attributes(attributes)?
        };
        Ok(Self { mesh, uvs, normals })
    }

    /// A mesh whose per-vertex UVs and normals (if any) become corner attributes without seams.
    pub fn from_mesh(mesh: TriMesh) -> Self {
        let a = mesh.attributes();
        let uvs = a.uvs.as_deref().map(|v| CornerAttribute::per_vertex(v, mesh.faces()));
        let normals = a.normals.as_deref().map(|v| CornerAttribute::per_vertex(v, mesh.faces()));
        Self { uvs, normals, mesh }
    }

    /// The same mesh and UVs on moved vertices (after fairing or deformation). Normals, per
    /// corner and per vertex, are dropped: they describe the old surface (writers that need
    /// normals compute them from the new one).
    ///
    /// # Errors
    /// As [`TriMesh::with_positions`].
    pub fn with_positions(&self, positions: Vec<nalgebra::Point3<f64>>) -> Result<Self> {
        let attributes = VertexAttributes { normals: None, ..self.mesh.attributes().clone() };
        let mesh = self.mesh.with_positions(positions)?.with_vertex_attributes(attributes)?;
        Ok(Self { mesh, uvs: self.uvs.clone(), normals: None })
    }

    /// The welded mesh (per-vertex UVs and normals only where they have no seam).
    pub fn mesh(&self) -> &TriMesh {
        &self.mesh
    }

    /// The welded mesh, by value.
    pub fn into_mesh(self) -> TriMesh {
        self.mesh
    }

    /// Per-corner texture coordinates.
    pub fn uvs(&self) -> Option<&CornerAttribute<[f64; 2]>> {
        self.uvs.as_ref()
    }

    /// Per-corner normals.
    pub fn normals(&self) -> Option<&CornerAttribute<Vector3<f64>>> {
        self.normals.as_ref()
    }

    /// Welded edges `[a, b]` (`a < b`, sorted) whose two sides use different UVs at one of their
    /// ends: the UV seams. Values are compared, not indices, so a table with repeated values has
    /// the seams of its values.
    pub fn uv_seam_edges(&self) -> Vec<[u32; 2]> {
        let Some(uvs) = &self.uvs else { return Vec::new() };
        let edges = self.mesh.edges();
        let faces = self.mesh.faces();
        // The UVs at the two ends (low vertex first) of the first face side seen on each edge;
        // an edge is a seam when another side differs.
        let mut first: Vec<Option<[[f64; 2]; 2]>> = vec![None; edges.len()];
        let mut seam = vec![false; edges.len()];
        for (f, fe) in edges.face_edges().iter().enumerate() {
            for (k, &e) in fe.iter().enumerate() {
                let (i, j) = ((k + 1) % 3, (k + 2) % 3);
                let (ua, ub) = (uvs.at(f, i), uvs.at(f, j));
                let side = if faces[f][i] < faces[f][j] { [ua, ub] } else { [ub, ua] };
                match first[e as usize] {
                    None => first[e as usize] = Some(side),
                    Some(s) if s != side => seam[e as usize] = true,
                    Some(_) => {}
                }
            }
        }
        // `Edges` are sorted, so the result is too.
        let out: Vec<[u32; 2]> =
            edges.vertices().iter().zip(&seam).filter(|(_, s)| **s).map(|(v, _)| *v).collect();
        debug_assert!(out.windows(2).all(|w| w[0] < w[1]));
        out
    }

    /// Splits the vertices at the seams: one vertex per distinct (vertex, UV index, normal index)
    /// in face order, the first copy keeping the welded index; the split mesh carries per-vertex
    /// UVs, normals and the welded colours.
    ///
    /// # Errors
    /// [`MeshError::TooManyVertices`] when the copies overflow `u32` indices.
    pub fn split(&self) -> Result<Split> {
        let n = self.mesh.n_vertices();
        let faces = self.mesh.faces();
        let key = |f: usize, k: usize| {
            (
                self.uvs.as_ref().map_or(0, |a| a.indices[f][k]),
                self.normals.as_ref().map_or(0, |a| a.indices[f][k]),
            )
        };
        let mut first: Vec<Option<(u32, u32)>> = vec![None; n];
        let mut copies: HashMap<(u32, u32, u32), u32> = HashMap::new();
        let mut original: Vec<u32> = (0..n as u32).collect();
        let mut corner_of: Vec<(usize, usize)> = vec![(usize::MAX, 0); n];
        let mut split_faces = Vec::with_capacity(faces.len());
        for (f, t) in faces.iter().enumerate() {
            let mut out = [0u32; 3];
            for k in 0..3 {
                let v = t[k];
                let kv = key(f, k);
                out[k] = match first[v as usize] {
                    None => {
                        first[v as usize] = Some(kv);
                        corner_of[v as usize] = (f, k);
                        v
                    }
                    Some(k0) if k0 == kv => v,
                    Some(_) => *copies.entry((v, kv.0, kv.1)).or_insert_with(|| {
                        original.push(v);
                        corner_of.push((f, k));
                        (original.len() - 1) as u32
                    }),
                };
            }
            split_faces.push(out);
        }
        if original.len() > u32::MAX as usize {
            return Err(MeshError::TooManyVertices { n: original.len() });
        }
        let positions = original.iter().map(|&v| self.mesh.positions()[v as usize]).collect();
        let a = self.mesh.attributes();
        let from_corner = |attr: &dyn Fn(usize, usize) -> usize| -> Vec<usize> {
            corner_of
                .iter()
                .map(|&(f, k)| if f == usize::MAX { usize::MAX } else { attr(f, k) })
                .collect()
        };
        let uvs = self.uvs.as_ref().map(|u| {
            from_corner(&|f, k| u.indices[f][k] as usize)
                .into_iter()
                .map(|i| u.values.get(i).copied().unwrap_or([0.0, 0.0]))
                .collect()
        });
        let normals = match &self.normals {
            Some(nrm) => Some(
                from_corner(&|f, k| nrm.indices[f][k] as usize)
                    .into_iter()
                    .map(|i| nrm.values.get(i).copied().unwrap_or_else(Vector3::zeros))
                    .collect(),
            ),
            None => a.normals.as_ref().map(|v| original.iter().map(|&o| v[o as usize]).collect()),
        };
        let colors = a.colors.as_ref().map(|c| original.iter().map(|&o| c[o as usize]).collect());
        let uvs = uvs
            .or_else(|| a.uvs.as_ref().map(|v| original.iter().map(|&o| v[o as usize]).collect()));
        let attributes = VertexAttributes { normals, uvs, colors };
        let mesh = TriMesh::with_attributes(positions, split_faces, attributes)?;
        Ok(Split { mesh, original })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    /// The unit cube with a UV seam along every edge: each face has its own three UVs.
    fn faceted() -> SeamedMesh {
        let mesh = shapes::cube().unwrap();
        let nf = mesh.n_faces();
        let values: Vec<[f64; 2]> =
            (0..nf * 3).map(|i| [i as f64 * 0.25, (i % 3) as f64]).collect();
        let indices = (0..nf as u32).map(|f| [3 * f, 3 * f + 1, 3 * f + 2]).collect();
        SeamedMesh::new(mesh, Some(CornerAttribute::new(values, indices).unwrap()), None).unwrap()
    }

    #[test]
    fn per_vertex_attributes_follow_the_corners() {
        let s = faceted();
        assert!(s.mesh().attributes().uvs.is_none(), "a seamed attribute is not per vertex");
        assert_eq!(s.uv_seam_edges().len(), s.mesh().edges().len());
        let plain = SeamedMesh::from_mesh(
            s.mesh()
                .with_vertex_attributes(VertexAttributes {
                    uvs: Some(vec![[0.5, 0.5]; 8]),
                    ..Default::default()
                })
                .unwrap(),
        );
        assert!(plain.uv_seam_edges().is_empty());
        assert_eq!(plain.split().unwrap().mesh.n_vertices(), 8);
    }

    #[test]
    fn split_keeps_every_corner_value_and_maps_back() {
        let s = faceted();
        let split = s.split().unwrap();
        // 12 faces × 3 corners, every corner its own vertex; the first copies keep their index.
        assert_eq!(split.mesh.n_vertices(), 36);
        assert_eq!(&split.original[..8], &[0, 1, 2, 3, 4, 5, 6, 7]);
        let uv = split.mesh.attributes().uvs.as_ref().unwrap();
        for (f, t) in split.mesh.faces().iter().enumerate() {
            for k in 0..3 {
                assert_eq!(uv[t[k] as usize], s.uvs().unwrap().at(f, k));
                let welded = s.mesh().faces()[f][k];
                assert_eq!(split.original[t[k] as usize], welded);
                assert_eq!(
                    split.mesh.positions()[t[k] as usize],
                    s.mesh().positions()[welded as usize]
                );
            }
        }
    }

    #[test]
    fn moving_vertices_keeps_uvs_and_drops_normals() {
        let s = faceted();
        let normals = CornerAttribute::per_vertex(&[Vector3::z(); 8], s.mesh().faces());
        let s = SeamedMesh::new(s.mesh().clone(), s.uvs().cloned(), Some(normals)).unwrap();
        assert!(s.mesh().attributes().normals.is_some());
        let moved =
            s.with_positions(s.mesh().positions().iter().map(|p| p * 2.0).collect()).unwrap();
        assert_eq!(moved.uvs(), s.uvs());
        assert!(moved.normals().is_none() && moved.mesh().attributes().normals.is_none());
        assert_eq!(moved.mesh().positions()[3], s.mesh().positions()[3] * 2.0);
    }

    #[test]
    fn bad_indices_and_lengths_are_errors() {
        assert!(CornerAttribute::new(vec![[0.0, 0.0]], vec![[0, 0, 1]]).is_err());
        let mesh = shapes::cube().unwrap();
        let short = CornerAttribute::new(vec![[0.0, 0.0]], vec![[0, 0, 0]]).unwrap();
        assert!(matches!(
            SeamedMesh::new(mesh, Some(short), None),
            Err(MeshError::LengthMismatch { what: "corner uvs", .. })
        ));
    }
}
