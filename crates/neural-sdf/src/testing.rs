//! Test fixtures (feature `testing`, not library API): the short run of `meridian demo` on built-in shapes: a torus and a cup-like solid (a cylinder
//! with a ring handle, genus 1), one small network for both, each reconstruction's genus and
//! Chamfer distance, the straight interpolation's genus table and a genus-keeping path.

use std::time::Instant;

use meridian_mesh_core::marching::{Grid, marching_cubes_fn};
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_mesh_core::{TriMesh, shapes};

use crate::data::{self, DataParams};
use crate::error::Result;
use crate::extract::{Extraction, chamfer, extract};
use crate::interpolate::{Interpolation, MeshTopology, interpolate};
use crate::model::Model;
use crate::network::Architecture;
use crate::path::{LatentPath, PathParams, keep_genus_path};
use crate::train::{TrainParams, train};

/// A cup-like closed surface of genus 1: a solid cylinder (radius 0.5, height 1.2) with a ring
/// handle (major radius 0.32, minor 0.09) on its side, extracted from the union of their signed
/// distances by marching cubes at `resolution` points per axis.
///
/// # Errors
/// Mesh-core errors (a resolution below 2).
pub fn cup(resolution: usize) -> Result<TriMesh> {
    let h = 2.6 / (resolution.max(2) - 1) as f64;
    let grid = Grid::new(Point3::new(-1.3, -1.3, -1.3), Vector3::repeat(h), [resolution; 3])?;
    let sdf = |p: &Point3<f64>| {
        let radial = (p.x * p.x + p.z * p.z).sqrt() - 0.5;
        let axial = p.y.abs() - 0.6;
        let body =
            radial.max(axial).min(0.0) + Vector3::new(radial.max(0.0), axial.max(0.0), 0.0).norm();
        // The handle: a ring in the xy-plane centred at x = 0.62.
        let q = (((p.x - 0.62).powi(2) + p.y * p.y).sqrt() - 0.32, p.z);
        let handle = (q.0 * q.0 + q.1 * q.1).sqrt() - 0.09;
        body.min(handle)
    };
    Ok(marching_cubes_fn(&grid, sdf, 0.0)?)
}

/// Settings of the demo run.
#[derive(Clone, Debug, PartialEq)]
pub struct DemoParams {
    /// The network.
    pub architecture: Architecture,
    /// Sampling.
    pub data: DataParams,
    /// Training.
    pub train: TrainParams,
    /// Grid of the reconstructions and the interpolation.
    pub resolution: usize,
    /// Interpolation steps.
    pub steps: usize,
    /// Path search.
    pub path: PathParams,
}

impl Default for DemoParams {
    fn default() -> Self {
        Self {
            architecture: Architecture {
                latent_dim: 8,
                hidden: 64,
                layers: 6,
                skip: Some(3),
                ..Architecture::default()
            },
            data: DataParams { radius: 0.04, ..DataParams::default() },
            train: TrainParams {
                epochs: 150,
                batch_size: 8192,
                schedule_every: 100,
                ..TrainParams::default()
            },
            resolution: 64,
            steps: 9,
            // The path is tested on the interpolation's grid: a coarser one can see other topology.
            path: PathParams {
                budget: 40,
                extraction: Extraction { resolution: 64, ..Extraction::default() },
                ..PathParams::default()
            },
        }
    }
}

/// One shape's reconstruction.
#[derive(Clone, Debug, PartialEq)]
pub struct DemoShape {
    /// Its name.
    pub name: String,
    /// Training samples.
    pub samples: usize,
    /// The reconstruction's topology.
    pub topology: MeshTopology,
    /// DeepSDF's Chamfer distance to the normalised input (10,000 samples each way).
    pub chamfer: f64,
}

/// What the demo measured.
#[derive(Clone, Debug)]
pub struct DemoReport {
    /// Per shape.
    pub shapes: Vec<DemoShape>,
    /// Seconds of training.
    pub train_seconds: f64,
    /// Loss of the first and the last epoch.
    pub loss: (f64, f64),
    /// The straight interpolation torus → cup.
    pub interpolation: Interpolation,
    /// The genus-keeping path, or why there is none.
    pub path: std::result::Result<LatentPath, String>,
}

/// Runs the demo.
///
/// # Errors
/// Any step's error.
pub fn run(params: &DemoParams) -> Result<DemoReport> {
    let meshes = [shapes::torus(1.0, 0.3, 48, 24)?, cup(48)?];
    let names = ["torus".to_string(), "cup".to_string()];
    let data = data::build(&meshes, &names, &params.data, 10_000_000)?;
    let mut model =
        Model::new(&params.architecture, data.shapes.clone(), &params.train, &params.data)?;
    let start = Instant::now();
    let losses = train(&mut model, &data, &params.train, |_| {})?;
    let train_seconds = start.elapsed().as_secs_f64();
    let ex = Extraction { resolution: params.resolution, ..Extraction::default() };
    let mut shapes = Vec::new();
    for (i, (mesh, info)) in meshes.iter().zip(&data.shapes).enumerate() {
        let rec = extract(&model, model.latent(i)?, &ex)?;
        let gt = info.normalisation.apply(mesh)?;
        shapes.push(DemoShape {
            name: info.name.clone(),
            samples: info.samples,
            topology: MeshTopology::of(&rec),
            chamfer: chamfer(&rec, &gt, 10_000, 7)?,
        });
    }
    let interpolation = interpolate(&model, model.latent(0)?, model.latent(1)?, params.steps, &ex)?;
    let path = keep_genus_path(&model, model.latent(0)?, model.latent(1)?, &params.path)
        .map_err(|e| e.to_string());
    Ok(DemoReport {
        shapes,
        train_seconds,
        loss: (
            losses.first().copied().unwrap_or(f64::NAN),
            losses.last().copied().unwrap_or(f64::NAN),
        ),
        interpolation,
        path,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cup_has_genus_one() {
        let t = MeshTopology::of(&cup(40).expect("cup"));
        assert_eq!((t.genus, t.components, t.boundary_loops), (Some(1), 1, 0));
    }
}
