//! Test fixtures, not library API: compiled only with the `testing` feature (and in this
//! crate's own tests).
//!
//! Robustness to holes: remove a seeded random fraction of a closed mesh's faces and measure, per
//! method, how many grid labels still match the closed original's (labelled by its exact winding
//! number). Behind `meridian demo`'s inside-outside step and the robustness figures of
//! `examples/robustness.rs` (`cargo run --release -p meridian-inside-outside --features testing
//! --example robustness`).

use meridian_mesh_core::TriMesh;
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_pcg::Pcg64;

use crate::error::{InsideOutsideError, Result};
use crate::exact::WindingNumber;
use crate::fast::{FastParams, FastWindingNumber};
use crate::field::InsideOutside;
use crate::rays::{RayParams, RayTest};
use crate::segment::{Grid, segment_points};

/// `mesh` without `round(fraction × F)` of its faces, chosen by a seeded shuffle (the same faces
/// for the same seed on every machine). Vertices are kept.
///
/// # Errors
/// [`InsideOutsideError::InvalidParameter`] unless `0 ≤ fraction < 1`.
pub fn punch_holes(mesh: &TriMesh, fraction: f64, seed: u64) -> Result<TriMesh> {
    if !(0.0..1.0).contains(&fraction) {
        return Err(InsideOutsideError::InvalidParameter {
            name: "fraction",
            reason: format!("the fraction of faces to remove must be in [0, 1), got {fraction}"),
        });
    }
    let mut idx: Vec<usize> = (0..mesh.n_faces()).collect();
    idx.shuffle(&mut Pcg64::seed_from_u64(seed));
    let remove = (fraction * mesh.n_faces() as f64).round() as usize;
    let mut keep = vec![true; mesh.n_faces()];
    for &f in &idx[..remove] {
        keep[f] = false;
    }
    let faces = mesh.faces().iter().zip(&keep).filter(|(_, k)| **k).map(|(f, _)| *f).collect();
    Ok(TriMesh::new(mesh.positions().to_vec(), faces)?)
}

/// The report names of the methods [`methods`] builds, in its order.
pub const METHODS: [&str; 4] = ["parity", "rays", "gwn", "fast"];

/// The methods compared, built on `mesh`, with their report names ([`METHODS`]): single-ray
/// parity, 9-ray voting, exact and fast (β = 2) winding numbers.
///
/// # Errors
/// As the methods' constructors.
pub fn methods(mesh: &TriMesh) -> Result<Vec<(&'static str, Box<dyn InsideOutside>)>> {
    let parity = RayTest::new(mesh, &RayParams { rays: 1, ..RayParams::default() })?;
    Ok(vec![
        (METHODS[0], Box::new(parity)),
        (METHODS[1], Box::new(RayTest::new(mesh, &RayParams::default())?)),
        (METHODS[2], Box::new(WindingNumber::new(mesh)?)),
        (METHODS[3], Box::new(FastWindingNumber::new(mesh, &FastParams::default())?)),
    ])
}

/// One experiment: a mesh with holes against its closed original on a grid.
#[derive(Clone, Debug, PartialEq)]
pub struct HolesReport {
    /// Faces of the closed mesh.
    pub faces: usize,
    /// Faces removed.
    pub removed: usize,
    /// Grid points (`n³`).
    pub points: usize,
    /// Grid points inside the closed mesh.
    pub inside: usize,
    /// Per method (in [`METHODS`] order): name and fraction of grid labels equal to the closed
    /// mesh's.
    pub agreement: Vec<(&'static str, f64)>,
}

/// Removes `fraction` of the faces of the closed `mesh` ([`punch_holes`] with `seed`) and labels
/// an `n³` grid around it ([`Grid::around`]) with every method of [`methods`].
///
/// ```
/// use meridian_inside_outside::testing::holes_experiment;
/// let torus = meridian_mesh_core::shapes::torus(1.0, 0.3, 48, 24)?;
/// let r = holes_experiment(&torus, 0.05, 7, 16)?;
/// let gwn = r.agreement.iter().find(|m| m.0 == "gwn").map(|m| m.1);
/// let parity = r.agreement.iter().find(|m| m.0 == "parity").map(|m| m.1);
/// assert!(gwn > parity);
/// # Ok::<(), meridian_inside_outside::InsideOutsideError>(())
/// ```
///
/// # Errors
/// As [`punch_holes`] and [`Grid::around`]; [`InsideOutsideError::Empty`] for a mesh without faces.
pub fn holes_experiment(mesh: &TriMesh, fraction: f64, seed: u64, n: usize) -> Result<HolesReport> {
    let holed = punch_holes(mesh, fraction, seed)?;
    let grid = Grid::around(mesh, n)?;
    let q = grid.points();
    let truth = segment_points(&WindingNumber::new(mesh)?, &q)?;
    let agreement = methods(&holed)?
        .into_iter()
        .map(|(name, m)| Ok((name, segment_points(m.as_ref(), &q)?.agreement(&truth))))
        .collect::<Result<Vec<_>>>()?;
    Ok(HolesReport {
        faces: mesh.n_faces(),
        removed: mesh.n_faces() - holed.n_faces(),
        points: q.len(),
        inside: truth.inside.iter().filter(|&&b| b).count(),
        agreement,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn punching_is_seeded_and_counts_right() -> Result<()> {
        let m = meridian_mesh_core::shapes::icosphere(3)?;
        let a = punch_holes(&m, 0.1, 3)?;
        let b = punch_holes(&m, 0.1, 3)?;
        let c = punch_holes(&m, 0.1, 4)?;
        assert_eq!(a.faces(), b.faces());
        assert_ne!(a.faces(), c.faces());
        assert_eq!(m.n_faces() - a.n_faces(), (0.1 * m.n_faces() as f64).round() as usize);
        assert_eq!(punch_holes(&m, 0.0, 1)?.faces(), m.faces());
        assert!(punch_holes(&m, 1.0, 1).is_err());
        assert!(punch_holes(&m, f64::NAN, 1).is_err());
        Ok(())
    }

    #[test]
    fn winding_numbers_beat_rays_on_a_holed_torus() -> Result<()> {
        let torus = meridian_mesh_core::shapes::torus(1.0, 0.3, 48, 24)?;
        let r = holes_experiment(&torus, 0.1, 7, 20)?;
        assert_eq!(r.points, 8000);
        assert!(r.inside > 0 && r.inside < r.points);
        let get = |name: &str| r.agreement.iter().find(|m| m.0 == name).map_or(0.0, |m| m.1);
        assert!(get("gwn") > get("parity") && get("gwn") > get("rays"), "{r:?}");
        assert!(get("fast") > get("parity"), "{r:?}");
        assert!(get("gwn") > 0.99, "{r:?}");
        Ok(())
    }
}
