//! Blue-noise (Poisson-disk) surface samples by weighted sample elimination.
//!
//! Yuksel, "Sample Elimination for Generating Poisson Disk Sample Sets" (Eurographics 2015):
//! draw `M` uniform candidates (here `M = 5N`), give each the weight
//! `w_i = Σ_j (1 − d̂_ij / 2r_max)^α` over the candidates within `2 r_max`, with `α = 8`,
//! `r_max = √(A / (2√3·N))` (the disk radius of the densest packing of `N` disks of area `A`) and
//! `d̂_ij = max(d_ij, d_min)`, `d_min = 2 r_max·(1 − (N/M)^γ)·β`, `γ = 1.5`, `β = 0.65` (the
//! paper's weight limiting). Then repeatedly remove the candidate of largest weight (an indexed
//! max-heap), subtracting its contribution from its neighbours, until `N` remain.
//!
//! With a target radius `r` instead of a count ([`BlueNoiseTarget::Radius`], as libigl's
//! `blue_noise(V, F, r)`), the candidates are `5·2A/(√3 r²)` (five times the count of the densest
//! packing at separation `r`), the weight radius is `r`, and elimination runs until no two
//! remaining samples are closer than `r`, each conflict weighing 1 (`α = 0`, a greedy maximal
//! independent set): the separation is then guaranteed, the count follows.
//!
//! Distances are Euclidean in 3D, as libigl's. Ties in the heap go to the higher index, so the
//! result is a function of the mesh, the target and the seed only.

use super::uniform::{AreaSampler, SurfaceSample};
use crate::error::{MeshError, Result};
use crate::mesh::TriMesh;
use crate::spatial::KdTree;

/// What a blue-noise sample set should achieve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BlueNoiseTarget {
    /// Exactly this many samples, as evenly spread as elimination gets them.
    Count(usize),
    /// Samples at least this far apart (Euclidean), as many as elimination keeps.
    Radius(f64),
}

/// Candidates drawn per output sample.
pub const OVERSAMPLING: usize = 5;
const ALPHA: i32 = 8;

/// Blue-noise samples on `mesh`.
///
/// ```
/// use meridian_mesh_core::{shapes, sampling::{sample_blue_noise, BlueNoiseTarget}};
/// let s = sample_blue_noise(&shapes::icosphere(3)?, BlueNoiseTarget::Count(200), 1)?;
/// assert_eq!(s.len(), 200);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// [`MeshError::ZeroArea`]; [`MeshError::InvalidArgument`] for a count of 0 or a radius that is
/// not positive and finite, or one so small that the candidates would not fit in memory.
pub fn sample_blue_noise(
    mesh: &TriMesh,
    target: BlueNoiseTarget,
    seed: u64,
) -> Result<Vec<SurfaceSample>> {
    let sampler = AreaSampler::new(mesh)?;
    let area = sampler.total_area();
    let (m, keep, radius, d_min, alpha) = match target {
        BlueNoiseTarget::Count(0) => {
            return Err(MeshError::InvalidArgument("blue noise needs at least one sample".into()));
        }
        BlueNoiseTarget::Count(n) => {
            let r_max = (area / (2.0 * 3f64.sqrt() * n as f64)).sqrt();
            let m = OVERSAMPLING * n;
            let d_min = 2.0 * r_max * (1.0 - (n as f64 / m as f64).powf(1.5)) * 0.65;
            (m, Some(n), 2.0 * r_max, d_min, ALPHA)
        }
        BlueNoiseTarget::Radius(r) => {
            if !(r > 0.0 && r.is_finite()) {
                return Err(MeshError::InvalidArgument(format!(
                    "blue-noise radius must be positive, got {r}"
                )));
            }
            let packing = 2.0 * area / (3f64.sqrt() * r * r);
            if packing > 2e8 {
                return Err(MeshError::InvalidArgument(format!(
                    "blue-noise radius {r} needs ~{packing:.0} samples"
                )));
            }
            // α = 0: every conflict weighs 1, so the most conflicted sample goes first (a greedy
            // independent set). With α = 8 the close pairs dominate and the last conflicts near r
            // are resolved blindly: it kept 40% of the densest packing here, α = 0 kept 54%.
            ((OVERSAMPLING as f64 * packing).ceil().max(1.0) as usize, None, r, 0.0, 0)
        }
    };
    let candidates = sampler.sample(m, seed);
    if keep.is_some_and(|n| n >= m) {
        return Ok(candidates);
    }
    let points: Vec<_> = candidates.iter().map(|s| s.point).collect();
    let tree = KdTree::new(&points)?;
    let neighbours = tree.in_radius_lists(&points, radius)?;
    let weight = |d2: f64| {
        let d = d2.sqrt().max(d_min);
        // Never 0 below the radius (no underflow), so a weight is 0 exactly when no neighbour is left.
        if d >= radius { 0.0 } else { (1.0 - d / radius).powi(alpha).max(f64::MIN_POSITIVE) }
    };
    // Neighbour lists without self and without pairs at distance >= radius (weight 0).
    let lists: Vec<Vec<(u32, f64)>> = neighbours
        .iter()
        .enumerate()
        .map(|(i, ns)| {
            ns.iter()
                .filter(|n| n.index as usize != i && n.distance_squared.sqrt() < radius)
                .map(|n| (n.index, weight(n.distance_squared)))
                .collect()
        })
        .collect();
    let mut heap = WeightHeap::new(lists.iter().map(|l| l.iter().map(|x| x.1).sum()).collect());
    let mut alive_neighbours: Vec<usize> = lists.iter().map(Vec::len).collect();
    let mut alive = vec![true; m];
    let mut remaining = m;
    loop {
        let done = match keep {
            Some(n) => remaining <= n,
            None => heap.max_weight() <= 0.0,
        };
        if done {
            break;
        }
        let Some(i) = heap.pop() else { break };
        alive[i] = false;
        remaining -= 1;
        for &(j, w) in &lists[i] {
            let j = j as usize;
            if alive[j] {
                alive_neighbours[j] -= 1;
                // Exactly zero once no neighbour is left, whatever the rounding of the sums.
                let new = if alive_neighbours[j] == 0 {
                    0.0
                } else {
                    (heap.weight(j) - w).max(f64::MIN_POSITIVE)
                };
                heap.decrease(j, new);
            }
        }
    }
    Ok(candidates.into_iter().zip(alive).filter_map(|(s, a)| a.then_some(s)).collect())
}

