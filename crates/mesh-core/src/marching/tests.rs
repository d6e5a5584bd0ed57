//! Marching cubes and tetrahedra against closed forms: Euler characteristic, closedness,
//! edge-manifoldness, orientation, area and volume.

use std::f64::consts::PI;

use nalgebra::{Point3, Vector3};

use super::*;

/// (χ, closed and edge-manifold, area, signed volume).
fn measure(m: &TriMesh) -> (i64, bool, f64, f64) {
    let e = m.edges();
    let closed = (0..e.len()).all(|i| e.valence(i) == 2);
    let chi = m.n_vertices() as i64 - e.len() as i64 + m.n_faces() as i64;
    let (mut area, mut vol) = (0.0, 0.0);
    for f in 0..m.n_faces() {
        let [a, b, c] = m.triangle(f);
        area += 0.5 * (b - a).cross(&(c - a)).norm();
        vol += a.coords.dot(&b.coords.cross(&c.coords)) / 6.0;
    }
    (chi, closed, area, vol)
}

fn cube_grid(half: f64, h: f64) -> Result<Grid> {
    let n = (2.0 * half / h).round() as usize + 1;
    // A small irrational shift keeps samples off the level set and off symmetry planes.
    let o = -half + 0.013_7 * h;
    Grid::new(Point3::new(o, o, o), Vector3::repeat(h), [n, n, n])
}

fn torus_sdf(p: &Point3<f64>, c: Vector3<f64>, big: f64, small: f64) -> f64 {
    let q = p - c;
    let d = (q.x * q.x + q.y * q.y).sqrt() - big;
    (d * d + q.z * q.z).sqrt() - small
}

type Method = fn(&Grid, &[f64], f64) -> Result<TriMesh>;
const METHODS: [(&str, Method); 2] =
    [("cubes", marching_cubes), ("tetrahedra", marching_tetrahedra)];

#[test]
fn sphere_area_volume_and_chi() -> Result<()> {
    let grid = cube_grid(1.3, 0.04)?;
    let values = grid.sample(|p| p.coords.norm() - 1.0);
    for (name, method) in METHODS {
        let m = method(&grid, &values, 0.0)?;
        let (chi, closed, area, vol) = measure(&m);
        assert!(closed, "{name}: not closed/edge-manifold");
        assert_eq!(chi, 2, "{name}");
        assert!((area / (4.0 * PI) - 1.0).abs() < 1e-2, "{name}: area {area}");
        assert!(
            (vol / (4.0 / 3.0 * PI) - 1.0).abs() < 5e-3,
            "{name}: volume {vol} (positive = outward)"
        );
    }
    Ok(())
}

#[test]
fn torus_area_volume_and_chi() -> Result<()> {
    let (big, small) = (1.0, 0.35);
    let grid = cube_grid(1.5, 0.03)?;
    let values = grid.sample(|p| torus_sdf(p, Vector3::zeros(), big, small));
    for (name, method) in METHODS {
        let m = method(&grid, &values, 0.0)?;
        let (chi, closed, area, vol) = measure(&m);
        assert!(closed, "{name}");
        assert_eq!(chi, 0, "{name}");
        assert!((area / (4.0 * PI * PI * big * small) - 1.0).abs() < 1e-2, "{name}: area {area}");
        assert!(
            (vol / (2.0 * PI * PI * big * small * small) - 1.0).abs() < 1e-2,
            "{name}: volume {vol}"
        );
    }
    Ok(())
}

#[test]
fn double_torus_chi() -> Result<()> {
    let grid = cube_grid(1.6, 0.025)?;
    let f = |p: &Point3<f64>| {
        torus_sdf(p, Vector3::new(-0.7, 0.0, 0.0), 0.6, 0.2).min(torus_sdf(
            p,
            Vector3::new(0.7, 0.0, 0.0),
            0.6,
            0.2,
        ))
    };
    for (name, m) in [
        ("cubes", marching_cubes_fn(&grid, f, 0.0)?),
        ("tetrahedra", marching_tetrahedra_fn(&grid, f, 0.0)?),
    ] {
        let (chi, closed, _, vol) = measure(&m);
        assert!(closed, "{name}");
        assert_eq!(chi, -2, "{name}");
        assert!(vol > 0.0);
    }
    Ok(())
}

#[test]
fn noisy_field_stays_manifold() -> Result<()> {
    // A rough field with many ambiguous faces and cubes: topology must still be consistent.
    use rand::{Rng, SeedableRng};
    let grid = Grid::new(Point3::origin(), Vector3::repeat(1.0), [24, 24, 24])?;
    let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
    let [nx, ny, nz] = grid.dims();
    let values: Vec<f64> = (0..grid.len())
        .map(|n| {
            let (i, j, k) = (n % nx, (n / nx) % ny, n / (nx * ny));
            let border = i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1;
            if border { 1.0 } else { rng.random_range(-1.0..1.0) }
        })
        .collect();
    for (name, method) in METHODS {
        let m = method(&grid, &values, 0.1)?;
        let (_, closed, _, _) = measure(&m);
        assert!(closed, "{name}: a closed level set gave an open or non-manifold mesh");
    }
    Ok(())
}

