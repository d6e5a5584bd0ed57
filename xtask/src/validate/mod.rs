//! `cargo xtask validate`: recomputes every reference quantity with Meridian and prints a table
//! quantity × mesh with the errors, the tolerance and PASS/FAIL/ABSENT; non-zero exit on a failure.
//!
//! Needs no Python: it reads only the committed dumps of `testdata/reference/`.
//!
//! An area is one module here (`core.rs`, later `spatial.rs`, `operators.rs`...) with a function
//! `validate(&mut Ctx, &MeshCase) -> Result<()>` listed in [`AREAS`], calling
//! [`Ctx::compare_per_element`], [`Ctx::compare_scalar`], [`Ctx::compare_count`],
//! [`Ctx::compare_array`] or [`Ctx::compare_sparse`] once per quantity. The matching Python dump
//! is `xtask/py/refs_<area>.py`.

pub mod compare;
mod core;
mod deformation;
mod fairing;
pub mod geodesic_table;
pub mod geodesics;
pub mod inside;
pub mod neural_sdf;
mod operators;
mod param;
pub mod reference;
mod registration;
mod remeshing;
pub mod report;
pub mod spatial;

use std::collections::BTreeSet;
use std::path::PathBuf;

use anyhow::Result;
use meridian_mesh_core::TriMesh;

use compare::Outcome;
pub use compare::{PerElement, Tol};
use reference::{MeshRefs, Quantity};
pub use report::{Row, Status};

use crate::inputs;

/// A validation area: compares its quantities on one mesh.
pub type AreaFn = fn(&mut Ctx, &MeshCase) -> Result<()>;

/// Every area, in report order. Add a row when an area lands (and `refs::AREAS` on the dump side).
pub const AREAS: &[(&str, AreaFn)] = &[
    ("core", core::validate),
    ("operators", operators::validate),
    ("spatial", spatial::validate),
    ("param", param::validate),
    ("fairing", fairing::validate),
    ("geodesics", geodesics::validate),
    ("inside", inside::validate),
    ("registration", registration::validate),
    ("deformation", deformation::validate),
    ("remeshing", remeshing::validate),
];

/// An area whose references are one set of its own rather than per mesh: compares its
/// quantities from `testdata/reference` (the set's folder is under it).
pub type SetFn = fn(&mut Ctx, &std::path::Path) -> Result<()>;

/// The areas of [`SetFn`] kind, run after the meshes: (area, set name, function). `--mesh`
/// selects a set by its name as it selects meshes.
pub const SET_AREAS: &[(&str, &str, SetFn)] =
    &[("neural-sdf", neural_sdf::SET, neural_sdf::validate)];

/// One mesh under validation: Meridian's mesh and its references.
pub struct MeshCase {
    /// Reference name (`icosphere3`, `spot`, `edge-cases/fan3`).
    pub name: String,
    /// The mesh as Meridian loads or builds it.
    pub mesh: TriMesh,
    /// The original file of a dev mesh.
    pub file: Option<PathBuf>,
    /// Its references, all areas merged.
    pub refs: MeshRefs,
}

/// Collects the comparison rows of a run.
#[derive(Default)]
pub struct Ctx {
    rows: Vec<Row>,
    seen: BTreeSet<(String, String)>,
    /// Extra tables printed after the report: (title, header, lines), in order of first use.
    sections: Vec<(String, String, String)>,
}

impl Ctx {
    /// Sets the note of the latest row of `(mesh, quantity)` when it has none.
    pub fn annotate(&mut self, mesh: &str, quantity: &str, note: &str) {
        if let Some(row) = self
            .rows
            .iter_mut()
            .rev()
            .find(|r| r.mesh == mesh && r.quantity == quantity && r.note.is_empty())
        {
            row.note = note.to_owned();
        }
    }

    /// Drops the rows after the first `n` (to redo a comparison under another tolerance).
    pub fn truncate(&mut self, n: usize) {
        self.rows.truncate(n);
    }

