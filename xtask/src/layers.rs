//! `cargo xtask layers`: the layer table of `docs/ARCHITECTURE.md` as a check.
//!
//! Reads the workspace's dependency graph from `cargo metadata` and the layer of every crate
//! directory from the table's rows (`| L2 | `fairing`, `geodesics` | … |`), and fails when
//!
//! - a workspace crate is missing from the table (every crate must have a layer);
//! - a crate depends (normal, build or dev dependency) on a workspace crate that is not in a lower
//!   layer, unless the pair is listed under the page's "Allowed sideways dependencies" heading as
//!   a bullet `` - `from` → `to` ``;
//! - a source file of `crates/` outside `crates/operators` names faer's sparse factorisations
//!   (the solver layer is the only place that calls them).
//!
//! Rows of the `dev` layer (xtask, benches) may depend on anything.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};
use serde_json::Value;

/// The layer order: a crate may depend on crates in earlier layers only.
const LAYERS: [&str; 6] = ["L0", "L1", "L2", "L3", "L4", "dev"];

/// Names that only the solver layer may use (faer's sparse Cholesky and LU entry points).
const SOLVER_ONLY: [&str; 4] = [
    "sparse::linalg::cholesky",
    "factorize_symbolic_cholesky",
    "factorize_numeric_llt",
    "sparse::linalg::lu",
];

/// `cargo xtask layers` options.
#[derive(clap::Args, Debug, Default)]
pub struct Args {}

/// What the architecture page says: layer of each crate directory, allowed sideways pairs.
#[derive(Debug, Default, PartialEq)]
pub struct Table {
    /// Crate directory name → index into `LAYERS`.
    pub layer: BTreeMap<String, usize>,
    /// `(from, to)` directory names allowed although `to` is not below `from`.
    pub sideways: Vec<(String, String)>,
}

/// Parses the layer table and the allowed sideways dependencies out of the page's text.
pub fn parse_table(text: &str) -> Result<Table> {
    let mut table = Table::default();
    let mut in_sideways = false;
    for line in text.lines() {
        let trimmed = line.trim();
        if trimmed.starts_with('#') {
            in_sideways = trimmed.to_lowercase().contains("allowed sideways dependencies");
            continue;
        }
        if in_sideways && trimmed.starts_with("- ") {
            let names = backticked(trimmed);
            if names.len() >= 2 && trimmed.contains('→') {
                table.sideways.push((names[0].clone(), names[1].clone()));
            }
            continue;
        }
        let cells: Vec<&str> = trimmed.split('|').map(str::trim).collect();
        // `| L2 | names | package | owns |` splits into ["", "L2", names, ...].
        if cells.len() < 4 || !cells[0].is_empty() {
            continue;
        }
        let Some(layer) = LAYERS.iter().position(|l| *l == cells[1]) else { continue };
        for name in backticked(cells[2]) {
            table.layer.insert(name, layer);
        }
    }
    if table.layer.is_empty() {
        bail!("docs/ARCHITECTURE.md has no layer table (rows `| L0 | `crate` | … |`)");
    }
    Ok(table)
}

/// The `` `quoted` `` words of a line, in order.
fn backticked(s: &str) -> Vec<String> {
    s.split('`').skip(1).step_by(2).map(str::to_string).collect()
}

/// A workspace crate: its directory name and the directory names of the workspace crates it
/// depends on.
#[derive(Debug)]
struct Crate {
    dir: String,
    deps: Vec<String>,
}

/// The workspace crates and their workspace dependencies, from `cargo metadata`.
fn workspace_crates(root: &Path) -> Result<Vec<Crate>> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args(["metadata", "--format-version", "1", "--no-deps", "--offline"])
        .current_dir(root)
        .output()
        .context("running cargo metadata")?;
    if !out.status.success() {
        bail!("cargo metadata failed: {}", String::from_utf8_lossy(&out.stderr));
    }
    let meta: Value = serde_json::from_slice(&out.stdout).context("parsing cargo metadata")?;
    let packages = meta["packages"].as_array().context("cargo metadata: no packages")?;
    let dir_of = |manifest: &str| -> String {
        Path::new(manifest)
            .parent()
            .and_then(Path::file_name)
            .map(|d| d.to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    let by_name: BTreeMap<String, String> = packages
        .iter()
        .filter_map(|p| {
            Some((p["name"].as_str()?.to_string(), dir_of(p["manifest_path"].as_str()?)))
        })
        .collect();
    let mut crates = Vec::new();
    for p in packages {
        let dir = dir_of(p["manifest_path"].as_str().unwrap_or_default());
        let mut deps: Vec<String> = p["dependencies"]
            .as_array()
            .into_iter()
            .flatten()
            .filter_map(|d| by_name.get(d["name"].as_str()?).cloned())
            .filter(|d| *d != dir)
            .collect();
        deps.sort();
        deps.dedup();
        crates.push(Crate { dir, deps });
    }
    crates.sort_by(|a, b| a.dir.cmp(&b.dir));
    Ok(crates)
}

/// Rust sources under `dir`, recursively (skipping `target`).
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
    for entry in std::fs::read_dir(dir).with_context(|| format!("reading {}", dir.display()))? {
        let path = entry?.path();
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n == "target") {
                continue;
            }
            rust_files(&path, out)?;
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
    Ok(())
}

