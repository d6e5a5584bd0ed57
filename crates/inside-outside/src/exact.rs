//! The exact generalized winding number (Jacobson, Kavan and Sorkine-Hornung 2013).
//!
//! `w(q) = Σ_t Ω_t(q) / 4π`, the signed solid angles of all triangles over the full sphere: `1`
//! inside and `0` outside a closed, outward-oriented mesh, and a smooth, harmonic measure of
//! "insideness" elsewhere (½ across a hole's plane, 2 inside two overlapping shells).
//!
//! **Hierarchical evaluation, still exact.** A node of a bounding-volume hierarchy owns a patch
//! `P` of triangles with boundary `∂P` (its edges used an unequal number of times in each
//! direction). Close `P` with the fan `C` from one boundary vertex `p0` over the reversed boundary
//! edges: `P ∪ C` is closed and lies in the node's box (the box is convex and holds every vertex),
//! so for a query outside the box `w(P) + w(C) = 0`, i.e.
//! `w(P) = Σ_{(i→j) ∈ ∂P} Ω(p0, v_i, v_j) / 4π`. A patch without boundary contributes nothing.
//! This is an identity, not an approximation: results match the triangle-by-triangle sum to
//! rounding. Each node uses whichever of its cap or its triangles is shorter.
//!
//! **One `atan2` per query.** The half solid angles are arguments of complex numbers; a query
//! multiplies them all together and counts whole turns (the crate's `turns` module), so the transcendental
//! call that dominated the sum happens once per query, and the factors of a leaf or a cap are
//! computed eight at a time in vectorised code (AVX2 when the CPU has it, the same bits without).

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::spatial::bvh::{Bvh, FlatNode, Split, triangle_bounds};
use nalgebra::Point3;

use crate::error::Result;
use crate::field::InsideOutside;
use crate::query::{BLOCK, map_blocks, map_queries};
use crate::simd;
use crate::solid_angle::TriangleSoa;
use crate::turns::{Turns, fold};
use crate::walk::{Mask, each, lanes, walk};

/// True when `q` is outside the node's box enlarged by `margin` on every side.
#[inline(always)]
fn excludes(node: &FlatNode, q: [f64; 3], margin: f64) -> bool {
    let (lo, hi) = (&node.bounds.min, &node.bounds.max);
    q[0] < lo[0] - margin
        || q[0] > hi[0] + margin
        || q[1] < lo[1] - margin
        || q[1] > hi[1] + margin
        || q[2] < lo[2] - margin
        || q[2] > hi[2] + margin
}

/// The winding number: [`InsideOutside::value`] at one query (a NaN coordinate gives NaN or
/// garbage), [`InsideOutside::values`] for a batch in packets of nearby queries, in parallel,
/// with the same bits for any thread count and as one query at a time.
impl InsideOutside for WindingNumber {
    fn value(&self, q: Point3<f64>) -> f64 {
        self.dispatch(&[[q.x, q.y, q.z]], &mut [0.0])[0]
    }

    fn values(&self, queries: &[Point3<f64>]) -> Result<Vec<f64>> {
        map_blocks(queries, |q, o| {
            self.dispatch(q, o);
        })
    }
}

/// Triangles per leaf of the exact hierarchy.
const LEAF_SIZE: usize = 8;

/// How a node contributes to a query outside its (slightly enlarged) box.
#[derive(Clone, Copy, Debug)]
enum Far {
    /// The patch is closed: nothing.
    Zero,
    /// The fan from `p0` over cap edges `start..end`.
    Cap { p0: [f64; 3], start: u32, end: u32 },
    /// The cap would be longer than the patch: sum the triangles.
    Triangles,
}

