//! Python virtual environments made on first use from pinned requirements: the peers'
//! (`target/peers-venv`, from `xtask/py/requirements.txt`) and the bindings' test environment
//! (`target/python-venv`, from `crates/python/requirements-test.txt`, see [`crate::python`]).

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};

/// Path of the peers' venv's Python, creating the venv and installing the pinned packages if
/// needed. Reinstalls when `requirements.txt` changed since the last install.
pub fn python() -> Result<PathBuf> {
    let root = crate::workspace_root();
    python_in(&root.join("target/peers-venv"), &root.join("xtask/py/requirements.txt"))
}

/// Path of the Python of the venv `venv`, made with `python3 -m venv` when missing and given the
/// pinned packages of `req` whenever that file changed since its last install (a stamp file in
/// the venv remembers what was installed).
pub fn python_in(venv: &Path, req: &Path) -> Result<PathBuf> {
    let py = venv.join("bin/python");
    let stamp = venv.join("requirements.installed");
    if !py.exists() {
        eprintln!("creating {}", venv.display());
        run(Command::new("python3").args(["-m", "venv"]).arg(venv))?;
    }
    let wanted = std::fs::read_to_string(req).with_context(|| format!("{}", req.display()))?;
    if std::fs::read_to_string(&stamp).ok().as_deref() != Some(wanted.as_str()) {
        eprintln!("installing the pinned packages of {}", req.display());
        run(Command::new(&py).args(["-m", "pip", "install", "--quiet", "-r"]).arg(req))?;
        std::fs::write(&stamp, wanted)?;
    }
    Ok(py)
}

/// Runs a command, failing on a non-zero status.
pub fn run(cmd: &mut Command) -> Result<()> {
    let status = cmd.status().with_context(|| format!("cannot start {cmd:?}"))?;
    if !status.success() {
        bail!("{cmd:?} failed with {status}");
    }
    Ok(())
}
