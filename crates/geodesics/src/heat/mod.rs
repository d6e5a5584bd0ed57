//! The heat method (Crane, Weischedel & Wardetzky 2013, "Geodesics in heat").
//!
//! 1. Heat flow for a short time: `(M − tL) u = δ`, with `L` the cotangent Laplacian in libigl's
//!    sign (negative semi-definite), `M` the lumped mass and `t = m·h²` (`h` the mean edge length,
//!    `m` = [`HeatParams::time_factor`], 1 by default).
//! 2. Normalised negative gradient per face: `X = −∇u / |∇u|`, computed after scaling `∇u` by
//!    its largest component so that heat that underflowed to tiny values far from the source still
//!    gives a unit direction (zero only where `∇u` is exactly zero).
//! 3. Poisson: `L φ = ∇·X`, then `φ` is shifted so that the sources sit at zero (the mean over a
//!    component's sources; one exact source gives `φ = 0` there).
//!
//! Boundaries: [`Boundary::Neumann`] (natural), [`Boundary::Dirichlet`] (`u = 0` on the boundary)
//! or [`Boundary::Average`] of the two heat solutions, the paper's recommendation; the Poisson
//! step is always Neumann. On closed meshes the three coincide.
//!
//! Both factorisations (heat and Poisson) happen once in [`HeatSolver::new`]; any number of source
//! sets are then solved, several at once as one multi-column solve
//! ([`HeatSolver::distances`]). Gradients and divergences are computed intrinsically, from edge
//! lengths, so that the intrinsic Delaunay Laplacian ([`LaplacianKind::IntrinsicDelaunay`],
//! Sharp & Crane 2020) uses its own triangulation throughout.
//!
//! Unreachable vertices (components without a source, unreferenced vertices) get `f64::INFINITY`.
//! Non-manifold meshes work with the cotangent Laplacian; the intrinsic Delaunay one needs
//! edge-manifold, oriented input.

mod frames;

use faer::Mat;
use meridian_mesh_core::TriMesh;
use meridian_mesh_core::topology::UnionFind;
use meridian_operators::OperatorsError;
use meridian_operators::laplacian::{self, intrinsic_delaunay_laplacian};
use meridian_operators::mass;
use meridian_operators::solver::{
    FixedSystem, SpdSolver, SpdSymbolic, add_scaled, negated, submatrix,
};
use meridian_operators::{SparseMatrix, VertexPattern};
use rayon::prelude::*;

pub use meridian_operators::mass::MassKind;

use crate::error::{GeodesicsError, Result};
use crate::point::SurfacePoint;

use frames::Frames;

/// Which Laplacian (and triangulation) the heat method runs on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LaplacianKind {
    /// The cotangent Laplacian of the mesh itself.
    #[default]
    Cotan,
    /// The cotangent Laplacian of the intrinsic Delaunay triangulation, robust on poor meshes
    /// (its mass is the intrinsic barycentric one, whatever [`HeatParams::mass`] says).
    IntrinsicDelaunay,
}

/// Boundary conditions of the heat flow.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Boundary {
    /// Zero normal derivative (the natural condition).
    Neumann,
    /// Zero heat on the boundary.
    Dirichlet,
    /// The mean of the Neumann and Dirichlet solutions (Crane et al. §3.4).
    #[default]
    Average,
}

/// Settings of the heat method; `Default` is the paper's.
#[derive(Clone, Debug, PartialEq)]
pub struct HeatParams {
    /// `m` in `t = m·h²`, `h` the mean edge length. Must be positive.
    pub time_factor: f64,
    /// The Laplacian.
    pub laplacian: LaplacianKind,
    /// Boundary conditions of the heat flow.
    pub boundary: Boundary,
    /// Lumped mass (barycentric as potpourri3d/geometry-central; Voronoi as libigl).
    pub mass: MassKind,
}

