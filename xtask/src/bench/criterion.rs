//! Our criterion benches (`benches/`, package `meridian-benches`): run them and read their medians
//! from `target/criterion/**/new/estimates.json`.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result};

/// Runs `cargo bench -p meridian-benches` (the bench profile shares `target/release` with the
/// xtask's own build).
pub fn run_benches() -> Result<()> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    crate::venv::run(
        Command::new(cargo)
            .args(["bench", "--quiet", "-p", "meridian-benches"])
            .current_dir(crate::workspace_root()),
    )
}

/// `(benchmark id, median seconds)` of every criterion result under `dir`, sorted by id.
pub fn medians(dir: &Path) -> Result<Vec<(String, f64)>> {
    let mut files = Vec::new();
    find(dir, &mut files);
    let mut out = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(&f)?;
        let v: serde_json::Value =
            serde_json::from_str(&text).with_context(|| format!("{}", f.display()))?;
        let ns = v["median"]["point_estimate"]
            .as_f64()
            .with_context(|| format!("{}: no median", f.display()))?;
        // <dir>/<group>/<bench>/new/estimates.json → "group/bench".
        let id = f
            .parent()
            .and_then(Path::parent)
            .and_then(|p| p.strip_prefix(dir).ok())
            .map(|p| p.display().to_string())
            .unwrap_or_default();
        out.push((id, ns * 1e-9));
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    Ok(out)
}

fn find(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else { return };
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() {
            find(&p, out);
        } else if p.ends_with("new/estimates.json") {
            out.push(p);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_median_of_each_benchmark() -> Result<()> {
        let dir = std::env::temp_dir().join(format!("xtask-criterion-{}", std::process::id()));
        let new = dir.join("core_1M/face_areas/new");
        std::fs::create_dir_all(&new)?;
        std::fs::create_dir_all(dir.join("core_1M/face_areas/base"))?;
        std::fs::write(
            new.join("estimates.json"),
            r#"{"mean":{"point_estimate":3.0e6},"median":{"point_estimate":2.5e6}}"#,
        )?;
        std::fs::write(
            dir.join("core_1M/face_areas/base/estimates.json"),
            r#"{"median":{"point_estimate":1.0}}"#,
        )?;
        assert_eq!(medians(&dir)?, vec![("core_1M/face_areas".to_owned(), 2.5e-3)]);
        std::fs::remove_dir_all(&dir)?;
        Ok(())
    }
}
