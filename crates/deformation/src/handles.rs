//! Handle vertices: checking them, reading them from a file, and what happens to the parts of a
//! mesh no handle reaches.

use meridian_mesh_core::io::escape;
use std::collections::HashMap;

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::nalgebra::Point3;

use crate::error::{DeformError, Result};

/// What happens to a connected component of the mesh that holds no handle vertex.
///
/// Nothing pulls on such a component, so its positions are not determined by the energies
/// (a singular system). Rather than a NaN-filled solve, it either stays where it is (its
/// vertices are fixed at their rest positions, zero displacement) or is refused.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Unhandled {
    /// Fix the component at its rest positions (the default). Unreferenced vertices stay too.
    #[default]
    Stay,
    /// Fail with [`DeformError::UnhandledComponent`] naming the component's lowest vertex.
    Error,
}

/// The fixed rows of a deformation problem: the handles, then every vertex that stays.
#[derive(Clone, Debug)]
pub(crate) struct FixedSet {
    /// Handle vertices first (in the caller's order), then the staying vertices (increasing).
    pub known: Vec<u32>,
    /// Number of handles at the front of `known`.
    pub n_handles: usize,
}

impl FixedSet {
    /// Checks `handles` (non-empty, in range, distinct) and adds the vertices of components
    /// without a handle according to `unhandled`.
    pub fn new(mesh: &TriMesh, handles: &[u32], unhandled: Unhandled) -> Result<Self> {
        let n = mesh.n_vertices();
        if handles.is_empty() {
            return Err(DeformError::NoHandles);
        }
        let mut seen: Vec<Option<usize>> = vec![None; n];
        for (i, &h) in handles.iter().enumerate() {
            let Some(slot) = seen.get_mut(h as usize) else {
                return Err(DeformError::HandleOutOfRange {
                    index: i,
                    vertex: u64::from(h),
                    n_vertices: n,
                });
            };
            if let Some(first) = *slot {
                return Err(DeformError::DuplicateHandle { vertex: h, first, second: i });
            }
            *slot = Some(i);
        }
        let comp = mesh.topology().components();
        let labels = comp.vertex_component();
        let mut handled = vec![false; comp.len()];
        for &h in handles {
            if let Some(c) = labels[h as usize] {
                handled[c as usize] = true;
            }
        }
        let mut known = handles.to_vec();
        let mut first_bad: Option<(u32, usize)> = None;
        for (v, label) in labels.iter().enumerate() {
            if seen[v].is_some() {
                continue;
            }
            let stays = match label {
                None => true,
                Some(c) => !handled[*c as usize],
            };
            if !stays {
                continue;
            }
            if let (Unhandled::Error, Some(c)) = (unhandled, label) {
                if first_bad.is_none() {
                    let size = labels.iter().filter(|l| **l == Some(*c)).count();
                    first_bad = Some((v as u32, size));
                }
                continue;
            }
            known.push(v as u32);
        }
        if let Some((vertex, n_vertices)) = first_bad {
            return Err(DeformError::UnhandledComponent { vertex, n_vertices });
        }
        Ok(Self { known, n_handles: handles.len() })
    }

    /// The fixed values (`|known| × 3`): the handle targets, then the rest positions of the
    /// staying vertices, or the displacements (targets minus rest, then zero) when
    /// `displacement`.
    pub fn values(
        &self,
        rest: &[Point3<f64>],
        targets: &[Point3<f64>],
        displacement: bool,
    ) -> Result<faer::Mat<f64>> {
        if targets.len() != self.n_handles {
            return Err(DeformError::TargetCount { expected: self.n_handles, got: targets.len() });
        }
        for (i, t) in targets.iter().enumerate() {
            if !t.iter().all(|x| x.is_finite()) {
                return Err(DeformError::NonFiniteTarget { index: i, vertex: self.known[i] });
            }
        }
        Ok(faer::Mat::from_fn(self.known.len(), 3, |r, c| {
            let v = self.known[r] as usize;
            match (r < self.n_handles, displacement) {
                (true, false) => targets[r][c],
                (true, true) => targets[r][c] - rest[v][c],
                (false, false) => rest[v][c],
                (false, true) => 0.0,
            }
        }))
    }
}

/// The rest positions plus the displacements `d` (`n × 3`), refused if any is non-finite.
pub(crate) fn displaced(
    rest: &[Point3<f64>],
    d: faer::MatRef<'_, f64>,
) -> Result<Vec<Point3<f64>>> {
    let out: Vec<Point3<f64>> = rest
        .iter()
        .enumerate()
        .map(|(v, p)| Point3::new(p.x + d[(v, 0)], p.y + d[(v, 1)], p.z + d[(v, 2)]))
        .collect();
    if !out.iter().all(|p| p.iter().all(|x| x.is_finite())) {
        return Err(DeformError::NonFinite { what: "a deformed position", iteration: 0 });
    }
    Ok(out)
}

