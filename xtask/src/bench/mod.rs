//! `cargo xtask bench`: runs every case of [`cases::CASES`] for us and for each peer, in one run
//! on the same inputs, and writes `docs/benchmarks.md`.
//!
//! Each side of each case runs in its own child process (ours: `xtask bench-case NAME`, peers:
//! `xtask/py/bench_<area>.py CASE`), so the peak RSS is that case's; times are the median of
//! several runs after one warm-up, and ratios come from the same run.

pub mod cases;
pub mod criterion;
pub mod data;
pub mod deformation;
pub mod fairing;
pub mod geodesics;
pub mod inside;
pub mod neural_sdf;
pub mod param;
mod plots;
pub mod python;
pub mod record;
pub mod registration;
pub mod remeshing;
mod report;
pub mod spatial;

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};
use serde::{Deserialize, Serialize};

use cases::{CASES, Input};

/// Options of `cargo xtask bench`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Timed runs per case and side (after one warm-up).
    #[arg(long, default_value_t = 5)]
    pub runs: usize,
    /// Only cases whose name contains one of these strings.
    #[arg(long = "case")]
    pub cases: Vec<String>,
    /// Print the report instead of writing docs/benchmarks.md (and keep docs/bench/ as it is).
    #[arg(long)]
    pub dry_run: bool,
    /// Run nothing: re-render docs/benchmarks.md from the stored records in docs/bench/.
    #[arg(long)]
    pub render: bool,
    /// Also run our criterion benches (`benches/`) and list their medians.
    #[arg(long)]
    pub criterion: bool,
}

/// Options of the internal `bench-case` task.
#[derive(clap::Args, Debug)]
pub struct CaseArgs {
    /// Case name.
    pub name: String,
    /// Input file.
    pub input: PathBuf,
    /// Timed runs.
    pub runs: usize,
}

/// What one side of one case printed.
#[derive(Clone, Debug, Default, Deserialize, Serialize)]
pub struct Measured {
    /// Seconds per run.
    pub times: Vec<f64>,
    /// Peak resident set of the process, KiB.
    pub peak_rss_kib: Option<u64>,
}

impl Measured {
    /// Median time, seconds.
    pub fn median(&self) -> Option<f64> {
        let mut t = self.times.clone();
        t.sort_by(f64::total_cmp);
        match t.len() {
            0 => None,
            n if n % 2 == 1 => Some(t[n / 2]),
            n => Some(0.5 * (t[n / 2 - 1] + t[n / 2])),
        }
    }
}

/// Runs our side of a case in this process and prints its JSON (called as a child).
pub fn run_case(args: &CaseArgs) -> Result<()> {
    let case = CASES
        .iter()
        .find(|c| c.name == args.name)
        .with_context(|| format!("no case {}", args.name))?;
    let setup =
        case.ours.with_context(|| format!("case {} has no Meridian side yet", case.name))?;
    let mut timed = setup(&args.input)?;
    timed()?;
    let mut times = Vec::with_capacity(args.runs);
    for _ in 0..args.runs {
        let t0 = std::time::Instant::now();
        timed()?;
        times.push(t0.elapsed().as_secs_f64());
    }
    let m = Measured { times, peak_rss_kib: peak_rss_kib() };
    println!("{}", serde_json::to_string(&m)?);
    Ok(())
}

