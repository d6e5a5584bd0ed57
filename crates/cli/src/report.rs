//! The mesh and point-cloud summaries behind `meridian info` (and the demo's per-shape report).

use meridian_mesh_core::geometry::{bounding_box, signed_volume, total_area};
use meridian_mesh_core::seamed::SeamedMesh;
use meridian_mesh_core::topology::{DEGENERATE_TOLERANCE, degenerate_faces};
use meridian_mesh_core::{PointCloud, TriMesh};
use serde::Serialize;

/// Counts, topology and measures of one mesh. The field names are the JSON keys of
/// `meridian info --json`, a stable interface for scripts.
#[derive(Debug, Serialize)]
pub struct MeshReport {
    /// Vertices stored (including unreferenced ones).
    pub vertices: usize,
    /// Triangles (polygons in the file are triangulated).
    pub faces: usize,
    /// Unique undirected edges.
    pub edges: usize,
    /// Face-connected components.
    pub components: usize,
    /// Boundary loops.
    pub boundary_loops: usize,
    /// Lengths (edge counts) of the boundary loops.
    pub boundary_loop_lengths: Vec<usize>,
    /// χ = V − E + F over referenced vertices.
    pub euler_characteristic: i64,
    /// Total genus; `null` where it is not defined (non-manifold or non-orientable input).
    pub genus: Option<u32>,
    /// No boundary edges.
    pub closed: bool,
    /// No edge with more than two faces.
    pub edge_manifold: bool,
    /// No vertex with more than one face fan.
    pub vertex_manifold: bool,
    /// Number of edges with more than two faces.
    pub non_manifold_edges: usize,
    /// Number of vertices with more than one face fan.
    pub non_manifold_vertices: usize,
    /// Every component can be oriented consistently.
    pub orientable: bool,
    /// The faces already agree on orientation.
    pub consistently_oriented: bool,
    /// Faces of (near-)zero area.
    pub degenerate_faces: usize,
    /// Pairs of faces on the same three vertices.
    pub duplicate_faces: usize,
    /// Vertices used by no face.
    pub unreferenced_vertices: usize,
    /// Total surface area.
    pub area: f64,
    /// Signed enclosed volume (meaningful for closed, oriented meshes).
    pub volume: f64,
    /// Bounding-box minimum corner.
    pub bbox_min: [f64; 3],
    /// Bounding-box maximum corner.
    pub bbox_max: [f64; 3],
    /// Texture coordinates: entries of the file's UV table (one per vertex without seams; 0
    /// without UVs).
    pub uvs: usize,
    /// Welded edges where the UVs are discontinuous (seams).
    pub uv_seam_edges: usize,
    /// Normals: `"per corner"`, `"per vertex"` or `null`.
    pub normals: Option<&'static str>,
    /// The file carries one colour per vertex.
    pub colors: bool,
}

impl MeshReport {
    /// Summarises a mesh with its per-corner attributes (what `meridian info` reads).
    pub fn seamed(mesh: &SeamedMesh) -> Self {
        let mut r = Self::new(mesh.mesh());
        r.uvs = mesh.uvs().map_or(0, |u| u.values().len());
        r.uv_seam_edges = mesh.uv_seam_edges().len();
        r.normals = match (mesh.normals(), &mesh.mesh().attributes().normals) {
            (_, Some(_)) => Some("per vertex"),
            (Some(_), None) => Some("per corner"),
            (None, None) => None,
        };
        r
    }