    /// The rows so far.
    pub fn rows(&self) -> &[Row] {
        &self.rows
    }

    fn push(
        &mut self,
        mesh: &MeshCase,
        quantity: &str,
        form: &str,
        outcome: Result<Outcome, Status>,
        tol: Tol,
    ) {
        self.push_named(&mesh.name, quantity, form, outcome, tol);
    }

    fn push_named(
        &mut self,
        mesh: &str,
        quantity: &str,
        form: &str,
        outcome: Result<Outcome, Status>,
        tol: Tol,
    ) {
        self.seen.insert((mesh.to_owned(), quantity.to_owned()));
        let row = match outcome {
            Ok(o) => Row {
                mesh: mesh.to_owned(),
                quantity: quantity.to_owned(),
                form: form.to_owned(),
                status: if tol.accepts(&o) { Status::Pass } else { Status::Fail },
                n: Some(o.n),
                max_abs: Some(o.max_abs),
                rel: Some(o.rel),
                tol: Some(tol),
                note: o.note.unwrap_or_default(),
            },
            Err(status) => Row::bare(mesh, quantity, status, ""),
        };
        self.rows.push(row);
    }

    /// Compares a series of values (e.g. a loss per epoch) with a reference series of a
    /// reference set that is not a mesh (`set` names it in the mesh column): the relative error
    /// is pointwise, `max_i |ours_i − ref_i| / |ref_i|`; `note` says what was compared.
    pub fn compare_series(
        &mut self,
        set: &str,
        quantity: &str,
        ours: &[f64],
        reference: &[f64],
        tol: Tol,
        note: &str,
    ) {
        self.push_named(set, quantity, "series", Ok(compare::pointwise(ours, reference)), tol);
        if let Some(r) = self.rows.last_mut().filter(|r| r.note.is_empty()) {
            r.note = note.to_owned();
        }
    }

    /// Records a row whose reference side is derived from the dumps (e.g. a measure applied to
    /// a peer's output) rather than stored; `note` says what was compared.
    pub fn derived(&mut self, mesh: &MeshCase, quantity: &str, o: Outcome, tol: Tol, note: &str) {
        let o = Outcome { note: None, ..o };
        self.push(mesh, quantity, "derived", Ok(o), tol);
        if let Some(r) = self.rows.last_mut() {
            r.note = note.to_owned();
        }
    }

    /// Appends a line to the extra table `title` (created with `header` on first use), printed
    /// after the report (e.g. the geodesic accuracy table).
    pub fn section(&mut self, title: &str, header: &str, line: String) {
        match self.sections.iter_mut().find(|(t, _, _)| t == title) {
            Some((_, _, lines)) => lines.push_str(&line),
            None => self.sections.push((title.to_owned(), header.to_owned(), line)),
        }
    }

    /// The extra tables as text.
    pub fn sections_text(&self) -> String {
        self.sections.iter().map(|(t, h, l)| format!("\n{t}\n\n{h}{l}")).collect()
    }

    /// A short array stored whole in the area's json (marked as seen: inputs such as handle
    /// lists are read, not compared).
    pub fn small_array(&mut self, case: &MeshCase, name: &str) -> Result<Vec<f64>> {
        self.seen.insert((case.name.clone(), name.to_owned()));
        match case.refs.quantities.get(name) {
            Some(Quantity::Array { values }) => Ok(values.clone()),
            other => anyhow::bail!("{name}: expected a small array, found {other:?}"),
        }
    }

    /// A scalar or count of the dumps that an area reads to build a derived comparison (marked
    /// as seen); `None` when absent or when the peer had no answer.
    pub fn reference_value(&mut self, case: &MeshCase, name: &str) -> Option<f64> {
        self.seen.insert((case.name.clone(), name.to_owned()));
        match case.refs.quantities.get(name)? {
            Quantity::Scalar { value } => Some(*value),
            Quantity::Count { value } => value.map(|v| v as f64),
            _ => None,
        }
    }

