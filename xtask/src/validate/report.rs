//! The validation table.

use std::fmt::Write as _;

use super::Tol;

/// Outcome of one row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Within tolerance.
    Pass,
    /// Outside tolerance or structurally different.
    Fail,
    /// Our side could not compute it.
    Error,
    /// The dev mesh is not on disk (not a pass).
    Absent,
    /// No reference dump for a quantity we compute, or for a mesh on disk.
    Missing,
    /// The reference peer had no answer (e.g. trimesh cannot read the file).
    NoPeer,
    /// A reference that no area compares yet.
    Unchecked,
}

impl Status {
    /// Whether this row makes the run fail.
    pub fn fails(self) -> bool {
        matches!(self, Self::Fail | Self::Error | Self::Missing)
    }

    fn label(self) -> &'static str {
        match self {
            Self::Pass => "PASS",
            Self::Fail => "FAIL",
            Self::Error => "ERROR",
            Self::Absent => "ABSENT",
            Self::Missing => "MISSING",
            Self::NoPeer => "NO-PEER",
            Self::Unchecked => "UNCHECKED",
        }
    }
}

/// One line of the table.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Mesh name.
    pub mesh: String,
    /// Quantity name.
    pub quantity: String,
    /// `full`, `sampled`, `scalar`, `count`, `array`.
    pub form: String,
    /// Outcome.
    pub status: Status,
    /// Values compared.
    pub n: Option<usize>,
    /// Largest absolute error.
    pub max_abs: Option<f64>,
    /// Relative error.
    pub rel: Option<f64>,
    /// Tolerance applied.
    pub tol: Option<Tol>,
    /// Why, for rows that are not plain passes.
    pub note: String,
}

impl Row {
    /// A row without numbers.
    pub fn bare(mesh: &str, quantity: &str, status: Status, note: &str) -> Self {
        Self {
            mesh: mesh.to_owned(),
            quantity: quantity.to_owned(),
            form: String::new(),
            status,
            n: None,
            max_abs: None,
            rel: None,
            tol: None,
            note: note.to_owned(),
        }
    }
}

fn num(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_owned(), |v| if v == 0.0 { "0".to_owned() } else { format!("{v:.2e}") })
}

/// Renders the table (all rows, or only those that are not PASS) and a summary line.
pub fn render(rows: &[Row], problems_only: bool) -> String {
    let header = ["mesh", "quantity", "form", "n", "max abs", "rel", "tol", "status"];
    let cells: Vec<[String; 8]> = rows
        .iter()
        .filter(|r| !problems_only || r.status != Status::Pass)
        .map(|r| {
            [
                r.mesh.clone(),
                r.quantity.clone(),
                r.form.clone(),
                r.n.map_or_else(|| "-".to_owned(), |n| n.to_string()),
                num(r.max_abs),
                num(r.rel),
                r.tol.map_or_else(|| "-".to_owned(), |t| t.to_string()),
                if r.note.is_empty() {
                    r.status.label().to_owned()
                } else {
                    format!("{}  {}", r.status.label(), r.note)
                },
            ]
        })
        .collect();
    let mut width = header.map(str::len);
    for c in &cells {
        for (w, s) in width.iter_mut().zip(c.iter()).take(7) {
            *w = (*w).max(s.chars().count());
        }
    }
    let mut out = String::new();
    let line = |out: &mut String, c: &[&str]| {
        let mut s = String::new();
        for (k, cell) in c.iter().enumerate() {
            if k < 7 {
                let _ = write!(s, "{cell:<w$}  ", w = width[k]);
            } else {
                s.push_str(cell);
            }
        }
        out.push_str(s.trim_end());
        out.push('\n');
    };
    line(&mut out, &header);
    for c in &cells {
        line(&mut out, &c.iter().map(String::as_str).collect::<Vec<_>>());
    }
    let count = |s: Status| rows.iter().filter(|r| r.status == s).count();
    let all = [
        Status::Pass,
        Status::Fail,
        Status::Error,
        Status::Missing,
        Status::Absent,
        Status::NoPeer,
        Status::Unchecked,
    ];
    let summary: Vec<String> = all
        .iter()
        .filter(|s| count(**s) > 0)
        .map(|s| format!("{} {}", count(*s), s.label()))
        .collect();
    let verdict = if rows.iter().any(|r| r.status.fails()) { "FAILED" } else { "ok" };
    let _ = writeln!(out, "\nvalidate: {verdict}: {}", summary.join(", "));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows() -> Vec<Row> {
        let num = |q: &str, form: &str, status, n, e: f64, rel, tol| Row {
            mesh: "icosphere3".into(),
            quantity: q.into(),
            form: form.into(),
            status,
            n: Some(n),
            max_abs: Some(e),
            rel: Some(rel),
            tol: Some(tol),
            note: String::new(),
        };
        vec![
            num("face_areas", "full", Status::Pass, 1280, 1.1e-17, 2.3e-15, Tol::rel(1e-12)),
            num("n_edges", "count", Status::Pass, 1, 0.0, 0.0, Tol::exact()),
            num("vertex_normals_angle", "sampled", Status::Fail, 6005, 3e-4, 3e-4, Tol::rel(1e-10)),
            Row::bare("spot", "(mesh)", Status::Absent, "/data/spot.obj not on disk"),
            Row::bare("cow", "volume", Status::Missing, "no reference dump"),
        ]
    }

    #[test]
    fn table_layout() {
        insta::assert_snapshot!(render(&rows(), false));
    }

    #[test]
    fn problems_only_hides_passes_but_counts_them() {
        let out = render(&rows(), true);
        assert!(!out.contains("face_areas"));
        assert!(out.contains("validate: FAILED: 2 PASS, 1 FAIL, 1 MISSING, 1 ABSENT"));
    }

    #[test]
    fn absent_and_unchecked_do_not_fail_but_missing_does() {
        assert!(!Status::Absent.fails() && !Status::Unchecked.fails() && !Status::NoPeer.fails());
        assert!(Status::Missing.fails() && Status::Error.fails() && Status::Fail.fails());
    }
}
