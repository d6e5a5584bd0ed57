//! The accuracy table of the approximate geodesic methods: mean and max relative error of each
//! method against Meridian's exact distances (window propagation, itself validated against
//! pygeodesic and libigl to 1e-9 in `geodesics.rs`), from one source vertex per mesh.
//!
//! Printed by `cargo xtask validate --area geodesics` (a section after the report) and on its own
//! by `cargo xtask geodesic-errors [--mesh M]`, which needs no reference dumps.
//!
//! Errors, over the vertices reached by the exact method other than the source (`e_v > 0`):
//! `mean rel` = mean of `|d_v − e_v| / e_v`, `max rel` = the largest of them (dominated by the
//! few vertices next to the source, where an absolute error of a fraction of an edge is a large
//! fraction of the distance), and `max/diam` = `max |d_v − e_v| / max e_v`.

use anyhow::Result;
use meridian_geodesics::{
    HeatParams, HeatSolver, HybridParams, HybridSolver, SurfacePoint, dijkstra_distance,
    fmm_distance,
};
use meridian_mesh_core::TriMesh;

/// The methods of the table, in column order.
///
/// HOOK for the crease-aware hybrid: add `"hybrid"` here and an arm in [`method_distances`].
pub const METHODS: &[&str] = &["heat", "hybrid", "fmm", "dijkstra"];

/// Distances from `source` by the method `name` (one of [`METHODS`]), default settings;
/// `Ok(None)` for a name this table does not know (yet).
///
/// # Errors
/// The method's own error on this mesh.
pub fn method_distances(name: &str, mesh: &TriMesh, source: u32) -> Result<Option<Vec<f64>>> {
    Ok(Some(match name {
        "heat" => HeatSolver::new(mesh, &HeatParams::default())?
            .distance(&[SurfacePoint::Vertex(source)])?,
        "hybrid" => HybridSolver::new(mesh, &HybridParams::default())?
            .distance(&[SurfacePoint::Vertex(source)])?,
        "fmm" => fmm_distance(mesh, &[source])?,
        "dijkstra" => dijkstra_distance(mesh, &[source])?,
        _ => return Ok(None),
    }))
}

/// Errors of one method on one mesh (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Errors {
    /// Mean of the per-vertex relative errors.
    pub mean_rel: f64,
    /// Largest per-vertex relative error.
    pub max_rel: f64,
    /// Largest absolute error over the largest exact distance.
    pub max_over_diam: f64,
}

/// Errors of `approx` against `exact`; vertices unreachable for the exact method or at distance
/// zero are left out, a vertex the exact method reaches and `approx` does not counts as infinite.
pub fn errors(approx: &[f64], exact: &[f64]) -> Errors {
    let (mut sum, mut cnt, mut max_rel, mut max_abs, mut diam) =
        (0.0, 0usize, 0.0f64, 0.0f64, 0.0f64);
    for (&d, &e) in approx.iter().zip(exact) {
        if !(e.is_finite() && e > 0.0) {
            continue;
        }
        let err = if d.is_finite() { (d - e).abs() } else { f64::INFINITY };
        sum += err / e;
        cnt += 1;
        max_rel = max_rel.max(err / e);
        max_abs = max_abs.max(err);
        diam = diam.max(e);
    }
    if cnt == 0 {
        return Errors { mean_rel: 0.0, max_rel: 0.0, max_over_diam: 0.0 };
    }
    Errors { mean_rel: sum / cnt as f64, max_rel, max_over_diam: max_abs / diam }
}

/// The table's header lines (markdown).
pub fn header() -> String {
    let mut h = String::from("| mesh | V | F |");
    let mut rule = String::from("|---|---:|---:|");
    for m in METHODS {
        h.push_str(&format!(" {m} mean rel | {m} max rel | {m} max/diam |"));
        rule.push_str("---:|---:|---:|");
    }
    format!("{h}\n{rule}\n")
}

