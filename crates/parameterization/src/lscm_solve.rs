//! The LSCM solve as one `n × n` complex Hermitian system.
//!
//! The conformal energy's Hessian on `x = [u; v]` is `Q = [K B; Bᵀ K]` ([`crate::conformal_energy`]):
//! `K = −L` and `B` antisymmetric (the boundary area term). That is the real form of the
//! Hermitian matrix `H = K − iB` acting on `z = u + iv`: `z* H z = xᵀ Q x`, and `H_ff z_f =
//! −H_fk z_k` is, split into real and imaginary parts, exactly `Q_ff x_f = −Q_fk x_k` when the
//! pins fix `u` and `v` of the same vertices. `H` has the pattern of `L` (boundary edges are
//! edges), so the fill-reducing analysis runs on the `n`-vertex graph, and the complex factor
//! costs about half the flops of the interleaved real `2n` one.

use faer::{Mat, MatMut, c64};
use meridian_mesh_core::TriMesh;
use meridian_operators::OperatorsError;
use meridian_operators::dense::DenseCholesky;
use meridian_operators::laplacian::{Degenerate, edge_cotan_weights};
use meridian_operators::solver::{FreeBlock, SpdSolver, SpdSymbolic};

use crate::error::Result;

/// For every edge `[a, b]` (`a < b`), the entry `H[b, a]`: `−w` plus, on a boundary edge, `∓½ i`
/// (`−` when its face runs `a → b`).
fn edge_entries(mesh: &TriMesh) -> Result<Vec<c64>> {
    let w = edge_cotan_weights(mesh, Degenerate::Error)?;
    let edges = mesh.edges();
    let mut h: Vec<c64> = w.iter().map(|&w| c64::new(-w, 0.0)).collect();
    for (e, he) in h.iter_mut().enumerate() {
        if edges.valence(e) != 1 {
            continue;
        }
        let (f, k) = edges.first_corner(e);
        let tail = mesh.faces()[f][(k + 1) % 3];
        he.im = if tail == edges.vertices()[e][0] { -0.5 } else { 0.5 };
    }
    Ok(h)
}

/// The free vertices on a boundary edge whose two ends are free: the rows and columns of `H`
/// with an imaginary part, and their number.
fn coupled_vertices(mesh: &TriMesh, is_fixed: &[bool]) -> (Vec<bool>, usize) {
    let edges = mesh.edges();
    let mut coupled = vec![false; mesh.n_vertices()];
    for (e, &[a, b]) in edges.vertices().iter().enumerate() {
        if edges.valence(e) == 1 && !is_fixed[a as usize] && !is_fixed[b as usize] {
            coupled[a as usize] = true;
            coupled[b as usize] = true;
        }
    }
    let t = coupled.iter().filter(|&&c| c).count();
    (coupled, t)
}

/// Whether `t` coupled vertices among `n_free` are few enough to take the real factor with a
/// dense complex Schur complement: its `t × t` block costs `O(t³)` and ordering them last adds
/// fill, against half the arithmetic of the complex factor (on the subdivided camel head,
/// `t = 110` of 45,463: the real factor had 22 % more flops and took half the complex one's
/// time). At `t ≈ √n` the dense block's flops reach a few percent of a mesh factor's.
fn split_pays(t: usize, n_free: usize) -> bool {
    t * t <= n_free
}

/// Minimises the conformal energy with `pins` (vertex, uv) fixed, the pins already checked
/// (in range, distinct, two per component).
pub(crate) fn solve(mesh: &TriMesh, pins: &[(u32, [f64; 2])]) -> Result<Vec<[f64; 2]>> {
    Ok(finish(mesh, prepare(mesh, pins, None)?)?.0)
}

/// The pattern work of a solve (the free block, its analysis and the edge entries of `H`),
/// which depends on the pins' vertices and the mesh alone: [`crate::lscm_with_pins`] runs it
/// beside the input checks.
pub(crate) struct Prepared {
    is_fixed: Vec<bool>,
    z: Vec<c64>,
    coupled: Vec<bool>,
    t: usize,
    split: bool,
    block: FreeBlock,
    symbolic: SpdSymbolic,
    h: Vec<c64>,
}

