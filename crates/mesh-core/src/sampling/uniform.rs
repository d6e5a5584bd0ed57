//! Uniform random points on a surface, in two stages.
//!
//! 1. A face with probability proportional to its area: a cumulative area table (prefix sums in
//!    face order) and a binary search for `u·A`, `u` uniform in `[0, 1)`. Zero-area faces have
//!    an empty interval and are never chosen.
//! 2. A uniform point in that triangle: with `r1, r2` uniform, `s = √r1`, the barycentric
//!    coordinates `(1 − s, s(1 − r2), s·r2)` (Osada et al. 2002, eq. 1), which are uniform in area.
//!
//! Reproducible: the samples are generated in blocks of [`BLOCK`], block `b` drawing from the
//! PCG stream `b` of the seed, so the output depends on the seed and the count only, never on
//! the thread count.

use nalgebra::Point3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use rayon::prelude::*;

use crate::error::{MeshError, Result};
use crate::mesh::TriMesh;

/// Samples per independently seeded block.
pub const BLOCK: usize = 4096;

/// A point on a mesh surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceSample {
    /// Face the point lies in.
    pub face: u32,
    /// Barycentric coordinates in `face`.
    pub barycentric: [f64; 3],
    /// The point.
    pub point: Point3<f64>,
}

/// Area-proportional face selection, built once per mesh.
#[derive(Clone, Debug)]
pub struct AreaSampler {
    mesh: TriMesh,
    cumulative: Vec<f64>,
}

impl AreaSampler {
    /// Builds the cumulative area table.
    ///
    /// # Errors
    /// [`MeshError::ZeroArea`] when every face has zero area (or the total overflows).
    pub fn new(mesh: &TriMesh) -> Result<Self> {
        let areas = crate::geometry::face_areas(mesh);
        let mut acc = 0.0;
        let cumulative: Vec<f64> = areas
            .iter()
            .map(|a| {
                acc += a;
                acc
            })
            .collect();
        if !(acc > 0.0 && acc.is_finite()) {
            return Err(MeshError::ZeroArea);
        }
        Ok(Self { mesh: mesh.clone(), cumulative })
    }

    /// Total area.
    pub fn total_area(&self) -> f64 {
        self.cumulative.last().copied().unwrap_or(0.0)
    }

    /// The face whose cumulative interval holds `u · total_area`, for `u` in `[0, 1)`.
    pub fn face_at(&self, u: f64) -> u32 {
        let x = u * self.total_area();
        let f = self.cumulative.partition_point(|&c| c <= x);
        f.min(self.cumulative.len() - 1) as u32
    }

    /// One sample from three uniform numbers in `[0, 1)`.
    pub fn sample_from(&self, u: f64, r1: f64, r2: f64) -> SurfaceSample {
        let face = self.face_at(u);
        let s = r1.sqrt();
        let barycentric = [1.0 - s, s * (1.0 - r2), s * r2];
        let [a, b, c] = self.mesh.triangle(face as usize);
        let point = Point3::from(
            a.coords * barycentric[0] + b.coords * barycentric[1] + c.coords * barycentric[2],
        );
        SurfaceSample { face, barycentric, point }
    }

    /// `n` samples from `seed`, in parallel, reproducible.
    pub fn sample(&self, n: usize, seed: u64) -> Vec<SurfaceSample> {
        let blocks = n.div_ceil(BLOCK);
        (0..blocks)
            .into_par_iter()
            .flat_map_iter(|b| {
                let mut rng = block_rng(seed, b as u64);
                let len = BLOCK.min(n - b * BLOCK);
                (0..len)
                    .map(|_| {
                        let (u, r1, r2) =
                            (rng.random::<f64>(), rng.random::<f64>(), rng.random::<f64>());
                        self.sample_from(u, r1, r2)
                    })
                    .collect::<Vec<_>>()
            })
            .collect()
    }
}

/// The generator of block `b`: a PCG seeded by SplitMix64 of the seed and the block index, so
/// blocks are decorrelated even for consecutive seeds.
fn block_rng(seed: u64, b: u64) -> Pcg64 {
    Pcg64::seed_from_u64(splitmix64(seed ^ splitmix64(b.wrapping_add(0x5851_f42d_4c95_7f2d))))
}

