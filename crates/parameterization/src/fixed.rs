//! Fixed-boundary maps (Tutte 1963, harmonic, Floater's mean-value 2003): the boundary goes onto
//! a convex shape, every interior vertex is a weighted average of its neighbours.

use faer::Mat;
use faer::sparse::Triplet;
use meridian_mesh_core::TriMesh;
use meridian_operators::SparseMatrix;
use meridian_operators::laplacian::{Degenerate, edge_cotan_weights};
use meridian_operators::solver::{FillOrdering, FreeBlock, LuSolver, SpdSolver, SpdSymbolic};

use crate::boundary::{BoundaryShape, map_to_shape, shape_width};
use crate::check::patches;
use crate::error::{ParameterizationError, Result};

/// Edge weights of a fixed-boundary map.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Weights {
    /// Tutte's barycentric map: every edge weighs 1 (libigl's `harmonic(F, b, bc, 1)`).
    Uniform,
    /// Cotangent weights: the discrete harmonic map (libigl's `harmonic(V, F, b, bc, 1)`). Can be
    /// negative on obtuse meshes, so the map can fold.
    #[default]
    Cotangent,
    /// Floater's mean-value weights `(tan(α/2) + tan(β/2)) / |e|`: always positive, so the map
    /// into a convex shape is a bijection; not symmetric (solved by LU).
    MeanValue,
}

/// Maps every component's longest boundary loop onto `shape` by arc length (components side by
/// side along u) and solves for the interior with `weights`. Other boundary loops (holes) are
/// free.
///
/// ```
/// use meridian_parameterization::{fixed_boundary, BoundaryShape, Weights};
/// let disk = meridian_mesh_core::shapes::disk(1.0, 6, 24)?;
/// let uv = fixed_boundary(&disk, Weights::Uniform, &BoundaryShape::Circle)?;
/// assert_eq!(uv.len(), disk.n_vertices());
/// # Ok::<(), meridian_parameterization::ParameterizationError>(())
/// ```
///
/// # Errors
/// [`ParameterizationError::Closed`], [`ParameterizationError::NotManifold`],
/// [`ParameterizationError::BoundaryTouchesItself`],
/// [`ParameterizationError::UnreferencedVertices`], [`ParameterizationError::NotConvex`],
/// [`ParameterizationError::Operators`] for degenerate faces.
pub fn fixed_boundary(
    mesh: &TriMesh,
    weights: Weights,
    shape: &BoundaryShape,
) -> Result<Vec<[f64; 2]>> {
    // The symmetric maps' pattern work depends only on which vertices are fixed: without holes,
    // every boundary vertex. It starts on that guess beside the input checks and is kept when
    // the checks' boundary agrees (else redone), so valid disks do not wait for the checks.
    let uniform = weights == Weights::Uniform;
    let (patches, guess) = match weights {
        Weights::MeanValue => (patches(mesh), None),
        _ => rayon::join(|| patches(mesh), || Pattern::on_boundary(mesh, uniform)),
    };
    let patches = patches?;
    let step = 1.5 * shape_width(shape);
    let mut fixed = Vec::new();
    for (c, p) in patches.iter().enumerate() {
        let pos = map_to_shape(mesh, &p.boundary, shape)?;
        let du = step * c as f64;
        fixed.extend(p.boundary.iter().zip(pos).map(|(&v, q)| (v, [q[0] + du, q[1]])));
    }
    solve_fixed(mesh, weights, &fixed, guess)
}

/// The interior solve with given boundary positions `fixed` (vertex, uv): any vertex may be
/// fixed. With [`Weights::Cotangent`] or [`Weights::MeanValue`] a flat mesh whose boundary is
/// fixed at its own positions maps to itself (both reproduce linear functions).
///
/// # Errors
/// [`ParameterizationError::InvalidPins`] for an out-of-range or repeated vertex or a
/// non-finite position; [`ParameterizationError::Operators`] for degenerate faces or a singular
/// system (a component with no fixed vertex).
pub fn fixed_boundary_with(
    mesh: &TriMesh,
    weights: Weights,
    fixed: &[(u32, [f64; 2])],
) -> Result<Vec<[f64; 2]>> {
    solve_fixed(mesh, weights, fixed, None)
}

