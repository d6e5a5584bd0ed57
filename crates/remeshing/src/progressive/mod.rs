//! Progressive meshes (Hoppe 1996): a base mesh and the vertex splits that undo a decimation's
//! edge collapses one by one, so that one file holds the mesh at every face count between the
//! base and the input.
//!
//! Numbering: the base mesh has the surviving vertices and faces in input order; split `i`
//! appends one vertex (`vt`, index `n_base_vertices + i`) and its one or two faces. A split
//! moves `vs` back to its position before the collapse, puts `vt` where the removed vertex was,
//! turns the corner `vs` of every listed face into `vt` and appends the faces on the split edge.
//! Refining through every split gives the input mesh back exactly: the same positions and faces
//! (corner order included) up to this renumbering. Vertex attributes are not stored.

mod format;

pub use format::{MAGIC, VERSION, read, read_bytes, write, write_bytes};

use std::ops::Range;

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::nalgebra::Point3;
use meridian_mesh_core::seamed::SeamedMesh;

use crate::decimate::{self, DecimateParams, Decimated};
use crate::error::{RemeshError, Result};

/// One vertex split: the inverse of one edge collapse.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexSplit {
    /// The vertex that splits.
    pub vs: u32,
    /// Position of `vs` in the coarser mesh (after the collapse).
    pub vs_coarse: Point3<f64>,
    /// Position of `vs` in the finer mesh.
    pub vs_fine: Point3<f64>,
    /// Position of the new vertex `vt`.
    pub vt: Point3<f64>,
    /// The faces on the split edge (one on a boundary, two inside), appended in this order.
    pub new_faces: Vec<[u32; 3]>,
    /// Faces whose corner `vs` becomes `vt`.
    pub moved: Vec<u32>,
}

/// A base mesh and its vertex splits.
#[derive(Clone, Debug, PartialEq)]
pub struct ProgressiveMesh {
    pub(crate) base_positions: Vec<Point3<f64>>,
    pub(crate) base_faces: Vec<[u32; 3]>,
    pub(crate) splits: Vec<VertexSplit>,
}

/// A progressive mesh at some level: the mesh after the first `level` splits.
#[derive(Clone, Debug)]
pub struct Level<'a> {
    pm: &'a ProgressiveMesh,
    positions: Vec<Point3<f64>>,
    faces: Vec<[u32; 3]>,
    level: usize,
}

impl ProgressiveMesh {
    /// Builds a progressive mesh from its parts, checking every index against the mesh it
    /// applies to (what [`read`] does with a file).
    ///
    /// # Errors
    /// [`RemeshError::InvalidParameter`] (`progressive mesh`) naming the first bad record.
    pub fn new(
        base_positions: Vec<Point3<f64>>,
        base_faces: Vec<[u32; 3]>,
        splits: Vec<VertexSplit>,
    ) -> Result<Self> {
        let pm = Self { base_positions, base_faces, splits };
        pm.validate()
            .map_err(|reason| RemeshError::InvalidParameter { name: "progressive mesh", reason })?;
        Ok(pm)
    }

    /// Checks what [`Level`] relies on: indices in range when each split applies, faces
    /// without repeated vertices, finite positions, and a valid base mesh.
    pub(crate) fn validate(&self) -> std::result::Result<(), String> {
        if self.base_faces.is_empty() {
            return Err("the base mesh has no faces".into());
        }
        let finite = |p: &Point3<f64>| p.coords.iter().all(|c| c.is_finite());
        if let Some(i) = self.base_positions.iter().position(|p| !finite(p)) {
            return Err(format!("base vertex {i} has a non-finite coordinate"));
        }
        let good_face = |t: &[u32; 3], n: usize| {
            t.iter().all(|&i| (i as usize) < n) && t[0] != t[1] && t[1] != t[2] && t[0] != t[2]
        };
        let mut nv = self.base_positions.len();
        if let Some(f) = self.base_faces.iter().position(|t| !good_face(t, nv)) {
            return Err(format!("base face {f} has a vertex out of range or repeated"));
        }
        // Whether each face has the split vertex is checked by simulating the splits'
        // effect on the faces; positions do not matter for it.
        let mut faces = self.base_faces.clone();
        for (i, s) in self.splits.iter().enumerate() {
            let bad = |what: &str| Err(format!("split {i}: {what}"));
            if s.vs as usize >= nv {
                return bad("the splitting vertex is out of range");
            }
            if ![s.vs_coarse, s.vs_fine, s.vt].iter().all(finite) {
                return bad("a non-finite position");
            }
            if !(1..=2).contains(&s.new_faces.len()) {
                return bad("a split adds one or two faces");
            }
            let vt = nv as u32;
            nv += 1;
            for &f in &s.moved {
                let Some(t) = faces.get_mut(f as usize) else {
                    return bad("a moved face is out of range");
                };
                let Some(k) = t.iter().position(|&w| w == s.vs) else {
                    return bad("a moved face does not have the splitting vertex");
                };
                t[k] = vt;
            }
            for t in &s.new_faces {
                if !good_face(t, nv) || !t.contains(&s.vs) || !t.contains(&vt) {
                    return bad("a new face must have both split vertices and no repeated one");
                }
                faces.push(*t);
            }
        }
        Ok(())
    }

