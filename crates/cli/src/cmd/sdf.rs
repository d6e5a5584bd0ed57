//! `meridian sdf train|mesh|interpolate|path`: a DeepSDF auto-decoder trained on meshes, its
//! shapes extracted, codes interpolated with the genus of every step, genus-keeping paths.
//!
//! A model is `MODEL.safetensors` plus `MODEL.json` (the settings); meshes are written in the
//! normalised cube `[−1, 1]³` the network works in, unless `--input-frame` maps a shape's mesh
//! back to its input coordinates.

use std::path::{Path, PathBuf};

use meridian_mesh_core::io;
use meridian_neural_sdf::NeuralSdfError;
use meridian_neural_sdf::data::{self, DataParams};
use meridian_neural_sdf::extract::{Extraction, extract};
use meridian_neural_sdf::interpolate::{MeshTopology, interpolate};
use meridian_neural_sdf::model::Model;
use meridian_neural_sdf::network::Architecture;
use meridian_neural_sdf::path::{PathParams, keep_genus_path};
use meridian_neural_sdf::train::{TrainParams, train};

use crate::error::{CliError, CliResult};

/// Arguments of `meridian sdf`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: SdfCommand,
    /// Print the summary of the subcommand as one JSON object.
    #[arg(long, global = true)]
    json: bool,
}

#[derive(clap::Subcommand)]
enum SdfCommand {
    /// Train one network on several meshes (one latent code each).
    Train(TrainArgs),
    /// Extract one shape of a model as a mesh.
    Mesh(MeshArgs),
    /// Interpolate two shapes' codes; a mesh per step and a table of χ, genus, components, loops.
    Interpolate(InterpolateArgs),
    /// Search a path between two shapes' codes along which the genus stays the same.
    Path(PathArgs),
}

#[derive(clap::Args)]
struct TrainArgs {
    /// Input meshes (closed ones get the pseudo-normal sign, open ones the winding number's).
    #[arg(required = true)]
    meshes: Vec<PathBuf>,
    /// Model file to write (`.safetensors`; the settings go beside it as `.json`).
    #[arg(long)]
    out: PathBuf,
    /// Epochs.
    #[arg(long, default_value_t = 500)]
    epochs: usize,
    /// Samples per step (0: all samples, one step per epoch).
    #[arg(long, default_value_t = 16384)]
    batch: usize,
    /// Latent code size.
    #[arg(long, default_value_t = 16)]
    latent: usize,
    /// Hidden layer width.
    #[arg(long, default_value_t = 124)]
    hidden: usize,
    /// Hidden layers.
    #[arg(long, default_value_t = 8)]
    layers: usize,
    /// Zero-based layer that gets the input again (0: no skip).
    #[arg(long, default_value_t = 4)]
    skip: usize,
    /// Weight normalisation of the hidden layers.
    #[arg(long)]
    weight_norm: bool,
    /// Dropout probability after each hidden layer.
    #[arg(long, default_value_t = 0.0)]
    dropout: f32,
    /// Clamp δ of the L1 loss (DeepSDF's 0.1; the original project's 1 leaves thin walls with
    /// holes).
    #[arg(long, default_value_t = 0.1)]
    delta: f32,
    /// Network learning rate.
    #[arg(long, default_value_t = 1e-3)]
    lr_net: f32,
    /// Latent learning rate.
    #[arg(long, default_value_t = 1e-2)]
    lr_latent: f32,
    /// Blue-noise radius of the surface samples (normalised cube).
    #[arg(long, default_value_t = 0.02)]
    radius: f64,
    /// Seed of the samples, the initial weights and the batch order.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Also write the training samples (`.npy`) to this folder.
    #[arg(long)]
    data: Option<PathBuf>,
}

#[derive(clap::Args)]
struct MeshArgs {
    /// Model file.
    model: PathBuf,
    /// Shape index.
    #[arg(long, default_value_t = 0)]
    shape: usize,
    /// Grid points per axis.
    #[arg(long, default_value_t = 128)]
    res: usize,
    /// Output mesh (by extension).
    #[arg(long)]
    out: PathBuf,
    /// Map the mesh back to the shape's input coordinates.
    #[arg(long)]
    input_frame: bool,
}

