use nalgebra::Point3;

use crate::error::Result;
use crate::mesh::TriMesh;

/// Unit cube `[−½, ½]³`: 8 vertices, 12 outward faces, volume 1, area 6.
///
/// ```
/// let c = meridian_mesh_core::shapes::cube()?;
/// assert_eq!(c.topology().euler_characteristic(), 2);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// Never in practice (the `Result` mirrors the other generators).
pub fn cube() -> Result<TriMesh> {
    // Vertex i has coordinates (bit 0, bit 1, bit 2) of i, shifted by −½.
    let pos = (0..8u32)
        .map(|i| {
            let b = |k: u32| f64::from((i >> k) & 1) - 0.5;
            Point3::new(b(0), b(1), b(2))
        })
        .collect();
    let faces = vec![
        [0, 2, 3],
        [0, 3, 1],
        [4, 5, 7],
        [4, 7, 6],
        [0, 1, 5],
        [0, 5, 4],
        [2, 6, 7],
        [2, 7, 3],
        [0, 4, 6],
        [0, 6, 2],
        [1, 3, 7],
        [1, 7, 5],
    ];
    TriMesh::new(pos, faces)
}