impl Default for HeatParams {
    fn default() -> Self {
        Self {
            time_factor: 1.0,
            laplacian: LaplacianKind::Cotan,
            boundary: Boundary::Average,
            mass: MassKind::Barycentric,
        }
    }
}

/// Per source set: distances, and the divergence of the normalised heat gradient.
pub(crate) type DistancesAndDivergences = (Vec<Vec<f64>>, Vec<Vec<f64>>);

/// A factored heat method, reusable for any number of source sets from any thread.
///
/// ```
/// use meridian_geodesics::{HeatParams, HeatSolver, SurfacePoint};
/// let mesh = meridian_mesh_core::shapes::icosphere(3)?;
/// let solver = HeatSolver::new(&mesh, &HeatParams::default())?;
/// let d = solver.distance(&[SurfacePoint::Vertex(0)])?;
/// assert_eq!(d[0], 0.0);
/// let far = d.iter().cloned().fold(0.0, f64::max);
/// // The heat method is an approximation: with t = h² on this 1,280-face sphere the antipode
/// // comes out about 2% short of π (3.09).
/// assert!((far - std::f64::consts::PI).abs() < 0.1, "far = {far}");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct HeatSolver {
    n_vertices: usize,
    faces: Vec<[u32; 3]>,
    frames: Frames,
    /// The time step used.
    time: f64,
    /// Vertex → row of the heat system (`None` for unreferenced vertices).
    active: Vec<Option<u32>>,
    n_active: usize,
    heat: SpdSolver,
    /// Heat with `u = 0` on the boundary (`None` under [`Boundary::Neumann`] or without a
    /// boundary).
    dirichlet: Option<DirichletHeat>,
    /// Active row of one pinned vertex per component (identity rows of the Poisson system).
    pins: Vec<u32>,
    /// Poisson on the active vertices.
    poisson: SpdSolver,
    /// Connected component of every active vertex.
    component: Vec<u32>,
    n_components: usize,
    /// The input mesh's faces: face-point sources refer to them (the intrinsic Delaunay
    /// triangulation has other faces on the same vertices, so a point's corner weights carry over).
    input_faces: Vec<[u32; 3]>,
}

pub(crate) fn op_err(e: OperatorsError) -> GeodesicsError {
    match e {
        OperatorsError::DegenerateFaces { faces } => {
            GeodesicsError::DegenerateFace { face: faces.first().copied().unwrap_or(0) }
        }
        other => GeodesicsError::Operators(other),
    }
}

impl HeatSolver {
    /// Builds the operators and factors both systems.
    ///
    /// # Errors
    /// [`GeodesicsError::InvalidParameter`] for a non-positive or non-finite time factor;
    /// [`GeodesicsError::DegenerateFace`] with the cotangent Laplacian on a mesh with zero-area
    /// faces (use [`LaplacianKind::IntrinsicDelaunay`]); [`GeodesicsError::Operators`] when the
    /// intrinsic Delaunay Laplacian meets non-manifold input or a factorisation fails.
    pub fn new(mesh: &TriMesh, params: &HeatParams) -> Result<Self> {
        if !(params.time_factor > 0.0 && params.time_factor.is_finite()) {
            return Err(GeodesicsError::InvalidParameter {
                name: "time_factor",
                reason: format!("must be positive and finite, got {}", params.time_factor),
            });
        }
        // The Cholesky analysis needs only the pattern, which for the cotangent Laplacian is
        // known from the edges: run it beside the assembly of the operators and of both systems.
        // The face frames need only the assembly's faces and lengths: they finish on its thread
        // while the analysis (the longer of the two) runs.
        let n = mesh.n_vertices();
        let (assembled, early_symbolic) = rayon::join(
            || {
                assemble(mesh, params).map(|s| {
                    let frames = Frames::new(&s.faces, &s.lengths, n);
                    (s, frames)
                })
            },
            || (params.laplacian == LaplacianKind::Cotan).then(|| cotan_symbolic(mesh)).flatten(),
        );
        let (
            Systems {
                heat_mat,
                poisson_mat,
                dirichlet_boundary,
                faces,
                lengths: _,
                time,
                active,
                n_active,
                pins,
                component,
                n_components,
            },
            frames,
        ) = assembled?;
        let symbolic = match early_symbolic {
            Some(s) if s.matches(&heat_mat) => s,
            _ => SpdSymbolic::new(&heat_mat).map_err(op_err)?,
        };
        // The factorisations are independent: run them side by side.
        let ((heat, poisson), dirichlet) = rayon::join(
            || {
                rayon::join(
                    || SpdSolver::with_symbolic(&symbolic, &heat_mat),
                    || SpdSolver::with_symbolic(&symbolic, &poisson_mat),
                )
            },
            || {
                dirichlet_boundary.map(|boundary| {
                    FixedSystem::new(&heat_mat, &boundary).map(|system| DirichletHeat {
                        system,
                        average: params.boundary != Boundary::Dirichlet,
                    })
                })
            },
        );
        let (heat, poisson) = (heat.map_err(op_err)?, poisson.map_err(op_err)?);
        let dirichlet = dirichlet.transpose().map_err(op_err)?;
        Ok(Self {
            n_vertices: n,
            frames,
            faces,
            time,
            active,
            n_active,
            heat,
            dirichlet,
            pins,
            poisson,
            component,
            n_components,
            input_faces: mesh.faces().to_vec(),
        })
    }

