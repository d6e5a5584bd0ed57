//! # meridian-operators
//!
//! The matrices that fairing, geodesics, parameterisation and deformation are built from, and the
//! one way Meridian solves sparse systems.
//!
//! - [`laplacian`]: cotangent, uniform and intrinsic Delaunay Laplacians (libigl sign: negative
//!   semi-definite);
//! - [`mass`]: barycentric, Voronoi (mixed, Meyer et al. 2003) and full Galerkin mass matrices;
//! - [`gradient`]: the per-face gradient (3F × V, libigl's coordinate-blocked rows) and the
//!   divergence;
//! - [`dec`]: discrete exterior calculus (d0, d1, Hodge stars);
//! - [`curvature`]: angle-defect Gaussian curvature, mean curvature from the Laplacian,
//!   principal curvatures by quadric fitting;
//! - [`solver`]: the only place that calls faer's sparse factorisations: SPD (Cholesky with a
//!   shared symbolic analysis), LU, libigl's `min_quad_with_fixed`, and the closest rotation.
//!
//! Matrices are [`faer::sparse::SparseColMat<u32, f64>`] ([`SparseMatrix`]); dense inputs and
//! outputs are faer [`faer::Mat`]. Bad input (degenerate triangles, non-manifold meshes where an
//! operator needs manifoldness, indefinite systems) gives an [`OperatorsError`], never NaN.
//!
//! Which operators survive non-manifold input: everything built face by face
//! (cotangent/uniform Laplacians, mass matrices, gradient, d0/d1 and Hodge stars, angle defect,
//! mean curvature) is defined on any triangle soup, non-manifold edges summing all their faces
//! as libigl does; the intrinsic Delaunay Laplacian needs edge-manifold, oriented input.
//!
//! The first program to write with this crate is `examples/getting_started.rs`
//! (`cargo run -p meridian-operators --example operators_getting_started -- MESH`).
//!
//! ```
//! use meridian_operators::{laplacian, mass, solver::{self, SpdSolver}};
//! use faer::Mat;
//! let sphere = meridian_mesh_core::shapes::icosphere(3)?;
//! let l = laplacian::cotan_laplacian(&sphere)?;
//! let m = mass::mass_matrix(&sphere, mass::MassKind::Voronoi)?;
//! // One implicit heat step: (M − tL) u = M δ.
//! let a = solver::add_scaled(&m, &l, -1e-2)?;
//! let solver = SpdSolver::new(&a)?;
//! let mut rhs = Mat::<f64>::zeros(sphere.n_vertices(), 1);
//! rhs[(0, 0)] = 1.0;
//! let u = solver.solve(rhs.as_ref())?;
//! assert!(u[(0, 0)] > u[(100, 0)]);
//! # Ok::<(), meridian_operators::OperatorsError>(())
//! ```

// `!(x > tol)` is deliberate throughout: it is true for NaN, which must count as degenerate.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod curvature;
pub mod dec;
pub mod error;
pub mod gradient;
pub mod laplacian;
pub mod mass;
pub mod pattern;
pub mod solver;

pub use error::{OperatorsError, Result};
pub use faer;
pub use pattern::{SparseMatrix, VertexPattern};