    /// Records a row without numbers (an error on our side, a skipped mesh...).
    pub fn note(&mut self, mesh: &str, quantity: &str, status: Status, note: &str) {
        self.seen.insert((mesh.to_owned(), quantity.to_owned()));
        self.rows.push(Row::bare(mesh, quantity, status, note));
    }

    fn reference<'a>(&mut self, mesh: &'a MeshCase, quantity: &str) -> Option<&'a Quantity> {
        let q = mesh.refs.quantities.get(quantity);
        if q.is_none() {
            self.note(
                &mesh.name,
                quantity,
                Status::Missing,
                "no reference dump: run `cargo xtask refs`",
            );
        }
        q
    }

    fn wrong_kind(&mut self, mesh: &MeshCase, quantity: &str, q: &Quantity) {
        let note = format!("reference is {q:?}").chars().take(60).collect::<String>();
        self.note(&mesh.name, quantity, Status::Error, &note);
    }

    /// Compares a per-element quantity (full or sampled, as the reference was stored).
    pub fn compare_per_element<T: PerElement + ?Sized>(
        &mut self,
        quantity: &str,
        mesh: &MeshCase,
        ours: &T,
        tol: Tol,
    ) {
        let Some(q) = self.reference(mesh, quantity) else { return };
        let Quantity::PerElement { n, width, form, file, index_file, stats } = q else {
            return self.wrong_kind(mesh, quantity, q);
        };
        let outcome = (|| -> Result<Outcome> {
            let values = mesh.refs.array(file)?;
            Ok(match index_file {
                None => compare::per_element(ours, *n, *width, None, &values.data),
                Some(ix) => {
                    let rows: Vec<usize> =
                        mesh.refs.array(ix)?.data.iter().map(|&i| i as usize).collect();
                    let sample = compare::per_element(ours, *n, *width, Some(&rows), &values.data);
                    let st = compare::compare_stats(&compare::stats(ours), stats, n * width);
                    // Statistics enter the relative error only: their absolute errors (a sum
                    // over a million elements) are not on the scale of one element.
                    compare::worst(sample, Outcome { max_abs: 0.0, ..st })
                }
            })
        })();
        match outcome {
            Ok(o) => self.push(mesh, quantity, form, Ok(o), tol),
            Err(e) => self.note(&mesh.name, quantity, Status::Error, &format!("{e:#}")),
        }
    }

    /// Compares a per-element quantity (`ours` row-major, `width` values per element; full or
    /// sampled) on the elements where `keep` is true; the note says how many were left out and
    /// `why`.
    #[allow(clippy::too_many_arguments)]
    pub fn compare_per_element_where(
        &mut self,
        quantity: &str,
        mesh: &MeshCase,
        ours: &[f64],
        width: usize,
        keep: &[bool],
        why: &str,
        tol: Tol,
    ) {
        let Some(q) = self.reference(mesh, quantity) else { return };
        let Quantity::PerElement { n, width: w, form, file, index_file, .. } = q else {
            return self.wrong_kind(mesh, quantity, q);
        };
        let (n, w) = (*n, *w);
        let outcome = (|| -> Result<(Outcome, usize)> {
            let values = mesh.refs.array(file)?;
            let rows: Vec<usize> = match index_file {
                Some(ix) => mesh.refs.array(ix)?.data.iter().map(|&i| i as usize).collect(),
                None => (0..n).collect(),
            };
            let ours_rows: Vec<&[f64]> = ours.chunks(width.max(1)).collect();
            if w != width
                || ours_rows.len() != n
                || keep.len() != n
                || values.data.len() != rows.len() * w
                || rows.iter().any(|&i| i >= n)
            {
                return Ok((
                    Outcome {
                        n: 0,
                        max_abs: f64::INFINITY,
                        rel: f64::INFINITY,
                        note: Some(format!(
                            "ours {}×{width}, reference {n}×{w} ({} rows stored)",
                            ours_rows.len(),
                            rows.len()
                        )),
                    },
                    0,
                ));
            }
            let kept: Vec<usize> = (0..rows.len()).filter(|&j| keep[rows[j]]).collect();
            let a: Vec<f64> =
                kept.iter().flat_map(|&j| ours_rows[rows[j]].iter().copied()).collect();
            let r: Vec<f64> = kept
                .iter()
                .flat_map(|&j| values.data[j * w..(j + 1) * w].iter().copied())
                .collect();
            let o = compare::per_element(&compare::Rows(&a, w), kept.len(), w, None, &r);
            Ok((o, rows.len() - kept.len()))
        })();
        match outcome {
            Ok((o, left_out)) => {
                self.push(mesh, quantity, form, Ok(o), tol);
                if left_out > 0 {
                    self.annotate(&mesh.name, quantity, &format!("{left_out} left out: {why}"));
                }
            }
            Err(e) => self.note(&mesh.name, quantity, Status::Error, &format!("{e:#}")),
        }
    }

    /// Compares a real number.
    pub fn compare_scalar(&mut self, quantity: &str, mesh: &MeshCase, ours: f64, tol: Tol) {
        let Some(q) = self.reference(mesh, quantity) else { return };
        match q {
            Quantity::Scalar { value } => {
                self.push(mesh, quantity, "scalar", Ok(compare::scalar(ours, *value)), tol)
            }
            other => self.wrong_kind(mesh, quantity, other),
        }
    }

    /// Compares an exact integer; a reference without a value (the peer had no answer) is
    /// reported as NO-PEER.
    pub fn compare_count(&mut self, quantity: &str, mesh: &MeshCase, ours: i64) {
        let Some(q) = self.reference(mesh, quantity) else { return };
        match q {
            Quantity::Count { value: Some(v) } => {
                let mut o = compare::scalar(ours as f64, *v as f64);
                if ours != *v {
                    o.note = Some(format!("ours {ours}, reference {v}"));
                }
                self.push(mesh, quantity, "count", Ok(o), Tol::exact());
            }
            Quantity::Count { value: None } => {
                self.push(mesh, quantity, "count", Err(Status::NoPeer), Tol::exact())
            }
            other => self.wrong_kind(mesh, quantity, other),
        }
    }

    /// Compares a short array (e.g. sorted boundary loop lengths) element-wise.
    pub fn compare_array(&mut self, quantity: &str, mesh: &MeshCase, ours: &[f64], tol: Tol) {
        let Some(q) = self.reference(mesh, quantity) else { return };
        match q {
            Quantity::Array { values } => {
                let o = compare::per_element(ours, values.len(), 1, None, values);
                self.push(mesh, quantity, "array", Ok(o), tol);
            }
            other => self.wrong_kind(mesh, quantity, other),
        }
    }

    /// Compares a sparse matrix given as `(row, col, value)` triplets (duplicates summed) of a
    /// `shape` matrix: relative Frobenius error over the stored rows plus the error of the whole
    /// matrix's Frobenius norm.
    pub fn compare_sparse(
        &mut self,
        quantity: &str,
        mesh: &MeshCase,
        ours: &[(usize, usize, f64)],
        shape: [usize; 2],
        tol: Tol,
    ) {
        let Some(q) = self.reference(mesh, quantity) else { return };
        let Quantity::Sparse { shape: ref_shape, frobenius, form, rows, file, .. } = q else {
            return self.wrong_kind(mesh, quantity, q);
        };
        match mesh.refs.array(file) {
            Ok(t) => {
                let o =
                    compare::sparse(ours, *ref_shape, shape, rows.as_deref(), *frobenius, &t.data);
                self.push(mesh, quantity, form, Ok(o), tol);
            }
            Err(e) => self.note(&mesh.name, quantity, Status::Error, &format!("{e:#}")),
        }
    }

    /// Lists the reference quantities of `mesh` that no area compared.
    fn unchecked(&mut self, mesh: &MeshCase) {
        let names: Vec<String> = mesh
            .refs
            .quantities
            .keys()
            .filter(|q| !self.seen.contains(&(mesh.name.clone(), (*q).clone())))
            .cloned()
            .collect();
        for q in names {
            self.note(&mesh.name, &q, Status::Unchecked, "reference not compared by any area");
        }
    }
}