    /// The time step `t` used.
    pub fn time_step(&self) -> f64 {
        self.time
    }

    /// Distances from one source set.
    ///
    /// # Errors
    /// [`GeodesicsError::EmptySources`], out-of-range or invalid source points.
    pub fn distance(&self, sources: &[SurfacePoint]) -> Result<Vec<f64>> {
        Ok(self.distances(&[sources])?.remove(0))
    }

    /// Distances from several source sets at once (one multi-column solve per system).
    ///
    /// # Errors
    /// As [`HeatSolver::distance`], for any of the sets.
    pub fn distances(&self, sets: &[&[SurfacePoint]]) -> Result<Vec<Vec<f64>>> {
        Ok(self.distances_and_divergences(sets)?.0)
    }

    /// Distances and, per set, the integrated divergence `∇·X` of the normalised heat gradient
    /// at every vertex (the crease-aware hybrid integrates the same field patch by patch).
    pub(crate) fn distances_and_divergences(
        &self,
        sets: &[&[SurfacePoint]],
    ) -> Result<DistancesAndDivergences> {
        let weights: Vec<Vec<(u32, f64)>> =
            sets.iter().map(|s| self.source_weights(s)).collect::<Result<_>>()?;
        let u = self.heat(&weights)?;
        let k = sets.len();
        // Divergence of the normalised field, one column per set: parallel within a single
        // column, else over the columns; both sum in face order (the same bits, whatever the
        // thread count).
        let divs: Vec<Vec<f64>> = (0..k)
            .into_par_iter()
            .map(|j| {
                let (faces, n) = (&self.faces, self.n_vertices);
                if k == 1 {
                    self.frames.divergence_of_unit_gradient(faces, u.col(j), n)
                } else {
                    self.frames.divergence_in_face_order(faces, u.col(j), n)
                }
            })
            .collect();
        let mut rhs = Mat::<f64>::zeros(self.n_active, k);
        for (j, div) in divs.iter().enumerate() {
            for (row, dv) in self.active.iter().zip(div) {
                if let Some(r) = row {
                    // −L φ = −div X.
                    rhs[(*r as usize, j)] = -dv;
                }
            }
            for &p in &self.pins {
                rhs[(p as usize, j)] = 0.0;
            }
        }
        self.poisson.solve_in_place(rhs.as_mut()).map_err(op_err)?;
        let d = (0..k).map(|j| self.shifted(&rhs, j, &weights[j])).collect();
        Ok((d, divs))
    }

