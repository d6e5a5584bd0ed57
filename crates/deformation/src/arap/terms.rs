//! The terms of the three ARAP energies and the two steps built from them: the local step
//! (best rotation per vertex or face, and the energy) and the right-hand side of the global
//! step.
//!
//! Every energy is a sum over face edges `(a, b)` (the edge opposite corner `e` of face `f`,
//! `a = f[e+1]`, `b = f[e+2]`) with weight `c = ½ cot` of the opposite angle (libigl's
//! `cotmatrix_entries`), rest vector `ε = v_a − v_b` and deformed vector `ε' = u_a − u_b`:
//! `Σ_r Σ_{(f,e) ∈ T(r)} c ‖ε' − R_r ε‖²`, where the rotation owners `r` of a face edge are
//!
//! - spokes (Sorkine & Alexa 2007): its two end vertices;
//! - spokes and rims (Chao et al. 2010, libigl's default for surfaces): the three vertices of its
//!   face;
//! - elements: its face.
//!
//! Each face edge has `mult` (2, 3, 1) owners, so the quadratic part is `mult · uᵀ(−L)u` and the
//! global step solves `(−L) u = (1/mult) Σ c R_r ε` scattered to `a` (plus) and `b` (minus) —
//! the system libigl's `arap_rhs` and `arap_precomputation` build.

use std::sync::Mutex;

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::nalgebra::{Matrix3, Point3, Vector3};
use meridian_mesh_core::topology::VertexFaces;
use meridian_operators::dense::closest_rotation;
use rayon::prelude::*;

use super::ArapEnergy;
use crate::error::Result;

/// The rest-state data of the terms: weights and rest edge vectors per face edge.
pub(crate) struct Terms {
    pub energy: ArapEnergy,
    pub faces: Vec<[u32; 3]>,
    /// `c` per face edge (edge `e` opposite corner `e`).
    pub weight: Vec<[f64; 3]>,
    /// Rest vector `v_a − v_b` per face edge.
    pub rest: Vec<[Vector3<f64>; 3]>,
    pub vf: VertexFaces,
    pub n_vertices: usize,
    /// Buffers of the per-face passes, kept between iterations: on real meshes they are
    /// megabytes, which a fresh allocation per iteration pays for in page faults.
    scratch: Mutex<Scratch>,
}

/// See [`Terms::scratch`].
#[derive(Default)]
struct Scratch {
    blocks: Vec<Block>,
    rotated: Vec<[Vector3<f64>; 3]>,
}

/// Corner `k`'s two edges in its face, each with the sign of the vertex in it: the edge opposite
/// `k+1` runs `f[k+2] → f[k]` (the vertex is its end, `−`) and the edge opposite `k+2` runs
/// `f[k] → f[k+1]` (its start, `+`).
fn corner_edges(k: usize) -> [(usize, f64); 2] {
    [((k + 1) % 3, -1.0), ((k + 2) % 3, 1.0)]
}

impl Terms {
    pub fn new(mesh: &TriMesh, energy: ArapEnergy, cot: &[[f64; 3]]) -> Self {
        let p = mesh.positions();
        let faces = mesh.faces().to_vec();
        let rest = faces
            .par_iter()
            .map(|t| {
                let v = |k: usize| p[t[k] as usize].coords;
                [v(1) - v(2), v(2) - v(0), v(0) - v(1)]
            })
            .collect();
        let weight = cot.iter().map(|c| c.map(|x| 0.5 * x)).collect();
        Self {
            energy,
            faces,
            weight,
            rest,
            vf: mesh.vertex_faces().clone(),
            n_vertices: mesh.n_vertices(),
            scratch: Mutex::default(),
        }
    }

    /// Number of rotations: one per vertex, or one per face for the elements energy.
    pub fn n_rotations(&self) -> usize {
        match self.energy {
            ArapEnergy::Elements => self.faces.len(),
            _ => self.n_vertices,
        }
    }

