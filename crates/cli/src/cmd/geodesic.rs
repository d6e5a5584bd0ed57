//! `meridian geodesic`: geodesic distance from source vertices and points inside faces, one value
//! per vertex.

use std::path::PathBuf;

use meridian_geodesics::{
    ExactGeodesics, ExactParams, GeodesicsError, HeatParams, HeatSolver, HybridParams,
    HybridSolver, SurfacePoint, dijkstra_distance, fmm_distance,
};
use meridian_mesh_core::io::{self, values::Column};

use crate::colors::ColorArgs;
use crate::error::{CliError, CliResult};

/// Which distance to compute.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Method {
    /// The heat method (Crane et al. 2013): fast, smooth, approximate.
    Heat,
    /// Exact polyhedral distances (window propagation).
    Exact,
    /// Heat method on nearly flat patches, exact propagation along sharp creases.
    Hybrid,
    /// Shortest paths along edges.
    Dijkstra,
    /// Fast marching (Kimmel & Sethian 1998).
    Fmm,
}

/// Arguments of `meridian geodesic`.
#[derive(clap::Args)]
pub struct Args {
    /// The mesh file.
    pub mesh: PathBuf,
    /// Source vertices, comma-separated (0-based).
    #[arg(long, value_delimiter = ',', required_unless_present = "source_point")]
    pub source: Vec<u32>,
    /// A source point inside a face, `F:b0,b1,b2` (face index, barycentric coordinates of its
    /// three corners in face order, summing to 1); repeat for several. Heat, exact and hybrid.
    #[arg(long = "source-point", value_parser = parse_face_point)]
    pub source_point: Vec<SurfacePoint>,
    /// The method.
    #[arg(long, value_enum, default_value = "exact")]
    pub method: Method,
    /// Hybrid only: dihedral angle in degrees above which an edge with flat flanks is a crease
    /// (a barrier; default 20). Creases also need a network of 12 edges, or a chain of 3 edges
    /// of 60° or more; the number found is printed, with a warning when there is none.
    #[arg(long)]
    pub crease_angle: Option<f64>,
    /// Output file: `.txt`, `.csv`, `.npy`, `.ply` or `.glb` (coloured by distance).
    /// Unreachable vertices get `inf`.
    #[arg(long)]
    pub out: PathBuf,
    /// Colour range of a `.glb` output.
    #[command(flatten)]
    pub colors: ColorArgs,
    /// Print the summary (distance range, colour map) as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Parses `F:b0,b1,b2` into a face point (the ranges are checked against the mesh later).
pub fn parse_face_point(s: &str) -> Result<SurfacePoint, String> {
    let bad = || format!("`{s}`: expected FACE:b0,b1,b2, e.g. 12:0.2,0.3,0.5");
    let (face, bary) = s.split_once(':').ok_or_else(bad)?;
    let face: u32 = face.trim().parse().map_err(|_| bad())?;
    let b: Vec<f64> = bary
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad())?;
    let bary: [f64; 3] = b.try_into().map_err(|_| bad())?;
    Ok(SurfacePoint::Face { face, bary })
}

/// Runs the subcommand.
pub fn run(args: &Args) -> CliResult {
    if args.crease_angle.is_some() && !matches!(args.method, Method::Hybrid) {
        return Err(CliError::Usage(format!(
            "--crease-angle belongs to --method hybrid; it does nothing with --method {} (drop it or choose hybrid)",
            format!("{:?}", args.method).to_lowercase()
        )));
    }
    let range = args.colors.range()?;
    let mesh = io::read(&args.mesh)?;
    let in_file = |source: GeodesicsError| CliError::Geodesics { path: args.mesh.clone(), source };
    let sources: Vec<SurfacePoint> = args
        .source
        .iter()
        .map(|&v| SurfacePoint::Vertex(v))
        .chain(args.source_point.iter().copied())
        .collect();
    if !args.source_point.is_empty() && matches!(args.method, Method::Dijkstra | Method::Fmm) {
        return Err(in_file(GeodesicsError::InvalidParameter {
            name: "source-point",
            reason: "points inside faces need --method heat, exact or hybrid".into(),
        }));
    }
    let mut cuts = None;
    let d = match args.method {
        Method::Exact => ExactGeodesics::new(&mesh)
            .and_then(|ex| {
                ex.propagate(&sources, &ExactParams { distances_only: true, ..Default::default() })
            })
            .map_err(in_file)?
            .into_distances(),
        Method::Dijkstra => dijkstra_distance(&mesh, &args.source).map_err(in_file)?,
        Method::Fmm => fmm_distance(&mesh, &args.source).map_err(in_file)?,
        Method::Heat => HeatSolver::new(&mesh, &HeatParams::default())
            .and_then(|s| s.distance(&sources))
            .map_err(in_file)?,
        Method::Hybrid => {
            let mut params = HybridParams::default();
            if let Some(angle) = args.crease_angle {
                params.crease.angle = angle;
            }
            let solver = HybridSolver::new(&mesh, &params).map_err(in_file)?;
            let c = Cuts {
                barrier_edges: solver.barriers().len(),
                patches: solver.patches().patches.len(),
                band_fraction: solver.band_fraction(),
            };
            if c.barrier_edges == 0 {
                crate::output::warn(
                    &args.mesh,
                    &format!(
                        "no crease found (dihedral above {}° with flat flanks): the hybrid is \
                         the heat method here; lower --crease-angle, or use --method exact",
                        params.crease.angle
                    ),
                );
            }
            cuts = Some(c);
            solver.distance(&sources).map_err(in_file)?
        }
    };
    let baked = io::values::write_values_range(
        &args.out,
        &[Column { name: "distance", values: &d }],
        Some(&mesh),
        range,
    )?;
    let colour = baked.as_ref().map(|b| crate::colors::describe("distance", range, b));
    if args.json {
        let json = serde_json::json!({
            "mesh": args.mesh,
            "method": format!("{:?}", args.method).to_lowercase(),
            "out": args.out,
            "distance": crate::report::value_stats(&d),
            "colormap": colour.map(|c| c.1),
            "barrier_edges": cuts.map(|c| c.barrier_edges),
            "patches": cuts.map(|c| c.patches),
            "band_fraction": cuts.map(|c| c.band_fraction),
        });
        println!("{}", serde_json::to_string_pretty(&json).map_err(CliError::json)?);
    } else {
        let st = crate::report::value_stats(&d);
        println!(
            "{}: {} distances (max {}, {} unreachable); wrote {}",
            args.mesh.display(),
            d.len(),
            st["max"],
            st["non_finite"],
            args.out.display()
        );
        if let Some(c) = cuts {
            let plural = |n: usize, one: &str, many: &str| {
                format!("{n} {}", if n == 1 { one } else { many })
            };
            println!(
                "hybrid: {}, {}, exact band over {:.1}% of the faces",
                plural(c.barrier_edges, "barrier edge", "barrier edges"),
                plural(c.patches, "patch", "patches"),
                100.0 * c.band_fraction
            );
        }
        if let Some((line, _)) = colour {
            println!("{line}");
        }
    }
    Ok(())
}

