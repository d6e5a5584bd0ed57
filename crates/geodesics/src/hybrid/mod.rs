//! The crease-aware hybrid: the heat method on nearly flat patches, exact window propagation in a
//! band along the sharp creases between them.
//!
//! # What it does
//! 1. **Barriers** ([`Barriers::creases`]): the creases by [`HybridParams::crease`], judged by
//!    their angle and their neighbourhood: above 20°, with flat flanks, in a network of at least
//!    12 creases or a chain of at least 3 strong (60°) ones ([`CreaseRule`]; see *Why this
//!    design*).
//! 2. **Patches** ([`Patches`]): the mesh cut along the barriers into connected components of
//!    faces. Cut vertices are the ends of barrier edges (and vertices shared by several patches).
//! 3. **Band**: the faces within [`HybridParams::band_rings`] rings (3 by default) of the cut
//!    vertices. Only these faces, and a small disk around the sources, see the exact method
//!    ([`HybridSolver::band_fraction`]; 57% of fandisk's faces, 12% of the beetle's).
//! 4. **Heat flow** once on the whole mesh (the factored [`crate::HeatSolver`]): the unit field
//!    `X = −∇u/|∇u|`, its divergence, and the heat distance as the first guess.
//! 5. **Source disk**: a cutoff exact propagation from the sources to
//!    [`HybridParams::source_radius`] mean edge lengths (1.5 by default; about ten vertices),
//!    where the heat method is at its worst in relative terms.
//! 6. **Rounds** ([`HybridParams::iterations`], 2 by default): an exact propagation over the band,
//!    seeded at the band's entry vertices with their current distances and at the disk's vertices
//!    with their exact ones, gives the cut vertices' distances; then every patch solves the heat
//!    method's Poisson step `L φ = ∇·X` with its cut vertices pinned (Dirichlet) at those values
//!    and the disk's vertices imposed as constraints. The patch solves give new entry values for
//!    the next round: each round carries precise values one patch further from the sources.
//! 7. **Stitch**: one value per input vertex: the disk's exact values, then the band values (cut
//!    vertices are pinned, so all their patches agree), then each patch's Poisson value.
//!
//! # Why this design
//! - *Heat flow on the whole mesh, Poisson per patch.* A patch that does not hold the source has
//!   no heat of its own, and a heat flow confined to a patch (Neumann at its cuts) would bend its
//!   gradient along the cut. The flow itself is intrinsic and crosses a crease unharmed; what the
//!   pins change is the *integration* of `X`: the plain method integrates it once over the whole
//!   mesh and fixes it by one global shift, so its error accumulates across the (often badly
//!   shaped) crease triangles of CAD meshes. Pinning the cut vertices at band values resets that
//!   error on every patch.
//! - *Exact propagation in a band, seeded from the patches*, rather than along the barrier edges
//!   alone: windows run along and across the crease, so the distance near a crease is a true
//!   shortest path from the band's entries (where the distance is smooth and heat-accurate) rather
//!   than an interpolation; the error made inside the band by the heat method disappears. Seeding
//!   entry *vertices* as pseudo-sources approximates the incoming front by circles from points a
//!   mesh edge apart, an overestimate of order `h²/r` at distance `r`; the band's rings keep `r`
//!   above `h` at the cuts.
//! - *Iterating* instead of one pass: the band's entries on the far side of a patch depend on that
//!   patch's pins; a second round carries the precise values across the chain of patches. Each
//!   round is one band propagation, whose cost per face is that of the full exact method, so the
//!   exact part costs about `rounds × band fraction` of a full exact solve: 2 rounds (fandisk,
//!   mean relative error near creases at 30°: 0.60%, 0.48%, 0.41% after 1, 2, 3 rounds; heat
//!   1.18%) keep that product below 1 on the CAD meshes.
//! - *Creases judged by their neighbourhood, not by the angle alone.* The first rule (dihedral
//!   above 60°, chains of at least 12 edges, [`CreaseRule::angle_only`]) was chosen between
//!   fandisk, whose creases are nearly all sharper than 60°, and organic meshes, whose 30°–60°
//!   dihedral angles are coarse tessellation (at 30° the cow had 1477 barrier edges and a band
//!   over 97% of its faces). It found nothing on machined parts whose edges are bevels (45°)
//!   meeting at corners, or whose drilled holes have rims of 8 edges, and the hybrid was then
//!   silently the heat method. A crease differs from a bend by its flanks: beside it the faces
//!   are flat. Requiring flat flanks lets the angle go down to 20° (fandisk 863 creases, the
//!   beetle 343, a bevelled cube all of them) while the cow keeps 12 and spot, the armadillo and
//!   the noisy bust none; strong creases keep short chains, so hole rims stay. The counts and
//!   the errors, old rule against new, are in `docs/geodesics.md`.
//! - *Factor once*: every patch's `−L` is factored once with its cut vertices as the known rows
//!   ([`MinQuadWithFixed`](meridian_operators::solver::MinQuadWithFixed)); the source disk's
//!   constraints change with the sources, so they are Lagrange multipliers solved with the same
//!   factorisation (one column per constrained vertex, computed once per source set, not per
//!   round) and a small dense system. Each column costs a patch solve, which is why the disk is
//!   small (1.5 mean edge lengths: at 3, its ~30 columns were most of the time on meshes with a
//!   small band; the timings are in `docs/geodesics.md`).
//! - Not a full exact solve: the exact part covers the band and the disk, and a patch interior
//!   is never propagated through exactly.
//!
//! Where it pays and where it does not (per-mesh timings and errors near the creases, measured
//! with the `hybrid_report` example): `docs/geodesics.md`. In short, the hybrid removes most of
//! the heat method's error along sharp creases at a fraction of the exact method's time on CAD-like
//! meshes; where the band holds a large share of the faces (a teapot, a finely subdivided cube)
//! the exact method is already fast and the hybrid saves little, because the band propagation
//! costs as much per face as the full exact method.
//!
//! Without any barrier (a sphere, or a crease angle above every dihedral angle) the hybrid *is* the
//! heat method (same values, no disk, no band). Components without a source get `f64::INFINITY`.
//! Non-manifold edges are always cut (treated as barriers) and pinched vertices are cut vertices,
//! so non-manifold meshes work. The Laplacian is the cotangent one (the intrinsic Delaunay
//! triangulation flips edges across the cuts): [`LaplacianKind::IntrinsicDelaunay`] is rejected;
//! degenerate faces are rejected as by the heat and exact methods.

