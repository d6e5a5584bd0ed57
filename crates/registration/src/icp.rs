//! The ICP loop: correspond, reject, weight, solve, repeat; then an honest report.
//!
//! Every iteration: (1) move the source points by the current estimate; (2) find each one's
//! nearest target point within the maximum correspondence distance (in parallel, the source
//! visited in Morton order so consecutive queries share cache lines of the tree, warm-started
//! from the previous partner); (3) trim the worst fraction by distance; (4) weight the rest by
//! the robust kernel of their residual (the distance for point-to-point, `|(x − q)·n|` for
//! point-to-plane); (5) solve the closed-form step ([`crate::rigid`]), compose it onto the
//! estimate and, by default, extrapolate with Anderson acceleration ([`crate::anderson`]; a
//! proposal that does not lower the energy is replaced by the plain step). Converged when one
//! plain step rotates and translates by less than the tolerances, or (when enabled) when fitness
//! and RMSE change by less than theirs between two iterations, as Open3D stops. The pairs of the
//! last iteration are those of the returned transform, so `rmse` and `fitness` describe it.

use std::borrow::Cow;

use meridian_mesh_core::nalgebra::{Isometry3, Point3};
use meridian_mesh_core::spatial::ClosestScratch;
use rayon::prelude::*;
use serde::Serialize;

use crate::anderson::Anderson;
use crate::error::{RegistrationError, Result};
use crate::order::morton_sorted;
use crate::params::{Acceleration, IcpParams, Method};
use crate::reduce::reduce_in_order;
use crate::rigid::{Centroids, CrossCovariance, Degeneracy, PlaneSystem, kabsch};
use crate::source::Source;
use crate::target::{Pair, Target};

/// The outcome of a registration.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Registration {
    /// The motion mapping the source onto the target: `x′ = T·x`.
    #[serde(skip)]
    pub transform: Isometry3<f64>,
    /// Whether a step fell below the tolerances before the iteration cap.
    pub converged: bool,
    /// Iterations run.
    pub iterations: usize,
    /// Root mean square distance of the kept pairs at the final transform.
    pub rmse: f64,
    /// Fraction of source points with a target point within the maximum correspondence distance.
    pub fitness: f64,
    /// Pairs kept (after the distance limit and trimming) at the final transform.
    pub inliers: usize,
    /// Conditioning of the point-to-plane normal matrix at the final pairs (`None` when the
    /// target has no normals).
    pub degeneracy: Option<Degeneracy>,
}

impl Registration {
    /// Whether sliding was detected (see [`Degeneracy`]).
    pub fn degenerate(&self) -> bool {
        self.degeneracy.is_some_and(|d| d.degenerate)
    }
}

