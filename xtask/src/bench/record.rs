//! One stored benchmark result per case (`docs/bench/<case>.json`): what `docs/benchmarks.md`
//! is rendered from, so that re-running some cases keeps the others' rows.

use std::path::Path;

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use super::Measured;
use super::cases::Case;

/// A side's outcome: its measurement, or why it did not run.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    /// It ran.
    Ok(Measured),
    /// It did not run (first line of the error).
    Err(String),
}

impl From<Result<Measured, String>> for Outcome {
    fn from(r: Result<Measured, String>) -> Self {
        match r {
            Ok(m) => Self::Ok(m),
            Err(e) => Self::Err(e),
        }
    }
}

impl Outcome {
    /// The measurement, if any.
    pub fn measured(&self) -> Option<&Measured> {
        match self {
            Self::Ok(m) => Some(m),
            Self::Err(_) => None,
        }
    }
}

/// One peer's side of a case.
#[derive(Clone, Debug, Deserialize, Serialize)]
pub struct PeerRecord {
    /// Column label (`libigl`, `trimesh`, ...).
    pub label: String,
    /// Its outcome.
    pub result: Outcome,
}

/// Everything one run of one case measured.
#[derive(Clone, Debug, Deserialize, Serialize)]
pub struct Record {
    /// Case name.
    pub case: String,
    /// What is measured.
    pub what: String,
    /// Input description.
    pub input: String,
    /// When (UTC) and the 1-minute load average at the start.
    pub measured: String,
    /// Machine facts.
    pub machine: String,
    /// Timed runs per side.
    pub runs: usize,
    /// Versions of the Python peers.
    pub peer_versions: String,
    /// Ours.
    pub ours: Outcome,
    /// The peers, in case order.
    pub peers: Vec<PeerRecord>,
}

impl Record {
    /// Writes `dir/<case>.json`.
    pub fn store(&self, dir: &Path) -> Result<()> {
        std::fs::create_dir_all(dir)?;
        let path = dir.join(format!("{}.json", self.case));
        std::fs::write(&path, serde_json::to_string_pretty(self)? + "\n")
            .with_context(|| format!("{}", path.display()))
    }
}

/// Every stored record, in the order of `cases` (records of unknown cases last, by name).
pub fn load_all(dir: &Path, cases: &[Case]) -> Result<Vec<Record>> {
    let mut out = Vec::new();
    if dir.is_dir() {
        for entry in std::fs::read_dir(dir)? {
            let path = entry?.path();
            if path.extension().is_some_and(|e| e == "json") {
                let text = std::fs::read_to_string(&path)?;
                let rec: Record = serde_json::from_str(&text)
                    .with_context(|| format!("{}: not a benchmark record", path.display()))?;
                out.push(rec);
            }
        }
    }
    let rank = |r: &Record| cases.iter().position(|c| c.name == r.case).unwrap_or(usize::MAX);
    out.sort_by(|a, b| rank(a).cmp(&rank(b)).then_with(|| a.case.cmp(&b.case)));
    Ok(out)
}

/// The 1-minute load average (`/proc/loadavg`), to judge how noisy a row is.
pub fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next().map(str::to_owned))
        .unwrap_or_else(|| "?".to_owned())
}
