//! The stabbing grids count exactly the crossings the spatial layer's BVH counts: votes are the
//! same bits as casting every ray through `MeshBvh`, also for rays aimed at vertices and edges,
//! origins on the surface, triangles seen edge-on and degenerate ones.

mod common;

use common::random_points;
use meridian_inside_outside::rays::{RayParams, RayTest};
use meridian_mesh_core::TriMesh;
use meridian_mesh_core::shapes;
use meridian_mesh_core::spatial::{MeshBvh, Ray};
use nalgebra::{Point3, Vector3};
use proptest::prelude::*;

/// The votes of the former path: every ray through the BVH, queries outside its root box 0.
fn bvh_votes(mesh: &TriMesh, directions: &[Vector3<f64>], queries: &[Point3<f64>]) -> Vec<f64> {
    let tree = MeshBvh::new(mesh);
    let b = tree.bvh().bounds();
    queries
        .iter()
        .map(|q| {
            if !(0..3).all(|k| b.min[k] <= q[k] && q[k] <= b.max[k]) {
                return 0.0;
            }
            let odd = directions
                .iter()
                .filter(|d| tree.hit_count(&Ray::new(*q, **d)).expect("ray") % 2 == 1)
                .count();
            odd as f64 / directions.len() as f64
        })
        .collect()
}

/// Random points in the box, the vertices, edge midpoints, face centroids, and points from
/// which each direction's ray passes (up to rounding) through a vertex or an edge midpoint.
fn hard_queries(mesh: &TriMesh, directions: &[Vector3<f64>], seed: u64) -> Vec<Point3<f64>> {
    let mut q = random_points(2000, -1.6, 1.6, seed);
    let mut targets: Vec<Point3<f64>> = mesh.positions().to_vec();
    for f in mesh.faces().iter().take(200) {
        let p = f.map(|v| mesh.positions()[v as usize]);
        targets.push(Point3::from((p[0].coords + p[1].coords) * 0.5));
        targets.push(Point3::from((p[0].coords + p[1].coords + p[2].coords) / 3.0));
    }
    for (i, t) in targets.iter().enumerate() {
        q.push(*t);
        let d = directions[i % directions.len()];
        q.push(t - d * 0.37);
        q.push(t - d * 1.5);
    }
    q
}

fn assert_same(mesh: &TriMesh, t: &RayTest, queries: &[Point3<f64>]) {
    let old = bvh_votes(mesh, t.directions(), queries);
    let new = t.votes(queries).expect("votes");
    for (i, (a, b)) in old.iter().zip(&new).enumerate() {
        assert_eq!(a.to_bits(), b.to_bits(), "query {i} {:?}", queries[i]);
    }
    let first = t.parities(queries).expect("parities");
    let old1 = bvh_votes(mesh, &t.directions()[..1], queries);
    assert_eq!(first, old1);
}

#[test]
fn votes_match_the_bvh_on_closed_meshes() {
    for mesh in [
        shapes::torus(1.0, 0.35, 48, 24).expect("torus"),
        shapes::icosphere(3).expect("sphere"),
        shapes::cube().expect("cube"),
        shapes::double_torus(32, 12, 0.3).expect("double torus"),
    ] {
        for seed in [0, 7] {
            let t = RayTest::new(&mesh, &RayParams { rays: 9, seed }).expect("rays");
            assert_same(&mesh, &t, &hard_queries(&mesh, t.directions(), seed + 1));
        }
    }
}

