//! Ray casting: first hit and all hits, with a watertight ray–triangle test.
//!
//! The triangle test is Woop, Benthin and Wald, "Watertight ray/triangle intersection" (JCGT
//! 2013): the ray is made the +z axis by a shear (no rotation, so the transformed vertices are
//! the same for every triangle that shares them), and the three 2D edge functions are computed
//! in a form whose value for an edge is exactly the negation of the value its neighbour computes
//! for the same edge traversed backwards. So a ray through an edge or a vertex is never lost.
//!
//! The paper reports a hit on *both* triangles when an edge function is exactly zero. We break
//! that tie by symbolic perturbation: the ray is treated as if moved by an infinitesimal
//! `(ε, ε²)` in the sheared plane, which puts it strictly inside exactly one triangle of a
//! consistently oriented fan or strip. For an edge value that is exactly 0 the sign is then that
//! of the edge direction's `y` (then `−x`), the same decision on both sides of the edge with
//! opposite signs. Hence a ray through a shared edge or vertex of a surface is counted exactly
//! once, which parity-based inside tests and hit counts need.
//!
//! Box tests are slab tests in `f64` against the outward-rounded `f32` node boxes; an axis with a
//! zero direction component is tested by containment, so no `0·∞` NaN loses a node.

use nalgebra::{Point3, Vector3};
use rayon::prelude::*;

use super::MeshBvh;
use super::bvh::Aabb;
use super::slab::{RaySlab, t_up};
use super::watertight::Shear;
use super::wide::{Child, WideBvh};
use crate::error::{MeshError, Result};

/// A ray `origin + t·direction`, `t` in `[t_min, t_max]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Origin.
    pub origin: Point3<f64>,
    /// Direction (any non-zero length; `t` is in its units).
    pub direction: Vector3<f64>,
    /// Smallest accepted `t`.
    pub t_min: f64,
    /// Largest accepted `t`.
    pub t_max: f64,
}

impl Ray {
    /// A ray over `t ∈ [0, ∞)`.
    pub fn new(origin: Point3<f64>, direction: Vector3<f64>) -> Self {
        Ray { origin, direction, t_min: 0.0, t_max: f64::INFINITY }
    }

    fn check(&self, index: usize) -> Result<()> {
        let o = self.origin;
        if !(o.x.is_finite() && o.y.is_finite() && o.z.is_finite())
            || self.t_min.is_nan()
            || self.t_max.is_nan()
        {
            return Err(MeshError::NonFiniteQuery { index });
        }
        let d = self.direction;
        let finite = d.x.is_finite() && d.y.is_finite() && d.z.is_finite();
        if !finite || d == Vector3::zeros() {
            return Err(MeshError::ZeroDirection { index });
        }
        Ok(())
    }
}

/// A ray–triangle hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayHit {
    /// Face hit.
    pub face: u32,
    /// Ray parameter of the hit.
    pub t: f64,
    /// Barycentric coordinates of the hit point in `face`.
    pub barycentric: [f64; 3],
}

/// Per-ray precomputation of the shear (section 3 of the paper).
struct Sheared {
    org: [f64; 3],
    shear: Shear,
    inv: [f64; 3],
    /// Whether some direction component is zero (its slab test is a containment test).
    zero_axis: bool,
    t_min: f64,
    t_max: f64,
}

impl Sheared {
    fn new(r: &Ray) -> Self {
        let inv = [r.direction.x, r.direction.y, r.direction.z].map(|x| 1.0 / x);
        Sheared {
            org: [r.origin.x, r.origin.y, r.origin.z],
            shear: Shear::new(&r.direction),
            inv,
            zero_axis: inv.iter().any(|x| x.is_infinite()),
            t_min: r.t_min,
            t_max: r.t_max,
        }
    }

