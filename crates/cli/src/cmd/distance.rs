//! `meridian distance SHAPE --points POINTS --out FILE [--unsigned] [--json]`: closest points
//! and distances from the query POINTS (any point file, or a mesh file's vertices) to SHAPE.
//! `--points` is the flag every command takes for point inputs; the older positional
//! `distance SHAPE POINTS` still works.
//!
//! When SHAPE is a mesh, one row per query: `face cx cy cz distance` (closest face, closest
//! point, distance). The distance is signed (negative inside, libigl's convention): by
//! angle-weighted pseudo-normals when the mesh is closed, by the generalized winding number
//! (inside where it exceeds ½) when it is open, as libigl's `signed_distance`; unsigned with
//! `--unsigned`.
//!
//! When SHAPE is a point cloud (a point file, or a mesh file without faces), one row per query:
//! `point cx cy cz distance` (the nearest point's index and position, the distance to it). When
//! the cloud's file carries normals the distance is signed by the nearest point's normal,
//! negative where `(q − p)·n < 0` (behind the surface the oriented points describe; reliable near
//! a densely sampled surface, not far from it); unsigned without normals or with `--unsigned`.

use std::path::PathBuf;

use meridian_inside_outside::{InsideOutsideError, SignRule, signed_distances};
use meridian_mesh_core::io::points::read_points;
use meridian_mesh_core::io::values::{Column, write_values};
use meridian_mesh_core::nalgebra::Point3;
use meridian_mesh_core::spatial::MeshBvh;
use meridian_mesh_core::{MeshError, PointCloud, TriMesh};

use crate::error::{CliError, CliResult};
use crate::input::{Shape, read_shape};

