//! Latent paths along which the topology provably stays that of the endpoints at every sampled
//! step.
//!
//! A path is a polyline of waypoints from `z_a` to `z_b`; each segment is sampled at
//! `samples_per_segment` interior steps, and every step's mesh is extracted and its topology
//! measured exactly ([`MeshTopology::same_kind`]: the endpoints' genus, components and boundary
//! loops). The search:
//!
//! 1. starts from the straight segment;
//! 2. repairs a segment that has a failing step by replacing it with two, through a new waypoint:
//!    the segment's midpoint bent by `s · |b − a| · d` for seeded random unit directions `d`
//!    orthogonal to `b − a` and scales `s` from [`PathParams::bends`] (smallest first), keeping
//!    the first bend whose own topology is right and whose two halves can be repaired in turn, up
//!    to `max_depth` levels of subdivision;
//! 3. then smooths the waypoints (endpoints pinned): each interior waypoint moves half-way to its
//!    neighbours' midpoint (a step on the second-difference energy the original project used),
//!    kept only if both adjacent segments still pass.
//!
//! Every accepted path is checked step by step; a search that runs out of depth or of its
//! extraction budget says so ([`LatentPath::found`] is false) and returns the best partial path.

use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_pcg::Pcg64;
use serde::Serialize;

use crate::error::{NeuralSdfError, Result};
use crate::extract::Extraction;
use crate::interpolate::{MeshTopology, Step, extract_and_measure, lerp, render_table};
use crate::model::Model;

/// Search settings.
#[derive(Clone, Debug, PartialEq)]
pub struct PathParams {
    /// Interior steps tested on each segment (4).
    pub samples_per_segment: usize,
    /// Levels of subdivision of a failing segment (4).
    pub max_depth: usize,
    /// Random directions tried per repair (4).
    pub directions: usize,
    /// Bend sizes relative to the segment length, tried smallest first.
    pub bends: Vec<f64>,
    /// Smoothing passes over the waypoints (3).
    pub smoothing: usize,
    /// Most extractions the search may spend (400).
    pub budget: usize,
    /// Grid of each extraction (128³: on 64³ the dev cup's wall, 0.03 thick in the normalised
    /// cube, is under one grid step, and its reconstruction reads genus 22).
    pub extraction: Extraction,
    /// Seed of the directions.
    pub seed: u64,
}

impl Default for PathParams {
    fn default() -> Self {
        Self {
            samples_per_segment: 4,
            max_depth: 4,
            directions: 4,
            bends: vec![0.25, 0.5, 1.0],
            smoothing: 3,
            budget: 400,
            extraction: Extraction::default(),
            seed: 0,
        }
    }
}

/// One sampled step of a path.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PathStep {
    /// Segment index.
    pub segment: usize,
    /// The code.
    pub z: Vec<f32>,
    /// Its topology.
    pub topology: MeshTopology,
}

/// The result of a search.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LatentPath {
    /// True when every sampled step has the endpoints' topology.
    pub found: bool,
    /// The endpoints' topology.
    pub target: MeshTopology,
    /// Waypoints from `z_a` to `z_b`.
    pub waypoints: Vec<Vec<f32>>,
    /// Every sampled step (waypoints included), in order.
    pub steps: Vec<PathStep>,
    /// Euclidean length of the polyline in latent space.
    pub length: f64,
    /// Length of the straight segment, for comparison.
    pub straight_length: f64,
    /// Extractions spent.
    pub extractions: usize,
    /// Why the search stopped without a path, when it did.
    pub reason: Option<String>,
}

impl LatentPath {
    /// A plain-text table of the sampled steps (the `t` column is the arc-length fraction).
    pub fn table(&self) -> String {
        let mut acc = 0.0;
        let mut rows = Vec::with_capacity(self.steps.len());
        for (i, s) in self.steps.iter().enumerate() {
            if i > 0 {
                acc += dist(&self.steps[i - 1].z, &s.z);
            }
            rows.push(Step { t: acc / self.length.max(f64::MIN_POSITIVE), topology: s.topology });
        }
        let bad: Vec<usize> =
            (0..rows.len()).filter(|&i| !rows[i].topology.same_kind(&self.target)).collect();
        render_table(&rows, &bad).replace("<- genus changes", "<- topology differs")
    }
}

