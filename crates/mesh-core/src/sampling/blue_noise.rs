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
//!
//! Cost: memory linear in the candidates (about 240 bytes each, so ~1.2 KB per sample against
//! the uniform sampler's 56 bytes), time `O(M log M)`: the conflict lists are one flat array
//! built in parallel, and the elimination heap is updated lazily (see `eliminate`).

use std::collections::BinaryHeap;

use nalgebra::Point3;
use rayon::prelude::*;

use super::uniform::{AreaSampler, SurfaceSample};
use crate::error::{MeshError, Result};
use crate::memory::MemoryNeed;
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
/// not positive and finite; [`MeshError::InvalidParameter`] for a radius so small that the count
/// is out of range; [`MeshError::OutOfMemory`] when the candidates would not fit in the memory
/// limit ([`crate::memory`]; about 1.2 KB per sample asked).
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
            // Saturating: an absurd count is refused by the memory check, not wrapped.
            let m = OVERSAMPLING.saturating_mul(n);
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
            // Checked against the memory limit below; this only keeps the count in range.
            if packing.is_nan() || packing >= 1e15 {
                return Err(MeshError::InvalidParameter {
                    name: "radius",
                    reason: format!(
                        "radius {r} on a surface of area {area:e} needs about {packing:.1e} \
                         samples; give a larger radius"
                    ),
                });
            }
            // α = 0: every conflict weighs 1, so the most conflicted sample goes first (a greedy
            // independent set). With α = 8 the close pairs dominate and the last conflicts near r
            // are resolved blindly: it kept 40% of the densest packing here, α = 0 kept 54%.
            ((OVERSAMPLING as f64 * packing).ceil().max(1.0) as usize, None, r, 0.0, 0)
        }
    };
    MemoryNeed::new(
        format!("blue-noise sampling ({m} candidates)"),
        match target {
            BlueNoiseTarget::Count(_) => "lower the sample count",
            BlueNoiseTarget::Radius(_) => "raise the radius",
        },
    )
    .items(m as u128, BYTES_PER_CANDIDATE)
    .check()?;
    let candidates = sampler.sample(m, seed);
    if keep.is_some_and(|n| n >= m) {
        return Ok(candidates);
    }
    let weight = |d2: f64| {
        let d = d2.sqrt().max(d_min);
        // Never 0 below the radius (no underflow), so a weight is 0 exactly when no neighbour is left.
        if d >= radius { 0.0 } else { (1.0 - d / radius).powi(alpha).max(f64::MIN_POSITIVE) }
    };
    let graph = Conflicts::new(&candidates, radius, &weight)?;
    let alive = eliminate(&candidates, &graph, keep, &weight);
    Ok(candidates.into_iter().zip(alive).filter_map(|(s, a)| a.then_some(s)).collect())
}

/// Peak bytes per candidate: the sample (56), the kd-tree (point, index, nodes: ~48), ~18
/// neighbour indices of 4 bytes with slack for dense spots (96), the offset (8), the weight (8),
/// the heap entry (16), the alive flag and neighbour count (5).
const BYTES_PER_CANDIDATE: usize = 240;

/// Candidates per parallel task when the conflict lists are built.
const CHUNK: usize = 4096;

/// The conflict graph: for each candidate, the others closer than the radius, as one flat list
/// (compressed rows, `u32` indices), with each candidate's initial weight.
///
/// One flat list instead of a `Vec` per candidate: the per-candidate vectors of the first
/// version (the kd-tree's answers, then the filtered lists with their weights) cost about
/// 5 KB per output sample through capacity doubling and 16-byte entries; weights are
/// recomputed from the two points when needed, with the same formula, so they are the same
/// bits.
struct Conflicts {
    offsets: Vec<usize>,
    neighbours: Vec<u32>,
    weights: Vec<f64>,
}

impl Conflicts {
    fn new(
        candidates: &[SurfaceSample],
        radius: f64,
        weight: &(impl Fn(f64) -> f64 + Sync),
    ) -> Result<Self> {
        let tree = KdTree::new(&candidates.iter().map(|s| s.point).collect::<Vec<_>>())?;
        let parts = candidates
            .par_chunks(CHUNK)
            .enumerate()
            .map(|(c, chunk)| {
                let mut found = Vec::new();
                let (mut lens, mut ids, mut ws) =
                    (Vec::with_capacity(chunk.len()), Vec::new(), Vec::with_capacity(chunk.len()));
                for (k, s) in chunk.iter().enumerate() {
                    let i = c * CHUNK + k;
                    tree.in_radius_with(&s.point, radius, &mut found)?;
                    let before = ids.len();
                    let mut w = 0.0;
                    for n in &found {
                        let j = n.index as usize;
                        let d2 = dist2(&s.point, &candidates[j].point);
                        if j != i && d2.sqrt() < radius {
                            ids.push(n.index);
                            w += weight(d2);
                        }
                    }
                    lens.push(ids.len() - before);
                    ws.push(w);
                }
                Ok((lens, ids, ws))
            })
            .collect::<Result<Vec<_>>>()?;
        drop(tree);
        let total = parts.iter().map(|p| p.1.len()).sum();
        let mut graph = Self {
            offsets: Vec::with_capacity(candidates.len() + 1),
            neighbours: Vec::with_capacity(total),
            weights: Vec::with_capacity(candidates.len()),
        };
        graph.offsets.push(0);
        for (lens, ids, ws) in parts {
            for l in lens {
                graph.offsets.push(graph.offsets[graph.offsets.len() - 1] + l);
            }
            graph.neighbours.extend_from_slice(&ids);
            graph.weights.extend_from_slice(&ws);
        }
        Ok(graph)
    }

