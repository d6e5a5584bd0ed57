//! The checks a cage passes before it is used.

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::geometry::signed_volume;

use crate::error::{DeformError, Result};

/// A closed triangle cage: no boundary (no holes), every edge shared by exactly two faces, the
/// faces consistently oriented, outward (positive signed volume).
#[derive(Clone, Debug)]
pub struct Cage {
    mesh: TriMesh,
}

impl Cage {
    /// Checks `mesh` as a cage.
    ///
    /// ```
    /// use meridian_deformation::cage::Cage;
    /// assert!(Cage::new(meridian_mesh_core::shapes::cube()?).is_ok());
    /// assert!(Cage::new(meridian_mesh_core::shapes::grid(2, 2)?).is_err()); // open
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// [`DeformError::InvalidCage`] saying what is wrong: a hole (naming a vertex on it), a
    /// non-manifold edge, inconsistently oriented faces, inward faces (negative volume).
    pub fn new(mesh: TriMesh) -> Result<Self> {
        let bad = |reason: String| DeformError::InvalidCage { reason };
        let topo = mesh.topology();
        if let Some(l) = topo.boundary_loops().first() {
            return Err(bad(format!(
                "it has {} hole(s); the first runs through vertex {} ({} boundary vertices): \
                 close the cage",
                topo.boundary_loops().len(),
                l.vertices.first().copied().unwrap_or(0),
                l.vertices.len()
            )));
        }
        if let Some(&e) = topo.non_manifold_edges().first() {
            let [a, b] = mesh.edges().vertices()[e as usize];
            return Err(bad(format!("edge {a}-{b} has more than two faces")));
        }
        if !topo.is_consistently_oriented() {
            return Err(bad(
                "its faces are not consistently oriented (some are flipped): orient them all \
                 outward"
                    .into(),
            ));
        }
        let v = signed_volume(&mesh);
        if !(v > 0.0) {
            return Err(bad(format!(
                "its signed volume is {v:e}: the faces point inward (flip them all) or the cage \
                 is flat"
            )));
        }
        Ok(Self { mesh })
    }

    /// The cage mesh.
    pub fn mesh(&self) -> &TriMesh {
        &self.mesh
    }

    /// Number of cage vertices (columns of the coordinates).
    pub fn n_vertices(&self) -> usize {
        self.mesh.n_vertices()
    }
}
