//! Intrinsic per-face gradients: each triangle laid flat from its edge lengths, with the
//! gradients of its three hat functions, so that the same code serves the mesh itself and its
//! intrinsic Delaunay triangulation.

use faer::ColRef;
use meridian_mesh_core::topology::VertexFaces;
use rayon::prelude::*;

/// Faces per parallel task of the per-face pass.
const FACE_CHUNK: usize = 4096;
/// Vertices per parallel task of the per-vertex gather.
const VERTEX_CHUNK: usize = 2048;
/// Below this, `gx² + gy²` may have lost bits to underflow, so the direction is normalised
/// after scaling by the larger component instead.
const NORMAL_SQUARES: f64 = 1e-280;

/// Hat-function gradients (2D, in each face's own frame) and areas, and the corners around
/// every vertex.
#[derive(Clone, Debug)]
pub(crate) struct Frames {
    grads: Vec<[[f64; 2]; 3]>,
    areas: Vec<f64>,
    /// Corners (`3·face + k`) at every vertex, ascending, so that a vertex gathers its faces'
    /// terms in face order.
    incidence: VertexFaces,
}

impl Frames {
    /// `lengths[f][k]` is the length of the side opposite corner `k` of `faces[f]`; `n` the
    /// number of vertices.
    pub fn new(faces: &[[u32; 3]], lengths: &[[f64; 3]], n: usize) -> Self {
        let (grads, areas) = Self::gradients(faces, lengths);
        Self { grads, areas, incidence: VertexFaces::build(faces, n) }
    }

    fn gradients(faces: &[[u32; 3]], lengths: &[[f64; 3]]) -> (Vec<[[f64; 2]; 3]>, Vec<f64>) {
        lengths
            .par_iter()
            .with_min_len(FACE_CHUNK)
            .take(faces.len())
            .map(|l| {
                // Corner 0 at the origin, corner 1 on the x axis, corner 2 above.
                let (l0, l1, l2) = (l[0], l[1], l[2]);
                let x = (l2 * l2 + l1 * l1 - l0 * l0) / (2.0 * l2);
                let y = (l1 * l1 - x * x).max(0.0).sqrt();
                let p = [[0.0, 0.0], [l2, 0.0], [x, y]];
                let area = 0.5 * l2 * y;
                if !(area > 0.0 && area.is_finite()) {
                    // A flat face carries no gradient (and no area): no NaN downstream.
                    return ([[0.0; 2]; 3], 0.0);
                }
                let g = [0, 1, 2].map(|k| {
                    let (a, b) = (p[(k + 1) % 3], p[(k + 2) % 3]);
                    // rot90(b − a) / 2A: points from the opposite side towards corner k.
                    [-(b[1] - a[1]) / (2.0 * area), (b[0] - a[0]) / (2.0 * area)]
                });
                (g, area)
            })
            .unzip()
    }

    /// Integrated divergence `−Σ A ∇φ_k · X` of `X = −∇u/|∇u|`: every face's three terms in
    /// parallel, then every vertex sums its terms in face order (the serial face loop's bits).
    pub fn divergence_of_unit_gradient(
        &self,
        faces: &[[u32; 3]],
        u: ColRef<'_, f64>,
        n: usize,
    ) -> Vec<f64> {
        let mut owned = Vec::new();
        let u = as_slice(u, &mut owned);
        let mut terms = vec![0.0; 3 * faces.len()];
        terms
            .par_chunks_mut(3)
            .with_min_len(FACE_CHUNK)
            .zip(faces.par_iter().zip(&self.grads).zip(&self.areas))
            .for_each(|(out, ((t, g), &a))| {
                // A face without a direction adds nothing: x − (+0) is x, bit for bit.
                if let Some([xx, xy]) = unit_direction(t, g, u) {
                    for k in 0..3 {
                        out[k] = a * (g[k][0] * xx + g[k][1] * xy);
                    }
                }
            });
        (0..n)
            .into_par_iter()
            .with_min_len(VERTEX_CHUNK)
            .map(|v| {
                let mut div = 0.0;
                for &c in self.incidence.corners_of(v) {
                    div -= terms[c as usize];
                }
                div
            })
            .collect()
    }

