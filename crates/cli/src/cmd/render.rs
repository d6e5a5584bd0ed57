//! `meridian render MESH... --out FILE.png`: a picture of a mesh, headless, on the CPU.
//!
//! Paint: plain (default), per-vertex values from a table (`--scalar FILE`, `.txt`/`.csv`/`.npy`,
//! the first column or `--column NAME`; e.g. a `meridian geodesic` or `curvature` output), a
//! curvature computed here (`--curvature gaussian|mean`, as `meridian curvature` writes them), or
//! a UV checkerboard (`--uv` for the mesh file's own UVs, `--uv FILE` for a table of `u v` rows
//! or a mesh file with UVs and the same faces). Values go through the workspace's colour map,
//! viridis, or the diverging cool-to-warm map when the range has both signs (`--colormap`),
//! over the 1st to 99th percentile by default (`--range`, `--clip`), with a colour bar; NaN
//! values are drawn in the map's NaN colour, counted and warned about. Several meshes go side by
//! side with `--grid` (one row) or `--grid N` (N per row), sharing one colour range so their
//! colours compare, and with `--same-frame` one camera frame so their sizes compare.

use std::path::{Path, PathBuf};
use std::time::Instant;

use meridian_mesh_core::geometry::bounding_box;
use meridian_mesh_core::io::colormap::{ColorMap, ColorRange, value_range};
use meridian_mesh_core::io::table::Table;
use meridian_mesh_core::nalgebra::Vector3;
use meridian_mesh_core::seamed::CornerAttribute;
use meridian_mesh_core::{TriMesh, io};
use meridian_operators::curvature;
use meridian_render::{
    BACKGROUND, Edges, Image, Paint, RenderError, RenderParams, Shading, render,
};

use crate::error::{CliError, CliResult};

/// `--curvature` values.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum CurvatureArg {
    /// Integrated Gaussian curvature (angle defect), as `meridian curvature` writes it.
    Gaussian,
    /// Mean curvature, positive where convex.
    Mean,
}

/// `--colormap` values.
#[derive(Clone, Copy, Debug, Default, clap::ValueEnum)]
pub enum MapArg {
    /// Diverging when the range has both signs, else viridis.
    #[default]
    Auto,
    /// Viridis.
    Viridis,
    /// Cool to warm, symmetric about zero.
    Diverging,
}

/// Arguments of `meridian render`.
#[derive(clap::Args)]
pub struct Args {
    /// Input mesh (OBJ, PLY, OFF, STL, glTF); several with `--grid`.
    #[arg(required = true)]
    pub meshes: Vec<PathBuf>,
    /// Output picture (`.png`).
    #[arg(long)]
    pub out: PathBuf,
    /// Per-vertex values to colour by (`.txt`, `.csv`, `.npy`); one per mesh.
    #[arg(long, conflicts_with_all = ["curvature", "uv"])]
    pub scalar: Vec<PathBuf>,
    /// The column of `--scalar` files to use (default: the first).
    #[arg(long, requires = "scalar")]
    pub column: Option<String>,
    /// Colour by a curvature computed from the mesh.
    #[arg(long, value_enum, conflicts_with = "uv")]
    pub curvature: Option<CurvatureArg>,
    /// Isolines of the values: this many levels evenly spaced inside the colour range.
    #[arg(long, default_value_t = 0)]
    pub isolines: u32,
    /// Draw every edge (boundary and non-manifold edges in red).
    #[arg(long)]
    pub wireframe: bool,
    /// Draw boundary and non-manifold edges in red.
    #[arg(long)]
    pub boundary: bool,
    /// A UV checkerboard: the mesh file's UVs (`--uv`), or UVs from FILE (a table of `u v` per
    /// vertex, or a mesh file with UVs and the same faces).
    #[arg(long, num_args = 0..=1, value_name = "FILE")]
    pub uv: Option<Option<PathBuf>>,
    /// Checkerboard squares per unit of UV.
    #[arg(long, default_value_t = 16)]
    pub checks: u32,
    /// Direction from the mesh towards the eye (`+y` is up).
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true, default_value = "0.5,0.4,1")]
    pub view: String,
    /// Picture size per mesh, in pixels.
    #[arg(long, value_name = "WxH", default_value = "800x600")]
    pub size: String,
    /// Samples per pixel along each axis (1 to 4).
    #[arg(long, default_value_t = 2)]
    pub supersample: u32,
    /// Flat shading (facets visible) instead of smooth.
    #[arg(long)]
    pub flat: bool,
    /// Colour map of the values.
    #[arg(long, value_enum, default_value_t = MapArg::Auto)]
    pub colormap: MapArg,
    /// Colour range of the values.
    #[command(flatten)]
    pub colors: crate::colors::ColorArgs,
    /// No colour bar.
    #[arg(long)]
    pub no_color_bar: bool,
    /// With --grid: one camera frame for all meshes (the box around them all), so sizes and
    /// positions compare (noisy and faired, poses, morphs); without it each mesh fills its cell.
    #[arg(long, requires = "grid")]
    pub same_frame: bool,
    /// Several meshes side by side: all in one row, or COLUMNS per row.
    #[arg(long, num_args = 0..=1, default_missing_value = "0", value_name = "COLUMNS")]
    pub grid: Option<usize>,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// What one mesh is painted with.
