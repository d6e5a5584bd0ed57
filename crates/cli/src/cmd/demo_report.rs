//! The pictures of `meridian demo`: `report.md` and `report.html` in the demo's folder, with the
//! images beside them in `pictures/` (no server, no network: open the HTML file in a browser).
//!
//! Each section draws what a demo step computes, with the numbers under the pictures: the
//! built-in shapes with their boundaries; noisy, faired (every method) and clean meshes; the
//! geodesic distance of every method with isolines, on one colour range; each
//! parameterization's checkerboard; the torus next to its Poisson reconstruction from 20,000
//! points; slices of every inside-outside method's field through a torus with holes; the
//! neural SDF's latent interpolation from torus to cup with the genus under each shape; the
//! registration's source and target before and after ICP; the bar bent by every
//! deformation method. Pictures are
//! rendered by `meridian-render` (320 × 240, 2 × 2 samples per pixel).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use meridian_mesh_core::geometry::{BoundingBox, bounding_box};
use meridian_mesh_core::io::colormap::{ColorMap, ColorRange};
use meridian_mesh_core::nalgebra::Vector3;
use meridian_mesh_core::seamed::CornerAttribute;
use meridian_mesh_core::{TriMesh, shapes};
use meridian_render::{BACKGROUND, Edges, Image, Paint, RenderParams, Shading, render};

use crate::error::{CliError, CliResult};
use crate::report::MeshReport;

/// One section: a title, pictures with captions, and preformatted numbers.
struct Section {
    title: String,
    pictures: Vec<(String, String)>,
    numbers: String,
}

/// The report being written.
pub struct Report {
    dir: PathBuf,
    sections: Vec<Section>,
}

/// `text` centred under the picture in the cell itself, so that a picture read without its
/// caption still names what each cell shows. The font draws ASCII only, so a label that is not
/// ASCII or too wide for the cell loses its parenthesis (the settings stay in the caption).
fn stamp(cell: &mut Image, text: &str) {
    let fits = text.is_ascii() && 6 * text.len() + 4 <= cell.width() as usize;
    let short = if fits { text } else { text.split(" (").next().unwrap_or(text).trim() };
    let x = (i64::from(cell.width()) - 6 * short.chars().count() as i64) / 2;
    let y = i64::from(cell.height()) - 10;
    meridian_render::draw_text(cell, x.max(2), y, 1, short, [40, 40, 40]);
}

/// A cell of a picture grid.
fn params(view: Vector3<f64>) -> RenderParams {
    RenderParams { width: 320, height: 240, view, ..Default::default() }
}

impl Report {
    fn new(dir: &Path) -> CliResult<Self> {
        let pictures = dir.join("pictures");
        std::fs::create_dir_all(&pictures).map_err(CliError::io(&pictures))?;
        Ok(Self { dir: dir.to_path_buf(), sections: Vec::new() })
    }

    fn section(&mut self, title: &str) {
        self.sections.push(Section {
            title: title.into(),
            pictures: Vec::new(),
            numbers: String::new(),
        });
    }

    fn current(&mut self) -> &mut Section {
        if self.sections.is_empty() {
            self.section("");
        }
        let last = self.sections.len() - 1;
        &mut self.sections[last]
    }

    /// Writes `cells` side by side (`columns` per row) as `pictures/<name>.png`.
    fn picture(&mut self, name: &str, caption: &str, cells: &[Image], columns: usize) -> CliResult {
        let image = Image::grid(cells, columns, BACKGROUND).map_err(CliError::demo("report"))?;
        let path = self.dir.join("pictures").join(format!("{name}.png"));
        image.write_png(&path).map_err(CliError::demo("report"))?;
        self.current().pictures.push((format!("pictures/{name}.png"), caption.into()));
        Ok(())
    }

    fn numbers(&mut self, text: &str) {
        self.current().numbers.push_str(text);
    }