mod band;
mod barrier;
mod crease;
mod patches;
mod poisson;

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use rayon::prelude::*;

pub use barrier::{Barriers, barrier_edges};
pub use crease::CreaseRule;
pub use patches::{Patch, Patches};

use crate::error::{GeodesicsError, Result};
use crate::exact::{ExactGeodesics, ExactParams};
use crate::heat::{HeatParams, HeatSolver, LaplacianKind};
use crate::point::SurfacePoint;

use band::Band;
use poisson::PatchPoisson;

/// Settings of the crease-aware hybrid.
#[derive(Clone, Debug, PartialEq)]
pub struct HybridParams {
    /// Which edges are creases, i.e. barriers: by their dihedral angle, the flatness of their
    /// flanks and the network they belong to ([`CreaseRule`]).
    pub crease: CreaseRule,
    /// Rings of faces around the cut vertices where the exact propagation runs (at least 1).
    pub band_rings: u32,
    /// Rounds of band propagation and patch solves (at least 1). Each round carries the exact
    /// band values one patch further from the sources.
    pub iterations: u32,
    /// Radius, in mean edge lengths, of the disk around the sources where distances are computed
    /// exactly (a cutoff exact propagation) and imposed on the patch solve. 0 keeps only the
    /// sources themselves. Every disk vertex is one extra column of its patch's solve and one row
    /// of a dense system, so keep the disk to a few dozen vertices.
    pub source_radius: f64,
    /// The heat method's settings (time step, boundary conditions, mass); the Laplacian must be
    /// the cotangent one.
    pub heat: HeatParams,
}