/// `VmHWM` of this process from `/proc/self/status`.
fn peak_rss_kib() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn parse_child(mut cmd: Command) -> Result<Measured> {
    let out = cmd.output().with_context(|| format!("cannot start {cmd:?}"))?;
    if !out.status.success() {
        bail!("{cmd:?} failed: {}", String::from_utf8_lossy(&out.stderr).trim());
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let last = text.lines().last().unwrap_or_default();
    serde_json::from_str(last).with_context(|| format!("{cmd:?} printed no result JSON"))
}

/// Runs the benchmark, stores one record per case in `docs/bench/<case>.json` and re-renders
/// `docs/benchmarks.md` from every stored record, so a run of a few cases (`--case`) keeps the
/// rows of the others (each row says when it was measured).
pub fn run(args: &Args) -> Result<()> {
    let root = crate::workspace_root();
    let dir = root.join("docs/bench");
    if !args.render {
        let data = data::million_faces()?;
        let py = crate::venv::python()?;
        let exe = std::env::current_exe()?;
        let peers_versions = versions(&py);
        let mut meridian_py: Option<PathBuf> = None;
        for case in CASES.iter().filter(|c| {
            args.cases.is_empty() || args.cases.iter().any(|n| c.name.contains(n.as_str()))
        }) {
            let input = match case.input {
                Input::Obj1M => data.obj.clone(),
                Input::Ply1M => data.ply.clone(),
                Input::Dev(rel) => crate::inputs::dev_dir().join(rel),
                Input::Synthetic(name) => PathBuf::from(name),
            };
            eprintln!("bench {}: {}", case.name, input.display());
            let load = record::load_average();
            let ours = match case.ours {
                None => Err("not in Meridian yet".to_owned()),
                Some(_) => {
                    let mut cmd = Command::new(&exe);
                    cmd.arg("bench-case").arg(case.name).arg(&input).arg(args.runs.to_string());
                    parse_child(cmd).map_err(|e| format!("{e:#}"))
                }
            };
            let mut peers = Vec::new();
            for p in case.peers {
                let interpreter = if p.script == crate::python::BENCH_SCRIPT {
                    // Built once per run, on first use: only runs with such a row pay for it.
                    match &meridian_py {
                        Some(py) => py.clone(),
                        None => {
                            let py = crate::python::install("release")?;
                            meridian_py = Some(py.clone());
                            py
                        }
                    }
                } else {
                    py.clone()
                };
                let mut cmd = Command::new(&interpreter);
                cmd.arg(root.join("xtask/py").join(p.script))
                    .arg(p.case)
                    .arg(&input)
                    .arg(args.runs.to_string());
                peers.push(record::PeerRecord {
                    label: p.label.to_owned(),
                    result: parse_child(cmd).map_err(|e| format!("{e:#}")).into(),
                });
            }
            let rec = record::Record {
                case: case.name.to_owned(),
                what: case.what.to_owned(),
                input: input_label(&input, &data),
                measured: format!("{} (load {load})", report::today()),
                machine: report::machine(),
                runs: args.runs,
                peer_versions: peers_versions.clone(),
                ours: ours.into(),
                peers,
            };
            if args.dry_run {
                print!("{}", report::markdown(&[rec]));
            } else {
                rec.store(&dir)?;
            }
        }
        if args.dry_run {
            return Ok(());
        }
    }
    let records = record::load_all(&dir, CASES)?;
    let mut md = report::markdown(&records);
    std::fs::write(dir.join("ratios.svg"), plots::ratios_svg(&records))?;
    std::fs::write(dir.join("scaling.svg"), plots::scaling_svg(&records))?;
    md.push_str(
        "\n## Plots\n\nPeer time / Meridian time per case (right of 1×: Meridian is faster):\n\n\
         ![ratios](bench/ratios.svg)\n\nTime against mesh size for the operations measured at \
         several sizes:\n\n![scaling](bench/scaling.svg)\n",
    );
    if args.criterion {
        criterion::run_benches()?;
        md.push_str(&report::criterion_table(&criterion::medians(&root.join("target/criterion"))?));
    }
    let out = root.join("docs/benchmarks.md");
    std::fs::write(&out, md)?;
    eprintln!("wrote {}", out.display());
    Ok(())
}

/// File name of a case's input, with the size of the generated million-face mesh.
fn input_label(input: &Path, data: &data::BenchData) -> String {
    let file = input.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
    if *input == data.obj || *input == data.ply {
        format!("{file} ({} faces, {})", data.n_faces, data.origin)
    } else {
        file
    }
}

fn versions(py: &Path) -> String {
    let out = Command::new(py)
        .args(["-c", "import importlib.metadata as m; print(', '.join(p + ' ' + m.version(p) for p in ['libigl', 'trimesh', 'numpy', 'scipy', 'robust-laplacian', 'open3d-cpu', 'potpourri3d', 'pygeodesic', 'pymeshlab', 'torch']))"])
        .output();
    out.map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned()).unwrap_or_default()
}
