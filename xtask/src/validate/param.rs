//! Parameterization: harmonic and Tutte maps onto the unit circle and LSCM with two pins,
//! against libigl (`xtask/py/refs_param.py`), plus flipped-triangle counts and the distortion of
//! libigl's maps measured with Meridian's measures next to ours.
//!
//! Fixed-boundary maps are compared up to an orthogonal map of the plane: libigl's loop may start
//! at another vertex (a rotation of the circle) or run the other way (a reflection). The
//! orthogonal matrix is the 2 × 2 Procrustes fit (polar factor of `oursᵀ · theirs`); it cannot
//! absorb a scale, a translation or any non-rigid error.

use anyhow::{Result, bail};
use meridian_parameterization::{
    BoundaryShape, DistortionSummary, Weights, fixed_boundary, flattening_loops, lscm_with_pins,
    summarize,
};

use super::compare::{self, Outcome};
use super::reference::Quantity;
use super::{Ctx, MeshCase, Status, Tol};

/// UVs (unit circle, or pins one apart): absolute.
const UV: Tol = Tol::abs(1e-8);
/// Distortion summaries of two maps equal to 1e-8: means and global stretch (absolute for the
/// near-zero angle error of conformal maps of flat meshes).
const DISTORTION: Tol = Tol { abs: 1e-9, rel: 1e-6 };
/// A UV face whose area is at most this fraction of the largest is collapsed: its distortion is
/// noise on both sides.
const COLLAPSED: f64 = 1e-12;

/// Compares the parameterization quantities on one mesh.
pub fn validate(ctx: &mut Ctx, case: &MeshCase) -> Result<()> {
    let m = &case.mesh;
    let loops = flattening_loops(m);
    ctx.compare_count("param_accepted", case, i64::from(loops.is_ok()));
    if !case.refs.quantities.contains_key("harmonic_uv") {
        return Ok(());
    }
    let loops = loops?;
    boundary_loop(ctx, case, &loops[0])?;
    for (name, w) in [("harmonic", Weights::Cotangent), ("tutte", Weights::Uniform)] {
        let ours = fixed_boundary(m, w, &BoundaryShape::Circle)?;
        let theirs = uv_rows(case, &format!("{name}_uv"))?;
        let aligned = procrustes(&ours, &theirs);
        ctx.compare_per_element(&format!("{name}_uv"), case, &aligned[..], UV);
        distortion(ctx, case, name, &ours, &theirs)?;
    }
    let ours_tutte = fixed_boundary(m, Weights::Uniform, &BoundaryShape::Circle)?;
    ctx.compare_count("tutte_flipped", case, summarize(m, &ours_tutte)?.flipped as i64);
    let mvc = fixed_boundary(m, Weights::MeanValue, &BoundaryShape::Circle)?;
    ctx.compare_count("mvc_flipped", case, summarize(m, &mvc)?.flipped as i64);

    let pins = ctx.small_array(case, "lscm_pins")?;
    let puv = ctx.small_array(case, "lscm_pin_uv")?;
    if puv.len() != 2 * pins.len() {
        bail!("lscm_pin_uv has {} values for {} pins", puv.len(), pins.len());
    }
    let pins: Vec<(u32, [f64; 2])> =
        pins.iter().enumerate().map(|(k, &v)| (v as u32, [puv[2 * k], puv[2 * k + 1]])).collect();
    let ours = lscm_with_pins(m, &pins)?;
    ctx.compare_per_element("lscm_uv", case, &ours[..], UV);
    let theirs = uv_rows(case, "lscm_uv")?;
    distortion(ctx, case, "lscm", &ours, &theirs)?;
    Ok(())
}

/// A reference UV array stored whole.
fn uv_rows(case: &MeshCase, name: &str) -> Result<Vec<[f64; 2]>> {
    let Some(Quantity::PerElement { n, width: 2, file, index_file: None, .. }) =
        case.refs.quantities.get(name)
    else {
        bail!("{name}: expected a full n × 2 reference");
    };
    let a = case.refs.array(file)?;
    if a.data.len() != 2 * n {
        bail!("{name}: {} values for {n} rows", a.data.len());
    }
    Ok(a.data.chunks_exact(2).map(|c| [c[0], c[1]]).collect())
}

/// Our loop, started at libigl's first vertex and run in its direction, against libigl's loop.
fn boundary_loop(ctx: &mut Ctx, case: &MeshCase, ours: &[u32]) -> Result<()> {
    let theirs = ctx.small_array(case, "param_boundary_loop")?;
    let mut v: Vec<f64> = ours.iter().map(|&x| f64::from(x)).collect();
    if let Some(s) = v.iter().position(|&x| Some(&x) == theirs.first()) {
        v.rotate_left(s);
        if v.len() > 2 && theirs.len() > 1 && v[1] != theirs[1] {
            v[1..].reverse();
        }
    }
    ctx.compare_array("param_boundary_loop", case, &v, Tol::exact());
    Ok(())
}