/// Options of `cargo xtask validate`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Only meshes whose name contains one of these strings.
    #[arg(long = "mesh")]
    pub meshes: Vec<String>,
    /// Print only the rows that are not PASS.
    #[arg(long)]
    pub problems: bool,
    /// Only these areas (`core`, `operators`, `spatial`, ...); all when none is given.
    #[arg(long = "area")]
    pub areas: Vec<String>,
}

/// Loads the mesh of a manifest entry; `Err(status, note)` when it cannot be had.
fn load_case(name: &str, source: &str) -> Result<(TriMesh, Option<PathBuf>), (Status, String)> {
    if source == "procedural" {
        let Some((_, f)) = inputs::PROCEDURAL.iter().find(|(n, _)| *n == name) else {
            return Err((
                Status::Error,
                "procedural shape no longer defined in xtask/src/inputs.rs".into(),
            ));
        };
        return f().map(|m| (m, None)).map_err(|e| (Status::Error, e.to_string()));
    }
    let rel = source.strip_prefix("dev:").unwrap_or(source);
    let path = inputs::dev_dir().join(rel);
    if !path.is_file() {
        return Err((Status::Absent, format!("{} not on disk", path.display())));
    }
    match inputs::read_mesh_file(&path) {
        Ok(m) => Ok((m, Some(path))),
        Err(e) => Err((Status::Error, format!("{e:#}"))),
    }
}

