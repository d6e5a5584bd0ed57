//! `meridian curvature MESH --out FILE`: per-vertex curvatures.
//!
//! One row per vertex, columns `gaussian mean k1 k2`:
//! - `gaussian`: the integrated Gaussian curvature, angle defect `2π − Σθ` (libigl's
//!   `gaussian_curvature`), written as `0` on boundary and unreferenced vertices, where the
//!   defect is not a curvature;
//! - `mean`: pointwise mean curvature `±½|M⁻¹Lx|` (Voronoi mass, cotangent Laplacian), positive
//!   for convex regions with outward normals;
//! - `k1 ≥ k2`: principal curvatures by quadric fitting over 5-ring neighbourhoods (libigl's
//!   `principal_curvature`); `0` where the fit is impossible.
//!
//! The format follows the extension (`.txt`, `.csv`, `.npy`, `.ply`, `.glb`); a `.glb` is
//! coloured by the first column written there, the mean curvature.

use std::path::PathBuf;

use meridian_mesh_core::io::{self, values::Column};
use meridian_operators::curvature;

use crate::error::{CliError, CliResult};

/// Arguments of `meridian curvature`.
#[derive(clap::Args)]
pub struct Args {
    /// Input mesh (OBJ, PLY, OFF, STL, glTF).
    pub mesh: PathBuf,
    /// Output file; its extension chooses the format.
    #[arg(long)]
    pub out: PathBuf,
    /// Colour range of a `.glb` output (coloured by the mean curvature).
    #[command(flatten)]
    pub colors: crate::colors::ColorArgs,
    /// Print the summary (range and mean of each curvature) as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Runs `meridian curvature`.
pub fn run(args: &Args) -> CliResult {
    let range = args.colors.range()?;
    let mesh = io::read(&args.mesh)?;
    // The mean curvature's sign and the principal directions follow the faces' orientation:
    // misoriented faces are turned back first (with a warning). A non-orientable mesh has no
    // consistent sign; the Gaussian curvature does not need one, so it is computed, with a warning.
    let purpose = "mean curvature signs and principal directions";
    let mesh = match crate::orient::outward(mesh.clone(), &args.mesh, purpose) {
        Ok(m) => m,
        Err(_) => {
            eprintln!(
                "meridian: warning: {}: the mesh is not orientable, so the signs of the mean and                  principal curvatures are arbitrary per region; the Gaussian curvature is exact",
                args.mesh.display()
            );
            mesh
        }
    };
    let named = |e: meridian_operators::OperatorsError| CliError::algorithm(&args.mesh)(e);
    let gaussian = curvature::gaussian_curvature(&mesh);
    let mean = curvature::mean_curvature(&mesh).map_err(named)?;
    let pc = curvature::principal_curvatures(&mesh, &Default::default()).map_err(named)?;
    let is_glb = args.out.extension().is_some_and(|e| e.eq_ignore_ascii_case("glb"));
    let mut columns = vec![
        Column { name: "gaussian", values: &gaussian },
        Column { name: "mean", values: &mean },
        Column { name: "k1", values: &pc.k1 },
        Column { name: "k2", values: &pc.k2 },
    ];
    if is_glb {
        // The glTF writer colours by the first column: put the mean curvature first.
        columns.swap(0, 1);
    }
    let baked = io::values::write_values_range(&args.out, &columns, Some(&mesh), range)?;
    let colour = baked.as_ref().map(|b| crate::colors::describe(columns[0].name, range, b));
    let stats: serde_json::Map<String, serde_json::Value> = columns
        .iter()
        .map(|c| (c.name.to_string(), crate::report::value_stats(c.values)))
        .collect();
    if args.json {
        let json = serde_json::json!({
            "mesh": args.mesh,
            "out": args.out,
            "vertices": mesh.n_vertices(),
            "curvatures": stats,
            "colormap": colour.as_ref().map(|c| &c.1),
        });
        println!("{}", serde_json::to_string_pretty(&json).map_err(CliError::json)?);
    } else {
        println!(
            "{}: {} vertices; wrote {}",
            args.mesh.display(),
            mesh.n_vertices(),
            args.out.display()
        );
        for (name, s) in &stats {
            println!("{name:<9} min {:>14} max {:>14} mean {:>14}", s["min"], s["max"], s["mean"]);
        }
        if let Some((line, _)) = &colour {
            println!("{line}");
        }
    }
    Ok(())
}