/// [`Prepared`] for `pins` (in range); the real-factor path asked for or not by `split`
/// (tests), else chosen by [`split_pays`].
pub(crate) fn prepare(
    mesh: &TriMesh,
    pins: &[(u32, [f64; 2])],
    split: Option<bool>,
) -> Result<Prepared> {
    let n = mesh.n_vertices();
    let mut is_fixed = vec![false; n];
    let mut z = vec![c64::new(0.0, 0.0); n];
    for &(v, q) in pins {
        is_fixed[v as usize] = true;
        z[v as usize] = c64::new(q[0], q[1]);
    }
    let (coupled, t) = coupled_vertices(mesh, &is_fixed);
    let n_free = is_fixed.iter().filter(|&&f| !f).count();
    let split = split.unwrap_or_else(|| split_pays(t, n_free));
    let analysed = || -> Result<(FreeBlock, SpdSymbolic)> {
        if !split {
            return crate::fixed::analysed_block(mesh, &is_fixed);
        }
        let block = FreeBlock::from_mesh(mesh, &is_fixed)?;
        let last: Vec<bool> = block.free().iter().map(|&v| coupled[v as usize]).collect();
        let symbolic = SpdSymbolic::with_trailing(block.pattern().clone(), &last)?;
        Ok((block, symbolic))
    };
    let (analysed, h) = rayon::join(analysed, || edge_entries(mesh));
    let ((block, symbolic), h) = (analysed?, h?);
    Ok(Prepared { is_fixed, z, coupled, t, split, block, symbolic, h })
}

/// Solves with the pattern work done, the pins checked; also whether the real-factor path was
/// taken (it needs a supernodal analysis).
pub(crate) fn finish(mesh: &TriMesh, prepared: Prepared) -> Result<(Vec<[f64; 2]>, bool)> {
    let Prepared { is_fixed, mut z, coupled, t, split, block, symbolic, h } = prepared;
    let nb = mesh.vertex_neighbours();
    let ev = mesh.edges().vertices();
    // H[r, c] for the edge e joining r and c.
    let entry = |r: usize, e: usize| if ev[e][1] as usize == r { h[e] } else { h[e].conj() };
    let diag = |v: usize| -nb.edges_of(v).iter().map(|&e| h[e as usize].re).sum::<f64>();
    let mut rhs = Mat::<c64>::zeros(block.len(), 1);
    for (j, &v) in block.free().iter().enumerate() {
        let v = v as usize;
        for (&u, &e) in nb.of(v).iter().zip(nb.edges_of(v)) {
            if is_fixed[u as usize] {
                rhs[(j, 0)] -= entry(v, e as usize) * z[u as usize];
            }
        }
    }
    let mut took_split = false;
    if !block.is_empty() {
        let real = split && trailing_is(&symbolic, &block, &coupled, t);
        let complex_values =
            || block.mesh_values(mesh, |v| c64::new(diag(v), 0.0), |_, w, e| entry(w, e));
        // The factorisation plan and the values are independent: built side by side.
        let ((), (real_values, complex)) = rayon::join(
            || symbolic.prepare(),
            || match real {
                true => (Some(block.mesh_values(mesh, diag, |_, _, e| h[e].re)), None),
                false => (None, Some(complex_values())),
            },
        );
        match real_values {
            Some(real_values) => {
                let imaginary = |v: usize, e: usize| entry(v, e).im;
                let solver = SpdSolver::with_values(&symbolic, &real_values)?;
                let split = Split { solver: &solver, block: &block, t };
                split.solve(mesh, imaginary, rhs.as_mut())?;
                took_split = true;
            }
            None => {
                let values = complex.unwrap_or_else(complex_values);
                SpdSolver::with_values(&symbolic, &values)?.solve_in_place(rhs.as_mut())?;
            }
        }
    }
    for (j, &v) in block.free().iter().enumerate() {
        z[v as usize] = rhs[(j, 0)];
    }
    if z.iter().any(|c| !(c.re.is_finite() && c.im.is_finite())) {
        return Err(OperatorsError::Singular { reason: "non-finite LSCM solution".into() }.into());
    }
    Ok((z.iter().map(|c| [c.re, c.im]).collect(), took_split))
}

