//! The fast winding number (Barill, Dickson, Schmidt, Levin and Jacobson 2018).
//!
//! A bounding-volume hierarchy over the elements (triangles, or oriented points with areas) holds
//! a multipole expansion of order 0, 1 or 2 per node ([`expansion`](self) docs give the terms and
//! the error bound). A query uses a node's expansion when it is farther than `β ρ` from the node's
//! centre (`ρ` the radius of the node's ball), else descends; leaves are summed exactly (solid
//! angles of triangles, dipoles of points). Larger `β` is slower and more accurate; libigl's
//! default is `β = 2` with order 2, ours too.
//!
//! The series are summed in single precision, eight queries per vector ([`far32`](self) docs
//! give why that costs nothing in accuracy); the acceptance test, the per-query sums and the
//! exact near field stay in double precision.

mod expansion;
mod far32;
mod points;

use std::f64::consts::{PI, TAU};

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::spatial::bvh::{Aabb, Bvh, FlatNode, Split, triangle_bounds};
use nalgebra::Point3;
use rayon::prelude::*;

use crate::error::{InsideOutsideError, Result};
use crate::field::InsideOutside;
use crate::query::{BLOCK, check_queries, map_blocks};
use crate::simd;
use crate::solid_angle::TriangleSoa;
use crate::turns::Turns;
use crate::walk::{Mask, each, lanes, walk};
use expansion::{Element, Expansion, Hot, Moments};
use far32::Far32;
pub use points::OrientedPoints;

/// Area, unit normal, centroid and covariance per unit area of one triangle.
type TriangleMoments = (f64, [f64; 3], [f64; 3], [f64; 6]);

/// Order of the per-node expansion.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ExpansionOrder {
    /// Monopole of the normals: `N·R/r³`.
    Zeroth,
    /// Adds the dipole moment `M`.
    First,
    /// Adds the quadrupole moment `S` (Barill et al.'s and libigl's default).
    #[default]
    Second,
}

/// Parameters of [`FastWindingNumber`].
#[derive(Clone, Debug, PartialEq)]
pub struct FastParams {
    /// Accuracy parameter `β > 1`: a node's expansion is used beyond `β ρ` of its centre.
    /// Default `2` (libigl's).
    pub beta: f64,
    /// Expansion order. Default [`ExpansionOrder::Second`].
    pub order: ExpansionOrder,
    /// Elements per leaf. Default `8`.
    pub leaf_size: usize,
}

impl Default for FastParams {
    fn default() -> Self {
        Self { beta: 2.0, order: ExpansionOrder::Second, leaf_size: 8 }
    }
}

/// Lanes per vector of the far-field evaluation: eight `f32` fill 256 bits (AVX2), sixteen
/// fill 512 (AVX-512, [`WIDE`]). Any width gives the same bits.
const WIDTH: usize = 8;
/// The AVX-512 width.
#[cfg(target_arch = "x86_64")]
const WIDE: usize = 16;

/// Far lanes, of a group of `W`, from which a node's expansion is evaluated for the whole
/// group at once rather than lane by lane. One: measured, a data-dependent branch on the count
/// costs more than the idle lanes of a vector (3.2 far lanes per group of eight on average at
/// the armadillo's queries).
const VECTOR_FROM: u32 = 1;

/// Query coordinates of a packet, one array per axis.
struct Lanes<const L: usize> {
    x: [f64; L],
    y: [f64; L],
    z: [f64; L],
}

/// Per-lane sums: `4π ×` far field, near field (points), half solid angles of the near
/// triangles (see [`crate::turns`]), error bound.
struct Acc<const L: usize> {
    far: [f64; L],
    near: [f64; L],
    turns: [Turns; L],
    bound: [f64; L],
}

impl<const L: usize> Default for Acc<L> {
    fn default() -> Self {
        Self { far: [0.0; L], near: [0.0; L], turns: [Turns::default(); L], bound: [0.0; L] }
    }
}

