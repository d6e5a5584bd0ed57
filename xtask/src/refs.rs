//! `cargo xtask refs`: writes the reference dumps of `testdata/reference/`.
//!
//! For each input mesh, Meridian's own loaded `V`, `F` go to `target/refs-input/<mesh>/{V,F}.npy`
//! so that the peers compute on exactly our triangulation; then each area script
//! `xtask/py/refs_<area>.py` writes `testdata/reference/<mesh>/<quantity>.npy`, the per-mesh
//! `<area>.json` index and its section of `manifest.json`.

use std::path::Path;
use std::process::Command;

use anyhow::{Context, Result};
use serde_json::json;

use crate::inputs::{self, Source};
use crate::npy;

/// The reference areas, one Python script `xtask/py/refs_<area>.py` and one Rust module
/// `xtask/src/validate/<area>.rs` each. Add a row when an area lands.
pub const AREAS: &[&str] = &[
    "core",
    "operators",
    "spatial",
    "param",
    "fairing",
    "geodesics",
    "inside",
    "registration",
    "deformation",
    "remeshing_dec",
    "remeshing_fill",
];

/// Areas whose references are one set of their own, not per mesh (the script
/// `xtask/py/refs_<area with _>.py` takes the set's folder): their inputs are written by
/// Meridian first.
pub const SET_AREAS: &[&str] = &["neural-sdf"];

/// Options of `cargo xtask refs`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Only these areas (default: all).
    #[arg(long = "area")]
    pub areas: Vec<String>,
    /// Only meshes whose name contains one of these strings (default: all).
    #[arg(long = "mesh")]
    pub meshes: Vec<String>,
}

/// Runs the task.
pub fn run(args: &Args) -> Result<()> {
    let root = crate::workspace_root();
    let out_dir = root.join("testdata/reference");
    std::fs::create_dir_all(&out_dir)?;
    let selected = |area: &str| args.areas.is_empty() || args.areas.iter().any(|a| a == area);
    if AREAS.iter().any(|a| selected(a)) {
        mesh_areas(args, &root, &out_dir)?;
    }
    for area in SET_AREAS.iter().filter(|a| selected(a)) {
        let dir = out_dir.join(area);
        std::fs::create_dir_all(&dir)?;
        match *area {
            "neural-sdf" => crate::validate::neural_sdf::write_inputs(&dir)?,
            other => anyhow::bail!("no input writer for the set area {other}"),
        }
        let script = root.join(format!("xtask/py/refs_{}.py", area.replace('-', "_")));
        eprintln!("running {}", script.display());
        crate::venv::run(Command::new(crate::venv::python()?).arg(&script).arg(&dir))?;
    }
    let bytes = dir_size(&out_dir);
    eprintln!("{}: {:.1} MB (budget {BUDGET_MB} MB)", out_dir.display(), bytes as f64 / 1e6);
    if bytes as f64 > BUDGET_MB * 1e6 {
        eprintln!(
            "warning: the reference dumps exceed their budget; lower the full-storage thresholds in refs_common.py"
        );
    }
    Ok(())
}

/// The per-mesh areas: exports every selected mesh, then runs each selected area's script.
fn mesh_areas(args: &Args, root: &Path, out_dir: &Path) -> Result<()> {
    let input_dir = root.join("target/refs-input");
    let mut listed = Vec::new();
    for input in inputs::all()? {
        if !args.meshes.is_empty() && !args.meshes.iter().any(|m| input.name.contains(m.as_str())) {
            continue;
        }
        let mesh = match inputs::load(&input) {
            Ok(m) => m,
            Err(e) => {
                eprintln!("skipping {}: {e:#}", input.name);
                continue;
            }
        };
        let dir = input_dir.join(&input.name);
        export(&mesh, &dir)?;
        let file = match &input.source {
            Source::Procedural(_) => None,
            Source::Dev(rel) => Some(inputs::dev_dir().join(rel)),
        };
        listed.push(json!({
            "name": input.name,
            "source": match &input.source {
                Source::Procedural(_) => "procedural".to_owned(),
                Source::Dev(rel) => format!("dev:{}", rel.display()),
            },
            "input": dir,
            "file": file,
        }));
    }
    let list = input_dir.join("meshes.json");
    std::fs::write(&list, serde_json::to_string_pretty(&listed)?)?;
    let py = crate::venv::python()?;
    for area in AREAS {
        if !args.areas.is_empty() && !args.areas.iter().any(|a| a == area) {
            continue;
        }
        let script = root.join(format!("xtask/py/refs_{area}.py"));
        eprintln!("running {}", script.display());
        crate::venv::run(
            Command::new(&py).arg(&script).arg("--meshes").arg(&list).arg("--out").arg(out_dir),
        )?;
    }
    Ok(())
}

/// Size budget of `testdata/reference/`, megabytes.
pub const BUDGET_MB: f64 = 40.0;

/// Total size of the files under `dir`.
pub fn dir_size(dir: &Path) -> u64 {
    let Ok(rd) = std::fs::read_dir(dir) else { return 0 };
    rd.flatten()
        .map(|e| {
            let p = e.path();
            if p.is_dir() { dir_size(&p) } else { e.metadata().map_or(0, |m| m.len()) }
        })
        .sum()
}

/// Writes `V.npy` (n×3 f8) and `F.npy` (m×3 i8) of a mesh into `dir`.
pub fn export(mesh: &meridian_mesh_core::TriMesh, dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("{}", dir.display()))?;
    let v: Vec<f64> = mesh.positions().iter().flat_map(|p| [p.x, p.y, p.z]).collect();
    let f: Vec<i64> = mesh.faces().iter().flat_map(|t| t.map(i64::from)).collect();
    npy::write_f64(&dir.join("V.npy"), &[mesh.n_vertices(), 3], &v)?;
    npy::write_i64(&dir.join("F.npy"), &[mesh.n_faces(), 3], &f)
}