    /// The same divergence by one serial loop over the faces, the same bits: the cheaper form
    /// when many columns already run in parallel (no per-face buffer).
    pub fn divergence_in_face_order(
        &self,
        faces: &[[u32; 3]],
        u: ColRef<'_, f64>,
        n: usize,
    ) -> Vec<f64> {
        let mut owned = Vec::new();
        let u = as_slice(u, &mut owned);
        let mut div = vec![0.0; n];
        for (f, t) in faces.iter().enumerate() {
            let g = &self.grads[f];
            let Some([xx, xy]) = unit_direction(t, g, u) else { continue };
            let a = self.areas[f];
            for k in 0..3 {
                div[t[k] as usize] -= a * (g[k][0] * xx + g[k][1] * xy);
            }
        }
        div
    }
}

/// The column as a plain slice (faer's strided indexing costs more than the arithmetic here),
/// copied into `owned` only when it is not contiguous.
fn as_slice<'a>(u: ColRef<'a, f64>, owned: &'a mut Vec<f64>) -> &'a [f64] {
    match u.try_as_col_major() {
        Some(c) => c.as_slice(),
        None => {
            *owned = u.iter().copied().collect();
            owned
        }
    }
}

/// `X = −∇u / |∇u|` on the face with corners `t` and hat gradients `g`, `None` where `∇u` is
/// zero or not finite.
#[inline]
fn unit_direction(t: &[u32; 3], g: &[[f64; 2]; 3], u: &[f64]) -> Option<[f64; 2]> {
    let mut gx = 0.0;
    let mut gy = 0.0;
    for k in 0..3 {
        let uk = u[t[k] as usize];
        gx += uk * g[k][0];
        gy += uk * g[k][1];
    }
    // The common case: squares far from underflow and overflow, one square root and one
    // division (four divisions per face were a fifth of a one-source solve).
    let q = gx * gx + gy * gy;
    if (NORMAL_SQUARES..f64::INFINITY).contains(&q) {
        let inv = 1.0 / q.sqrt();
        return Some([-gx * inv, -gy * inv]);
    }
    // Scale by the largest component first: |∇u| of heat that decayed to 1e-300 would
    // underflow when squared.
    let s = gx.abs().max(gy.abs());
    if !(s > 0.0 && s.is_finite()) {
        return None;
    }
    let (gx, gy) = (gx / s, gy / s);
    let norm = (gx * gx + gy * gy).sqrt();
    Some([-gx / norm, -gy / norm])
}

#[cfg(test)]
mod tests {
    use faer::Col;

    use super::Frames;

    #[test]
    fn gathered_divergence_is_the_face_loop_bit_for_bit() {
        let mesh = meridian_mesh_core::shapes::torus(1.0, 0.4, 60, 30).unwrap();
        let pos = mesh.positions();
        let lengths: Vec<[f64; 3]> = mesh
            .faces()
            .iter()
            .map(|t| {
                [0, 1, 2]
                    .map(|k| (pos[t[(k + 1) % 3] as usize] - pos[t[(k + 2) % 3] as usize]).norm())
            })
            .collect();
        let n = mesh.n_vertices();
        let frames = Frames::new(mesh.faces(), &lengths, n);
        // A decaying field with an all-zero region (faces without a direction) and a plateau.
        let u = Col::<f64>::from_fn(n, |v| match v % 97 {
            0..=20 => 0.0,
            21..=30 => 1.0,
            _ => (-(v as f64) * 0.37).exp() * (1.0 + (v as f64).sin()),
        });
        let ours = frames.divergence_of_unit_gradient(mesh.faces(), u.as_ref(), n);
        let want = frames.divergence_in_face_order(mesh.faces(), u.as_ref(), n);
        assert!(ours.iter().any(|d| *d != 0.0));
        for (v, (a, b)) in ours.iter().zip(&want).enumerate() {
            assert_eq!(a.to_bits(), b.to_bits(), "vertex {v}");
        }
        let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let one = pool.install(|| frames.divergence_of_unit_gradient(mesh.faces(), u.as_ref(), n));
        assert_eq!(ours, one);
    }
}
