//! Which sharp edges are creases: the hybrid's barrier rule, judging an edge by its dihedral
//! angle *and* by its neighbourhood.
//!
//! An angle alone cannot tell the creases of a part from the bends of a coarse organic
//! tessellation: a bevelled part's creases are 45° or less, while a cow has hundreds of edges
//! between 20° and 60°. What differs is the surface around them: beside a crease the faces are
//! flat, beside a bend of a curved surface the neighbouring edges bend too. So an edge is a
//! crease when
//!
//! 1. its dihedral angle exceeds [`CreaseRule::angle`], and
//! 2. its **flanks are flat**: the median absolute dihedral angle of the four other edges of its
//!    two faces is at most [`CreaseRule::flank_angle`] (on fandisk that median is below 0.5° for
//!    90% of the edges above 20°; on the cow it is above 7° for three quarters of them). An edge
//!    at least [`CreaseRule::strong_angle`] sharp also passes when each of its two faces has one
//!    flat other edge, as on a coarse CAD triangulation whose every triangle touches two
//!    creases (the 12 triangles of a plain cube); and
//! 3. it belongs to a **network** worth cutting along: the creases connected to it through
//!    shared vertices (chains meeting at corners, or continuing along a feature line) hold at
//!    least [`CreaseRule::min_network`] edges, or it is strong and its strong edges form a chain
//!    of at least [`CreaseRule::min_strong_chain`] (a drilled hole's rim of 8 edges, a short
//!    notch). A lone sharp edge cuts no patch off, yet would widen the exact band.
//!
//! Edges shared by three or more faces are always barriers (cutting there keeps every patch
//! edge-manifold); boundary edges never are. The rule of the first hybrid (the angle alone, then
//! networks of at least 12 edges) is [`CreaseRule::angle_only`].

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::geometry::dihedral_angles;
use meridian_mesh_core::topology::UnionFind;

use super::barrier::Barriers;
use crate::error::{GeodesicsError, Result};

/// How the hybrid picks its barrier edges (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct CreaseRule {
    /// Dihedral angle, in degrees, above which an edge may be a crease. In `[0, 180)`.
    pub angle: f64,
    /// Largest median dihedral angle, in degrees, of the four edges flanking a crease. 180 turns
    /// the flank test off.
    pub flank_angle: f64,
    /// Dihedral angle, in degrees, from which a crease is strong: it passes the flank test with
    /// one flat edge per face, and keeps short chains (`f64::INFINITY`: no edge is strong).
    pub strong_angle: f64,
    /// Crease networks (creases connected through shared vertices) with fewer edges are dropped,
    /// except their strong chains (0 or 1 keeps every crease).
    pub min_network: usize,
    /// Strong chains (strong creases connected through shared vertices) of at least this many
    /// edges are kept in any network.
    pub min_strong_chain: usize,
}

impl Default for CreaseRule {
    /// 20°, flanks within 5°, strong from 60°, networks of 12 edges, strong chains of 3: on the
    /// dev meshes this keeps fandisk's 863 creases (688 at 60° alone), the beetle's panels and the
    /// bevels and holes of machined parts, and no edge of spot, the armadillo, fertility or the
    /// noisy Max Planck bust (`docs/geodesics.md` has the counts and the errors).
    fn default() -> Self {
        Self {
            angle: 20.0,
            flank_angle: 5.0,
            strong_angle: 60.0,
            min_network: 12,
            min_strong_chain: 3,
        }
    }
}

impl CreaseRule {
    /// The angle alone, then networks of at least `min_network` edges: the hybrid's first rule
    /// (`angle_only(60.0, 12)`), kept for comparisons. It finds nothing on a part whose creases
    /// are bevels below `angle`.
    pub fn angle_only(angle: f64, min_network: usize) -> Self {
        Self {
            angle,
            flank_angle: 180.0,
            strong_angle: f64::INFINITY,
            min_network,
            min_strong_chain: 0,
        }
    }