    /// Entry parameter of the ray into `b` within `[t_min, t_max_now]`, if it enters.
    #[inline]
    fn enter(&self, b: &Aabb, t_max_now: f64) -> Option<f64> {
        if !self.zero_axis {
            return self.enter_fast(b, t_max_now);
        }
        let (mut lo, mut hi) = (self.t_min, t_max_now);
        for a in 0..3 {
            if self.inv[a].is_infinite() {
                if self.org[a] < b.min[a] || self.org[a] > b.max[a] {
                    return None;
                }
                continue;
            }
            let t0 = (b.min[a] - self.org[a]) * self.inv[a];
            let t1 = (b.max[a] - self.org[a]) * self.inv[a];
            let (n, f) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
            // Widen by a few ulps (Ize 2013) so that rounding in the slab test never culls a box
            // the ray touches.
            lo = lo.max(n - n.abs() * 4.0 * f64::EPSILON);
            hi = hi.min(f + f.abs() * 4.0 * f64::EPSILON);
            if lo > hi {
                return None;
            }
        }
        Some(lo)
    }

    /// [`Sheared::enter`] for a ray with no zero direction component, without branches per
    /// axis. The widening is monotone in the slab values, so widening the largest entry and the
    /// smallest exit once gives what widening every axis does.
    #[inline]
    fn enter_fast(&self, b: &Aabb, t_max_now: f64) -> Option<f64> {
        let t = |a: usize| {
            let t0 = (b.min[a] - self.org[a]) * self.inv[a];
            let t1 = (b.max[a] - self.org[a]) * self.inv[a];
            (t0.min(t1), t0.max(t1))
        };
        let (n0, f0) = t(0);
        let (n1, f1) = t(1);
        let (n2, f2) = t(2);
        let n = n0.max(n1).max(n2);
        let f = f0.min(f1).min(f2);
        let lo = self.t_min.max(n - n.abs() * 4.0 * f64::EPSILON);
        let hi = t_max_now.min(f + f.abs() * 4.0 * f64::EPSILON);
        if lo > hi { None } else { Some(lo) }
    }

    /// The watertight test against triangle `t`, within `[t_min, t_max_now]`.
    #[inline]
    fn triangle(&self, t: &[Point3<f64>; 3], t_max_now: f64) -> Option<(f64, [f64; 3])> {
        let p = |q: &Point3<f64>| [q.x, q.y, q.z];
        let x = self.shear.hit(&self.org, p(&t[0]), p(&t[1]), p(&t[2]))?;
        if x.t < self.t_min || x.t > t_max_now {
            return None;
        }
        Some((x.t, x.edges.map(|e| e / x.det)))
    }
}

impl MeshBvh {
    /// The nearest hit of `ray`, if any.
    ///
    /// ```
    /// use meridian_mesh_core::{shapes, spatial::{MeshBvh, Ray}, nalgebra::{Point3, Vector3}};
    /// let tree = MeshBvh::new(&shapes::icosphere(3)?);
    /// let hit = tree.first_hit(&Ray::new(Point3::new(0.0, 0.0, -5.0), Vector3::z()))?;
    /// assert!((hit.map(|h| h.t).unwrap_or(0.0) - 4.0).abs() < 1e-2);
    /// # Ok::<(), meridian_mesh_core::MeshError>(())
    /// ```
    ///
    /// # Errors
    /// [`MeshError::ZeroDirection`], [`MeshError::NonFiniteQuery`].
    pub fn first_hit(&self, ray: &Ray) -> Result<Option<RayHit>> {
        ray.check(0)?;
        Ok(self.first_hit_unchecked(ray, &mut RayScratch::default()))
    }

    /// Every hit of `ray`, sorted by `t` (then face index).
    ///
    /// # Errors
    /// As [`MeshBvh::first_hit`].
    pub fn all_hits(&self, ray: &Ray) -> Result<Vec<RayHit>> {
        ray.check(0)?;
        let mut out = Vec::new();
        self.all_hits_into(ray, &mut RayScratch::default(), &mut out);
        Ok(out)
    }

    /// Number of hits of `ray` (what [`MeshBvh::all_hits`] would return, without collecting or
    /// sorting them): its parity is the parity of the surface crossings.
    ///
    /// # Errors
    /// As [`MeshBvh::first_hit`].
    pub fn hit_count(&self, ray: &Ray) -> Result<usize> {
        ray.check(0)?;
        Ok(self.hit_count_unchecked(ray, &mut RayScratch::default()))
    }

    /// [`MeshBvh::hit_count`] without the check of `ray`, reusing `scratch` (for callers that
    /// cast many rays per query and checked them once).
    pub fn hit_count_with(&self, ray: &Ray, scratch: &mut RayScratch) -> Result<usize> {
        ray.check(0)?;
        Ok(self.hit_count_unchecked(ray, scratch))
    }

