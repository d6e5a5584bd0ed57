//! Renders compared with stored pictures (`testdata/render/*.png`) by a tolerant difference, and
//! properties of renders: depth order, determinism, NaN colouring, refusals.
//!
//! `MERIDIAN_BLESS=1 cargo test --workspace --test pictures` rewrites the stored pictures; look
//! at them before committing.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;

use meridian_mesh_core::io::colormap::{ColorMap, ColorRange};
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_mesh_core::seamed::CornerAttribute;
use meridian_mesh_core::{TriMesh, shapes};
use meridian_render::{Edges, Image, Paint, RenderError, RenderParams, Shading, render};

fn stored(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../testdata/render").join(name)
}

/// Compares with the stored picture: mean channel difference under 1.5 levels and under 0.5%
/// of pixels visibly different, enough for rounding across platforms, not for a moved camera.
fn check(name: &str, image: &Image) {
    let path = stored(name);
    if std::env::var_os("MERIDIAN_BLESS").is_some() {
        image.write_png(&path).unwrap();
        return;
    }
    let want = Image::from_png(&std::fs::read(&path).unwrap()).unwrap();
    let d = image.difference(&want).unwrap();
    let out = std::env::temp_dir().join(format!("meridian-render-{name}"));
    image.write_png(&out).unwrap();
    assert!(
        d.mean < 1.5 && d.changed < 0.005,
        "{name}: {d:?} against the stored picture (this render: {})",
        out.display()
    );
}

fn small(width: u32, height: u32) -> RenderParams {
    RenderParams { width, height, ..Default::default() }
}

#[test]
fn a_flat_shaded_sphere_matches_its_picture() {
    let s = shapes::icosphere(2).unwrap();
    let r = render(&s, Paint::Plain, &RenderParams { shading: Shading::Flat, ..small(128, 96) })
        .unwrap();
    assert!(!r.summary.color_bar && r.summary.colormap.is_none());
    check("sphere-flat.png", &r.image);
}

#[test]
fn a_torus_with_signed_scalars_and_isolines_matches_its_picture() {
    let t = shapes::torus(1.0, 0.4, 48, 24).unwrap();
    let v: Vec<f64> = t.positions().iter().map(|p| p.x + 0.3 * p.y).collect();
    let r = render(&t, Paint::Scalar { values: &v, isolines: 8 }, &small(192, 128)).unwrap();
    assert_eq!(r.summary.colormap, Some(ColorMap::Diverging));
    let (lo, hi) = r.summary.range.unwrap();
    assert!(lo == -hi && hi > 0.0, "a diverging range is symmetric: {lo} {hi}");
    assert!(r.summary.color_bar);
    check("torus-scalar.png", &r.image);
}

#[test]
fn a_disk_checkerboard_with_wireframe_matches_its_picture() {
    let d = shapes::disk(1.0, 6, 24).unwrap();
    // The disk's own coordinates as UVs: squares stay squares.
    let uv: Vec<[f64; 2]> =
        d.positions().iter().map(|p| [0.5 + 0.5 * p.x, 0.5 + 0.5 * p.y]).collect();
    let uv = CornerAttribute::per_vertex(&uv, d.faces());
    let params =
        RenderParams { edges: Edges::All, view: Vector3::new(0.2, -0.3, 1.0), ..small(128, 96) };
    let r = render(&d, Paint::Checker { uv: &uv, checks: 8 }, &params).unwrap();
    check("disk-checker.png", &r.image);
}

#[test]
fn the_tolerant_comparison_still_sees_a_turned_camera_and_a_new_colour() {
    // What `check` accepts must not include a different picture of the same mesh.
    let s = shapes::icosphere(2).unwrap();
    let p = RenderParams { shading: Shading::Flat, ..small(128, 96) };
    let base = render(&s, Paint::Plain, &p).unwrap().image;
    let turned = RenderParams { view: Vector3::new(0.8, 0.4, 1.0), ..p.clone() };
    let d = base.difference(&render(&s, Paint::Plain, &turned).unwrap().image).unwrap();
    assert!(d.changed > 0.005 || d.mean > 1.5, "a turned camera passes: {d:?}");
    let v: Vec<f64> = s.positions().iter().map(|q| q.y).collect();
    let d = base
        .difference(&render(&s, Paint::Scalar { values: &v, isolines: 0 }, &p).unwrap().image)
        .unwrap();
    assert!(d.changed > 0.05, "a coloured render passes: {d:?}");
}