impl Default for HybridParams {
    fn default() -> Self {
        Self {
            crease: CreaseRule::default(),
            band_rings: 3,
            iterations: 2,
            source_radius: 1.5,
            heat: HeatParams::default(),
        }
    }
}

/// A factored crease-aware hybrid, reusable for any number of source sets from any thread.
///
/// ```
/// use meridian_geodesics::hybrid::{HybridParams, HybridSolver};
/// use meridian_geodesics::{SurfacePoint, exact_distance, heat_distance};
/// // A cube with 8 × 8 squares per side: its 12 edges are 90° creases.
/// let cube = meridian_mesh_core::subdivide::midpoint_n(&meridian_mesh_core::shapes::cube()?, 3)?;
/// let hybrid = HybridSolver::new(&cube, &HybridParams::default())?;
/// assert_eq!(hybrid.barriers().len(), 12 * 8);
/// let d = hybrid.distance(&[SurfacePoint::Vertex(0)])?;
/// assert_eq!(d[0], 0.0);
/// let exact = exact_distance(&cube, &[0])?;
/// let heat = heat_distance(&cube, &[0])?;
/// let mean_err = |x: &[f64]| x.iter().zip(&exact).map(|(a, b)| (a - b).abs()).sum::<f64>() / 386.0;
/// assert!(mean_err(&d) < mean_err(&heat));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct HybridSolver {
    n_vertices: usize,
    faces: Vec<[u32; 3]>,
    positions: Vec<Point3<f64>>,
    edge_first: Vec<([u32; 2], u32)>,
    heat: HeatSolver,
    barriers: Barriers,
    patches: Patches,
    poisson: Vec<Option<PatchPoisson>>,
    band: Option<Band>,
    iterations: u32,
    exact: ExactGeodesics,
    /// Radius of the exact disk around the sources, in the mesh's units.
    disk_radius: f64,
    /// Patch of every vertex that is not a cut vertex (`u32::MAX` for unreferenced vertices).
    vertex_patch: Vec<u32>,
}

impl HybridSolver {
    /// Detects the barriers, cuts the patches, builds the band and factors the heat flow and every
    /// patch's Poisson problem.
    ///
    /// # Errors
    /// [`GeodesicsError::InvalidParameter`] for a crease rule angle outside its range, zero rings or
    /// iterations, or the intrinsic Delaunay Laplacian; otherwise as [`HeatSolver::new`]
    /// (degenerate faces, failed factorisations).
    pub fn new(mesh: &TriMesh, params: &HybridParams) -> Result<Self> {
        if params.band_rings == 0 {
            return Err(GeodesicsError::InvalidParameter {
                name: "band_rings",
                reason: "must be at least 1".into(),
            });
        }
        if params.iterations == 0 {
            return Err(GeodesicsError::InvalidParameter {
                name: "iterations",
                reason: "must be at least 1".into(),
            });
        }
        if params.heat.laplacian != LaplacianKind::Cotan {
            return Err(GeodesicsError::InvalidParameter {
                name: "heat.laplacian",
                reason: "the hybrid needs the cotangent Laplacian (the intrinsic Delaunay one \
                         flips edges across the cuts)"
                    .into(),
            });
        }
        if !(params.source_radius >= 0.0 && params.source_radius.is_finite()) {
            return Err(GeodesicsError::InvalidParameter {
                name: "source_radius",
                reason: format!("must be non-negative and finite, got {}", params.source_radius),
            });
        }
        let barriers = Barriers::creases(mesh, &params.crease)?;
        let heat = HeatSolver::new(mesh, &params.heat)?;
        let patches = Patches::new(mesh, &barriers);
        let poisson = patches
            .patches
            .par_iter()
            .map(|p| PatchPoisson::new(mesh, p, &patches.is_cut))
            .collect::<Result<Vec<_>>>()?;
        let band = Band::new(mesh, &patches.is_cut, params.band_rings)?;
        let edges = mesh.edges();
        let pos = mesh.positions();
        let mean_edge = edges
            .vertices()
            .iter()
            .map(|&[a, b]| (pos[a as usize] - pos[b as usize]).norm())
            .sum::<f64>()
            / edges.len().max(1) as f64;
        let mut vertex_patch = vec![u32::MAX; mesh.n_vertices()];
        for (f, t) in mesh.faces().iter().enumerate() {
            for &v in t {
                vertex_patch[v as usize] = patches.face_patch[f];
            }
        }
        let edge_first = (0..edges.len())
            .map(|e| (edges.vertices()[e], edges.faces_of(e).first().copied().unwrap_or(0)))
            .collect();
        Ok(Self {
            n_vertices: mesh.n_vertices(),
            faces: mesh.faces().to_vec(),
            positions: mesh.positions().to_vec(),
            edge_first,
            heat,
            barriers,
            patches,
            poisson,
            band,
            iterations: params.iterations,
            exact: ExactGeodesics::new(mesh)?,
            disk_radius: params.source_radius * mean_edge,
            vertex_patch,
        })
    }

