//! Criterion benchmarks of Meridian. The benches live in `benches/benches/<area>.rs`; run them
//! with `cargo bench -p meridian-benches`. Cross-library timings (against libigl, trimesh...) are
//! made by `cargo xtask bench` and written to `docs/benchmarks.md`.
//!
//! This library only holds shared inputs of the benches.
//!
//! ```
//! let m = meridian_benches::sphere(2)?;
//! assert_eq!(m.n_faces(), 320);
//! # Ok::<(), meridian_mesh_core::MeshError>(())
//! ```

use meridian_mesh_core::{TriMesh, shapes};

/// The unit icosphere with `20·4ⁿ` faces, a benchmark input that needs no file.
///
/// # Errors
/// Only on index overflow for huge `n`.
pub fn sphere(n: u32) -> meridian_mesh_core::Result<TriMesh> {
    shapes::icosphere(n)
}