impl<const L: usize> Acc<L> {
    /// The winding number of lane `i`.
    #[inline(always)]
    fn value(&self, i: usize) -> f64 {
        self.far[i] / (4.0 * PI) + self.near[i] + self.turns[i].angle() / TAU
    }
}

/// Exact near-field elements of the leaves, in hierarchy order.
#[derive(Clone, Debug)]
enum Near {
    Triangles(TriangleSoa),
    /// `p[0..3]` positions, `p[3..6]` area-weighted normals.
    Points([Vec<f64>; 6]),
}

/// The fast winding number of a triangle mesh or an oriented point cloud.
///
/// ```
/// use meridian_inside_outside::{FastParams, FastWindingNumber, InsideOutside};
/// use nalgebra::Point3;
/// let torus = meridian_mesh_core::shapes::torus(1.0, 0.3, 48, 24)?;
/// let fwn = FastWindingNumber::new(&torus, &FastParams::default())?;
/// let (w, bound) = fwn.value_and_bound(Point3::new(1.0, 0.0, 0.0));
/// assert!((w - 1.0).abs() <= bound + 1e-9 && (w - 1.0).abs() < 0.05);
/// assert!(fwn.value(Point3::origin()).abs() < 0.05); // the hole
/// # Ok::<(), meridian_inside_outside::InsideOutsideError>(())
/// ```
#[derive(Clone, Debug)]
pub struct FastWindingNumber {
    hot: Vec<Hot>,
    /// The moments in single precision, read by every far-field evaluation.
    far: Vec<Far32>,
    /// The moments in double precision, for the error bounds.
    nodes: Vec<Expansion>,
    near: Near,
    order: ExpansionOrder,
}

fn check_params(p: &FastParams) -> Result<()> {
    if !(p.beta.is_finite() && p.beta > 1.0) {
        return Err(InsideOutsideError::InvalidParameter {
            name: "beta",
            reason: format!("must be finite and greater than 1, got {}", p.beta),
        });
    }
    if p.leaf_size == 0 {
        return Err(InsideOutsideError::InvalidParameter {
            name: "leaf_size",
            reason: "must be at least 1, got 0".into(),
        });
    }
    Ok(())
}

