//! What is moved: a mesh (area-weighted samples of its surface, drawn once or re-drawn every
//! iteration) or a point cloud (its points, as given).

use std::borrow::Cow;

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::nalgebra::Point3;
use meridian_mesh_core::sampling::AreaSampler;

use crate::check::check_points;
use crate::error::{RegistrationError, Result, Role};

/// Whether mesh samples are drawn once or anew every iteration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Sampling {
    /// One set of samples for the whole registration (the default: a fixed objective, so the
    /// iteration converges to a fixed point).
    #[default]
    Fixed,
    /// New samples every iteration (seed mixed with the iteration number): less bias from one
    /// sample set, but the motion never settles below the sampling noise.
    Redraw,
}

#[derive(Clone, Debug)]
enum Kind {
    Mesh { sampler: AreaSampler, samples: usize, sampling: Sampling, fixed: Vec<Point3<f64>> },
    Cloud(Vec<Point3<f64>>),
}

/// A registration source.
#[derive(Clone, Debug)]
pub struct Source {
    kind: Kind,
    diagonal: f64,
    centroid: Point3<f64>,
}

impl Source {
    /// A mesh source sampled uniformly by area: `samples` points from `seed`.
    ///
    /// # Errors
    /// [`RegistrationError::Empty`], [`RegistrationError::TooFewPoints`] (fewer than 3
    /// samples), [`RegistrationError::NonFinite`], [`RegistrationError::Collinear`], a
    /// zero-area mesh.
    pub fn mesh(mesh: &TriMesh, samples: usize, sampling: Sampling, seed: u64) -> Result<Self> {
        if mesh.n_faces() == 0 {
            return Err(RegistrationError::Empty(Role::Source));
        }
        let (diagonal, centroid) = check_points(mesh.positions(), Role::Source)?;
        if samples < 3 {
            return Err(RegistrationError::TooFewPoints { role: Role::Source, n: samples });
        }
        let sampler = AreaSampler::new(mesh)?;
        let fixed = sampler.sample(samples, seed).into_iter().map(|s| s.point).collect();
        Ok(Self { kind: Kind::Mesh { sampler, samples, sampling, fixed }, diagonal, centroid })
    }

    /// A point-cloud source.
    ///
    /// # Errors
    /// As [`Source::mesh`].
    pub fn cloud(points: Vec<Point3<f64>>) -> Result<Self> {
        let (diagonal, centroid) = check_points(&points, Role::Source)?;
        Ok(Self { kind: Kind::Cloud(points), diagonal, centroid })
    }

    /// The points of iteration `iteration` (the fixed set except for [`Sampling::Redraw`]).
    pub fn points(&self, iteration: usize, seed: u64) -> Cow<'_, [Point3<f64>]> {
        match &self.kind {
            Kind::Mesh { sampler, samples, sampling: Sampling::Redraw, .. } if iteration > 0 => {
                let s = seed ^ (iteration as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15);
                Cow::Owned(sampler.sample(*samples, s).into_iter().map(|s| s.point).collect())
            }
            Kind::Mesh { fixed, .. } => Cow::Borrowed(fixed),
            Kind::Cloud(p) => Cow::Borrowed(p),
        }
    }

    /// Number of points per iteration.
    pub fn len(&self) -> usize {
        match &self.kind {
            Kind::Mesh { samples, .. } => *samples,
            Kind::Cloud(p) => p.len(),
        }
    }

    /// Always false (an empty source cannot be built).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Diagonal of the bounding box (of the mesh vertices or the cloud).
    pub fn diagonal(&self) -> f64 {
        self.diagonal
    }

    /// Centroid of the vertices or points.
    pub fn centroid(&self) -> Point3<f64> {
        self.centroid
    }
}
