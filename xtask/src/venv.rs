//! The Python virtual environment of the peers (`target/peers-venv`), made on first use from the
//! pinned `xtask/py/requirements.txt`.

use std::path::PathBuf;
use std::process::Command;

use anyhow::{Context, Result, bail};

/// Path of the venv's Python, creating the venv and installing the pinned packages if needed.
/// Reinstalls when `requirements.txt` changed since the last install.
pub fn python() -> Result<PathBuf> {
    let root = crate::workspace_root();
    let venv = root.join("target/peers-venv");
    let py = venv.join("bin/python");
    let req = root.join("xtask/py/requirements.txt");
    let stamp = venv.join("requirements.installed");
    if !py.exists() {
        eprintln!("creating {}", venv.display());
        run(Command::new("python3").args(["-m", "venv"]).arg(&venv))?;
    }
    let wanted = std::fs::read_to_string(&req).with_context(|| format!("{}", req.display()))?;
    if std::fs::read_to_string(&stamp).ok().as_deref() != Some(wanted.as_str()) {
        eprintln!("installing the pinned peers from {}", req.display());
        run(Command::new(&py).args(["-m", "pip", "install", "--quiet", "-r"]).arg(&req))?;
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