    /// First hits of many rays, in parallel, in input order.
    ///
    /// # Errors
    /// As [`MeshBvh::first_hit`], naming the first bad ray.
    pub fn first_hits(&self, rays: &[Ray]) -> Result<Vec<Option<RayHit>>> {
        let mut out = Vec::new();
        self.first_hits_with(rays, &mut out)?;
        Ok(out)
    }

    /// [`MeshBvh::first_hits`] into `out` (cleared first), reusing its allocation: a caller
    /// casting batch after batch then touches no fresh pages for the ~48 bytes per ray.
    ///
    /// ```
    /// use meridian_mesh_core::{shapes, spatial::{MeshBvh, Ray}, nalgebra::{Point3, Vector3}};
    /// let tree = MeshBvh::new(&shapes::icosphere(3)?);
    /// let rays = [Ray::new(Point3::new(0.0, 0.0, -5.0), Vector3::z())];
    /// let mut hits = Vec::new();
    /// for _ in 0..2 {
    ///     tree.first_hits_with(&rays, &mut hits)?;
    /// }
    /// assert_eq!(hits.len(), 1);
    /// # Ok::<(), meridian_mesh_core::MeshError>(())
    /// ```
    ///
    /// # Errors
    /// As [`MeshBvh::first_hits`]; `out` is then empty.
    pub fn first_hits_with(&self, rays: &[Ray], out: &mut Vec<Option<RayHit>>) -> Result<()> {
        out.clear();
        check_all(rays)?;
        rays.par_iter()
            .with_min_len(RAY_CHUNK)
            .map_init(RayScratch::default, |stack, r| self.first_hit_unchecked(r, stack))
            .collect_into_vec(out);
        Ok(())
    }

    /// All hits of many rays, in parallel, in input order.
    ///
    /// # Errors
    /// As [`MeshBvh::first_hit`], naming the first bad ray.
    pub fn all_hits_lists(&self, rays: &[Ray]) -> Result<Vec<Vec<RayHit>>> {
        check_all(rays)?;
        Ok(rays
            .par_iter()
            .map_init(RayScratch::default, |stack, r| {
                let mut out = Vec::new();
                self.all_hits_into(r, stack, &mut out);
                out
            })
            .collect())
    }

    fn first_hit_unchecked(&self, ray: &Ray, scratch: &mut RayScratch) -> Option<RayHit> {
        let s = Sheared::new(ray);
        if let (Some(w), Some(slab)) = (&self.wide, RaySlab::new(ray, &s.inv)) {
            return self.first_hit_wide(w, &s, &slab, &mut scratch.wide);
        }
        let stack = &mut scratch.binary;
        let nodes = self.bvh().nodes();
        let prims = self.bvh().primitives();
        let mut best: Option<RayHit> = None;
        let mut t_best = s.t_max;
        stack.clear();
        if let Some(t0) = s.enter(&nodes[0].bounds(), t_best) {
            stack.push((0, t0));
        }
        while let Some((i, t_enter)) = stack.pop() {
            if t_enter > t_best {
                continue;
            }
            let node = &nodes[i as usize];
            if node.is_leaf() {
                for &f in &prims[node.leaf_range()] {
                    if let Some((t, b)) = s.triangle(&self.mesh().triangle(f as usize), t_best) {
                        if t < t_best || best.is_none_or(|h| t == h.t && f < h.face) {
                            t_best = t;
                            best = Some(RayHit { face: f, t, barycentric: b });
                        }
                    }
                }
            } else {
                let (l, r) = (i as usize + 1, node.right_child(i as usize));
                let tl = s.enter(&nodes[l].bounds(), t_best);
                let tr = s.enter(&nodes[r].bounds(), t_best);
                match (tl, tr) {
                    (Some(a), Some(b)) => {
                        let (near, tn, far, tf) = if a <= b { (l, a, r, b) } else { (r, b, l, a) };
                        stack.push((far as u32, tf));
                        stack.push((near as u32, tn));
                    }
                    (Some(a), None) => stack.push((l as u32, a)),
                    (None, Some(b)) => stack.push((r as u32, b)),
                    (None, None) => {}
                }
            }
        }
        best
    }