/// Whether the analysis orders exactly the `t` coupled free vertices last.
fn trailing_is(symbolic: &SpdSymbolic, block: &FreeBlock, coupled: &[bool], t: usize) -> bool {
    if !symbolic.is_supernodal() || symbolic.trailing() != t {
        return false;
    }
    let Some((fwd, _)) = symbolic.permutation() else { return t == 0 };
    let start = block.len() - t;
    fwd[start..].iter().all(|&j| coupled[block.free()[j as usize] as usize])
}

/// The real-factor path: `H_ff = K_ff − iB` with `B` non-zero only among the `t` coupled
/// vertices, ordered last. The real `K_ff` is factored (real arithmetic, half the memory of the
/// complex factor); eliminating its leading block leaves the real Schur complement `S` of the
/// coupled vertices, and `H_ff`'s is `S − iB_cc` (the leading block and its coupling to them are
/// real), factored dense. The solve eliminates the leading block on the real and imaginary
/// parts as two real columns and solves the coupled vertices with the complex dense factor.
struct Split<'a> {
    /// The factor of `K_ff`, the coupled vertices ordered last.
    solver: &'a SpdSolver<f64>,
    block: &'a FreeBlock,
    t: usize,
}

impl Split<'_> {
    /// Solves `H_ff z = rhs` in place; `imaginary(v, e)` is `Im H[v, w]` for the edge `e`
    /// joining `v` to `w`.
    fn solve(
        &self,
        mesh: &TriMesh,
        imaginary: impl Fn(usize, usize) -> f64,
        mut rhs: MatMut<'_, c64>,
    ) -> Result<()> {
        let (solver, block, t) = (self.solver, self.block, self.t);
        let start = block.len() - t;
        let schur = if t > 0 {
            let s = solver.trailing_schur(t)?;
            let mut sc = Mat::<c64>::from_fn(t, t, |i, j| c64::new(s[(i, j)], 0.0));
            let (fwd, inv) = solver.symbolic().permutation().unwrap_or((&[], &[]));
            let nb = mesh.vertex_neighbours();
            for i in 0..t {
                let v = block.free()[fwd[start + i] as usize] as usize;
                for (&w, &e) in nb.of(v).iter().zip(nb.edges_of(v)) {
                    let Some(lw) = block.local(w as usize) else { continue };
                    if (inv[lw as usize] as usize) < start {
                        continue;
                    }
                    sc[(i, inv[lw as usize] as usize - start)].im += imaginary(v, e as usize);
                }
            }
            let llt = DenseCholesky::new(sc.as_ref()).map_err(|e| match e {
                OperatorsError::NotPositiveDefinite { pivot } => {
                    OperatorsError::NotPositiveDefinite { pivot: start + pivot }
                }
                e => e,
            })?;
            Some(llt)
        } else {
            None
        };
        let nf = block.len();
        let mut x =
            Mat::<f64>::from_fn(nf, 2, |i, j| if j == 0 { rhs[(i, 0)].re } else { rhs[(i, 0)].im });
        solver.solve_in_place_with_schur(x.as_mut(), t, |mut w| {
            if let Some(llt) = &schur {
                let wc = Mat::<c64>::from_fn(t, 1, |i, _| c64::new(w[(i, 0)], w[(i, 1)]));
                let y = llt.solve(wc.as_ref())?;
                for i in 0..t {
                    w[(i, 0)] = y[(i, 0)].re;
                    w[(i, 1)] = y[(i, 0)].im;
                }
            }
            Ok(())
        })?;
        for i in 0..nf {
            rhs[(i, 0)] = c64::new(x[(i, 0)], x[(i, 1)]);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use meridian_operators::solver::MinQuadWithFixed;

    /// The real `2n × 2n` formulation with the same pins, through `min_quad_with_fixed`.
    fn real_reference(mesh: &TriMesh, pins: &[(u32, [f64; 2])]) -> Vec<[f64; 2]> {
        let n = mesh.n_vertices();
        let q = crate::lscm::conformal_energy(mesh).expect("Q");
        let k = pins.len();
        let known: Vec<u32> =
            pins.iter().map(|p| p.0).chain(pins.iter().map(|p| p.0 + n as u32)).collect();
        let y = Mat::from_fn(2 * k, 1, |i, _| if i < k { pins[i].1[0] } else { pins[i - k].1[1] });
        let x = MinQuadWithFixed::new(&q, &known, None)
            .expect("factor")
            .solve(Mat::<f64>::zeros(2 * n, 1).as_ref(), y.as_ref(), None)
            .expect("solve");
        (0..n).map(|i| [x[(i, 0)], x[(i + n, 0)]]).collect()
    }

    fn bent_disk() -> TriMesh {
        let disk = meridian_mesh_core::shapes::disk(1.0, 6, 24).expect("disk");
        let bent: Vec<_> = disk
            .positions()
            .iter()
            .map(|p| nalgebra::Point3::new(p.x, p.y * (1.0 + 0.2 * p.x), 0.5 * p.x * p.y))
            .collect();
        disk.with_positions(bent).expect("mesh")
    }

    fn max_difference(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
        a.iter()
            .zip(b)
            .flat_map(|(p, q)| [(p[0] - q[0]).abs(), (p[1] - q[1]).abs()])
            .fold(0.0, f64::max)
    }

    /// The complex and the real-factor paths' maps, each checked against `reference`.
    fn both_paths(
        mesh: &TriMesh,
        pins: &[(u32, [f64; 2])],
        reference: &[[f64; 2]],
    ) -> Vec<Vec<[f64; 2]>> {
        [false, true]
            .map(|split| {
                let prepared = prepare(mesh, pins, Some(split)).expect("prepare");
                let (ours, took) = finish(mesh, prepared).expect("solve");
                assert_eq!(took, split);
                let err = max_difference(&ours, reference);
                assert!(err < 1e-10, "split {split}, pins {pins:?}: max difference {err}");
                ours
            })
            .into()
    }

    #[test]
    fn complex_solve_equals_the_real_formulation() {
        let mesh = bent_disk();
        let lp = &mesh.topology().boundary_loops()[0].vertices;
        // Boundary pins, then an interior pin (vertex 0 is the disk's centre) with a boundary one.
        for pins in [
            vec![(lp[0], [0.0, 0.0]), (lp[lp.len() / 2], [1.0, 0.0])],
            vec![(0, [0.3, -0.2]), (lp[3], [1.0, 0.25])],
            vec![(lp[1], [0.0, 0.0]), (lp[9], [0.5, 0.8]), (lp[17], [-0.4, 0.6])],
        ] {
            let reference = real_reference(&mesh, &pins);
            for ours in both_paths(&mesh, &pins, &reference) {
                for &(v, q) in &pins {
                    assert_eq!(ours[v as usize], q);
                }
            }
        }
    }

    #[test]
    fn complex_solve_equals_the_real_formulation_on_two_components() {
        let a = bent_disk();
        let shifted: Vec<_> =
            a.positions().iter().map(|p| nalgebra::Point3::new(p.x + 3.0, p.z, p.y)).collect();
        let nv = a.n_vertices() as u32;
        let mut positions = a.positions().to_vec();
        positions.extend(shifted);
        let mut faces = a.faces().to_vec();
        faces.extend(a.faces().iter().map(|f| [f[0] + nv, f[1] + nv, f[2] + nv]));
        let mesh = TriMesh::new(positions, faces).expect("mesh");
        let lp = &a.topology().boundary_loops()[0].vertices;
        let pins = [
            (lp[0], [0.0, 0.0]),
            (lp[7], [1.0, 0.0]),
            (lp[2] + nv, [3.0, 0.0]),
            (lp[15] + nv, [3.0, 1.5]),
        ];
        let reference = real_reference(&mesh, &pins);
        both_paths(&mesh, &pins, &reference);
    }
}
