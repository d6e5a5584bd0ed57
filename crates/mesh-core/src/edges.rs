//! Unique undirected edges and their incidence with faces.

/// Unique undirected edges of a triangle soup, with face–edge incidence.
///
/// Conventions (shared by every crate that indexes edges, e.g. DEC's `d0`/`d1`):
/// - edge `e` joins `vertices()[e] = [a, b]` with `a < b`; its fixed orientation runs `a → b`;
/// - edges are sorted lexicographically by `[a, b]`, so the numbering depends only on the faces;
/// - `face_edges()[f][k]` is the edge opposite corner `k` of face `f`, i.e. joining corners
///   `k + 1` and `k + 2` (mod 3), as libigl's `edge_topology`/`cotmatrix` do;
/// - an edge may have any number of incident faces (non-manifold edges have more than two).
#[derive(Clone, Debug, PartialEq)]
pub struct Edges {
    vertices: Vec<[u32; 2]>,
    face_edges: Vec<[u32; 3]>,
    /// CSR offsets into `incident`: faces of edge `e` are `incident[offsets[e]..offsets[e + 1]]`.
    offsets: Vec<u32>,
    /// Incident faces, in increasing face order per edge.
    incident: Vec<u32>,
    /// For each entry of `incident`, the corner of that face opposite the edge (0, 1 or 2).
    incident_corner: Vec<u8>,
}

impl Edges {
    /// Builds the edge structure of `faces` (indices must be valid; [`crate::TriMesh`] ensures it).
    pub fn build(faces: &[[u32; 3]], n_vertices: usize) -> Self {
        // A counting sort by the lower endpoint, then a sort of each (short) bucket by the
        // upper endpoint and corner id: the same order as one global sort of the keys
        // `(lo, hi, corner)`, several times cheaper than a comparison sort of all 3F corners.
        // The corner id keeps the order deterministic (face order within an edge).
        let n = faces.iter().flatten().map(|&v| v as usize + 1).max().unwrap_or(0).max(n_vertices);
        let ends = |t: &[u32; 3], k: usize| {
            let (a, b) = (t[(k + 1) % 3], t[(k + 2) % 3]);
            if a < b { (a, b) } else { (b, a) }
        };
        let mut start = vec![0u32; n + 1];
        for t in faces {
            for k in 0..3 {
                start[ends(t, k).0 as usize + 1] += 1;
            }
        }
        for v in 0..n {
            start[v + 1] += start[v];
        }
        // Bucket entries: the upper endpoint in the high bits, the corner in the low bits.
        let mut fill = start.clone();
        let mut keys = vec![0u64; 3 * faces.len()];
        for (f, t) in faces.iter().enumerate() {
            for k in 0..3 {
                let (lo, hi) = ends(t, k);
                let slot = &mut fill[lo as usize];
                keys[*slot as usize] = (u64::from(hi) << 32) | (f * 3 + k) as u64;
                *slot += 1;
            }
        }
        drop(fill);

        let mut vertices = Vec::with_capacity(keys.len() / 2 + 1);
        let mut offsets = Vec::with_capacity(keys.len() / 2 + 2);
        // Entry i of `incident` (and of `incident_corner`) is key i in the sorted order, so both
        // are written in place through zipped slices (no capacity or bounds checks per corner).
        let mut incident = vec![0u32; keys.len()];
        let mut incident_corner = vec![0u8; keys.len()];
        let mut face_edges = vec![[0u32; 3]; faces.len()];
        for lo in 0..n {
            let (begin, end) = (start[lo] as usize, start[lo + 1] as usize);
            let bucket = &mut keys[begin..end];
            // Placed in corner order, so a bucket is often sorted already.
            if !bucket.is_sorted() {
                bucket.sort_unstable();
            }
            let mut last = u32::MAX;
            for (i, ((&key, f_out), k_out)) in bucket
                .iter()
                .zip(&mut incident[begin..end])
                .zip(&mut incident_corner[begin..end])
                .enumerate()
            {
                let (hi, corner) = ((key >> 32) as u32, key as u32 as usize);
                if hi != last {
                    offsets.push((begin + i) as u32);
                    vertices.push([lo as u32, hi]);
                    last = hi;
                }
                let e = (vertices.len() - 1) as u32;
                let (f, k) = (corner / 3, corner % 3);
                face_edges[f][k] = e;
                *f_out = f as u32;
                *k_out = k as u8;
            }
        }
        offsets.push(incident.len() as u32);
        Self { vertices, face_edges, offsets, incident, incident_corner }
    }

