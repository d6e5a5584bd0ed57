//! `meridian param MESH --method tutte|harmonic|mvc|lscm|scp [--pins V1,V2] --out FILE`.
//!
//! Writes the mesh with UVs (`.obj`, `.ply`) or one row `u v` per vertex (`.txt`, `.csv`,
//! `.npy`) and prints the distortion summary. `--pins V1,V2` (LSCM only) pins `V1` at `(0, 0)`
//! and `V2` at `(d, 0)`, `d` their distance on the surface's embedding. `--cut FILE` (one edge
//! `A B` per line) cuts a closed mesh open along those seams first; the output is then the cut
//! mesh (seam vertices duplicated), whose UVs are written.

use std::path::PathBuf;

use meridian_mesh_core::{
    TriMesh, VertexAttributes,
    io::{self, values::Column},
};
use meridian_parameterization::{Method, cut_along, parameterize, summarize};

use crate::error::{CliError, CliResult};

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
    /// Seams to cut along first (a text file, one edge `A B` per line; `#` starts a comment).
    #[arg(long)]
    pub cut: Option<PathBuf>,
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

/// Reads `A B` vertex pairs, one per line.
fn parse_seams(text: &str) -> Result<Vec<[u32; 2]>, String> {
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let v: Vec<u32> = line
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|t| !t.is_empty())
            .map(|t| t.parse::<u32>().map_err(|e| format!("--cut line {}: `{t}`: {e}", k + 1)))
            .collect::<Result<_, _>>()?;
        let &[a, b] = v.as_slice() else {
            return Err(format!("--cut line {}: expected two vertices, got {}", k + 1, v.len()));
        };
        out.push([a, b]);
    }
    Ok(out)
}

/// Runs `meridian param`.
pub fn run(args: &Args) -> CliResult {
    let mesh = io::read(&args.mesh)?;
    let usage = |e: String| CliError::Usage(format!("{}: {e}", args.mesh.display()));
    let cut = match &args.cut {
        None => None,
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(CliError::io(path))?;
            let seams = parse_seams(&text)
                .map_err(|e| CliError::Usage(format!("--cut {}: {e}", path.display())))?;
            Some(cut_along(&mesh, &seams).map_err(CliError::algorithm(&args.mesh))?)
        }
    };
    let mesh = match cut {
        Some(c) => c.mesh,
        None => mesh,
    };
    let method = match args.method {
        MethodArg::Tutte => Method::Tutte,
        MethodArg::Harmonic => Method::Harmonic,
        MethodArg::Mvc => Method::MeanValue,
        MethodArg::Lscm => Method::Lscm,
        MethodArg::Scp => Method::Spectral,
    };
    let pins = args.pins.as_deref().map(|s| parse_pins(s, &mesh)).transpose().map_err(usage)?;
    let uv =
        parameterize(&mesh, method, pins.as_deref()).map_err(CliError::algorithm(&args.mesh))?;
    let summary = summarize(&mesh, &uv).map_err(CliError::algorithm(&args.mesh))?;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seam_files_parse_with_comments_and_commas() {
        assert_eq!(parse_seams("# seam\n1 2\n\n2,3 # end\n"), Ok(vec![[1, 2], [2, 3]]));
        assert!(parse_seams("1 2 3\n").is_err());
        assert!(parse_seams("1 x\n").is_err());
    }
}
