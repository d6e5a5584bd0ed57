//! Consistent orientation of unoriented normals: a minimum spanning tree over the k-nearest-
//! neighbour graph weighted by `1 − |nᵢ·nⱼ|` (Hoppe et al. 1992, Open3D's
//! `orient_normals_consistent_tangent_plane`) propagates one sign through each connected part;
//! the part's global sign is then chosen so that the cloud's winding number is about 1 just
//! inside and 0 just outside. Also: towards a viewpoint or a camera position per point.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use meridian_inside_outside::{FastParams, FastWindingNumber, InsideOutside, OrientedPoints};
use meridian_mesh_core::PointCloud;
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_mesh_core::spatial::KdTree;
use rayon::prelude::*;

use crate::error::{ReconstructionError, Result};

/// Parameters of [`orient_mst`].
#[derive(Clone, Debug, PartialEq)]
pub struct OrientParams {
    /// Neighbours per point in the graph (Open3D's `k`). Default 10.
    pub k: usize,
    /// Points per connected part at which the winding number is probed (evenly spread).
    /// Default 256.
    pub probes: usize,
}

impl Default for OrientParams {
    fn default() -> Self {
        Self { k: 10, probes: 256 }
    }
}

/// The sign decision of one connected part of the neighbour graph.
#[derive(Clone, Debug, PartialEq)]
pub struct ComponentSign {
    /// Points in the part.
    pub points: usize,
    /// Mean of `w(p − εn) + w(p + εn)` over the probes after the decision, in `[−1, 1]`: 1 when
    /// the winding number is 1 just behind and 0 just in front of every probe (outward normals
    /// of a closed part; inward ones give −1 and are reversed), near 0 when the part encloses
    /// nothing (an open sheet): a weak sign.
    pub confidence: f64,
    /// Whether the part's propagated sign was reversed by the winding-number test.
    pub reversed: bool,
}

/// Oriented normals and what was done.
#[derive(Clone, Debug, PartialEq)]
pub struct Oriented {
    /// Unit normals, consistently oriented.
    pub normals: Vec<Vector3<f64>>,
    /// Normals whose sign differs from the input's.
    pub flipped: usize,
    /// Per connected part of the graph, in order of the part's lowest point index.
    pub components: Vec<ComponentSign>,
}

/// The checks every entry point makes of a cloud and its normals: non-empty, matching lengths,
/// finite points, finite non-zero normals (returned normalised).
pub(crate) fn check_inputs(
    points: &[Point3<f64>],
    normals: &[Vector3<f64>],
) -> Result<Vec<Vector3<f64>>> {
    if points.is_empty() {
        return Err(ReconstructionError::Empty);
    }
    if normals.len() != points.len() {
        return Err(ReconstructionError::LengthMismatch {
            what: "normals",
            expected: points.len(),
            got: normals.len(),
        });
    }
    if let Some(index) = points.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
        return Err(ReconstructionError::NonFinitePoint { index });
    }
    normals
        .iter()
        .enumerate()
        .map(|(index, n)| {
            let l = n.norm();
            if l.is_finite() && l > 0.0 {
                Ok(n / l)
            } else {
                Err(ReconstructionError::InvalidNormal { index })
            }
        })
        .collect()
}

fn count_flips(a: &[Vector3<f64>], b: &[Vector3<f64>]) -> usize {
    a.iter().zip(b).filter(|(a, b)| a.dot(b) < 0.0).count()
}

/// Orients each normal towards `viewpoint` (`n·(v − p) ≥ 0`).
///
/// # Errors
/// As [`orient_mst`] for the points and normals; a non-finite viewpoint is
/// [`ReconstructionError::InvalidParameter`].
pub fn orient_towards(
    points: &[Point3<f64>],
    normals: &[Vector3<f64>],
    viewpoint: Point3<f64>,
) -> Result<Oriented> {
    if !viewpoint.iter().all(|x| x.is_finite()) {
        return Err(ReconstructionError::InvalidParameter {
            name: "viewpoint",
            reason: format!(
                "the viewpoint ({}, {}, {}) is not finite",
                viewpoint[0], viewpoint[1], viewpoint[2]
            ),
        });
    }
    let cams = vec![viewpoint; points.len()];
    orient_towards_cameras(points, normals, &cams)
}