/// SplitMix64 finaliser (Steele, Lea and Flood 2014).
pub(crate) fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// `n` points uniformly distributed over the surface of `mesh` (by area), from `seed`.
///
/// ```
/// use meridian_mesh_core::{shapes, sampling::sample_uniform};
/// let s = sample_uniform(&shapes::icosphere(3)?, 1000, 42)?;
/// assert_eq!(s.len(), 1000);
/// assert_eq!(s, sample_uniform(&shapes::icosphere(3)?, 1000, 42)?);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// [`MeshError::ZeroArea`]; [`MeshError::OutOfMemory`] when `n` samples would not fit in the
/// memory limit ([`crate::memory`]).
pub fn sample_uniform(mesh: &TriMesh, n: usize, seed: u64) -> Result<Vec<SurfaceSample>> {
    let sampler = AreaSampler::new(mesh)?;
    crate::memory::MemoryNeed::new(format!("{n} surface samples"), "lower the sample count")
        .array::<SurfaceSample>(n as u128)
        .check()?;
    Ok(sampler.sample(n, seed))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    /// A mesh whose face areas vary over two orders of magnitude, with some zero-area faces.
    fn uneven() -> Result<TriMesh> {
        let mut pos = Vec::new();
        let mut faces = Vec::new();
        for f in 0..60u32 {
            let s = 0.1 + (f % 10) as f64;
            let x = f as f64 * 20.0;
            pos.push(Point3::new(x, 0.0, 0.0));
            pos.push(Point3::new(x + s, 0.0, 0.0));
            // Every 15th face is collinear (zero area).
            pos.push(if f % 15 == 0 {
                Point3::new(x + 2.0 * s, 0.0, 0.0)
            } else {
                Point3::new(x, s, 0.0)
            });
            faces.push([3 * f, 3 * f + 1, 3 * f + 2]);
        }
        TriMesh::new(pos, faces)
    }

    #[test]
    fn face_choice_proportional_to_area_chi_squared() -> Result<()> {
        let mesh = uneven()?;
        let areas = crate::geometry::face_areas(&mesh);
        let total: f64 = areas.iter().sum();
        let n = 200_000;
        let samples = sample_uniform(&mesh, n, 3)?;
        let mut counts = vec![0usize; mesh.n_faces()];
        for s in &samples {
            counts[s.face as usize] += 1;
        }
        let mut chi2 = 0.0;
        let mut dof = 0usize;
        for (c, a) in counts.iter().zip(&areas) {
            if *a == 0.0 {
                assert_eq!(*c, 0, "zero-area face sampled");
                continue;
            }
            let e = n as f64 * a / total;
            chi2 += (*c as f64 - e).powi(2) / e;
            dof += 1;
        }
        let dof = (dof - 1) as f64;
        // χ² with k dof has mean k and variance 2k; 5 standard deviations is a p-value < 1e-6.
        assert!(chi2 < dof + 5.0 * (2.0 * dof).sqrt(), "chi2 = {chi2}, dof = {dof}");
        Ok(())
    }

    #[test]
    fn points_uniform_inside_triangle() -> Result<()> {
        // Second moment of a uniform point in the unit right triangle about the origin: 1/6·(1/3+1/3)·2.
        let mesh = TriMesh::new(
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
            ],
            vec![[0, 1, 2]],
        )?;
        let s = sample_uniform(&mesh, 100_000, 9)?;
        let mean_x = s.iter().map(|s| s.point.x).sum::<f64>() / s.len() as f64;
        let mean_xx = s.iter().map(|s| s.point.x * s.point.x).sum::<f64>() / s.len() as f64;
        assert!((mean_x - 1.0 / 3.0).abs() < 5e-3, "{mean_x}");
        assert!((mean_xx - 1.0 / 6.0).abs() < 5e-3, "{mean_xx}");
        for x in &s {
            let b = x.barycentric;
            assert!(
                b.iter().all(|&v| (0.0..=1.0).contains(&v))
                    && (b.iter().sum::<f64>() - 1.0).abs() < 1e-12
            );
        }
        Ok(())
    }

    #[test]
    fn reproducible_for_any_thread_count() -> Result<()> {
        let mesh = shapes::torus(1.0, 0.3, 32, 16)?;
        let a = sample_uniform(&mesh, 10_000, 5)?;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .map_err(|e| MeshError::InvalidArgument(e.to_string()))?;
        let b = pool.install(|| sample_uniform(&mesh, 10_000, 5))?;
        assert_eq!(a, b);
        assert_ne!(a, sample_uniform(&mesh, 10_000, 6)?);
        Ok(())
    }

    #[test]
    fn zero_area_mesh_is_an_error() -> Result<()> {
        let flat = TriMesh::new(
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(2.0, 0.0, 0.0),
            ],
            vec![[0, 1, 2]],
        )?;
        assert!(matches!(sample_uniform(&flat, 10, 0), Err(MeshError::ZeroArea)));
        Ok(())
    }
}
