//! Files and topology: `read_triangle_mesh`, `write_triangle_mesh`, `topology`.

use std::path::PathBuf;

use meridian_mesh_core::geometry::{bounding_box, signed_volume, total_area};
use meridian_mesh_core::io;
use meridian_mesh_core::topology::{DEGENERATE_TOLERANCE, degenerate_faces};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert;
use crate::errors::to_py;

/// read_triangle_mesh(path) -> (V, F)
///
/// Reads a mesh file (OBJ, PLY, OFF, STL, glTF/GLB; polygons are triangulated, STL is
/// welded). Returns `V`, `(n, 3)` float64 positions, and `F`, `(m, 3)` int64 triangles.
/// Raises `OSError` when the file cannot be read, `ValueError` when it is malformed.
///
/// >>> V, F = meridian.read_triangle_mesh("bunny.obj")
#[pyfunction]
pub fn read_triangle_mesh<'py>(
    py: Python<'py>,
    path: PathBuf,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let mesh = py.detach(|| io::read(&path)).map_err(to_py)?;
    Ok((convert::rows_out(py, mesh.positions())?, convert::faces_out(py, mesh.faces())?))
}

/// write_triangle_mesh(path, V, F)
///
/// Writes `V` `(n, 3)` and `F` `(m, 3)` in the format the extension names (obj, ply, off,
/// stl, gltf, glb). The mesh is validated first (finite positions, indices in range).
///
/// >>> meridian.write_triangle_mesh("out.ply", V, F)
#[pyfunction]
#[pyo3(signature = (path, v, f))]
pub fn write_triangle_mesh(
    py: Python<'_>,
    path: PathBuf,
    v: &Bound<'_, PyAny>,
    f: &Bound<'_, PyAny>,
) -> PyResult<()> {
    let mesh = convert::mesh(v, f)?;
    py.detach(|| io::write(&path, &mesh)).map_err(to_py)
}

/// topology(V, F) -> dict
///
/// Counts, topology and measures of the mesh, with the keys of `meridian info --json`:
/// vertices, faces, edges, components, boundary_loops, boundary_loop_lengths,
/// euler_characteristic, genus (None where undefined), closed, edge_manifold,
/// vertex_manifold, non_manifold_edges, non_manifold_vertices, orientable,
/// consistently_oriented, degenerate_faces, duplicate_faces, unreferenced_vertices, area,
/// volume, bbox_min, bbox_max, uvs, uv_seam_edges, normals, colors (arrays carry no
/// attributes: 0, 0, None, False).
///
/// >>> meridian.topology(V, F)["genus"]
/// 0
#[pyfunction]
#[pyo3(signature = (v, f))]
pub fn topology<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let mesh = convert::mesh(v, f)?;
    let summary = py.detach(|| {
        let t = mesh.topology();
        let bbox = bounding_box(&mesh);
        (
            [
                ("vertices", mesh.n_vertices()),
                ("faces", mesh.n_faces()),
                ("edges", t.n_edges()),
                ("components", t.components().len()),
                ("boundary_loops", t.boundary_loops().len()),
                ("non_manifold_edges", t.non_manifold_edges().len()),
                ("non_manifold_vertices", t.non_manifold_vertices().len()),
                ("degenerate_faces", degenerate_faces(&mesh, DEGENERATE_TOLERANCE).len()),
                ("duplicate_faces", t.duplicate_faces().len()),
                ("unreferenced_vertices", t.unreferenced_vertices().len()),
            ],
            [
                ("closed", t.is_closed()),
                ("edge_manifold", t.is_edge_manifold()),
                ("vertex_manifold", t.is_vertex_manifold()),
                ("orientable", t.is_orientable()),
                ("consistently_oriented", t.is_consistently_oriented()),
            ],
            t.boundary_loops().iter().map(|l| l.edges.len()).collect::<Vec<_>>(),
            t.euler_characteristic(),
            t.genus(),
            [("area", total_area(&mesh)), ("volume", signed_volume(&mesh))],
            [("bbox_min", bbox.min.coords), ("bbox_max", bbox.max.coords)],
        )
    });
    let (counts, flags, loops, chi, genus, measures, corners) = summary;
    let d = PyDict::new(py);
    for (k, n) in counts {
        d.set_item(k, n)?;
    }
    for (k, b) in flags {
        d.set_item(k, b)?;
    }
    d.set_item("boundary_loop_lengths", loops)?;
    d.set_item("euler_characteristic", chi)?;
    d.set_item("genus", genus)?;
    for (k, x) in measures {
        d.set_item(k, x)?;
    }
    for (k, c) in corners {
        d.set_item(k, [c.x, c.y, c.z])?;
    }
    d.set_item("uvs", 0)?;
    d.set_item("uv_seam_edges", 0)?;
    d.set_item("normals", py.None())?;
    d.set_item("colors", false)?;
    Ok(d)
}