impl FastWindingNumber {
    /// Builds the hierarchy and the expansions of a triangle mesh.
    ///
    /// # Errors
    /// [`InsideOutsideError::Empty`] without faces, [`InsideOutsideError::InvalidParameter`] for
    /// `β ≤ 1` or a zero leaf size.
    pub fn new(mesh: &TriMesh, params: &FastParams) -> Result<Self> {
        check_params(params)?;
        if mesh.n_faces() == 0 {
            return Err(InsideOutsideError::Empty { what: "the mesh has no faces" });
        }
        let (bounds, centroids) = triangle_bounds(mesh);
        let split = Split::Median { leaf_size: params.leaf_size };
        let bvh = Bvh::from_bounds_with(&bounds, &centroids, split);
        let tris = TriangleSoa::gather(mesh.positions(), mesh.faces(), bvh.primitives());
        let flat = bvh.flat_nodes(&bounds);
        // Per-triangle data in hierarchy order: area, unit normal, centroid, covariance/area.
        let data: Vec<TriangleMoments> = (0..tris.len())
            .into_par_iter()
            .map(|i| {
                let v = [tris.corner(i, 0), tris.corner(i, 1), tris.corner(i, 2)];
                let e1 = [v[1][0] - v[0][0], v[1][1] - v[0][1], v[1][2] - v[0][2]];
                let e2 = [v[2][0] - v[0][0], v[2][1] - v[0][1], v[2][2] - v[0][2]];
                let cr = [
                    e1[1] * e2[2] - e1[2] * e2[1],
                    e1[2] * e2[0] - e1[0] * e2[2],
                    e1[0] * e2[1] - e1[1] * e2[0],
                ];
                let len = (cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]).sqrt();
                let n = if len > 0.0 { cr.map(|x| x / len) } else { [0.0; 3] };
                let c = [0, 1, 2].map(|d| (v[0][d] + v[1][d] + v[2][d]) / 3.0);
                let mut cov = [0.0; 6];
                for p in &v {
                    let d = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
                    let q = [
                        d[0] * d[0],
                        d[1] * d[1],
                        d[2] * d[2],
                        d[0] * d[1],
                        d[0] * d[2],
                        d[1] * d[2],
                    ];
                    for k in 0..6 {
                        cov[k] += q[k] / 12.0;
                    }
                }
                (0.5 * len, n, c, cov)
            })
            .collect();
        let (hot, nodes) = expansions(&flat, params.beta, |s, e| {
            data[s..e].iter().map(|&(area, normal, centroid, cov)| Element {
                area,
                normal,
                centroid,
                cov,
            })
        });
        Ok(Self::assemble(hot, nodes, Near::Triangles(tris), params.order))
    }

    /// Builds the hierarchy and the expansions of an oriented point cloud.
    ///
    /// # Errors
    /// [`InsideOutsideError::InvalidParameter`] for `β ≤ 1` or a zero leaf size.
    pub fn from_points(points: &OrientedPoints, params: &FastParams) -> Result<Self> {
        check_params(params)?;
        let pos: Vec<[f64; 3]> = points.positions().iter().map(|p| [p.x, p.y, p.z]).collect();
        let bounds: Vec<Aabb> = pos.iter().map(|&p| Aabb { min: p, max: p }).collect();
        let split = Split::Median { leaf_size: params.leaf_size };
        let bvh = Bvh::from_bounds_with(&bounds, &pos, split);
        let mut soa: [Vec<f64>; 6] = Default::default();
        let mut data = Vec::with_capacity(pos.len());
        for &i in bvh.primitives() {
            let i = i as usize;
            let (p, n, a) = (pos[i], points.normals()[i], points.areas()[i]);
            for d in 0..3 {
                soa[d].push(p[d]);
                soa[3 + d].push(a * n[d]);
            }
            data.push((p, a, [n.x, n.y, n.z]));
        }
        let (hot, nodes) = expansions(&bvh.flat_nodes(&bounds), params.beta, |s, e| {
            data[s..e].iter().map(|&(centroid, area, normal)| Element {
                area,
                normal,
                centroid,
                cov: [0.0; 6],
            })
        });
        Ok(Self::assemble(hot, nodes, Near::Points(soa), params.order))
    }

    fn assemble(hot: Vec<Hot>, nodes: Vec<Expansion>, near: Near, order: ExpansionOrder) -> Self {
        let far = nodes.par_iter().map(Far32::new).collect();
        Self { hot, far, nodes, near, order }
    }

    /// The fast winding number at `q` and a bound on its distance from the exact one (the sum of
    /// the truncation bounds of the expansions used; leaves are exact).
    pub fn value_and_bound(&self, q: Point3<f64>) -> (f64, f64) {
        self.single::<true>(q)
    }

    /// Values and error bounds at every query, in parallel.
    ///
    /// # Errors
    /// As [`InsideOutside::values`].
    pub fn values_and_bounds(&self, queries: &[Point3<f64>]) -> Result<Vec<(f64, f64)>> {
        check_queries(queries)?;
        Ok(queries.par_iter().map(|&q| self.value_and_bound(q)).collect())
    }

    fn single<const BOUND: bool>(&self, q: Point3<f64>) -> (f64, f64) {
        let lanes = Lanes { x: [q.x], y: [q.y], z: [q.z] };
        let mut acc = Acc::<1>::default();
        match self.order {
            ExpansionOrder::Zeroth => self.packet::<0, 1, WIDTH, BOUND>(&lanes, 1, &mut acc),
            ExpansionOrder::First => self.packet::<1, 1, WIDTH, BOUND>(&lanes, 1, &mut acc),
            ExpansionOrder::Second => self.packet::<2, 1, WIDTH, BOUND>(&lanes, 1, &mut acc),
        }
        (acc.value(0), acc.bound[0])
    }

    /// [`Self::eval_block`], compiled for wider vectors where the CPU has them (capped by
    /// `MERIDIAN_SIMD`, see [`crate::simd`]). Rust never fuses a multiply and an add on its own,
    /// so every version gives the same bits.
    #[inline]
    fn dispatch<const P: usize>(&self, qs: &[[f64; 3]], out: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if simd::level() >= simd::Level::Avx512 {
            // SAFETY: the CPU has AVX-512F (`simd::level` never exceeds what it detected).
            #[allow(unsafe_code)]
            unsafe {
                self.eval_block_avx512::<P>(qs, out)
            };
            return;
        }
        #[cfg(target_arch = "x86_64")]
        if simd::level() >= simd::Level::Avx2 {
            // SAFETY: the CPU has AVX2 (`simd::level` never exceeds what it detected).
            #[allow(unsafe_code)]
            unsafe {
                self.eval_block_avx2::<P>(qs, out)
            };
            return;
        }
        self.eval_block::<P, WIDTH>(qs, out)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn eval_block_avx512<const P: usize>(&self, qs: &[[f64; 3]], out: &mut [f64]) {
        self.eval_block::<P, WIDE>(qs, out)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn eval_block_avx2<const P: usize>(&self, qs: &[[f64; 3]], out: &mut [f64]) {
        self.eval_block::<P, WIDTH>(qs, out)
    }

    /// A block of nearby queries walks the tree once (see [`crate::walk`]).
    #[inline(always)]
    fn eval_block<const P: usize, const W: usize>(&self, qs: &[[f64; 3]], out: &mut [f64]) {
        let n = qs.len();
        if n == 0 {
            return;
        }
        // Lanes past `n` repeat the last query; they are masked out.
        let mut lanes = Lanes { x: [0.0; BLOCK], y: [0.0; BLOCK], z: [0.0; BLOCK] };
        for i in 0..BLOCK {
            let q = qs[i.min(n - 1)];
            (lanes.x[i], lanes.y[i], lanes.z[i]) = (q[0], q[1], q[2]);
        }
        let mut acc = Acc::<BLOCK>::default();
        self.packet::<P, BLOCK, W, false>(&lanes, n, &mut acc);
        for (i, o) in out.iter_mut().enumerate() {
            *o = acc.value(i);
        }
    }

    /// Adds the order-`P` winding number of lanes `0..n` of `q` to `acc`: at every node the lanes
    /// farther than `β ρ` take its expansion, the others open it (or sum a leaf exactly).
    #[inline(always)]
    fn packet<const P: usize, const L: usize, const W: usize, const BOUND: bool>(
        &self,
        q: &Lanes<L>,
        n: usize,
        acc: &mut Acc<L>,
    ) {
        // Inlined, so that the AVX2 copy of the caller compiles it for AVX2 too.
        walk(
            lanes(n),
            #[inline(always)]
            |index, mask| {
                let node = &self.hot[index];
                let (mut rx, mut ry, mut rz, mut r2) = ([0.0; L], [0.0; L], [0.0; L], [0.0; L]);
                let mut far: Mask = 0;
                for i in 0..L {
                    (rx[i], ry[i], rz[i]) =
                        (node.c[0] - q.x[i], node.c[1] - q.y[i], node.c[2] - q.z[i]);
                    r2[i] = rx[i] * rx[i] + ry[i] * ry[i] + rz[i] * rz[i];
                    far |= Mask::from(r2[i] > node.far2) << i;
                }
                far &= mask;
                if far != 0 {
                    self.far_field::<P, L, W>(&self.far[index], [&rx, &ry, &rz], &r2, far, acc);
                    if BOUND {
                        let x = &self.nodes[index];
                        for i in each(far) {
                            acc.bound[i] += x.bound(P, r2[i].sqrt());
                        }
                    }
                }
                let open = mask & !far;
                if open != 0 && node.right == 0 {
                    for i in each(open) {
                        let qi = [q.x[i], q.y[i], q.z[i]];
                        self.near(node.start as usize, node.end as usize, qi, acc, i);
                    }
                    return (0, 0);
                }
                (open, node.right)
            },
        );
    }

    /// Adds `4π ×` the far field of `x` to the lanes `far` of `acc`, at the offsets `r` (per axis)
    /// with squared lengths `r2`. Groups of `W` lanes with a few far lanes run as one vector
    /// loop (the others add zero: a sum that starts at +0 never is −0, so adding +0 leaves its
    /// bits alone), the rest lane by lane; the same bits either way.
    #[inline(always)]
    // Index loops over fixed-size lane arrays are what the vectoriser reads best.
    #[allow(clippy::needless_range_loop)]
    fn far_field<const P: usize, const L: usize, const W: usize>(
        &self,
        x: &Far32,
        r: [&[f64; L]; 3],
        r2: &[f64; L],
        far: Mask,
        acc: &mut Acc<L>,
    ) {
        if L % W != 0 {
            for i in each(far) {
                let v = x.far::<P>(r[0][i] as f32, r[1][i] as f32, r[2][i] as f32, r2[i] as f32);
                acc.far[i] += f64::from(v);
            }
            return;
        }
        for g in (0..L).step_by(W) {
            let group = (far >> g) & lanes(W);
            if group.count_ones() >= VECTOR_FROM {
                // Rounded first, in a loop of its own, so that the series runs on full vectors.
                let mut f = [[0.0f32; W]; 4];
                for j in 0..W {
                    let i = g + j;
                    f[0][j] = r[0][i] as f32;
                    f[1][j] = r[1][i] as f32;
                    f[2][j] = r[2][i] as f32;
                    f[3][j] = r2[i] as f32;
                }
                let mut v = [0.0f32; W];
                for j in 0..W {
                    v[j] = x.far::<P>(f[0][j], f[1][j], f[2][j], f[3][j]);
                }
                for j in 0..W {
                    let keep = group >> j & 1 != 0;
                    acc.far[g + j] += if keep { f64::from(v[j]) } else { 0.0 };
                }
            } else {
                for j in each(group) {
                    let i = g + j;
                    let v =
                        x.far::<P>(r[0][i] as f32, r[1][i] as f32, r[2][i] as f32, r2[i] as f32);
                    acc.far[i] += f64::from(v);
                }
            }
        }
    }

    /// Adds the exact winding number of the elements `start..end` to lane `i` of `acc`.
    #[inline(always)]
    fn near<const L: usize>(
        &self,
        start: usize,
        end: usize,
        q: [f64; 3],
        acc: &mut Acc<L>,
        i: usize,
    ) {
        match &self.near {
            Near::Triangles(t) => t.fold(start, end, q, &mut acc.turns[i]),
            Near::Points([x, y, z, nx, ny, nz]) => {
                let (x, y, z) = (&x[start..end], &y[start..end], &z[start..end]);
                let (nx, ny, nz) = (&nx[start..end], &ny[start..end], &nz[start..end]);
                let mut s = 0.0;
                for i in 0..x.len() {
                    let d = [x[i] - q[0], y[i] - q[1], z[i] - q[2]];
                    let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                    if d2 > 0.0 {
                        s += (nx[i] * d[0] + ny[i] * d[1] + nz[i] * d[2]) / (d2 * d2.sqrt());
                    }
                }
                acc.near[i] += s / (4.0 * PI);
            }
        }
    }
}

/// The fast winding number: [`InsideOutside::value`] at one query (without input checks),
/// [`InsideOutside::values`] for a batch in packets of nearby queries, in parallel, with the same
/// bits for any thread count and as one query at a time.
impl InsideOutside for FastWindingNumber {
    fn value(&self, q: Point3<f64>) -> f64 {
        self.single::<false>(q).0
    }

    fn values(&self, queries: &[Point3<f64>]) -> Result<Vec<f64>> {
        match self.order {
            ExpansionOrder::Zeroth => map_blocks(queries, |q, o| self.dispatch::<0>(q, o)),
            ExpansionOrder::First => map_blocks(queries, |q, o| self.dispatch::<1>(q, o)),
            ExpansionOrder::Second => map_blocks(queries, |q, o| self.dispatch::<2>(q, o)),
        }
    }
}

/// One expansion per node: the leaves' from their elements (in parallel), every other node's
/// by merging its children's (children follow their parent in pre-order, so a reverse sweep
/// meets them first), then thresholds and expansions in parallel.
fn expansions<I, F>(nodes: &[FlatNode], beta: f64, elements: F) -> (Vec<Hot>, Vec<Expansion>)
where
    I: Iterator<Item = Element>,
    F: Fn(usize, usize) -> I + Sync,
{
    let mut raw: Vec<Moments> = nodes
        .par_iter()
        .map(|n| {
            let (s, e) = (n.start as usize, n.end as usize);
            if n.is_leaf() {
                Moments::of(|| elements(s, e), n.bounds.min, n.bounds.max)
            } else {
                Moments::default()
            }
        })
        .collect();
    for (i, n) in nodes.iter().enumerate().rev() {
        if !n.is_leaf() {
            let (lo, hi) = (n.bounds.min, n.bounds.max);
            raw[i] = Moments::merge(&raw[i + 1], &raw[n.right as usize], lo, hi);
        }
    }
    nodes
        .par_iter()
        .zip(&raw)
        .map(|(n, m)| {
            let (mut hot, x) = m.finish(n.bounds.min, n.bounds.max, beta);
            hot.start = n.start;
            hot.end = n.end;
            hot.right = n.right;
            (hot, x)
        })
        .unzip()
}

#[cfg(test)]
mod stats {
    use super::*;

    impl FastWindingNumber {
        fn counts(&self, q: [f64; 3]) -> (usize, usize, usize) {
            let (mut far, mut near, mut visited) = (0, 0, 0);
            let mut stack = vec![0usize];
            while let Some(i) = stack.pop() {
                visited += 1;
                let n = &self.hot[i];
                let r = [n.c[0] - q[0], n.c[1] - q[1], n.c[2] - q[2]];
                if r[0] * r[0] + r[1] * r[1] + r[2] * r[2] > n.far2 {
                    far += 1;
                } else if n.right == 0 {
                    near += (n.end - n.start) as usize;
                } else {
                    stack.push(n.right as usize);
                    stack.push(i + 1);
                }
            }
            (far, near, visited)
        }
    }

    #[test]
    #[ignore = "statistics on a dev mesh"]
    fn armadillo_counts() {
        let path = std::env::var("MERIDIAN_DATA").unwrap_or_default() + "/armadillo.obj";
        let mesh = meridian_mesh_core::io::read(&path).expect("armadillo");
        let pos = mesh.positions().to_vec();
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in &pos {
            for d in 0..3 {
                lo[d] = lo[d].min(p[d]);
                hi[d] = hi[d].max(p[d]);
            }
        }
        for (beta, leaf) in [(2.0, 8), (2.1, 8), (2.1, 16), (2.1, 12), (2.2, 8)] {
            let f = FastWindingNumber::new(
                &mesh,
                &FastParams { beta, leaf_size: leaf, ..Default::default() },
            )
            .expect("f");
            let (mut a, mut b, mut c) = (0, 0, 0);
            let mut s = 12345u64;
            let n = 2000;
            for _ in 0..n {
                let q = [0, 1, 2].map(|d| {
                    s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    lo[d] + (hi[d] - lo[d]) * ((s >> 11) as f64 / (1u64 << 53) as f64)
                });
                let (x, y, z) = f.counts(q);
                a += x;
                b += y;
                c += z;
            }
            eprintln!(
                "beta {beta} leaf {leaf}: far {} near tris {} visited {} nodes {}",
                a / n,
                b / n,
                c / n,
                f.hot.len()
            );
        }
    }
}