/// The exact generalized winding number of a triangle mesh, precomputed for many queries.
///
/// Build once (`O(F log F)`), then evaluate from any thread. Works on any triangle soup: open,
/// non-manifold, self-intersecting or with several components.
///
/// A query exactly on a triangle gets that triangle's contribution `0`, the mean of the two
/// one-sided limits `±2π`: on a closed mesh the value there is `½`.
///
/// ```
/// use meridian_inside_outside::{InsideOutside, WindingNumber};
/// use nalgebra::Point3;
/// let sphere = meridian_mesh_core::shapes::icosphere(2)?;
/// let wn = WindingNumber::new(&sphere)?;
/// let w = wn.values(&[Point3::new(0.1, 0.2, 0.0), Point3::new(2.0, 0.0, 0.0)])?;
/// assert!((w[0] - 1.0).abs() < 1e-12 && w[1].abs() < 1e-12);
/// # Ok::<(), meridian_inside_outside::InsideOutsideError>(())
/// ```
#[derive(Clone, Debug)]
pub struct WindingNumber {
    nodes: Vec<FlatNode>,
    far: Vec<Far>,
    tris: TriangleSoa,
    /// Cap edge endpoints: `cap[0..3]` the start, `cap[3..6]` the end, structure of arrays.
    cap: [Vec<f64>; 6],
    /// Queries this close to a box count as inside it (the cap identity needs strict exclusion).
    margin: f64,
}

impl WindingNumber {
    /// Builds the hierarchy and the boundary caps of `mesh`.
    ///
    /// # Errors
    /// None today: a [`TriMesh`] has at least one face, which is all the hierarchy needs (the
    /// `Result` is kept so that checks can be added without breaking callers).
    pub fn new(mesh: &TriMesh) -> Result<Self> {
        let (positions, faces) = (mesh.positions(), mesh.faces());
        let (bounds, centroids) = triangle_bounds(mesh);
        let bvh =
            Bvh::from_bounds_with(&bounds, &centroids, Split::Median { leaf_size: LEAF_SIZE });
        let tris = TriangleSoa::gather(positions, faces, bvh.primitives());
        let nodes = bvh.flat_nodes(&bounds);
        let root = &nodes[0].bounds;
        let diag = (0..3).map(|d| (root.max[d] - root.min[d]).powi(2)).sum::<f64>().sqrt();
        let mut wn = WindingNumber {
            far: vec![Far::Zero; nodes.len()],
            nodes,
            tris,
            cap: Default::default(),
            margin: 1e-9 * diag.max(f64::MIN_POSITIVE),
        };
        wn.build_caps(bvh.primitives(), positions, faces, 0);
        Ok(wn)
    }

    /// Post-order: the node's directed boundary edges, with its cap decided and stored.
    fn build_caps(
        &mut self,
        order: &[u32],
        positions: &[Point3<f64>],
        faces: &[[u32; 3]],
        index: usize,
    ) -> Vec<[u32; 2]> {
        let node = self.nodes[index];
        let edges = if node.is_leaf() {
            let mut e = Vec::with_capacity(3 * (node.end - node.start) as usize);
            for &f in &order[node.start as usize..node.end as usize] {
                let [a, b, c] = faces[f as usize];
                e.extend_from_slice(&[[a, b], [b, c], [c, a]]);
            }
            cancel_opposite(e)
        } else {
            let mut e = self.build_caps(order, positions, faces, index + 1);
            e.extend(self.build_caps(order, positions, faces, node.right as usize));
            cancel_opposite(e)
        };
        self.far[index] = match edges.first() {
            None => Far::Zero,
            Some(&[p0, _]) => {
                // Edges through p0 span degenerate fan triangles: leave them out.
                let useful = edges.iter().filter(|e| e[0] != p0 && e[1] != p0);
                if useful.clone().count() < (node.end - node.start) as usize {
                    let start = self.cap[0].len() as u32;
                    for e in useful {
                        let (a, b) = (positions[e[0] as usize], positions[e[1] as usize]);
                        for d in 0..3 {
                            self.cap[d].push(a[d]);
                            self.cap[3 + d].push(b[d]);
                        }
                    }
                    let p = positions[p0 as usize];
                    Far::Cap { p0: [p.x, p.y, p.z], start, end: self.cap[0].len() as u32 }
                } else {
                    Far::Triangles
                }
            }
        };
        edges
    }

