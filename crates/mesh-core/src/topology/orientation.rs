//! Orientability and consistent re-orientation.

use std::collections::VecDeque;

use super::components::Components;
use crate::edges::Edges;
use crate::error::Result;
use crate::mesh::TriMesh;

/// Relative orientation of every face, found by propagating across edges with exactly two faces.
///
/// Faces are visited breadth-first from the lowest unvisited face ("seed"); a *patch* is the set
/// of faces reached from one seed. Two faces sharing an edge are consistent when they traverse it
/// in opposite directions. Orientation does not propagate across non-manifold edges (more than
/// two faces), so a component joined only through such edges holds several patches.
#[derive(Clone, Debug, PartialEq)]
pub struct Orientation {
    /// `flip[f]`: whether face `f` must be reversed to agree with the seed of its patch.
    flip: Vec<bool>,
    /// Patch of every face, numbered in the order of their seeds (lowest face).
    patch: Vec<u32>,
    /// Number of patches.
    n_patches: usize,
    /// Edges where the propagation met a contradiction (a Möbius-like twist), in the order found.
    conflicts: Vec<u32>,
    /// A face at each conflicting edge (to find its component).
    conflict_faces: Vec<u32>,
    /// Orientable flag per component.
    orientable: Vec<bool>,
}

/// Direction of edge `e`, opposite corner `k` of face `f`: true when `f` traverses it `a → b`
/// (`a < b`).
fn forward(faces: &[[u32; 3]], edges: &Edges, (f, k): (usize, usize), e: usize) -> bool {
    faces[f][(k + 1) % 3] == edges.vertices()[e][0]
}

impl Orientation {
    /// Propagates orientation over the faces of a mesh; `components` gives the per-component
    /// flags.
    pub fn build(faces: &[[u32; 3]], edges: &Edges, components: &Components) -> Self {
        let mut o = Self::propagate(faces, edges);
        o.set_components(components);
        o
    }

    /// The result of the propagation on a consistently oriented mesh whose patches are its
    /// `n_components` components (`patch` the component of every face): nothing flips.
    pub(crate) fn consistent(patch: Vec<u32>, n_components: usize) -> Self {
        Self {
            flip: vec![false; patch.len()],
            patch,
            n_patches: n_components,
            conflicts: Vec::new(),
            conflict_faces: Vec::new(),
            orientable: vec![true; n_components],
        }
    }

    /// The propagation alone (independent of the components, so it can run beside them).
    pub(crate) fn propagate(faces: &[[u32; 3]], edges: &Edges) -> Self {
        let n = faces.len();
        let mut flip = vec![false; n];
        let mut patch = vec![u32::MAX; n];
        let mut conflicts = Vec::new();
        let mut conflict_faces = Vec::new();
        let mut queue = VecDeque::new();
        let mut n_patches = 0u32;
        for seed in 0..n {
            if patch[seed] != u32::MAX {
                continue;
            }
            patch[seed] = n_patches;
            queue.push_back(seed);
            while let Some(f) = queue.pop_front() {
                for (kf, &e) in edges.face_edges()[f].iter().enumerate() {
                    let e = e as usize;
                    let mut corners = edges.corners_of(e);
                    let (2, Some(a), Some(b)) = (corners.len(), corners.next(), corners.next())
                    else {
                        continue;
                    };
                    let (g, kg) = if a.0 == f { b } else { a };
                    // Same traversal direction means one of the two must flip.
                    let same =
                        forward(faces, edges, (f, kf), e) == forward(faces, edges, (g, kg), e);
                    let want = flip[f] ^ same;
                    if patch[g] == u32::MAX {
                        patch[g] = n_patches;
                        flip[g] = want;
                        queue.push_back(g);
                    } else if flip[g] != want && f < g {
                        // Each contradiction is seen from both faces; record it once.
                        conflicts.push(e as u32);
                        conflict_faces.push(f as u32);
                    }
                }
            }
            n_patches += 1;
        }
        Self {
            flip,
            patch,
            n_patches: n_patches as usize,
            conflicts,
            conflict_faces,
            orientable: Vec::new(),
        }
    }

    /// Fills the per-component flags: a component is orientable when none of its edges is a
    /// contradiction.
    pub(crate) fn set_components(&mut self, components: &Components) {
        let mut orientable = vec![true; components.len()];
        for &f in &self.conflict_faces {
            orientable[components.face_component()[f as usize] as usize] = false;
        }
        self.orientable = orientable;
    }

    /// Whether every component is orientable.
    pub fn is_orientable(&self) -> bool {
        self.orientable.iter().all(|&o| o)
    }