#[test]
fn boundary_edges_are_drawn_only_when_asked_and_only_on_open_meshes() {
    let red = |img: &Image| {
        (0..img.height())
            .flat_map(|y| (0..img.width()).map(move |x| (x, y)))
            .filter(|&(x, y)| {
                let [r, g, b] = img.pixel(x, y);
                r > 150 && g < 60 && b < 60
            })
            .count()
    };
    let disk = shapes::disk(1.0, 4, 16).unwrap();
    let sphere = shapes::icosphere(2).unwrap();
    let with = RenderParams { edges: Edges::Boundary, ..small(128, 96) };
    let count = |m: &TriMesh, p: &RenderParams| red(&render(m, Paint::Plain, p).unwrap().image);
    // The rim runs about 250 pixels; the line (0.9 px wide, inside the faces) is pure red in a
    // good part of them, anti-aliased with the surface or the background elsewhere.
    assert!(count(&disk, &with) > 40, "{}", count(&disk, &with));
    assert_eq!(count(&disk, &small(128, 96)), 0);
    assert_eq!(count(&sphere, &with), 0);
}

fn two_squares(near_first: bool) -> (TriMesh, Vec<f64>) {
    // Two unit squares facing +z, the one at z = 1 nearer to a camera on +z; scalar 1 on it.
    let mut p = Vec::new();
    for z in [0.0, 1.0] {
        p.extend(
            [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)].map(|(x, y)| Point3::new(x, y, z)),
        );
    }
    let far = [[0, 1, 2], [0, 2, 3]];
    let near = [[4, 5, 6], [4, 6, 7]];
    let faces = if near_first { [near, far].concat() } else { [far, near].concat() };
    let values = vec![0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0];
    (TriMesh::new(p, faces).unwrap(), values)
}

#[test]
fn the_nearest_face_wins_whatever_the_drawing_order() {
    let params = RenderParams {
        view: Vector3::z(),
        range: ColorRange::Fixed(0.0, 1.0),
        colormap: Some(ColorMap::Viridis),
        color_bar: false,
        shading: Shading::Flat,
        ..small(64, 48)
    };
    let images: Vec<Image> = [false, true]
        .map(|near_first| {
            let (m, v) = two_squares(near_first);
            render(&m, Paint::Scalar { values: &v, isolines: 0 }, &params).unwrap().image
        })
        .into();
    assert_eq!(images[0], images[1]);
    // The centre shows the near square: viridis' yellow end (red and green high, blue low).
    let [r, g, b] = images[0].pixel(32, 24);
    assert!(r > 150 && g > 150 && b < 80, "{r} {g} {b}");
}

#[test]
fn culling_back_faces_of_a_closed_mesh_changes_no_pixel() {
    // A sphere is culled (closed, oriented, one component); with a hidden second sphere inside,
    // the mesh has two components and nothing is culled: the same picture either way.
    let outer = shapes::icosphere(3).unwrap();
    let inner = shapes::icosphere(1).unwrap();
    let n = outer.n_vertices() as u32;
    let mut p = outer.positions().to_vec();
    p.extend(inner.positions().iter().map(|q| Point3::from(0.5 * q.coords)));
    let mut f = outer.faces().to_vec();
    f.extend(inner.faces().iter().map(|t| t.map(|i| i + n)));
    let both = TriMesh::new(p, f).unwrap();
    let params = RenderParams { shading: Shading::Flat, ..small(160, 120) };
    let a = render(&outer, Paint::Plain, &params).unwrap();
    let b = render(&both, Paint::Plain, &params).unwrap();
    assert_eq!(a.image, b.image);
    assert_eq!(a.summary.covered_samples, b.summary.covered_samples);
}

#[test]
fn a_shared_frame_keeps_relative_sizes() {
    let big = shapes::icosphere(3).unwrap();
    let half = big
        .with_positions(big.positions().iter().map(|p| Point3::from(0.5 * p.coords)).collect())
        .unwrap();
    let covered = |m: &TriMesh, p: &RenderParams| {
        render(m, Paint::Plain, p).unwrap().summary.covered_samples as f64
    };
    // Alone, each fills its frame; in the frame of both, half the radius covers a quarter.
    let alone = small(160, 120);
    assert!((covered(&half, &alone) / covered(&big, &alone) - 1.0).abs() < 0.02);
    let frame = Some(meridian_mesh_core::geometry::bounding_box(&big));
    let shared = RenderParams { frame, ..small(160, 120) };
    let ratio = covered(&half, &shared) / covered(&big, &shared);
    assert!((ratio - 0.25).abs() < 0.03, "{ratio}");
}

