//! Segmentation of open meshes: holes are bridged, not leaked through.

mod common;

use common::random_points;
use meridian_inside_outside::segment::segment_points;
use meridian_inside_outside::{FastParams, FastWindingNumber, InsideOutside, WindingNumber};
use meridian_mesh_core::{TriMesh, shapes};

/// A unit sphere with every face whose centroid has `z > 0.8` removed: a big hole at the top.
fn holed_sphere() -> TriMesh {
    let s = shapes::icosphere(3).expect("sphere");
    let faces = s
        .faces()
        .iter()
        .copied()
        .filter(|f| f.iter().map(|&v| s.positions()[v as usize].z).sum::<f64>() / 3.0 < 0.8)
        .collect();
    TriMesh::new(s.positions().to_vec(), faces).expect("holed")
}

#[test]
fn a_holed_sphere_segments_like_the_closed_one() {
    let m = holed_sphere();
    let q = random_points(4000, -1.3, 1.3, 21);
    let methods: [(&str, Box<dyn InsideOutside>); 2] = [
        ("gwn", Box::new(WindingNumber::new(&m).expect("wn"))),
        ("fast", Box::new(FastWindingNumber::new(&m, &FastParams::default()).expect("fast"))),
    ];
    for (method, field) in &methods {
        let seg = segment_points(field.as_ref(), &q).expect("segment");
        let mut wrong = 0;
        let mut checked = 0;
        for (p, inside) in q.iter().zip(&seg.inside) {
            let r = p.coords.norm();
            // Away from the surface and the hole's own neighbourhood.
            if (r - 1.0).abs() < 0.1 || (p.z > 0.6 && (r - 1.0).abs() < 0.4) {
                continue;
            }
            checked += 1;
            if *inside != (r < 1.0) {
                wrong += 1;
            }
        }
        assert!(checked > 2000 && wrong == 0, "{method}: {wrong} of {checked} wrong");
        // Across the hole the field passes smoothly through ½ (no jump to 0 or 1).
        let top =
            segment_points(field.as_ref(), &[nalgebra::Point3::new(0.0, 0.0, 0.97)]).expect("top");
        assert!((top.values[0] - 0.5).abs() < 0.35, "{}", top.values[0]);
    }
}