enum Values {
    Plain,
    Scalar { column: String, values: Vec<f64>, source: PathBuf },
    Checker(CornerAttribute<[f64; 2]>),
}

/// Runs `meridian render`.
pub fn run(args: &Args) -> CliResult {
    let start = Instant::now();
    if !args.out.extension().is_some_and(|e| e.eq_ignore_ascii_case("png")) {
        return Err(CliError::Usage(format!("--out {}: give a .png file", args.out.display())));
    }
    if args.meshes.len() > 1 && args.grid.is_none() {
        return Err(CliError::Usage(format!(
            "{} meshes: give --grid to draw them side by side",
            args.meshes.len()
        )));
    }
    if !args.scalar.is_empty() && args.scalar.len() != args.meshes.len() {
        return Err(CliError::Usage(format!(
            "{} --scalar files for {} meshes: give one per mesh",
            args.scalar.len(),
            args.meshes.len()
        )));
    }
    if matches!(args.uv, Some(Some(_))) && args.meshes.len() > 1 {
        return Err(CliError::Usage(
            "--uv FILE belongs to one mesh: render one, or give the meshes' own UVs with --uv"
                .into(),
        ));
    }
    let (width, height) = parse_size(&args.size)?;
    let [x, y, z] = crate::matrix::numbers::<3>("--view", &args.view)?;
    let range = args.colors.range()?;

    let mut meshes = Vec::with_capacity(args.meshes.len());
    for (k, path) in args.meshes.iter().enumerate() {
        let (mesh, values) = load(args, path, args.scalar.get(k).map(PathBuf::as_path))?;
        meshes.push((path, mesh, values));
    }
    // One colour range and map for all meshes, so a grid's colours compare.
    let all: Vec<f64> = meshes
        .iter()
        .flat_map(|(_, _, v)| match v {
            Values::Scalar { values, .. } => values.as_slice(),
            _ => &[],
        })
        .copied()
        .collect();
    let scalar = meshes.iter().any(|(_, _, v)| matches!(v, Values::Scalar { .. }));
    let shared = if scalar { value_range(&all, range)? } else { None };
    let map = match (args.colormap, shared) {
        (MapArg::Viridis, _) => ColorMap::Viridis,
        (MapArg::Diverging, _) => ColorMap::Diverging,
        (MapArg::Auto, Some((lo, hi))) => ColorMap::auto(lo, hi),
        (MapArg::Auto, None) => ColorMap::Viridis,
    };
    let cell_range = match shared {
        Some((lo, hi)) if lo < hi && args.meshes.len() > 1 => ColorRange::Fixed(lo, hi),
        _ => range,
    };
    let params = RenderParams {
        width,
        height,
        supersample: args.supersample,
        view: Vector3::new(x, y, z),
        shading: if args.flat { Shading::Flat } else { Shading::Smooth },
        edges: if args.wireframe {
            Edges::All
        } else if args.boundary {
            Edges::Boundary
        } else {
            Edges::None
        },
        range: cell_range,
        colormap: Some(map),
        color_bar: !args.no_color_bar,
        frame: args
            .same_frame
            .then(|| meshes.iter().map(|(_, m, _)| bounding_box(m)).reduce(|a, b| a.union(&b)))
            .flatten(),
        ..Default::default()
    };

    let mut images = Vec::with_capacity(meshes.len());
    let mut per_mesh = Vec::with_capacity(meshes.len());
    let mut summary = None;
    for (path, mesh, values) in &meshes {
        let paint = match values {
            Values::Plain => Paint::Plain,
            Values::Scalar { values, .. } => Paint::Scalar { values, isolines: args.isolines },
            Values::Checker(uv) => Paint::Checker { uv, checks: args.checks },
        };
        let blame = match values {
            Values::Scalar { source, .. } => source.as_path(),
            _ => path.as_path(),
        };
        let r = render(mesh, paint, &params).map_err(|e| render_error(e, path, blame))?;
        if let Values::Scalar { source, .. } = values {
            if r.summary.nan_vertices > 0 {
                crate::output::warn(
                    source,
                    &format!(
                        "{} of {} values are NaN or infinite: drawn in the NaN colour and counted",
                        r.summary.nan_vertices,
                        mesh.n_vertices()
                    ),
                );
            }
        }
        let coverage = r.summary.covered_samples as f64 / r.summary.samples.max(1) as f64;
        per_mesh.push(serde_json::json!({
            "mesh": path,
            "vertices": mesh.n_vertices(),
            "faces": mesh.n_faces(),
            "nan_vertices": r.summary.nan_vertices,
            "coverage": coverage,
        }));
        images.push(r.image);
        summary.get_or_insert(r.summary);
    }
    let image = match args.grid {
        Some(columns) if images.len() > 1 => {
            let columns = if columns == 0 { images.len() } else { columns };
            Image::grid(&images, columns, BACKGROUND)
                .map_err(|e| CliError::Usage(format!("--grid: {e}")))?
        }
        _ => images.swap_remove(0),
    };
    image.write_png(&args.out).map_err(|e| CliError::algorithm(&args.out)(e))?;

    let nan: usize =
        per_mesh.iter().filter_map(|m| m["nan_vertices"].as_u64()).sum::<u64>() as usize;
    let column = meshes.iter().find_map(|(_, _, v)| match v {
        Values::Scalar { column, .. } => Some(column.clone()),
        _ => None,
    });
    let colour = match (&column, &summary) {
        (Some(c), Some(s)) => Some(crate::colors::describe_map(
            map,
            c,
            range,
            s.range,
            (
                count_all(&meshes, s.range, |v, lo, _| v < lo),
                count_all(&meshes, s.range, |v, _, hi| v > hi),
            ),
        )),
        _ => None,
    };
    let seconds = start.elapsed().as_secs_f64();
    if args.json {
        let mut colormap = colour.as_ref().map(|c| c.1.clone());
        if let Some(serde_json::Value::Object(m)) = colormap.as_mut() {
            m.insert("nan".into(), nan.into());
        }
        let json = serde_json::json!({
            "out": args.out,
            "width": image.width(),
            "height": image.height(),
            "cell": [width, height],
            "supersample": args.supersample,
            "view": [x, y, z],
            "paint": paint_name(&meshes[0].2, args.curvature),
            "isolines": args.isolines,
            "meshes": per_mesh,
            "colormap": colormap,
            "seconds": seconds,
        });
        println!("{}", serde_json::to_string_pretty(&json).map_err(CliError::json)?);
    } else {
        println!(
            "wrote {} ({}x{}, {}x{} samples per pixel) in {seconds:.2} s",
            args.out.display(),
            image.width(),
            image.height(),
            args.supersample,
            args.supersample
        );
        for m in &per_mesh {
            println!(
                "{}: {} faces, {:.0}% of the frame",
                m["mesh"].as_str().unwrap_or("?"),
                m["faces"],
                100.0 * m["coverage"].as_f64().unwrap_or(0.0)
            );
        }
        if let Some((line, _)) = &colour {
            println!("{line}");
            if nan > 0 {
                println!("{nan} NaN or infinite values drawn in the NaN colour");
            }
        }
    }
    Ok(())
}