#[test]
fn renders_are_the_same_bytes_for_any_thread_count() {
    let t = shapes::torus(1.0, 0.3, 64, 32).unwrap();
    let v: Vec<f64> = t.positions().iter().map(|p| p.z).collect();
    let params = RenderParams { edges: Edges::Boundary, ..small(200, 150) };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| render(&t, Paint::Scalar { values: &v, isolines: 6 }, &params).unwrap())
    };
    assert_eq!(run(1), run(2));
    assert_eq!(run(1), run(3));
}

#[test]
fn nan_values_are_counted_and_drawn_in_the_nan_colour() {
    let s = shapes::icosphere(3).unwrap();
    let mut v: Vec<f64> = s.positions().iter().map(|p| p.y).collect();
    // The vertices nearest the viewer, so their patches are visible.
    let eye = Vector3::new(0.5, 0.4, 1.0).normalize();
    let mut order: Vec<usize> = (0..v.len()).collect();
    order.sort_by(|&a, &b| {
        s.positions()[b].coords.dot(&eye).total_cmp(&s.positions()[a].coords.dot(&eye))
    });
    for &i in &order[..12] {
        v[i] = f64::NAN;
    }
    let params = RenderParams { colormap: Some(ColorMap::Viridis), ..small(160, 120) };
    let grey = |img: &Image| {
        (0..img.height())
            .flat_map(|y| (0..img.width()).map(move |x| (x, y)))
            .filter(|&(x, y)| {
                let p = img.pixel(x, y);
                let (lo, hi) = (p.iter().min().unwrap(), p.iter().max().unwrap());
                hi - lo < 10 && *hi < 200
            })
            .count()
    };
    let with = render(&s, Paint::Scalar { values: &v, isolines: 0 }, &params).unwrap();
    assert_eq!(with.summary.nan_vertices, 12);
    let clean: Vec<f64> = s.positions().iter().map(|p| p.y).collect();
    let without = render(&s, Paint::Scalar { values: &clean, isolines: 0 }, &params).unwrap();
    assert_eq!(without.summary.nan_vertices, 0);
    // Viridis has no greys: grey pixels are the NaN patches (and the bar's labels).
    assert!(
        grey(&with.image) > grey(&without.image) + 50,
        "{} vs {}",
        grey(&with.image),
        grey(&without.image)
    );
}

#[test]
fn bad_input_is_refused_with_the_reason() {
    let s = shapes::icosphere(1).unwrap();
    let p = small(64, 48);
    let short = vec![0.0; 5];
    let e = render(&s, Paint::Scalar { values: &short, isolines: 0 }, &p).unwrap_err();
    assert!(matches!(e, RenderError::Length { expected: 42, found: 5, .. }), "{e}");
    assert!(e.to_string().contains("5 values for a mesh of 42 vertices"));
    for (w, h) in [(0, 10), (10, 0), (16_385, 10), (10, 100_000)] {
        let e = render(&s, Paint::Plain, &RenderParams { width: w, height: h, ..p.clone() })
            .unwrap_err();
        assert!(
            matches!(e, RenderError::InvalidSize { .. }) && e.to_string().contains("16384"),
            "{e}"
        );
    }
    let e = render(&s, Paint::Plain, &RenderParams { supersample: 5, ..p.clone() }).unwrap_err();
    assert!(e.to_string().contains("supersample"), "{e}");
    let e = render(&s, Paint::Plain, &RenderParams { view: Vector3::zeros(), ..p.clone() })
        .unwrap_err();
    assert!(e.to_string().contains("view"), "{e}");
    let uv = CornerAttribute::per_vertex(&[[0.0, 0.0]; 3], &[[0, 1, 2]]);
    let e = render(&s, Paint::Checker { uv: &uv, checks: 4 }, &p).unwrap_err();
    assert!(matches!(e, RenderError::UvFaces { expected: 80, found: 1 }), "{e}");
    // Collinear vertices: faces without area.
    let line = TriMesh::new(
        vec![Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(2.0, 0.0, 0.0)],
        vec![[0, 1, 2]],
    )
    .unwrap();
    let e = render(&line, Paint::Plain, &p).unwrap_err();
    assert!(matches!(e, RenderError::Degenerate { faces: 1 }), "{e}");
}
