//! The oriented-manifold pass against the general build: the same [`Topology`] on every mesh it
//! accepts, and a refusal (so the general build runs) on every defect.

use nalgebra::{Point3, Vector3};

use super::oriented_manifold::oriented_manifold;
use super::summary::Topology;
use crate::{TriMesh, shapes};

/// Whether the fast pass accepted the mesh; when it did, its summary equals the general one.
fn agree(mesh: &TriMesh) -> bool {
    let general = Topology::general(mesh.faces(), mesh.edges(), mesh.vertex_faces());
    assert_eq!(mesh.topology(), &general, "the cached summary differs from the general build");
    match oriented_manifold(mesh.faces(), mesh.edges(), mesh.n_vertices()) {
        Some(fast) => {
            assert_eq!(fast, general);
            true
        }
        None => false,
    }
}

fn join(a: &TriMesh, b: &TriMesh) -> TriMesh {
    let nv = a.n_vertices() as u32;
    let mut positions = a.positions().to_vec();
    positions.extend(b.positions().iter().map(|p| p + Vector3::new(3.0, 0.0, 0.0)));
    let mut faces = a.faces().to_vec();
    faces.extend(b.faces().iter().map(|f| f.map(|v| v + nv)));
    TriMesh::new(positions, faces).unwrap()
}

fn with_faces(m: &TriMesh, faces: Vec<[u32; 3]>) -> TriMesh {
    TriMesh::new(m.positions().to_vec(), faces).unwrap()
}

fn triangle() -> TriMesh {
    let p =
        vec![Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0)];
    TriMesh::new(p, vec![[0, 1, 2]]).unwrap()
}

#[test]
fn oriented_manifolds_take_the_fast_pass_with_the_same_summary() {
    let disk = shapes::disk(1.0, 5, 20).unwrap();
    let grid = shapes::grid(7, 5).unwrap();
    // Shuffled vertex numbers: loops start elsewhere and buckets are unsorted.
    let n = disk.n_vertices() as u32;
    let relabel = |v: u32| (v * 37 + 11) % n;
    let mut pos = disk.positions().to_vec();
    for v in 0..n {
        pos[relabel(v) as usize] = disk.positions()[v as usize];
    }
    let shuffled =
        TriMesh::new(pos, disk.faces().iter().map(|t| t.map(relabel)).collect()).unwrap();
    let meshes = [
        disk.clone(),
        grid.clone(),
        shuffled,
        // An annulus, three loops, closed surfaces of genus 0, 1 and 2, one triangle.
        shapes::cylinder(1.0, 2.0, 16, 4).unwrap(),
        shapes::pants(16, 4, 0.5).unwrap(),
        shapes::icosphere(2).unwrap(),
        shapes::cube().unwrap(),
        shapes::torus(1.0, 0.3, 16, 8).unwrap(),
        shapes::double_torus(16, 2, 0.2).unwrap(),
        triangle(),
        // Several components in either order, open and closed.
        join(&disk, &grid),
        join(&grid, &disk),
        join(&shapes::icosphere(1).unwrap(), &disk),
    ];
    for m in &meshes {
        assert!(agree(m));
    }
}

#[test]
fn unreferenced_vertices_and_two_face_duplicates_stay_on_the_fast_pass() {
    let disk = shapes::disk(1.0, 4, 16).unwrap();
    // The centre's fan removed: vertex 0 is unreferenced, the disk an annulus.
    let holed: Vec<_> = disk.faces().iter().copied().filter(|t| !t.contains(&0)).collect();
    let holed = with_faces(&disk, holed);
    assert!(agree(&holed));
    assert_eq!(holed.topology().unreferenced_vertices(), &[0]);
    // A pillow (one triangle and its reverse) beside the disk: a duplicate pair.
    let mut p = disk.positions().to_vec();
    let k = p.len() as u32;
    p.extend([Point3::new(5.0, 0.0, 0.0), Point3::new(6.0, 0.0, 0.0), Point3::new(5.0, 1.0, 0.0)]);
    let mut f = disk.faces().to_vec();
    f.extend([[k, k + 1, k + 2], [k, k + 2, k + 1]]);
    let pillow = TriMesh::new(p, f).unwrap();
    assert!(agree(&pillow));
    let last = pillow.n_faces() as u32 - 1;
    assert_eq!(pillow.topology().duplicate_faces(), &[[last, last - 1]]);
}

#[test]
fn defects_take_the_general_build() {
    let disk = shapes::disk(1.0, 4, 16).unwrap();
    let f = disk.faces().to_vec();
    // One face flipped: inconsistent orientation.
    let mut flipped = f.clone();
    flipped[5] = [flipped[5][0], flipped[5][2], flipped[5][1]];
    assert!(!agree(&with_faces(&disk, flipped)));
    // A third face on an interior edge (vertex 0 is the centre, vertex 1 on the first ring).
    let mut fin = f.clone();
    let apex = disk.faces().iter().flatten().copied().max().unwrap();
    fin.push([0, 1, apex]);
    assert!(!agree(&with_faces(&disk, fin)));
    // The same face twice in the same direction.
    let mut twice = f.clone();
    twice.push(f[3]);
    assert!(!agree(&with_faces(&disk, twice)));
    // Two disks sharing one boundary vertex (a bow tie).
    let two = join(&disk, &disk);
    let nv = disk.n_vertices() as u32;
    let b0 = disk.topology().boundary_loops()[0].vertices[0];
    let glued: Vec<_> =
        two.faces().iter().map(|t| t.map(|v| if v == b0 + nv { b0 } else { v })).collect();
    assert!(!agree(&with_faces(&two, glued)));
    // Two closed fans at one interior vertex: two disks glued at their centres.
    let centres: Vec<_> =
        two.faces().iter().map(|t| t.map(|v| if v == nv { 0 } else { v })).collect();
    assert!(!agree(&with_faces(&two, centres)));
}