/// The interior solve for `fixed`, reusing `guess`'s pattern work when it fixed the same
/// vertices.
fn solve_fixed(
    mesh: &TriMesh,
    weights: Weights,
    fixed: &[(u32, [f64; 2])],
    guess: Option<Pattern>,
) -> Result<Vec<[f64; 2]>> {
    let is_fixed = fixed_flags(mesh, fixed)?;
    let x = match (weights, guess) {
        (Weights::MeanValue, _) => mean_value_solve(mesh, &is_fixed, fixed)?,
        (_, Some(g)) if g.is_fixed == is_fixed => g.solve(mesh, fixed)?,
        _ => Pattern::new(mesh, weights == Weights::Uniform, is_fixed).solve(mesh, fixed)?,
    };
    Ok((0..mesh.n_vertices()).map(|i| [x[(i, 0)], x[(i, 1)]]).collect())
}

/// Which vertices `fixed` fixes, after checking them.
fn fixed_flags(mesh: &TriMesh, fixed: &[(u32, [f64; 2])]) -> Result<Vec<bool>> {
    let n = mesh.n_vertices();
    let mut is_fixed = vec![false; n];
    for &(v, q) in fixed {
        let vi = v as usize;
        if vi >= n || is_fixed[vi] || !q.iter().all(|x| x.is_finite()) {
            return Err(ParameterizationError::InvalidPins(format!(
                "vertex {v} is out of range, repeated or has a non-finite position"
            )));
        }
        is_fixed[vi] = true;
    }
    Ok(is_fixed)
}

/// The symmetric maps' work that needs only the mesh and which vertices are fixed: the free
/// block and its analysis, and the edge weights (computed side by side).
struct Pattern {
    is_fixed: Vec<bool>,
    analysed: Result<(FreeBlock, SpdSymbolic)>,
    weights: Result<Vec<f64>>,
}

impl Pattern {
    /// The pattern work for the vertices flagged in `is_fixed`, with uniform or cotangent weights.
    fn new(mesh: &TriMesh, uniform: bool, is_fixed: Vec<bool>) -> Self {
        let (analysed, weights) = rayon::join(
            || analysed_block(mesh, &is_fixed),
            || match uniform {
                true => Ok(vec![1.0; mesh.edges().len()]),
                false => edge_cotan_weights(mesh, Degenerate::Error).map_err(Into::into),
            },
        );
        Self { is_fixed, analysed, weights }
    }

    /// [`Pattern::new`] with every boundary vertex (an end of an edge with one face) fixed;
    /// `None` for a closed mesh (which the checks reject).
    fn on_boundary(mesh: &TriMesh, uniform: bool) -> Option<Self> {
        let edges = mesh.edges();
        let mut is_fixed = vec![false; mesh.n_vertices()];
        for (e, &[a, b]) in edges.vertices().iter().enumerate() {
            if edges.valence(e) == 1 {
                is_fixed[a as usize] = true;
                is_fixed[b as usize] = true;
            }
        }
        is_fixed.contains(&true).then(|| Self::new(mesh, uniform, is_fixed))
    }

    /// `K_ff x_f = −K_fk x_k` with `K = −L` for the positions `fixed` of the fixed vertices,
    /// assembled on the free block directly.
    fn solve(self, mesh: &TriMesh, fixed: &[(u32, [f64; 2])]) -> Result<Mat<f64>> {
        let Self { is_fixed, analysed, weights } = self;
        let ((block, symbolic), w) = (analysed?, weights?);
        let n = mesh.n_vertices();
        let nb = mesh.vertex_neighbours();
        // Positive semi-definite, definite on the free rows once every component has a fixed vertex.
        // The factorisation plan and the values are independent: built side by side.
        let ((), values) = rayon::join(
            || symbolic.prepare(),
            || {
                block.mesh_values(
                    mesh,
                    |v| nb.edges_of(v).iter().map(|&e| w[e as usize]).sum::<f64>(),
                    |_, _, e| -w[e],
                )
            },
        );
        let mut x = Mat::<f64>::zeros(n, 2);
        for &(v, q) in fixed {
            x[(v as usize, 0)] = q[0];
            x[(v as usize, 1)] = q[1];
        }
        let mut rhs = Mat::<f64>::zeros(block.len(), 2);
        for (j, &v) in block.free().iter().enumerate() {
            for (&u, &e) in nb.of(v as usize).iter().zip(nb.edges_of(v as usize)) {
                let (u, we) = (u as usize, w[e as usize]);
                if is_fixed[u] {
                    rhs[(j, 0)] += we * x[(u, 0)];
                    rhs[(j, 1)] += we * x[(u, 1)];
                }
            }
        }
        if !block.is_empty() {
            SpdSolver::with_values(&symbolic, &values)?.solve_in_place(rhs.as_mut())?;
        }
        for (j, &v) in block.free().iter().enumerate() {
            let (a, b) = (rhs[(j, 0)], rhs[(j, 1)]);
            if !(a.is_finite() && b.is_finite()) {
                return Err(meridian_operators::OperatorsError::Singular {
                    reason: format!(
                        "non-finite map at vertex {v}: a component without fixed vertices?"
                    ),
                }
                .into());
            }
            x[(v as usize, 0)] = a;
            x[(v as usize, 1)] = b;
        }
        Ok(x)
    }
}