    /// Summarises `mesh`.
    pub fn new(mesh: &TriMesh) -> Self {
        let t = mesh.topology();
        let a = mesh.attributes();
        let bbox = bounding_box(mesh);
        Self {
            vertices: mesh.n_vertices(),
            faces: mesh.n_faces(),
            edges: t.n_edges(),
            components: t.components().len(),
            boundary_loops: t.boundary_loops().len(),
            boundary_loop_lengths: t.boundary_loops().iter().map(|l| l.edges.len()).collect(),
            euler_characteristic: t.euler_characteristic(),
            genus: t.genus(),
            closed: t.is_closed(),
            edge_manifold: t.is_edge_manifold(),
            vertex_manifold: t.is_vertex_manifold(),
            non_manifold_edges: t.non_manifold_edges().len(),
            non_manifold_vertices: t.non_manifold_vertices().len(),
            orientable: t.is_orientable(),
            consistently_oriented: t.is_consistently_oriented(),
            degenerate_faces: degenerate_faces(mesh, DEGENERATE_TOLERANCE).len(),
            duplicate_faces: t.duplicate_faces().len(),
            unreferenced_vertices: t.unreferenced_vertices().len(),
            area: total_area(mesh),
            volume: signed_volume(mesh),
            bbox_min: bbox.min.coords.into(),
            bbox_max: bbox.max.coords.into(),
            uvs: a.uvs.as_ref().map_or(0, Vec::len),
            uv_seam_edges: 0,
            normals: a.normals.as_ref().map(|_| "per vertex"),
            colors: a.colors.is_some(),
        }
    }

    /// The human-readable table.
    pub fn table(&self) -> String {
        let genus = self.genus.map_or_else(|| "undefined".to_string(), |g| g.to_string());
        let loops = if self.boundary_loop_lengths.is_empty() {
            self.boundary_loops.to_string()
        } else {
            let lens: Vec<String> =
                self.boundary_loop_lengths.iter().map(ToString::to_string).collect();
            format!("{} (edges: {})", self.boundary_loops, lens.join(", "))
        };
        let uvs = match (self.uvs, self.uv_seam_edges) {
            (0, _) => "none".to_string(),
            (n, 0) => format!("{n}"),
            (n, s) => format!("{n} ({s} seam edges)"),
        };
        let rows: [(&str, String); 24] = [
            ("vertices", self.vertices.to_string()),
            ("faces", self.faces.to_string()),
            ("edges", self.edges.to_string()),
            ("components", self.components.to_string()),
            ("boundary loops", loops),
            ("euler characteristic", self.euler_characteristic.to_string()),
            ("genus", genus),
            ("closed", yes(self.closed).into()),
            ("edge-manifold", yes(self.edge_manifold).into()),
            ("vertex-manifold", yes(self.vertex_manifold).into()),
            ("non-manifold edges", self.non_manifold_edges.to_string()),
            ("non-manifold vertices", self.non_manifold_vertices.to_string()),
            ("orientable", yes(self.orientable).into()),
            ("consistently oriented", yes(self.consistently_oriented).into()),
            ("degenerate faces", self.degenerate_faces.to_string()),
            ("duplicate faces", self.duplicate_faces.to_string()),
            ("unreferenced vertices", self.unreferenced_vertices.to_string()),
            ("area", format!("{:.6}", self.area)),
            ("volume", format!("{:.6}", self.volume)),
            ("bbox min", v3(self.bbox_min)),
            ("bbox max", v3(self.bbox_max)),
            ("uvs", uvs),
            ("normals", self.normals.unwrap_or("none").into()),
            ("colors", yes(self.colors).into()),
        ];
        aligned(&rows)
    }
}

/// Count, attributes and extent of one point cloud. The field names are the JSON keys of
/// `meridian info --json` for a point cloud (`points` instead of a mesh's `vertices`).
#[derive(Debug, Serialize)]
pub struct CloudReport {
    /// Number of points.
    pub points: usize,
    /// The file carries one normal per point.
    pub normals: bool,
    /// The file carries one colour per point.
    pub colors: bool,
    /// Mean of the positions.
    pub centroid: [f64; 3],
    /// Bounding-box minimum corner.
    pub bbox_min: [f64; 3],
    /// Bounding-box maximum corner.
    pub bbox_max: [f64; 3],
    /// Length of the bounding-box diagonal.
    pub bbox_diagonal: f64,
}

