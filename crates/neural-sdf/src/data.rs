//! Training data: shapes normalised together, samples near and away from each surface with their
//! signed distances, all shapes' samples shuffled together.
//!
//! Per shape (the original project's recipe): the mesh is scaled to volume 1 about its surface
//! centroid (open meshes, which have no volume, to a unit bounding box instead) and centred on its
//! bounding box; one common factor then puts every shape inside `[−fit, fit]³`. On the normalised
//! mesh: blue-noise surface samples of radius `r` (mesh-core's sample elimination), `copies`
//! Gaussian-jittered copies of each (σ per coordinate), and uniform samples in `[−1, 1]³`. Signed
//! distances come from the spatial layer: the pseudo-normal sign on closed meshes, the
//! generalized winding number's sign (inside where `w > ½`) on open ones. The samples of all
//! shapes are then shuffled together with a seeded permutation, so no shape is cut short (the
//! original project truncated every shape to the smallest count).

use std::path::Path;

use meridian_inside_outside::SignRule;
use meridian_mesh_core::geometry::{bounding_box, normalize_to_volume};
use meridian_mesh_core::io::npy::{NpyArray, NpyData};
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_mesh_core::sampling::{BlueNoiseTarget, sample_blue_noise};
use meridian_mesh_core::{MeshError, TriMesh};
use rand::Rng;
use rand::seq::SliceRandom;
use rand_distr::{Distribution, Normal};
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};

use crate::error::{NeuralSdfError, Result};

/// How the training samples are drawn.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DataParams {
    /// Blue-noise radius on the normalised surface (0.02).
    pub radius: f64,
    /// Jittered copies of each surface sample (5).
    pub copies: usize,
    /// Standard deviation of the jitter (0.02).
    pub sigma: f64,
    /// Uniform samples in `[−1, 1]³` per surface sample (1.0: as many as surface samples).
    pub uniform_ratio: f64,
    /// Half-size of the cube the shapes are fitted into (0.9, leaving room for extraction).
    pub fit: f64,
    /// Seed of every random choice.
    pub seed: u64,
}

impl Default for DataParams {
    fn default() -> Self {
        Self { radius: 0.02, copies: 5, sigma: 0.02, uniform_ratio: 1.0, fit: 0.9, seed: 0 }
    }
}

/// How a sample's sign was decided.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SignMethod {
    /// Angle-weighted pseudo-normals: the mesh is closed.
    PseudoNormal,
    /// Generalized winding number: the mesh has boundary edges.
    WindingNumber,
}

/// The similarity taking a shape's input coordinates to the normalised cube: `(p − centre)·scale`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Normalisation {
    /// Subtracted first.
    pub centre: [f64; 3],
    /// Then multiplied.
    pub scale: f64,
}

impl Normalisation {
    /// Applies the map to a mesh.
    ///
    /// # Errors
    /// As [`TriMesh::with_positions`].
    pub fn apply(&self, mesh: &TriMesh) -> Result<TriMesh> {
        let c = Vector3::from(self.centre);
        Ok(mesh.with_positions(
            mesh.positions().iter().map(|p| Point3::from((p.coords - c) * self.scale)).collect(),
        )?)
    }

    /// Maps a normalised mesh back to the input coordinates.
    ///
    /// # Errors
    /// As [`TriMesh::with_positions`].
    pub fn invert(&self, mesh: &TriMesh) -> Result<TriMesh> {
        let c = Vector3::from(self.centre);
        Ok(mesh.with_positions(
            mesh.positions().iter().map(|p| Point3::from(p.coords / self.scale + c)).collect(),
        )?)
    }
}

/// What was sampled of one shape.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShapeInfo {
    /// A name (the file stem).
    pub name: String,
    /// Input → normalised cube.
    pub normalisation: Normalisation,
    /// The sign rule used.
    pub sign: SignMethod,
    /// Blue-noise surface samples.
    pub surface_samples: usize,
    /// All samples of the shape (surface, jittered, uniform).
    pub samples: usize,
}

/// The samples of every shape, shuffled together.
#[derive(Clone, Debug, PartialEq)]
pub struct TrainingData {
    /// `[n, 3]` positions in the normalised cube (f32, as the network sees them).
    pub points: Vec<[f32; 3]>,
    /// Signed distances, negative inside.
    pub sdf: Vec<f32>,
    /// The shape index of each sample.
    pub shape: Vec<u32>,
    /// Per shape.
    pub shapes: Vec<ShapeInfo>,
}