/// Finite values of all meshes outside the used range by `outside(v, lo, hi)`.
fn count_all(
    meshes: &[(&PathBuf, TriMesh, Values)],
    used: Option<(f64, f64)>,
    outside: impl Fn(f64, f64, f64) -> bool,
) -> usize {
    let Some((lo, hi)) = used else { return 0 };
    meshes
        .iter()
        .map(|(_, _, v)| match v {
            Values::Scalar { values, .. } => {
                values.iter().filter(|x| x.is_finite() && outside(**x, lo, hi)).count()
            }
            _ => 0,
        })
        .sum()
}

fn paint_name(v: &Values, curvature: Option<CurvatureArg>) -> &'static str {
    match (v, curvature) {
        (Values::Plain, _) => "plain",
        (Values::Scalar { .. }, Some(_)) => "curvature",
        (Values::Scalar { .. }, None) => "scalar",
        (Values::Checker(_), _) => "checker",
    }
}

/// `WxH` in pixels.
fn parse_size(s: &str) -> CliResult<(u32, u32)> {
    let bad = || CliError::Usage(format!("--size {s}: give WIDTHxHEIGHT in pixels, e.g. 800x600"));
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    meridian_render::image::check_size(w, h)
        .map_err(|e| CliError::Usage(format!("--size {s}: {e}")))?;
    Ok((w, h))
}

