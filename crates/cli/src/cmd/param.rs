//! `meridian param MESH --method tutte|harmonic|mvc|lscm|scp [--pins V1,V2] --out FILE`.
//!
//! Writes the mesh with UVs (`.obj`, `.ply`, `.glb`, `.gltf`: `TEXCOORD_0` in glTF) or one row
//! `u v` per vertex (`.txt`, `.csv`, `.npy`) and prints the distortion summary. `--normalize`
//! scales and moves the UVs into `[0, 1]²` (one scale for both axes, so angles and aspect are
//! kept); `--texture` writes a checkerboard PNG next to the mesh (`<out>.png`) and references it
//! (OBJ through a `.mtl`, glTF as the base colour texture, PLY as `comment TextureFile`).
//! `--pins V1,V2` (LSCM only) pins `V1` at `(0, 0)` and `V2` at `(d, 0)`, `d` their distance on
//! the surface's embedding. `--cut FILE` (one edge `A B` per line) cuts a closed mesh open along
//! those seams first; a mesh output is then the input mesh, welded, with per-corner UVs that
//! are discontinuous along the cut (an OBJ keeps the seams as `vt` indices; PLY and glTF split
//! the seam vertices), and a table output has one row per vertex of the cut mesh.

use std::path::PathBuf;

use meridian_mesh_core::seamed::{CornerAttribute, SeamedMesh};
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
    /// Scale and move the UVs into [0, 1]² (one scale for both axes).
    #[arg(long)]
    pub normalize: bool,
    /// Also write a checkerboard texture `<out>.png` and reference it from the mesh file.
    #[arg(long)]
    pub texture: bool,
    /// Squares along each side of the checkerboard (`--texture`).
    #[arg(long, default_value_t = 16, requires = "texture")]
    pub checks: u32,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Maps `uv` into `[0, 1]²` with one scale: the longer side of the bounding box becomes 1.
/// Degenerate (a point) or non-finite UVs are left as they are.
pub fn normalize_uvs(uv: &mut [[f64; 2]]) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for q in uv.iter() {
        for k in 0..2 {
            lo[k] = lo[k].min(q[k]);
            hi[k] = hi[k].max(q[k]);
        }
    }
    let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    if !(extent.is_finite() && extent > 0.0) {
        return;
    }
    for q in uv.iter_mut() {
        *q = [(q[0] - lo[0]) / extent, (q[1] - lo[1]) / extent];
    }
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
    // With a cut, UVs are computed on the cut mesh and written on the welded input.
    let (mesh, welded) = match cut {
        Some(c) => (c.mesh, Some(mesh)),
        None => (mesh, None),
    };
    let method = match args.method {
        MethodArg::Tutte => Method::Tutte,
        MethodArg::Harmonic => Method::Harmonic,
        MethodArg::Mvc => Method::MeanValue,
        MethodArg::Lscm => Method::Lscm,
        MethodArg::Scp => Method::Spectral,
    };
    let pins = args.pins.as_deref().map(|s| parse_pins(s, &mesh)).transpose().map_err(usage)?;
    let ext = args.out.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let mesh_output = io::Format::from_path(&args.out).is_ok();
    if args.texture && !mesh_output {
        return Err(CliError::Usage(format!(
            "--texture needs a mesh output (.obj, .ply, .glb, .gltf) to reference it, not `.{ext}`"
        )));
    }
    let mut uv =
        parameterize(&mesh, method, pins.as_deref()).map_err(CliError::algorithm(&args.mesh))?;
    let summary = summarize(&mesh, &uv).map_err(CliError::algorithm(&args.mesh))?;
    if args.normalize {
        normalize_uvs(&mut uv);
    }
    if mesh_output {
        let seamed = with_uvs(&mesh, &welded, uv)?;
        let texture = if args.texture {
            let png = args.out.with_extension("png");
            crate::texture::write_checkerboard(&png, 512, args.checks)?;
            png.file_name().map(|n| n.to_string_lossy().into_owned())
        } else {
            None
        };
        let options = io::MeshWriteOptions { texture };
        for w in io::write_seamed_with(&args.out, &seamed, &options)? {
            crate::output::warn(&args.out, &w);
        }
    } else {
        let u: Vec<f64> = uv.iter().map(|q| q[0]).collect();
        let v: Vec<f64> = uv.iter().map(|q| q[1]).collect();
        let columns = [Column { name: "u", values: &u }, Column { name: "v", values: &v }];
        io::values::write_values(&args.out, &columns, Some(&mesh))?;
    }
    if args.json {
        let json = serde_json::json!({
            "mesh": args.mesh,
            "method": format!("{:?}", args.method).to_lowercase(),
            "out": args.out,
            "normalized": args.normalize,
            "faces": summary.n_faces,
            "flipped": summary.flipped,
            "angle_mean": summary.angle_mean,
            "angle_max": summary.angle_max,
            "area_mean": summary.area_mean,
            "area_max": summary.area_max,
            "stretch_l2": summary.stretch_l2,
            "stretch_linf": summary.stretch_linf,
        });
        println!("{}", serde_json::to_string_pretty(&json).map_err(CliError::json)?);
    } else {
        println!("{}", args.mesh.display());
        println!("{summary}");
    }
    Ok(())
}

/// The mesh to write: the welded input `welded` with per-corner UVs when it was cut, else `mesh`
/// with per-vertex UVs.
fn with_uvs(mesh: &TriMesh, welded: &Option<TriMesh>, uv: Vec<[f64; 2]>) -> CliResult<SeamedMesh> {
    Ok(match welded {
        // The cut mesh has the input's faces in the same order; its vertex indices are the
        // corner indices into the UV table.
        Some(welded) => {
            let uvs = CornerAttribute::new(uv, mesh.faces().to_vec())?;
            SeamedMesh::new(welded.clone(), Some(uvs), None)?
        }
        None => {
            let attributes = VertexAttributes { uvs: Some(uv), ..mesh.attributes().clone() };
            SeamedMesh::from_mesh(mesh.with_vertex_attributes(attributes)?)
        }
    })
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
