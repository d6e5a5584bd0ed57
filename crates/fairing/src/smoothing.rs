//! Explicit smoothing baselines: Laplacian (umbrella) smoothing and Taubin λ|μ smoothing.
//!
//! Both move each vertex towards the average of its edge neighbours, `x ← x + λ (A x − x)` with
//! `A` the row-normalised adjacency (uniform weights), as trimesh's `filter_laplacian` (explicit
//! integration) and `filter_taubin` do. Taubin alternates a shrinking pass (`+λ`) with an
//! inflating one (`−ν`), which cancels the shrinkage of plain Laplacian smoothing to first order.
//!
//! Neighbours are those of the undirected edges, so on a closed mesh `A` is exactly trimesh's
//! operator; on a mesh with boundary trimesh only counts the outgoing half-edges of each vertex
//! (an asymmetric neighbourhood at boundary vertices), and the results differ there.

use meridian_mesh_core::TriMesh;
use nalgebra::{Point3, Vector3};
use rayon::prelude::*;

use crate::descent::Boundary;
use crate::energy::coords;
use crate::error::{FairingError, Result};
use crate::quality::volume;
use crate::topology::Corners;
use meridian_mesh_core::geometry::{NormalWeighting, vertex_normals};

/// How the enclosed volume is restored after each pass.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum VolumeRescale {
    /// No rescaling.
    #[default]
    Off,
    /// Scale every position by `(V₀ / V)^⅓` about the origin (trimesh's `volume_constraint`).
    AboutOrigin,
    /// Scale by the same factor about the vertex centroid (independent of where the mesh sits).
    ///
    /// A uniform scaling restores the volume by growing every dimension: right for a sphere,
    /// wrong for a torus, whose tube shrinks under the flow while its major radius barely does
    /// (scaling the tube back also inflates the ring by the same factor, step after step).
    AboutCentroid,
    /// Move every vertex by the same distance `δ` along its (area-weighted) vertex normal, with
    /// `δ` the root of the enclosed volume's cubic `V(δ) = V₀` (exact to rounding). The shrinkage
    /// of curvature flow is a motion along the normals, so this undoes it where it happened
    /// without changing the shape's proportions: the recommended restoration.
    AlongNormals,
}

/// Parameters of [`laplacian_smoothing`]; the defaults are trimesh's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaplacianSmoothingParams {
    /// Step towards the neighbour average, in (0, 1] for stability.
    pub lambda: f64,
    /// Number of passes.
    pub iterations: usize,
    /// Volume restoration after each pass.
    pub volume: VolumeRescale,
    /// Whether boundary vertices move (trimesh moves them).
    pub boundary: Boundary,
    /// Run even when λ is outside the stable range (see [`check_stable_laplacian`]).
    pub allow_unstable: bool,
}

impl Default for LaplacianSmoothingParams {
    fn default() -> Self {
        Self {
            lambda: 0.5,
            iterations: 10,
            volume: VolumeRescale::AboutOrigin,
            boundary: Boundary::Free,
            allow_unstable: false,
        }
    }
}

/// Parameters of [`taubin_smoothing`]; the defaults are trimesh's, λ = ν = 0.5 and 10 passes.
///
/// They are also the default of `meridian fair`: measured against implicit fairing, the
/// three-term energy and other Taubin settings on the noisy Max Planck bust and on spot,
/// fandisk, the bunny and a sphere with added noise (`docs/fairing.md`, the `default_choice`
/// example), they keep the volume within 0.3%, come closest to the clean shapes on the real
/// meshes, and take milliseconds; with ν = λ no frequency grows, so any number of passes is
/// safe.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaubinParams {
    /// Shrinking step, applied on even passes.
    pub lambda: f64,
    /// Inflating step (positive; subtracted), applied on odd passes.
    pub nu: f64,
    /// Number of passes, each either a λ or a ν pass (trimesh's count).
    pub iterations: usize,
    /// Whether boundary vertices move (trimesh moves them).
    pub boundary: Boundary,
    /// Run even when λ and ν are outside the stable range (see [`check_stable_taubin`]).
    pub allow_unstable: bool,
}

