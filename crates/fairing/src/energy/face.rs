//! Per-triangle passes of the energy evaluation: everything one face contributes to its three
//! corners, computed independently per face (parallel) and gathered per vertex in a fixed order.

use std::f64::consts::FRAC_PI_3;

use nalgebra::Vector3;

use super::{Laplacian, TermWeights};
use crate::geom::{angle, angle_grad, area, area_grad, cot, cot_grad, next, prev};

/// What one face contributes; reused across evaluations.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct FaceScratch {
    /// Share of this face in the weight of the edge opposite each corner.
    pub(crate) w: [f64; 3],
    /// Contribution to the gradient at each corner.
    pub(crate) grad: [Vector3<f64>; 3],
    /// Contribution to `(L x)_i` at each corner.
    pub(crate) lx: [Vector3<f64>; 3],
    /// Triangle area.
    pub(crate) area: f64,
    /// Membrane energy of the face's edge shares.
    pub(crate) membrane: f64,
    /// Angle energy of the face.
    pub(crate) angle: f64,
}

/// Inputs of the first pass that are the same for every face.
pub(crate) struct PassA<'a> {
    pub(crate) weights: &'a TermWeights,
    pub(crate) laplacian: Laplacian,
    /// Frozen per-face weights, or `None` to compute (and differentiate) them.
    pub(crate) frozen_w: Option<&'a [[f64; 3]]>,
    pub(crate) inv_valence: &'a [[f64; 3]],
    pub(crate) want_grad: bool,
}

impl PassA<'_> {
    /// Weights, area, membrane and angle energies and gradients, and `L x` shares of face `f`.
    #[inline]
    pub(crate) fn run(&self, f: usize, p: &[Vector3<f64>; 3], s: &mut FaceScratch) {
        let wt = self.weights;
        let mut grad = [Vector3::zeros(); 3];
        let differentiate_w = self.frozen_w.is_none() && self.laplacian == Laplacian::Cotangent;
        // Edge weights (shares of this face), and the membrane weight-derivative term.
        let mut w = [0.0; 3];
        for k in 0..3 {
            let (a, b) = (next(k), prev(k));
            w[k] = match (self.frozen_w, self.laplacian) {
                (Some(fw), _) => fw[f][k],
                (None, Laplacian::Uniform) => self.inv_valence[f][k],
                (None, Laplacian::Cotangent) => {
                    if self.want_grad && differentiate_w && wt.membrane > 0.0 {
                        let (c, gc) = cot_grad(&p[k], &p[a], &p[b]);
                        // d/dx of ½ w ℓ² with w = ½ cot: ¼ ℓ² ∇cot.
                        let coef = wt.membrane * 0.25 * (p[a] - p[b]).norm_squared();
                        grad[k] += coef * gc[0];
                        grad[a] += coef * gc[1];
                        grad[b] += coef * gc[2];
                        0.5 * c
                    } else {
                        0.5 * cot(&p[k], &p[a], &p[b])
                    }
                }
            };
        }
        let mut membrane = 0.0;
        let mut lx = [Vector3::zeros(); 3];
        for (k, &wk) in w.iter().enumerate() {
            let (a, b) = (next(k), prev(k));
            let d = p[a] - p[b];
            membrane += 0.5 * wk * d.norm_squared();
            lx[a] -= wk * d;
            lx[b] += wk * d;
            if self.want_grad && wt.membrane > 0.0 {
                grad[a] += wt.membrane * wk * d;
                grad[b] -= wt.membrane * wk * d;
            }
        }
        let mut angle_e = 0.0;
        for k in 0..3 {
            let (a, b) = (next(k), prev(k));
            if self.want_grad && wt.angle > 0.0 {
                let (t, g) = angle_grad(&p[k], &p[a], &p[b]);
                let dev = t - FRAC_PI_3;
                angle_e += dev * dev;
                let coef = wt.angle * 2.0 * dev;
                grad[k] += coef * g[0];
                grad[a] += coef * g[1];
                grad[b] += coef * g[2];
            } else {
                let dev = angle(&p[k], &p[a], &p[b]) - FRAC_PI_3;
                angle_e += dev * dev;
            }
        }
        s.w = w;
        s.grad = grad;
        s.lx = lx;
        s.area = area(p);
        s.membrane = membrane;
        s.angle = angle_e;
    }
}

/// Inputs of the second pass (bending gradient), which needs `z = M⁻¹ L x` at every vertex.
pub(crate) struct PassB<'a> {
    pub(crate) bending: f64,
    pub(crate) laplacian: Laplacian,
    pub(crate) differentiated: bool,
    /// `M⁻¹ L x` per vertex.
    pub(crate) z: &'a [Vector3<f64>],
    /// `‖z_i‖²` where the vertex area is not floored, else 0 (the area derivative term).
    pub(crate) q: &'a [f64],
}

impl PassB<'_> {
    /// Adds the bending gradient shares of face `t` (positions `p`) to `s.grad`.
    #[inline]
    pub(crate) fn run(&self, t: &[u32; 3], p: &[Vector3<f64>; 3], s: &mut FaceScratch) {
        let z = [self.z[t[0] as usize], self.z[t[1] as usize], self.z[t[2] as usize]];
        let wb = self.bending;
        for k in 0..3 {
            let (a, b) = (next(k), prev(k));
            // Frozen part: (L z) shares.
            let dz = z[b] - z[a];
            s.grad[a] += wb * s.w[k] * dz;
            s.grad[b] -= wb * s.w[k] * dz;
            if self.differentiated && self.laplacian == Laplacian::Cotangent {
                // Weight derivative: dE = Σ_e dw_e (z_a − z_b)·(x_b − x_a), w = ½ cot.
                let sk = -dz.dot(&(p[b] - p[a]));
                let (_, gc) = cot_grad(&p[k], &p[a], &p[b]);
                let coef = wb * 0.5 * sk;
                s.grad[k] += coef * gc[0];
                s.grad[a] += coef * gc[1];
                s.grad[b] += coef * gc[2];
            }
        }
        if self.differentiated {
            // Area derivative: ∂E/∂A_i = −½‖z_i‖², A_i = ⅓ Σ A_f.
            let q = self.q[t[0] as usize] + self.q[t[1] as usize] + self.q[t[2] as usize];
            let (_, ga) = area_grad(p);
            let coef = -wb * q / 6.0;
            for (gk, ak) in s.grad.iter_mut().zip(&ga) {
                *gk += coef * ak;
            }
        }
    }
}
