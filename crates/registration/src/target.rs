//! What the source is moved onto: a mesh (closest points on its triangles through a BVH, face
//! normals) or a point cloud (nearest points through a kd-tree, given or estimated normals).

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::geometry::face_normals;
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_mesh_core::point_cloud::{
    Neighbourhood, NormalOrientation, NormalParams, estimate_normals_with_tree,
};
use meridian_mesh_core::spatial::{ClosestScratch, KdTree, MeshBvh};

use crate::check::check_points;
use crate::error::{RegistrationError, Result, Role};

/// A correspondence: the target point nearest to a source point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pair {
    /// The target point.
    pub q: Point3<f64>,
    /// The target normal there (zero when unknown).
    pub n: Vector3<f64>,
    /// Squared distance from the source point.
    pub d2: f64,
}

#[derive(Clone, Debug)]
enum Kind {
    Mesh {
        bvh: MeshBvh,
        normals: Vec<Vector3<f64>>,
    },
    /// `slot_normals` are the normals in the tree's slot order, so a correspondence reads its
    /// normal next to the leaf the search just scanned (a cache miss per query otherwise).
    Cloud {
        tree: KdTree,
        points: Vec<Point3<f64>>,
        slot_normals: Option<Vec<Vector3<f64>>>,
    },
}

/// A registration target, built once and reused across registrations.
#[derive(Clone, Debug)]
pub struct Target {
    kind: Kind,
    diagonal: f64,
    centroid: Point3<f64>,
}

impl Target {
    /// A mesh target: closest points on its triangles, face normals.
    ///
    /// # Errors
    /// [`RegistrationError::Empty`], [`RegistrationError::TooFewPoints`],
    /// [`RegistrationError::NonFinite`], [`RegistrationError::Collinear`].
    pub fn mesh(mesh: &TriMesh) -> Result<Self> {
        if mesh.n_faces() == 0 {
            return Err(RegistrationError::Empty(Role::Target));
        }
        let (diagonal, centroid) = check_points(mesh.positions(), Role::Target)?;
        Ok(Self {
            kind: Kind::Mesh { bvh: MeshBvh::new(mesh), normals: face_normals(mesh) },
            diagonal,
            centroid,
        })
    }

    /// A point-cloud target with optional normals (one per point, need not be unit).
    ///
    /// # Errors
    /// As [`Target::mesh`]; [`RegistrationError::LengthMismatch`]; non-finite normals.
    pub fn cloud(points: Vec<Point3<f64>>, normals: Option<Vec<Vector3<f64>>>) -> Result<Self> {
        let (diagonal, centroid) = check_points(&points, Role::Target)?;
        let normals = match normals {
            Some(n) if n.len() != points.len() => {
                return Err(RegistrationError::LengthMismatch {
                    what: "target normals",
                    expected: points.len(),
                    got: n.len(),
                });
            }
            Some(n) => {
                if let Some(index) = n.iter().position(|v| !v.iter().all(|x| x.is_finite())) {
                    return Err(RegistrationError::NonFinite { role: Role::Target, index });
                }
                Some(
                    n.iter().map(|v| v.try_normalize(0.0).unwrap_or_else(Vector3::zeros)).collect(),
                )
            }
            None => None,
        };
        let tree = KdTree::new(&points)?;
        let slot_normals = normals.map(|n: Vec<Vector3<f64>>| in_slot_order(&tree, &n));
        Ok(Self { kind: Kind::Cloud { tree, points, slot_normals }, diagonal, centroid })
    }

    /// Estimates normals of a cloud target that has none (PCA of the `k` nearest points, `k`
    /// raised to 3 if smaller, by mesh-core's
    /// [`meridian_mesh_core::point_cloud::estimate_normals_with_tree`]);
    /// a point whose neighbourhood is degenerate gets a zero normal, which leaves it out of the
    /// point-to-plane sums. A mesh target or a cloud with normals is left unchanged.
    ///
    /// # Errors
    /// Those of the normal estimation (an invalid orientation vector).
    pub fn estimate_normals(&mut self, k: usize, orientation: NormalOrientation) -> Result<()> {
        if let Kind::Cloud { tree, points, slot_normals } = &mut self.kind {
            if slot_normals.is_none() {
                let params =
                    NormalParams { neighbourhood: Neighbourhood::Nearest(k.max(3)), orientation };
                let n = estimate_normals_with_tree(points, tree, &params)?;
                *slot_normals = Some(in_slot_order(tree, &n));
            }
        }
        Ok(())
    }

    /// Whether correspondences carry normals.
    pub fn has_normals(&self) -> bool {
        match &self.kind {
            Kind::Mesh { .. } => true,
            Kind::Cloud { slot_normals, .. } => slot_normals.is_some(),
        }
    }

    /// Diagonal of the bounding box.
    pub fn diagonal(&self) -> f64 {
        self.diagonal
    }

    /// Centroid of the points (vertices of a mesh).
    pub fn centroid(&self) -> Point3<f64> {
        self.centroid
    }

    /// The nearest target point to `x` within `max_distance` (`None` also for a non-finite `x`).
    /// Allocates a traversal stack per call for a mesh target; loops use
    /// [`Target::nearest_scratch`].
    pub fn nearest(&self, x: &Point3<f64>, max_distance: f64) -> Option<Pair> {
        self.nearest_scratch(x, max_distance, &mut ClosestScratch::default())
    }

    /// [`Target::nearest`] with a caller-owned traversal stack (one per thread): the
    /// correspondence search of every ICP iteration allocates nothing.
    #[inline]
    pub fn nearest_scratch(
        &self,
        x: &Point3<f64>,
        max_distance: f64,
        scratch: &mut ClosestScratch,
    ) -> Option<Pair> {
        match &self.kind {
            Kind::Mesh { bvh, normals } => {
                let c = bvh.closest_point_with(x, Some(max_distance), scratch).ok()??;
                Some(Pair { q: c.point, n: normals[c.face as usize], d2: c.distance_squared })
            }
            Kind::Cloud { tree, slot_normals, .. } => {
                let (slot, d2) = tree.nearest_slot(x, Some(max_distance)).ok()??;
                let n = slot_normals.as_ref().map_or_else(Vector3::zeros, |n| n[slot]);
                Some(Pair { q: tree.slot_point(slot), n, d2 })
            }
        }
    }
}

/// Per-point data permuted into the tree's slot order.
fn in_slot_order(tree: &KdTree, data: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
    tree.slot_order().iter().map(|&i| data[i as usize]).collect()
}