    fn check(&self) -> Result<()> {
        let bad = |name: &'static str, reason: String| {
            Err(GeodesicsError::InvalidParameter { name, reason })
        };
        if !(0.0..180.0).contains(&self.angle) {
            return bad("crease_angle", format!("must be in [0°, 180°), got {}°", self.angle));
        }
        if !(0.0..=180.0).contains(&self.flank_angle) {
            return bad(
                "flank_angle",
                format!(
                    "must be in [0°, 180°] (180 turns the test off), got {}°",
                    self.flank_angle
                ),
            );
        }
        if self.strong_angle.is_nan() || self.strong_angle < 0.0 {
            return bad(
                "strong_angle",
                format!("must be non-negative (infinity: none), got {}°", self.strong_angle),
            );
        }
        Ok(())
    }
}

impl Barriers {
    /// The creases of `mesh` by `rule` (see the module docs).
    ///
    /// ```
    /// use meridian_geodesics::hybrid::{Barriers, CreaseRule};
    /// // 45° bevels and 60° corners: 24 · (8 − 1) crease edges; the angle alone at 60° finds
    /// // only the corners' short chains, and drops them.
    /// let part = meridian_mesh_core::shapes::bevelled_cube(8, 1)?;
    /// assert_eq!(Barriers::creases(&part, &CreaseRule::default())?.len(), 24 * 7);
    /// assert!(Barriers::creases(&part, &CreaseRule::angle_only(60.0, 12))?.is_empty());
    /// # Ok::<(), meridian_geodesics::GeodesicsError>(())
    /// ```
    ///
    /// # Errors
    /// [`GeodesicsError::InvalidParameter`] for an angle outside its range.
    pub fn creases(mesh: &TriMesh, rule: &CreaseRule) -> Result<Self> {
        rule.check()?;
        let edges = mesh.edges();
        // Angle between the face normals, 0 for boundary edges (they never cut) and zero-area faces.
        let angle: Vec<f64> = dihedral_angles(mesh)
            .into_iter()
            .map(|t| t.map_or(0.0, |t| t.abs().to_degrees()))
            .collect();
        let non_manifold = |e: usize| edges.faces_of(e).len() > 2;
        let strong = |e: usize| angle[e] >= rule.strong_angle;
        let flanked = |e: usize| {
            let [f, g] = *edges.faces_of(e) else { return false };
            let others = |f: u32| {
                let t = edges.face_edges()[f as usize];
                let mut o = t.iter().filter(|&&x| x as usize != e).map(|&x| angle[x as usize]);
                let (a, b) = (o.next().unwrap_or(0.0), o.next().unwrap_or(0.0));
                (a.min(b), a.max(b))
            };
            let ((a0, a1), (b0, b1)) = (others(f), others(g));
            let mut four = [a0, a1, b0, b1];
            four.sort_by(f64::total_cmp);
            let median = 0.5 * (four[1] + four[2]);
            median <= rule.flank_angle
                || (strong(e) && a0 <= rule.flank_angle && b0 <= rule.flank_angle)
        };
        let candidates: Vec<usize> = (0..edges.len())
            .filter(|&e| non_manifold(e) || (angle[e] > rule.angle && flanked(e)))
            .collect();
        let network = edge_counts(mesh, &candidates, |_| true);
        let chain = edge_counts(mesh, &candidates, strong);
        let kept = candidates
            .iter()
            .copied()
            .filter(|&e| {
                non_manifold(e)
                    || network[e] >= rule.min_network
                    || (strong(e) && chain[e] >= rule.min_strong_chain)
            })
            .map(|e| e as u32)
            .collect();
        Ok(Barriers::from_edges(mesh, kept))
    }
}

/// For each edge of `list` that passes `keep`, the number of edges of `list` passing `keep` in
/// its component (components of those edges through shared vertices); 0 elsewhere.
pub(super) fn edge_counts(
    mesh: &TriMesh,
    list: &[usize],
    keep: impl Fn(usize) -> bool,
) -> Vec<usize> {
    let edges = mesh.edges();
    let mut uf = UnionFind::new(mesh.n_vertices());
    for &e in list.iter().filter(|&&e| keep(e)) {
        let [a, b] = edges.vertices()[e];
        uf.union(a, b);
    }
    let mut per_root = vec![0usize; mesh.n_vertices()];
    for &e in list.iter().filter(|&&e| keep(e)) {
        per_root[uf.find(edges.vertices()[e][0]) as usize] += 1;
    }
    let mut out = vec![0usize; edges.len()];
    for &e in list.iter().filter(|&&e| keep(e)) {
        out[e] = per_root[uf.find(edges.vertices()[e][0]) as usize];
    }
    out
}