#[test]
fn exact_ties_on_a_planar_grid_match() {
    // Integer vertices and axis or half-axis directions: rays hit vertices and edges exactly,
    // where the tie break decides; some triangles of the tilted copy are seen edge-on.
    let flat = shapes::grid(6, 6).expect("grid");
    let scaled: Vec<Point3<f64>> =
        flat.positions().iter().map(|p| Point3::new(p.x * 6.0, p.y * 6.0, 0.0)).collect();
    let tilted: Vec<Point3<f64>> =
        scaled.iter().map(|p| Point3::new(p.x, 0.5 * p.y, 0.5 * p.y)).collect();
    let dirs = [
        Vector3::new(0.0, 0.0, 1.0),
        Vector3::new(0.0, 0.0, -1.0),
        Vector3::new(0.0, -1.0, 1.0),
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(0.5, 0.25, -1.0),
        // Lengths far from 1: scaled to a largest component of ±1.
        Vector3::new(0.0, 3e200, -1e200),
        Vector3::new(2e-310, 0.0, 1e-310),
    ];
    for pos in [scaled, tilted] {
        let mesh = TriMesh::new(pos, flat.faces().to_vec()).expect("mesh");
        let t = RayTest::with_directions(&mesh, &dirs).expect("rays");
        assert!(t.directions().iter().all(|d| d.amax() == 1.0));
        let mut q = Vec::new();
        for j in 0..=12 {
            for i in 0..=12 {
                let p = mesh.positions()[0].coords * 0.0
                    + Vector3::new(f64::from(i) * 0.5, f64::from(j) * 0.5, 0.0);
                for h in [-2.0, -0.5, 0.0, 0.5, 2.0] {
                    q.push(Point3::new(p.x, p.y * 0.5, p.y * 0.5 + h));
                    q.push(Point3::new(p.x, p.y, h));
                }
            }
        }
        assert_same(&mesh, &t, &q);
    }
}

#[test]
fn degenerate_and_far_meshes_match() {
    let s = shapes::icosphere(2).expect("sphere");
    // A collapsed face (three collinear vertices) and a translated copy far from the origin,
    // where the coordinates' magnitude dwarfs the extent.
    let mut pos = s.positions().to_vec();
    let n = pos.len() as u32;
    pos.extend([
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(0.5, 0.5, 0.5),
        Point3::new(1.0, 1.0, 1.0),
    ]);
    let mut faces = s.faces().to_vec();
    faces.push([n, n + 1, n + 2]);
    let degenerate = TriMesh::new(pos, faces).expect("mesh");
    let far = TriMesh::new(
        s.positions().iter().map(|p| p + Vector3::new(1e7, -3e6, 2.5e5)).collect(),
        s.faces().to_vec(),
    )
    .expect("far");
    let huge = TriMesh::new(s.positions().iter().map(|p| p * 1e31).collect(), s.faces().to_vec())
        .expect("huge");
    let t = RayTest::new(&degenerate, &RayParams::default()).expect("rays");
    assert_same(&degenerate, &t, &hard_queries(&degenerate, t.directions(), 3));
    let t = RayTest::new(&far, &RayParams::default()).expect("rays");
    let q: Vec<Point3<f64>> = hard_queries(&s, t.directions(), 4)
        .iter()
        .map(|p| p + Vector3::new(1e7, -3e6, 2.5e5))
        .collect();
    assert_same(&far, &t, &q);
    let t = RayTest::new(&huge, &RayParams::default()).expect("rays");
    let q: Vec<Point3<f64>> =
        hard_queries(&s, t.directions(), 5).iter().map(|p| p * 1e31).collect();
    assert_same(&huge, &t, &q);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn random_directions_and_queries_match(seed in 0u64..10_000, rays in 1usize..12) {
        let mesh = shapes::torus(1.0, 0.3, 24, 12).expect("torus");
        let t = RayTest::new(&mesh, &RayParams { rays, seed }).expect("rays");
        let q = hard_queries(&mesh, t.directions(), seed);
        let old = bvh_votes(&mesh, t.directions(), &q);
        prop_assert_eq!(old, t.votes(&q).expect("votes"));
    }
}

#[test]
fn bucketed_and_per_query_casting_agree() {
    // Batches from 4096 queries are bucketed by grid cell per direction; smaller ones cast
    // query by query. Both give the BVH's bits.
    let mesh = shapes::torus(1.0, 0.35, 40, 20).expect("torus");
    let t = RayTest::new(&mesh, &RayParams::default()).expect("rays");
    let q = hard_queries(&mesh, t.directions(), 11);
    assert!(q.len() >= 4096);
    let whole = t.votes(&q).expect("whole");
    let pieces: Vec<f64> = q.chunks(100).flat_map(|c| t.votes(c).expect("piece")).collect();
    assert_eq!(whole, pieces);
    assert_eq!(whole, bvh_votes(&mesh, t.directions(), &q));
}