impl TrainingData {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.sdf.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.sdf.is_empty()
    }

    /// Writes `DIR/points.npy` (`[n, 3]`), `sdf.npy`, `shape.npy` and `shapes.json`, so a run can
    /// be repeated on exactly these samples.
    ///
    /// # Errors
    /// [`NeuralSdfError::Io`] or a mesh-core write error.
    pub fn save(&self, dir: &Path) -> Result<()> {
        std::fs::create_dir_all(dir)
            .map_err(|source| NeuralSdfError::Io { path: dir.to_path_buf(), source })?;
        let pts = self.points.iter().flat_map(|p| p.map(f64::from)).collect();
        NpyArray { shape: vec![self.len(), 3], data: NpyData::F64(pts) }
            .write(dir.join("points.npy"))?;
        let sdf = self.sdf.iter().map(|&s| f64::from(s)).collect();
        NpyArray { shape: vec![self.len()], data: NpyData::F64(sdf) }.write(dir.join("sdf.npy"))?;
        let shape = self.shape.iter().map(|&s| i64::from(s)).collect();
        NpyArray { shape: vec![self.len()], data: NpyData::I64(shape) }
            .write(dir.join("shape.npy"))?;
        let json = serde_json::to_string_pretty(&self.shapes).map_err(|e| {
            NeuralSdfError::InvalidArgument(format!("cannot serialise the shape list: {e}"))
        })?;
        let path = dir.join("shapes.json");
        std::fs::write(&path, json).map_err(|source| NeuralSdfError::Io { path, source })
    }

    /// Reads what [`TrainingData::save`] wrote.
    ///
    /// # Errors
    /// [`NeuralSdfError::BadFile`] for arrays of mismatched lengths or shape indices out of range.
    pub fn load(dir: &Path) -> Result<Self> {
        let path = dir.join("shapes.json");
        let text = std::fs::read_to_string(&path)
            .map_err(|source| NeuralSdfError::Io { path: path.clone(), source })?;
        let shapes: Vec<ShapeInfo> = serde_json::from_str(&text)
            .map_err(|e| NeuralSdfError::BadFile { path, reason: e.to_string() })?;
        let points = NpyArray::read(dir.join("points.npy"))?;
        let sdf = NpyArray::read(dir.join("sdf.npy"))?;
        let shape = NpyArray::read(dir.join("shape.npy"))?;
        let n = sdf.data.len();
        let bad = |reason: String| NeuralSdfError::BadFile { path: dir.to_path_buf(), reason };
        if points.shape != [n, 3] || shape.data.len() != n {
            return Err(bad(format!(
                "points {:?}, sdf [{n}] and shape [{}] arrays do not match",
                points.shape,
                shape.data.len()
            )));
        }
        let shape: Vec<u32> = match shape.data {
            NpyData::I64(v) => v
                .into_iter()
                .map(|s| u32::try_from(s).ok().filter(|&s| (s as usize) < shapes.len()))
                .collect::<Option<_>>()
                .ok_or_else(|| bad(format!("a shape index is outside 0..{}", shapes.len())))?,
            NpyData::F64(_) => return Err(bad("shape.npy must hold integers".into())),
        };
        let p = points.data.to_f64();
        Ok(Self {
            points: p.chunks_exact(3).map(|c| [c[0] as f32, c[1] as f32, c[2] as f32]).collect(),
            sdf: sdf.data.to_f64().into_iter().map(|s| s as f32).collect(),
            shape,
            shapes,
        })
    }
}

/// Per-shape normalisations putting every mesh in `[−fit, fit]³` at a common volume.
///
/// # Errors
/// [`NeuralSdfError::InvalidArgument`] for no meshes, [`NeuralSdfError::InvalidParameter`] for a
/// bad `fit`; mesh-core's errors for a
/// degenerate mesh (all vertices coinciding).
pub fn normalise(meshes: &[TriMesh], fit: f64) -> Result<Vec<Normalisation>> {
    if meshes.is_empty() {
        return Err(NeuralSdfError::InvalidArgument("no meshes to train on".into()));
    }
    if !(fit > 0.0 && fit <= 1.0) {
        return Err(NeuralSdfError::InvalidParameter {
            name: "fit",
            reason: format!("fit must be in (0, 1], got {fit}"),
        });
    }
    let mut maps = Vec::with_capacity(meshes.len());
    let mut extent: f64 = 0.0;
    for mesh in meshes {
        let b = bounding_box(mesh);
        let size = b.extent().max();
        if !(size > 0.0 && size.is_finite()) {
            return Err(MeshError::InvalidArgument(
                "a mesh whose vertices all coincide has no shape to learn".into(),
            )
            .into());
        }
        // Volume 1 when the mesh encloses one, else a unit bounding box.
        let scale = if mesh.topology().is_closed() {
            let scaled = normalize_to_volume(mesh, 1.0)?;
            bounding_box(&scaled).extent().max() / size
        } else {
            1.0 / size
        };
        let centre = b.center();
        extent = extent.max(b.extent().max() * scale / 2.0);
        maps.push(Normalisation { centre: centre.coords.into(), scale });
    }
    let common = fit / extent;
    for m in &mut maps {
        m.scale *= common;
    }
    Ok(maps)
}

