//! The crease-aware hybrid against plain heat and exact distances. Error figures are relative to
//! the exact distance per vertex (sources excluded), measured values stated per test.
#![allow(missing_docs, clippy::unwrap_used, clippy::print_stderr)]

use std::path::PathBuf;

use meridian_geodesics::hybrid::{Barriers, CreaseRule, HybridParams, HybridSolver, barrier_edges};
use meridian_geodesics::{
    ExactGeodesics, ExactParams, GeodesicsError, HeatParams, HeatSolver, LaplacianKind,
    SurfacePoint, exact_distance,
};
use meridian_mesh_core::TriMesh;
use meridian_mesh_core::shapes;
use meridian_mesh_core::subdivide::midpoint_n;

fn cube(levels: u32) -> TriMesh {
    midpoint_n(&shapes::cube().unwrap(), levels).unwrap()
}

/// Vertices within `k` edge rings of a cut vertex.
fn near_cuts(mesh: &TriMesh, solver: &HybridSolver, k: u32) -> Vec<bool> {
    let mut near = solver.patches().is_cut.clone();
    for _ in 0..k {
        let mut next = near.clone();
        for &[a, b] in mesh.edges().vertices() {
            if near[a as usize] || near[b as usize] {
                next[a as usize] = true;
                next[b as usize] = true;
            }
        }
        near = next;
    }
    near
}

/// Mean of `|d − exact| / exact` over the selected vertices with a positive exact distance.
fn mean_rel(d: &[f64], exact: &[f64], keep: &[bool]) -> f64 {
    let (mut s, mut n) = (0.0, 0);
    for v in 0..d.len() {
        if keep[v] && exact[v] > 0.0 {
            s += (d[v] - exact[v]).abs() / exact[v];
            n += 1;
        }
    }
    s / n as f64
}

#[test]
fn without_creases_it_is_the_heat_method() {
    let mesh = shapes::icosphere(3).unwrap();
    let hybrid = HybridSolver::new(&mesh, &HybridParams::default()).unwrap();
    assert!(hybrid.barriers().is_empty());
    assert_eq!(hybrid.band_fraction(), 0.0);
    let heat = HeatSolver::new(&mesh, &HeatParams::default()).unwrap();
    let sets: [&[SurfacePoint]; 3] = [
        &[SurfacePoint::Vertex(0)],
        &[SurfacePoint::Vertex(5), SurfacePoint::Vertex(300)],
        &[SurfacePoint::Face { face: 11, bary: [0.2, 0.3, 0.5] }],
    ];
    for s in sets {
        let (a, b) = (hybrid.distance(s).unwrap(), heat.distance(s).unwrap());
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() <= 1e-12 * (1.0 + y.abs()), "{x} vs {y}");
        }
    }
}

#[test]
fn barriers_on_a_cube() {
    // 12 cube edges, each split into 2^levels edges; the face diagonals are flat.
    assert_eq!(barrier_edges(&shapes::cube().unwrap(), 30.0).unwrap().len(), 12);
    for levels in [1, 2, 3] {
        let mesh = cube(levels);
        let b = Barriers::detect(&mesh, 30.0).unwrap();
        assert_eq!(b.len(), 12 << levels);
        // 90° creases: none above 95°, all above 85°.
        assert!(Barriers::detect(&mesh, 95.0).unwrap().is_empty());
        assert_eq!(Barriers::detect(&mesh, 85.0).unwrap().len(), 12 << levels);
        let solver = HybridSolver::new(&mesh, &HybridParams::default()).unwrap();
        assert_eq!(solver.patches().patches.len(), 6);
        let n_cut = solver.patches().is_cut.iter().filter(|&&c| c).count();
        assert_eq!(n_cut, 8 + 12 * ((1 << levels) - 1));
    }
    // A cube's crease edges form one chain: kept up to its length, dropped beyond.
    let m = cube(1);
    let b = Barriers::detect(&m, 30.0).unwrap();
    assert_eq!(b.clone().without_short_chains(&m, 24).len(), 24);
    assert!(b.without_short_chains(&m, 25).is_empty());
    let none = HybridParams { crease: CreaseRule::angle_only(30.0, 25), ..HybridParams::default() };
    assert_eq!(HybridSolver::new(&m, &none).unwrap().patches().patches.len(), 1);
    // Boundary edges are never barriers, however sharp the fold next to them.
    assert!(barrier_edges(&shapes::grid(4, 4).unwrap(), 0.0).unwrap().is_empty());
}