fn dist(a: &[f32], b: &[f32]) -> f64 {
    a.iter().zip(b).map(|(x, y)| f64::from(x - y).powi(2)).sum::<f64>().sqrt()
}

struct Search<'a> {
    model: &'a Model,
    params: &'a PathParams,
    target: MeshTopology,
    spent: usize,
    rng: Pcg64,
}

enum Outcome {
    Ok(Vec<Vec<f32>>),
    Fail(String),
}

impl Search<'_> {
    fn measure(&mut self, z: &[f32]) -> Result<Option<MeshTopology>> {
        if self.spent >= self.params.budget {
            return Ok(None);
        }
        self.spent += 1;
        Ok(Some(extract_and_measure(self.model, z, &self.params.extraction)?.1))
    }

    /// The interior steps of segment `a → b`, all passing; `Ok(None)` when one fails or the
    /// budget runs out, `Some(Err)`-free.
    fn segment_ok(&mut self, a: &[f32], b: &[f32]) -> Result<Option<bool>> {
        let k = self.params.samples_per_segment;
        for i in 1..=k {
            let z = lerp(a, b, i as f64 / (k + 1) as f64);
            match self.measure(&z)? {
                None => return Ok(None),
                Some(t) if !t.same_kind(&self.target) => return Ok(Some(false)),
                Some(_) => {}
            }
        }
        Ok(Some(true))
    }

    /// Waypoints after `a` up to and including `b`, or why not.
    fn repair(&mut self, a: &[f32], b: &[f32], depth: usize) -> Result<Outcome> {
        match self.segment_ok(a, b)? {
            Some(true) => return Ok(Outcome::Ok(vec![b.to_vec()])),
            None => return Ok(Outcome::Fail("the extraction budget ran out".into())),
            Some(false) => {}
        }
        if depth >= self.params.max_depth {
            return Ok(Outcome::Fail(format!(
                "a segment still changes topology after {depth} subdivisions"
            )));
        }
        let ab: Vec<f64> = a.iter().zip(b).map(|(x, y)| f64::from(y - x)).collect();
        let len = dist(a, b);
        let mid = lerp(a, b, 0.5);
        let mut dirs: Vec<Vec<f64>> = vec![vec![0.0; ab.len()]];
        for _ in 0..self.params.directions {
            let mut d: Vec<f64> =
                (0..ab.len()).map(|_| StandardNormal.sample(&mut self.rng)).collect();
            let proj = d.iter().zip(&ab).map(|(x, y)| x * y).sum::<f64>() / (len * len).max(1e-300);
            for (x, y) in d.iter_mut().zip(&ab) {
                *x -= proj * y;
            }
            let n = d.iter().map(|x| x * x).sum::<f64>().sqrt();
            if n > 0.0 {
                dirs.push(d.into_iter().map(|x| x / n).collect());
            }
        }
        let mut last = String::from("no bend of the failing segment kept the topology");
        let mut candidates: Vec<(f64, &Vec<f64>)> = vec![(0.0, &dirs[0])];
        for &s in &self.params.bends {
            candidates.extend(dirs[1..].iter().map(|d| (s, d)));
        }
        for (s, d) in candidates {
            let c: Vec<f32> =
                mid.iter().zip(d).map(|(m, x)| (f64::from(*m) + s * len * x) as f32).collect();
            match self.measure(&c)? {
                None => return Ok(Outcome::Fail("the extraction budget ran out".into())),
                Some(t) if !t.same_kind(&self.target) => continue,
                Some(_) => {}
            }
            let first = match self.repair(a, &c, depth + 1)? {
                Outcome::Ok(w) => w,
                Outcome::Fail(r) => {
                    last = r;
                    continue;
                }
            };
            match self.repair(&c, b, depth + 1)? {
                Outcome::Ok(w) => return Ok(Outcome::Ok(first.into_iter().chain(w).collect())),
                Outcome::Fail(r) => last = r,
            }
            if self.spent >= self.params.budget {
                break;
            }
        }
        Ok(Outcome::Fail(last))
    }
}

