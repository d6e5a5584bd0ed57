//! The comparison maths: error of our values against a reference, full or sampled.
//!
//! Errors are reported as the maximum absolute difference and a relative error scaled by the
//! reference's magnitude (its largest absolute value, or its Frobenius norm for matrices), so a
//! quantity that is near zero somewhere does not blow the relative error up.

use std::collections::HashMap;

use meridian_mesh_core::nalgebra::{Point3, Vector3};

use super::reference::Stats;

/// Our values of a per-element quantity: `n()` rows of `width()` numbers.
pub trait PerElement {
    /// Number of elements.
    fn n(&self) -> usize;
    /// Values per element.
    fn width(&self) -> usize;
    /// Value `k` of element `i`.
    fn get(&self, i: usize, k: usize) -> f64;
}

/// Row-major values, `.1` per element.
pub struct Rows<'a>(pub &'a [f64], pub usize);

impl PerElement for Rows<'_> {
    fn n(&self) -> usize {
        self.0.len() / self.1.max(1)
    }
    fn width(&self) -> usize {
        self.1
    }
    fn get(&self, i: usize, k: usize) -> f64 {
        self.0[i * self.1 + k]
    }
}

impl PerElement for [f64] {
    fn n(&self) -> usize {
        self.len()
    }
    fn width(&self) -> usize {
        1
    }
    fn get(&self, i: usize, _: usize) -> f64 {
        self[i]
    }
}

impl<const W: usize> PerElement for [[f64; W]] {
    fn n(&self) -> usize {
        self.len()
    }
    fn width(&self) -> usize {
        W
    }
    fn get(&self, i: usize, k: usize) -> f64 {
        self[i][k]
    }
}

impl PerElement for [Vector3<f64>] {
    fn n(&self) -> usize {
        self.len()
    }
    fn width(&self) -> usize {
        3
    }
    fn get(&self, i: usize, k: usize) -> f64 {
        self[i][k]
    }
}

impl PerElement for [Point3<f64>] {
    fn n(&self) -> usize {
        self.len()
    }
    fn width(&self) -> usize {
        3
    }
    fn get(&self, i: usize, k: usize) -> f64 {
        self[i][k]
    }
}

/// Acceptance bound: passes when the absolute error is within `abs` or the relative error
/// within `rel`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tol {
    /// Absolute bound.
    pub abs: f64,
    /// Relative bound.
    pub rel: f64,
}

impl Tol {
    /// A relative bound only.
    pub const fn rel(rel: f64) -> Self {
        Self { abs: 0.0, rel }
    }
    /// An absolute bound only.
    pub const fn abs(abs: f64) -> Self {
        Self { abs, rel: 0.0 }
    }
    /// Exact agreement (counts).
    pub const fn exact() -> Self {
        Self { abs: 0.0, rel: 0.0 }
    }
    /// Whether an outcome is within the bound.
    pub fn accepts(&self, o: &Outcome) -> bool {
        o.note.is_none() && (o.max_abs <= self.abs || o.rel <= self.rel)
    }
}

impl std::fmt::Display for Tol {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (self.abs > 0.0, self.rel > 0.0) {
            (false, false) => write!(f, "exact"),
            (false, true) => write!(f, "rel {:.0e}", self.rel),
            (true, false) => write!(f, "abs {:.0e}", self.abs),
            (true, true) => write!(f, "abs {:.0e}|rel {:.0e}", self.abs, self.rel),
        }
    }
}

/// Result of one comparison.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outcome {
    /// Values compared.
    pub n: usize,
    /// Largest absolute difference.
    pub max_abs: f64,
    /// Relative error (see the module docs).
    pub rel: f64,
    /// A structural mismatch (shape, count of non-finite values), which always fails.
    pub note: Option<String>,
}

impl Outcome {
    fn mismatch(note: String) -> Self {
        Self { n: 0, max_abs: f64::INFINITY, rel: f64::INFINITY, note: Some(note) }
    }
}