/// Orients each normal towards its own camera position (`n·(c_i − p_i) ≥ 0`).
///
/// # Errors
/// As [`orient_mst`]; cameras of the wrong count or non-finite are
/// [`ReconstructionError::InvalidParameter`].
pub fn orient_towards_cameras(
    points: &[Point3<f64>],
    normals: &[Vector3<f64>],
    cameras: &[Point3<f64>],
) -> Result<Oriented> {
    let input = check_inputs(points, normals)?;
    if cameras.len() != points.len() || cameras.iter().any(|c| !c.iter().all(|x| x.is_finite())) {
        return Err(ReconstructionError::InvalidParameter {
            name: "cameras",
            reason: format!(
                "{} camera positions for {} points (one finite position per point expected)",
                cameras.len(),
                points.len()
            ),
        });
    }
    let out: Vec<Vector3<f64>> = input
        .par_iter()
        .zip(points.par_iter().zip(cameras.par_iter()))
        .map(|(n, (p, c))| if n.dot(&(c - p)) < 0.0 { -n } else { *n })
        .collect();
    let flipped = count_flips(&input, &out);
    Ok(Oriented { normals: out, flipped, components: Vec::new() })
}

/// Minimum-spanning-tree orientation followed by the winding-number sign per part.
///
/// Duplicate points are allowed (their edges weigh like any other). A part whose probes see no
/// enclosed volume keeps its propagated sign with a confidence near 0.
///
/// ```
/// use meridian_reconstruction::{OrientParams, orient_mst};
/// use meridian_mesh_core::nalgebra::{Point3, Vector3};
/// // A sphere's points with outward normals, every other one flipped.
/// let pts: Vec<Point3<f64>> = (0..400).map(|i| {
///     let z = 1.0 - 2.0 * (i as f64 + 0.5) / 400.0;
///     let t = i as f64 * 2.399_963;
///     let r = (1.0 - z * z).sqrt();
///     Point3::new(r * t.cos(), r * t.sin(), z)
/// }).collect();
/// let n: Vec<Vector3<f64>> = pts.iter().enumerate()
///     .map(|(i, p)| if i % 2 == 0 { p.coords } else { -p.coords }).collect();
/// let o = orient_mst(&pts, &n, &OrientParams::default())?;
/// assert!(o.normals.iter().zip(&pts).all(|(n, p)| n.dot(&p.coords) > 0.0));
/// assert_eq!(o.flipped, 200);
/// # Ok::<(), meridian_reconstruction::ReconstructionError>(())
/// ```
///
/// # Errors
/// [`ReconstructionError::Empty`], [`ReconstructionError::LengthMismatch`],
/// [`ReconstructionError::NonFinitePoint`], [`ReconstructionError::InvalidNormal`] (zero or
/// non-finite), [`ReconstructionError::TooFewPoints`] with at most `k` points,
/// [`ReconstructionError::InvalidParameter`] for `k = 0`.
pub fn orient_mst(
    points: &[Point3<f64>],
    normals: &[Vector3<f64>],
    params: &OrientParams,
) -> Result<Oriented> {
    let input = check_inputs(points, normals)?;
    if params.k == 0 {
        return Err(ReconstructionError::InvalidParameter {
            name: "k",
            reason: "must be at least 1, got 0".into(),
        });
    }
    if points.len() <= params.k {
        return Err(ReconstructionError::TooFewPoints {
            got: points.len(),
            need: params.k + 1,
            what: "a k-nearest-neighbour graph",
        });
    }
    let n = points.len();
    let tree = KdTree::new(points)?;
    let knn = tree.k_nearest_lists(points, params.k + 1)?;
    // Symmetric adjacency (CSR), neighbours sorted: the graph does not depend on query order.
    let mut pairs: Vec<(u32, u32)> = Vec::with_capacity(n * params.k * 2);
    for (i, nb) in knn.iter().enumerate() {
        for m in nb {
            let j = m.index;
            if j as usize != i {
                pairs.push((i as u32, j));
                pairs.push((j, i as u32));
            }
        }
    }
    pairs.par_sort_unstable();
    pairs.dedup();
    let mut start = vec![0usize; n + 1];
    for &(i, _) in &pairs {
        start[i as usize + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    // Local spacing: distance to the farthest of the k neighbours.
    let spacing: Vec<f64> =
        knn.iter().map(|nb| nb.last().map_or(0.0, |m| m.distance_squared.sqrt())).collect();
    drop(knn);
    // Prim per part from its lowest index; the heap orders by (weight bits, target, source),
    // a total order, so the tree is the same on any machine and thread count.
    let mut out = input.clone();
    let mut part = vec![u32::MAX; n];
    let mut parts: Vec<Vec<u32>> = Vec::new();
    let mut heap: BinaryHeap<Reverse<(u64, u32, u32)>> = BinaryHeap::new();
    for seed in 0..n {
        if part[seed] != u32::MAX {
            continue;
        }
        let id = parts.len() as u32;
        let mut members = vec![seed as u32];
        part[seed] = id;
        let push = |heap: &mut BinaryHeap<_>, i: usize, out: &[Vector3<f64>], part: &[u32]| {
            for &(_, j) in &pairs[start[i]..start[i + 1]] {
                if part[j as usize] == u32::MAX {
                    let w = 1.0 - out[i].dot(&out[j as usize]).abs();
                    heap.push(Reverse((w.max(0.0).to_bits(), j, i as u32)));
                }
            }
        };
        push(&mut heap, seed, &out, &part);
        while let Some(Reverse((_, j, i))) = heap.pop() {
            let j = j as usize;
            if part[j] != u32::MAX {
                continue;
            }
            part[j] = id;
            members.push(j as u32);
            if out[j].dot(&out[i as usize]) < 0.0 {
                out[j] = -out[j];
            }
            push(&mut heap, j, &out, &part);
        }
        parts.push(members);
    }
    // Global sign per part from the winding number of the whole oriented cloud.
    let mut components = Vec::with_capacity(parts.len());
    let diag = bbox_diag(points);
    let eps_floor = diag * 1e-4;
    // A part's sign score: w(p − εn) + w(p + εn) at probe points (+1 outward, −1 inward).
    let part_score =
        |fwn: &FastWindingNumber, out: &[Vector3<f64>], members: &[u32]| -> Result<f64> {
            let step = (members.len() / params.probes.max(1)).max(1);
            let probes: Vec<usize> = members.iter().step_by(step).map(|&m| m as usize).collect();
            let mut queries = Vec::with_capacity(probes.len() * 2);
            for &p in &probes {
                let e = (0.5 * spacing[p]).max(eps_floor);
                queries.push(points[p] - out[p] * e);
                queries.push(points[p] + out[p] * e);
            }
            let w = fwn.values(&queries)?;
            let s: f64 = w.chunks_exact(2).map(|c| (c[0] + c[1]).clamp(-1.0, 1.0)).sum();
            Ok(s / probes.len().max(1) as f64)
        };
    let score = |out: &[Vector3<f64>], members: &[u32]| -> Result<f64> {
        let cloud = OrientedPoints::new(points.to_vec(), Some(out.to_vec()), None)?;
        let fwn = FastWindingNumber::from_points(&cloud, &FastParams::default())?;
        part_score(&fwn, out, members)
    };
    // One winding-number structure for all parts' decisions: parts are decided together.
    let scores: Vec<f64> = {
        let cloud = OrientedPoints::new(points.to_vec(), Some(out.clone()), None)?;
        let fwn = FastWindingNumber::from_points(&cloud, &FastParams::default())?;
        let mut all = Vec::with_capacity(parts.len());
        for members in &parts {
            all.push(part_score(&fwn, &out, members)?);
        }
        all
    };
    let mut any_reversed = false;
    for (members, &s) in parts.iter().zip(&scores) {
        let reversed = s < 0.0;
        if reversed {
            any_reversed = true;
            for &m in members {
                out[m as usize] = -out[m as usize];
            }
        }
        components.push(ComponentSign { points: members.len(), confidence: s.abs(), reversed });
    }
    // With several parts, a reversal changes the others' surroundings: report the final scores.
    if any_reversed && parts.len() > 1 {
        for (c, members) in components.iter_mut().zip(&parts) {
            c.confidence = score(&out, members)?;
        }
    }
    let flipped = count_flips(&input, &out);
    Ok(Oriented { normals: out, flipped, components })
}

/// [`orient_mst`] on a point cloud's (unoriented) normals: the cloud with the oriented normals,
/// and the report.
///
/// # Errors
/// [`ReconstructionError::MissingNormals`] when the cloud has none (estimate them with
/// `mesh_core::point_cloud::estimate_normals` first); then as [`orient_mst`].
pub fn orient_cloud(cloud: &PointCloud, params: &OrientParams) -> Result<(PointCloud, Oriented)> {
    let normals = cloud.normals().ok_or(ReconstructionError::MissingNormals)?;
    let o = orient_mst(cloud.positions(), normals, params)?;
    Ok((cloud.with_normals(o.normals.clone())?, o))
}

fn bbox_diag(points: &[Point3<f64>]) -> f64 {
    let mut lo = points[0];
    let mut hi = points[0];
    for p in points {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    (hi - lo).norm()
}