    /// Decimates `mesh` like [`decimate::decimate`] and records the collapses as vertex splits.
    ///
    /// ```
    /// use meridian_remeshing::{DecimateParams, ProgressiveMesh};
    /// let torus = meridian_mesh_core::shapes::torus(1.0, 0.4, 32, 16)?;
    /// let (pm, out) = ProgressiveMesh::build(&torus, &DecimateParams::to_faces(100))?;
    /// assert_eq!(pm.base_mesh()?.faces(), out.mesh.faces());
    /// assert_eq!(pm.n_full_faces(), torus.n_faces());
    /// let mid = pm.mesh_at(500)?;
    /// assert!(mid.n_faces() <= 500 && mid.n_faces() >= 499);
    /// # Ok::<(), meridian_remeshing::RemeshError>(())
    /// ```
    ///
    /// # Errors
    /// As [`decimate::decimate`].
    pub fn build(mesh: &TriMesh, params: &DecimateParams) -> Result<(Self, Decimated)> {
        let (pm, out) = Self::build_seamed(&SeamedMesh::from_mesh(mesh.clone()), params)?;
        let out =
            Decimated { mesh: out.mesh.into_mesh(), report: out.report, quality: out.quality };
        Ok((pm, out))
    }

    /// [`ProgressiveMesh::build`] for a mesh with per-corner UVs and normals: the collapse
    /// sequence of [`decimate::decimate_seamed`] (the base mesh is its output's geometry).
    ///
    /// # Errors
    /// As [`decimate::decimate`].
    pub fn build_seamed(
        mesh: &SeamedMesh,
        params: &DecimateParams,
    ) -> Result<(Self, Decimated<SeamedMesh>)> {
        let (out, engine) = decimate::run(mesh, params, true)?;
        let (mut vmap, kept) = engine.vertex_numbering();
        for (next, c) in (kept.len() as u32..).zip(engine.collapses.iter().rev()) {
            vmap[c.removed as usize] = next;
        }
        let mut fmap = vec![u32::MAX; engine.faces.len()];
        let mut nf = 0u32;
        for (f, _) in engine.face_alive.iter().enumerate().filter(|(_, a)| **a) {
            fmap[f] = nf;
            nf += 1;
        }
        for c in engine.collapses.iter().rev() {
            for f in c.removed_faces.into_iter().filter(|&f| f != decimate::NONE) {
                fmap[f as usize] = nf;
                nf += 1;
            }
        }
        let base_positions = out.mesh.mesh().positions().to_vec();
        let base_faces = out.mesh.mesh().faces().to_vec();
        let splits = engine
            .collapses
            .iter()
            .rev()
            .map(|c| split_of(c, &engine.faces, &engine.moved, &vmap, &fmap))
            .collect();
        Ok((Self { base_positions, base_faces, splits }, out))
    }

    /// Faces of the base mesh.
    pub fn n_base_faces(&self) -> usize {
        self.base_faces.len()
    }

    /// Vertices of the base mesh.
    pub fn n_base_vertices(&self) -> usize {
        self.base_positions.len()
    }

    /// The vertex splits, coarse to fine.
    pub fn splits(&self) -> &[VertexSplit] {
        &self.splits
    }

    /// Faces after every split.
    pub fn n_full_faces(&self) -> usize {
        self.base_faces.len() + self.splits.iter().map(|s| s.new_faces.len()).sum::<usize>()
    }