/// Every violation of the layer rules, one line each (empty when the workspace follows them).
pub fn violations(root: &Path) -> Result<Vec<String>> {
    let text = std::fs::read_to_string(root.join("docs/ARCHITECTURE.md"))
        .context("reading docs/ARCHITECTURE.md")?;
    let table = parse_table(&text)?;
    let mut problems = Vec::new();
    for c in workspace_crates(root)? {
        let Some(&own) = table.layer.get(&c.dir) else {
            problems.push(format!(
                "crate `{}` has no row in docs/ARCHITECTURE.md's layer table: add it to its layer",
                c.dir
            ));
            continue;
        };
        if LAYERS[own] == "dev" {
            continue;
        }
        for d in &c.deps {
            let allowed = table.sideways.iter().any(|(a, b)| a == &c.dir && b == d);
            match table.layer.get(d) {
                Some(&theirs) if theirs < own || allowed => {}
                Some(&theirs) => problems.push(format!(
                    "`{}` ({}) depends on `{d}` ({}), which is not below it: move the shared code \
                     down, or list `{}` → `{d}` under \"Allowed sideways dependencies\" with the \
                     issue that allows it",
                    c.dir, LAYERS[own], LAYERS[theirs], c.dir
                )),
                None => problems.push(format!(
                    "`{}` depends on `{d}`, which has no row in the layer table",
                    c.dir
                )),
            }
        }
    }
    let mut files = Vec::new();
    // The library crates only: the dev tools (xtask, benches) may call anything.
    rust_files(&root.join("crates"), &mut files)?;
    files.sort();
    let operators = root.join("crates/operators");
    for f in files.iter().filter(|f| !f.starts_with(&operators)) {
        let src = std::fs::read_to_string(f).with_context(|| format!("reading {}", f.display()))?;
        for (i, line) in src.lines().enumerate() {
            if let Some(name) = SOLVER_ONLY.iter().find(|n| line.contains(*n)) {
                let rel = f.strip_prefix(root).unwrap_or(f);
                problems.push(format!(
                    "{}:{}: names faer's `{name}`: sparse factorisations belong to \
                     `operators::solver` (use its solvers instead)",
                    rel.display(),
                    i + 1
                ));
            }
        }
    }
    Ok(problems)
}

/// Runs the check; `Ok(false)` when the workspace breaks a layer rule (each printed).
pub fn run(_args: &Args) -> Result<bool> {
    let root = crate::workspace_root();
    let problems = violations(&root)?;
    for p in &problems {
        println!("layers: {p}");
    }
    if problems.is_empty() {
        println!("layers: every crate depends only on the layers below it");
    }
    Ok(problems.is_empty())
}

#[cfg(test)]
mod tests {
    use super::*;

    const PAGE: &str = "\
| layer | crate | package | owns |
|---|---|---|---|
| L0 | `mesh-core` | `meridian-mesh-core` | mesh |
| L2 | `fairing`, `reconstruction` (planned) | `meridian-<dir>` | algorithms |
| dev | `xtask` | unpublished | tasks |

### Allowed sideways dependencies
- `reconstruction` → `inside-outside` (issue 19)

## Next
- `a` → `b` is not in the list
";

    #[test]
    fn parses_layers_and_sideways_pairs() {
        let t = parse_table(PAGE).expect("table");
        assert_eq!(t.layer["mesh-core"], 0);
        assert_eq!(t.layer["fairing"], 2);
        assert_eq!(t.layer["reconstruction"], 2);
        assert_eq!(t.layer["xtask"], 5);
        // The package column is not read as crate names.
        assert!(!t.layer.contains_key("meridian-mesh-core"));
        assert_eq!(t.sideways, vec![("reconstruction".to_string(), "inside-outside".to_string())]);
    }

    #[test]
    fn a_page_without_a_table_is_an_error() {
        assert!(parse_table("# nothing here\n").is_err());
    }
}