    /// The heat `u` (one column per source set, on every vertex; zero on unreferenced ones).
    fn heat(&self, weights: &[Vec<(u32, f64)>]) -> Result<Mat<f64>> {
        let k = weights.len();
        let mut b = Mat::<f64>::zeros(self.n_active, k);
        for (j, w) in weights.iter().enumerate() {
            for &(v, x) in w {
                if let Some(a) = self.active[v as usize] {
                    b[(a as usize, j)] += x;
                }
            }
        }
        let mut un = b.clone();
        self.heat.solve_in_place(un.as_mut()).map_err(op_err)?;
        if let Some(d) = &self.dirichlet {
            let zero = Mat::<f64>::zeros(d.system.known().len(), k);
            let ud = d.system.solve(b.as_ref(), zero.as_ref()).map_err(op_err)?;
            for j in 0..k {
                for a in 0..self.n_active {
                    let v = ud[(a, j)];
                    un[(a, j)] = if d.average { 0.5 * (un[(a, j)] + v) } else { v };
                }
            }
        }
        let mut u = Mat::<f64>::zeros(self.n_vertices, k);
        for v in 0..self.n_vertices {
            if let Some(a) = self.active[v] {
                for j in 0..k {
                    u[(v, j)] = un[(a as usize, j)];
                }
            }
        }
        Ok(u)
    }

    /// Validates a source set and turns it into vertex weights.
    fn source_weights(&self, sources: &[SurfacePoint]) -> Result<Vec<(u32, f64)>> {
        if sources.is_empty() {
            return Err(GeodesicsError::EmptySources);
        }
        let mut w = Vec::with_capacity(sources.len() * 3);
        for s in sources {
            match *s {
                SurfacePoint::Vertex(v) => {
                    if v as usize >= self.n_vertices {
                        return Err(GeodesicsError::SourceOutOfRange {
                            index: v,
                            n_vertices: self.n_vertices,
                        });
                    }
                    if self.active[v as usize].is_none() {
                        return Err(GeodesicsError::IsolatedSource { vertex: v });
                    }
                    w.push((v, 1.0));
                }
                SurfacePoint::Face { face, bary } => {
                    let t = self.face_corners(face)?;
                    let ok = bary.iter().all(|b| b.is_finite() && *b >= -1e-12)
                        && (bary.iter().sum::<f64>() - 1.0).abs() < 1e-9;
                    if !ok {
                        return Err(GeodesicsError::InvalidBarycentric { face, bary });
                    }
                    for k in 0..3 {
                        w.push((t[k], bary[k].max(0.0)));
                    }
                }
                SurfacePoint::Edge { .. } => {
                    return Err(GeodesicsError::InvalidParameter {
                        name: "sources",
                        reason:
                            "edge points are not supported by the heat method; give a face point"
                                .into(),
                    });
                }
            }
        }
        Ok(w)
    }

    fn face_corners(&self, face: u32) -> Result<[u32; 3]> {
        self.input_faces
            .get(face as usize)
            .copied()
            .ok_or(GeodesicsError::FaceOutOfRange { index: face, n_faces: self.input_faces.len() })
    }

    /// Column `j` of the Poisson solution scattered to vertices and shifted so that, in every
    /// component, the weighted mean over the sources is zero.
    fn shifted(&self, sol: &Mat<f64>, j: usize, weights: &[(u32, f64)]) -> Vec<f64> {
        let mut phi: Vec<f64> = (0..self.n_vertices)
            .map(|v| self.active[v].map_or(f64::INFINITY, |r| sol[(r as usize, j)]))
            .collect();
        let mut sum = vec![0.0; self.n_components];
        let mut wsum = vec![0.0; self.n_components];
        for &(v, w) in weights {
            let c = self.component[v as usize] as usize;
            sum[c] += w * phi[v as usize];
            wsum[c] += w;
        }
        for (v, p) in phi.iter_mut().enumerate() {
            if self.active[v].is_some() {
                let c = self.component[v] as usize;
                *p = if wsum[c] > 0.0 { *p - sum[c] / wsum[c] } else { f64::INFINITY };
            }
        }
        phi
    }
}

