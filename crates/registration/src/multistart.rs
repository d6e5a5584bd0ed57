//! Multi-start ICP for large initial misalignment.
//!
//! ICP only finds the nearest local minimum. The multi-start aligns the centroids and tries the
//! 24 rotations of the cube's symmetry group about the source centroid (every orientation is
//! within 62.8° of one of them), runs a short ICP from each, keeps the best by fitness (then
//! RMSE, then start index, so ties resolve the same way every time), and finishes that one with
//! the full iteration budget. Starts run one after another; each is parallel inside.

use meridian_mesh_core::nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion};

use crate::error::Result;
use crate::icp::{Registration, register};
use crate::params::IcpParams;
use crate::source::Source;
use crate::target::Target;

/// The 24 proper rotations of the cube (signed permutation matrices of determinant +1),
/// identity first.
pub fn cube_rotations() -> Vec<Rotation3<f64>> {
    let perms = [[0, 1, 2], [1, 2, 0], [2, 0, 1], [1, 0, 2], [0, 2, 1], [2, 1, 0]];
    let mut out = Vec::with_capacity(24);
    for p in perms {
        for signs in 0..8u32 {
            let mut m = Matrix3::zeros();
            for (row, &col) in p.iter().enumerate() {
                m[(row, col)] = if signs & (1 << row) != 0 { -1.0 } else { 1.0 };
            }
            if m.determinant() > 0.0 {
                out.push(Rotation3::from_matrix_unchecked(m));
            }
        }
    }
    out
}

/// The result of [`register_multistart`].
#[derive(Clone, Debug)]
pub struct MultiStart {
    /// The finished registration from the best start.
    pub best: Registration,
    /// Index of the winning start in [`cube_rotations`].
    pub start: usize,
    /// `(fitness, rmse)` of every short run, in start order.
    pub scores: Vec<(f64, f64)>,
}

/// Tries the 24 cube rotations (after `options.initial`), `probe_iterations` each, and finishes
/// the best.
///
/// # Errors
/// As [`register`]; a start without correspondences scores zero instead of failing.
pub fn register_multistart(
    source: &Source,
    target: &Target,
    options: &IcpParams,
    probe_iterations: usize,
) -> Result<MultiStart> {
    options.validate()?;
    let cs = options.initial * source.centroid();
    let ct = target.centroid();
    let starts: Vec<Isometry3<f64>> = cube_rotations()
        .into_iter()
        .map(|r| {
            let q = UnitQuaternion::from_rotation_matrix(&r);
            Translation3::from(ct.coords) * q * Translation3::from(-cs.coords) * options.initial
        })
        .collect();
    let mut scores = Vec::with_capacity(starts.len());
    let mut best: Option<(usize, Registration)> = None;
    for (k, init) in starts.iter().enumerate() {
        let probe = IcpParams {
            initial: *init,
            max_iterations: probe_iterations.max(1),
            ..options.clone()
        };
        match register(source, target, &probe) {
            Ok(r) => {
                scores.push((r.fitness, r.rmse));
                let better = best.as_ref().is_none_or(|(_, b)| {
                    r.fitness > b.fitness || (r.fitness == b.fitness && r.rmse < b.rmse)
                });
                if better {
                    best = Some((k, r));
                }
            }
            Err(crate::RegistrationError::NoCorrespondences { .. }) => scores.push((0.0, f64::NAN)),
            Err(e) => return Err(e),
        }
    }
    let Some((start, probe)) = best else {
        return Err(crate::RegistrationError::NoCorrespondences { iteration: 0 });
    };
    let full = IcpParams { initial: probe.transform, ..options.clone() };
    let mut finished = register(source, target, &full)?;
    finished.iterations += probe.iterations;
    Ok(MultiStart { best: finished, start, scores })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cube_group_has_24_distinct_rotations() {
        let rs = cube_rotations();
        assert_eq!(rs.len(), 24);
        assert_eq!(rs[0], Rotation3::identity());
        for (i, a) in rs.iter().enumerate() {
            for b in &rs[i + 1..] {
                assert!(a.angle_to(b) > 1.0);
            }
        }
    }
}