/// The free block of the vertices not flagged in `is_fixed` and its analysis (AMD, or nested
/// dissection on large blocks; the numeric plan is left to [`SpdSymbolic::prepare`]).
pub(crate) fn analysed_block(
    mesh: &TriMesh,
    is_fixed: &[bool],
) -> Result<(FreeBlock, SpdSymbolic)> {
    let block = FreeBlock::from_mesh(mesh, is_fixed)?;
    let symbolic = SpdSymbolic::from_pattern(block.pattern().clone(), FillOrdering::Auto)?;
    Ok((block, symbolic))
}

/// `tan(α/2)` of the angle between `a` and `b`, as `|a × b| / (|a||b| + a·b)`.
fn half_tan(a: nalgebra::Vector3<f64>, b: nalgebra::Vector3<f64>) -> f64 {
    a.cross(&b).norm() / (a.norm() * b.norm() + a.dot(&b))
}

fn mean_value_solve(
    mesh: &TriMesh,
    is_fixed: &[bool],
    fixed: &[(u32, [f64; 2])],
) -> Result<Mat<f64>> {
    let n = mesh.n_vertices();
    let mut local = vec![u32::MAX; n];
    let mut free = Vec::new();
    for v in 0..n {
        if !is_fixed[v] {
            local[v] = free.len() as u32;
            free.push(v);
        }
    }
    let mut value = vec![[0.0; 2]; n];
    for &(v, q) in fixed {
        value[v as usize] = q;
    }
    let p = mesh.positions();
    let mut t = Vec::with_capacity(mesh.n_faces() * 9);
    let mut rhs = Mat::<f64>::zeros(free.len(), 2);
    let mut degenerate = Vec::new();
    for (f, tri) in mesh.faces().iter().enumerate() {
        for k in 0..3 {
            let i = tri[k] as usize;
            if is_fixed[i] {
                continue;
            }
            let (j1, j2) = (tri[(k + 1) % 3] as usize, tri[(k + 2) % 3] as usize);
            let (e1, e2) = (p[j1] - p[i], p[j2] - p[i]);
            let h = half_tan(e1, e2);
            let r = local[i];
            for (j, e) in [(j1, e1), (j2, e2)] {
                let w = h / e.norm();
                if !w.is_finite() {
                    degenerate.push(f);
                    continue;
                }
                t.push(Triplet::new(r, r, w));
                if is_fixed[j] {
                    rhs[(r as usize, 0)] += w * value[j][0];
                    rhs[(r as usize, 1)] += w * value[j][1];
                } else {
                    t.push(Triplet::new(r, local[j], -w));
                }
            }
        }
    }
    if !degenerate.is_empty() {
        degenerate.dedup();
        return Err(
            meridian_operators::OperatorsError::DegenerateFaces { faces: degenerate }.into()
        );
    }
    let m = free.len();
    let mut x = Mat::<f64>::zeros(n, 2);
    for &(v, q) in fixed {
        x[(v as usize, 0)] = q[0];
        x[(v as usize, 1)] = q[1];
    }
    if m > 0 {
        let a = SparseMatrix::try_new_from_triplets(m, m, &t)
            .map_err(meridian_operators::OperatorsError::from)?;
        let lu = LuSolver::new(&a)?;
        let sol = lu.solve(rhs.as_ref())?;
        for (r, &v) in free.iter().enumerate() {
            x[(v, 0)] = sol[(r, 0)];
            x[(v, 1)] = sol[(r, 1)];
        }
    }
    Ok(x)
}