/// The operators and both systems of [`HeatSolver::new`], before any factorisation.
struct Systems {
    heat_mat: SparseMatrix,
    poisson_mat: SparseMatrix,
    /// The boundary rows (of the active numbering) of the Dirichlet heat system.
    dirichlet_boundary: Option<Vec<u32>>,
    faces: Vec<[u32; 3]>,
    lengths: Vec<[f64; 3]>,
    time: f64,
    active: Vec<Option<u32>>,
    n_active: usize,
    pins: Vec<u32>,
    component: Vec<u32>,
    n_components: usize,
}

/// Assembles the Laplacian, the mass, the heat and Poisson systems and the components.
fn assemble(mesh: &TriMesh, params: &HeatParams) -> Result<Systems> {
    let (l, m, faces, lengths) = match params.laplacian {
        LaplacianKind::Cotan => {
            let l = laplacian::cotan_laplacian(mesh).map_err(op_err)?;
            let m = mass::vertex_areas(mesh, params.mass);
            let pos = mesh.positions();
            let lengths: Vec<[f64; 3]> = mesh
                .faces()
                .par_iter()
                .map(|t| {
                    [0, 1, 2].map(|k| {
                        (pos[t[(k + 1) % 3] as usize] - pos[t[(k + 2) % 3] as usize]).norm()
                    })
                })
                .collect();
            (l, m, mesh.faces().to_vec(), lengths)
        }
        LaplacianKind::IntrinsicDelaunay => {
            let id = intrinsic_delaunay_laplacian(mesh).map_err(op_err)?;
            (id.laplacian, id.mass, id.faces, id.lengths)
        }
    };
    let n = mesh.n_vertices();
    let edges = mesh.edges();
    let pos = mesh.positions();
    let h = edges
        .vertices()
        .iter()
        .map(|&[a, b]| (pos[a as usize] - pos[b as usize]).norm())
        .sum::<f64>()
        / edges.len() as f64;
    let time = params.time_factor * h * h;

    let mut used = vec![false; n];
    for t in &faces {
        for &v in t {
            used[v as usize] = true;
        }
    }
    let (active, n_active) = numbering(&used);
    let mdiag = mass::diagonal(&m);
    let heat_full = add_scaled(&mdiag, &l, -time).map_err(op_err)?;
    // Every vertex is referenced on almost every mesh: the restriction is then the identity.
    let all_active = n_active == n;

    let boundary: Vec<bool> = {
        let mut b = vec![false; n];
        for e in edges.boundary() {
            for v in edges.vertices()[e] {
                b[v as usize] = true;
            }
        }
        b
    };
    // Heat with u = 0 on the boundary: the heat system with the boundary rows fixed (its free
    // block, the interior vertices, has its own pattern and factor).
    let dirichlet_boundary = if params.boundary != Boundary::Neumann {
        let rows: Vec<u32> = (0..n).filter(|&v| boundary[v]).filter_map(|v| active[v]).collect();
        let interior = (0..n).any(|v| used[v] && !boundary[v]);
        (!rows.is_empty() && interior).then_some(rows)
    } else {
        None
    };

    let heat_mat = if all_active {
        heat_full
    } else {
        submatrix(&heat_full, &active, &active, n_active, n_active)
    };

    // Components (over the triangulation's edges) and one pinned vertex in each.
    let mut uf = UnionFind::new(n);
    for t in &faces {
        uf.union(t[0], t[1]);
        uf.union(t[1], t[2]);
    }
    let mut comp_id = vec![u32::MAX; n];
    let mut component = vec![0u32; n];
    let mut n_components = 0usize;
    let mut pins = Vec::new();
    for v in 0..n {
        let Some(a) = active[v] else { continue };
        let r = uf.find(v as u32) as usize;
        if comp_id[r] == u32::MAX {
            comp_id[r] = n_components as u32;
            n_components += 1;
            pins.push(a);
        }
        component[v] = comp_id[r];
    }
    // Poisson: −L (positive semi-definite) on the heat system's pattern, with every pin's row
    // and column replaced by the identity (explicit zeros keep the pattern), so that one
    // symbolic analysis serves both factorisations and φ = 0 at the pins.
    let neg_l = negated(&l);
    let mut poisson_mat =
        if all_active { neg_l } else { submatrix(&neg_l, &active, &active, n_active, n_active) };
    pin_identity(&mut poisson_mat, &pins, n_active);

    Ok(Systems {
        heat_mat,
        poisson_mat,
        dirichlet_boundary,
        faces,
        lengths,
        time,
        active,
        n_active,
        pins,
        component,
        n_components,
    })
}