/// One table line: every method of [`METHODS`] on `mesh` against `exact` (distances from
/// `source`); a method that fails or is unknown shows its reason in its cells.
pub fn line(name: &str, mesh: &TriMesh, source: u32, exact: &[f64]) -> String {
    let mut s = format!("| {name} | {} | {} |", mesh.n_vertices(), mesh.n_faces());
    for m in METHODS {
        match method_distances(m, mesh, source) {
            Ok(Some(d)) => {
                let e = errors(&d, exact);
                s.push_str(&format!(
                    " {:.2e} | {:.2e} | {:.2e} |",
                    e.mean_rel, e.max_rel, e.max_over_diam
                ));
            }
            Ok(None) => s.push_str(" n/a | n/a | n/a |"),
            Err(e) => {
                let why: String = format!("{e:#}").chars().take(40).collect();
                s.push_str(&format!(" error: {why} | | |"));
            }
        }
    }
    s.push('\n');
    s
}

/// Options of `cargo xtask geodesic-errors`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Only meshes whose name contains one of these strings (default: every input mesh).
    #[arg(long = "mesh")]
    pub meshes: Vec<String>,
}

/// Prints the table for the input meshes (procedural and dev), computing the exact distances
/// here: needs no reference dumps. Meshes the exact method rejects are listed with the reason.
///
/// # Errors
/// When the input list cannot be read.
pub fn run(args: &Args) -> Result<()> {
    let mut out = header();
    for input in crate::inputs::all()? {
        if !args.meshes.is_empty() && !args.meshes.iter().any(|m| input.name.contains(m.as_str())) {
            continue;
        }
        let mesh = match crate::inputs::load(&input) {
            Ok(m) => m,
            Err(e) => {
                eprintln!("skipping {}: {e:#}", input.name);
                continue;
            }
        };
        let source = super::geodesics::source_vertex(&mesh);
        let exact = meridian_geodesics::ExactGeodesics::new(&mesh).and_then(|ex| {
            ex.propagate(
                &[SurfacePoint::Vertex(source)],
                &meridian_geodesics::ExactParams::default(),
            )
        });
        match exact {
            Ok(f) => out.push_str(&line(&input.name, &mesh, source, f.distances())),
            Err(e) => out.push_str(&format!("| {} | exact: {e} |\n", input.name)),
        }
        eprint!("."); // progress: the exact method takes seconds on the largest meshes
    }
    eprintln!();
    print!("{out}");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_skip_the_source_and_unreached_vertices() {
        let exact = [0.0, 1.0, 2.0, f64::INFINITY];
        let approx = [0.1, 1.1, 2.0, 5.0];
        let e = errors(&approx, &exact);
        assert!((e.mean_rel - 0.05).abs() < 1e-12);
        assert!((e.max_rel - 0.1).abs() < 1e-12);
        assert!((e.max_over_diam - 0.05).abs() < 1e-12);
        let missed = errors(&[0.0, f64::INFINITY, 2.0], &exact[..3]);
        assert!(missed.max_rel.is_infinite());
    }

    #[test]
    fn every_listed_method_is_known_and_close_to_exact_on_a_sphere() -> Result<()> {
        let mesh = meridian_mesh_core::shapes::icosphere(2)?;
        let exact = meridian_geodesics::exact_distance(&mesh, &[0])?;
        for m in METHODS {
            let d = method_distances(m, &mesh, 0)?.expect("listed methods are known");
            // Dijkstra, the crudest, is within 15% of the diameter on this 320-face sphere.
            assert!(errors(&d, &exact).max_over_diam < 0.15, "{m}");
        }
        assert!(method_distances("no-such-method", &mesh, 0)?.is_none());
        let l = line("ico2", &mesh, 0, &exact);
        assert_eq!(
            l.matches('|').count(),
            header().lines().next().unwrap_or("").matches('|').count()
        );
        Ok(())
    }
}
