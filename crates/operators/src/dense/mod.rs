//! Small dense linear algebra: the closest rotation to a 3 × 3 matrix (ARAP local steps, ICP)
//! and the Cholesky factor of a small dense Hermitian block (LSCM's boundary Schur complement),
//! so that no crate but this one calls faer's or nalgebra's factorisations for them.

mod cholesky;
mod rotation;

pub use cholesky::DenseCholesky;
pub use rotation::closest_rotation;
