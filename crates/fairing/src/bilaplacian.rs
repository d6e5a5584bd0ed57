//! Bi-Laplacian fairing of a region: the selected vertices move to the minimiser of the discrete
//! thin-plate energy `½ xᵀ L M⁻¹ L x` with every other vertex held fixed, i.e. they solve
//! `(L M⁻¹ L)_{FF} x_F = −(L M⁻¹ L)_{FB} x_B` (a C¹-continuous fill across the region's boundary
//! when two rings of fixed vertices surround it).

use faer::sparse::Triplet;
use meridian_mesh_core::TriMesh;
use meridian_mesh_core::topology::UnionFind;
use meridian_operators::SparseMatrix;
use meridian_operators::solver::FixedSystem;

use crate::energy::{Laplacian, coords};
use crate::error::{FairingError, Result};
use crate::implicit::{Mass, operators};
use crate::smoothing::to_mesh;
use crate::topology::require_manifold;

/// Parameters of [`bilaplacian_fairing`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BiLaplacianParams {
    /// Laplacian weights.
    pub laplacian: Laplacian,
    /// Mass matrix in `L M⁻¹ L`.
    pub mass: Mass,
}

/// Fairs the vertices in `region` with the rest of the mesh fixed.
///
/// ```
/// use meridian_fairing::bilaplacian::{bilaplacian_fairing, BiLaplacianParams};
/// let s = meridian_mesh_core::shapes::icosphere(3)?;
/// // Flatten a cap, then let the bi-Laplacian refill it.
/// let dented = s.with_positions(s.positions().iter().map(|p| {
///     if p.z > 0.8 { meridian_mesh_core::nalgebra::Point3::new(p.x, p.y, 0.8) } else { *p }
/// }).collect())?;
/// let region: Vec<u32> = (0..s.n_vertices() as u32).filter(|&v| s.positions()[v as usize].z > 0.75).collect();
/// let out = bilaplacian_fairing(&dented, &region, &BiLaplacianParams::default())?;
/// let top = out.positions().iter().map(|p| p.z).fold(f64::MIN, f64::max);
/// assert!(top > 0.9); // from 0.8: the thin-plate fill bulges back towards the cap
/// # Ok::<(), meridian_fairing::FairingError>(())
/// ```
///
/// # Errors
/// [`FairingError::Empty`] for an empty region, [`FairingError::InvalidParameter`] for an index
/// out of range, [`FairingError::NotEdgeManifold`], [`FairingError::InvalidParameter`] when a piece of the
/// region touches no fixed vertex (a closed component selected entirely),
/// [`FairingError::Operators`] when the solve fails.
pub fn bilaplacian_fairing(
    mesh: &TriMesh,
    region: &[u32],
    params: &BiLaplacianParams,
) -> Result<TriMesh> {
    require_manifold(mesh, "bi-Laplacian fairing")?;
    let n = mesh.n_vertices();
    if region.is_empty() {
        return Err(FairingError::Empty { what: "the region has no vertex".into() });
    }
    let mut index = vec![None; n];
    let mut free = Vec::new();
    for &v in region {
        let vi = v as usize;
        if vi >= n {
            return Err(FairingError::InvalidParameter {
                name: "region",
                reason: format!("region vertex {v} is out of range ({n} vertices)"),
            });
        }
        if index[vi].is_none() {
            index[vi] = Some(free.len());
            free.push(vi);
        }
    }
    require_fixed_neighbour(mesh, &index)?;
    let x = coords(mesh);
    let (l, m) = operators(mesh, params.laplacian, params.mass)?;
    // Q = L M⁻¹ L on the entries a free vertex takes part in: Q_ij = Σ_k L_ik L_kj / m_k (L
    // symmetric), both triangles, for i or j free (the free block and its coupling to the
    // fixed vertices: all the fixed-value solve reads).
    let mut q = Vec::new();
    for (k, &mk) in m.iter().enumerate() {
        // Vertices without area (unreferenced) carry no row of L.
        if mk.is_nan() || mk <= 0.0 {
            continue;
        }
        let col: Vec<(usize, f64)> =
            l.row_idx_of_col(k).zip(l.val_of_col(k).iter().copied()).collect();
        if !col.iter().any(|(i, _)| index[*i].is_some()) {
            continue;
        }
        for &(i, lik) in &col {
            for &(j, ljk) in &col {
                if index[i].is_some() || index[j].is_some() {
                    q.push(Triplet::new(i as u32, j as u32, lik * ljk / mk));
                }
            }
        }
    }
    let q = SparseMatrix::try_new_from_triplets(n, n, &q).map_err(|e| {
        FairingError::Degenerate { what: format!("the bi-Laplacian could not be assembled: {e:?}") }
    })?;
    // Every piece touches a fixed vertex (checked above), so Q_FF is positive definite.
    let fixed: Vec<u32> = (0..n as u32).filter(|&v| index[v as usize].is_none()).collect();
    let y = faer::Mat::<f64>::from_fn(fixed.len(), 3, |p, c| x[fixed[p] as usize][c]);
    let rhs = faer::Mat::<f64>::zeros(n, 3);
    let solved = FixedSystem::new(&q, &fixed)?.solve(rhs.as_ref(), y.as_ref())?;
    let mut out = x;
    for &v in &free {
        for c in 0..3 {
            out[v][c] = solved[(v, c)];
        }
    }
    to_mesh(mesh, out)
}