impl Default for TaubinParams {
    fn default() -> Self {
        Self {
            lambda: 0.5,
            nu: 0.5,
            iterations: 10,
            boundary: Boundary::Free,
            allow_unstable: false,
        }
    }
}

/// Largest growth per Taubin λ|ν pair that counts as stable: 1% (100 pairs then amplify a
/// frequency at most 2.7×; Taubin's own λ = 0.5, ν = 0.53 gives 0.09%, trimesh's λ = ν = 0.5
/// none).
pub const MAX_PAIR_GAIN: f64 = 1.01;

/// Checks that an explicit umbrella step cannot diverge: `λ ∈ (0, 1]`.
///
/// A pass multiplies each eigencomponent of the positions by `1 − λk`, with `k ∈ [0, 2]` the
/// eigenvalues of `I − A` (`A` the row-normalised adjacency); `|1 − λk| ≤ 1` for every such `k`
/// exactly when `0 ≤ λ ≤ 1`, and `λ = 0` does nothing.
///
/// # Errors
/// [`FairingError::InvalidParameter`] naming `lambda` and the range.
pub fn check_stable_laplacian(lambda: f64) -> Result<()> {
    if lambda > 0.0 && lambda <= 1.0 {
        return Ok(());
    }
    Err(FairingError::InvalidParameter {
        name: "lambda",
        reason: format!(
            "explicit smoothing is stable for lambda in (0, 1], got {lambda}; use implicit \
             fairing for larger steps, or force it"
        ),
    })
}

/// Growth of the worst frequency over one Taubin pair, `max |(1 − λk)(1 + νk)|` over
/// `k ∈ [0, 2]` (a concave quadratic in `k`: its ends and its vertex).
fn pair_gain(lambda: f64, nu: f64) -> f64 {
    let f = |k: f64| ((1.0 - lambda * k) * (1.0 + nu * k)).abs();
    let mut g = f(0.0).max(f(2.0));
    if lambda * nu > 0.0 {
        let vertex = (nu - lambda) / (2.0 * lambda * nu);
        if (0.0..=2.0).contains(&vertex) {
            g = g.max(f(vertex));
        }
    }
    g
}

/// Checks that Taubin smoothing cannot diverge: `λ ∈ (0, 1]`, `ν ≥ 0`, and no frequency grows
/// by more than [`MAX_PAIR_GAIN`] per λ|ν pair.
///
/// # Errors
/// [`FairingError::InvalidParameter`] naming `lambda` or `nu` and, for `nu`, the stable range
/// at this `lambda`.
pub fn check_stable_taubin(lambda: f64, nu: f64) -> Result<()> {
    check_stable_laplacian(lambda)?;
    let gain = pair_gain(lambda, nu);
    if nu >= 0.0 && gain <= MAX_PAIR_GAIN {
        return Ok(());
    }
    // The stable ν at this λ, to say what to change (an interval: the gain is convex in ν
    // near λ; scanned in steps of 0.001).
    let ok: Vec<f64> = (0..=4000)
        .map(|i| f64::from(i) * 1e-3)
        .filter(|&v| pair_gain(lambda, v) <= MAX_PAIR_GAIN)
        .collect();
    let range = match (ok.first(), ok.last()) {
        (Some(lo), Some(hi)) => format!("at lambda {lambda}, nu must lie in [{lo:.3}, {hi:.3}]"),
        _ => format!("lambda {lambda} leaves no stable nu; use lambda at most 0.7"),
    };
    Err(FairingError::InvalidParameter {
        name: "nu",
        reason: format!(
            "nu {nu} makes Taubin smoothing unstable (some frequency grows {gain:.3e}× per \
             λ|ν pair); {range}, or force it"
        ),
    })
}