#[test]
fn closer_to_exact_than_heat_near_the_creases_of_a_cube() {
    let mesh = cube(3);
    let hybrid = HybridSolver::new(&mesh, &HybridParams::default()).unwrap();
    let near = near_cuts(&mesh, &hybrid, 2);
    let [h_near, y_near, h_all, y_all] =
        errors_against_exact(&mesh, &hybrid, &[0, 77, 160, 300], &near);
    eprintln!(
        "near creases: heat {h_near:.4}, hybrid {y_near:.4}; all: heat {h_all:.4}, hybrid {y_all:.4}"
    );
    // Measured: near creases heat 2.1%, hybrid 0.30%; overall heat 2.1%, hybrid 0.39%.
    assert!(y_near < 0.006, "hybrid near creases {y_near}");
    assert!(y_near < h_near / 3.0, "hybrid {y_near} vs heat {h_near}");
    assert!(y_all < h_all / 3.0, "hybrid {y_all} vs heat {h_all}");
}

#[test]
fn face_and_edge_point_sources() {
    let mesh = cube(3);
    let hybrid = HybridSolver::new(&mesh, &HybridParams::default()).unwrap();
    let src = SurfacePoint::Face { face: 40, bary: [0.2, 0.3, 0.5] };
    let e = ExactGeodesics::new(&mesh)
        .unwrap()
        .propagate(&[src], &ExactParams::default())
        .unwrap()
        .into_distances();
    let d = hybrid.distance(&[src]).unwrap();
    let h = hybrid.heat().distance(&[src]).unwrap();
    let worst = |x: &[f64]| x.iter().zip(&e).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    let all = vec![true; d.len()];
    let (wy, wh) = (worst(&d), worst(&h));
    let (my, mh) = (mean_rel(&d, &e, &all), mean_rel(&h, &e, &all));
    eprintln!(
        "face point: worst hybrid {wy:.4} heat {wh:.4}; mean rel hybrid {my:.4} heat {mh:.4}"
    );
    assert!(wy < wh && my < mh / 2.0, "hybrid {wy} {my} vs heat {wh} {mh}");
    // Within the face the distance is the straight line.
    let p = src.position(&mesh);
    for v in mesh.faces()[40] {
        assert!((d[v as usize] - (mesh.positions()[v as usize] - p).norm()).abs() < 1e-12);
    }
    let on_edge = hybrid.distance(&[SurfacePoint::Edge { edge: 3, t: 0.5 }]).unwrap();
    assert!(on_edge.iter().all(|x| x.is_finite() && *x >= 0.0));
}

#[test]
fn deterministic_across_runs_and_thread_counts() {
    let mesh = cube(3);
    let src = [SurfacePoint::Vertex(11), SurfacePoint::Vertex(200)];
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(|| {
            HybridSolver::new(&mesh, &HybridParams::default()).unwrap().distance(&src).unwrap()
        })
    };
    let a = run(1);
    assert_eq!(a, run(1));
    assert_eq!(a, run(3));
    // Several source sets at once give the same fields as one at a time.
    let solver = HybridSolver::new(&mesh, &HybridParams::default()).unwrap();
    let other = [SurfacePoint::Vertex(42)];
    let sets: [&[SurfacePoint]; 2] = [&src, &other];
    let both = solver.distances(&sets).unwrap();
    assert_eq!(both[0], a);
    assert_eq!(both[1], solver.distance(&other).unwrap());
    let with_empty: [&[SurfacePoint]; 2] = [&src, &[]];
    assert!(matches!(solver.distances(&with_empty), Err(GeodesicsError::EmptySources)));
}

