//! The evaluator: energies and gradients of a weighted sum of terms, with buffers reused across
//! calls (a descent evaluates hundreds of times on the same connectivity).

use meridian_mesh_core::TriMesh;
use nalgebra::Vector3;
use rayon::prelude::*;

use super::face::{FaceScratch, PassA, PassB};
use super::{Energies, Laplacian, TermWeights};
use crate::error::{FairingError, Result};
use crate::geom::{area, cot, next, prev};
use crate::topology::{Corners, ordered_sum, require_manifold};

/// Weights and vertex areas frozen at some positions (see [`super::Linearisation::Frozen`]).
#[derive(Clone, Debug)]
pub(crate) struct Frozen {
    w: Vec<[f64; 3]>,
    area: Vec<f64>,
}

/// Energy and gradient evaluation on a fixed connectivity.
pub(crate) struct Evaluator {
    faces: Vec<[u32; 3]>,
    pub(crate) corners: Corners,
    weights: TermWeights,
    laplacian: Laplacian,
    area_floor: f64,
    scratch: Vec<FaceScratch>,
    lx: Vec<Vector3<f64>>,
    area: Vec<f64>,
    z: Vec<Vector3<f64>>,
    q: Vec<f64>,
    bend: Vec<f64>,
}

impl Evaluator {
    /// # Errors
    /// [`FairingError::NotEdgeManifold`] when the bending term is weighted and some edge has more than
    /// two faces; [`FairingError::Degenerate`] when the bending term is weighted and the mesh has
    /// zero area.
    pub(crate) fn new(mesh: &TriMesh, weights: TermWeights, laplacian: Laplacian) -> Result<Self> {
        if weights.bending > 0.0 {
            require_manifold(mesh, "the bending term")?;
        }
        let corners = Corners::new(mesh);
        let total: f64 = ordered_sum(mesh.faces(), |t| {
            let p = [t[0], t[1], t[2]].map(|v| mesh.positions()[v as usize].coords);
            area(&p)
        });
        let n_used = corners.referenced.iter().filter(|&&r| r).count().max(1);
        if weights.bending > 0.0 && total.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return Err(FairingError::Degenerate {
                what: "zero total area, so the bending term's vertex areas are undefined".into(),
            });
        }
        let n = mesh.n_vertices();
        Ok(Self {
            faces: mesh.faces().to_vec(),
            corners,
            weights,
            laplacian,
            area_floor: 1e-12 * total / n_used as f64,
            scratch: vec![FaceScratch::default(); mesh.n_faces()],
            lx: vec![Vector3::zeros(); n],
            area: vec![0.0; n],
            z: vec![Vector3::zeros(); n],
            q: vec![0.0; n],
            bend: vec![0.0; n],
        })
    }

    /// The weights of the total energy.
    pub(crate) fn weights(&self) -> &TermWeights {
        &self.weights
    }

    /// Weights and barycentric vertex areas at `x`.
    pub(crate) fn freeze(&self, x: &[Vector3<f64>]) -> Frozen {
        let w: Vec<[f64; 3]> = self
            .faces
            .par_iter()
            .enumerate()
            .map(|(f, t)| {
                let p = t.map(|v| x[v as usize]);
                match self.laplacian {
                    Laplacian::Uniform => self.corners.inv_valence[f],
                    Laplacian::Cotangent => {
                        [0, 1, 2].map(|k| 0.5 * cot(&p[k], &p[next(k)], &p[prev(k)]))
                    }
                }
            })
            .collect();
        let face_area: Vec<f64> =
            self.faces.par_iter().map(|t| area(&t.map(|v| x[v as usize])) / 3.0).collect();
        let mut a = vec![0.0; x.len()];
        self.corners.gather_scalars(&face_area, |fa, _| *fa, &mut a);
        Frozen { w, area: a }
    }

    /// The (unweighted) energies at `x`; with `frozen`, the frozen energies.
    pub(crate) fn energy(&mut self, x: &[Vector3<f64>], frozen: Option<&Frozen>) -> Energies {
        self.run(x, frozen, None)
    }

    /// Energies at `x` and the gradient of the weighted total into `g`.
    pub(crate) fn energy_gradient(
        &mut self,
        x: &[Vector3<f64>],
        frozen: Option<&Frozen>,
        g: &mut [Vector3<f64>],
    ) -> Energies {
        self.run(x, frozen, Some(g))
    }

    fn run(
        &mut self,
        x: &[Vector3<f64>],
        frozen: Option<&Frozen>,
        g: Option<&mut [Vector3<f64>]>,
    ) -> Energies {
        let want_grad = g.is_some();
        let pass_a = PassA {
            weights: &self.weights,
            laplacian: self.laplacian,
            frozen_w: frozen.map(|fr| fr.w.as_slice()),
            inv_valence: &self.corners.inv_valence,
            want_grad,
        };
        let faces = &self.faces;
        self.scratch.par_iter_mut().enumerate().for_each(|(f, s)| {
            let p = faces[f].map(|v| x[v as usize]);
            pass_a.run(f, &p, s);
        });
        let membrane = ordered_sum(&self.scratch, |s| s.membrane);
        let angle = ordered_sum(&self.scratch, |s| s.angle);

        // Bending: gather L x and the vertex areas, then z = M⁻¹ L x.
        self.corners.gather_vectors(&self.scratch, |s, k| s.lx[k], &mut self.lx);
        match frozen {
            Some(fr) => self.area.copy_from_slice(&fr.area),
            None => self.corners.gather_scalars(&self.scratch, |s, _| s.area / 3.0, &mut self.area),
        }
        let floor = self.area_floor;
        let free_area = frozen.is_none();
        (&mut self.z, &mut self.q, &mut self.bend)
            .into_par_iter()
            .zip(self.lx.par_iter().zip(self.area.par_iter()))
            .for_each(|((z, q, e), (lx, &a))| {
                let floored = a.partial_cmp(&floor) != Some(std::cmp::Ordering::Greater);
                let a = if floored { floor } else { a };
                // A zero floor only happens on a zero-area mesh without a bending weight.
                *z = if a > 0.0 { lx / a } else { Vector3::zeros() };
                *q = if floored || !free_area { 0.0 } else { z.norm_squared() };
                *e = 0.5 * lx.dot(z);
            });
        let bending = ordered_sum(&self.bend, |e| *e);

        if let Some(g) = g {
            if self.weights.bending > 0.0 {
                let pass_b = PassB {
                    bending: self.weights.bending,
                    laplacian: self.laplacian,
                    differentiated: frozen.is_none(),
                    z: &self.z,
                    q: &self.q,
                };
                self.scratch.par_iter_mut().enumerate().for_each(|(f, s)| {
                    let p = faces[f].map(|v| x[v as usize]);
                    pass_b.run(&faces[f], &p, s);
                });
            }
            self.corners.gather_vectors(&self.scratch, |s, k| s.grad[k], g);
        }
        Energies { membrane, bending, angle }
    }
}