    fn of(&self, i: usize) -> &[u32] {
        &self.neighbours[self.offsets[i]..self.offsets[i + 1]]
    }
}

/// Squared distance, one formula for the lists and the weight updates (symmetric in its
/// arguments to the bit, so `j` is in `i`'s list exactly when `i` is in `j`'s).
fn dist2(a: &Point3<f64>, b: &Point3<f64>) -> f64 {
    let (x, y, z) = (a.x - b.x, a.y - b.y, a.z - b.z);
    x * x + y * y + z * z
}

/// Removes the candidate of largest weight (ties: the higher index) until `keep` remain, or
/// (without a count) until no conflict is left; returns the survivors' flags.
///
/// The heap is lazy: a weight decrease only updates the weight array, and an entry popped with
/// an outdated weight goes back with its current one. Weights only decrease, so a stored key is
/// never below the current weight, and the first entry found current is the largest current
/// (weight, index): the same choices as a heap updated in place, at a constant cost per
/// decrease instead of a sift through a heap of millions (random memory accesses, which made
/// a million samples take more than a minute).
fn eliminate(
    candidates: &[SurfaceSample],
    graph: &Conflicts,
    keep: Option<usize>,
    weight: &impl Fn(f64) -> f64,
) -> Vec<bool> {
    let m = candidates.len();
    let mut w = graph.weights.clone();
    // Non-negative floats order as their bits.
    let mut heap: BinaryHeap<(u64, u32)> = (0..m).map(|i| (w[i].to_bits(), i as u32)).collect();
    let mut alive_neighbours: Vec<u32> = (0..m).map(|i| graph.of(i).len() as u32).collect();
    let mut alive = vec![true; m];
    let mut remaining = m;
    loop {
        // Bring a current entry to the top.
        let top = loop {
            let Some(&(bits, i)) = heap.peek() else { break None };
            let current = w[i as usize].to_bits();
            if bits == current {
                break Some((f64::from_bits(bits), i as usize));
            }
            heap.pop();
            heap.push((current, i));
        };
        let Some((max_weight, i)) = top else { break };
        let done = match keep {
            Some(n) => remaining <= n,
            None => max_weight <= 0.0,
        };
        if done {
            break;
        }
        heap.pop();
        alive[i] = false;
        remaining -= 1;
        for &j in graph.of(i) {
            let j = j as usize;
            if alive[j] {
                alive_neighbours[j] -= 1;
                // Exactly zero once no neighbour is left, whatever the rounding of the sums.
                w[j] = if alive_neighbours[j] == 0 {
                    0.0
                } else {
                    (w[j] - weight(dist2(&candidates[i].point, &candidates[j].point)))
                        .max(f64::MIN_POSITIVE)
                };
            }
        }
    }
    alive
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

    /// The elimination with a heap updated in place (the first version's), as an oracle.
    fn eager(mesh: &TriMesh, n: usize, seed: u64) -> Result<Vec<SurfaceSample>> {
        let sampler = AreaSampler::new(mesh)?;
        let r_max = (sampler.total_area() / (2.0 * 3f64.sqrt() * n as f64)).sqrt();
        let (m, radius) = (OVERSAMPLING * n, 2.0 * r_max);
        let d_min = radius * (1.0 - (n as f64 / m as f64).powf(1.5)) * 0.65;
        let weight = |d2: f64| {
            let d = d2.sqrt().max(d_min);
            if d >= radius { 0.0 } else { (1.0 - d / radius).powi(ALPHA).max(f64::MIN_POSITIVE) }
        };
        let cands = sampler.sample(m, seed);
        let g = Conflicts::new(&cands, radius, &weight)?;
        let mut w = g.weights.clone();
        let mut left: Vec<usize> = (0..m).map(|i| g.of(i).len()).collect();
        let mut alive = vec![true; m];
        for _ in n..m {
            // The largest (weight, index) among the living, found by a full scan.
            let i =
                (0..m).filter(|&i| alive[i]).max_by(|&a, &b| w[a].total_cmp(&w[b]).then(a.cmp(&b)));
            let Some(i) = i else { break };
            alive[i] = false;
            for &j in g.of(i) {
                let j = j as usize;
                if alive[j] {
                    left[j] -= 1;
                    let d2 = dist2(&cands[i].point, &cands[j].point);
                    w[j] =
                        if left[j] == 0 { 0.0 } else { (w[j] - weight(d2)).max(f64::MIN_POSITIVE) };
                }
            }
        }
        Ok(cands.into_iter().zip(alive).filter_map(|(s, a)| a.then_some(s)).collect())
    }

    #[test]
    fn the_lazy_heap_makes_the_eager_choices() -> Result<()> {
        let mesh = shapes::torus(1.0, 0.4, 24, 12)?;
        for (n, seed) in [(60, 1), (150, 7)] {
            assert_eq!(
                sample_blue_noise(&mesh, BlueNoiseTarget::Count(n), seed)?,
                eager(&mesh, n, seed)?
            );
        }
        Ok(())
    }

    #[test]
    fn an_absurd_count_is_refused_before_allocating() -> Result<()> {
        let mesh = shapes::icosphere(1)?;
        for n in [usize::MAX, 1 << 40] {
            let e = sample_blue_noise(&mesh, BlueNoiseTarget::Count(n), 0).unwrap_err();
            assert!(matches!(e, MeshError::OutOfMemory { .. }), "{e}");
            assert!(e.to_string().contains("lower the sample count"), "{e}");
        }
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
