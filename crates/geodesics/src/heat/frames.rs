//! Intrinsic per-face gradients: each triangle laid flat from its edge lengths, with the
//! gradients of its three hat functions, so that the same code serves the mesh itself and its
//! intrinsic Delaunay triangulation.

use faer::ColRef;

/// Hat-function gradients (2D, in each face's own frame) and areas.
#[derive(Clone, Debug)]
pub(crate) struct Frames {
    grads: Vec<[[f64; 2]; 3]>,
    areas: Vec<f64>,
}

impl Frames {
    /// `lengths[f][k]` is the length of the side opposite corner `k` of `faces[f]`.
    pub fn new(faces: &[[u32; 3]], lengths: &[[f64; 3]]) -> Self {
        let (grads, areas) = lengths
            .iter()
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
            .unzip();
        Self { grads, areas }
    }

    /// Integrated divergence `−Σ A ∇φ_k · X` of `X = −∇u/|∇u|`, accumulated in face order.
    pub fn divergence_of_unit_gradient(
        &self,
        faces: &[[u32; 3]],
        u: ColRef<'_, f64>,
        n: usize,
    ) -> Vec<f64> {
        let mut div = vec![0.0; n];
        for (f, t) in faces.iter().enumerate() {
            let g = &self.grads[f];
            let mut gx = 0.0;
            let mut gy = 0.0;
            for k in 0..3 {
                let uk = u[t[k] as usize];
                gx += uk * g[k][0];
                gy += uk * g[k][1];
            }
            // Scale by the largest component first: |∇u| of heat that decayed to 1e-300 would
            // underflow when squared.
            let s = gx.abs().max(gy.abs());
            if !(s > 0.0 && s.is_finite()) {
                continue;
            }
            let (gx, gy) = (gx / s, gy / s);
            let norm = (gx * gx + gy * gy).sqrt();
            let (xx, xy) = (-gx / norm, -gy / norm);
            let a = self.areas[f];
            for k in 0..3 {
                div[t[k] as usize] -= a * (g[k][0] * xx + g[k][1] * xy);
            }
        }
        div
    }
}