/// One-off heat distances from vertex sources with default settings.
///
/// # Errors
/// As [`HeatSolver::new`] and [`HeatSolver::distance`].
pub fn heat_distance(mesh: &TriMesh, sources: &[u32]) -> Result<Vec<f64>> {
    let s: Vec<SurfacePoint> = sources.iter().map(|&v| SurfacePoint::Vertex(v)).collect();
    HeatSolver::new(mesh, &HeatParams::default())?.distance(&s)
}

/// The analysis of the heat system's pattern for the cotangent Laplacian (the vertex–edge
/// pattern restricted to the referenced vertices), from the mesh's connectivity alone; `None` if
/// that pattern cannot be built (the caller then analyses the assembled matrix).
fn cotan_symbolic(mesh: &TriMesh) -> Option<SpdSymbolic> {
    let n = mesh.n_vertices();
    let mut used = vec![false; n];
    for t in mesh.faces() {
        for &v in t {
            used[v as usize] = true;
        }
    }
    let (active, n_active) = numbering(&used);
    let pattern = VertexPattern::new(n, mesh.edges().vertices()).ok()?;
    let nnz = pattern.symbolic().row_idx().len();
    let full = SparseMatrix::new(pattern.symbolic().clone(), vec![0.0; nnz]);
    let a =
        if n_active == n { full } else { submatrix(&full, &active, &active, n_active, n_active) };
    SpdSymbolic::new(&a).ok()
}

/// Zeroes the off-diagonal entries of the rows and columns `pins` of the symmetric `a` and sets
/// their diagonal to one (the pattern is kept).
fn pin_identity(a: &mut SparseMatrix, pins: &[u32], n: usize) {
    let mut pinned = vec![false; n];
    for &p in pins {
        pinned[p as usize] = true;
    }
    let (symbolic, values) = a.parts_mut();
    let (col_ptr, row_idx) = (symbolic.col_ptr(), symbolic.row_idx());
    for j in 0..n {
        let range = col_ptr[j] as usize..col_ptr[j + 1] as usize;
        for (&i, v) in row_idx[range.clone()].iter().zip(&mut values[range]) {
            let i = i as usize;
            if pinned[i] || pinned[j] {
                *v = if i == j { 1.0 } else { 0.0 };
            }
        }
    }
}

fn numbering(keep: &[bool]) -> (Vec<Option<u32>>, usize) {
    let mut k = 0u32;
    let map = keep
        .iter()
        .map(|&b| {
            b.then(|| {
                k += 1;
                k - 1
            })
        })
        .collect();
    (map, k as usize)
}

/// The heat system with `u = 0` on the boundary.
#[derive(Debug)]
struct DirichletHeat {
    /// The heat system of the active vertices with the boundary ones fixed.
    system: FixedSystem,
    /// Whether the heat is the mean of the Neumann and Dirichlet solutions
    /// ([`Boundary::Average`]) rather than the Dirichlet one alone.
    average: bool,
}

#[cfg(test)]
mod tests {
    #[test]
    fn solver_is_send_and_sync() {
        fn is<T: Send + Sync>() {}
        is::<super::HeatSolver>();
    }
}