/// Registers `source` onto `target`.
///
/// # Errors
/// [`RegistrationError::InvalidParameter`]; [`RegistrationError::MissingNormals`] for
/// point-to-plane onto a cloud without normals when estimation is disabled;
/// [`RegistrationError::NoCorrespondences`] when no pair is within the distance limit.
pub fn register(source: &Source, target: &Target, options: &IcpParams) -> Result<Registration> {
    options.validate()?;
    let mut estimated;
    let target = if !target.has_normals() && options.estimate_normals {
        estimated = target.clone();
        estimated.estimate_normals(options.normal_neighbours, options.orientation)?;
        &estimated
    } else {
        target
    };
    if options.method == Method::PointToPlane && !target.has_normals() {
        return Err(RegistrationError::MissingNormals);
    }
    let scale = target.diagonal();
    let n = source.len();
    // The fixed point set (a cloud, or a mesh's fixed samples) in a spatially coherent order,
    // sorted once; re-drawn samples are sorted as they come.
    let fixed = morton_sorted(&source.points(0, options.seed));
    let points = |iteration: usize| match source.points(iteration, options.seed) {
        Cow::Borrowed(_) => Cow::Borrowed(fixed.as_slice()),
        Cow::Owned(p) => Cow::Owned(morton_sorted(&p)),
    };
    let mut pairs: Vec<Option<Pair>> = vec![None; n];
    let mut moved: Vec<Point3<f64>> = vec![Point3::origin(); n];
    let mut t = options.initial;
    correspond(&points(0), &t, target, options, &mut moved, &mut pairs);
    let mut stats = measure(&moved, &pairs, options)
        .ok_or(RegistrationError::NoCorrespondences { iteration: 0 })?;
    // Point-to-plane converges in a handful of near-Newton steps: extrapolating them gains
    // nothing and a rejected proposal costs a correspondence pass, so only point-to-point is
    // accelerated.
    let mut anderson = (options.acceleration == Acceleration::Anderson
        && options.method == Method::PointToPoint)
        .then(|| Anderson::new(source.centroid(), scale));
    let mut converged = false;
    let mut iterations = 0;
    while iterations < options.max_iterations {
        let step = solve_step(&moved, &pairs, stats.threshold, options, scale)
            .ok_or(RegistrationError::NoCorrespondences { iteration: iterations })?;
        let plain = step * t;
        iterations += 1;
        let pts = points(iterations);
        let small = step.rotation.angle() <= options.rotation_tolerance
            && step.translation.vector.norm() <= options.translation_tolerance * scale;
        // A step below the tolerances is the fixed point: no extrapolation past it.
        let proposal = match anderson.as_mut() {
            Some(aa) if !small => aa.propose(&t, &plain),
            _ => plain,
        };
        let next = if proposal == plain {
            correspond(&pts, &plain, target, options, &mut moved, &mut pairs);
            t = plain;
            measure(&moved, &pairs, options)
        } else {
            correspond(&pts, &proposal, target, options, &mut moved, &mut pairs);
            match measure(&moved, &pairs, options) {
                Some(m) if m.energy < stats.energy => {
                    t = proposal;
                    Some(m)
                }
                _ => {
                    if let Some(aa) = anderson.as_mut() {
                        aa.reset();
                    }
                    correspond(&pts, &plain, target, options, &mut moved, &mut pairs);
                    t = plain;
                    measure(&moved, &pairs, options)
                }
            }
        }
        .ok_or(RegistrationError::NoCorrespondences { iteration: iterations })?;
        let settled = (next.fitness - stats.fitness).abs() < options.fitness_change_tolerance
            && (next.rmse - stats.rmse).abs() < options.rmse_change_tolerance;
        stats = next;
        if small || settled {
            converged = true;
            break;
        }
    }
    Ok(report(t, converged, iterations, &moved, &pairs, stats.threshold, options, target, scale))
}

/// What one set of correspondences measures.
#[derive(Clone, Copy, Debug)]
struct Measure {
    /// Largest kept squared distance (trimming).
    threshold: f64,
    /// Fraction of the points with a partner.
    fitness: f64,
    /// RMSE of the kept pairs.
    rmse: f64,
    /// The truncated least-squares energy `Σ min(r², d_max²)` (point or plane residual `r`;
    /// an unmatched point counts `d_max²`): what the acceleration's safeguard compares.
    energy: f64,
}