/// A max-heap of candidate weights with positions, so that weights can decrease in place.
struct WeightHeap {
    heap: Vec<usize>,
    pos: Vec<usize>,
    w: Vec<f64>,
}

impl WeightHeap {
    fn new(w: Vec<f64>) -> Self {
        let n = w.len();
        let mut h = WeightHeap { heap: (0..n).collect(), pos: (0..n).collect(), w };
        for i in (0..n / 2).rev() {
            h.down(i);
        }
        h
    }

    fn above(&self, a: usize, b: usize) -> bool {
        (self.w[a], a) > (self.w[b], b)
    }

    fn max_weight(&self) -> f64 {
        self.heap.first().map_or(0.0, |&i| self.w[i])
    }

    fn weight(&self, i: usize) -> f64 {
        self.w[i]
    }

    fn pop(&mut self) -> Option<usize> {
        let top = *self.heap.first()?;
        let last = self.heap.len() - 1;
        self.swap(0, last);
        self.heap.pop();
        if !self.heap.is_empty() {
            self.down(0);
        }
        Some(top)
    }

    fn decrease(&mut self, i: usize, w: f64) {
        self.w[i] = w;
        self.down(self.pos[i]);
    }

    fn swap(&mut self, a: usize, b: usize) {
        self.heap.swap(a, b);
        self.pos[self.heap[a]] = a;
        self.pos[self.heap[b]] = b;
    }

    fn down(&mut self, mut k: usize) {
        loop {
            let (l, r) = (2 * k + 1, 2 * k + 2);
            let mut top = k;
            if l < self.heap.len() && self.above(self.heap[l], self.heap[top]) {
                top = l;
            }
            if r < self.heap.len() && self.above(self.heap[r], self.heap[top]) {
                top = r;
            }
            if top == k {
                return;
            }
            self.swap(k, top);
            k = top;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    fn min_distance(s: &[SurfaceSample]) -> Result<f64> {
        let pts: Vec<_> = s.iter().map(|s| s.point).collect();
        let tree = KdTree::new(&pts)?;
        let nn = tree.k_nearest_lists(&pts, 2)?;
        Ok(nn.iter().map(|n| n[1].distance_squared.sqrt()).fold(f64::INFINITY, f64::min))
    }

    #[test]
    fn radius_target_keeps_its_separation() -> Result<()> {
        let mesh = shapes::icosphere(4)?;
        let r = 0.15;
        let s = sample_blue_noise(&mesh, BlueNoiseTarget::Radius(r), 11)?;
        assert!(min_distance(&s)? >= r);
        // Maximal Poisson-disk sets reach about 60% of the densest packing (54% measured); demand half.
        let packing = 2.0 * crate::geometry::total_area(&mesh) / (3f64.sqrt() * r * r);
        assert!(s.len() as f64 > 0.5 * packing, "{} of {packing}", s.len());
        Ok(())
    }

    #[test]
    fn count_target_is_well_spread() -> Result<()> {
        let mesh = shapes::torus(1.0, 0.4, 64, 32)?;
        let n = 800;
        let s = sample_blue_noise(&mesh, BlueNoiseTarget::Count(n), 2)?;
        assert_eq!(s.len(), n);
        let area = crate::geometry::total_area(&mesh);
        let two_r_max = 2.0 * (area / (2.0 * 3f64.sqrt() * n as f64)).sqrt();
        let blue = min_distance(&s)?;
        // Uniform samples of the same count, for contrast: their nearest pair is far closer.
        let white = min_distance(&super::super::sample_uniform(&mesh, n, 2)?)?;
        assert!(blue > 0.5 * two_r_max, "blue {blue} vs 2r_max {two_r_max}");
        assert!(white < 0.2 * two_r_max, "white {white}");
        assert_eq!(s, sample_blue_noise(&mesh, BlueNoiseTarget::Count(n), 2)?);
        Ok(())
    }

    #[test]
    fn bad_targets() -> Result<()> {
        let mesh = shapes::icosphere(1)?;
        assert!(sample_blue_noise(&mesh, BlueNoiseTarget::Count(0), 0).is_err());
        assert!(sample_blue_noise(&mesh, BlueNoiseTarget::Radius(-1.0), 0).is_err());
        assert!(sample_blue_noise(&mesh, BlueNoiseTarget::Radius(f64::NAN), 0).is_err());
        assert!(sample_blue_noise(&mesh, BlueNoiseTarget::Radius(1e-9), 0).is_err());
        Ok(())
    }
}