/// Explicit umbrella smoothing with optional volume restoration.
///
/// ```
/// use meridian_fairing::smoothing::{laplacian_smoothing, LaplacianSmoothingParams};
/// let s = meridian_fairing::noise::gaussian_noise(&meridian_mesh_core::shapes::icosphere(3)?, 0.01, 1)?;
/// let out = laplacian_smoothing(&s, &LaplacianSmoothingParams::default())?;
/// let v = meridian_fairing::quality::volume(&out);
/// assert!((v - meridian_fairing::quality::volume(&s)).abs() < 1e-9 * v);
/// # Ok::<(), meridian_fairing::FairingError>(())
/// ```
///
/// # Errors
/// [`FairingError::InvalidParameter`] for a non-finite λ or, unless
/// [`LaplacianSmoothingParams::allow_unstable`], one outside the stable range (0, 1]
/// ([`check_stable_laplacian`]); [`FairingError::NonFinitePosition`] when a forced unstable run
/// overflows; [`FairingError::Degenerate`] when volume restoration is asked for and the volume is
/// zero or changes sign.
pub fn laplacian_smoothing(mesh: &TriMesh, params: &LaplacianSmoothingParams) -> Result<TriMesh> {
    laplacian_smoothing_with(mesh, params, |_| {})
}

/// [`laplacian_smoothing`] calling `progress` with the number of passes done, at most every
/// [`PROGRESS_EVERY`] passes, and stopping early once a pass moves no vertex by more than
/// [`STATIONARY`] of the bounding-box diagonal (further passes would change nothing visible).
///
/// # Errors
/// As [`laplacian_smoothing`].
pub fn laplacian_smoothing_with(
    mesh: &TriMesh,
    params: &LaplacianSmoothingParams,
    mut progress: impl FnMut(usize),
) -> Result<TriMesh> {
    finite("lambda", params.lambda)?;
    if !params.allow_unstable {
        check_stable_laplacian(params.lambda)?;
    }
    let umbrella = Umbrella::new(mesh, params.boundary);
    let v0 = volume(mesh);
    if params.volume != VolumeRescale::Off && (v0 == 0.0 || !v0.is_finite()) {
        return Err(FairingError::Degenerate {
            what: "zero enclosed volume, nothing to preserve".into(),
        });
    }
    let mut x = coords(mesh);
    let mut next = x.clone();
    let tol = STATIONARY * diagonal(&x);
    for i in 0..params.iterations {
        umbrella.step(&x, params.lambda, &mut next);
        std::mem::swap(&mut x, &mut next);
        rescale_positions(mesh, &mut x, v0, params.volume)?;
        if (i + 1) % PROGRESS_EVERY == 0 {
            progress(i + 1);
        }
        if largest_move(&x, &next) <= tol {
            break;
        }
    }
    to_mesh(mesh, x)
}

/// Passes between two progress calls of the `_with` smoothers.
pub const PROGRESS_EVERY: usize = 1000;

/// A run stops once a pass (Laplacian) or a λ|ν pair (Taubin) moves no vertex by more than
/// this fraction of the bounding-box diagonal: a few hundred ulps, so the result is what the
/// remaining passes would give, to rounding.
pub const STATIONARY: f64 = 1e-13;

