//! `meridian param MESH --method tutte|harmonic|mvc|lscm|scp [--pins V1,V2] --out FILE`.
//!
//! Writes the mesh with UVs (`.obj`, `.ply`) or one row `u v` per vertex (`.txt`, `.csv`,
//! `.npy`) and prints the distortion summary. `--pins V1,V2` (LSCM only) pins `V1` at `(0, 0)`
//! and `V2` at `(d, 0)`, `d` their distance on the surface's embedding.

use std::path::PathBuf;

use meridian_mesh_core::{
    MeshError, TriMesh, VertexAttributes,
    io::{self, values::Column},
};
use meridian_parameterization::{Method, parameterize, summarize};

use crate::error::CliResult;

/// `--method` values.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum MethodArg {
    /// Tutte's barycentric map, boundary on the unit circle.
    Tutte,
    /// Harmonic (cotangent) map, boundary on the unit circle.
    Harmonic,
    /// Floater's mean-value map, boundary on the unit circle.
    Mvc,
    /// Least-squares conformal map.
    Lscm,
    /// Spectral conformal map.
    Scp,
}

/// Arguments of `meridian param`.
#[derive(clap::Args)]
pub struct Args {
    /// Input mesh (OBJ, PLY, OFF, STL, glTF), disk-like.
    pub mesh: PathBuf,
    /// The method.
    #[arg(long, value_enum)]
    pub method: MethodArg,
    /// Two vertices to pin (LSCM): `V1,V2`.
    #[arg(long)]
    pub pins: Option<String>,
    /// Output file; its extension chooses the format.
    #[arg(long)]
    pub out: PathBuf,
}

fn parse_pins(s: &str, mesh: &TriMesh) -> Result<Vec<(u32, [f64; 2])>, String> {
    let v: Vec<u32> = s
        .split(',')
        .map(|t| t.trim().parse::<u32>().map_err(|e| format!("--pins `{t}`: {e}")))
        .collect::<Result<_, _>>()?;
    let &[a, b] = v.as_slice() else {
        return Err(format!("--pins wants two vertices V1,V2, got {}", v.len()));
    };
    let n = mesh.n_vertices();
    if a as usize >= n || b as usize >= n {
        return Err(format!("--pins: vertex out of range (the mesh has {n})"));
    }
    let d = (mesh.positions()[a as usize] - mesh.positions()[b as usize]).norm();
    Ok(vec![(a, [0.0, 0.0]), (b, [d, 0.0])])
}

/// Runs `meridian param`.
pub fn run(args: &Args) -> CliResult {
    let mesh = io::read(&args.mesh)?;
    let named = |e: String| MeshError::InvalidArgument(format!("{}: {e}", args.mesh.display()));
    let method = match args.method {
        MethodArg::Tutte => Method::Tutte,
        MethodArg::Harmonic => Method::Harmonic,
        MethodArg::Mvc => Method::MeanValue,
        MethodArg::Lscm => Method::Lscm,
        MethodArg::Scp => Method::Spectral,
    };
    let pins = args.pins.as_deref().map(|s| parse_pins(s, &mesh)).transpose().map_err(named)?;
    let uv = parameterize(&mesh, method, pins.as_deref()).map_err(|e| named(e.to_string()))?;
    let summary = summarize(&mesh, &uv).map_err(|e| named(e.to_string()))?;
    let ext = args.out.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    if ext == "obj" || ext == "ply" {
        let attributes = VertexAttributes { uvs: Some(uv), ..mesh.attributes().clone() };
        let out =
            TriMesh::with_attributes(mesh.positions().to_vec(), mesh.faces().to_vec(), attributes)?;
        io::write(&args.out, &out)?;
    } else {
        let u: Vec<f64> = uv.iter().map(|q| q[0]).collect();
        let v: Vec<f64> = uv.iter().map(|q| q[1]).collect();
        let columns = [Column { name: "u", values: &u }, Column { name: "v", values: &v }];
        io::values::write_values(&args.out, &columns, Some(&mesh))?;
    }
    println!("{}", args.mesh.display());
    println!("{summary}");
    Ok(())
}