    fn write(&self) -> CliResult<(PathBuf, PathBuf)> {
        let mut md = String::from(
            "# Meridian demo report\n\nWritten by `meridian demo`; every picture is drawn by `meridian-render` on the CPU.\n",
        );
        let mut html = String::from(
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Meridian demo report</title>\n<style>body{font-family:sans-serif;max-width:1400px;margin:2em auto;padding:0 1em}img{max-width:100%;border:1px solid #ddd}figcaption{color:#444;margin:.3em 0 1.5em}pre{background:#f6f6f6;padding:.8em;overflow-x:auto}</style></head><body>\n<h1>Meridian demo report</h1>\n<p>Written by <code>meridian demo</code>; every picture is drawn by <code>meridian-render</code> on the CPU.</p>\n",
        );
        for s in &self.sections {
            let _ = write!(md, "\n## {}\n", s.title);
            let _ = writeln!(html, "<h2>{}</h2>", escape_html(&s.title));
            for (file, caption) in &s.pictures {
                let _ = write!(md, "\n![{caption}]({file})\n\n{caption}\n");
                let _ = writeln!(
                    html,
                    "<figure><img src=\"{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>",
                    escape_html(file),
                    escape_html(caption),
                    escape_html(caption)
                );
            }
            if !s.numbers.is_empty() {
                let _ = write!(md, "\n```text\n{}```\n", s.numbers);
                let _ = writeln!(html, "<pre>{}</pre>", escape_html(&s.numbers));
            }
        }
        html.push_str("</body></html>\n");
        let (md_path, html_path) = (self.dir.join("report.md"), self.dir.join("report.html"));
        std::fs::write(&md_path, md).map_err(CliError::io(&md_path))?;
        std::fs::write(&html_path, html).map_err(CliError::io(&html_path))?;
        Ok((md_path, html_path))
    }
}

fn escape_html(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// Renders the demo's pictures and writes the report into `dir`; `reconstruction` is the
/// reconstruction step's source surface and result, `interpolation` the neural SDF step's
/// straight latent interpolation. Returns the two files.
///
/// # Errors
/// A step's error (as [`CliError::Demo`]) or an I/O error writing the files.
pub fn write_report(
    dir: &Path,
    reconstruction: &(TriMesh, TriMesh),
    interpolation: &meridian_neural_sdf::interpolate::Interpolation,
    remeshing: &[super::demo_remeshing::Pair],
) -> CliResult<(PathBuf, PathBuf)> {
    let mut r = Report::new(dir)?;
    shapes_section(&mut r)?;
    fairing_section(&mut r)?;
    geodesics_section(&mut r)?;
    parameterization_section(&mut r)?;
    inside_outside_section(&mut r)?;
    registration_section(&mut r)?;
    reconstruction_section(&mut r, reconstruction)?;
    latent_section(&mut r, interpolation)?;
    deformation_section(&mut r)?;
    remeshing_section(&mut r, remeshing)?;
    r.write()
}

/// The box around all `meshes`: one frame for the cells of a comparison.
fn frame<'m>(meshes: impl IntoIterator<Item = &'m TriMesh>) -> Option<BoundingBox> {
    meshes.into_iter().map(bounding_box).reduce(|a, b| a.union(&b))
}

fn draw(mesh: &TriMesh, paint: Paint<'_>, p: &RenderParams) -> CliResult<Image> {
    Ok(render(mesh, paint, p).map_err(CliError::demo("report"))?.image)
}

fn shapes_section(r: &mut Report) -> CliResult {
    r.section("Shapes");
    let shapes = super::demo::demo_shapes()?;
    let p = RenderParams { edges: Edges::Boundary, ..params(Vector3::new(0.5, 0.6, 1.0)) };
    let mut cells = Vec::new();
    let mut numbers = String::new();
    for (name, mesh) in &shapes {
        let mut cell = draw(mesh, Paint::Plain, &p)?;
        stamp(&mut cell, name);
        cells.push(cell);
        let m = MeshReport::new(mesh);
        let genus = m.genus.map_or_else(|| "-".to_string(), |g| g.to_string());
        let _ = writeln!(
            numbers,
            "{name:<14} V {:>6}  F {:>6}  χ {:>3}  genus {genus:>2}  boundary loops {}",
            m.vertices, m.faces, m.euler_characteristic, m.boundary_loops
        );
    }
    let names: Vec<&str> = shapes.iter().map(|(n, _)| *n).collect();
    r.picture("shapes", &format!("{} (boundaries in red)", names.join(", ")), &cells, 3)?;
    r.numbers(&numbers);
    Ok(())
}

fn fairing_section(r: &mut Report) -> CliResult {
    use meridian_fairing::method::fair;
    use meridian_fairing::noise::gaussian_noise;
    use meridian_fairing::quality::analytic_distances;
    use meridian_fairing::testing::{demo_methods, demo_shapes};
    r.section("Fairing (noise σ = 1% of the bounding-box diagonal, seed 7)");
    let err = || CliError::demo("fairing");
    // Flat shading shows the facets the noise tilts.
    let p = RenderParams { shading: Shading::Flat, ..params(Vector3::new(0.4, 0.5, 1.0)) };
    let mut numbers = String::new();
    for (shape, clean, surface) in demo_shapes().map_err(err())? {
        let noisy = gaussian_noise(&clean, 0.01, 7).map_err(err())?;
        let _ = writeln!(
            numbers,
            "{shape}: rms distance to the exact surface, noisy {:.5}",
            analytic_distances(&noisy, &surface).rms
        );
        let mut meshes = vec![("noisy".to_string(), noisy.clone())];
        for (method, m) in demo_methods() {
            let out = fair(&noisy, &m).map_err(err())?;
            let rms = analytic_distances(&out.mesh, &surface).rms;
            let _ = writeln!(numbers, "  {method:<44} faired {rms:.5}");
            meshes.push((method.to_string(), out.mesh));
        }
        meshes.push(("clean".into(), clean));
        // One frame for the row, so shrinkage shows.
        let p = RenderParams { frame: frame(meshes.iter().map(|(_, m)| m)), ..p.clone() };
        let mut cells =
            meshes.iter().map(|(_, m)| draw(m, Paint::Plain, &p)).collect::<CliResult<Vec<_>>>()?;
        let names: Vec<&str> = meshes.iter().map(|(n, _)| n.as_str()).collect();
        cells.iter_mut().zip(&names).for_each(|(c, n)| stamp(c, n));
        r.picture(
            &format!("fairing-{shape}"),
            &format!("{shape}: {}", names.join(" | ")),
            &cells,
            4,
        )?;
    }
    r.numbers(&numbers);
    Ok(())
}

fn geodesics_section(r: &mut Report) -> CliResult {
    use meridian_geodesics::{dijkstra_distance, exact_distance, fmm_distance, heat_distance};
    r.section("Geodesic distance (icosphere(4), from vertex 0)");
    let sphere = shapes::icosphere(4)?;
    let err = || CliError::demo("geodesics");
    let exact = exact_distance(&sphere, &[0]).map_err(err())?;
    let max = exact.iter().copied().fold(0.0, f64::max);
    // One range for all, the exact distance's: colours and isolines compare across methods.
    // Looking at the source from 35° off: the source's rings and the isolines' march to the far
    // side both show.
    let s = sphere.positions()[0].coords.normalize();
    let side = s.cross(&Vector3::z()).try_normalize(1e-9).unwrap_or_else(Vector3::x);
    let p = RenderParams {
        range: ColorRange::Fixed(0.0, max),
        colormap: Some(ColorMap::Viridis),
        ..params(s * 35f64.to_radians().cos() + side * 35f64.to_radians().sin())
    };
    let mut cells = Vec::new();
    let mut numbers = String::from("method          mean |d-exact|/max   max |d-exact|/max\n");
    type DistanceFn = fn(&TriMesh, &[u32]) -> meridian_geodesics::Result<Vec<f64>>;
    let methods: [(&str, DistanceFn); 4] = [
        ("exact", exact_distance),
        ("heat", heat_distance),
        ("fast marching", fmm_distance),
        ("dijkstra", dijkstra_distance),
    ];
    for (name, f) in methods {
        let d = f(&sphere, &[0]).map_err(err())?;
        let errs: Vec<f64> = d.iter().zip(&exact).map(|(a, b)| (a - b).abs() / max).collect();
        let mean = errs.iter().sum::<f64>() / errs.len() as f64;
        let worst = errs.iter().copied().fold(0.0, f64::max);
        let _ = writeln!(numbers, "{name:<15} {mean:>18.3e} {worst:>19.3e}");
        let mut cell = draw(&sphere, Paint::Scalar { values: &d, isolines: 12 }, &p)?;
        stamp(&mut cell, name);
        cells.push(cell);
    }
    r.picture(
        "geodesics",
        "exact | heat | fast marching | dijkstra (12 isolines, one colour range)",
        &cells,
        4,
    )?;
    r.numbers(&numbers);
    Ok(())
}

fn parameterization_section(r: &mut Report) -> CliResult {
    use meridian_parameterization::{Method, parameterize, summarize, testing::demo_mesh};
    r.section("Parameterization (16×16 grid bent into a half cylinder)");
    let err = || CliError::demo("parameterization");
    let mesh = demo_mesh().map_err(err())?;
    let p = RenderParams { edges: Edges::Boundary, ..params(Vector3::new(0.2, 0.5, 1.0)) };
    let mut cells = Vec::new();
    let mut numbers = String::from("method     flipped   angle mean    area mean\n");
    let methods = [
        ("tutte", Method::Tutte),
        ("harmonic", Method::Harmonic),
        ("mvc", Method::MeanValue),
        ("lscm", Method::Lscm),
        ("scp", Method::Spectral),
    ];
    for (name, m) in methods {
        let mut uv = parameterize(&mesh, m, None).map_err(err())?;
        let s = summarize(&mesh, &uv).map_err(err())?;
        let _ = writeln!(
            numbers,
            "{name:<10} {:>7} {:>12.3e} {:>12.3e}",
            s.flipped, s.angle_mean, s.area_mean
        );
        super::param::normalize_uvs(&mut uv);
        let corners = CornerAttribute::per_vertex(&uv, mesh.faces());
        let mut cell = draw(&mesh, Paint::Checker { uv: &corners, checks: 12 }, &p)?;
        stamp(&mut cell, name);
        cells.push(cell);
    }
    let names: Vec<&str> = methods.iter().map(|(n, _)| *n).collect();
    r.picture(
        "parameterization",
        &format!("{} (UVs scaled into the unit square, 12 × 12 squares)", names.join(" | ")),
        &cells,
        5,
    )?;
    r.numbers(&numbers);
    Ok(())
}

fn inside_outside_section(r: &mut Report) -> CliResult {
    use meridian_inside_outside::testing::{methods, punch_holes};
    use meridian_mesh_core::nalgebra::Point3;
    const N: u32 = 160;
    r.section("Inside-outside (the torus with 5% of its faces removed, seed 7; slice z = 0)");
    let err = || CliError::demo("inside-outside");
    let torus = shapes::torus(1.0, 0.3, 48, 24)?;
    let holey = punch_holes(&torus, 0.05, 7).map_err(err())?;
    // The plane through the ring, [-1.5, 1.5]², one query per pixel.
    let queries: Vec<Point3<f64>> = (0..N * N)
        .map(|k| {
            let (i, j) = (f64::from(k % N), f64::from(k / N));
            Point3::new(
                3.0 * (i + 0.5) / f64::from(N) - 1.5,
                1.5 - 3.0 * (j + 0.5) / f64::from(N),
                0.0,
            )
        })
        .collect();
    let slice = |values: &[f64]| -> CliResult<Image> {
        let rgb = values
            .iter()
            .flat_map(|&v| meridian_render::color::srgb8(ColorMap::Viridis.color(v)))
            .collect();
        Image::from_rgb(N, N, rgb).map_err(CliError::demo("report"))
    };
    let closed = methods(&torus).map_err(err())?;
    let mut cells = vec![slice(&closed[2].1.values(&queries).map_err(err())?)?];
    let mut names = vec!["closed torus (gwn)".to_string()];
    let mut numbers = String::from("method   pixels labelled as the closed torus\n");
    let reference: Vec<bool> =
        closed[2].1.values(&queries).map_err(err())?.iter().map(|&v| v > 0.5).collect();
    for (name, m) in methods(&holey).map_err(err())? {
        let v = m.values(&queries).map_err(err())?;
        let same = v.iter().zip(&reference).filter(|(a, b)| (**a > 0.5) == **b).count();
        let _ = writeln!(numbers, "{name:<8} {:>8.4}", same as f64 / queries.len() as f64);
        cells.push(slice(&v)?);
        names.push(name.to_string());
    }
    r.picture(
        "inside-outside",
        &format!("{} (value 0 purple, 1 yellow)", names.join(" | ")),
        &cells,
        5,
    )?;
    r.numbers(&numbers);
    Ok(())
}

fn registration_section(r: &mut Report) -> CliResult {
    use meridian_mesh_core::geometry::transform_isometry;
    use meridian_registration::Method;
    use meridian_registration::testing::demo::{known_motion, known_motion_case};
    r.section("Registration (ICP, point-to-plane, known motion of 25° and 10% of the diagonal)");
    let err = || CliError::demo("registration");
    let (target, g) = known_motion_case().map_err(err())?;
    let moved = transform_isometry(&target, &g)?;
    let d = known_motion(Method::PointToPlane, 7).map_err(err())?;
    let back = transform_isometry(&moved, &d.registration.transform)?;
    // Target in purple, source in yellow: one mesh of both, coloured by which it is.
    let pair = |source: &TriMesh| -> CliResult<(TriMesh, Vec<f64>)> {
        let n = target.n_vertices() as u32;
        let mut p = target.positions().to_vec();
        p.extend_from_slice(source.positions());
        let mut f = target.faces().to_vec();
        f.extend(source.faces().iter().map(|t| t.map(|i| i + n)));
        let which = (0..p.len()).map(|i| if i < n as usize { 0.0 } else { 1.0 }).collect();
        Ok((TriMesh::new(p, f)?, which))
    };
    let p = RenderParams {
        range: ColorRange::Fixed(0.0, 1.0),
        colormap: Some(ColorMap::Viridis),
        color_bar: false,
        ..params(Vector3::new(0.5, 0.4, 1.0))
    };
    let pairs = [pair(&moved)?, pair(&back)?];
    let p = RenderParams { frame: frame(pairs.iter().map(|(m, _)| m)), ..p };
    let mut cells = Vec::new();
    for ((mesh, which), name) in pairs.iter().zip(["before", "after"]) {
        let mut cell = draw(mesh, Paint::Scalar { values: which, isolines: 0 }, &p)?;
        stamp(&mut cell, name);
        cells.push(cell);
    }
    r.picture(
        "registration",
        "before | after: target purple, source yellow (after ICP they coincide and the target, drawn first, wins the depth ties)",
        &cells,
        2,
    )?;
    r.numbers(&format!(
        "{} iterations, converged {}; rotation error {:.2e}°, translation error {:.2e} of the diagonal\n",
        d.registration.iterations,
        d.registration.converged,
        d.rotation_error_degrees,
        d.translation_error
    ));
    Ok(())
}

fn reconstruction_section(r: &mut Report, (source, rec): &(TriMesh, TriMesh)) -> CliResult {
    r.section("Reconstruction (screened Poisson, depth 6, from 20,000 points without normals)");
    let p = RenderParams {
        edges: Edges::Boundary,
        frame: frame([source, rec]),
        ..params(Vector3::new(0.3, 1.0, 0.8))
    };
    let mut cells = [draw(source, Paint::Plain, &p)?, draw(rec, Paint::Plain, &p)?];
    stamp(&mut cells[0], "sampled torus");
    stamp(&mut cells[1], "reconstruction");
    let genus = |m: &TriMesh| m.topology().genus().map_or("-".to_string(), |g| g.to_string());
    r.picture("reconstruction", "the sampled torus | its reconstruction", &cells, 2)?;
    r.numbers(&format!(
        "source: {} faces, genus {}; reconstruction: {} faces, genus {}, closed {}\n",
        source.n_faces(),
        genus(source),
        rec.n_faces(),
        genus(rec),
        rec.topology().is_closed()
    ));
    Ok(())
}

fn latent_section(
    r: &mut Report,
    interpolation: &meridian_neural_sdf::interpolate::Interpolation,
) -> CliResult {
    r.section("Neural SDF (straight latent interpolation, torus to cup)");
    let p = RenderParams {
        width: 200,
        height: 200,
        frame: frame(interpolation.meshes.iter().flatten()),
        ..params(Vector3::new(0.3, 0.8, 1.0))
    };
    let mut cells = Vec::new();
    let mut numbers = String::from("    t  genus  faces\n");
    for (step, mesh) in interpolation.steps.iter().zip(&interpolation.meshes) {
        let genus = step.topology.genus.map_or_else(|| "-".to_string(), |g| g.to_string());
        let mut cell = match mesh {
            Some(m) => draw(m, Paint::Plain, &p)?,
            None => {
                Image::filled(p.width, p.height, BACKGROUND).map_err(CliError::demo("report"))?
            }
        };
        stamp(&mut cell, &format!("genus {genus}"));
        cells.push(cell);
        let faces = mesh.as_ref().map_or(0, TriMesh::n_faces);
        let _ = writeln!(numbers, "{:>5.2}  {genus:>5}  {faces:>5}", step.t);
    }
    let columns = cells.len().clamp(1, 10);
    r.picture(
        "latent-interpolation",
        "steps of t from 0 (torus) to 1 (cup), the genus under each",
        &cells,
        columns,
    )?;
    r.numbers(&numbers);
    Ok(())
}

fn deformation_section(r: &mut Report) -> CliResult {
    r.section("Deformation (bar bent 90° by two end handles)");
    let (bar, results) =
        meridian_deformation::testing::bend_demo().map_err(CliError::demo("deformation"))?;
    let mut meshes = vec![bar.clone()];
    let mut names = vec!["rest"];
    let mut numbers = String::from("method           arap energy\n");
    for res in &results {
        meshes.push(bar.with_positions(res.positions.clone())?);
        names.push(res.method);
        let _ = writeln!(numbers, "{:<16} {:>12.6e}", res.method, res.arap_energy);
    }
    // One frame for all poses: the bar keeps its size from cell to cell.
    let p = RenderParams { frame: frame(&meshes), ..params(Vector3::new(1.0, 0.35, 0.25)) };
    let mut cells =
        meshes.iter().map(|m| draw(m, Paint::Plain, &p)).collect::<CliResult<Vec<_>>>()?;
    cells.iter_mut().zip(&names).for_each(|(c, n)| stamp(c, n));
    r.picture("deformation", &names.join(" | "), &cells, 3)?;
    r.numbers(&numbers);
    Ok(())
}

fn remeshing_section(r: &mut Report, pairs: &[super::demo_remeshing::Pair]) -> CliResult {
    r.section("Remeshing (decimation, isotropic remeshing, hole filling)");
    let mut cells = Vec::new();
    let mut numbers =
        String::from("operation             faces  after  min angle  after  Hausdorff\n");
    for pair in pairs {
        // Each pair in its own frame, seen from where its change shows: the holes face +z, -x.
        let view = if pair.name.contains("holes") {
            Vector3::new(-0.8, 0.3, 0.6)
        } else {
            Vector3::new(0.3, 0.5, 1.0)
        };
        let p = RenderParams {
            frame: frame([&pair.before, &pair.after]),
            edges: Edges::All,
            shading: Shading::Flat,
            ..params(view)
        };
        for (mesh, when) in [(&pair.before, "before"), (&pair.after, "after")] {
            let mut cell = draw(mesh, Paint::Plain, &p)?;
            stamp(&mut cell, &format!("{} {when}: {} faces", pair.name, mesh.n_faces()));
            cells.push(cell);
        }
        let q = &pair.quality;
        let _ = writeln!(
            numbers,
            "{:<20} {:>6} {:>6} {:>9.1}° {:>5.1}° {:>10.2e}  {}",
            pair.name,
            q.faces_before,
            q.faces_after,
            q.min_angle_before,
            q.min_angle,
            q.hausdorff,
            pair.note
        );
    }
    r.picture("remeshing", "each operation's input and output, side by side", &cells, 2)?;
    r.numbers(&numbers);
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn the_report_links_every_picture_it_writes() {
        let dir = std::env::temp_dir().join(format!("meridian-report-{}", std::process::id()));
        let mut r = Report::new(&dir).unwrap();
        shapes_section(&mut r).unwrap();
        r.section("A <title> & more");
        r.numbers("a < b\n");
        let (md, html) = r.write().unwrap();
        let (md, html) =
            (std::fs::read_to_string(md).unwrap(), std::fs::read_to_string(html).unwrap());
        assert!(md.contains("![") && md.contains("(pictures/shapes.png)") && md.contains("genus"));
        assert!(
            html.contains("<img src=\"pictures/shapes.png\"")
                && html.contains("A &lt;title&gt; &amp; more")
        );
        assert!(html.contains("<pre>a &lt; b\n</pre>") && !html.contains("http"));
        // Every linked image exists and decodes, at the grid's size (3 × 2 cells of 320 × 240).
        let img =
            Image::from_png(&std::fs::read(dir.join("pictures/shapes.png")).unwrap()).unwrap();
        assert_eq!((img.width(), img.height()), (960, 480));
    }
}