/// `ours · R` with `R` the orthogonal 2 × 2 matrix closest to `oursᵀ · theirs`.
fn procrustes(ours: &[[f64; 2]], theirs: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut c = [[0.0; 2]; 2];
    for (a, b) in ours.iter().zip(theirs) {
        for i in 0..2 {
            for j in 0..2 {
                c[i][j] += a[i] * b[j];
            }
        }
    }
    // Polar factor of a 2 × 2 matrix: the nearer of the rotation and the reflection fits.
    let rot = {
        let (p, q) = (c[0][0] + c[1][1], c[0][1] - c[1][0]);
        let h = p.hypot(q);
        [[p / h, q / h], [-q / h, p / h]]
    };
    let refl = {
        let (p, q) = (c[0][0] - c[1][1], c[0][1] + c[1][0]);
        let h = p.hypot(q);
        [[p / h, q / h], [q / h, -p / h]]
    };
    let trace = |r: &[[f64; 2]; 2]| {
        (0..2)
            .flat_map(|i| (0..2).map(move |j| (i, j)))
            .map(|(i, j)| r[i][j] * c[i][j])
            .sum::<f64>()
    };
    let r = if trace(&rot) >= trace(&refl) { rot } else { refl };
    ours.iter()
        .map(|a| [a[0] * r[0][0] + a[1] * r[1][0], a[0] * r[0][1] + a[1] * r[1][1]])
        .collect()
}

/// libigl's UVs with their majority orientation made counter-clockwise, as a flip count of a
/// map must not depend on the direction its circle runs.
fn oriented(case: &MeshCase, uv: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let signed: f64 = case
        .mesh
        .faces()
        .iter()
        .map(|t| {
            let (a, b, c) = (uv[t[0] as usize], uv[t[1] as usize], uv[t[2] as usize]);
            (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        })
        .sum();
    if signed < 0.0 { uv.iter().map(|q| [q[0], -q[1]]).collect() } else { uv.to_vec() }
}

/// One figure of a distortion summary.
type Measure = fn(&DistortionSummary) -> f64;

/// Faces whose UV area is at most [`COLLAPSED`] times the largest.
fn collapsed(case: &MeshCase, uv: &[[f64; 2]]) -> usize {
    let a: Vec<f64> = case
        .mesh
        .faces()
        .iter()
        .map(|t| {
            let (a, b, c) = (uv[t[0] as usize], uv[t[1] as usize], uv[t[2] as usize]);
            ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])).abs()
        })
        .collect();
    let top = a.iter().fold(0.0f64, |m, &x| m.max(x));
    a.iter().filter(|&&x| x <= COLLAPSED * top).count()
}

/// Rows `<method>_distortion_<measure>`: Meridian's measures on our map against the same
/// measures on libigl's map; the note gives both values.
fn distortion(
    ctx: &mut Ctx,
    case: &MeshCase,
    method: &str,
    ours: &[[f64; 2]],
    theirs: &[[f64; 2]],
) -> Result<()> {
    let theirs = oriented(case, theirs);
    let collapsed = collapsed(case, ours).max(collapsed(case, &theirs));
    if collapsed > 0 {
        let note = format!("the map collapses {collapsed} face(s): distortion not compared");
        ctx.note(&case.name, &format!("{method}_distortion"), Status::Unchecked, &note);
        return Ok(());
    }
    let a = summarize(&case.mesh, ours)?;
    let b = summarize(&case.mesh, &theirs)?;
    let pick: [(&str, Measure); 5] = [
        ("angle_mean", |s| s.angle_mean),
        ("area_mean", |s| s.area_mean),
        ("stretch_l2", |s| s.stretch_l2),
        ("angle_max", |s| s.angle_max),
        ("flipped", |s| s.flipped as f64),
    ];
    for (measure, f) in pick {
        let (x, y) = (f(&a), f(&b));
        let o: Outcome = compare::scalar(x, y);
        // Maxima sit on slivers, where 1e-8 in UV is a large relative change: looser.
        let tol = match measure {
            "flipped" => Tol::exact(),
            "angle_max" => Tol { abs: 1e-9, rel: 1e-3 },
            _ => DISTORTION,
        };
        ctx.derived(
            case,
            &format!("{method}_distortion_{measure}"),
            o,
            tol,
            &format!("ours {x:.6e}, libigl {y:.6e}"),
        );
    }
    Ok(())
}