    /// [`Self::block`], compiled for wider vectors where the CPU has them. Rust never fuses a
    /// multiply and an add on its own, so both versions give the same bits.
    #[inline]
    fn dispatch<'o>(&self, qs: &[[f64; 3]], out: &'o mut [f64]) -> &'o mut [f64] {
        #[cfg(target_arch = "x86_64")]
        if simd::level() >= simd::Level::Avx2 {
            // SAFETY: the CPU has AVX2 (`simd::level` never exceeds what it detected).
            #[allow(unsafe_code)]
            unsafe {
                self.block_avx2(qs, out)
            };
            return out;
        }
        self.block(qs, out);
        out
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn block_avx2(&self, qs: &[[f64; 3]], out: &mut [f64]) {
        self.block(qs, out)
    }

    /// The winding numbers of a block of at most [`BLOCK`] queries.
    #[inline(always)]
    fn block(&self, qs: &[[f64; 3]], out: &mut [f64]) {
        let mut turns = [Turns::default(); BLOCK];
        self.packet(qs, &mut turns[..qs.len()]);
        for (o, t) in out.iter_mut().zip(&turns) {
            *o = t.angle() / std::f64::consts::TAU;
        }
    }

    /// Multiplies into `t` what a node outside whose box `q` lies contributes.
    #[inline(always)]
    fn far(&self, index: usize, node: &FlatNode, q: [f64; 3], t: &mut Turns) {
        match self.far[index] {
            Far::Zero => {}
            Far::Cap { p0, start, end } => {
                let [ax, ay, az, bx, by, bz] = &self.cap;
                let c = [&[][..], &[], &[], &ax[..], ay, az, bx, by, bz];
                fold(c, Some(p0), start as usize, end as usize, q, t);
            }
            Far::Triangles => self.tris.fold(node.start as usize, node.end as usize, q, t),
        }
    }

    /// Accumulates the half solid angles seen from each of `qs` into `turns`, in one walk (see
    /// [`crate::walk`]): a query outside a node's box takes its cap, one inside opens it.
    #[inline(always)]
    fn packet(&self, qs: &[[f64; 3]], turns: &mut [Turns]) {
        walk(
            lanes(qs.len()),
            #[inline(always)]
            |index, mask| {
                let node = &self.nodes[index];
                let mut open: Mask = 0;
                for i in each(mask) {
                    let q = qs[i];
                    if excludes(node, q, self.margin) {
                        self.far(index, node, q, &mut turns[i]);
                    } else if node.is_leaf() {
                        self.tris.fold(node.start as usize, node.end as usize, q, &mut turns[i]);
                    } else {
                        open |= 1 << i;
                    }
                }
                (open, node.right)
            },
        );
    }

    /// Number of triangles.
    pub fn n_faces(&self) -> usize {
        self.tris.len()
    }
}

/// Directed edges with opposite pairs cancelled: what remains is the boundary of the patch, an
/// edge used `k` more times as `i→j` than as `j→i` appearing `k` times as `i→j`. Sorted, so the
/// result (and every cap) is deterministic.
fn cancel_opposite(edges: Vec<[u32; 2]>) -> Vec<[u32; 2]> {
    let mut keyed: Vec<(u32, u32, i32)> =
        edges.into_iter().map(|[a, b]| if a < b { (a, b, 1) } else { (b, a, -1) }).collect();
    keyed.sort_unstable();
    let mut out = Vec::new();
    let mut i = 0;
    while i < keyed.len() {
        let (a, b, _) = keyed[i];
        let mut net = 0;
        while i < keyed.len() && keyed[i].0 == a && keyed[i].1 == b {
            net += keyed[i].2;
            i += 1;
        }
        let e = if net > 0 { [a, b] } else { [b, a] };
        for _ in 0..net.unsigned_abs() {
            out.push(e);
        }
    }
    out
}

/// The exact winding number of `mesh` at each query, triangle by triangle (`O(F)` per query, in
/// parallel over queries). The reference the hierarchical [`WindingNumber`] is checked against;
/// prefer that one for more than a few queries.
///
/// # Errors
/// As [`InsideOutside::values`].
pub fn winding_number_direct(mesh: &TriMesh, queries: &[Point3<f64>]) -> Result<Vec<f64>> {
    let order: Vec<u32> = (0..mesh.n_faces() as u32).collect();
    let tris = TriangleSoa::gather(mesh.positions(), mesh.faces(), &order);
    map_queries(queries, |q| tris.sum_half_angles(0, tris.len(), q) / std::f64::consts::TAU)
}

/// One-off exact winding number of `mesh` at `queries` (builds a [`WindingNumber`]).
///
/// # Errors
/// As [`WindingNumber::new`] and [`InsideOutside::values`].
pub fn winding_number(mesh: &TriMesh, queries: &[Point3<f64>]) -> Result<Vec<f64>> {
    WindingNumber::new(mesh)?.values(queries)
}