/// Difference of two values; equal non-finite values (both NaN, same infinity) agree.
fn diff(a: f64, b: f64) -> f64 {
    if a.is_finite() && b.is_finite() {
        (a - b).abs()
    } else if (a.is_nan() && b.is_nan()) || a == b {
        0.0
    } else {
        f64::INFINITY
    }
}

fn ratio(err: f64, scale: f64) -> f64 {
    if err == 0.0 {
        0.0
    } else if scale > 0.0 {
        err / scale
    } else {
        f64::INFINITY
    }
}

/// Our rows `rows` (all when `None`) against reference rows in C order.
pub fn per_element(
    ours: &(impl PerElement + ?Sized),
    n: usize,
    width: usize,
    rows: Option<&[usize]>,
    reference: &[f64],
) -> Outcome {
    if ours.n() != n || ours.width() != width {
        return Outcome::mismatch(format!(
            "ours {}×{}, reference {n}×{width}",
            ours.n(),
            ours.width()
        ));
    }
    let count = rows.map_or(n, <[usize]>::len);
    if reference.len() != count * width {
        return Outcome::mismatch(format!(
            "reference holds {} values, expected {}",
            reference.len(),
            count * width
        ));
    }
    let mut max_abs = 0.0f64;
    let mut scale = 0.0f64;
    for j in 0..count {
        let i = rows.map_or(j, |r| r[j]);
        if i >= n {
            return Outcome::mismatch(format!("sample index {i} out of range {n}"));
        }
        for k in 0..width {
            let r = reference[j * width + k];
            max_abs = max_abs.max(diff(ours.get(i, k), r));
            if r.is_finite() {
                scale = scale.max(r.abs());
            }
        }
    }
    Outcome { n: count * width, max_abs, rel: ratio(max_abs, scale), note: None }
}

/// Our series against a reference series of the same length, with a pointwise relative error
/// `max_i |a_i − r_i| / |r_i|` (for series whose every value matters on its own scale, such as a
/// loss per epoch).
pub fn pointwise(ours: &[f64], reference: &[f64]) -> Outcome {
    if ours.len() != reference.len() {
        return Outcome::mismatch(format!(
            "ours {} values, reference {}",
            ours.len(),
            reference.len()
        ));
    }
    let (mut max_abs, mut rel) = (0.0f64, 0.0f64);
    for (&a, &r) in ours.iter().zip(reference) {
        let e = diff(a, r);
        max_abs = max_abs.max(e);
        rel = rel.max(ratio(e, r.abs()));
    }
    Outcome { n: ours.len(), max_abs, rel, note: None }
}

/// Statistics of our values, as the reference script computes them (finite values only).
pub fn stats(ours: &(impl PerElement + ?Sized)) -> Stats {
    let (mut s, mut min, mut max, mut sq, mut cnt, mut bad) =
        (0.0, f64::INFINITY, f64::NEG_INFINITY, 0.0, 0usize, 0);
    for i in 0..ours.n() {
        for k in 0..ours.width() {
            let v = ours.get(i, k);
            if v.is_finite() {
                s += v;
                sq += v * v;
                min = min.min(v);
                max = max.max(v);
                cnt += 1;
            } else {
                bad += 1;
            }
        }
    }
    if cnt == 0 {
        return Stats { nonfinite: bad, ..Stats::default() };
    }
    Stats { sum: s, min, max, mean: s / cnt as f64, l2: sq.sqrt(), nonfinite: bad }
}

/// Our statistics against the reference's: the sum is scaled by `n·max|x|`, the L2 norm by
/// itself, the others by `max|x|`.
pub fn compare_stats(ours: &Stats, reference: &Stats, n_values: usize) -> Outcome {
    if ours.nonfinite != reference.nonfinite {
        return Outcome::mismatch(format!(
            "{} non-finite values, reference {}",
            ours.nonfinite, reference.nonfinite
        ));
    }
    let m = reference.min.abs().max(reference.max.abs());
    let parts = [
        ((ours.sum - reference.sum).abs(), m * n_values as f64),
        ((ours.mean - reference.mean).abs(), m),
        ((ours.min - reference.min).abs(), m),
        ((ours.max - reference.max).abs(), m),
        ((ours.l2 - reference.l2).abs(), reference.l2),
    ];
    let max_abs = parts.iter().map(|p| p.0).fold(0.0, f64::max);
    let rel = parts.iter().map(|&(e, s)| ratio(e, s)).fold(0.0, f64::max);
    Outcome { n: 5, max_abs, rel, note: None }
}