#[test]
fn unreachable_components_are_infinite() {
    let (a, b) = (cube(2), cube(1));
    let mut pos = a.positions().to_vec();
    pos.extend(b.positions().iter().map(|p| p + meridian_mesh_core::nalgebra::Vector3::x() * 3.0));
    let off = a.n_vertices() as u32;
    let mut faces = a.faces().to_vec();
    faces.extend(b.faces().iter().map(|t| t.map(|v| v + off)));
    let mesh = TriMesh::new(pos, faces).unwrap();
    let d = HybridSolver::new(&mesh, &HybridParams::default())
        .unwrap()
        .distance(&[SurfacePoint::Vertex(0)])
        .unwrap();
    assert!(d[..off as usize].iter().all(|x| x.is_finite()));
    assert!(d[off as usize..].iter().all(|x| x.is_infinite()));
}

#[test]
fn bad_input_is_an_error() {
    let mesh = cube(1);
    let p = HybridParams::default();
    let s = HybridSolver::new(&mesh, &p).unwrap();
    assert!(matches!(s.distance(&[]), Err(GeodesicsError::EmptySources)));
    assert!(matches!(
        s.distance(&[SurfacePoint::Vertex(10_000)]),
        Err(GeodesicsError::SourceOutOfRange { index: 10_000, .. })
    ));
    assert!(matches!(
        s.distance(&[SurfacePoint::Edge { edge: 10_000, t: 0.5 }]),
        Err(GeodesicsError::EdgeOutOfRange { .. })
    ));
    assert!(matches!(
        s.distance(&[SurfacePoint::Face { face: 0, bary: [0.5, 0.6, 0.1] }]),
        Err(GeodesicsError::InvalidBarycentric { .. })
    ));
    let bad = |q: HybridParams| {
        matches!(HybridSolver::new(&mesh, &q), Err(GeodesicsError::InvalidParameter { .. }))
    };
    let rule = |r: CreaseRule| HybridParams { crease: r, ..p.clone() };
    let d = CreaseRule::default();
    assert!(bad(rule(CreaseRule { angle: 180.0, ..d.clone() })));
    assert!(bad(rule(CreaseRule { angle: f64::NAN, ..d.clone() })));
    assert!(bad(rule(CreaseRule { flank_angle: -1.0, ..d.clone() })));
    assert!(bad(rule(CreaseRule { strong_angle: f64::NAN, ..d })));
    assert!(bad(HybridParams { band_rings: 0, ..p.clone() }));
    assert!(bad(HybridParams { iterations: 0, ..p.clone() }));
    assert!(bad(HybridParams { source_radius: -1.0, ..p.clone() }));
    assert!(bad(HybridParams {
        heat: HeatParams { laplacian: LaplacianKind::IntrinsicDelaunay, ..HeatParams::default() },
        ..p.clone()
    }));
    assert!(bad(HybridParams {
        heat: HeatParams { time_factor: 0.0, ..HeatParams::default() },
        ..p
    }));
}

fn dev_mesh(name: &str) -> Option<TriMesh> {
    let root = std::env::var("MERIDIAN_DATA").map(PathBuf::from).unwrap_or_else(|_| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/meshes")
    });
    let path = root.join(name);
    if !path.exists() {
        eprintln!("skipped: dev mesh {} not found (set MERIDIAN_DATA)", path.display());
        return None;
    }
    Some(meridian_mesh_core::io::read(&path).unwrap())
}

#[test]
fn beats_heat_near_the_creases_of_fandisk() {
    let Some(mesh) = dev_mesh("fandisk.off") else { return };
    let hybrid = HybridSolver::new(&mesh, &HybridParams::default()).unwrap();
    let heat = HeatSolver::new(&mesh, &HeatParams::default()).unwrap();
    let near = near_cuts(&mesh, &hybrid, 2);
    let s = 2409u32;
    let src = [SurfacePoint::Vertex(s)];
    let e = exact_distance(&mesh, &[s]).unwrap();
    let h = mean_rel(&heat.distance(&src).unwrap(), &e, &near);
    let y = mean_rel(&hybrid.distance(&src).unwrap(), &e, &near);
    eprintln!("fandisk near creases: heat {h:.5}, hybrid {y:.5}");
    assert!(y < 0.75 * h, "hybrid {y} vs heat {h}");
}