#[derive(clap::Args)]
struct InterpolateArgs {
    /// Model file.
    model: PathBuf,
    /// Shape index of t = 0.
    #[arg(long)]
    from: usize,
    /// Shape index of t = 1.
    #[arg(long)]
    to: usize,
    /// Steps, ends included.
    #[arg(long, default_value_t = 11)]
    steps: usize,
    /// Grid points per axis (128, as `sdf mesh`: on 64³ the dev cup's wall, 0.03 thick in the
    /// normalised cube, is under one grid step and its reconstruction reads genus 22).
    #[arg(long, default_value_t = 128)]
    res: usize,
    /// Output folder: `step-NN.obj`, `genus.txt`, `genus.json`.
    #[arg(long)]
    out: PathBuf,
}

#[derive(clap::Args)]
struct PathArgs {
    /// Model file.
    model: PathBuf,
    /// Shape index of the start.
    #[arg(long)]
    from: usize,
    /// Shape index of the end.
    #[arg(long)]
    to: usize,
    /// Keep the genus (and components, boundary loops) at every sampled step: the only mode.
    #[arg(long)]
    keep_genus: bool,
    /// Grid points per axis of each test (128: a coarser grid can break thin walls, and the
    /// endpoints then differ in topology).
    #[arg(long, default_value_t = 128)]
    res: usize,
    /// Interior steps tested per segment.
    #[arg(long, default_value_t = 4)]
    samples: usize,
    /// Most extractions the search may spend.
    #[arg(long, default_value_t = 400)]
    budget: usize,
    /// Seed of the bend directions.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Output folder: `path.txt`, `path.json`, `step-NN.obj`.
    #[arg(long)]
    out: PathBuf,
}

fn sdf_err(path: &Path) -> impl FnOnce(NeuralSdfError) -> CliError {
    CliError::algorithm(path)
}

/// Runs the command.
pub fn run(args: &Args) -> CliResult {
    match &args.command {
        SdfCommand::Train(a) => run_train(a, args.json),
        SdfCommand::Mesh(a) => run_mesh(a, args.json),
        SdfCommand::Interpolate(a) => run_interpolate(a, args.json),
        SdfCommand::Path(a) => run_path(a, args.json),
    }
}

/// Prints `value` as the command's one JSON summary.
fn print_json(value: &serde_json::Value) -> CliResult {
    println!("{}", serde_json::to_string_pretty(value).map_err(CliError::json)?);
    Ok(())
}

fn run_train(a: &TrainArgs, json: bool) -> CliResult {
    let mut meshes = Vec::with_capacity(a.meshes.len());
    let mut names = Vec::with_capacity(a.meshes.len());
    for p in &a.meshes {
        let m = io::read(p)?;
        if !m.topology().is_closed() {
            eprintln!(
                "meridian: warning: {}: not closed; signs from the generalized winding number",
                p.display()
            );
        }
        meshes.push(m);
        names.push(
            p.file_stem()
                .map_or_else(|| p.display().to_string(), |s| s.to_string_lossy().into_owned()),
        );
    }
    let first = &a.meshes[0];
    let arch = Architecture {
        latent_dim: a.latent,
        hidden: a.hidden,
        layers: a.layers,
        skip: (a.skip > 0).then_some(a.skip),
        weight_norm: a.weight_norm,
        dropout: a.dropout,
    };
    let dp = DataParams { radius: a.radius, seed: a.seed, ..DataParams::default() };
    let tp = TrainParams {
        epochs: a.epochs,
        batch_size: a.batch,
        delta: a.delta,
        lr_net: a.lr_net,
        lr_latent: a.lr_latent,
        seed: a.seed,
        ..TrainParams::default()
    };
    arch.validate().map_err(sdf_err(first))?;
    tp.validate().map_err(sdf_err(first))?;
    let data = data::build(&meshes, &names, &dp, 100_000_000).map_err(sdf_err(first))?;
    for s in data.shapes.iter().filter(|_| !json) {
        println!(
            "{}: {} samples ({} on the surface), sign by {:?}",
            s.name, s.samples, s.surface_samples, s.sign
        );
    }
    if let Some(dir) = &a.data {
        data.save(dir).map_err(sdf_err(dir))?;
    }
    let mut model = Model::new(&arch, data.shapes.clone(), &tp, &dp).map_err(sdf_err(first))?;
    let bar = super::fair::progress_bar(a.epochs);
    let losses = train(&mut model, &data, &tp, |r| {
        bar.set_position(r.epoch as u64 + 1);
        bar.set_message(format!("loss {:.5}", r.loss));
    })
    .map_err(sdf_err(first))?;
    bar.finish_and_clear();
    let last = losses.last().copied();
    model.settings.losses = losses;
    model.save(&a.out).map_err(sdf_err(&a.out))?;
    if json {
        return print_json(&serde_json::json!({
            "meshes": a.meshes,
            "shapes": data.shapes,
            "epochs": a.epochs,
            "final_loss": last,
            "out": a.out,
        }));
    }
    match last {
        Some(loss) => println!(
            "trained {} epochs, final loss {loss:.6}; model written to {}",
            a.epochs,
            a.out.display()
        ),
        // `--epochs 0` writes the initial weights (and `--data` the samples): no loss to show.
        None => println!("no epoch run; the initial model written to {}", a.out.display()),
    }
    Ok(())
}