    /// Orientable flag per component.
    pub fn orientable(&self) -> &[bool] {
        &self.orientable
    }

    /// Edges at which propagation met a contradiction (empty when orientable).
    pub fn conflicting_edges(&self) -> &[u32] {
        &self.conflicts
    }

    /// Whether the faces are consistently oriented already (no face needs flipping and no
    /// contradiction).
    pub fn is_consistent(&self) -> bool {
        self.conflicts.is_empty() && !self.flip.iter().any(|&f| f)
    }

    /// Patch of every face.
    pub fn patch(&self) -> &[u32] {
        &self.patch
    }

    /// Number of patches.
    pub fn n_patches(&self) -> usize {
        self.n_patches
    }
}

/// Which of the two consistent orientations of a patch [`reorient`] keeps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Reorient {
    /// Flip the fewer faces; on a tie keep the orientation of the patch's lowest face.
    #[default]
    FewestFlips,
    /// Keep the orientation of the lowest face of every patch.
    LowestFace,
    /// As `FewestFlips`, then reverse every closed patch (no boundary edge, only two-face edges)
    /// whose signed volume is negative, so closed surfaces face outward.
    Outward,
}

/// The result of [`reorient`].
#[derive(Clone, Debug, PartialEq)]
pub struct Reoriented {
    /// The re-oriented mesh (same vertices; flipped faces have corners 1 and 2 swapped).
    pub mesh: TriMesh,
    /// Faces that were reversed, in increasing order.
    pub flipped_faces: Vec<u32>,
    /// Components that are not orientable: their faces are oriented consistently along a
    /// spanning tree of the patch, but some edges necessarily stay inconsistent.
    pub non_orientable_components: Vec<u32>,
}

/// Orients every patch of faces consistently, returning a new mesh.
///
/// ```
/// use meridian_mesh_core::{shapes, topology::{reorient, Reorient}, TriMesh};
/// let s = shapes::icosphere(1)?;
/// let mut faces = s.faces().to_vec();
/// faces[3].swap(1, 2);
/// let flipped = TriMesh::new(s.positions().to_vec(), faces)?;
/// assert!(!flipped.topology().is_consistently_oriented());
/// let fixed = reorient(&flipped, Reorient::Outward)?;
/// assert_eq!(fixed.flipped_faces, vec![3]);
/// assert_eq!(fixed.mesh.faces(), s.faces());
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// None in practice (the new mesh has the same valid indices); the `Result` is kept for the
/// mesh constructor's checks.
pub fn reorient(mesh: &TriMesh, mode: Reorient) -> Result<Reoriented> {
    let topo = mesh.topology();
    let edges = mesh.edges();
    let o = topo.orientation();
    let faces = mesh.faces();
    let np = o.n_patches();
    let mut size = vec![0usize; np];
    let mut flips = vec![0usize; np];
    for f in 0..faces.len() {
        size[o.patch[f] as usize] += 1;
        flips[o.patch[f] as usize] += usize::from(o.flip[f]);
    }
    let mut invert: Vec<bool> = match mode {
        Reorient::LowestFace => vec![false; np],
        Reorient::FewestFlips | Reorient::Outward => {
            (0..np).map(|p| 2 * flips[p] > size[p]).collect()
        }
    };
    if mode == Reorient::Outward {
        let mut closed = vec![true; np];
        let mut volume = vec![0.0f64; np];
        for f in 0..faces.len() {
            let p = o.patch[f] as usize;
            if edges.face_edges()[f].iter().any(|&e| edges.valence(e as usize) != 2) {
                closed[p] = false;
            }
            let [a, b, c] = mesh.triangle(f);
            let v = a.coords.dot(&b.coords.cross(&c.coords)) / 6.0;
            volume[p] += if o.flip[f] ^ invert[p] { -v } else { v };
        }
        for p in 0..np {
            if closed[p] && volume[p] < 0.0 {
                invert[p] = !invert[p];
            }
        }
    }
    let mut new_faces = faces.to_vec();
    let mut flipped_faces = Vec::new();
    for (f, t) in new_faces.iter_mut().enumerate() {
        if o.flip[f] ^ invert[o.patch[f] as usize] {
            t.swap(1, 2);
            flipped_faces.push(f as u32);
        }
    }
    let non_orientable_components =
        (0..o.orientable.len()).filter(|&c| !o.orientable[c]).map(|c| c as u32).collect();
    let mesh =
        TriMesh::with_attributes(mesh.positions().to_vec(), new_faces, mesh.attributes().clone())?;
    Ok(Reoriented { mesh, flipped_faces, non_orientable_components })
}
