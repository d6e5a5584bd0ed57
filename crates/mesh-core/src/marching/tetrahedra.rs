//! One cube of marching tetrahedra: six tetrahedra around the diagonal from corner 0 to corner 7.
//!
//! Tetrahedron `(0, e_a, e_a + e_b, 7)` for every permutation `(a, b, c)` of the axes (the
//! Freudenthal split): every edge joins a corner to a superset corner, so it is a grid edge of
//! direction `hi ^ lo`, and the split of each cube face is the same seen from both cubes. Odd
//! permutations swap the last two vertices so every tetrahedron is positively oriented; then the
//! face opposite vertex `i`, listed in [`OPPOSITE`], has its normal pointing away from `i`, and
//! a triangle around a lone negative vertex is that face with each corner `j` moved to the
//! crossing on edge `ij`.

use super::extract::Cell;

/// Face opposite each vertex of a positively oriented tetrahedron, with outward orientation.
const OPPOSITE: [[usize; 3]; 4] = [[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]];

/// The six tetrahedra as corner bit patterns, positively oriented.
const TETS: [[u8; 4]; 6] = [
    [0, 1, 3, 7], // x, y, z (even)
    [0, 2, 6, 7], // y, z, x (even)
    [0, 4, 5, 7], // z, x, y (even)
    [0, 1, 7, 5], // x, z, y (odd: last two swapped)
    [0, 2, 7, 3], // y, x, z (odd)
    [0, 4, 7, 6], // z, y, x (odd)
];

pub(crate) fn polygonise(cell: &Cell<'_>, tris: &mut Vec<[u32; 3]>) {
    for tet in &TETS {
        let neg = tet.map(|c| cell.rel[c as usize] < 0.0);
        let n_neg = neg.iter().filter(|&&b| b).count();
        let v = |i: usize, j: usize| {
            let (a, b) = (tet[i], tet[j]);
            if a & b == a { cell.vertex(a, b) } else { cell.vertex(b, a) }
        };
        match n_neg {
            1 | 3 => {
                // The lone vertex: negative when one is negative, positive when three are.
                let lone = (0..4).find(|&i| neg[i] == (n_neg == 1)).unwrap_or(0);
                let [x, y, z] = OPPOSITE[lone];
                if n_neg == 1 {
                    tris.push([v(lone, x), v(lone, y), v(lone, z)]);
                } else {
                    tris.push([v(lone, x), v(lone, z), v(lone, y)]);
                }
            }
            2 => {
                let a = (0..4).find(|&i| neg[i]).unwrap_or(0);
                let opp = OPPOSITE[a];
                let r = (0..3).find(|&k| neg[opp[k]]).unwrap_or(0);
                let (b, x, y) = (opp[r], opp[(r + 1) % 3], opp[(r + 2) % 3]);
                let q = [v(a, x), v(a, y), v(b, y), v(b, x)];
                tris.push([q[0], q[1], q[2]]);
                tris.push([q[0], q[2], q[3]]);
            }
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::marching::extract::offset;

    #[test]
    fn tetrahedra_are_positive_and_fill_the_cube() {
        let mut vol = 0.0;
        for t in &TETS {
            let p = t.map(|c| offset(c).map(|x| x as f64));
            let d = |k: usize| {
                nalgebra::Vector3::new(p[k][0] - p[0][0], p[k][1] - p[0][1], p[k][2] - p[0][2])
            };
            let det = d(1).dot(&d(2).cross(&d(3)));
            assert!(det > 0.0);
            vol += det / 6.0;
            for i in 0..4 {
                for j in i + 1..4 {
                    assert!(t[i] & t[j] == t[i] || t[i] & t[j] == t[j], "edge is not a grid edge");
                }
            }
        }
        assert!((vol - 1.0).abs() < 1e-15);
    }
}
