//! The band: the faces within a few rings of the cut vertices, where the hybrid propagates
//! exactly.
//!
//! The band is a submesh of its own with the exact method's intrinsic data. Its *entry* vertices
//! are those with a face outside the band; a band solve seeds each of them as a pseudo-source at
//! its current (patch) distance, plus the sources that lie in the band, and propagates windows
//! over the band's faces only. A vertex's band distance is therefore the shortest of "exact path
//! inside the band from a source" and "current value at an entry + exact path inside the band
//! from that entry".

use meridian_mesh_core::TriMesh;

use crate::error::Result;
use crate::exact::propagate_seeded;
use crate::surface::{NONE, Surface};

/// The band submesh and its correspondence with the input mesh.
#[derive(Debug)]
pub(crate) struct Band {
    /// Band faces (input indices), ascending.
    pub faces: Vec<u32>,
    /// Band vertices (input indices), ascending; local index = position.
    pub vertices: Vec<u32>,
    /// Input face → band face, or [`NONE`].
    face_local: Vec<u32>,
    /// Local indices of the entry vertices.
    entry: Vec<u32>,
    surf: Surface,
}

impl Band {
    /// The faces within `rings` rings of the vertices flagged in `seed` (`rings ≥ 1`), or `None`
    /// when no vertex is flagged.
    ///
    /// # Errors
    /// [`crate::GeodesicsError::DegenerateFace`] when a band face has zero area.
    pub fn new(mesh: &TriMesh, seed: &[bool], rings: u32) -> Result<Option<Self>> {
        if !seed.iter().any(|&s| s) {
            return Ok(None);
        }
        let faces_in = mesh.faces();
        let mut marked = seed.to_vec();
        let mut in_band = vec![false; faces_in.len()];
        for _ in 0..rings {
            for (f, t) in faces_in.iter().enumerate() {
                if !in_band[f] && t.iter().any(|&v| marked[v as usize]) {
                    in_band[f] = true;
                }
            }
            for (f, t) in faces_in.iter().enumerate() {
                if in_band[f] {
                    for &v in t {
                        marked[v as usize] = true;
                    }
                }
            }
        }
        let faces: Vec<u32> = (0..faces_in.len() as u32).filter(|&f| in_band[f as usize]).collect();
        let mut vertex_local = vec![NONE; mesh.n_vertices()];
        let mut vertices: Vec<u32> = faces.iter().flat_map(|&f| faces_in[f as usize]).collect();
        vertices.sort_unstable();
        vertices.dedup();
        for (i, &v) in vertices.iter().enumerate() {
            vertex_local[v as usize] = i as u32;
        }
        let mut face_local = vec![NONE; faces_in.len()];
        for (i, &f) in faces.iter().enumerate() {
            face_local[f as usize] = i as u32;
        }
        let mut is_entry = vec![false; vertices.len()];
        for (f, t) in faces_in.iter().enumerate() {
            if !in_band[f] {
                for &v in t {
                    if vertex_local[v as usize] != NONE {
                        is_entry[vertex_local[v as usize] as usize] = true;
                    }
                }
            }
        }
        let entry = (0..vertices.len() as u32).filter(|&i| is_entry[i as usize]).collect();
        let pos = mesh.positions();
        let sub = TriMesh::new(
            vertices.iter().map(|&v| pos[v as usize]).collect(),
            faces.iter().map(|&f| faces_in[f as usize].map(|v| vertex_local[v as usize])).collect(),
        )
        .map_err(|_| crate::GeodesicsError::DegenerateFace { face: faces[0] as usize })?;
        let surf = Surface::new(&sub);
        if let Some(f) = surf.degenerate_face {
            return Err(crate::GeodesicsError::DegenerateFace { face: faces[f] as usize });
        }
        Ok(Some(Self { faces, vertices, face_local, entry, surf }))
    }

    /// Local index of input vertex `v`.
    pub fn local(&self, v: u32) -> Option<usize> {
        self.vertices.binary_search(&v).ok()
    }

    /// Band distances (local indices) given the current distance `d` of every input vertex and
    /// the sources: vertex sources and face points at distance zero.
    /// `known` lists input vertices with distances known exactly (the sources' disk), seeded as
    /// they are.
    pub fn solve(&self, d: &[f64], known: &[(u32, f64)], points: &[(u32, [f64; 3])]) -> Vec<f64> {
        let mut seeds: Vec<(u32, f64)> = self
            .entry
            .iter()
            .map(|&i| (i, d[self.vertices[i as usize] as usize]))
            .filter(|(_, x)| x.is_finite())
            .collect();
        seeds.extend(known.iter().filter_map(|&(v, x)| self.local(v).map(|i| (i as u32, x))));
        let pts: Vec<(u32, [f64; 3])> = points
            .iter()
            .filter(|(f, _)| self.face_local[*f as usize] != NONE)
            .map(|&(f, b)| (self.face_local[f as usize], b))
            .collect();
        if seeds.is_empty() && pts.is_empty() {
            return vec![f64::INFINITY; self.vertices.len()];
        }
        propagate_seeded(&self.surf, self.vertices.len(), &seeds, &pts)
    }
}