    /// Number of unique edges.
    pub fn len(&self) -> usize {
        self.vertices.len()
    }

    /// True when there are no edges.
    pub fn is_empty(&self) -> bool {
        self.vertices.is_empty()
    }

    /// Endpoints `[a, b]`, `a < b`, of every edge.
    pub fn vertices(&self) -> &[[u32; 2]] {
        &self.vertices
    }

    /// For each face, the edges opposite its three corners.
    pub fn face_edges(&self) -> &[[u32; 3]] {
        &self.face_edges
    }

    /// Faces incident to edge `e`, in increasing order (a face appears once per time it uses the
    /// edge; duplicate faces appear separately).
    pub fn faces_of(&self, e: usize) -> &[u32] {
        &self.incident[self.offsets[e] as usize..self.offsets[e + 1] as usize]
    }

    /// The incident faces of edge `e` with, for each, the corner `k` of that face opposite the
    /// edge (`face_edges()[f][k] == e`), in the order of [`Edges::faces_of`].
    ///
    /// ```
    /// let mesh = meridian_mesh_core::shapes::disk(1.0, 2, 8)?;
    /// let edges = mesh.edges();
    /// for e in 0..edges.len() {
    ///     for (f, k) in edges.corners_of(e) {
    ///         assert_eq!(edges.face_edges()[f][k] as usize, e);
    ///     }
    /// }
    /// # Ok::<(), meridian_mesh_core::MeshError>(())
    /// ```
    pub fn corners_of(&self, e: usize) -> impl ExactSizeIterator<Item = (usize, usize)> + '_ {
        let range = self.offsets[e] as usize..self.offsets[e + 1] as usize;
        self.incident[range.clone()]
            .iter()
            .zip(&self.incident_corner[range])
            .map(|(&f, &k)| (f as usize, usize::from(k)))
    }

    /// The lowest-numbered face of edge `e` and its corner opposite `e` (every edge has at least
    /// one face: edges are built from faces).
    pub fn first_corner(&self, e: usize) -> (usize, usize) {
        let i = self.offsets[e] as usize;
        (self.incident[i] as usize, usize::from(self.incident_corner[i]))
    }

    /// The corner of face `f` opposite edge `e`, or `None` when `f` does not use `e`.
    pub fn opposite_corner(&self, f: usize, e: usize) -> Option<usize> {
        self.face_edges.get(f)?.iter().position(|&x| x as usize == e)
    }

    /// Per-vertex flags: `true` for the endpoints of boundary edges (edges with one incident
    /// face). `n_vertices` sets the length (vertices beyond the faces' range are `false`).
    pub fn boundary_vertices(&self, n_vertices: usize) -> Vec<bool> {
        let mut flags = vec![false; n_vertices];
        for e in self.boundary() {
            for v in self.vertices[e] {
                if let Some(flag) = flags.get_mut(v as usize) {
                    *flag = true;
                }
            }
        }
        flags
    }

    /// Number of faces incident to edge `e`.
    pub fn valence(&self, e: usize) -> usize {
        (self.offsets[e + 1] - self.offsets[e]) as usize
    }

    /// Edges with exactly one incident face.
    pub fn boundary(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.len()).filter(|&e| self.valence(e) == 1)
    }

    /// Edges with more than two incident faces.
    pub fn non_manifold(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.len()).filter(|&e| self.valence(e) > 2)
    }

    /// Index of the edge joining `a` and `b`, if any (binary search).
    pub fn find(&self, a: u32, b: u32) -> Option<usize> {
        let key = if a < b { [a, b] } else { [b, a] };
        self.vertices.binary_search(&key).ok()
    }

    /// Orientation of edge `face_edges()[f][k]` within face `f`: `+1` when the face traverses it
    /// `a → b` (its fixed orientation), `-1` otherwise.
    pub fn sign_in_face(&self, faces: &[[u32; 3]], f: usize, k: usize) -> f64 {
        let t = faces[f];
        let e = self.face_edges[f][k] as usize;
        if self.vertices[e][0] == t[(k + 1) % 3] { 1.0 } else { -1.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The structure by one global sort of the corner keys (the definition of the order).
    fn by_global_sort(faces: &[[u32; 3]]) -> Edges {
        let mut keys: Vec<(u64, u32)> = faces
            .iter()
            .enumerate()
            .flat_map(|(f, t)| {
                (0..3).map(move |k| {
                    let (a, b) = (t[(k + 1) % 3], t[(k + 2) % 3]);
                    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
                    ((u64::from(lo) << 32) | u64::from(hi), (f * 3 + k) as u32)
                })
            })
            .collect();
        keys.sort_unstable();
        let (mut vertices, mut offsets, mut incident) = (Vec::new(), Vec::new(), Vec::new());
        let mut incident_corner = Vec::new();
        let mut face_edges = vec![[0u32; 3]; faces.len()];
        let mut last = u64::MAX;
        for &(key, corner) in &keys {
            if key != last {
                offsets.push(incident.len() as u32);
                vertices.push([(key >> 32) as u32, key as u32]);
                last = key;
            }
            let (f, k) = (corner as usize / 3, corner as usize % 3);
            face_edges[f][k] = (vertices.len() - 1) as u32;
            incident.push(f as u32);
            incident_corner.push(k as u8);
        }
        offsets.push(incident.len() as u32);
        Edges { vertices, face_edges, offsets, incident, incident_corner }
    }

    #[test]
    fn bucket_build_equals_the_global_sort() {
        // Shuffled vertex numbers (unsorted buckets), duplicate and non-manifold faces.
        let s = crate::shapes::torus(1.0, 0.3, 24, 12).unwrap();
        let n = s.n_vertices() as u32;
        let relabel = |v: u32| (v * 7919 + 13) % n;
        let mut faces: Vec<[u32; 3]> =
            s.faces().iter().map(|t| [relabel(t[0]), relabel(t[1]), relabel(t[2])]).collect();
        faces.push(faces[3]);
        faces.push([faces[5][1], faces[5][0], faces[9][2]]);
        assert_eq!(Edges::build(&faces, n as usize), by_global_sort(&faces));
        let grid = crate::shapes::grid(9, 7).unwrap();
        assert_eq!(Edges::build(grid.faces(), grid.n_vertices()), by_global_sort(grid.faces()));
        // A vertex count below the largest index is tolerated.
        assert_eq!(Edges::build(&faces, 0), by_global_sort(&faces));
        assert!(Edges::build(&[], 5).is_empty());
    }

    #[test]
    fn two_triangles() {
        let faces = [[0, 1, 2], [2, 1, 3]];
        let e = Edges::build(&faces, 4);
        assert_eq!(e.vertices(), &[[0, 1], [0, 2], [1, 2], [1, 3], [2, 3]]);
        assert_eq!(e.face_edges()[0], [2, 1, 0]);
        assert_eq!(e.faces_of(2), &[0, 1]);
        assert_eq!(e.boundary().count(), 4);
        assert_eq!(e.non_manifold().count(), 0);
        assert_eq!(e.find(3, 2), Some(4));
        assert_eq!(e.sign_in_face(&faces, 0, 0), 1.0);
        assert_eq!(e.sign_in_face(&faces, 1, 2), -1.0);
    }
}
