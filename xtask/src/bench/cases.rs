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
        peers: &[TRIMESH_LOAD, IGL_LOAD],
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
];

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