    /// The barrier edges.
    pub fn barriers(&self) -> &Barriers {
        &self.barriers
    }

    /// The patch decomposition.
    pub fn patches(&self) -> &Patches {
        &self.patches
    }

    /// Faces of the band, where the exact propagation runs (input face indices, ascending).
    pub fn band_faces(&self) -> &[u32] {
        self.band.as_ref().map_or(&[], |b| &b.faces)
    }

    /// Fraction of the mesh's faces in the band: the share of the surface the exact part touches.
    pub fn band_fraction(&self) -> f64 {
        self.band_faces().len() as f64 / self.faces.len().max(1) as f64
    }

    /// The underlying heat method (the same time step and factorisations).
    pub fn heat(&self) -> &HeatSolver {
        &self.heat
    }

    /// Distances from one source set (vertices, face points or edge points).
    ///
    /// # Errors
    /// [`GeodesicsError::EmptySources`], out-of-range or invalid points, isolated source vertices.
    pub fn distance(&self, sources: &[SurfacePoint]) -> Result<Vec<f64>> {
        let sources = self.normalise(sources)?;
        let (mut d, div) = {
            let (mut d, mut div) = self.heat.distances_and_divergences(&[&sources])?;
            (d.remove(0), div.remove(0))
        };
        let Some(band) = &self.band else {
            return Ok(d);
        };
        let points: Vec<(u32, [f64; 3])> = sources
            .iter()
            .filter_map(|s| match *s {
                SurfacePoint::Face { face, bary } => Some((face, bary)),
                _ => None,
            })
            .collect();
        // Exact distances in a small disk around the sources (a cutoff propagation: its work is
        // proportional to the disk's area).
        let disk = self
            .exact
            .propagate(
                &sources,
                &ExactParams { max_distance: Some(self.disk_radius), ..Default::default() },
            )?
            .into_distances();
        let known: Vec<(u32, f64)> = disk
            .iter()
            .enumerate()
            .filter(|(_, x)| x.is_finite())
            .map(|(v, &x)| (v as u32, x))
            .collect();
        let constraints = self.constraints(&known, &points);
        let lagrange = self
            .patches
            .patches
            .par_iter()
            .zip(&self.poisson)
            .zip(&constraints)
            .map(|((patch, pp), cons)| match pp {
                Some(pp) => pp.lagrange(patch.vertices.len(), cons),
                None => Ok(None),
            })
            .collect::<Result<Vec<_>>>()?;
        let is_cut = &self.patches.is_cut;
        let mut band_d = Vec::new();
        for _ in 0..self.iterations {
            band_d = band.solve(&d, &known, &points);
            for (i, &v) in band.vertices.iter().enumerate() {
                if is_cut[v as usize] && band_d[i].is_finite() {
                    d[v as usize] = band_d[i];
                }
            }
            let solved = self
                .patches
                .patches
                .par_iter()
                .zip(&self.poisson)
                .zip(&lagrange)
                .map(|((patch, pp), lg)| match pp {
                    Some(pp) => pp.solve(patch, &div, &d, lg.as_ref()).map(|x| x.map(|x| (pp, x))),
                    None => Ok(None),
                })
                .collect::<Result<Vec<_>>>()?;
            for (patch, sol) in self.patches.patches.iter().zip(&solved) {
                if let Some((pp, x)) = sol {
                    for (i, &v) in patch.vertices.iter().enumerate() {
                        if !pp.is_pinned(i) {
                            d[v as usize] = x[i];
                        }
                    }
                }
            }
        }
        for (i, &v) in band.vertices.iter().enumerate() {
            if band_d[i].is_finite() {
                d[v as usize] = band_d[i];
            }
        }
        for &(v, x) in &known {
            d[v as usize] = x;
        }
        Ok(d)
    }

