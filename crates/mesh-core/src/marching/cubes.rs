//! One cube of marching cubes: face segments, loops, triangles.
//!
//! Each cube face lists its corners counter-clockwise seen from outside the cube. Walking that
//! boundary, a crossing from a positive corner (value ≥ iso) to a negative one starts a segment and
//! a crossing from negative to positive ends one: this orientation puts the positive side on the
//! left seen from outside, so the chained loops run counter-clockwise around the normal that
//! points to the positive side, and fan triangles inherit it.

use nalgebra::Point3;

use super::extract::{EXTRA, crossing};

/// What the polygoniser needs of a cube: corner values relative to the iso-value, corner
/// positions and the shared vertex of a crossed cube edge. The dense slabs and the sparse cell
/// lists provide it in their own way.
pub(crate) trait CellView {
    /// Value minus iso at corner `c` (corner bits x = 1, y = 2, z = 4).
    fn rel(&self, c: u8) -> f64;
    /// Position of corner `c`.
    fn position(&self, c: u8) -> Point3<f64>;
    /// Global vertex of the edge from corner `lo` to corner `hi` (`lo`'s bits a subset of `hi`'s).
    fn vertex(&self, lo: u8, hi: u8) -> u32;
}

/// Corners of the six faces, counter-clockwise seen from outside (corner bits x = 1, y = 2, z = 4).
const FACES: [[u8; 4]; 6] = [
    [0, 2, 3, 1], // z = 0
    [4, 5, 7, 6], // z = 1
    [0, 1, 5, 4], // y = 0
    [2, 6, 7, 3], // y = 1
    [0, 4, 6, 2], // x = 0
    [1, 3, 7, 5], // x = 1
];

/// Local number (0..12) of the cube edge between two corners that differ in one bit.
#[inline]
fn edge_id(a: u8, b: u8) -> usize {
    let (lo, hi) = (a.min(b), a.max(b));
    let axis = (hi ^ lo).trailing_zeros() as usize;
    // The four edges along an axis are told apart by the lower corner's other two bits.
    let rest = match axis {
        0 => lo >> 1,
        1 => (lo & 1) | ((lo >> 2) << 1),
        _ => lo & 3,
    } as usize;
    axis * 4 + rest
}

pub(crate) fn polygonise(
    cell: &impl CellView,
    tris: &mut Vec<[u32; 3]>,
    extra: &mut Vec<Point3<f64>>,
) {
    // next[e] = (edge the segment starting at e ends at, face of the segment).
    let mut next = [(u8::MAX, 0u8); 12];
    let mut ends = [(0u8, 0u8); 12];
    let pos = |c: u8| cell.rel(c) >= 0.0;
    for (f, face) in FACES.iter().enumerate() {
        let s = face.map(pos);
        let crossings = (0..4).filter(|&k| s[k] != s[(k + 1) % 4]).count();
        let e = |k: usize| edge_id(face[k % 4], face[(k + 1) % 4]);
        let mut link = |from: usize, to: usize, lo: (u8, u8)| {
            next[from] = (to as u8, f as u8);
            ends[from] = lo;
        };
        match crossings {
            2 => {
                let start = (0..4).find(|&k| s[k] && !s[(k + 1) % 4]).unwrap_or(0);
                let end = (0..4).find(|&k| !s[k] && s[(k + 1) % 4]).unwrap_or(0);
                link(e(start), e(end), (face[start], face[(start + 1) % 4]));
            }
            4 => {
                // Asymptotic decider: the bilinear saddle value has the sign of
                // f_p1·f_p2 − f_n1·f_n2 (its denominator is positive), a symmetric expression of
                // the face values, so both cubes sharing the face decide alike.
                let v = face.map(|c| cell.rel(c));
                let (pp, nn) =
                    if s[0] { (v[0] * v[2], v[1] * v[3]) } else { (v[1] * v[3], v[0] * v[2]) };
                let join_positive = pp >= nn;
                for k in 0..4 {
                    let prev = (k + 3) % 4;
                    if join_positive && !s[k] {
                        // Cut off negative corner k: from edge k−1 (+→−) to edge k (−→+).
                        link(e(prev), e(k), (face[prev], face[k]));
                    } else if !join_positive && s[k] {
                        // Cut off positive corner k: from edge k (+→−) to edge k−1 (−→+).
                        link(e(k), e(prev), (face[k], face[(k + 1) % 4]));
                    }
                }
            }
            _ => {}
        }
    }
    let mut seen = [false; 12];
    // A loop has at most 12 vertices (one per cube edge): fixed arrays, no allocation per cell.
    let mut ends_of = [(0u8, 0u8); 12];
    let mut verts = [0u32; 12];
    for start in 0..12 {
        if next[start].0 == u8::MAX || seen[start] {
            continue;
        }
        let mut len = 0;
        let mut faces_used = 0u8;
        let mut twice = false;
        let mut e = start;
        while !seen[e] && next[e].0 != u8::MAX {
            seen[e] = true;
            let (a, b) = ends[e];
            ends_of[len] = (a, b);
            verts[len] = cell.vertex(a.min(b), a.max(b));
            len += 1;
            let (to, f) = next[e];
            twice |= faces_used & (1 << f) != 0;
            faces_used |= 1 << f;
            e = to as usize;
        }
        if len < 3 {
            continue;
        }
        if !twice {
            for i in 1..len - 1 {
                tris.push([verts[0], verts[i], verts[i + 1]]);
            }
        } else {
            // A loop that visits a face twice: a fan diagonal between that face's crossings could
            // coincide with one of the neighbouring cube's, so fan around a new centre instead.
            let mut c = nalgebra::Vector3::zeros();
            for &(a, b) in &ends_of[..len] {
                let (pa, pb) = (cell.position(a), cell.position(b));
                c += crossing(&pa, &pb, cell.rel(a), cell.rel(b)).coords;
            }
            let centre = EXTRA | extra.len() as u32;
            extra.push(Point3::from(c / len as f64));
            for i in 0..len {
                tris.push([centre, verts[i], verts[(i + 1) % len]]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edge_ids_are_a_bijection() {
        let mut seen = [false; 12];
        for a in 0..8u8 {
            for bit in [1u8, 2, 4] {
                if a & bit == 0 {
                    let id = edge_id(a, a | bit);
                    assert!(!seen[id]);
                    seen[id] = true;
                }
            }
        }
        assert!(seen.iter().all(|&s| s));
    }
}