fn load(path: &Path) -> CliResult<Model> {
    Model::load(path).map_err(sdf_err(path))
}

fn topology_line(t: &MeshTopology) -> String {
    let genus = t.genus.map_or_else(|| "-".to_string(), |g| g.to_string());
    format!(
        "chi {}, genus {genus}, {} components, {} boundary loops, {} faces",
        t.chi, t.components, t.boundary_loops, t.faces
    )
}

fn run_mesh(a: &MeshArgs, json: bool) -> CliResult {
    let model = load(&a.model)?;
    let z = model.latent(a.shape).map_err(sdf_err(&a.model))?;
    let ex = Extraction { resolution: a.res, ..Extraction::default() };
    let mesh = extract(&model, z, &ex).map_err(sdf_err(&a.model))?;
    let topo = MeshTopology::of(&mesh);
    let mesh = if a.input_frame {
        model.shapes[a.shape].normalisation.invert(&mesh).map_err(sdf_err(&a.model))?
    } else {
        mesh
    };
    crate::output::write_mesh(&a.out, &mesh)?;
    if json {
        return print_json(&serde_json::json!({
            "model": a.model,
            "shape": a.shape,
            "name": model.shapes[a.shape].name,
            "resolution": a.res,
            "topology": topo,
            "out": a.out,
        }));
    }
    println!(
        "shape {} ({}): {}; written to {}",
        a.shape,
        model.shapes[a.shape].name,
        topology_line(&topo),
        a.out.display()
    );
    Ok(())
}

fn create_dir(dir: &Path) -> CliResult {
    std::fs::create_dir_all(dir).map_err(CliError::io(dir))
}

fn write_text(path: PathBuf, text: &str) -> CliResult {
    std::fs::write(&path, text).map_err(CliError::io(path))
}

fn run_interpolate(a: &InterpolateArgs, json: bool) -> CliResult {
    let model = load(&a.model)?;
    let za = model.latent(a.from).map_err(sdf_err(&a.model))?;
    let zb = model.latent(a.to).map_err(sdf_err(&a.model))?;
    let ex = Extraction { resolution: a.res, ..Extraction::default() };
    let it = interpolate(&model, za, zb, a.steps, &ex).map_err(sdf_err(&a.model))?;
    create_dir(&a.out)?;
    for (i, m) in it.meshes.iter().enumerate() {
        if let Some(m) = m {
            crate::output::write_mesh(&a.out.join(format!("step-{i:02}.obj")), m)?;
        }
    }
    let table = it.table();
    write_text(a.out.join("genus.txt"), &table)?;
    let summary = serde_json::json!({
        "from": a.from, "to": a.to, "steps": it.steps, "genus_changes": it.genus_changes(),
    });
    write_text(
        a.out.join("genus.json"),
        &serde_json::to_string_pretty(&summary).map_err(CliError::json)?,
    )?;
    if json {
        return print_json(&summary);
    }
    println!(
        "{} -> {} in {} steps ({}³):\n{table}",
        model.shapes[a.from].name, model.shapes[a.to].name, a.steps, a.res
    );
    let changes = it.genus_changes();
    if changes.is_empty() {
        println!("the genus is the same at every step");
    } else {
        println!("the genus changes at steps {changes:?}");
    }
    Ok(())
}