    fn all_hits_into(&self, ray: &Ray, scratch: &mut RayScratch, out: &mut Vec<RayHit>) {
        let s = Sheared::new(ray);
        if let (Some(w), Some(slab)) = (&self.wide, RaySlab::new(ray, &s.inv)) {
            self.visit_wide(w, &s, &slab, &mut scratch.wide, |f, t, b| {
                out.push(RayHit { face: f, t, barycentric: b });
            });
            out.sort_by(|a, b| a.t.total_cmp(&b.t).then(a.face.cmp(&b.face)));
            return;
        }
        let stack = &mut scratch.binary;
        let nodes = self.bvh().nodes();
        let prims = self.bvh().primitives();
        stack.clear();
        if s.enter(&nodes[0].bounds(), s.t_max).is_some() {
            stack.push((0, 0.0));
        }
        while let Some((i, _)) = stack.pop() {
            let node = &nodes[i as usize];
            if node.is_leaf() {
                for &f in &prims[node.leaf_range()] {
                    if let Some((t, b)) = s.triangle(&self.mesh().triangle(f as usize), s.t_max) {
                        out.push(RayHit { face: f, t, barycentric: b });
                    }
                }
            } else {
                for c in [i as usize + 1, node.right_child(i as usize)] {
                    if s.enter(&nodes[c].bounds(), s.t_max).is_some() {
                        stack.push((c as u32, 0.0));
                    }
                }
            }
        }
        out.sort_by(|a, b| a.t.total_cmp(&b.t).then(a.face.cmp(&b.face)));
    }
}

/// Fewest rays a rayon task casts: enough to amortise a task and its fresh scratch stack.
const RAY_CHUNK: usize = 256;

/// Checks every ray, in parallel; the error names the first bad one (`find_first` is the
/// lowest index whatever the thread count).
fn check_all(rays: &[Ray]) -> Result<()> {
    match rays.par_iter().enumerate().find_first(|(i, r)| r.check(*i).is_err()) {
        Some((i, r)) => r.check(i),
        None => Ok(()),
    }
}

/// Per-thread traversal stacks, reused across rays.
#[derive(Debug, Default)]
pub struct RayScratch {
    binary: Vec<(u32, f64)>,
    wide: Vec<(u32, f32)>,
}

impl MeshBvh {
    fn hit_count_unchecked(&self, ray: &Ray, scratch: &mut RayScratch) -> usize {
        let s = Sheared::new(ray);
        if let (Some(w), Some(slab)) = (&self.wide, RaySlab::new(ray, &s.inv)) {
            let mut n = 0;
            self.visit_wide(w, &s, &slab, &mut scratch.wide, |_, _, _| n += 1);
            return n;
        }
        let mut out = Vec::new();
        self.all_hits_into(ray, scratch, &mut out);
        out.len()
    }

    /// Nearest hit through the 4-wide tree: children are visited near to far by their entry
    /// bound, and subtrees entered beyond the best hit so far are skipped.
    fn first_hit_wide(
        &self,
        w: &WideBvh,
        s: &Sheared,
        slab: &RaySlab,
        stack: &mut Vec<(u32, f32)>,
    ) -> Option<RayHit> {
        let nodes = w.nodes();
        let prims = self.bvh().primitives();
        let mut best: Option<RayHit> = None;
        let mut t_best = s.t_max;
        let mut t_best32 = t_up(t_best);
        stack.clear();
        // The lane to visit next: the nearest entered child goes straight here instead of
        // through the stack (the order of visits is that of pushing it last and popping it).
        let mut m = 0;
        loop {
            match Child::decode(m) {
                Child::Node(n) => {
                    let node = &nodes[n as usize];
                    let (lo4, hit) = slab.test(node, t_best32);
                    let mut near = [(0u32, 0.0f32); 4];
                    let mut k = 0;
                    for i in 0..4 {
                        if hit[i] {
                            // Insertion by descending entry: the nearest comes last.
                            let mut j = k;
                            while j > 0 && near[j - 1].1 < lo4[i] {
                                near[j] = near[j - 1];
                                j -= 1;
                            }
                            near[j] = (node.meta[i], lo4[i]);
                            k += 1;
                        }
                    }
                    if k > 0 {
                        stack.extend_from_slice(&near[..k - 1]);
                        m = near[k - 1].0;
                        continue;
                    }
                }
                Child::Leaf(r) => {
                    for &f in &prims[r] {
                        let tri = self.mesh().triangle(f as usize);
                        if let Some((t, b)) = s.triangle(&tri, t_best) {
                            if t < t_best || best.is_none_or(|h| t == h.t && f < h.face) {
                                t_best = t;
                                t_best32 = t_up(t);
                                best = Some(RayHit { face: f, t, barycentric: b });
                            }
                        }
                    }
                }
                Child::Empty => {}
            }
            // Next: the nearest pending lane not entered beyond the best hit so far.
            loop {
                match stack.pop() {
                    None => return best,
                    Some((next, lo)) if lo <= t_best32 => {
                        m = next;
                        break;
                    }
                    Some(_) => {}
                }
            }
        }
    }

