//! Point clouds to surfaces: `estimate_normals` (PCA, Open3D's `estimate_normals`),
//! `orient_normals` (Open3D's `orient_normals_consistent_tangent_plane`, then a global sign by
//! the winding number) and `poisson_reconstruction` (screened Poisson, Kazhdan & Hoppe 2013;
//! Open3D's `create_from_point_cloud_poisson`).

use meridian_mesh_core::memory;
use meridian_mesh_core::point_cloud::{
    Neighbourhood, NormalParams, PointCloud, estimate_normals as pca,
};
use meridian_reconstruction::{
    OrientParams, PoissonParams, TrimParams, orient_mst, reconstruct, trim,
};
use pyo3::prelude::*;

use crate::convert;
use crate::errors::to_py;

/// estimate_normals(P, k=12) -> (n, 3) float64
///
/// Unit normals of the points `P` `(n, 3)` by PCA over the `k` nearest points (the eigenvector
/// of the smallest eigenvalue of their covariance), signed away from the centroid. The signs
/// are not consistent on non-convex shapes: pass them to `orient_normals`.
///
/// >>> N = meridian.estimate_normals(P, k=16)
#[pyfunction]
#[pyo3(signature = (p, k = 12))]
pub fn estimate_normals<'py>(
    py: Python<'py>,
    p: &Bound<'py, PyAny>,
    k: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let points = convert::points(p, "P")?;
    let params = NormalParams { neighbourhood: Neighbourhood::Nearest(k), ..Default::default() };
    let n = py.detach(|| PointCloud::new(points).and_then(|c| pca(&c, &params))).map_err(to_py)?;
    convert::rows_out(py, &n)
}

/// orient_normals(P, N, k=12) -> (N_oriented, flipped)
///
/// Consistent orientation of the normals `N` `(n, 3)` at the points `P`: a minimum spanning tree
/// over the k-nearest-neighbour graph weighted by `1 − |nᵢ·nⱼ|` (Hoppe et al. 1992), then each
/// connected part's global sign chosen so that the cloud's winding number is about 1 inside.
/// Returns the oriented normals and how many were flipped.
///
/// >>> N2, flipped = meridian.orient_normals(P, N)
#[pyfunction]
#[pyo3(signature = (p, n, k = 12))]
pub fn orient_normals<'py>(
    py: Python<'py>,
    p: &Bound<'py, PyAny>,
    n: &Bound<'py, PyAny>,
    k: usize,
) -> PyResult<(Bound<'py, PyAny>, usize)> {
    let points = convert::points(p, "P")?;
    let normals: Vec<_> = convert::points(n, "N")?.into_iter().map(|q| q.coords).collect();
    let params = OrientParams { k, ..Default::default() };
    let o = py.detach(|| orient_mst(&points, &normals, &params)).map_err(to_py)?;
    Ok((convert::rows_out(py, &o.normals)?, o.flipped))
}

/// poisson_reconstruction(P, N, depth=8, screening=4.0, max_memory=None) -> (V, F, density)
///
/// Screened Poisson surface reconstruction of the points `P` with outward normals `N` (need
/// not be unit) on an adaptive octree of maximum `depth`, B-spline degree 2, cascadic
/// multigrid. Returns the closed surface `V`, `F` and the sample density at each vertex (trim
/// low-density triangles to open a scan, as PoissonRecon's SurfaceTrimmer). The octree and its
/// solver stay within `max_memory` bytes (default: half the available memory, as the CLI):
/// past it the depth is lowered, with a `UserWarning` saying so.
///
/// >>> V, F, density = meridian.poisson_reconstruction(P, N, depth=8)
#[pyfunction]
#[pyo3(signature = (p, n, depth = 8, screening = 4.0, max_memory = None))]
#[allow(clippy::type_complexity)]
pub fn poisson_reconstruction<'py>(
    py: Python<'py>,
    p: &Bound<'py, PyAny>,
    n: &Bound<'py, PyAny>,
    depth: u32,
    screening: f64,
    max_memory: Option<u64>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let points = convert::points(p, "P")?;
    let normals: Vec<_> = convert::points(n, "N")?.into_iter().map(|q| q.coords).collect();
    let max_memory = Some(max_memory.unwrap_or(memory::limit().bytes / 2));
    let params = PoissonParams { depth, screening, max_memory, ..Default::default() };
    let r = py.detach(|| reconstruct(&points, &normals, &params)).map_err(to_py)?;
    for note in &r.notes {
        crate::errors::warn(py, note)?;
    }
    Ok((
        convert::rows_out(py, r.mesh.positions())?,
        convert::faces_out(py, r.mesh.faces())?,
        convert::vec_out(py, r.density),
    ))
}

/// trim_by_density(V, F, density, quantile=0.1, island_fraction=0.001) -> (V, F, density)
///
/// Opens a Poisson surface where the samples were sparse (PoissonRecon's SurfaceTrimmer; in
/// Open3D, `remove_vertices_by_mask(densities < np.quantile(densities, q))`): triangles whose
/// vertices' mean `density` is below the `quantile` of the vertex densities go, then
/// face-connected islands with less than `island_fraction` of the remaining area; unused
/// vertices are dropped and `density` re-indexed. As `meridian reconstruct --trim Q`.
///
/// >>> V, F, d = meridian.poisson_reconstruction(P, N)
/// >>> V, F, d = meridian.trim_by_density(V, F, d, quantile=0.1)
#[pyfunction]
#[pyo3(signature = (v, f, density, quantile = 0.1, island_fraction = 0.001))]
#[allow(clippy::type_complexity)]
pub fn trim_by_density<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
    density: &Bound<'py, PyAny>,
    quantile: f64,
    island_fraction: f64,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let mesh = convert::mesh(v, f)?;
    let d = convert::matrix(density, "density", None)?;
    if d.ncols() != 1 {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "density: expected one value per vertex, got shape ({}, {})",
            d.nrows(),
            d.ncols()
        )));
    }
    let d: Vec<f64> = (0..d.nrows()).map(|i| d[(i, 0)]).collect();
    let params = TrimParams { quantile, island_fraction };
    let t = py.detach(|| trim(&mesh, &d, &params)).map_err(to_py)?;
    Ok((
        convert::rows_out(py, t.mesh.positions())?,
        convert::faces_out(py, t.mesh.faces())?,
        convert::vec_out(py, t.density),
    ))
}