/// `None` when no pair is left.
fn measure(moved: &[Point3<f64>], pairs: &[Option<Pair>], o: &IcpParams) -> Option<Measure> {
    #[derive(Default)]
    struct Sums {
        matched: usize,
        kept: usize,
        d2: f64,
        energy: f64,
    }
    impl crate::reduce::Accumulate for Sums {
        fn merge(&mut self, o: &Self) {
            self.matched += o.matched;
            self.kept += o.kept;
            self.d2 += o.d2;
            self.energy += o.energy;
        }
    }
    let threshold = trim_threshold(pairs, o.trim_fraction)?;
    let dmax2 = o.max_correspondence_distance * o.max_correspondence_distance;
    let s: Sums = reduce_in_order(moved.len(), |acc: &mut Sums, i| match pairs[i] {
        Some(p) => {
            acc.matched += 1;
            if p.d2 <= threshold {
                acc.kept += 1;
                acc.d2 += p.d2;
            }
            acc.energy += match o.method {
                Method::PointToPoint => p.d2,
                Method::PointToPlane => {
                    let r = (moved[i] - p.q).dot(&p.n);
                    r * r
                }
            };
        }
        None => acc.energy += dmax2,
    });
    (s.kept > 0).then(|| Measure {
        threshold,
        fitness: s.matched as f64 / moved.len().max(1) as f64,
        rmse: (s.d2 / s.kept as f64).sqrt(),
        energy: s.energy,
    })
}

/// Moves the points by `t` and finds their pairs (in parallel, in order, into reused buffers).
fn correspond(
    pts: &[Point3<f64>],
    t: &Isometry3<f64>,
    target: &Target,
    options: &IcpParams,
    moved: &mut Vec<Point3<f64>>,
    pairs: &mut Vec<Option<Pair>>,
) {
    moved.resize(pts.len(), Point3::origin());
    pairs.resize(pts.len(), None);
    let dmax = options.max_correspondence_distance;
    let slack = 1e-9 * target.diagonal();
    moved.par_iter_mut().zip(pairs.par_iter_mut()).zip(pts.par_iter()).for_each_init(
        ClosestScratch::new,
        |scratch, ((m, p), x)| {
            *m = t * x;
            // Warm start: last iteration's partner is a target point, so the nearest one is at
            // most that far; searching within that radius prunes most of the tree and returns
            // the same pair as an unbounded search. The slack covers the rounding of the
            // closest-point-on-triangle test, which is absolute (relative to the coordinates),
            // so it matters once the residuals are near zero.
            let limit = match *p {
                Some(prev) => {
                    dmax.min((*m - prev.q).norm() * (1.0 + 1e-9) + slack + 1e-9 * m.coords.amax())
                }
                None => dmax,
            };
            *p = target.nearest_scratch(m, limit, scratch);
        },
    );
}

/// The largest squared distance kept after trimming; `None` when there is no pair.
fn trim_threshold(pairs: &[Option<Pair>], trim: f64) -> Option<f64> {
    if trim == 0.0 {
        return pairs.iter().any(Option::is_some).then_some(f64::INFINITY);
    }
    let mut d2: Vec<f64> = pairs.iter().flatten().map(|p| p.d2).collect();
    if d2.is_empty() {
        return None;
    }
    let keep = (((1.0 - trim) * d2.len() as f64).ceil() as usize).clamp(1, d2.len());
    let (_, kth, _) = d2.select_nth_unstable_by(keep - 1, f64::total_cmp);
    Some(*kth)
}

/// Pair `i` if kept, with its residual magnitude.
#[inline]
fn kept(
    moved: &[Point3<f64>],
    pairs: &[Option<Pair>],
    i: usize,
    threshold: f64,
    method: Method,
) -> Option<(Pair, f64)> {
    let p = pairs[i]?;
    if p.d2 > threshold {
        return None;
    }
    let r = match method {
        Method::PointToPoint => p.d2.sqrt(),
        Method::PointToPlane => (moved[i] - p.q).dot(&p.n).abs(),
    };
    Some((p, r))
}

