//! The benchmark cases: one entry each, with our side (a setup returning the timed closure) and
//! the peers' (a case name of an `xtask/py/bench_<area>.py` script).

use std::path::Path;

use anyhow::Result;
use meridian_mesh_core::Edges;

/// Which generated input a case reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Input {
    /// The ~1M-face ASCII OBJ.
    Obj1M,
    /// The ~1M-face binary PLY.
    Ply1M,
    /// A file of the dev mesh folder.
    Dev(&'static str),
    /// No file: the case makes its own input (the name is what the report shows).
    Synthetic(&'static str),
}

/// The timed work of our side, made by a setup that is not timed.
pub type Timed = Box<dyn FnMut() -> Result<()>>;

/// A peer's implementation of a case.
pub struct Peer {
    /// Column label in the report.
    pub label: &'static str,
    /// Script under `xtask/py/`.
    pub script: &'static str,
    /// Case name inside the script.
    pub case: &'static str,
}

/// One benchmark row.
pub struct Case {
    /// Name (`cargo xtask bench --case NAME`, `bench-case NAME`).
    pub name: &'static str,
    /// What is measured, for the report.
    pub what: &'static str,
    /// Input file.
    pub input: Input,
    /// Our side: setup (untimed) returning the timed closure; `None` while Meridian lacks it.
    pub ours: Option<fn(&Path) -> Result<Timed>>,
    /// The peers.
    pub peers: &'static [Peer],
}

const TRIMESH_LOAD: Peer = Peer { label: "trimesh", script: "bench_core.py", case: "load_trimesh" };
const IGL_LOAD: Peer = Peer { label: "libigl", script: "bench_core.py", case: "load_igl" };

/// Every case, in report order. Add a row (and the peer's case in its script) for a new case.
pub const CASES: &[Case] = &[
    Case {
        name: "load_obj",
        what: "read OBJ → V, F",
        input: Input::Obj1M,
        ours: Some(load),
        peers: &[TRIMESH_LOAD, IGL_LOAD],
    },
    Case {
        name: "load_ply",
        what: "read binary PLY → V, F",
        input: Input::Ply1M,
        ours: Some(load),
        peers: &[TRIMESH_LOAD, IGL_LOAD, super::python::LOAD],
    },
    Case {
        name: "topology_edges",
        what: "unique edges + face adjacency (ours: Edges::build)",
        input: Input::Ply1M,
        ours: Some(topology_edges),
        peers: &[TRIMESH_TOPOLOGY],
    },
    Case {
        name: "topology_full",
        what: "ours: TriMesh::new + topology() (edges, components, loops, manifold/orientation checks)",
        input: Input::Ply1M,
        ours: Some(topology_full),
        peers: &[TRIMESH_TOPOLOGY],
    },
    Case {
        name: "cotan_mass",
        what: "cotangent Laplacian + Voronoi mass matrix",
        input: Input::Ply1M,
        ours: Some(cotan_mass),
        peers: &[
            Peer { label: "libigl", script: "bench_operators.py", case: "cotan_mass_igl" },
            super::python::COTAN_MASS,
        ],
    },
    Case {
        name: "intrinsic_delaunay",
        what: "intrinsic Delaunay Laplacian + mass (robust_laplacian, mollify_factor=0)",
        input: Input::Ply1M,
        ours: Some(intrinsic_delaunay),
        peers: &[Peer {
            label: "robust_laplacian",
            script: "bench_operators.py",
            case: "intrinsic_robust",
        }],
    },
    Case {
        name: "heat_factor_solve",
        what: "factor + solve (M − tL) x = b (ours: SpdSolver::new + solve)",
        input: Input::Ply1M,
        ours: Some(heat_factor_solve),
        peers: &[HEAT_SPSOLVE, HEAT_IGL],
    },
    Case {
        name: "heat_refactor_solve",
        what: "numeric refactor of new values on the same pattern + solve (peers: full solve)",
        input: Input::Ply1M,
        ours: Some(heat_refactor_solve),
        peers: &[HEAT_SPSOLVE, HEAT_IGL],
    },
    Case {
        name: "bvh_build",
        what: "BVH over triangles (ours: binned SAH; libigl: igl.AABB.init)",
        input: Input::Ply1M,
        ours: Some(super::spatial::bvh_build),
        peers: &[super::spatial::IGL_AABB_BUILD],
    },
    Case {
        name: "closest_1m",
        what: "1M closest points, tree prebuilt (libigl: AABB.squared_distance)",
        input: Input::Dev("armadillo.obj"),
        ours: Some(super::spatial::closest_1m),
        peers: &[super::spatial::IGL_CLOSEST],
    },
    Case {
        name: "rays_1m",
        what: "1M first ray hits, tree/scene prebuilt (trimesh: embree engine via embreex)",
        input: Input::Dev("armadillo.obj"),
        ours: Some(super::spatial::rays_1m),
        peers: &[super::spatial::TRIMESH_EMBREE],
    },
    Case {
        name: "param_harmonic_cap",
        what: "harmonic map onto the circle (boundary loop + arc length + cotan solve), camelhead.off midpoint-subdivided once (90,816 faces)",
        input: Input::Dev("camelhead.off"),
        ours: Some(super::param::harmonic_cap),
        peers: &[super::param::IGL_HARMONIC, super::python::HARMONIC_CAP],
    },
    Case {
        name: "param_lscm_cap",
        what: "LSCM with two pins (libigl: igl.lscm), camelhead.off midpoint-subdivided once (90,816 faces)",
        input: Input::Dev("camelhead.off"),
        ours: Some(super::param::lscm_cap),
        peers: &[super::param::IGL_LSCM, super::python::LSCM_CAP],
    },
    Case {
        name: "deform_biharmonic_cap",
        what: "biharmonic deformation (k = 2: operator, factorisation, one pose), two end handles, camelhead.off midpoint-subdivided once (90,816 faces)",
        input: Input::Dev("camelhead.off"),
        ours: Some(super::deformation::biharmonic_cap),
        peers: &[super::deformation::IGL_BIHARMONIC, super::python::BIHARMONIC_CAP],
    },
    Case {
        name: "deform_arap_cap",
        what: "ARAP spokes and rims: precomputation + 10 plain iterations, two end handles, camelhead.off midpoint-subdivided once (90,816 faces)",
        input: Input::Dev("camelhead.off"),
        ours: Some(super::deformation::arap_cap),
        peers: &[super::deformation::IGL_ARAP, super::python::ARAP_CAP],
    },
    Case {
        name: "deform_arap_anderson_cap",
        what: "ARAP spokes and rims, accelerated (Anderson, window 6, the default): precomputation + the iterations until the energy of 50 plain ones (15 on this cap, counted in the untimed setup; libigl: precomputation + 50 plain iterations), the cap and handles of deform_arap_cap",
        input: Input::Dev("camelhead.off"),
        ours: Some(super::deformation::arap_anderson_cap),
        peers: &[super::deformation::IGL_ARAP_50],
    },
    Case {
        name: "deform_biharmonic_pose_cap",
        what: "one further pose of a prefactored biharmonic (k = 2) solver: one solve for new handle targets (ours: KHarmonic::deform; libigl: min_quad_with_fixed_solve after min_quad_with_fixed_precompute of harmonic's matrix), the cap and handles of deform_biharmonic_cap",
        input: Input::Dev("camelhead.off"),
        ours: Some(super::deformation::k_harmonic_pose_cap),
        peers: &[super::deformation::IGL_KHARMONIC_POSE],
    },
    Case {
        name: "deform_arap_spokes_armadillo",
        what: "ARAP spokes: precomputation + 10 plain iterations from the rest shape, two end handles (Open3D: deform_as_rigid_as_possible, Spokes, max_iter 10; its cotangent weights are clamped at 0, ours are not)",
        input: Input::Dev("armadillo.obj"),
        ours: Some(super::deformation::arap_spokes_armadillo),
        peers: &[super::deformation::O3D_ARAP],
    },
    Case {
        name: "deform_bbw_armadillo",
        what: "bounded biharmonic weights, 10 point handles (farthest-point sampling), active set with libigl's defaults (100 iterations, thresholds 1e-14), from V, F to the weights",
        input: Input::Dev("armadillo.obj"),
        ours: Some(super::deformation::bbw_armadillo),
        peers: &[super::deformation::IGL_BBW],
    },
    Case {
        name: "python_call_1k",
        what: "per-call overhead: 200 calls of angle defects of a 1,000-face grid from arrays, one thread (ours: TriMesh::new + angle_defect; Python: meridian.gaussian_curvature(V, F)); (Python − ours) / 200 is the binding's cost per call",
        input: Input::Synthetic("grid 25 × 20 (1,000 faces)"),
        ours: Some(super::python::call_1k),
        peers: &[super::python::CALL_1K],
    },
    Case {
        name: "param_harmonic_disk_1m",
        what: "harmonic map onto the circle, 707 × 707 grid bent into a half cylinder (999,698 faces)",
        input: Input::Synthetic("bent grid 1M faces"),
        ours: Some(super::param::harmonic_disk_1m),
        peers: &[],
    },
    Case {
        name: "param_lscm_disk_1m",
        what: "LSCM with two pins, 707 × 707 grid bent into a half cylinder (999,698 faces)",
        input: Input::Synthetic("bent grid 1M faces"),
        ours: Some(super::param::lscm_disk_1m),
        peers: &[],
    },
    Case {
        name: "marching_cubes_256",
        what: "marching cubes of a sampled torus field, 256³ points",
        input: Input::Synthetic("torus 256³"),
        ours: Some(super::spatial::marching_cubes_256),
        peers: &[super::spatial::SKIMAGE_MC],
    },
    Case {
        name: "sdf_epoch",
        what: "one DeepSDF training epoch, the original configuration: torus.obj + cup.obj, every sample (radius 0.02, 5 jittered copies, as many uniform), 8 × 124, latent 16, batches of 16,384, δ = 0.1, Adam; all cores each side",
        input: Input::Dev("torus.obj"),
        ours: Some(super::neural_sdf::epoch),
        peers: &[super::neural_sdf::TORCH_EPOCH],
    },
    Case {
        name: "sdf_grid_128_dense",
        what: "DeepSDF network (8 × 124, latent 16) at every point of a 128³ grid, one code (the cup of a torus + cup model trained 60 epochs in the setup)",
        input: Input::Synthetic("8 × 124 network, 128³ grid"),
        ours: Some(super::neural_sdf::grid_128_dense),
        peers: &[],
    },
    Case {
        name: "sdf_grid_128",
        what: "the same grid coarse to fine (octree down to cells, band 2 × block diagonal): the default extraction's values (the setup checks that its marching-cubes mesh is the dense grid's, vertex for vertex)",
        input: Input::Synthetic("8 × 124 network, 128³ grid"),
        ours: Some(super::neural_sdf::grid_128),
        peers: &[],
    },
    Case {
        name: "icp_point_100k",
        what: "point-to-point ICP, bunny, 100k points each side, ≤30 iterations, max distance 5% diag (with the target kd-tree build)",
        input: Input::Dev("stanford-bunny.obj"),
        ours: Some(super::registration::icp_point),
        peers: &[super::registration::O3D_POINT],
    },
    Case {
        name: "icp_plane_100k",
        what: "point-to-plane ICP, bunny, 100k points each side, ≤30 iterations, max distance 5% diag (with the target kd-tree build; normals untimed)",
        input: Input::Dev("stanford-bunny.obj"),
        ours: Some(super::registration::icp_plane),
        peers: &[super::registration::O3D_PLANE],
    },
    Case {
        name: "fair_implicit_step",
        what: "one implicit fairing step: cotan L + Voronoi M, factor, solve (M − λL) x′ = M x",
        input: Input::Ply1M,
        ours: Some(super::fairing::implicit_step),
        peers: &[super::fairing::IGL_SCIPY_STEP],
    },
    Case {
        name: "fair_energy_10k",
        what: "10 energy-fairing iterations (3 terms, Armijo), 10,242 vertices",
        input: Input::Synthetic("noised icosphere(5)"),
        ours: Some(super::fairing::energy_10k),
        peers: &[],
    },
    Case {
        name: "fair_energy_164k",
        what: "10 energy-fairing iterations (3 terms, Armijo), 163,842 vertices",
        input: Input::Synthetic("noised icosphere(7)"),
        ours: Some(super::fairing::energy_164k),
        peers: &[],
    },
    Case {
        name: "heat_precompute_armadillo",
        what: "heat method precompute: operators + heat and Poisson factorisations (ours: HeatSolver::new)",
        input: Input::Dev("armadillo.obj"),
        ours: Some(super::geodesics::heat_precompute),
        peers: &[
            super::geodesics::PP3D_PRECOMPUTE,
            super::geodesics::IGL_PRECOMPUTE,
            super::python::HEAT_PRECOMPUTE,
        ],
    },
    Case {
        name: "heat_solve_armadillo",
        what: "heat method, one source vertex, factors prebuilt",
        input: Input::Dev("armadillo.obj"),
        ours: Some(super::geodesics::heat_solve),
        peers: &[
            super::geodesics::PP3D_SOLVE,
            super::geodesics::IGL_SOLVE,
            super::python::HEAT_SOLVE,
        ],
    },
    Case {
        name: "heat_100_sources_armadillo",
        what: "heat method, 100 single-vertex source sets (ours: one multi-column solve; peers: 100 solves)",
        input: Input::Dev("armadillo.obj"),
        ours: Some(super::geodesics::heat_100_sources),
        peers: &[super::geodesics::PP3D_100, super::geodesics::IGL_100],
    },
    Case {
        name: "heat_precompute_1m",
        what: "heat method precompute (peers: one run, no warm-up, each takes minutes)",
        input: Input::Ply1M,
        ours: Some(super::geodesics::heat_precompute),
        peers: &[super::geodesics::PP3D_PRECOMPUTE, super::geodesics::IGL_PRECOMPUTE],
    },
    Case {
        name: "heat_solve_1m",
        what: "heat method, one source vertex, factors prebuilt",
        input: Input::Ply1M,
        ours: Some(super::geodesics::heat_solve),
        peers: &[super::geodesics::PP3D_SOLVE, super::geodesics::IGL_SOLVE],
    },
    Case {
        name: "exact_sphere82k",
        what: "exact geodesics from one vertex of icosphere(6), 81,920 faces (surface setup untimed)",
        input: Input::Synthetic("icosphere(6), 81,920 faces"),
        ours: Some(super::geodesics::exact_sphere),
        peers: &[super::geodesics::PYGEODESIC],
    },
    Case {
        name: "exact_1m",
        what: "exact geodesics from one vertex (ours only: time and peak memory)",
        input: Input::Ply1M,
        ours: Some(super::geodesics::exact_mesh),
        peers: &[],
    },
    Case {
        name: "gwn_1m",
        what: "exact generalized winding number at 1M queries, hierarchy build included",
        input: Input::Dev("armadillo.obj"),
        ours: Some(super::inside::gwn_1m),
        peers: &[super::inside::IGL_WN],
    },
    Case {
        name: "fwn_1m",
        what: "fast winding number (order 2) at 1M queries, build included; ours β = 2.1, libigl β = 2 \
               (max/mean error vs libigl's exact winding number at the first 10⁵ of these queries: \
               ours 3.17e-3/3.44e-4, libigl 3.37e-3/3.57e-4)",
        input: Input::Dev("armadillo.obj"),
        ours: Some(super::inside::fwn_1m),
        peers: &[super::inside::IGL_FWN],
    },
    Case {
        name: "rays_vote_1m",
        what: "inside test at 1M queries, structures prebuilt (ours: 9-ray voting through one stabbing grid per direction; trimesh: contains, embree scene)",
        input: Input::Dev("armadillo.obj"),
        ours: Some(super::inside::rays_vote_1m),
        peers: &[super::inside::TRIMESH_CONTAINS],
    },
    Case {
        name: "decimate_1m",
        what: "quadric edge-collapse decimation to 10% of the faces (107,474), optimal placement, quality measurement off",
        input: Input::Ply1M,
        ours: Some(super::remeshing::decimate_1m),
        peers: &[
            super::remeshing::O3D_DECIMATE,
            super::remeshing::IGL_QSLIM,
            super::remeshing::IGL_DECIMATE,
            super::remeshing::PML_DECIMATE,
        ],
    },
    Case {
        name: "remesh_armadillo",
        what: "isotropic remeshing, target edge 1% of the bounding-box diagonal, 10 iterations, 30° features, quality measurement off",
        input: Input::Dev("armadillo.obj"),
        ours: Some(super::remeshing::remesh_armadillo),
        peers: &[super::remeshing::PML_REMESH],
    },
];

const HEAT_SPSOLVE: Peer =
    Peer { label: "scipy", script: "bench_operators.py", case: "heat_spsolve" };
const HEAT_IGL: Peer =
    Peer { label: "libigl min_quad_with_fixed", script: "bench_operators.py", case: "heat_igl" };

const TRIMESH_TOPOLOGY: Peer =
    Peer { label: "trimesh", script: "bench_core.py", case: "topology_trimesh" };

fn input_mesh(path: &Path) -> Result<meridian_mesh_core::TriMesh> {
    Ok(meridian_mesh_core::io::read(path)?)
}

fn load(path: &Path) -> Result<Timed> {
    let path = path.to_path_buf();
    Ok(Box::new(move || {
        std::hint::black_box(meridian_mesh_core::io::read(&path)?);
        Ok(())
    }))
}

fn topology_full(path: &Path) -> Result<Timed> {
    let mesh = input_mesh(path)?;
    let (v, f) = (mesh.positions().to_vec(), mesh.faces().to_vec());
    Ok(Box::new(move || {
        // A fresh mesh each run: the topology is cached per connectivity.
        let m = meridian_mesh_core::TriMesh::new(v.clone(), f.clone())?;
        std::hint::black_box(m.topology());
        Ok(())
    }))
}

fn topology_edges(path: &Path) -> Result<Timed> {
    let mesh = input_mesh(path)?;
    Ok(Box::new(move || {
        let e = Edges::build(mesh.faces(), mesh.n_vertices());
        std::hint::black_box(&e);
        Ok(())
    }))
}

fn cotan_mass(path: &Path) -> Result<Timed> {
    use meridian_operators::{laplacian, mass};
    let mesh = input_mesh(path)?;
    Ok(Box::new(move || {
        let p = laplacian::CotanParams { degenerate: laplacian::Degenerate::Skip };
        let mesh = super::data::cold(&mesh)?;
        std::hint::black_box(laplacian::cotan_laplacian_with(&mesh, &p)?);
        std::hint::black_box(mass::mass_matrix(&mesh, mass::MassKind::Voronoi)?);
        Ok(())
    }))
}

fn intrinsic_delaunay(path: &Path) -> Result<Timed> {
    let mesh = input_mesh(path)?;
    Ok(Box::new(move || {
        let mesh = super::data::cold(&mesh)?;
        std::hint::black_box(meridian_operators::laplacian::intrinsic_delaunay_laplacian(&mesh)?);
        Ok(())
    }))
}

/// `A = M − tL` (Voronoi mass, t = mean edge length²) and `b = e_0`, as the peers build them.
fn heat_system(
    mesh: &meridian_mesh_core::TriMesh,
    scale: f64,
) -> Result<(meridian_operators::SparseMatrix, faer::Mat<f64>)> {
    use meridian_operators::{laplacian, mass, solver};
    let p = laplacian::CotanParams { degenerate: laplacian::Degenerate::Skip };
    let l = laplacian::cotan_laplacian_with(mesh, &p)?;
    let m = mass::mass_matrix(mesh, mass::MassKind::Voronoi)?;
    let pos = mesh.positions();
    let ev = mesh.edges().vertices();
    let mean: f64 =
        ev.iter().map(|&[a, b]| (pos[b as usize] - pos[a as usize]).norm()).sum::<f64>()
            / ev.len().max(1) as f64;
    let a = solver::add_scaled(&m, &l, -scale * mean * mean)?;
    let mut b = faer::Mat::<f64>::zeros(mesh.n_vertices(), 1);
    b[(0, 0)] = 1.0;
    Ok((a, b))
}

fn heat_factor_solve(path: &Path) -> Result<Timed> {
    let mesh = input_mesh(path)?;
    let (a, b) = heat_system(&mesh, 1.0)?;
    Ok(Box::new(move || {
        let s = meridian_operators::solver::SpdSolver::new(&a)?;
        std::hint::black_box(s.solve(b.as_ref())?);
        Ok(())
    }))
}

fn heat_refactor_solve(path: &Path) -> Result<Timed> {
    let mesh = input_mesh(path)?;
    let (a, b) = heat_system(&mesh, 1.0)?;
    let (a2, _) = heat_system(&mesh, 2.0)?;
    let mut s = meridian_operators::solver::SpdSolver::new(&a)?;
    let mut flip = false;
    Ok(Box::new(move || {
        flip = !flip;
        s.refactor(if flip { &a2 } else { &a })?;
        std::hint::black_box(s.solve(b.as_ref())?);
        Ok(())
    }))
}
