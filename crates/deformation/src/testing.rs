//! Test fixtures (behind the `testing` feature, not part of the library API): the handle rule of
//! the validation and benchmark cases ([`end_handles`]) and the deformation step of
//! `meridian demo`: a built-in bar bent by two handles with every
//! method, each result measured by the same yardstick (the spokes-and-rims ARAP energy).
//!
//! The triharmonic result overshoots far past the handles (its ARAP energy is ~100× the
//! biharmonic one): with three rings per end fixed and a 90° turn, the minimiser of `∫‖Δ³d‖²`
//! swings out; libigl's `harmonic(..., 3)` gives the same positions on this bar.

use meridian_mesh_core::nalgebra::{Point3, Rotation3, Vector3};
use meridian_mesh_core::{TriMesh, shapes};

use crate::arap::{Acceleration, ArapParams, ArapSolver};
use crate::error::Result;
use crate::harmonic::{KHarmonic, KHarmonicParams};

/// The built-in bar: a tube of radius 0.15 and length 2 along z (16 × 40 quads, split).
///
/// # Errors
/// Never for these constants; the type is that of the shape generator.
pub fn bar() -> Result<TriMesh> {
    Ok(shapes::cylinder(0.15, 2.0, 16, 40)?)
}

/// Two handles on a mesh along z: the vertices within 5% of each end. The low end stays; the
/// high end turns 90° about y around the point where the bar's axis meets it, and moves down
/// and sideways, so the bar bends into an arc.
pub fn bend_handles(mesh: &TriMesh) -> (Vec<u32>, Vec<Point3<f64>>) {
    let p = mesh.positions();
    let zmax = p.iter().map(|q| q.z).fold(f64::MIN, f64::max);
    let zmin = p.iter().map(|q| q.z).fold(f64::MAX, f64::min);
    let h = zmax - zmin;
    let handles: Vec<u32> = (0..p.len() as u32)
        .filter(|&v| {
            let z = p[v as usize].z;
            // The slack keeps the ring at exactly 5% in, whatever its rounding.
            z >= zmax - (0.05 + 1e-9) * h || z <= zmin + (0.05 + 1e-9) * h
        })
        .collect();
    let r = Rotation3::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2);
    let pivot = Vector3::new(0.0, 0.0, zmax);
    // An arc of a quarter circle of radius 2h/π ends h·2/π sideways and h·(1 − 2/π) lower.
    let radius = 2.0 * h / std::f64::consts::PI;
    let shift = Vector3::new(radius, 0.0, -(h - radius));
    let targets = handles
        .iter()
        .map(|&v| {
            let q = p[v as usize];
            if q.z > zmin + 0.5 * h {
                Point3::from(r * (q.coords - pivot) + pivot + shift)
            } else {
                q
            }
        })
        .collect();
    (handles, targets)
}

/// The handles of the validation and benchmark cases (the rule of
/// `xtask/py/refs_deformation.py`): the vertices in the lowest and highest `fraction` of the
/// extent along the longest bounding-box axis `a`; the low end stays, the high end turns by
/// `angle` about axis `a + 1` through its centroid and moves by a fifth of the extent along axis
/// `a + 2`.
pub fn end_handles(mesh: &TriMesh, fraction: f64, angle: f64) -> (Vec<u32>, Vec<Point3<f64>>) {
    let p = mesh.positions();
    let (mut lo, mut hi) = (p[0].coords, p[0].coords);
    for q in p {
        lo = lo.inf(&q.coords);
        hi = hi.sup(&q.coords);
    }
    let ext = hi - lo;
    let a = ext.imax();
    let t = |v: usize| (p[v][a] - lo[a]) / ext[a];
    let low: Vec<u32> = (0..p.len()).filter(|&v| t(v) <= fraction).map(|v| v as u32).collect();
    let high: Vec<u32> =
        (0..p.len()).filter(|&v| t(v) >= 1.0 - fraction).map(|v| v as u32).collect();
    let centroid =
        high.iter().map(|&v| p[v as usize].coords).sum::<Vector3<f64>>() / high.len().max(1) as f64;
    let mut axis = Vector3::zeros();
    axis[(a + 1) % 3] = 1.0;
    let r =
        Rotation3::from_axis_angle(&meridian_mesh_core::nalgebra::Unit::new_unchecked(axis), angle);
    let mut shift = Vector3::zeros();
    shift[(a + 2) % 3] = 0.2 * ext[a];
    let mut targets: Vec<Point3<f64>> = low.iter().map(|&v| p[v as usize]).collect();
    targets.extend(
        high.iter()
            .map(|&v| Point3::from(r * (p[v as usize].coords - centroid) + centroid + shift)),
    );
    (low.into_iter().chain(high).collect(), targets)
}

/// The unseen meshes of the Anderson target (issue 20): a disk (disk-like, with boundary), a
/// closed ellipsoid capsule and the bar, each bent by [`end_handles`]`(m, 0.05, 0.8)`.
///
/// # Errors
/// Never for these constants; the type is that of the shape generators.
pub fn anderson_cases() -> Result<Vec<(&'static str, TriMesh)>> {
    let disk = shapes::disk(1.0, 16, 64)?;
    let sphere = shapes::uv_sphere(32, 24)?;
    let capsule = sphere.with_positions(
        sphere.positions().iter().map(|p| Point3::new(0.35 * p.x, 0.3 * p.y, 1.5 * p.z)).collect(),
    )?;
    Ok(vec![("disk", disk), ("capsule", capsule), ("bar", bar()?)])
}