fn run_path(a: &PathArgs, json: bool) -> CliResult {
    if !a.keep_genus {
        return Err(CliError::Usage(
            "sdf path: only genus-keeping paths are searched: pass --keep-genus".into(),
        ));
    }
    let model = load(&a.model)?;
    let za = model.latent(a.from).map_err(sdf_err(&a.model))?;
    let zb = model.latent(a.to).map_err(sdf_err(&a.model))?;
    let params = PathParams {
        samples_per_segment: a.samples,
        budget: a.budget,
        seed: a.seed,
        extraction: Extraction { resolution: a.res, ..Extraction::default() },
        ..PathParams::default()
    };
    let path = keep_genus_path(&model, za, zb, &params).map_err(sdf_err(&a.model))?;
    create_dir(&a.out)?;
    let table = path.table();
    write_text(a.out.join("path.txt"), &table)?;
    write_text(
        a.out.join("path.json"),
        &serde_json::to_string_pretty(&path).map_err(CliError::json)?,
    )?;
    let ex = params.extraction;
    for (i, s) in path.steps.iter().enumerate() {
        if let Ok(m) = extract(&model, &s.z, &ex) {
            crate::output::write_mesh(&a.out.join(format!("step-{i:02}.obj")), &m)?;
        }
    }
    if json {
        return print_json(&serde_json::to_value(&path).map_err(CliError::json)?);
    }
    let genus = path.target.genus.map_or_else(|| "-".to_string(), |g| g.to_string());
    if path.found {
        println!(
            "found a path keeping genus {genus}: {} waypoints, {} sampled steps, length {:.4} (straight {:.4}), {} extractions",
            path.waypoints.len(),
            path.steps.len(),
            path.length,
            path.straight_length,
            path.extractions
        );
    } else {
        println!(
            "no path keeping genus {genus} was found: {}",
            path.reason.as_deref().unwrap_or("unknown")
        );
    }
    println!("{table}");
    Ok(())
}

/// The `meridian demo` step: a short DeepSDF run on the built-in torus and a cup-like solid
/// (both genus 1), printing each reconstruction's genus and Chamfer distance, the straight
/// interpolation's genus table and the genus-keeping path.
pub fn demo_step() -> CliResult<meridian_neural_sdf::interpolate::Interpolation> {
    use meridian_neural_sdf::testing::{DemoParams, run};
    let p = DemoParams::default();
    super::demo::say!(
        "\n== neural SDF (torus + cup, latent {}, {}x{} network, {} epochs) ==",
        p.architecture.latent_dim,
        p.architecture.layers,
        p.architecture.hidden,
        p.train.epochs
    );
    let r = run(&p).map_err(CliError::demo("neural-sdf"))?;
    super::demo::say!(
        "trained in {:.1} s, loss {:.4} -> {:.4}",
        r.train_seconds,
        r.loss.0,
        r.loss.1
    );
    for s in &r.shapes {
        super::demo::say!(
            "{:<6} {} samples, Chamfer {:.2e}, {}",
            s.name,
            s.samples,
            s.chamfer,
            topology_line(&s.topology)
        );
    }
    super::demo::say!(
        "straight interpolation torus -> cup ({}³):\n{}",
        p.resolution,
        r.interpolation.table()
    );
    match &r.path {
        Ok(path) if path.found => super::demo::say!(
            "genus-keeping path: {} waypoints, length {:.4} (straight {:.4}), every one of {} steps keeps genus {}",
            path.waypoints.len(),
            path.length,
            path.straight_length,
            path.steps.len(),
            path.target.genus.map_or_else(|| "-".to_string(), |g| g.to_string())
        ),
        Ok(path) => super::demo::say!(
            "no genus-keeping path found ({})",
            path.reason.as_deref().unwrap_or("unknown")
        ),
        Err(e) => super::demo::say!("no genus-keeping path searched: {e}"),
    }
    Ok(r.interpolation)
}
