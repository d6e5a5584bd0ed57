//! Orientation and openness where they change the answer: signs of distances and winding
//! numbers follow the faces' orientation, and ray tests assume a closed surface.
//!
//! A command whose answer depends on them passes its mesh through [`outward`] (re-orients
//! misoriented or inward-facing faces, saying so on stderr, or refuses a non-orientable mesh
//! naming the conflicting edges) or [`warn_if_open`] (ray parity and voting: a warning that
//! points to the winding number).

use std::path::Path;

use meridian_mesh_core::error::first_edge;
use meridian_mesh_core::topology::{Reorient, reorient};
use meridian_mesh_core::{MeshError, TriMesh};

use crate::error::{CliError, CliResult};

/// `mesh` with consistently oriented faces and closed parts facing outward, for `purpose`
/// ("signed distances"). Flipped faces are reported on stderr.
///
/// # Errors
/// A non-orientable component (a Möbius-like twist): no orientation gives a sign, so the
/// command refuses, naming the first conflicting edge.
pub fn outward(mesh: TriMesh, path: &Path, purpose: &str) -> CliResult<TriMesh> {
    let topo = mesh.topology();
    if topo.is_consistently_oriented() && !has_inward_closed_part(&mesh) {
        return Ok(mesh);
    }
    let o = topo.orientation();
    if !o.is_orientable() {
        let edges = mesh.edges();
        let conflicting: Vec<[u32; 2]> =
            o.conflicting_edges().iter().map(|&e| edges.vertices()[e as usize]).collect();
        return Err(CliError::Algorithm {
            path: path.to_path_buf(),
            source: Box::new(MeshError::InvalidArgument(format!(
                "the mesh is not orientable ({} conflicting edge(s){}), so {purpose} have no \
                 sign; repair the mesh or use an unsigned measure",
                conflicting.len(),
                first_edge(&conflicting)
            ))),
        });
    }
    let fixed = reorient(&mesh, Reorient::Outward)?;
    if !fixed.flipped_faces.is_empty() {
        let shown: Vec<String> = fixed.flipped_faces.iter().take(5).map(u32::to_string).collect();
        eprintln!(
            "meridian: warning: {}: {} face(s) were oriented against the rest of their surface \
             (first: {}{}); re-oriented them (closed parts facing outward) for {purpose}",
            path.display(),
            fixed.flipped_faces.len(),
            shown.join(", "),
            if fixed.flipped_faces.len() > shown.len() { ", ..." } else { "" }
        );
    }
    Ok(fixed.mesh)
}

/// Whether a consistently oriented closed component encloses a negative volume (every face
/// turned inward), which flips every sign just as well.
fn has_inward_closed_part(mesh: &TriMesh) -> bool {
    let topo = mesh.topology();
    if !topo.is_closed() {
        return false;
    }
    meridian_mesh_core::geometry::signed_volume(mesh) < 0.0
}

/// Warns on stderr that ray parity and voting are not defined on an open mesh (`method` names
/// the test) and points to the winding number.
pub fn warn_if_open(mesh: &TriMesh, path: &Path, method: &str) {
    if mesh.topology().is_closed() {
        return;
    }
    let boundary = mesh.edges().boundary().count();
    eprintln!(
        "meridian: warning: {}: the mesh is open ({boundary} boundary edge(s)); {method} is not \
         defined for a surface with holes and may label outside points inside; the winding \
         number (--method gwn or fast) degrades gracefully across holes",
        path.display()
    );
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use meridian_mesh_core::shapes;

    #[test]
    fn a_flipped_face_is_turned_back_and_an_inward_sphere_outward() {
        let s = shapes::icosphere(1).unwrap();
        let mut faces = s.faces().to_vec();
        faces[3].swap(1, 2);
        let flipped = TriMesh::new(s.positions().to_vec(), faces).unwrap();
        let fixed = outward(flipped, Path::new("f.obj"), "signed distances").unwrap();
        assert_eq!(fixed.faces(), s.faces());
        let inward: Vec<[u32; 3]> = s.faces().iter().map(|&[a, b, c]| [a, c, b]).collect();
        let inward = TriMesh::new(s.positions().to_vec(), inward).unwrap();
        let fixed = outward(inward, Path::new("i.obj"), "signed distances").unwrap();
        assert!(meridian_mesh_core::geometry::signed_volume(&fixed) > 0.0);
        // A consistent outward mesh comes back unchanged.
        assert_eq!(outward(s.clone(), Path::new("s.obj"), "x").unwrap().faces(), s.faces());
    }
}
