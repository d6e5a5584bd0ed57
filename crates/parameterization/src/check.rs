//! Input checks shared by every method, and the boundary each component is flattened along.

use meridian_mesh_core::TriMesh;

use crate::error::{ParameterizationError, Result};

/// One face-connected component with its (longest) boundary loop.
#[derive(Clone, Debug)]
pub(crate) struct Patch {
    /// The longest boundary loop of the component (by edge length), in libigl's order.
    pub boundary: Vec<u32>,
}

/// Checks that the mesh is a set of manifold disks-with-holes without unreferenced vertices,
/// and returns one [`Patch`] per component.
pub(crate) fn patches(mesh: &TriMesh) -> Result<Vec<Patch>> {
    Ok(patches_and_components(mesh)?.0)
}

/// Length of a closed loop of vertices.
fn loop_length(p: &[nalgebra::Point3<f64>], lp: &[u32]) -> f64 {
    let n = lp.len();
    (0..n).map(|i| (p[lp[(i + 1) % n] as usize] - p[lp[i] as usize]).norm()).sum()
}

/// [`patches`] and the component of every vertex, from the mesh's cached topology (cheap on
/// the oriented manifolds the maps accept: mesh-core builds it from the edges alone there).
pub(crate) fn patches_and_components(mesh: &TriMesh) -> Result<(Vec<Patch>, Vec<u32>)> {
    if mesh.n_faces() == 0 {
        return Err(ParameterizationError::Empty);
    }
    let topo = mesh.topology();
    if !topo.is_manifold() {
        return Err(ParameterizationError::NotManifold {
            n_edges: topo.non_manifold_edges().len(),
            n_vertices: topo.non_manifold_vertices().len(),
        });
    }
    let orientation = topo.orientation();
    if !orientation.is_consistent() {
        return Err(ParameterizationError::NotOriented {
            n_conflicts: orientation.conflicting_edges().len(),
            orientable: orientation.is_orientable(),
        });
    }
    if let Some(&first) = topo.unreferenced_vertices().first() {
        return Err(ParameterizationError::UnreferencedVertices {
            count: topo.unreferenced_vertices().len(),
            first,
        });
    }
    let n_comp = topo.components().len();
    let vcomp = topo.components().vertex_component();
    let mut seen = vec![u32::MAX; mesh.n_vertices()];
    let mut best: Vec<Option<(f64, usize)>> = vec![None; n_comp];
    let p = mesh.positions();
    for (li, lp) in topo.boundary_loops().iter().enumerate() {
        for &v in &lp.vertices {
            if seen[v as usize] != u32::MAX {
                return Err(ParameterizationError::BoundaryTouchesItself {
                    boundary_loop: li,
                    vertex: v,
                });
            }
            seen[v as usize] = li as u32;
        }
        if !lp.closed {
            return Err(ParameterizationError::BoundaryTouchesItself {
                boundary_loop: li,
                vertex: lp.vertices[lp.vertices.len() - 1],
            });
        }
        let len = loop_length(p, &lp.vertices);
        let Some(c) = vcomp[lp.vertices[0] as usize] else { continue };
        let c = c as usize;
        if best[c].is_none_or(|(l, _)| len > l) {
            best[c] = Some((len, li));
        }
    }
    let patches = best
        .iter()
        .enumerate()
        .map(|(c, b)| match b {
            None => Err(ParameterizationError::Closed { component: c }),
            Some((_, li)) => Ok(Patch { boundary: topo.boundary_loops()[*li].vertices.clone() }),
        })
        .collect::<Result<_>>()?;
    // Every vertex is referenced (checked above), so every vertex has a component.
    Ok((patches, vcomp.iter().map(|c| c.unwrap_or(0)).collect()))
}

/// The boundary loop each component is flattened along (its longest loop by edge length, in the
/// order of [`meridian_mesh_core::TriMesh::topology`]'s loops), one per component, after the
/// input checks every method makes.
///
/// ```
/// let disk = meridian_mesh_core::shapes::disk(1.0, 4, 16)?;
/// let loops = meridian_parameterization::flattening_loops(&disk)?;
/// assert_eq!((loops.len(), loops[0].len()), (1, 16));
/// # Ok::<(), meridian_parameterization::ParameterizationError>(())
/// ```
///
/// # Errors
/// [`ParameterizationError::Empty`], [`ParameterizationError::NotManifold`],
/// [`ParameterizationError::NotOriented`], [`ParameterizationError::UnreferencedVertices`],
/// [`ParameterizationError::BoundaryTouchesItself`], [`ParameterizationError::Closed`].
pub fn flattening_loops(mesh: &TriMesh) -> Result<Vec<Vec<u32>>> {
    Ok(patches(mesh)?.into_iter().map(|p| p.boundary).collect())
}
