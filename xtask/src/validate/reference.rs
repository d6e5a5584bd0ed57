//! Reading the committed reference dumps: `manifest.json` and `<mesh>/<area>.json` with their
//! `.npy` files.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use serde::Deserialize;

use crate::npy;

/// `testdata/reference/manifest.json` (the parts validate needs).
#[derive(Debug, Deserialize)]
pub struct Manifest {
    /// Per mesh: where it came from and its size.
    pub meshes: BTreeMap<String, MeshEntry>,
}

/// One mesh of the manifest.
#[derive(Debug, Deserialize)]
pub struct MeshEntry {
    /// `procedural` or `dev:<relative path>`.
    pub source: String,
    /// Vertex count of Meridian's mesh when the dumps were made.
    pub n_vertices: usize,
    /// Face count of Meridian's mesh when the dumps were made.
    pub n_faces: usize,
}

/// One quantity of `<mesh>/<area>.json`.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Quantity {
    /// An exact integer; `None` when the peer had no answer.
    Count {
        /// The value.
        value: Option<i64>,
    },
    /// A real number.
    Scalar {
        /// The value.
        value: f64,
    },
    /// A short array kept in the json.
    Array {
        /// The values.
        values: Vec<f64>,
    },
    /// One row per element, in full or as a seeded sample plus statistics.
    PerElement {
        /// Element count.
        n: usize,
        /// Values per element.
        width: usize,
        /// `full` or `sampled`.
        form: String,
        /// Values file (all rows, or the sampled rows).
        file: String,
        /// Indices of the sampled rows.
        index_file: Option<String>,
        /// Statistics over all finite values.
        stats: Stats,
    },
    /// A sparse matrix: COO triplets of all rows or of sampled rows.
    Sparse {
        /// Rows, columns.
        shape: [usize; 2],
        /// Stored non-zeros.
        nnz: usize,
        /// Frobenius norm of the whole matrix.
        frobenius: f64,
        /// `full` or `sampled`.
        form: String,
        /// Sampled rows (absent in full form).
        rows: Option<Vec<usize>>,
        /// Triplets file (nnz×3: row, col, value).
        file: String,
    },
}

/// Summary statistics of a per-element quantity (finite values only).
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq)]
pub struct Stats {
    /// Σ.
    pub sum: f64,
    /// Minimum.
    pub min: f64,
    /// Maximum.
    pub max: f64,
    /// Mean.
    pub mean: f64,
    /// Euclidean norm of all values.
    pub l2: f64,
    /// Count of NaN/infinite values.
    #[serde(default)]
    pub nonfinite: usize,
}

#[derive(Deserialize)]
struct AreaFile {
    quantities: BTreeMap<String, Quantity>,
}

/// The references of one mesh, all areas merged.
#[derive(Debug, Default)]
pub struct MeshRefs {
    /// Folder of the dumps.
    pub dir: PathBuf,
    /// Quantity name → reference.
    pub quantities: BTreeMap<String, Quantity>,
}

impl MeshRefs {
    /// Reads every `<area>.json` in `dir`.
    pub fn load(dir: &Path) -> Result<Self> {
        let mut quantities = BTreeMap::new();
        if dir.is_dir() {
            let mut files: Vec<PathBuf> = std::fs::read_dir(dir)?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|e| e == "json"))
                .collect();
            files.sort();
            for f in files {
                let text = std::fs::read_to_string(&f)?;
                let area: AreaFile =
                    serde_json::from_str(&text).with_context(|| format!("{}", f.display()))?;
                quantities.extend(area.quantities);
            }
        }
        Ok(Self { dir: dir.to_path_buf(), quantities })
    }

    /// Reads a `.npy` file of this mesh's folder.
    pub fn array(&self, file: &str) -> Result<npy::Array> {
        npy::read(&self.dir.join(file))
    }
}

/// Reads the manifest of `root` (`testdata/reference`).
pub fn manifest(root: &Path) -> Result<Manifest> {
    let p = root.join("manifest.json");
    let text =
        std::fs::read_to_string(&p).with_context(|| format!("{}: cannot read", p.display()))?;
    serde_json::from_str(&text).with_context(|| format!("{}: bad manifest", p.display()))
}