/// The diagonal of the bounding box of `x`.
fn diagonal(x: &[Vector3<f64>]) -> f64 {
    let (mut lo, mut hi) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
    for p in x {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    (hi - lo).norm()
}

/// `max |a_v − b_v|` over the vertices (order-free, so the same for any thread count).
fn largest_move(a: &[Vector3<f64>], b: &[Vector3<f64>]) -> f64 {
    a.par_iter().zip(b).map(|(p, q)| (p - q).norm()).reduce(|| 0.0, f64::max)
}

/// Taubin λ|μ smoothing (μ = −ν).
///
/// ```
/// use meridian_fairing::smoothing::{taubin_smoothing, TaubinParams};
/// let s = meridian_mesh_core::shapes::icosphere(3)?;
/// let out = taubin_smoothing(&s, &TaubinParams { lambda: 0.5, nu: 0.53, iterations: 20, ..Default::default() })?;
/// // Little shrinkage on a clean sphere.
/// let v = meridian_fairing::quality::volume(&out) / meridian_fairing::quality::volume(&s);
/// assert!((v - 1.0).abs() < 0.01);
/// # Ok::<(), meridian_fairing::FairingError>(())
/// ```
///
/// # Errors
/// [`FairingError::InvalidParameter`] for a non-finite λ or ν or, unless
/// [`TaubinParams::allow_unstable`], a pair outside the stable range ([`check_stable_taubin`]);
/// [`FairingError::NonFinitePosition`] when a forced unstable run overflows.
pub fn taubin_smoothing(mesh: &TriMesh, params: &TaubinParams) -> Result<TriMesh> {
    taubin_smoothing_with(mesh, params, |_| {})
}

/// [`taubin_smoothing`] calling `progress` with the number of passes done, at most every
/// [`PROGRESS_EVERY`] passes, and stopping early once a λ|ν pair moves no vertex by more than
/// [`STATIONARY`] of the bounding-box diagonal.
///
/// # Errors
/// As [`taubin_smoothing`].
pub fn taubin_smoothing_with(
    mesh: &TriMesh,
    params: &TaubinParams,
    mut progress: impl FnMut(usize),
) -> Result<TriMesh> {
    finite("lambda", params.lambda)?;
    finite("nu", params.nu)?;
    if !params.allow_unstable {
        check_stable_taubin(params.lambda, params.nu)?;
    }
    let umbrella = Umbrella::new(mesh, params.boundary);
    let mut x = coords(mesh);
    let mut next = x.clone();
    let mut pair_start = x.clone();
    let tol = STATIONARY * diagonal(&x);
    for i in 0..params.iterations {
        let step = if i % 2 == 0 { params.lambda } else { -params.nu };
        umbrella.step(&x, step, &mut next);
        std::mem::swap(&mut x, &mut next);
        if (i + 1) % PROGRESS_EVERY == 0 {
            progress(i + 1);
        }
        if i % 2 == 1 {
            // Compared over a whole pair: each pass alone moves back and forth.
            if largest_move(&x, &pair_start) <= tol {
                break;
            }
            pair_start.copy_from_slice(&x);
        }
    }
    to_mesh(mesh, x)
}

/// The mesh (for its cached vertex neighbourhoods) and which vertices move.
pub(crate) struct Umbrella {
    mesh: TriMesh,
    moving: Vec<bool>,
}

impl Umbrella {
    pub(crate) fn new(mesh: &TriMesh, boundary: Boundary) -> Self {
        let n = mesh.n_vertices();
        let corners = Corners::new(mesh);
        let moving =
            (0..n).map(|v| !(boundary == Boundary::Fixed && corners.boundary[v])).collect();
        Self { mesh: mesh.clone(), moving }
    }

    /// `out = x + t (A x − x)` at moving vertices with neighbours, `x` elsewhere.
    pub(crate) fn step(&self, x: &[Vector3<f64>], t: f64, out: &mut [Vector3<f64>]) {
        let neighbours = self.mesh.vertex_neighbours();
        out.par_iter_mut().enumerate().for_each(|(v, o)| {
            let nb = neighbours.of(v);
            if nb.is_empty() || !self.moving[v] {
                *o = x[v];
                return;
            }
            let mut s = Vector3::zeros();
            for &j in nb {
                s += x[j as usize];
            }
            let avg = s / nb.len() as f64;
            *o = x[v] + t * (avg - x[v]);
        });
    }
}

/// Restores the volume `v0` in `x` (no-op when `how` is `Off`).
pub(crate) fn rescale_positions(
    mesh: &TriMesh,
    x: &mut [Vector3<f64>],
    v0: f64,
    how: VolumeRescale,
) -> Result<()> {
    match how {
        VolumeRescale::Off => Ok(()),
        VolumeRescale::AboutOrigin | VolumeRescale::AboutCentroid => {
            let v = volume(&mesh.with_positions(x.iter().map(|p| Point3::from(*p)).collect())?);
            let ratio = v0 / v;
            if !(ratio.is_finite() && ratio > 0.0) {
                return Err(FairingError::Degenerate {
                    what: format!("the enclosed volume went from {v0:e} to {v:e}; cannot rescale"),
                });
            }
            let s = ratio.cbrt();
            let c = match how {
                VolumeRescale::AboutCentroid => x.iter().sum::<Vector3<f64>>() / x.len() as f64,
                _ => Vector3::zeros(),
            };
            x.par_iter_mut().for_each(|p| *p = c + s * (*p - c));
            Ok(())
        }
        VolumeRescale::AlongNormals => offset_along_normals(mesh, x, v0),
    }
}

/// [`VolumeRescale::AlongNormals`]: `x ← x + δ n` with `V(δ) = v0`.
fn offset_along_normals(mesh: &TriMesh, x: &mut [Vector3<f64>], v0: f64) -> Result<()> {
    let current = mesh.with_positions(x.iter().map(|p| Point3::from(*p)).collect())?;
    let normals = vertex_normals(&current, NormalWeighting::Area);
    // 6 V(δ) = Σ_f det(a + δa', b + δb', c + δc'), a cubic: coefficients by trilinearity.
    let det = |a: &Vector3<f64>, b: &Vector3<f64>, c: &Vector3<f64>| a.dot(&b.cross(c));
    let partial: Vec<[f64; 4]> = mesh
        .faces()
        .par_chunks(meridian_mesh_core::par::CHUNK)
        .map(|chunk| {
            let mut k = [0.0; 4];
            for t in chunk {
                let [a, b, c] = t.map(|v| x[v as usize]);
                let [na, nb, nc] = t.map(|v| normals[v as usize]);
                k[0] += det(&a, &b, &c);
                k[1] += det(&na, &b, &c) + det(&a, &nb, &c) + det(&a, &b, &nc);
                k[2] += det(&na, &nb, &c) + det(&na, &b, &nc) + det(&a, &nb, &nc);
                k[3] += det(&na, &nb, &nc);
            }
            k
        })
        .collect();
    let mut k = [0.0; 4];
    for p in &partial {
        for i in 0..4 {
            k[i] += p[i] / 6.0;
        }
    }
    let fail = || FairingError::Degenerate {
        what: format!(
            "the enclosed volume went from {v0:e} to {:e}; no normal offset restores it",
            k[0]
        ),
    };
    // Newton from δ = 0 on V(δ) − v0; the linear term (the area, signed like the volume)
    // dominates for the small offsets a fairing step needs.
    let mut delta = 0.0;
    for _ in 0..50 {
        let f = ((k[3] * delta + k[2]) * delta + k[1]) * delta + k[0] - v0;
        let df = (3.0 * k[3] * delta + 2.0 * k[2]) * delta + k[1];
        let step = f / df;
        if !step.is_finite() {
            return Err(fail());
        }
        delta -= step;
        if step.abs() <= 1e-15 * (1.0 + delta.abs()) {
            break;
        }
    }
    let residual = ((k[3] * delta + k[2]) * delta + k[1]) * delta + k[0] - v0;
    if !(delta.is_finite() && residual.abs() <= 1e-10 * v0.abs()) {
        return Err(fail());
    }
    x.par_iter_mut().zip(&normals).for_each(|(p, n)| *p += delta * n);
    Ok(())
}

fn finite(name: &'static str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(FairingError::InvalidParameter { name, reason: format!("must be finite, got {v}") })
    }
}