/// Combines outcomes: worst errors, all values counted, first note kept.
pub fn worst(a: Outcome, b: Outcome) -> Outcome {
    Outcome {
        n: a.n + b.n,
        max_abs: a.max_abs.max(b.max_abs),
        rel: a.rel.max(b.rel),
        note: a.note.or(b.note),
    }
}

/// Scalar against scalar, relative to the reference's magnitude.
pub fn scalar(ours: f64, reference: f64) -> Outcome {
    let e = diff(ours, reference);
    Outcome { n: 1, max_abs: e, rel: ratio(e, reference.abs()), note: None }
}

/// Sparse matrix given as triplets (duplicates summed) against reference triplets: relative
/// Frobenius error over the reference's rows (`rows`: only those rows of ours are compared), and
/// the relative error of the whole matrix's Frobenius norm.
pub fn sparse(
    ours: &[(usize, usize, f64)],
    shape: [usize; 2],
    ours_shape: [usize; 2],
    rows: Option<&[usize]>,
    frobenius: f64,
    reference: &[f64],
) -> Outcome {
    if shape != ours_shape {
        return Outcome::mismatch(format!("ours {ours_shape:?}, reference {shape:?}"));
    }
    if !reference.len().is_multiple_of(3) {
        return Outcome::mismatch("reference triplets are not n×3".to_owned());
    }
    let keep: Option<std::collections::HashSet<usize>> = rows.map(|r| r.iter().copied().collect());
    let mut all: HashMap<(usize, usize), f64> = HashMap::new();
    for &(r, c, v) in ours {
        *all.entry((r, c)).or_default() += v;
    }
    let our_frob = all.values().map(|v| v * v).sum::<f64>().sqrt();
    let mut kept: HashMap<(usize, usize), f64> =
        all.into_iter().filter(|((r, _), _)| keep.as_ref().is_none_or(|k| k.contains(r))).collect();
    let (mut ref_frob2, mut diff2, mut max_abs) = (0.0, 0.0, 0.0f64);
    for t in reference.chunks_exact(3) {
        let ours_v = kept.remove(&(t[0] as usize, t[1] as usize)).unwrap_or(0.0);
        let d = diff(ours_v, t[2]);
        max_abs = max_abs.max(d);
        diff2 += d * d;
        ref_frob2 += t[2] * t[2];
    }
    // What is left of ours has no reference entry: a difference against an implicit zero.
    for v in kept.values() {
        max_abs = max_abs.max(v.abs());
        diff2 += v * v;
    }
    let rel_rows = ratio(diff2.sqrt(), f64::sqrt(ref_frob2));
    let rel_norm = ratio((our_frob - frobenius).abs(), frobenius);
    Outcome { n: reference.len() / 3, max_abs, rel: rel_rows.max(rel_norm), note: None }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_per_element_scales_by_the_largest_reference_value() {
        let ours = [1.0, 2.0, 4.0 + 4e-12];
        let o = per_element(&ours[..], 3, 1, None, &[1.0, 2.0, 4.0]);
        assert!((o.max_abs - 4e-12).abs() < 1e-15);
        assert!((o.rel - 1e-12).abs() < 1e-15);
        assert!(Tol::rel(2e-12).accepts(&o));
        assert!(!Tol::rel(1e-13).accepts(&o));
    }

    #[test]
    fn sampled_rows_are_looked_up_by_index() {
        let ours = [[0.0, 1.0], [2.0, 3.0], [4.0, 5.0]];
        let o = per_element(&ours[..], 3, 2, Some(&[0, 2]), &[0.0, 1.0, 4.0, 5.0]);
        assert_eq!((o.n, o.max_abs, o.note), (4, 0.0, None));
        let bad = per_element(&ours[..], 3, 2, Some(&[0, 1]), &[0.0, 1.0, 4.0, 5.0]);
        assert_eq!(bad.max_abs, 2.0);
    }

    #[test]
    fn a_series_is_relative_value_by_value() {
        // 1e-3 off on the small value is 1e-2 of it, although 1e-4 of the series' largest.
        let o = pointwise(&[10.0, 0.101], &[10.0, 0.1]);
        assert!((o.rel - 1e-2).abs() < 1e-12 && (o.max_abs - 1e-3).abs() < 1e-12);
        assert!(pointwise(&[1.0], &[1.0, 2.0]).note.is_some());
    }

    #[test]
    fn shape_mismatch_fails_whatever_the_tolerance() {
        let o = per_element(&[1.0, 2.0][..], 3, 1, None, &[1.0, 2.0, 3.0]);
        assert!(o.note.is_some());
        assert!(!Tol::abs(1e9).accepts(&o));
    }

    #[test]
    fn matching_nans_agree_and_a_lone_nan_fails() {
        let o = per_element(&[f64::NAN, 1.0][..], 2, 1, None, &[f64::NAN, 1.0]);
        assert_eq!(o.max_abs, 0.0);
        let o = per_element(&[0.0, 1.0][..], 2, 1, None, &[f64::NAN, 1.0]);
        assert!(o.max_abs.is_infinite());
    }

    #[test]
    fn stats_match_numpy_definitions() {
        let v = [[3.0, -4.0], [0.0, f64::NAN]];
        let s = stats(&v[..]);
        assert_eq!(
            (s.sum, s.min, s.max, s.mean, s.l2, s.nonfinite),
            (-1.0, -4.0, 3.0, -1.0 / 3.0, 5.0, 1)
        );
        assert_eq!(compare_stats(&s, &s, 4).rel, 0.0);
        let other = Stats { l2: 5.0 * (1.0 + 1e-9), ..s };
        assert!((compare_stats(&other, &s, 4).rel - 1e-9).abs() < 1e-15);
    }

    #[test]
    fn sparse_frobenius_error_counts_entries_missing_on_either_side() {
        let reference = [0.0, 0.0, 2.0, 0.0, 1.0, -1.0, 1.0, 1.0, 3.0];
        let frob = (4.0f64 + 1.0 + 9.0).sqrt();
        let same = [(0, 0, 1.0), (0, 0, 1.0), (0, 1, -1.0), (1, 1, 3.0)];
        let o = sparse(&same, [2, 2], [2, 2], None, frob, &reference);
        assert_eq!((o.max_abs, o.rel), (0.0, 0.0));
        let extra = [(0, 0, 2.0), (0, 1, -1.0), (1, 1, 3.0), (1, 0, 0.5)];
        let o = sparse(&extra, [2, 2], [2, 2], None, frob, &reference);
        assert_eq!(o.max_abs, 0.5);
        assert!(o.rel > 0.1);
        // Sampled: only row 1 of ours is compared (row 0 differs but is not sampled); the total
        // norm still catches a difference anywhere.
        let row1 = [1.0, 1.0, 3.0];
        let ours = [(0, 0, 2.0), (0, 1, -1.0), (1, 1, 3.0)];
        let o = sparse(&ours, [2, 2], [2, 2], Some(&[1]), frob, &row1);
        assert_eq!(o.rel, 0.0);
        assert!(sparse(&ours, [2, 3], [2, 2], None, frob, &row1).note.is_some());
    }

    #[test]
    fn tolerance_display_is_compact() {
        assert_eq!(Tol::rel(1e-12).to_string(), "rel 1e-12");
        assert_eq!(Tol::exact().to_string(), "exact");
        assert_eq!(Tol { abs: 1e-9, rel: 1e-6 }.to_string(), "abs 1e-9|rel 1e-6");
    }
}