    /// Calls `hit(face, t, barycentric)` for every hit in `[t_min, t_max]`, in tree order.
    fn visit_wide(
        &self,
        w: &WideBvh,
        s: &Sheared,
        slab: &RaySlab,
        stack: &mut Vec<(u32, f32)>,
        mut hit: impl FnMut(u32, f64, [f64; 3]),
    ) {
        let nodes = w.nodes();
        let prims = self.bvh().primitives();
        let t_max32 = t_up(s.t_max);
        stack.clear();
        stack.push((0, 0.0));
        while let Some((m, _)) = stack.pop() {
            match Child::decode(m) {
                Child::Node(n) => {
                    let node = &nodes[n as usize];
                    let (_, enter) = slab.test(node, t_max32);
                    for i in 0..4 {
                        if enter[i] {
                            stack.push((node.meta[i], 0.0));
                        }
                    }
                }
                Child::Leaf(r) => {
                    for &f in &prims[r] {
                        let tri = self.mesh().triangle(f as usize);
                        if let Some((t, b)) = s.triangle(&tri, s.t_max) {
                            hit(f, t, b);
                        }
                    }
                }
                Child::Empty => {}
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::TriMesh;
    use crate::shapes;
    use proptest::prelude::*;
    use rand::{Rng, SeedableRng};

    fn brute_all(mesh: &TriMesh, r: &Ray) -> Vec<RayHit> {
        let s = Sheared::new(r);
        let mut out: Vec<RayHit> = (0..mesh.n_faces())
            .filter_map(|f| {
                s.triangle(&mesh.triangle(f), s.t_max).map(|(t, b)| RayHit {
                    face: f as u32,
                    t,
                    barycentric: b,
                })
            })
            .collect();
        out.sort_by(|a, b| a.t.total_cmp(&b.t).then(a.face.cmp(&b.face)));
        out
    }

    /// An `n × n` grid of unit squares in the plane z = 0, two triangles each, CCW seen from +z.
    fn grid(n: u32) -> TriMesh {
        let mut pos = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                pos.push(Point3::new(i as f64, j as f64, 0.0));
            }
        }
        let id = |i: u32, j: u32| j * (n + 1) + i;
        let mut faces = Vec::new();
        for j in 0..n {
            for i in 0..n {
                // Alternate the diagonal so vertices have mixed valences.
                if (i + j) % 2 == 0 {
                    faces.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                    faces.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
                } else {
                    faces.push([id(i, j), id(i + 1, j), id(i, j + 1)]);
                    faces.push([id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
                }
            }
        }
        TriMesh::new(pos, faces).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn edges_and_vertices_counted_once() -> Result<()> {
        let mesh = grid(6);
        let tree = MeshBvh::new(&mesh);
        let mut rays = Vec::new();
        // Half-integer steps hit vertices (integer, integer), edges (integer, half) and the
        // diagonals (half, half), from both sides and obliquely.
        for j in 2..=10 {
            for i in 2..=10 {
                let (x, y) = (i as f64 * 0.5, j as f64 * 0.5);
                for d in [
                    Vector3::new(0.0, 0.0, -1.0),
                    Vector3::new(0.0, 0.0, 1.0),
                    Vector3::new(0.25, -0.5, -1.0),
                ] {
                    let origin = Point3::new(x, y, 0.0) - d * 3.0;
                    rays.push(Ray::new(origin, d));
                }
            }
        }
        for (r, hits) in rays.iter().zip(tree.all_hits_lists(&rays)?) {
            assert_eq!(hits.len(), 1, "ray {r:?} hit {hits:?}");
            assert!((hits[0].t - 3.0).abs() < 1e-12);
        }
        Ok(())
    }

    #[test]
    fn closed_mesh_parity() -> Result<()> {
        // Rays from the centre cross a closed sphere exactly once, also through its vertices.
        let mesh = shapes::icosphere(2)?;
        let tree = MeshBvh::new(&mesh);
        let rays: Vec<Ray> =
            mesh.positions().iter().map(|p| Ray::new(Point3::origin(), p.coords)).collect();
        for hits in tree.all_hits_lists(&rays)? {
            assert_eq!(hits.len(), 1, "{hits:?}");
        }
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]
        #[test]
        fn matches_brute_force(seed in 0u64..1000) {
            let mesh = shapes::torus(1.0, 0.3, 24, 12).unwrap_or_else(|e| panic!("{e}"));
            let tree = MeshBvh::new(&mesh);
            let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
            let rays: Vec<Ray> = (0..50).map(|_| {
                let o = Point3::new(rng.random_range(-2.0..2.0), rng.random_range(-2.0..2.0), rng.random_range(-2.0..2.0));
                let d = Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
                Ray::new(o, d)
            }).collect();
            let firsts = tree.first_hits(&rays).unwrap_or_else(|e| panic!("{e}"));
            let alls = tree.all_hits_lists(&rays).unwrap_or_else(|e| panic!("{e}"));
            let binary = MeshBvh { wide: None, ..tree.clone() };
            let firsts_binary = binary.first_hits(&rays).unwrap_or_else(|e| panic!("{e}"));
            prop_assert_eq!(&firsts, &firsts_binary);
            for ((r, first), all) in rays.iter().zip(&firsts).zip(&alls) {
                let b = brute_all(&mesh, r);
                prop_assert_eq!(all, &b);
                prop_assert_eq!(tree.hit_count(r).unwrap_or_else(|e| panic!("{e}")), b.len());
                prop_assert_eq!(binary.hit_count(r).unwrap_or_else(|e| panic!("{e}")), b.len());
                prop_assert_eq!(first.map(|h| (h.t, h.face)), b.first().map(|h| (h.t, h.face)));
            }
        }
    }

    /// The buffer-reusing batch answers what the allocating one does, over batches of several
    /// lengths (more than one rayon task each), and leaves the buffer empty on a bad ray.
    #[test]
    fn first_hits_with_reuses_and_matches() -> Result<()> {
        let tree = MeshBvh::new(&shapes::torus(1.0, 0.3, 48, 24)?);
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        let all: Vec<Ray> = (0..3000)
            .map(|_| {
                let o = Point3::from([0; 3].map(|_| rng.random_range(-2.0..2.0)));
                let d = Vector3::from([0; 3].map(|_| rng.random_range(-1.0..1.0)));
                Ray::new(o, d)
            })
            .collect();
        let mut out = Vec::new();
        for n in [3000, 10, 1200, 0] {
            tree.first_hits_with(&all[..n], &mut out)?;
            assert_eq!(out, tree.first_hits(&all[..n])?);
            let one: Vec<_> = all[..n].iter().map(|r| tree.first_hit(r)).collect::<Result<_>>()?;
            assert_eq!(out, one);
        }
        let mut bad = all.clone();
        bad[2500].direction = Vector3::zeros();
        bad[2700].origin.x = f64::NAN;
        let err = tree.first_hits_with(&bad, &mut out);
        assert!(matches!(err, Err(MeshError::ZeroDirection { index: 2500 })), "{err:?}");
        assert!(out.is_empty());
        Ok(())
    }

    #[test]
    fn bad_rays_are_errors() -> Result<()> {
        let tree = MeshBvh::new(&shapes::icosphere(1)?);
        let zero = Ray::new(Point3::origin(), Vector3::zeros());
        assert!(matches!(tree.first_hit(&zero), Err(MeshError::ZeroDirection { index: 0 })));
        let ok = Ray::new(Point3::origin(), Vector3::x());
        let nan = Ray::new(Point3::new(f64::NAN, 0.0, 0.0), Vector3::x());
        assert!(matches!(tree.first_hits(&[ok, nan]), Err(MeshError::NonFiniteQuery { index: 1 })));
        Ok(())
    }
}