pub(crate) fn to_mesh(mesh: &TriMesh, x: Vec<Vector3<f64>>) -> Result<TriMesh> {
    if let Some(vertex) = x.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        return Err(FairingError::NonFinitePosition { vertex });
    }
    Ok(mesh.with_positions(x.into_iter().map(Point3::from).collect())?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use meridian_mesh_core::shapes;

    #[test]
    fn centroid_rescaling_is_translation_invariant_and_keeps_volume() {
        let s = crate::noise::gaussian_noise(&shapes::icosphere(2).unwrap(), 0.01, 3).unwrap();
        let shift = Vector3::new(5.0, -2.0, 1.0);
        let moved = s.with_positions(s.positions().iter().map(|p| p + shift).collect()).unwrap();
        let p =
            LaplacianSmoothingParams { volume: VolumeRescale::AboutCentroid, ..Default::default() };
        let (a, b) =
            (laplacian_smoothing(&s, &p).unwrap(), laplacian_smoothing(&moved, &p).unwrap());
        for (x, y) in a.positions().iter().zip(b.positions()) {
            assert!((x + shift - y).norm() < 1e-12);
        }
        assert!((volume(&a) - volume(&s)).abs() < 1e-12 * volume(&s));
    }

    #[test]
    fn fixed_boundary_and_bad_parameters() {
        let s = shapes::icosphere(2).unwrap();
        let faces: Vec<[u32; 3]> = s.faces().iter().copied().filter(|t| !t.contains(&0)).collect();
        let open = TriMesh::new(s.positions().to_vec(), faces).unwrap();
        let p = TaubinParams { boundary: Boundary::Fixed, ..Default::default() };
        let out = taubin_smoothing(&open, &p).unwrap();
        let corners = Corners::new(&open);
        for v in 0..open.n_vertices() {
            if corners.boundary[v] {
                assert_eq!(out.positions()[v], open.positions()[v]);
            }
        }
        assert!(matches!(
            taubin_smoothing(&open, &TaubinParams { nu: f64::NAN, ..Default::default() }),
            Err(FairingError::InvalidParameter { .. })
        ));
        // Far beyond the stability limit: an error, not NaN.
        let wild = LaplacianSmoothingParams {
            lambda: 1e300,
            iterations: 50,
            volume: VolumeRescale::Off,
            allow_unstable: true,
            ..Default::default()
        };
        let noisy = crate::noise::gaussian_noise(&s, 0.01, 1).unwrap();
        assert!(laplacian_smoothing(&noisy, &wild).is_err());
    }

    #[test]
    fn unstable_explicit_steps_are_refused_unless_forced() {
        let noisy = crate::noise::gaussian_noise(&shapes::icosphere(2).unwrap(), 0.01, 1).unwrap();
        let v0 = volume(&noisy);
        // The issue's cases: λ = 2, 1e10, −1; ν = 1e10.
        for lambda in [2.0, 1e10, -1.0, 0.0] {
            let p = LaplacianSmoothingParams { lambda, ..Default::default() };
            let e = laplacian_smoothing(&noisy, &p).unwrap_err().to_string();
            assert!(e.contains("`lambda`") && e.contains("(0, 1]"), "{e}");
            let t = TaubinParams { lambda, ..Default::default() };
            assert!(taubin_smoothing(&noisy, &t).is_err());
        }
        let t = TaubinParams { nu: 1e10, ..Default::default() };
        let e = taubin_smoothing(&noisy, &t).unwrap_err().to_string();
        assert!(e.contains("`nu`") && e.contains("nu must lie in [0.000, 0.610]"), "{e}");
        assert!(taubin_smoothing(&noisy, &TaubinParams { nu: -0.6, ..t }).is_err());
        // Forced, λ = 2 explodes the mesh (what the check prevents).
        let forced = LaplacianSmoothingParams {
            lambda: 2.0,
            iterations: 30,
            volume: VolumeRescale::Off,
            allow_unstable: true,
            ..Default::default()
        };
        let out = laplacian_smoothing(&noisy, &forced).unwrap();
        assert!(volume(&out).abs() > 1e3 * v0, "{}", volume(&out));
        // A run far longer than needed stops once nothing moves, with progress on the way.
        let flat = shapes::grid(4, 4).unwrap();
        let mut calls = 0;
        let p = TaubinParams { iterations: 1_000_000_000, ..Default::default() };
        let out = taubin_smoothing_with(&flat, &p, |_| calls += 1).unwrap();
        assert!(out.positions().iter().all(|q| q.z == 0.0));
        assert!(calls < 1000, "{calls}");
        // The stable settings pass: trimesh's defaults, Taubin's λ = 0.5, ν = 0.53, and the
        // range's ends.
        for (lambda, nu) in [(0.5, 0.5), (0.5, 0.53), (1.0, 0.0), (0.3, 0.3)] {
            assert!(check_stable_taubin(lambda, nu).is_ok(), "{lambda} {nu}");
            assert!(pair_gain(lambda, nu) <= MAX_PAIR_GAIN);
        }
    }
}