    /// Distances from several source sets, one field per set, solved in parallel over the sets
    /// (each result equals [`HybridSolver::distance`] of its set).
    ///
    /// # Errors
    /// As [`HybridSolver::distance`], for the first failing set.
    pub fn distances(&self, sets: &[&[SurfacePoint]]) -> Result<Vec<Vec<f64>>> {
        sets.par_iter().map(|s| self.distance(s)).collect()
    }

    /// Edge points become points of the edge's first face; the rest is validated by the heat
    /// solver.
    fn normalise(&self, sources: &[SurfacePoint]) -> Result<Vec<SurfacePoint>> {
        sources
            .iter()
            .map(|s| match *s {
                SurfacePoint::Edge { edge, t } => {
                    let &([a, b], f) = self.edge_first.get(edge as usize).ok_or(
                        GeodesicsError::EdgeOutOfRange {
                            index: edge,
                            n_edges: self.edge_first.len(),
                        },
                    )?;
                    if !(0.0..=1.0).contains(&t) {
                        return Err(GeodesicsError::InvalidBarycentric {
                            face: edge,
                            bary: [1.0 - t, t, 0.0],
                        });
                    }
                    let bary = self.faces[f as usize].map(|v| {
                        if v == a {
                            1.0 - t
                        } else if v == b {
                            t
                        } else {
                            0.0
                        }
                    });
                    Ok(SurfacePoint::Face { face: f, bary })
                }
                other => Ok(other),
            })
            .collect()
    }

    /// Per patch, the point constraints on its free vertices: the exact disk around the sources
    /// and the corners of face-point sources (straight-line distances within the face).
    fn constraints(
        &self,
        known: &[(u32, f64)],
        points: &[(u32, [f64; 3])],
    ) -> Vec<Vec<(u32, f64)>> {
        let mut out: Vec<Vec<(u32, f64)>> = vec![Vec::new(); self.patches.patches.len()];
        let is_cut = &self.patches.is_cut;
        let mut push = |v: u32, g: f64| {
            let p = self.vertex_patch[v as usize];
            if is_cut[v as usize] || p == u32::MAX {
                return;
            }
            let p = p as usize;
            let Some(i) = self.patches.patches[p].local(v) else { return };
            match out[p].iter_mut().find(|(j, _)| *j == i as u32) {
                Some(c) => c.1 = c.1.min(g),
                None => out[p].push((i as u32, g)),
            }
        };
        for &(v, x) in known {
            push(v, x);
        }
        for &(f, bary) in points {
            let t = self.faces[f as usize];
            let p: Vector3<f64> =
                (0..3).map(|k| self.positions[t[k] as usize].coords * bary[k]).sum();
            for &c in &t {
                push(c, (self.positions[c as usize].coords - p).norm());
            }
        }
        out
    }

    /// Number of vertices of the input mesh.
    pub fn n_vertices(&self) -> usize {
        self.n_vertices
    }
}

/// One-off hybrid distances from vertex sources with default settings.
///
/// # Errors
/// As [`HybridSolver::new`] and [`HybridSolver::distance`].
pub fn hybrid_distance(mesh: &TriMesh, sources: &[u32]) -> Result<Vec<f64>> {
    let s: Vec<SurfacePoint> = sources.iter().map(|&v| SurfacePoint::Vertex(v)).collect();
    HybridSolver::new(mesh, &HybridParams::default())?.distance(&s)
}

#[cfg(test)]
mod tests {
    #[test]
    fn solver_is_send_and_sync() {
        fn is<T: Send + Sync>() {}
        is::<super::HybridSolver>();
    }
}
