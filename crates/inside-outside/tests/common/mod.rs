//! Shared helpers of the integration tests.
#![allow(dead_code)]

use meridian_mesh_core::{TriMesh, shapes};
use nalgebra::Point3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// The faces of a unit icosphere whose centroid has `z > 0`: an open hemisphere.
pub fn hemisphere(subdivisions: u32) -> TriMesh {
    let s = shapes::icosphere(subdivisions).expect("icosphere");
    let faces: Vec<[u32; 3]> = s
        .faces()
        .iter()
        .copied()
        .filter(|f| f.iter().map(|&v| s.positions()[v as usize].z).sum::<f64>() > 0.0)
        .collect();
    TriMesh::new(s.positions().to_vec(), faces).expect("hemisphere")
}

/// A UV hemisphere of the unit sphere (`z ≥ 0`) with `rings` latitude rings and `m` longitudes:
/// its rim is a planar regular `m`-gon in `z = 0`. Outward normals.
pub fn uv_hemisphere(rings: u32, m: u32) -> TriMesh {
    let mut pos = vec![Point3::new(0.0, 0.0, 1.0)];
    for i in 1..=rings {
        let t = f64::from(i) / f64::from(rings) * std::f64::consts::FRAC_PI_2;
        for j in 0..m {
            let p = f64::from(j) / f64::from(m) * std::f64::consts::TAU;
            let z = if i == rings { 0.0 } else { t.cos() };
            pos.push(Point3::new(t.sin() * p.cos(), t.sin() * p.sin(), z));
        }
    }
    let ring = |i: u32, j: u32| 1 + (i - 1) * m + j % m;
    let mut faces = Vec::new();
    for j in 0..m {
        faces.push([0, ring(1, j), ring(1, j + 1)]);
    }
    for i in 1..rings {
        for j in 0..m {
            let (a, b, c, d) = (ring(i, j), ring(i, j + 1), ring(i + 1, j), ring(i + 1, j + 1));
            faces.push([a, c, d]);
            faces.push([a, d, b]);
        }
    }
    TriMesh::new(pos, faces).expect("uv hemisphere")
}

/// `n` seeded uniform points in the box `[lo, hi]³`.
pub fn random_points(n: usize, lo: f64, hi: f64, seed: u64) -> Vec<Point3<f64>> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            Point3::new(
                rng.random_range(lo..hi),
                rng.random_range(lo..hi),
                rng.random_range(lo..hi),
            )
        })
        .collect()
}

/// Distance from `q` to the unit sphere approximated by an icosphere: how far from its surface.
pub fn sphere_gap(q: &Point3<f64>) -> f64 {
    (q.coords.norm() - 1.0).abs()
}