    /// The base mesh.
    ///
    /// # Errors
    /// [`RemeshError::Mesh`] if the base is not a valid mesh (only for hand-built data).
    pub fn base_mesh(&self) -> Result<TriMesh> {
        self.level().mesh()
    }

    /// The mesh at the base level, to refine or coarsen.
    pub fn level(&self) -> Level<'_> {
        Level {
            pm: self,
            positions: self.base_positions.clone(),
            faces: self.base_faces.clone(),
            level: 0,
        }
    }

    /// The finest mesh with at most `faces` faces.
    ///
    /// # Errors
    /// [`RemeshError::InvalidParameter`] (`faces`) outside the range from the base's face count
    /// to the full one.
    pub fn mesh_at(&self, faces: usize) -> Result<TriMesh> {
        let mut level = self.level();
        level.to_faces(faces)?;
        level.mesh()
    }
}

/// The split that undoes collapse `c`, in the progressive numbering.
fn split_of(
    c: &decimate::Collapse,
    faces: &[[u32; 3]],
    moved: &[u32],
    vmap: &[u32],
    fmap: &[u32],
) -> VertexSplit {
    let range: Range<usize> = c.moved.clone();
    VertexSplit {
        vs: vmap[c.kept as usize],
        vs_coarse: c.kept_after,
        vs_fine: c.kept_before,
        vt: c.removed_before,
        // Removed faces are never edited again: their corners are those at the collapse.
        new_faces: c
            .removed_faces
            .iter()
            .filter(|&&f| f != decimate::NONE)
            .map(|&f| faces[f as usize].map(|v| vmap[v as usize]))
            .collect(),
        moved: moved[range].iter().map(|&f| fmap[f as usize]).collect(),
    }
}

impl Level<'_> {
    /// Splits applied so far.
    pub fn level(&self) -> usize {
        self.level
    }

    /// Current face count.
    pub fn n_faces(&self) -> usize {
        self.faces.len()
    }

    /// Applies the next split; false at the finest level.
    pub fn refine(&mut self) -> bool {
        let Some(s) = self.pm.splits.get(self.level) else { return false };
        let vt = self.positions.len() as u32;
        self.positions.push(s.vt);
        self.positions[s.vs as usize] = s.vs_fine;
        for &f in &s.moved {
            for w in self.faces[f as usize].iter_mut() {
                if *w == s.vs {
                    *w = vt;
                }
            }
        }
        self.faces.extend_from_slice(&s.new_faces);
        self.level += 1;
        true
    }

    /// Undoes the last split; false at the base level.
    pub fn coarsen(&mut self) -> bool {
        if self.level == 0 {
            return false;
        }
        self.level -= 1;
        let s = &self.pm.splits[self.level];
        let vt = (self.positions.len() - 1) as u32;
        self.faces.truncate(self.faces.len() - s.new_faces.len());
        for &f in &s.moved {
            for w in self.faces[f as usize].iter_mut() {
                if *w == vt {
                    *w = s.vs;
                }
            }
        }
        self.positions.pop();
        self.positions[s.vs as usize] = s.vs_coarse;
        true
    }

    /// Refines or coarsens to the finest level with at most `faces` faces.
    ///
    /// # Errors
    /// [`RemeshError::InvalidParameter`] (`faces`) below the base's face count or above the
    /// full one.
    pub fn to_faces(&mut self, faces: usize) -> Result<()> {
        let (lo, hi) = (self.pm.n_base_faces(), self.pm.n_full_faces());
        if faces < lo || faces > hi {
            return Err(RemeshError::InvalidParameter {
                name: "faces",
                reason: format!(
                    "is {faces}; this progressive mesh has from {lo} (its base) to {hi} faces"
                ),
            });
        }
        while self.faces.len() > faces && self.coarsen() {}
        while let Some(s) = self.pm.splits.get(self.level) {
            if self.faces.len() + s.new_faces.len() > faces {
                break;
            }
            self.refine();
        }
        Ok(())
    }

    /// The mesh at this level.
    ///
    /// # Errors
    /// [`RemeshError::Mesh`] when a position is out of mesh-core's range (only for hand-built
    /// data; a built or read progressive mesh has been checked).
    pub fn mesh(&self) -> Result<TriMesh> {
        Ok(TriMesh::new(self.positions.clone(), self.faces.clone())?)
    }
}

#[cfg(test)]
mod tests;
