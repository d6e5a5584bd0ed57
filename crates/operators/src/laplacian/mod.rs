//! Discrete Laplacians as sparse matrices, in libigl's sign convention.
//!
//! Every Laplacian here is **negative semi-definite** (libigl's `cotmatrix`): off-diagonal
//! entries are the (non-negative, for Delaunay meshes) edge weights, the diagonal is minus the row
//! sum, rows sum to zero. geometry-central, potpourri3d and `robust_laplacian` return the positive
//! semi-definite `−L`; heat-type systems read `M − tL` here.
//!
//! - [`cotan_laplacian`]: `L_ij = ½(cot α_ij + cot β_ij)`, boundary edges take their one angle
//!   (libigl `cotmatrix`). Defined on any triangle mesh, non-manifold edges included (their
//!   weight sums every incident face, as libigl does).
//! - [`uniform_laplacian`]: the graph Laplacian, `L_ij = 1` for every edge.
//! - [`crouzeix_raviart_laplacian`] (with [`crouzeix_raviart_mass`], [`edge_midpoint_average`]):
//!   the edge-midpoint Laplacian (libigl's `crouzeix_raviart_cotmatrix`, negated to this sign),
//!   linear-precise at the interior edges of flat meshes.
//! - [`intrinsic_delaunay_laplacian`]: the cotangent Laplacian of the intrinsic Delaunay
//!   triangulation (Bobenko–Springborn 2007; Sharp–Crane 2020), whose weights are never
//!   negative; it needs edge-manifold, consistently oriented input.
//!
//! Assembly: per-face cotangents in parallel, per-edge weights gathered in face order, and a
//! pattern ([`crate::VertexPattern`]) built from the mesh's sorted edges: deterministic for any
//! thread count.

mod cotan;
mod crouzeix_raviart;
mod intrinsic;
mod uniform;

pub use cotan::{
    CotanParams, Degenerate, corner_cotangents, cotan_laplacian, cotan_laplacian_from_corners,
    cotan_laplacian_with, edge_cotan_weights,
};
pub use crouzeix_raviart::{
    crouzeix_raviart_laplacian, crouzeix_raviart_mass, edge_midpoint_average,
};
pub use intrinsic::{IntrinsicDelaunay, intrinsic_delaunay_laplacian};
pub use uniform::uniform_laplacian;

/// Degenerate-face threshold shared with the gradient (see the cotangent module).
pub(crate) const DEGENERATE_RATIO_PUB: f64 = cotan::DEGENERATE_RATIO;
