//! `meridian transform SHAPE (--matrix T.json | [--scale S] [--rotate X,Y,Z] [--translate X,Y,Z])
//! --out OUT [--json]`: applies an affine map to a mesh or a point cloud.
//!
//! `--matrix` reads a 4 × 4 matrix file (JSON rows, or the `--json` output of `meridian
//! register`, so a registration can be applied to another file). Otherwise the map is
//! `translate · rotate · scale`: `--scale` one factor or three (`SX,SY,SZ`), `--rotate` angles in
//! degrees about the fixed x, then y, then z axes, `--translate` an offset. A mesh keeps its UVs
//! (with their seams) and colours; a map that mirrors (negative determinant) reverses every
//! face so normals stay outward. Normals are recomputed from the moved surface (mesh) or mapped
//! by the inverse transpose (point cloud). A singular map is refused.

use std::path::PathBuf;

use meridian_mesh_core::nalgebra::{Matrix3, Matrix4, Point3};
use meridian_mesh_core::seamed::{CornerAttribute, SeamedMesh};
use meridian_mesh_core::{PointCloud, TriMesh, VertexAttributes};

use crate::error::{CliError, CliResult};
use crate::input::{SeamedShape, read_seamed_shape};
use crate::matrix::{compose, numbers, read_matrix, rows};

/// Arguments of `meridian transform`.
#[derive(clap::Args)]
pub struct Args {
    /// The mesh or point cloud to move.
    pub input: PathBuf,
    /// A 4 × 4 matrix file (row-major JSON, or a `register --json` output).
    #[arg(long, value_name = "T.json", conflicts_with_all = ["scale", "rotate", "translate"])]
    pub matrix: Option<PathBuf>,
    /// Scale: one factor, or `SX,SY,SZ`.
    #[arg(long, allow_hyphen_values = true)]
    pub scale: Option<String>,
    /// Rotation angles in degrees about the fixed x, y, z axes, applied in that order: `X,Y,Z`.
    #[arg(long, allow_hyphen_values = true)]
    pub rotate: Option<String>,
    /// Translation `X,Y,Z`.
    #[arg(long, allow_hyphen_values = true)]
    pub translate: Option<String>,
    /// Output file (mesh or point format, by extension).
    #[arg(long)]
    pub out: PathBuf,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// The map the flags describe.
fn matrix(args: &Args) -> CliResult<Matrix4<f64>> {
    if let Some(p) = &args.matrix {
        return read_matrix(p);
    }
    if args.scale.is_none() && args.rotate.is_none() && args.translate.is_none() {
        return Err(CliError::Usage(
            "transform: give --matrix T.json, or at least one of --scale, --rotate, --translate"
                .into(),
        ));
    }
    let scale = match args.scale.as_deref() {
        None => [1.0; 3],
        Some(s) if !s.contains(',') => [numbers::<1>("--scale", s)?[0]; 3],
        Some(s) => numbers::<3>("--scale", s)?,
    };
    let rotate = args.rotate.as_deref().map_or(Ok([0.0; 3]), |s| numbers::<3>("--rotate", s))?;
    let translate =
        args.translate.as_deref().map_or(Ok([0.0; 3]), |s| numbers::<3>("--translate", s))?;
    Ok(compose(scale, rotate, translate))
}

/// Runs `meridian transform`.
pub fn run(args: &Args) -> CliResult {
    let m = matrix(args)?;
    let linear: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into_owned();
    let det = linear.determinant();
    let Some(inverse) = linear.try_inverse().filter(|_| det.abs() > 1e-12 * linear.norm().powi(3))
    else {
        return Err(CliError::Usage(format!(
            "transform: the map is singular (determinant {det:e}); it would flatten the shape"
        )));
    };
    let apply = |p: &Point3<f64>| m.transform_point(p);
    let count = match read_seamed_shape(&args.input)? {
        SeamedShape::Mesh(mesh) => {
            let moved = mesh.with_positions(mesh.mesh().positions().iter().map(apply).collect())?;
            let moved = if det < 0.0 { reversed(&moved)? } else { moved };
            crate::output::write_seamed(&args.out, &moved)?;
            moved.mesh().n_vertices()
        }
        SeamedShape::Cloud(cloud) => {
            let mut out = PointCloud::new(cloud.positions().iter().map(apply).collect())?;
            if let Some(n) = cloud.normals() {
                let nt = inverse.transpose();
                out = out.with_normals(n.iter().map(|v| (nt * v).normalize()).collect())?;
            }
            if let Some(c) = cloud.colors() {
                out = out.with_colors(c.to_vec())?;
            }
            meridian_mesh_core::io::points::write_points(&args.out, &out)?;
            out.len()
        }
    };
    if args.json {
        let json = serde_json::json!({
            "input": args.input,
            "out": args.out,
            "vertices": count,
            "transform": rows(&m),
            "determinant": det,
        });
        println!("{}", serde_json::to_string_pretty(&json).map_err(CliError::json)?);
    } else {
        println!(
            "{} -> {}: {count} vertices moved (determinant {det:.6})",
            args.input.display(),
            args.out.display()
        );
    }
    Ok(())
}

/// The mesh with every face reversed (`[a, b, c] → [a, c, b]`, corner UVs along), for maps that
/// mirror: it keeps the faces counter-clockwise seen from outside.
fn reversed(mesh: &SeamedMesh) -> CliResult<SeamedMesh> {
    let flip = |t: &[u32; 3]| [t[0], t[2], t[1]];
    let m = mesh.mesh();
    let attributes = VertexAttributes { normals: None, ..m.attributes().clone() };
    let welded = TriMesh::with_attributes(
        m.positions().to_vec(),
        m.faces().iter().map(flip).collect(),
        attributes,
    )?;
    let uvs = mesh
        .uvs()
        .map(|u| CornerAttribute::new(u.values().to_vec(), u.indices().iter().map(flip).collect()))
        .transpose()?;
    Ok(SeamedMesh::new(welded, uvs, None)?)
}