/// Arguments of `meridian distance`.
#[derive(clap::Args)]
pub struct Args {
    /// The mesh (.obj, .ply, .off, .stl, .glb) or point cloud (.ply, .obj, .xyz, .pts, .txt,
    /// .csv, .npy) to measure to.
    pub mesh: PathBuf,
    /// Query points (the older positional form of `--points`).
    #[arg(value_name = "POINTS", conflicts_with = "points")]
    pub points_positional: Option<PathBuf>,
    /// Query points (.ply, .obj, .xyz, .pts, .txt, .csv, .npy, or a mesh file's vertices).
    #[arg(long)]
    pub points: Option<PathBuf>,
    /// Output file (.txt, .csv or .npy), rows `face cx cy cz distance` (`point …` for a cloud).
    #[arg(long)]
    pub out: PathBuf,
    /// Unsigned distances even for a closed mesh or a cloud with normals.
    #[arg(long)]
    pub unsigned: bool,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Per-query results: the index of the closest element, the closest point, the distance.
struct Rows {
    element: &'static str,
    index: Vec<f64>,
    closest: Vec<[f64; 3]>,
    distance: Vec<f64>,
    kind: &'static str,
}

/// Runs the command.
pub fn run(args: &Args) -> CliResult {
    let points = args.points.as_ref().or(args.points_positional.as_ref()).ok_or_else(|| {
        CliError::Usage("distance: give the query points (`--points FILE`)".into())
    })?;
    let shape = read_shape(&args.mesh)?;
    let queries = read_points(points)?;
    let in_points = |e: MeshError| CliError::algorithm(points)(e);
    let rows = match shape {
        Shape::Mesh(mesh) => {
            // Signs follow the faces: misoriented faces are turned back first (with a warning).
            let mesh = if args.unsigned {
                mesh
            } else {
                crate::orient::outward(mesh, &args.mesh, "signed distances")?
            };
            to_mesh(&mesh, queries.positions(), args.unsigned)
                .map_err(|e| CliError::algorithm(points)(e))?
        }
        Shape::Cloud(cloud) => {
            to_cloud(&cloud, queries.positions(), args.unsigned).map_err(in_points)?
        }
    };
    let coord = |k: usize| rows.closest.iter().map(|c| c[k]).collect::<Vec<f64>>();
    let (cx, cy, cz) = (coord(0), coord(1), coord(2));
    let columns = [
        Column { name: rows.element, values: &rows.index },
        Column { name: "cx", values: &cx },
        Column { name: "cy", values: &cy },
        Column { name: "cz", values: &cz },
        Column { name: "distance", values: &rows.distance },
    ];
    write_values(&args.out, &columns, None)?;
    if args.json {
        let json = serde_json::json!({
            "shape": args.mesh,
            "points": points,
            "out": args.out,
            "kind": rows.kind,
            "distance": crate::report::value_stats(&rows.distance),
        });
        println!("{}", serde_json::to_string_pretty(&json).map_err(CliError::json)?);
    } else {
        println!("{} {} distances written to {}", queries.len(), rows.kind, args.out.display());
    }
    Ok(())
}

fn to_mesh(
    mesh: &TriMesh,
    queries: &[Point3<f64>],
    unsigned: bool,
) -> Result<Rows, InsideOutsideError> {
    let (closest, distance, kind) = if unsigned {
        let c = MeshBvh::new(mesh).closest_points(queries, None)?;
        // No limit: every query has a closest point.
        let c: Vec<_> = c.into_iter().flatten().collect();
        let d: Vec<f64> = c.iter().map(|c| c.distance_squared.sqrt()).collect();
        (c, d, "unsigned")
    } else {
        // The spatial layer's one sign rule: pseudo-normals on a closed mesh, the generalized
        // winding number on an open one (as libigl's signed_distance).
        let (r, rule) = signed_distances(mesh, queries)?;
        let kind = match rule {
            SignRule::PseudoNormal => "signed",
            SignRule::WindingNumber => "signed (by the winding number: the mesh is not closed)",
        };
        (r.iter().map(|s| s.closest).collect(), r.iter().map(|s| s.distance).collect(), kind)
    };
    Ok(Rows {
        element: "face",
        index: closest.iter().map(|c| f64::from(c.face)).collect(),
        closest: closest.iter().map(|c| c.point.coords.into()).collect(),
        distance,
        kind,
    })
}

fn to_cloud(
    cloud: &PointCloud,
    queries: &[Point3<f64>],
    unsigned: bool,
) -> Result<Rows, MeshError> {
    let nearest = cloud.kd_tree()?.k_nearest_lists(queries, 1)?;
    let normals = if unsigned { None } else { cloud.normals() };
    let mut rows = Rows {
        element: "point",
        index: Vec::with_capacity(queries.len()),
        closest: Vec::with_capacity(queries.len()),
        distance: Vec::with_capacity(queries.len()),
        kind: match (normals.is_some(), unsigned) {
            (true, _) => "signed (by the nearest point's normal)",
            (false, true) => "unsigned",
            (false, false) => "unsigned (the cloud has no normals)",
        },
    };
    for (q, nn) in queries.iter().zip(&nearest) {
        // A non-empty cloud always has a nearest point.
        let Some(n) = nn.first() else { continue };
        let i = n.index as usize;
        let p = cloud.positions()[i];
        let d = n.distance_squared.sqrt();
        let behind = normals.is_some_and(|normals| (q - p).dot(&normals[i]) < 0.0);
        rows.index.push(f64::from(n.index));
        rows.closest.push(p.coords.into());
        rows.distance.push(if behind { -d } else { d });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use meridian_mesh_core::io::points::write_points;
    use std::path::Path;

    #[test]
    fn distances_to_a_cloud_are_signed_by_its_normals() {
        let dir = crate::input::test_dir("distance-pc");
        let s = meridian_mesh_core::shapes::icosphere(2).unwrap();
        let n: Vec<_> = s.positions().iter().map(|p| p.coords).collect();
        let cloud = PointCloud::new(s.positions().to_vec()).unwrap().with_normals(n).unwrap();
        let target = dir.join("sphere.obj");
        write_points(&target, &cloud).unwrap();
        let queries = dir.join("q.xyz");
        let v0 = s.positions()[0].coords;
        std::fs::write(
            &queries,
            format!(
                "{} {} {}\n{} {} {}\n",
                v0.x * 0.5,
                v0.y * 0.5,
                v0.z * 0.5,
                v0.x * 2.0,
                v0.y * 2.0,
                v0.z * 2.0
            ),
        )
        .unwrap();
        let out = dir.join("d.csv");
        let mut args = Args {
            mesh: target,
            points_positional: None,
            points: Some(queries),
            out: out.clone(),
            unsigned: false,
            json: false,
        };
        let read = |out: &Path| -> Vec<Vec<f64>> {
            std::fs::read_to_string(out)
                .unwrap()
                .lines()
                .filter(|l| !l.starts_with('#'))
                .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
                .collect()
        };
        run(&args).unwrap();
        let rows = read(&out);
        // Nearest point 0 at half and twice its radius: −0.5 inside, +1 outside.
        assert_eq!(rows[0][0], 0.0);
        assert!((rows[0][4] + 0.5).abs() < 1e-12 && (rows[1][4] - 1.0).abs() < 1e-12, "{rows:?}");
        args.unsigned = true;
        run(&args).unwrap();
        assert!((read(&out)[0][4] - 0.5).abs() < 1e-12);
        std::fs::remove_dir_all(&dir).ok();
    }
}