    /// Owners per face edge.
    pub fn multiplicity(&self) -> f64 {
        match self.energy {
            ArapEnergy::Spokes => 2.0,
            ArapEnergy::SpokesAndRims => 3.0,
            ArapEnergy::Elements => 1.0,
        }
    }

    /// Calls `term(f, e)` for every face edge owned by rotation `r`, in a fixed order (the
    /// tests' term-by-term energy).
    #[cfg(test)]
    fn for_owned(&self, r: usize, mut term: impl FnMut(usize, usize)) {
        match self.energy {
            ArapEnergy::Elements => (0..3).for_each(|e| term(r, e)),
            ArapEnergy::SpokesAndRims => {
                for f in self.vf.faces_of(r) {
                    (0..3).for_each(|e| term(f as usize, e));
                }
            }
            ArapEnergy::Spokes => {
                for &c in self.vf.corners_of(r) {
                    let (f, k) = ((c / 3) as usize, (c % 3) as usize);
                    corner_edges(k).iter().for_each(|&(e, _)| term(f, e));
                }
            }
        }
    }

    /// The local step at positions `u`: the best rotation of every owner (closest rotation to
    /// its covariance `Σ c ε' εᵀ`, reflections removed) and the energy with those rotations.
    ///
    /// A first pass over the faces sums each block's terms (three position reads per face
    /// instead of per owned term); the owners then add up their blocks, find the rotation and
    /// take the energy from the same sums:
    /// `Σ c ‖ε' − Rε‖² = Σ c (‖ε'‖² + ‖ε‖²) − 2 tr(Rᵀ Σ c ε' εᵀ)`, without a second pass over
    /// the terms. That difference cancels to about `ε · Σ c (‖ε'‖² + ‖ε‖²)`: an energy below
    /// [`ROUNDING`] times that sum cannot be told from zero and is reported as 0 (a rigid
    /// pose), so that a tolerance still stops the iteration there.
    pub fn local(&self, u: &[Point3<f64>]) -> Result<(Vec<Matrix3<f64>>, f64)> {
        let per_face = match self.energy {
            ArapEnergy::Spokes => 3,
            _ => 1,
        };
        // Another thread in `local` (a shared solver): it gets buffers of its own.
        let mut own = Scratch::default();
        let mut guard = self.scratch.try_lock().ok();
        let blocks = &mut guard.as_deref_mut().unwrap_or(&mut own).blocks;
        blocks.clear();
        blocks.resize(per_face * self.faces.len(), Block::default());
        blocks.par_chunks_mut(per_face).enumerate().for_each(|(f, out)| {
            let (t, w, rest) = (self.faces[f], self.weight[f], &self.rest[f]);
            let p = |k: usize| u[t[k] as usize];
            let d = [p(1) - p(2), p(2) - p(0), p(0) - p(1)];
            let term = |e: usize| Block {
                cov: d[e] * (w[e] * rest[e]).transpose(),
                sq: w[e] * (d[e].norm_squared() + rest[e].norm_squared()),
            };
            let [a, b, c] = [term(0), term(1), term(2)];
            match out {
                // Corner k's block: its two edges, those opposite the other corners.
                [o0, o1, o2] => (*o0, *o1, *o2) = (b.add(&c), c.add(&a), a.add(&b)),
                [o] => *o = a.add(&b).add(&c),
                _ => unreachable!("one or three blocks per face"),
            }
        });
        let per: Vec<(Matrix3<f64>, f64, f64)> = (0..self.n_rotations())
            .into_par_iter()
            .map(|r| {
                let sum = match self.energy {
                    ArapEnergy::Elements => blocks[r],
                    ArapEnergy::SpokesAndRims => self
                        .vf
                        .corners_of(r)
                        .iter()
                        .fold(Block::default(), |s, &c| s.add(&blocks[c as usize / 3])),
                    ArapEnergy::Spokes => self
                        .vf
                        .corners_of(r)
                        .iter()
                        .fold(Block::default(), |s, &c| s.add(&blocks[c as usize])),
                };
                let rot = *closest_rotation(&sum.cov)?.matrix();
                let en = (sum.sq - 2.0 * rot.component_mul(&sum.cov).sum()).max(0.0);
                Ok((rot, en, sum.sq))
            })
            .collect::<Result<_>>()?;
        let energies: Vec<f64> = per.iter().map(|p| p.1).collect();
        let scale: Vec<f64> = per.iter().map(|p| p.2).collect();
        let energy = meridian_mesh_core::par::sum_in_order(&energies);
        let floor = ROUNDING * meridian_mesh_core::par::sum_in_order(&scale);
        let energy = if energy <= floor { 0.0 } else { energy };
        Ok((per.into_iter().map(|p| p.0).collect(), energy))
    }