impl CloudReport {
    /// Summarises `cloud`.
    pub fn new(cloud: &PointCloud) -> Self {
        let bbox = cloud.bounding_box();
        Self {
            points: cloud.len(),
            normals: cloud.normals().is_some(),
            colors: cloud.colors().is_some(),
            centroid: cloud.centroid().coords.into(),
            bbox_min: bbox.min.coords.into(),
            bbox_max: bbox.max.coords.into(),
            bbox_diagonal: bbox.diagonal(),
        }
    }

    /// The human-readable table.
    pub fn table(&self) -> String {
        let rows: [(&str, String); 7] = [
            ("points", self.points.to_string()),
            ("normals", yes(self.normals).into()),
            ("colors", yes(self.colors).into()),
            ("centroid", v3(self.centroid)),
            ("bbox min", v3(self.bbox_min)),
            ("bbox max", v3(self.bbox_max)),
            ("bbox diagonal", format!("{:.6}", self.bbox_diagonal)),
        ];
        aligned(&rows)
    }
}

/// Minimum, maximum and mean of the finite entries of `values`, and how many are not finite, as
/// JSON (the per-element summary of `--json` outputs).
pub fn value_stats(values: &[f64]) -> serde_json::Value {
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    let min = finite.iter().copied().reduce(f64::min);
    let max = finite.iter().copied().reduce(f64::max);
    let mean = (!finite.is_empty()).then(|| finite.iter().sum::<f64>() / finite.len() as f64);
    serde_json::json!({
        "count": values.len(),
        "min": min,
        "max": max,
        "mean": mean,
        "non_finite": values.len() - finite.len(),
    })
}

/// `key value` lines with the values aligned in one column.
fn aligned(rows: &[(&str, String)]) -> String {
    rows.iter().map(|(k, v)| format!("{k:<22} {v}\n")).collect()
}

/// A yes/no cell.
fn yes(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

/// A point's coordinates to 6 decimals.
fn v3(v: [f64; 3]) -> String {
    format!("({:.6}, {:.6}, {:.6})", v[0], v[1], v[2])
}

#[cfg(test)]
mod tests {
    use super::*;
    use meridian_mesh_core::shapes;

    #[test]
    fn torus_table_snapshot() {
        let t = shapes::torus(1.0, 0.25, 32, 16).unwrap();
        insta::assert_snapshot!(MeshReport::new(&t).table());
    }

    #[test]
    fn seams_are_reported() {
        let t = shapes::textured_torus(1.0, 0.25, 8, 4).unwrap();
        let r = MeshReport::seamed(&t);
        assert_eq!((r.uvs, r.uv_seam_edges, r.normals, r.colors), (45, 12, None, false));
        assert!(r.table().contains("uvs                    45 (12 seam edges)"));
    }

    #[test]
    fn cloud_table_snapshot() {
        let s = shapes::icosphere(1).unwrap();
        let n: Vec<_> = s.positions().iter().map(|p| p.coords).collect();
        let c = PointCloud::new(s.positions().to_vec()).unwrap().with_normals(n).unwrap();
        insta::assert_snapshot!(CloudReport::new(&c).table());
    }

    #[test]
    fn pants_json_keys() {
        let p = shapes::pants(16, 3, 0.2).unwrap();
        let json = serde_json::to_value(MeshReport::new(&p)).unwrap();
        for key in [
            "vertices",
            "faces",
            "edges",
            "components",
            "boundary_loops",
            "euler_characteristic",
            "genus",
            "closed",
            "edge_manifold",
            "vertex_manifold",
            "non_manifold_edges",
            "non_manifold_vertices",
            "orientable",
            "degenerate_faces",
            "unreferenced_vertices",
            "area",
            "volume",
            "bbox_min",
            "bbox_max",
        ] {
            assert!(json.get(key).is_some(), "missing key {key}");
        }
        assert_eq!(json["euler_characteristic"], -1);
        assert_eq!(json["boundary_loops"], 3);
        assert_eq!(json["genus"], 0);
    }
}
