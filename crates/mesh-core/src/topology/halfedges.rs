//! Half-edge connectivity for edge-manifold, consistently oriented meshes.

use crate::edges::Edges;
use crate::error::MeshError;

/// Half-edge connectivity.
///
/// Numbering: interior half-edge `h = 3·f + k` runs from corner `k` of face `f` to corner
/// `k + 1` (mod 3), so `next(h) = 3·f + (k + 1) % 3` and `face(h) = f`. Every boundary edge gets
/// a second, *boundary* half-edge with index `≥ 3·F` and no face; boundary half-edges run against
/// the face direction and their `next` follows the boundary loop, so `twin` is defined for every
/// half-edge and `next` is a permutation. At a pinched boundary vertex the boundary `next` pairs
/// incoming and outgoing boundary half-edges in index order (any pairing is a valid one).
///
/// ```
/// let s = meridian_mesh_core::shapes::icosphere(1)?;
/// let h = s.halfedges()?;
/// assert_eq!(h.len(), 3 * s.n_faces());
/// for i in 0..h.len() as u32 {
///     assert_eq!(h.twin(h.twin(i)), i);
///     assert_eq!(h.vertex(h.twin(i)), h.vertex(h.next(i)));
/// }
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Halfedges {
    n_interior: usize,
    twin: Vec<u32>,
    /// `next` of boundary half-edges, indexed by `h - n_interior`.
    boundary_next: Vec<u32>,
    /// Tail vertex of every half-edge.
    tail: Vec<u32>,
    edge: Vec<u32>,
}

/// Why a half-edge structure could not be built (kept in the cache; turned into a
/// [`MeshError`] on each request).
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum HalfedgeFailure {
    NonManifold(Vec<[u32; 2]>),
    Inconsistent(Vec<[u32; 2]>),
}

impl HalfedgeFailure {
    pub(crate) fn to_error(&self) -> MeshError {
        match self {
            Self::NonManifold(edges) => MeshError::NotEdgeManifold { edges: edges.clone() },
            Self::Inconsistent(edges) => {
                MeshError::InconsistentOrientation { edges: edges.clone() }
            }
        }
    }
}

impl Halfedges {
    pub(crate) fn build(faces: &[[u32; 3]], edges: &Edges) -> Result<Self, HalfedgeFailure> {
        let bad: Vec<[u32; 2]> = edges.non_manifold().map(|e| edges.vertices()[e]).collect();
        if !bad.is_empty() {
            return Err(HalfedgeFailure::NonManifold(bad));
        }
        let n_interior = 3 * faces.len();
        let n_boundary = edges.boundary().count();
        let n = n_interior + n_boundary;
        let mut twin = vec![0u32; n];
        let mut tail = vec![0u32; n];
        let mut edge = vec![0u32; n];
        for (f, t) in faces.iter().enumerate() {
            for k in 0..3 {
                tail[3 * f + k] = t[k];
                edge[3 * f + k] = edges.face_edges()[f][(k + 2) % 3];
            }
        }
        // Interior half-edge of face f on the edge opposite its corner k.
        let he_of = |(f, k): (usize, usize)| -> usize { 3 * f + (k + 1) % 3 };
        let mut inconsistent = Vec::new();
        let mut next_boundary = n_interior;
        for e in 0..edges.len() {
            let mut corners = edges.corners_of(e);
            match (corners.len(), corners.next(), corners.next()) {
                (2, Some(fk), Some(gk)) => {
                    let (a, b) = (he_of(fk), he_of(gk));
                    if tail[a] == tail[b] {
                        inconsistent.push(edges.vertices()[e]);
                    }
                    twin[a] = b as u32;
                    twin[b] = a as u32;
                }
                (1, Some(fk), _) => {
                    let a = he_of(fk);
                    let b = next_boundary;
                    next_boundary += 1;
                    // The boundary half-edge starts where its interior twin ends.
                    tail[b] = tail[3 * (a / 3) + (a % 3 + 1) % 3];
                    edge[b] = e as u32;
                    twin[a] = b as u32;
                    twin[b] = a as u32;
                }
                _ => {}
            }
        }
        if !inconsistent.is_empty() {
            return Err(HalfedgeFailure::Inconsistent(inconsistent));
        }
        // next(b) for boundary b: the boundary half-edge leaving head(b) = tail(twin(b)).
        let mut outgoing: Vec<(u32, u32)> = (n_interior..n).map(|b| (tail[b], b as u32)).collect();
        let mut incoming: Vec<(u32, u32)> =
            (n_interior..n).map(|b| (tail[twin[b] as usize], b as u32)).collect();
        outgoing.sort_unstable();
        incoming.sort_unstable();
        let mut boundary_next = vec![0u32; n_boundary];
        for (&(_, b_in), &(_, b_out)) in incoming.iter().zip(&outgoing) {
            boundary_next[b_in as usize - n_interior] = b_out;
        }
        Ok(Self { n_interior, twin, boundary_next, tail, edge })
    }

    /// Number of half-edges (interior and boundary).
    pub fn len(&self) -> usize {
        self.twin.len()
    }

    /// True when there are no half-edges (never for a valid mesh).
    pub fn is_empty(&self) -> bool {
        self.twin.is_empty()
    }

    /// Number of interior half-edges (`3·F`); boundary half-edges follow them.
    pub fn n_interior(&self) -> usize {
        self.n_interior
    }

    /// The opposite half-edge on the same edge.
    #[inline]
    pub fn twin(&self, h: u32) -> u32 {
        self.twin[h as usize]
    }

    /// The next half-edge around the face (or along the boundary loop).
    #[inline]
    pub fn next(&self, h: u32) -> u32 {
        let h = h as usize;
        if h < self.n_interior {
            (3 * (h / 3) + (h % 3 + 1) % 3) as u32
        } else {
            self.boundary_next[h - self.n_interior]
        }
    }

    /// Tail (origin) vertex of `h`.
    #[inline]
    pub fn vertex(&self, h: u32) -> u32 {
        self.tail[h as usize]
    }

    /// Head (target) vertex of `h`.
    #[inline]
    pub fn head(&self, h: u32) -> u32 {
        self.tail[self.twin[h as usize] as usize]
    }

    /// Face of `h`; `None` for a boundary half-edge.
    #[inline]
    pub fn face(&self, h: u32) -> Option<u32> {
        ((h as usize) < self.n_interior).then_some(h / 3)
    }

    /// Edge (index into [`Edges`]) of `h`.
    #[inline]
    pub fn edge(&self, h: u32) -> u32 {
        self.edge[h as usize]
    }

    /// True for boundary half-edges (those without a face).
    #[inline]
    pub fn is_boundary(&self, h: u32) -> bool {
        h as usize >= self.n_interior
    }
}