/// Runs the validation; returns whether everything passed.
pub fn run(args: &Args) -> Result<bool> {
    let root = crate::workspace_root().join("testdata/reference");
    let manifest = reference::manifest(&root)?;
    let wanted = |name: &str| {
        args.meshes.is_empty() || args.meshes.iter().any(|m| name.contains(m.as_str()))
    };
    let mut ctx = Ctx::default();
    let area_wanted = |a: &str| args.areas.is_empty() || args.areas.iter().any(|w| w == a);
    // Only set areas asked for (`--area neural-sdf`): no mesh to load.
    let any_mesh_area = AREAS.iter().any(|(a, _)| area_wanted(a));
    for (name, entry) in manifest.meshes.iter().filter(|(n, _)| any_mesh_area && wanted(n)) {
        let (mesh, file) = match load_case(name, &entry.source) {
            Ok(m) => m,
            Err((status, note)) => {
                ctx.note(name, "(mesh)", status, &note);
                continue;
            }
        };
        if (mesh.n_vertices(), mesh.n_faces()) != (entry.n_vertices, entry.n_faces) {
            let note = format!(
                "Meridian now gives {}V/{}F, the dumps were made on {}V/{}F: rerun `cargo xtask refs`",
                mesh.n_vertices(),
                mesh.n_faces(),
                entry.n_vertices,
                entry.n_faces
            );
            ctx.note(name, "(mesh)", Status::Fail, &note);
            continue;
        }
        let case =
            MeshCase { name: name.clone(), mesh, file, refs: MeshRefs::load(&root.join(name))? };
        for (area, validate) in AREAS.iter().filter(|(a, _)| area_wanted(a)) {
            if let Err(e) = validate(&mut ctx, &case) {
                ctx.note(name, &format!("({area})"), Status::Error, &format!("{e:#}"));
            }
        }
        ctx.unchecked(&case);
    }
    for (area, set, validate) in SET_AREAS.iter().filter(|(a, s, _)| area_wanted(a) && wanted(s)) {
        if let Err(e) = validate(&mut ctx, &root) {
            ctx.note(set, &format!("({area})"), Status::Error, &format!("{e:#}"));
        }
    }
    // Dev meshes on disk that have no references at all.
    for input in inputs::all()?.into_iter().filter(|i| any_mesh_area && wanted(&i.name)) {
        if !manifest.meshes.contains_key(&input.name) {
            ctx.note(
                &input.name,
                "(mesh)",
                Status::Missing,
                "no references: run `cargo xtask refs`",
            );
        }
    }
    let out = report::render(ctx.rows(), args.problems);
    print!("{out}");
    print!("{}", ctx.sections_text());
    Ok(ctx.rows().iter().all(|r| !r.status.fails()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::npy;

    /// A mesh case whose references are written here by hand, as refs_common.py lays them out.
    fn case(dir: &std::path::Path) -> Result<MeshCase> {
        let mesh = meridian_mesh_core::shapes::icosphere(1)?;
        let areas = meridian_mesh_core::geometry::face_areas(&mesh);
        std::fs::create_dir_all(dir)?;
        npy::write_f64(&dir.join("face_areas.npy"), &[areas.len(), 1], &areas)?;
        let idx = [3.0, 17.0, 40.0];
        npy::write_i64(&dir.join("sample_80.idx.npy"), &[3], &[3, 17, 40])?;
        let picked: Vec<f64> = idx.iter().map(|&i| areas[i as usize] * 2.0).collect();
        npy::write_f64(&dir.join("doubled.npy"), &[3, 1], &picked)?;
        let doubled: Vec<f64> = areas.iter().map(|a| 2.0 * a).collect();
        let st = compare::stats(&doubled[..]);
        let json = serde_json::json!({"area": "t", "mesh": "m", "quantities": {
            "face_areas": {"kind": "per_element", "n": 80, "width": 1, "form": "full", "file": "face_areas.npy",
                           "stats": {"sum": 0.0, "min": 0.0, "max": 0.0, "mean": 0.0, "l2": 0.0}},
            "doubled": {"kind": "per_element", "n": 80, "width": 1, "form": "sampled", "file": "doubled.npy",
                        "index_file": "sample_80.idx.npy",
                        "stats": {"sum": st.sum, "min": st.min, "max": st.max, "mean": st.mean, "l2": st.l2}},
            "n_faces": {"kind": "count", "value": 80},
            "n_edges": {"kind": "count", "value": 121},
            "loader_faces": {"kind": "count", "value": null},
            "never_compared": {"kind": "scalar", "value": 1.0},
        }});
        std::fs::write(dir.join("t.json"), json.to_string())?;
        Ok(MeshCase { name: "m".into(), mesh, file: None, refs: MeshRefs::load(dir)? })
    }

    #[test]
    fn ctx_compares_full_sampled_counts_and_lists_the_rest() -> Result<()> {
        let dir = std::env::temp_dir().join(format!("xtask-ctx-{}", std::process::id()));
        let c = case(&dir)?;
        let areas = meridian_mesh_core::geometry::face_areas(&c.mesh);
        let doubled: Vec<f64> = areas.iter().map(|a| 2.0 * a).collect();
        let mut ctx = Ctx::default();
        ctx.compare_per_element("face_areas", &c, &areas[..], Tol::rel(1e-12));
        ctx.compare_per_element("doubled", &c, &doubled[..], Tol::rel(1e-12));
        ctx.compare_per_element("face_areas", &c, &doubled[..], Tol::rel(1e-12));
        ctx.compare_count("n_faces", &c, 80);
        ctx.compare_count("n_edges", &c, 120);
        ctx.compare_count("loader_faces", &c, 80);
        ctx.compare_scalar("volume", &c, 1.0, Tol::rel(1e-12));
        ctx.unchecked(&c);
        let status: Vec<(&str, Status)> =
            ctx.rows().iter().map(|r| (r.quantity.as_str(), r.status)).collect();
        assert_eq!(
            status,
            vec![
                ("face_areas", Status::Pass),
                ("doubled", Status::Pass),
                ("face_areas", Status::Fail),
                ("n_faces", Status::Pass),
                ("n_edges", Status::Fail),
                ("loader_faces", Status::NoPeer),
                ("volume", Status::Missing),
                ("never_compared", Status::Unchecked),
            ]
        );
        assert_eq!(ctx.rows()[1].form, "sampled");
        std::fs::remove_dir_all(&dir)?;
        Ok(())
    }
}