/// The mesh and what it is painted with.
fn load(args: &Args, path: &Path, scalar: Option<&Path>) -> CliResult<(TriMesh, Values)> {
    if let Some(uv) = &args.uv {
        let seamed = crate::output::read_seamed(path)?;
        let corners = match uv {
            None => seamed.uvs().cloned().ok_or_else(|| {
                CliError::Usage(format!(
                    "{}: the file has no UVs; give --uv FILE (or flatten it with `meridian param`)",
                    path.display()
                ))
            })?,
            Some(file) => read_uv(file, seamed.mesh())?,
        };
        return Ok((seamed.into_mesh(), Values::Checker(corners)));
    }
    let mesh = io::read(path)?;
    if let Some(file) = scalar {
        let table = Table::read(file)?;
        let (name, values) = table
            .column(args.column.as_deref())
            .map_err(|e| CliError::Usage(format!("{}: {e}", file.display())))?;
        let values = values.to_vec();
        return Ok((
            mesh,
            Values::Scalar { column: name.to_string(), values, source: file.to_path_buf() },
        ));
    }
    if let Some(kind) = args.curvature {
        let values = match kind {
            CurvatureArg::Gaussian => curvature::gaussian_curvature(&mesh),
            CurvatureArg::Mean => {
                curvature::mean_curvature(&mesh).map_err(CliError::algorithm(path))?
            }
        };
        let column = match kind {
            CurvatureArg::Gaussian => "gaussian",
            CurvatureArg::Mean => "mean",
        };
        return Ok((
            mesh,
            Values::Scalar { column: column.into(), values, source: path.to_path_buf() },
        ));
    }
    Ok((mesh, Values::Plain))
}

/// UVs for `mesh` from `file`: a table of `u v` rows (one per vertex) or a mesh file with UVs
/// and the same faces.
fn read_uv(file: &Path, mesh: &TriMesh) -> CliResult<CornerAttribute<[f64; 2]>> {
    let ext = file.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    if matches!(ext.as_deref(), Some("txt" | "csv" | "npy")) {
        let t = Table::read(file)?;
        if t.names().len() < 2 {
            return Err(CliError::Usage(format!(
                "{}: {} column; UVs need two (u v)",
                file.display(),
                t.names().len()
            )));
        }
        let usage =
            |e: meridian_mesh_core::MeshError| CliError::Usage(format!("{}: {e}", file.display()));
        let u = t.column(Some(&t.names()[0])).map_err(usage)?.1;
        let v = t.column(Some(&t.names()[1])).map_err(usage)?.1;
        if u.len() != mesh.n_vertices() {
            return Err(CliError::algorithm(file)(RenderError::Length {
                what: "UVs",
                expected: mesh.n_vertices(),
                found: u.len(),
            }));
        }
        let uv: Vec<[f64; 2]> = u.iter().zip(v).map(|(&a, &b)| [a, b]).collect();
        return Ok(CornerAttribute::per_vertex(&uv, mesh.faces()));
    }
    let other = crate::output::read_seamed(file)?;
    if other.mesh().n_faces() != mesh.n_faces() {
        return Err(CliError::algorithm(file)(RenderError::UvFaces {
            expected: mesh.n_faces(),
            found: other.mesh().n_faces(),
        }));
    }
    other
        .uvs()
        .cloned()
        .ok_or_else(|| CliError::Usage(format!("{}: the file has no UVs", file.display())))
}

/// A render error with the file it is about: the values' file for a length mismatch, the mesh
/// for the rest; size and parameter errors are usage errors.
fn render_error(e: RenderError, mesh: &Path, values: &Path) -> CliError {
    match e {
        RenderError::Length { .. } => CliError::algorithm(values)(e),
        RenderError::InvalidSize { .. } | RenderError::InvalidParameter { .. } => {
            CliError::Usage(e.to_string())
        }
        RenderError::Mesh(m) => CliError::Mesh(m),
        _ => CliError::algorithm(mesh)(e),
    }
}