/// Plain against accelerated ARAP on one problem: the target is
/// `reached_at ≤ 10`, the accelerated run at the energy of 50 plain iterations within 10.
#[derive(Clone, Debug)]
pub struct AndersonTarget {
    /// Energy after 10 plain iterations (libigl's default count).
    pub plain_10: f64,
    /// Energy after 50 plain iterations.
    pub plain_50: f64,
    /// Energy after each of up to 50 accelerated iterations (tolerance 0).
    pub accelerated: Vec<f64>,
    /// The first accelerated iteration (1-based) whose energy is at most `plain_50`.
    pub reached_at: Option<usize>,
    /// Accepted and rejected accelerated points over those iterations.
    pub accepted: usize,
    /// Iterations where the safeguard kept the plain image.
    pub rejected: usize,
}

/// Runs 50 plain and 50 accelerated iterations (`acceleration`, the default start) of
/// `energy` and compares them.
///
/// # Errors
/// As [`ArapSolver::new`] and [`ArapSolver::deform`].
pub fn anderson_target(
    mesh: &TriMesh,
    handles: &[u32],
    targets: &[Point3<f64>],
    energy: crate::ArapEnergy,
    acceleration: Acceleration,
) -> Result<AndersonTarget> {
    let plain = ArapSolver::new(mesh, handles, &ArapParams { energy, ..ArapParams::plain(50) })?
        .deform(targets)?;
    let fast = ArapSolver::new(
        mesh,
        handles,
        &ArapParams {
            energy,
            max_iterations: 50,
            tolerance: 0.0,
            acceleration,
            ..ArapParams::default()
        },
    )?
    .deform(targets)?;
    let plain_50 = plain.energy();
    let reached_at = fast.energies.iter().position(|&e| e <= plain_50).map(|i| i + 1);
    Ok(AndersonTarget {
        plain_10: plain.energies[9],
        plain_50,
        accelerated: fast.energies,
        reached_at,
        accepted: fast.accelerated,
        rejected: fast.rejected,
    })
}

/// One method's result on the bar.
#[derive(Clone, Debug)]
pub struct BendResult {
    /// Method name (`harmonic`, `biharmonic`, `triharmonic`, `arap (10 plain)`, `arap`).
    pub method: &'static str,
    /// Spokes-and-rims ARAP energy of the result (lower is more rigid).
    pub arap_energy: f64,
    /// Local-global iterations (0 for the direct k-harmonic solves).
    pub iterations: usize,
    /// Largest distance of a handle vertex from its target.
    pub handle_error: f64,
    /// The deformed positions.
    pub positions: Vec<Point3<f64>>,
}

/// Bends [`bar`] with every method.
///
/// # Errors
/// Only if a solver fails, which these inputs do not make it do.
pub fn bend_demo() -> Result<(TriMesh, Vec<BendResult>)> {
    let mesh = bar()?;
    let (handles, targets) = bend_handles(&mesh);
    let yardstick = ArapSolver::new(&mesh, &handles, &ArapParams::plain(1))?;
    let handle_error = |pos: &[Point3<f64>]| {
        handles.iter().zip(&targets).map(|(&v, t)| (pos[v as usize] - t).norm()).fold(0.0, f64::max)
    };
    let mut out = Vec::new();
    for (method, k) in [("harmonic", 1), ("biharmonic", 2), ("triharmonic", 3)] {
        let positions =
            KHarmonic::new(&mesh, &handles, &KHarmonicParams::with_k(k))?.deform(&targets)?;
        out.push(BendResult {
            method,
            arap_energy: yardstick.energy(&positions)?,
            iterations: 0,
            handle_error: handle_error(&positions),
            positions,
        });
    }
    for (method, params) in [
        ("arap (10 plain)", ArapParams::plain(10)),
        ("arap", ArapParams { acceleration: Acceleration::default(), ..ArapParams::default() }),
    ] {
        let r = ArapSolver::new(&mesh, &handles, &params)?.deform(&targets)?;
        out.push(BendResult {
            method,
            arap_energy: r.energy(),
            iterations: r.iterations(),
            handle_error: handle_error(&r.positions),
            positions: r.positions,
        });
    }
    Ok((mesh, out))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ARAP is the most rigid of the methods, and the accelerated run beats 10 plain iterations.
    #[test]
    fn arap_is_the_most_rigid() {
        let (_, r) = bend_demo().unwrap();
        assert_eq!(r.len(), 5);
        assert!(r.iter().all(|x| x.handle_error < 1e-9));
        let arap = r[4].arap_energy;
        let e: Vec<_> = r.iter().map(|x| (x.method, x.arap_energy)).collect();
        assert!(r[..4].iter().all(|x| x.arap_energy > arap), "{e:?}");
        assert!(r[3].arap_energy > arap);
    }
}