/// Splits `(vertex, target)` pairs into distinct vertices and their targets, in first-seen
/// order. A vertex repeated with the same target is kept once; with another target it is an
/// error, as is a non-finite target.
///
/// ```
/// use meridian_deformation::handles::split_handles;
/// use meridian_mesh_core::nalgebra::Point3;
/// let p = Point3::new(1.0, 2.0, 3.0);
/// let (v, t) = split_handles(&[(4, p), (0, p), (4, p)])?;
/// assert_eq!(v, [4, 0]);
/// assert_eq!(t.len(), 2);
/// assert!(split_handles(&[(4, p), (4, Point3::origin())]).is_err());
/// # Ok::<(), meridian_deformation::DeformError>(())
/// ```
///
/// # Errors
/// [`DeformError::ConflictingHandle`], [`DeformError::NonFiniteTarget`].
pub fn split_handles(pairs: &[(u32, Point3<f64>)]) -> Result<(Vec<u32>, Vec<Point3<f64>>)> {
    let mut at: HashMap<u32, usize> = HashMap::with_capacity(pairs.len());
    let (mut vertices, mut targets) = (Vec::new(), Vec::new());
    for (i, &(v, t)) in pairs.iter().enumerate() {
        if !t.iter().all(|x| x.is_finite()) {
            return Err(DeformError::NonFiniteTarget { index: i, vertex: v });
        }
        match at.get(&v) {
            Some(&k) if targets[k] == t => {}
            Some(&k) => {
                let first: Point3<f64> = targets[k];
                return Err(DeformError::ConflictingHandle {
                    vertex: v,
                    first: [first.x, first.y, first.z],
                    second: [t.x, t.y, t.z],
                });
            }
            None => {
                at.insert(v, vertices.len());
                vertices.push(v);
                targets.push(t);
            }
        }
    }
    Ok((vertices, targets))
}

/// Reads a handle file: one `vertex x y z` row per handle (a vertex index and its target
/// position, separated by spaces, tabs or commas); empty lines and lines starting with `#` are
/// skipped. Indices are checked against the mesh later, by the solvers.
///
/// ```
/// let h = meridian_deformation::handles::parse_handles("# bar ends\n0 0 0 0\n7 1.5 0 0.25\n")?;
/// assert_eq!(h.len(), 2);
/// assert_eq!(h[1].0, 7);
/// assert_eq!(h[1].1.z, 0.25);
/// # Ok::<(), meridian_deformation::DeformError>(())
/// ```
///
/// # Errors
/// [`DeformError::HandleFile`] naming the line for a row that is not `vertex x y z`.
pub fn parse_handles(text: &str) -> Result<Vec<(u32, Point3<f64>)>> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let bad = |reason: String| DeformError::HandleFile { line: i + 1, reason: escape(&reason) };
        let fields: Vec<&str> =
            line.split(|c: char| c.is_whitespace() || c == ',').filter(|f| !f.is_empty()).collect();
        if fields.len() != 4 {
            return Err(bad(format!("expected `vertex x y z`, got {} fields", fields.len())));
        }
        let vertex: u32 =
            fields[0].parse().map_err(|_| bad(format!("`{}` is not a vertex index", fields[0])))?;
        let mut p = [0.0f64; 3];
        for (k, f) in fields[1..].iter().enumerate() {
            p[k] = f.parse().map_err(|_| bad(format!("`{f}` is not a number")))?;
            if !p[k].is_finite() {
                return Err(bad(format!("`{f}` is not a finite number")));
            }
        }
        out.push((vertex, Point3::new(p[0], p[1], p[2])));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use meridian_mesh_core::shapes;

    #[test]
    fn bad_handles_are_named() {
        let m = shapes::icosphere(1).unwrap();
        assert!(matches!(FixedSet::new(&m, &[], Unhandled::Stay), Err(DeformError::NoHandles)));
        assert!(matches!(
            FixedSet::new(&m, &[1, 999], Unhandled::Stay),
            Err(DeformError::HandleOutOfRange { index: 1, vertex: 999, .. })
        ));
        assert!(matches!(
            FixedSet::new(&m, &[3, 1, 3], Unhandled::Stay),
            Err(DeformError::DuplicateHandle { vertex: 3, first: 0, second: 2 })
        ));
        let f = FixedSet::new(&m, &[3, 1], Unhandled::Stay).unwrap();
        assert_eq!(f.known, [3, 1]);
        let rest = m.positions();
        let e = f.values(rest, &[Point3::origin()], false);
        assert!(matches!(e, Err(DeformError::TargetCount { expected: 2, got: 1 })));
        let e = f.values(rest, &[Point3::origin(), Point3::new(f64::NAN, 0.0, 0.0)], false);
        assert!(matches!(e, Err(DeformError::NonFiniteTarget { index: 1, vertex: 1 })));
    }

    /// Two spheres side by side, handles on the first only.
    fn two_spheres() -> TriMesh {
        let s = shapes::icosphere(1).unwrap();
        let n = s.n_vertices() as u32;
        let mut p = s.positions().to_vec();
        p.extend(
            s.positions().iter().map(|q| q + meridian_mesh_core::nalgebra::Vector3::x() * 3.0),
        );
        let mut f = s.faces().to_vec();
        f.extend(s.faces().iter().map(|t| t.map(|v| v + n)));
        TriMesh::new(p, f).unwrap()
    }

    #[test]
    fn a_component_without_handles_stays_or_is_refused() {
        let m = two_spheres();
        let n = m.n_vertices() / 2;
        let f = FixedSet::new(&m, &[0, 5], Unhandled::Stay).unwrap();
        assert_eq!(f.known.len(), 2 + n);
        assert!(f.known[2..].iter().all(|&v| v as usize >= n));
        let e = FixedSet::new(&m, &[0, 5], Unhandled::Error).unwrap_err();
        assert!(
            matches!(e, DeformError::UnhandledComponent { vertex, n_vertices } if vertex as usize == n && n_vertices == n)
        );
        assert!(e.to_string().contains("has no handle"));
    }

    #[test]
    fn handle_file_errors_name_the_line() {
        let e = parse_handles("0 1 2 3\n\n# c\n1 2 x 3\n").unwrap_err();
        assert!(matches!(e, DeformError::HandleFile { line: 4, .. }), "{e}");
        assert!(parse_handles("-1 0 0 0").is_err());
        assert!(parse_handles("1 0 0").is_err());
        assert!(parse_handles("1 0 0 inf").is_err());
        assert_eq!(parse_handles("3,1,2,3\n").unwrap()[0], (3, Point3::new(1.0, 2.0, 3.0)));
    }
}