/// Searches a path from `za` to `zb` keeping their topology at every sampled step.
///
/// # Errors
/// [`NeuralSdfError::InvalidArgument`] when the endpoints differ in topology (or are not
/// manifold), for codes of unequal size or a segment sampling of 0; extraction errors.
pub fn keep_genus_path(
    model: &Model,
    za: &[f32],
    zb: &[f32],
    params: &PathParams,
) -> Result<LatentPath> {
    if za.len() != zb.len() || za.len() != model.latent_dim() {
        return Err(NeuralSdfError::InvalidArgument(format!(
            "codes of {} and {} values for a model of latent size {}",
            za.len(),
            zb.len(),
            model.latent_dim()
        )));
    }
    if params.samples_per_segment == 0 {
        return Err(NeuralSdfError::InvalidParameter {
            name: "samples_per_segment",
            reason: "a segment needs at least one sample".into(),
        });
    }
    let ta = extract_and_measure(model, za, &params.extraction)?.1;
    let tb = extract_and_measure(model, zb, &params.extraction)?.1;
    if !ta.same_kind(&tb) {
        let n = params.extraction.resolution;
        return Err(NeuralSdfError::InvalidArgument(format!(
            "the endpoints differ in topology on the {n}³ grid (genus {:?}, {} components, {} loops \
             vs genus {:?}, {} components, {} loops): no path can keep it; a wall thinner than two \
             grid steps ({:.3}) can break on this grid, so a finer one may see the same topology",
            ta.genus,
            ta.components,
            ta.boundary_loops,
            tb.genus,
            tb.components,
            tb.boundary_loops,
            2.0 * 2.0 / (n.max(2) - 1) as f64
        )));
    }
    let mut search =
        Search { model, params, target: ta, spent: 2, rng: Pcg64::seed_from_u64(params.seed) };
    let (mut waypoints, reason) = match search.repair(za, zb, 0)? {
        Outcome::Ok(w) => (std::iter::once(za.to_vec()).chain(w).collect::<Vec<_>>(), None),
        Outcome::Fail(r) => (vec![za.to_vec(), zb.to_vec()], Some(r)),
    };
    if reason.is_none() {
        // Smoothing: move each interior waypoint half-way to its neighbours' midpoint when both
        // adjacent segments (and the moved point) keep passing.
        for _ in 0..params.smoothing {
            for i in 1..waypoints.len().saturating_sub(1) {
                let m = lerp(&waypoints[i - 1], &waypoints[i + 1], 0.5);
                let cand = lerp(&waypoints[i], &m, 0.5);
                let ok = search.measure(&cand)?.is_some_and(|t| t.same_kind(&ta))
                    && search.segment_ok(&waypoints[i - 1], &cand)? == Some(true)
                    && search.segment_ok(&cand, &waypoints[i + 1])? == Some(true);
                if ok {
                    waypoints[i] = cand;
                }
            }
        }
    }
    // The final check: every sampled step of the returned polyline, measured afresh.
    let k = params.samples_per_segment;
    let mut steps = vec![PathStep { segment: 0, z: za.to_vec(), topology: ta }];
    let mut all_ok = true;
    for s in 0..waypoints.len() - 1 {
        for i in 1..=k + 1 {
            let z = lerp(&waypoints[s], &waypoints[s + 1], i as f64 / (k + 1) as f64);
            let topology = extract_and_measure(model, &z, &params.extraction)?.1;
            search.spent += 1;
            all_ok &= topology.same_kind(&ta);
            steps.push(PathStep { segment: s, z, topology });
        }
    }
    let length = waypoints.windows(2).map(|w| dist(&w[0], &w[1])).sum();
    let found = reason.is_none() && all_ok;
    Ok(LatentPath {
        found,
        target: ta,
        reason: if found {
            None
        } else {
            Some(reason.unwrap_or_else(|| "a re-measured step differs".into()))
        },
        waypoints,
        steps,
        length,
        straight_length: dist(za, zb),
        extractions: search.spent,
    })
}

#[cfg(test)]
#[path = "path_tests.rs"]
mod tests;