/// Mean relative errors of heat and of `hybrid` against exact distances from each of `sources`,
/// near the creases (`near`) and over every vertex: `[heat near, hybrid near, heat all, hybrid
/// all]`.
fn errors_against_exact(
    mesh: &TriMesh,
    hybrid: &HybridSolver,
    sources: &[u32],
    near: &[bool],
) -> [f64; 4] {
    let heat = HeatSolver::new(mesh, &HeatParams::default()).unwrap();
    let all = vec![true; mesh.n_vertices()];
    let mut out = [0.0; 4];
    for &s in sources {
        let src = [SurfacePoint::Vertex(s)];
        let e = exact_distance(mesh, &[s]).unwrap();
        let (h, y) = (heat.distance(&src).unwrap(), hybrid.distance(&src).unwrap());
        assert_eq!(y[s as usize], 0.0);
        let n = sources.len() as f64;
        out[0] += mean_rel(&h, &e, near) / n;
        out[1] += mean_rel(&y, &e, near) / n;
        out[2] += mean_rel(&h, &e, &all) / n;
        out[3] += mean_rel(&y, &e, &all) / n;
    }
    out
}

/// The first rule: the angle alone (60°), networks of at least 12 edges.
fn old_rule() -> HybridParams {
    HybridParams { crease: CreaseRule::angle_only(60.0, 12), ..HybridParams::default() }
}

#[test]
fn a_bevelled_cube_is_cut_along_its_bevels_and_corners() {
    for (n, k) in [(8u32, 1u32), (12, 2), (16, 3)] {
        let part = shapes::bevelled_cube(n, k).unwrap();
        let solver = HybridSolver::new(&part, &HybridParams::default()).unwrap();
        // 45° bevels around each face square, 60° corner creases: all of them, one network.
        assert_eq!(solver.barriers().len(), 24 * (n - k) as usize, "n {n} bevel {k}");
        assert_eq!(solver.patches().patches.len(), 18, "6 faces and 12 strips");
        // The angle alone sees only the corners' 3·k-edge chains, and drops them.
        assert!(HybridSolver::new(&part, &old_rule()).unwrap().barriers().is_empty());
    }
}

#[test]
fn the_holes_of_a_bracket_keep_their_short_rims() {
    // An L-bracket with two drilled holes of 8 sides: rims of 8 edges at 90°, walls bent 45°.
    let part = shapes::bracket(2).unwrap();
    let new = HybridSolver::new(&part, &HybridParams::default()).unwrap();
    let old = HybridSolver::new(&part, &old_rule()).unwrap();
    // Both keep the outline; only the new rule keeps the 4 rims (8 edges each, too short a
    // chain for the old rule). The walls' 45° edges have no flat flanks: not creases.
    assert_eq!(new.barriers().len(), old.barriers().len() + 4 * 8);
    // The rims cut each hole's wall off its two faces.
    assert_eq!(new.patches().patches.len(), old.patches().patches.len() + 2 * 2);
    let near = near_cuts(&part, &new, 2);
    let [h_near, y_near, ..] = errors_against_exact(&part, &new, &[0, 150], &near);
    let [_, o_near, ..] = errors_against_exact(&part, &old, &[0, 150], &near);
    eprintln!("bracket near creases: heat {h_near:.4}, old rule {o_near:.4}, new {y_near:.4}");
    assert!(y_near < o_near && o_near < h_near, "new {y_near}, old {o_near}, heat {h_near}");
}

#[test]
fn closer_to_exact_than_heat_near_the_bevels() {
    let part = shapes::bevelled_cube(16, 2).unwrap();
    let hybrid = HybridSolver::new(&part, &HybridParams::default()).unwrap();
    let near = near_cuts(&part, &hybrid, 2);
    let [h_near, y_near, h_all, y_all] =
        errors_against_exact(&part, &hybrid, &[0, 500, 1100], &near);
    eprintln!(
        "bevelled cube near creases: heat {h_near:.4}, hybrid {y_near:.4}; all: heat {h_all:.4}, hybrid {y_all:.4}"
    );
    assert!(y_near < h_near / 2.0, "hybrid {y_near} vs heat {h_near}");
    assert!(y_all < h_all, "hybrid {y_all} vs heat {h_all}");
}
