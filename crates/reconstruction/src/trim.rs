//! Trimming of low-density regions (the behaviour of PoissonRecon's SurfaceTrimmer): triangles
//! whose vertices' mean sample density is below a quantile go, then islands whose area is below
//! a fraction of the total, so an open scan gives an open mesh rather than a closed bubble.

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::geometry::face_areas;

use crate::error::{ReconstructionError, Result};

/// Parameters of [`trim`].
#[derive(Clone, Debug, PartialEq)]
pub struct TrimParams {
    /// Triangles whose mean vertex density is below this quantile of the vertex densities are
    /// removed (0 keeps all, 0.1 removes the sparsest tenth). Default 0.1.
    pub quantile: f64,
    /// Face-connected islands with less than this fraction of the remaining area are removed.
    /// Default 0.001 (SurfaceTrimmer's `--aRatio`).
    pub island_fraction: f64,
}

impl Default for TrimParams {
    fn default() -> Self {
        Self { quantile: 0.1, island_fraction: 0.001 }
    }
}

/// A trimmed mesh and the density of its (re-indexed) vertices.
#[derive(Clone, Debug)]
pub struct Trimmed {
    /// The mesh without the trimmed triangles and their unused vertices.
    pub mesh: TriMesh,
    /// Density per vertex of `mesh`.
    pub density: Vec<f64>,
    /// Triangles removed for low density.
    pub removed_low_density: usize,
    /// Triangles removed with small islands.
    pub removed_islands: usize,
}

/// Removes low-density triangles and small islands.
///
/// # Errors
/// [`ReconstructionError::InvalidParameter`] for a quantile or fraction outside `[0, 1]` or a
/// density array of the wrong length or with non-finite entries;
/// [`ReconstructionError::Mesh`] when nothing is left.
pub fn trim(mesh: &TriMesh, density: &[f64], params: &TrimParams) -> Result<Trimmed> {
    if !(0.0..=1.0).contains(&params.quantile) || !(0.0..=1.0).contains(&params.island_fraction) {
        return Err(ReconstructionError::InvalidParameter {
            name: "quantile",
            reason: format!(
                "the trim quantile {} and island fraction {} must lie in [0, 1]",
                params.quantile, params.island_fraction
            ),
        });
    }
    if density.len() != mesh.n_vertices() || density.iter().any(|d| !d.is_finite()) {
        return Err(ReconstructionError::InvalidParameter {
            name: "density",
            reason: format!(
                "{} densities for {} vertices (one finite density per vertex expected)",
                density.len(),
                mesh.n_vertices()
            ),
        });
    }
    let mut sorted = density.to_vec();
    sorted.sort_unstable_by(f64::total_cmp);
    let threshold = sorted[((sorted.len() - 1) as f64 * params.quantile).floor() as usize];
    let faces = mesh.faces();
    let keep: Vec<bool> = if params.quantile > 0.0 {
        faces
            .iter()
            .map(|f| f.iter().map(|&v| density[v as usize]).sum::<f64>() / 3.0 >= threshold)
            .collect()
    } else {
        vec![true; faces.len()]
    };
    let removed_low_density = keep.iter().filter(|k| !**k).count();
    let (m1, d1) = compact(mesh, density, &keep)?;
    // Islands.
    let areas = face_areas(&m1);
    let comps = m1.topology().components();
    let mut comp_area = vec![0.0; comps.len()];
    for (f, &c) in comps.face_component().iter().enumerate() {
        comp_area[c as usize] += areas[f];
    }
    let total: f64 = comp_area.iter().sum();
    let keep2: Vec<bool> = comps
        .face_component()
        .iter()
        .map(|&c| comp_area[c as usize] >= params.island_fraction * total)
        .collect();
    let removed_islands = keep2.iter().filter(|k| !**k).count();
    let (mesh, density) = compact(&m1, &d1, &keep2)?;
    Ok(Trimmed { mesh, density, removed_low_density, removed_islands })
}

/// The kept faces with their vertices renumbered in order of first use by index.
fn compact(mesh: &TriMesh, density: &[f64], keep: &[bool]) -> Result<(TriMesh, Vec<f64>)> {
    let mut map = vec![u32::MAX; mesh.n_vertices()];
    for (f, k) in mesh.faces().iter().zip(keep) {
        if *k {
            for &v in f {
                map[v as usize] = 0;
            }
        }
    }
    let mut positions = Vec::new();
    let mut dens = Vec::new();
    for (v, m) in map.iter_mut().enumerate() {
        if *m == 0 {
            *m = positions.len() as u32;
            positions.push(mesh.positions()[v]);
            dens.push(density[v]);
        }
    }
    let faces: Vec<[u32; 3]> = mesh
        .faces()
        .iter()
        .zip(keep)
        .filter(|(_, k)| **k)
        .map(|(f, _)| f.map(|v| map[v as usize]))
        .collect();
    Ok((TriMesh::new(positions, faces)?, dens))
}
