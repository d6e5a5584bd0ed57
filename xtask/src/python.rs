//! `cargo xtask python-test`: builds the Python module `meridian` (crates/python) into a wheel
//! with maturin, installs it into the test venv `target/python-venv` (made from the pinned
//! `crates/python/requirements-test.txt`: maturin, pytest, NumPy, SciPy, Dask and the reference
//! peers libigl, potpourri3d and trimesh), and runs the pytest suite of `crates/python/tests`.
//!
//! The wheel is built in the dev profile by default, the one `cargo test --workspace` has just
//! built, so `.ci/run` compiles the crates under the bindings once; `--release` builds the
//! optimised wheel a user installs. `cargo xtask bench` installs that one ([`install`]) for
//! its `meridian (Python)` rows (`xtask/py/bench_python.py`, [`BENCH_SCRIPT`]).

use std::path::PathBuf;
use std::process::Command;

use anyhow::{Context, Result, bail};

use crate::venv;

/// The peer script of the benchmark rows that time Meridian through its Python module; it runs
/// in the test venv with the release wheel instead of the peers' venv.
pub const BENCH_SCRIPT: &str = "bench_python.py";

/// `cargo xtask python-test` options.
#[derive(clap::Args, Debug, Default)]
pub struct Args {
    /// Build the wheel in the release profile instead of the dev one.
    #[arg(long)]
    pub release: bool,
    /// Arguments passed on to pytest (after `--`), e.g. `-- -k heat -x`.
    #[arg(last = true)]
    pub pytest: Vec<String>,
}

/// The cargo target directory (`CARGO_TARGET_DIR` when set, else the workspace's `target/`).
fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map_or_else(|| crate::workspace_root().join("target"), PathBuf::from)
}

/// Builds the wheel in `profile` and installs it into the test venv; returns the venv's Python.
pub fn install(profile: &str) -> Result<PathBuf> {
    let root = crate::workspace_root();
    let crate_dir = root.join("crates/python");
    let py = venv::python_in(
        &root.join("target/python-venv"),
        &crate_dir.join("requirements-test.txt"),
    )?;
    let bin = py.parent().context("venv python has no directory")?;
    let wheels = target_dir().join("wheels");
    // A wheel left from an earlier build would be installed beside the new one's name.
    if wheels.exists() {
        std::fs::remove_dir_all(&wheels).with_context(|| format!("{}", wheels.display()))?;
    }
    eprintln!("building the meridian wheel ({profile} profile)");
    venv::run(
        Command::new(bin.join("maturin"))
            .args(["build", "--quiet", "--profile", profile, "--manifest-path"])
            .arg(crate_dir.join("Cargo.toml"))
            .arg("--out")
            .arg(&wheels)
            .arg("--interpreter")
            .arg(&py),
    )?;
    let wheel = std::fs::read_dir(&wheels)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .find(|p| p.extension().is_some_and(|x| x == "whl"))
        .with_context(|| format!("maturin wrote no wheel into {}", wheels.display()))?;
    venv::run(
        Command::new(&py)
            .args(["-m", "pip", "install", "--quiet", "--force-reinstall", "--no-deps"])
            .arg(&wheel),
    )?;
    Ok(py)
}

/// Builds and installs the wheel, then runs pytest; `Ok(false)` when a test failed.
pub fn run(args: &Args) -> Result<bool> {
    let crate_dir = crate::workspace_root().join("crates/python");
    let py = install(if args.release { "release" } else { "dev" })?;
    let status = Command::new(&py)
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider"])
        .arg(crate_dir.join("tests"))
        .args(&args.pytest)
        .current_dir(&crate_dir)
        .status()
        .context("cannot start pytest")?;
    match status.code() {
        Some(0) => Ok(true),
        // pytest's "no tests collected": a suite that ran nothing is a failure here.
        Some(5) => bail!("pytest collected no tests in {}", crate_dir.join("tests").display()),
        _ => Ok(false),
    }
}