/// Signed distances to `mesh` at `points` through the spatial layer's one sign rule
/// ([`meridian_inside_outside::signed_distances`]: pseudo-normal sign when closed and
/// consistently oriented, winding-number sign otherwise). Returns the values and the rule used.
///
/// # Errors
/// Inside-outside errors (an empty mesh, non-finite queries).
pub fn signed_distances(mesh: &TriMesh, points: &[Point3<f64>]) -> Result<(Vec<f64>, SignMethod)> {
    let (rows, rule) = meridian_inside_outside::signed_distances(mesh, points)?;
    Ok((rows.into_iter().map(|s| s.distance).collect(), rule.into()))
}

impl From<SignRule> for SignMethod {
    fn from(rule: SignRule) -> Self {
        match rule {
            SignRule::PseudoNormal => Self::PseudoNormal,
            SignRule::WindingNumber => Self::WindingNumber,
        }
    }
}

/// Samples every mesh (see the module documentation) and shuffles them together.
///
/// # Errors
/// [`NeuralSdfError::InvalidParameter`] for bad parameters or a sample count beyond
/// `max_samples`; mesh-core errors for empty or zero-area meshes.
pub fn build(
    meshes: &[TriMesh],
    names: &[String],
    params: &DataParams,
    max_samples: usize,
) -> Result<TrainingData> {
    let bad = |name, reason: String| Err(NeuralSdfError::InvalidParameter { name, reason });
    if !(params.radius > 0.0 && params.radius.is_finite()) {
        return bad("radius", format!("sample radius must be positive, got {}", params.radius));
    }
    if !(params.sigma >= 0.0 && params.sigma.is_finite()) || params.copies > 1000 {
        return bad(
            "sigma",
            format!(
                "jitter needs σ ≥ 0 and at most 1000 copies, got σ = {}, {} copies",
                params.sigma, params.copies
            ),
        );
    }
    if !(params.uniform_ratio >= 0.0 && params.uniform_ratio <= 100.0) {
        return bad(
            "uniform_ratio",
            format!("uniform ratio must be in [0, 100], got {}", params.uniform_ratio),
        );
    }
    let maps = normalise(meshes, params.fit)?;
    let mut points = Vec::new();
    let mut sdf = Vec::new();
    let mut shape = Vec::new();
    let mut shapes = Vec::new();
    for (s, (mesh, map)) in meshes.iter().zip(&maps).enumerate() {
        let normalised = map.apply(mesh)?;
        let seed = params.seed.wrapping_add(s as u64);
        let surface = sample_blue_noise(&normalised, BlueNoiseTarget::Radius(params.radius), seed)?;
        let n_uniform = (surface.len() as f64 * params.uniform_ratio).round() as usize;
        let total = surface.len() * (1 + params.copies) + n_uniform;
        if points.len() + total > max_samples {
            return bad(
                "radius",
                format!(
                    "{} samples exceed the limit of {max_samples}; raise the radius",
                    points.len() + total
                ),
            );
        }
        let mut rng = Pcg64::new(u128::from(seed), 0x5eed_da7a);
        let jitter =
            Normal::new(0.0, params.sigma).map_err(|e| NeuralSdfError::InvalidParameter {
                name: "sigma",
                reason: format!("jitter σ {}: {e}", params.sigma),
            })?;
        let mut pts: Vec<Point3<f64>> = Vec::with_capacity(total);
        pts.extend(surface.iter().map(|s| s.point));
        for _ in 0..params.copies {
            for s in &surface {
                let d = Vector3::from_fn(|_, _| jitter.sample(&mut rng));
                pts.push(s.point + d);
            }
        }
        for _ in 0..n_uniform {
            pts.push(Point3::from(Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0))));
        }
        // The network sees f32 positions: distances are taken at exactly those.
        let pts: Vec<Point3<f64>> = pts.iter().map(|p| p.map(|c| f64::from(c as f32))).collect();
        let (d, sign) = signed_distances(&normalised, &pts)?;
        points.extend(pts.iter().map(|p| [p.x as f32, p.y as f32, p.z as f32]));
        sdf.extend(d.iter().map(|&d| d as f32));
        shape.extend(std::iter::repeat_n(s as u32, pts.len()));
        shapes.push(ShapeInfo {
            name: names.get(s).cloned().unwrap_or_else(|| format!("shape{s}")),
            normalisation: *map,
            sign,
            surface_samples: surface.len(),
            samples: pts.len(),
        });
    }
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.shuffle(&mut Pcg64::new(u128::from(params.seed), 0x5u128 << 64));
    Ok(TrainingData {
        points: order.iter().map(|&i| points[i]).collect(),
        sdf: order.iter().map(|&i| sdf[i]).collect(),
        shape: order.iter().map(|&i| shape[i]).collect(),
        shapes,
    })
}