    /// The energy at positions `u` with their best rotations.
    pub fn energy(&self, u: &[Point3<f64>]) -> Result<f64> {
        Ok(self.local(u)?.1)
    }

    /// The energy at positions `u` with the given rotations (not the best ones).
    #[cfg(test)]
    pub fn energy_with(&self, u: &[Point3<f64>], rot: &[Matrix3<f64>]) -> f64 {
        let mut en = 0.0;
        for (r, rr) in rot.iter().enumerate() {
            self.for_owned(r, |f, e| {
                let t = self.faces[f];
                let d = u[t[(e + 1) % 3] as usize] - u[t[(e + 2) % 3] as usize];
                en += self.weight[f][e] * (d - rr * self.rest[f][e]).norm_squared();
            });
        }
        en
    }

    /// The right-hand side `(1/mult) Σ c R ε` of the global step `(−L) u = rhs`, as `n × 3`
    /// rows.
    pub fn rhs(&self, rot: &[Matrix3<f64>]) -> Vec<Vector3<f64>> {
        let scale = 1.0 / self.multiplicity();
        // The rotations acting on face edge (f, e).
        let summed = |f: usize, e: usize| -> Matrix3<f64> {
            let t = self.faces[f];
            match self.energy {
                ArapEnergy::Elements => rot[f],
                ArapEnergy::SpokesAndRims => {
                    rot[t[0] as usize] + rot[t[1] as usize] + rot[t[2] as usize]
                }
                ArapEnergy::Spokes => rot[t[(e + 1) % 3] as usize] + rot[t[(e + 2) % 3] as usize],
            }
        };
        // Each face edge's rotated, weighted rest vector once, then gathered by the vertices
        // (the rotations are read per face, not per vertex corner edge).
        let mut own = Scratch::default();
        let mut guard = self.scratch.try_lock().ok();
        let per_face = &mut guard.as_deref_mut().unwrap_or(&mut own).rotated;
        per_face.clear();
        per_face.resize(self.faces.len(), [Vector3::zeros(); 3]);
        per_face.par_iter_mut().enumerate().for_each(|(f, out)| {
            *out = std::array::from_fn(|e| {
                summed(f, e) * self.rest[f][e] * (scale * self.weight[f][e])
            })
        });
        let per_face = &per_face[..];
        (0..self.n_vertices)
            .into_par_iter()
            .map(|v| {
                let mut b = Vector3::zeros();
                for &c in self.vf.corners_of(v) {
                    let (f, k) = ((c / 3) as usize, (c % 3) as usize);
                    for (e, sign) in corner_edges(k) {
                        b += per_face[f][e] * sign;
                    }
                }
                b
            })
            .collect()
    }
}

/// Energies below this fraction of their terms' `Σ c (‖ε'‖² + ‖ε‖²)` are rounding (see
/// [`Terms::local`]).
const ROUNDING: f64 = 1e-14;

/// The sums of some face edges' terms at the current positions: the covariance `Σ c ε' εᵀ` and
/// `Σ c (‖ε'‖² + ‖ε‖²)`. A face has one block (spokes and rims, elements) or one per corner
/// (spokes: the corner's two edges).
#[derive(Clone, Copy, Default)]
struct Block {
    cov: Matrix3<f64>,
    sq: f64,
}

impl Block {
    fn add(&self, o: &Block) -> Block {
        Block { cov: self.cov + o.cov, sq: self.sq + o.sq }
    }
}