#[test]
fn iso_value_and_exact_zeros() -> Result<()> {
    // Integer-valued field: many samples exactly at the iso-value.
    let grid = Grid::new(Point3::origin(), Vector3::repeat(1.0), [9, 9, 9])?;
    let values =
        grid.sample(|p| ((p.x - 4.0).abs() + (p.y - 4.0).abs() + (p.z - 4.0).abs()).round());
    for (name, method) in METHODS {
        let m = method(&grid, &values, 3.0)?;
        let (chi, closed, _, vol) = measure(&m);
        assert!(closed && chi == 2 && vol > 0.0, "{name}: chi {chi}, closed {closed}, vol {vol}");
    }
    Ok(())
}

#[test]
fn bad_input() -> Result<()> {
    let o = Point3::origin();
    assert!(matches!(
        Grid::new(o, Vector3::repeat(1.0), [0, 4, 4]),
        Err(MeshError::GridDimension { .. })
    ));
    assert!(matches!(
        Grid::new(o, Vector3::repeat(1.0), [1, 4, 4]),
        Err(MeshError::GridDimension { .. })
    ));
    assert!(Grid::new(o, Vector3::new(1.0, 0.0, 1.0), [4, 4, 4]).is_err());
    let g = Grid::new(o, Vector3::repeat(1.0), [4, 4, 4])?;
    assert!(marching_cubes(&g, &[0.0; 10], 0.0).is_err());
    let mut v = vec![1.0; 64];
    v[5] = f64::NAN;
    assert!(matches!(marching_cubes(&g, &v, 0.0), Err(MeshError::NonFiniteValue { index: 5 })));
    assert!(matches!(marching_tetrahedra(&g, &[1.0; 64], 0.0), Err(MeshError::Empty { .. })));
    assert!(marching_cubes(&g, &[1.0; 64], f64::NAN).is_err());
    // The first bad value is named across the check's chunks (of 2¹⁴ values).
    let big = Grid::new(o, Vector3::repeat(1.0), [50, 50, 40])?;
    let mut v = vec![1.0; big.len()];
    v[90_000] = f64::NAN;
    v[70_001] = f64::NEG_INFINITY;
    assert!(matches!(
        marching_cubes(&big, &v, 0.0),
        Err(MeshError::NonFiniteValue { index: 70_001 })
    ));
    Ok(())
}

#[test]
fn same_output_for_any_thread_count() -> Result<()> {
    let grid = cube_grid(1.3, 0.1)?;
    let f = |p: &Point3<f64>| p.coords.norm() - 1.0;
    let a = marching_cubes_fn(&grid, f, 0.0)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| MeshError::InvalidArgument(e.to_string()))?;
    let b = pool.install(|| marching_cubes_fn(&grid, f, 0.0))?;
    assert_eq!(a, b);
    Ok(())
}

#[test]
fn sparse_cells_give_the_dense_mesh() {
    // A genus-2-ish field with ambiguous faces: listing only the crossed cells gives the same
    // triangles (up to vertex numbering) as the dense grid.
    let grid =
        Grid::new(Point3::new(-1.6, -1.2, -1.2), Vector3::repeat(0.08), [41, 31, 31]).unwrap();
    let f = |p: &Point3<f64>| {
        let a = ((p.x - 0.6).powi(2) + p.y * p.y).sqrt() - 0.5;
        let b = ((p.x + 0.6).powi(2) + p.y * p.y).sqrt() - 0.5;
        a.min(b).hypot(p.z) - 0.25 + 0.02 * (7.0 * p.x).sin()
    };
    let values = grid.sample(f);
    let dense = marching_cubes(&grid, &values, 0.0).unwrap();
    let [nx, ny, nz] = grid.dims();
    let mut cells = Vec::new();
    for k in (0..nz - 1).rev() {
        for j in 0..ny - 1 {
            for i in 0..nx - 1 {
                let v: [f64; 8] = std::array::from_fn(|c| {
                    values[grid.index(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2))]
                });
                if v.iter().any(|x| *x < 0.0) && v.iter().any(|x| *x >= 0.0) {
                    cells.push(SparseCell { corner: [i as u32, j as u32, k as u32], values: v });
                }
            }
        }
    }
    let sparse =
        marching_cubes_sparse(Point3::new(-1.6, -1.2, -1.2), Vector3::repeat(0.08), &cells, 0.0)
            .unwrap();
    assert_eq!(sparse.n_faces(), dense.n_faces());
    assert_eq!(sparse.n_vertices(), dense.n_vertices());
    let (ts, td) = (sparse.topology(), dense.topology());
    assert_eq!(ts.euler_characteristic(), td.euler_characteristic());
    assert!(ts.is_closed() && ts.is_edge_manifold() && ts.is_orientable());
    let vol = |m: &TriMesh| crate::geometry::signed_volume(m);
    assert!((vol(&sparse) - vol(&dense)).abs() < 1e-12);
    // Bad input.
    let mut bad = cells.clone();
    bad[0].values[3] = f64::NAN;
    assert!(marching_cubes_sparse(Point3::origin(), Vector3::repeat(0.1), &bad, 0.0).is_err());
    assert!(
        marching_cubes_sparse(Point3::origin(), Vector3::repeat(0.1), &cells, f64::NAN).is_err()
    );
    assert!(marching_cubes_sparse(Point3::origin(), Vector3::repeat(0.1), &[], 0.0).is_err());
}
