//! Straight interpolation between two codes, `z(t) = (1 − t) z_a + t z_b`, with the exact
//! topology of every step: the step's mesh by marching cubes, then mesh-core's topology (χ,
//! genus, components, boundary loops).

use std::fmt::Write as _;

use meridian_mesh_core::{MeshError, TriMesh};
use serde::Serialize;

use crate::error::{NeuralSdfError, Result};
use crate::extract::{Extraction, extract};
use crate::model::Model;

/// The topology of one extracted mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct MeshTopology {
    /// Euler characteristic `V − E + F`.
    pub chi: i64,
    /// Total genus; `None` when the mesh is not manifold (or empty).
    pub genus: Option<u32>,
    /// Face-connected components (0 for an empty level set).
    pub components: usize,
    /// Boundary loops (0 when the level set stays inside the grid).
    pub boundary_loops: usize,
    /// Triangles.
    pub faces: usize,
}

impl MeshTopology {
    /// The topology of an empty level set.
    pub const EMPTY: Self =
        Self { chi: 0, genus: None, components: 0, boundary_loops: 0, faces: 0 };

    /// Measures `mesh`.
    pub fn of(mesh: &TriMesh) -> Self {
        let t = mesh.topology();
        Self {
            chi: t.euler_characteristic(),
            genus: t.genus(),
            components: t.components().len(),
            boundary_loops: t.boundary_loops().len(),
            faces: mesh.n_faces(),
        }
    }

    /// Same genus, components and boundary loops (what a genus-keeping path must preserve).
    pub fn same_kind(&self, other: &Self) -> bool {
        self.genus.is_some()
            && self.genus == other.genus
            && self.components == other.components
            && self.boundary_loops == other.boundary_loops
    }
}

/// Extracts code `z` and measures it; an empty level set is a valid answer
/// ([`MeshTopology::EMPTY`], no mesh).
///
/// # Errors
/// As [`extract`] other than an empty level set.
pub fn extract_and_measure(
    model: &Model,
    z: &[f32],
    params: &Extraction,
) -> Result<(Option<TriMesh>, MeshTopology)> {
    match extract(model, z, params) {
        Ok(m) => {
            let t = MeshTopology::of(&m);
            Ok((Some(m), t))
        }
        Err(NeuralSdfError::Mesh(MeshError::Empty { .. })) => Ok((None, MeshTopology::EMPTY)),
        Err(e) => Err(e),
    }
}

/// `(1 − t) a + t b`.
pub fn lerp(a: &[f32], b: &[f32], t: f64) -> Vec<f32> {
    a.iter().zip(b).map(|(x, y)| ((1.0 - t) * f64::from(*x) + t * f64::from(*y)) as f32).collect()
}

/// One step of an interpolation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Step {
    /// Parameter in `[0, 1]`.
    pub t: f64,
    /// Its topology.
    pub topology: MeshTopology,
}

/// The straight interpolation's steps and meshes.
#[derive(Clone, Debug)]
pub struct Interpolation {
    /// Per step, in order.
    pub steps: Vec<Step>,
    /// The mesh of each step (`None` for an empty level set).
    pub meshes: Vec<Option<TriMesh>>,
}

impl Interpolation {
    /// Indices `i` where the genus of step `i` differs from step `i − 1`.
    pub fn genus_changes(&self) -> Vec<usize> {
        (1..self.steps.len())
            .filter(|&i| self.steps[i].topology.genus != self.steps[i - 1].topology.genus)
            .collect()
    }

    /// A plain-text table: one row per step, the steps where the genus changes marked.
    pub fn table(&self) -> String {
        render_table(&self.steps, &self.genus_changes())
    }
}

/// The table of [`Interpolation::table`] for any steps.
pub fn render_table(steps: &[Step], changes: &[usize]) -> String {
    let mut s = String::from("step      t   chi  genus  components  loops   faces\n");
    for (i, st) in steps.iter().enumerate() {
        let t = &st.topology;
        let genus = t.genus.map_or("-".to_string(), |g| g.to_string());
        let mark = if changes.contains(&i) { "  <- genus changes" } else { "" };
        let _ = writeln!(
            s,
            "{i:>4} {:>6.3} {:>5} {genus:>6} {:>11} {:>6} {:>7}{mark}",
            st.t, t.chi, t.components, t.boundary_loops, t.faces
        );
    }
    s
}

/// Interpolates from `za` to `zb` in `steps` steps (`t = i / (steps − 1)`), each extracted and
/// measured, in order.
///
/// # Errors
/// [`NeuralSdfError::InvalidParameter`] for fewer than 2 steps,
/// [`NeuralSdfError::InvalidArgument`] for codes of unequal size; as
/// [`extract_and_measure`].
pub fn interpolate(
    model: &Model,
    za: &[f32],
    zb: &[f32],
    steps: usize,
    params: &Extraction,
) -> Result<Interpolation> {
    if !(2..=10_000).contains(&steps) {
        return Err(NeuralSdfError::InvalidParameter {
            name: "steps",
            reason: format!("interpolation needs 2..=10000 steps, got {steps}"),
        });
    }
    if za.len() != zb.len() {
        return Err(NeuralSdfError::InvalidArgument("the two codes differ in size".into()));
    }
    let mut out = Interpolation { steps: Vec::with_capacity(steps), meshes: Vec::new() };
    for i in 0..steps {
        let t = i as f64 / (steps - 1) as f64;
        let (mesh, topology) = extract_and_measure(model, &lerp(za, zb, t), params)?;
        out.steps.push(Step { t, topology });
        out.meshes.push(mesh);
    }
    Ok(out)
}