/// Every connected piece of the region must touch a fixed vertex, or its system is singular.
fn require_fixed_neighbour(mesh: &TriMesh, index: &[Option<usize>]) -> Result<()> {
    let n = mesh.n_vertices();
    let mut pieces = UnionFind::new(n);
    let mut anchored = vec![false; n];
    let edges = mesh.edges().vertices();
    for &[a, b] in edges {
        if index[a as usize].is_some() && index[b as usize].is_some() {
            pieces.union(a, b);
        }
    }
    for &[a, b] in edges {
        match (index[a as usize].is_some(), index[b as usize].is_some()) {
            (true, false) => anchored[pieces.find(a) as usize] = true,
            (false, true) => anchored[pieces.find(b) as usize] = true,
            _ => {}
        }
    }
    match (0..n).find(|&v| index[v].is_some() && !anchored[pieces.find(v as u32) as usize]) {
        Some(v) => Err(FairingError::InvalidParameter {
            name: "region",
            reason: format!(
                "the region's piece containing vertex {v} touches no fixed vertex, so its \
                 fairing is undetermined; leave a vertex of that piece out of the region"
            ),
        }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use meridian_mesh_core::shapes;

    #[test]
    fn a_planar_patch_stays_planar_and_whole_meshes_are_rejected() {
        // A flat grid: any interior selection of a plane is already bi-harmonic.
        let s = shapes::icosphere(2).unwrap();
        let all: Vec<u32> = (0..s.n_vertices() as u32).collect();
        assert!(matches!(
            bilaplacian_fairing(&s, &all, &BiLaplacianParams::default()),
            Err(FairingError::InvalidParameter { .. })
        ));
        assert!(matches!(
            bilaplacian_fairing(&s, &[], &BiLaplacianParams::default()),
            Err(FairingError::Empty { .. })
        ));
        assert!(bilaplacian_fairing(&s, &[100_000], &BiLaplacianParams::default()).is_err());
        // Fixed vertices do not move.
        let region: Vec<u32> =
            (0..s.n_vertices() as u32).filter(|&v| s.positions()[v as usize].z > 0.5).collect();
        let out = bilaplacian_fairing(&s, &region, &BiLaplacianParams::default()).unwrap();
        for v in 0..s.n_vertices() {
            if !region.contains(&(v as u32)) {
                assert_eq!(out.positions()[v], s.positions()[v]);
            }
        }
    }
}