/// What the hybrid cut along, for the summary.
#[derive(Clone, Copy)]
struct Cuts {
    barrier_edges: usize,
    patches: usize,
    band_fraction: f64,
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn hybrid_writes_one_distance_per_vertex() {
        let dir = std::env::temp_dir().join(format!("meridian-geodesic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let cube = meridian_mesh_core::subdivide::midpoint_n(
            &meridian_mesh_core::shapes::cube().unwrap(),
            2,
        )
        .unwrap();
        let mesh_path = dir.join("cube.off");
        io::write(&mesh_path, &cube).unwrap();
        let out = dir.join("d.txt");
        let mut args = Args {
            mesh: mesh_path,
            source: vec![0],
            source_point: vec![],
            method: Method::Hybrid,
            crease_angle: Some(30.0),
            out: out.clone(),
            colors: Default::default(),
            json: false,
        };
        run(&args).unwrap();
        let text = std::fs::read_to_string(&out).unwrap();
        let values: Vec<f64> = text
            .lines()
            .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
            .map(|l| l.trim().parse().unwrap())
            .collect();
        assert_eq!(values.len(), cube.n_vertices());
        assert_eq!(values[0], 0.0);
        assert!(values.iter().all(|v| v.is_finite() && *v >= 0.0));
        args.crease_angle = Some(200.0);
        assert!(matches!(run(&args), Err(CliError::Geodesics { .. })));
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn face_points_parse_and_bad_ones_are_rejected() {
        assert_eq!(
            parse_face_point("12:0.2,0.3,0.5"),
            Ok(SurfacePoint::Face { face: 12, bary: [0.2, 0.3, 0.5] })
        );
        for bad in ["12", "x:0.2,0.3,0.5", "1:0.5,0.5", "1:a,b,c", "1:0.1,0.2,0.3,0.4"] {
            assert!(parse_face_point(bad).is_err(), "{bad}");
        }
    }

    fn run_on_sphere(method: Method, points: Vec<SurfacePoint>) -> CliResult<Vec<f64>> {
        let dir = std::env::temp_dir().join(format!("meridian-geodesic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).map_err(CliError::io(&dir))?;
        let mesh = dir.join(format!("ico-{method:?}.obj"));
        io::write(&mesh, &meridian_mesh_core::shapes::icosphere(2)?)?;
        let out = dir.join(format!("d-{method:?}.txt"));
        run(&Args {
            mesh,
            source: vec![],
            source_point: points,
            method,
            crease_angle: matches!(method, Method::Hybrid).then_some(30.0),
            out: out.clone(),
            colors: Default::default(),
            json: false,
        })?;
        let text = std::fs::read_to_string(&out).map_err(CliError::io(&out))?;
        Ok(text.lines().filter_map(|l| l.trim().parse::<f64>().ok()).collect())
    }

    #[test]
    fn a_face_point_source_gives_the_distances_to_that_point() -> CliResult {
        let sphere = meridian_mesh_core::shapes::icosphere(2)?;
        let [a, b, c] = sphere.faces()[7];
        let bary = [0.2, 0.3, 0.5];
        let p = SurfacePoint::Face { face: 7, bary };
        let exact = run_on_sphere(Method::Exact, vec![p])?;
        assert_eq!(exact.len(), sphere.n_vertices());
        // The corners are reached straight across the face.
        let x = p.position(&sphere);
        for v in [a, b, c] {
            let straight = (sphere.positions()[v as usize] - x).norm();
            assert!((exact[v as usize] - straight).abs() < 1e-12, "corner {v}");
        }
        let heat = run_on_sphere(Method::Heat, vec![p])?;
        let far = exact.iter().cloned().fold(0.0, f64::max);
        let worst = heat.iter().zip(&exact).map(|(h, e)| (h - e).abs()).fold(0.0, f64::max) / far;
        assert!(worst < 0.1, "heat vs exact {worst}");
        assert!(matches!(
            run_on_sphere(Method::Fmm, vec![p]),
            Err(CliError::Geodesics { source: GeodesicsError::InvalidParameter { .. }, .. })
        ));
        let outside = SurfacePoint::Face { face: 100_000, bary };
        assert!(run_on_sphere(Method::Exact, vec![outside]).is_err());
        Ok(())
    }
}