fn solve_step(
    moved: &[Point3<f64>],
    pairs: &[Option<Pair>],
    threshold: f64,
    o: &IcpParams,
    scale: f64,
) -> Option<Isometry3<f64>> {
    let n = moved.len();
    match o.method {
        Method::PointToPoint => {
            let c: Centroids = reduce_in_order(n, |acc: &mut Centroids, i| {
                if let Some((p, r)) = kept(moved, pairs, i, threshold, o.method) {
                    let w = o.kernel.weight(r);
                    acc.weight += w;
                    acc.x += moved[i].coords * w;
                    acc.q += p.q.coords * w;
                }
            });
            if !crate::check::positive(c.weight) {
                return None;
            }
            let (xm, qm) = (c.x / c.weight, c.q / c.weight);
            let h: CrossCovariance = reduce_in_order(n, |acc: &mut CrossCovariance, i| {
                if let Some((p, r)) = kept(moved, pairs, i, threshold, o.method) {
                    let w = o.kernel.weight(r);
                    acc.0 += (moved[i].coords - xm) * ((p.q.coords - qm) * w).transpose();
                }
            });
            kabsch(&c, &h)
        }
        Method::PointToPlane => {
            let centre = centroid_of_kept(moved, pairs, threshold, o)?;
            let sys = plane_system(moved, pairs, threshold, o, &centre, scale, true);
            sys.solve(&centre, scale, o.degeneracy_threshold).map(|(t, _)| t)
        }
    }
}

fn centroid_of_kept(
    moved: &[Point3<f64>],
    pairs: &[Option<Pair>],
    threshold: f64,
    o: &IcpParams,
) -> Option<Point3<f64>> {
    let c: Centroids = reduce_in_order(moved.len(), |acc: &mut Centroids, i| {
        if kept(moved, pairs, i, threshold, o.method).is_some() {
            acc.weight += 1.0;
            acc.x += moved[i].coords;
        }
    });
    (c.weight > 0.0).then(|| Point3::from(c.x / c.weight))
}

#[allow(clippy::too_many_arguments, reason = "internal helper of two call sites")]
fn plane_system(
    moved: &[Point3<f64>],
    pairs: &[Option<Pair>],
    threshold: f64,
    o: &IcpParams,
    centre: &Point3<f64>,
    scale: f64,
    weighted: bool,
) -> PlaneSystem {
    reduce_in_order(moved.len(), |acc: &mut PlaneSystem, i| {
        if let Some((p, _)) = kept(moved, pairs, i, threshold, o.method) {
            let r = (moved[i] - p.q).dot(&p.n).abs();
            let w = if weighted { o.kernel.weight(r) } else { 1.0 };
            acc.add(&moved[i], &p.q, &p.n, w, centre, scale);
        }
    })
}

#[allow(clippy::too_many_arguments, reason = "internal helper of one call site")]
fn report(
    t: Isometry3<f64>,
    converged: bool,
    iterations: usize,
    moved: &[Point3<f64>],
    pairs: &[Option<Pair>],
    threshold: f64,
    o: &IcpParams,
    target: &Target,
    scale: f64,
) -> Registration {
    #[derive(Default)]
    struct Stats {
        matched: usize,
        kept: usize,
        d2: f64,
    }
    impl crate::reduce::Accumulate for Stats {
        fn merge(&mut self, o: &Self) {
            self.matched += o.matched;
            self.kept += o.kept;
            self.d2 += o.d2;
        }
    }
    let s: Stats = reduce_in_order(moved.len(), |acc: &mut Stats, i| {
        if let Some(p) = pairs[i] {
            acc.matched += 1;
            if p.d2 <= threshold {
                acc.kept += 1;
                acc.d2 += p.d2;
            }
        }
    });
    let degeneracy = if target.has_normals() {
        centroid_of_kept(moved, pairs, threshold, o).and_then(|c| {
            plane_system(moved, pairs, threshold, o, &c, scale, false)
                .solve(&c, scale, o.degeneracy_threshold)
                .map(|(_, d)| d)
        })
    } else {
        None
    };
    Registration {
        transform: t,
        converged,
        iterations,
        rmse: if s.kept > 0 { (s.d2 / s.kept as f64).sqrt() } else { f64::NAN },
        fitness: s.matched as f64 / moved.len().max(1) as f64,
        inliers: s.kept,
        degeneracy,
    }
}
