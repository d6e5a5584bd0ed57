//! Spatial quantities: closest points and squared distances (libigl), signed distances with
//! pseudo-normals (libigl), first ray hits (trimesh's float64 engine) and marching cubes
//! (scikit-image). The dump side is `xtask/py/refs_spatial.py`.
//!
//! Query points and ray directions come from a splitmix64 hash of the query index on both sides
//! ([`queries`]); the stored copy is checked bit for bit (`spatial_queries`), so a drift of
//! either generator shows as a failure rather than as distance errors.
//!
//! Faces at ties: where our closest face differs from the peer's, the peer's face is accepted
//! when our own triangle routine puts it at our distance (a genuine tie), and the point compared
//! is then the closest point on the peer's face. The same holds for ray hits, with the distance to
//! the peer face's plane along the ray.

use anyhow::{Context, Result, bail};
use meridian_mesh_core::marching::{Grid, marching_cubes};
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_mesh_core::spatial::{MeshBvh, Ray, SignedDistance, closest_on_triangle};
use meridian_mesh_core::{TriMesh, geometry};

use super::reference::Quantity;
use super::{Ctx, MeshCase, Tol};

/// Number of query points (and rays) per mesh.
pub const N_QUERIES: usize = 2_000;
/// Seed of the query hash.
pub const QUERY_SEED: u64 = 20_261_212;
/// Points per axis of the marching-cubes grids.
pub const MC_DIMS: usize = 48;
const DIST: Tol = Tol::rel(1e-10);
const RAY: Tol = Tol::rel(1e-9);
const MC: Tol = Tol::rel(1e-3);

/// splitmix64 (Steele, Lea and Flood 2014), as `refs_spatial.py` computes it in numpy.
fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// `n` triples in `[0, 1)`: the top 53 bits of the hash of `QUERY_SEED + 3·(stream·n + i) + k`.
fn unit(stream: u64, n: usize) -> Vec<[f64; 3]> {
    (0..n as u64)
        .map(|i| {
            let base = QUERY_SEED.wrapping_add(3u64.wrapping_mul(stream * n as u64 + i));
            [0, 1, 2].map(|k| (splitmix64(base + k) >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0))
        })
        .collect()
}

/// Query points in the bounding box grown by 10% of its largest side, and unnormalised ray
/// directions in `[-1, 1)³`: the same numbers as `refs_spatial.py`'s `queries`.
pub fn queries(mesh: &TriMesh) -> (Vec<Point3<f64>>, Vec<Vector3<f64>>) {
    queries_n(mesh, N_QUERIES)
}

/// `n` query points and ray directions (the benchmark cases use a million).
pub fn queries_n(mesh: &TriMesh, n: usize) -> (Vec<Point3<f64>>, Vec<Vector3<f64>>) {
    let (lo, hi) = bounds(mesh);
    let pad = 0.1 * (0..3).map(|k| hi[k] - lo[k]).fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = (lo.map(|x| x - pad), hi.map(|x| x + pad));
    let p = unit(0, n)
        .into_iter()
        .map(|u| Point3::from([0, 1, 2].map(|k| lo[k] + (hi[k] - lo[k]) * u[k])))
        .collect();
    let d = unit(1, n).into_iter().map(|u| Vector3::from(u.map(|x| 2.0 * x - 1.0))).collect();
    (p, d)
}

fn bounds(mesh: &TriMesh) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in mesh.positions() {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}

/// All rows of a per-element reference (`None` when there is none); a sampled reference must
/// hold every row (as it does for the 2,000 queries).
fn reference_rows(case: &MeshCase, name: &str) -> Result<Option<Vec<f64>>> {
    let Some(Quantity::PerElement { n, width, file, index_file, .. }) =
        case.refs.quantities.get(name)
    else {
        return Ok(None);
    };
    if let Some(ix) = index_file {
        let idx = case.refs.array(ix)?;
        if idx.data.len() != *n || idx.data.iter().enumerate().any(|(i, &v)| v as usize != i) {
            bail!("{name}: sampled reference does not hold every row");
        }
    }
    let a = case.refs.array(file).with_context(|| name.to_owned())?;
    if a.data.len() != n * width {
        bail!("{name}: {} values, expected {}", a.data.len(), n * width);
    }
    Ok(Some(a.data))
}

/// Compares one area's quantities on one mesh.
pub fn validate(ctx: &mut Ctx, case: &MeshCase) -> Result<()> {
    let m = &case.mesh;
    let (p, d) = queries(m);
    let flat: Vec<[f64; 3]> = p.iter().map(|q| [q.x, q.y, q.z]).collect();
    ctx.compare_per_element("spatial_queries", case, &flat[..], Tol::exact());
    let tree = MeshBvh::new(m);
    closest(ctx, case, &tree, &p)?;
    signed(ctx, case, &p)?;
    rays(ctx, case, &tree, &p, &d)?;
    if let Some(field) = mc_field(&case.name) {
        marching(ctx, case, field)?;
    }
    Ok(())
}

fn closest(ctx: &mut Ctx, case: &MeshCase, tree: &MeshBvh, p: &[Point3<f64>]) -> Result<()> {
    let m = &case.mesh;
    // No limit: every query has a closest point.
    let ours: Vec<_> = tree.closest_points(p, None)?.into_iter().flatten().collect();
    let d2: Vec<f64> = ours.iter().map(|c| c.distance_squared).collect();
    ctx.compare_per_element("closest_sqrd", case, &d2[..], DIST);
    let ref_faces = reference_rows(case, "closest_faces")?;
    let scale = d2.iter().fold(0.0f64, |a, &b| a.max(b));
    let mut faces = Vec::with_capacity(p.len());
    let mut points = Vec::with_capacity(p.len());
    for (i, c) in ours.iter().enumerate() {
        let rf = ref_faces.as_ref().map(|r| r[i] as usize);
        match rf {
            Some(f) if f != c.face as usize && f < m.n_faces() => {
                let t = closest_on_triangle(&p[i], &m.triangle(f));
                if (t.distance_squared - c.distance_squared).abs() <= 1e-10 * scale {
                    faces.push(f as f64);
                    points.push(t.point);
                    continue;
                }
                faces.push(c.face as f64);
                points.push(c.point);
            }
            _ => {
                faces.push(c.face as f64);
                points.push(c.point);
            }
        }
    }
    ctx.compare_per_element("closest_faces", case, &faces[..], Tol::exact());
    ctx.compare_per_element("closest_points", case, &points[..], DIST);
    Ok(())
}

fn signed(ctx: &mut Ctx, case: &MeshCase, p: &[Point3<f64>]) -> Result<()> {
    let has_ref = case.refs.quantities.contains_key("signed_distance");
    match SignedDistance::new(&case.mesh) {
        Ok(sd) => {
            let s: Vec<f64> = sd.signed_distances(p)?.iter().map(|s| s.distance).collect();
            ctx.compare_per_element("signed_distance", case, &s[..], DIST);
            let sign: Vec<f64> =
                s.iter().map(|&x| if x == 0.0 { 0.0 } else { x.signum() }).collect();
            ctx.compare_per_element("signed_distance_sign", case, &sign[..], Tol::exact());
        }
        Err(e) if has_ref => {
            ctx.note(&case.name, "signed_distance", super::Status::Error, &e.to_string());
        }
        // Open or non-manifold: neither side computes a signed distance.
        Err(_) => {}
    }
    Ok(())
}

fn rays(
    ctx: &mut Ctx,
    case: &MeshCase,
    tree: &MeshBvh,
    p: &[Point3<f64>],
    d: &[Vector3<f64>],
) -> Result<()> {
    let m = &case.mesh;
    let rays: Vec<Ray> = p.iter().zip(d).map(|(o, d)| Ray::new(*o, *d)).collect();
    let hits = tree.first_hits(&rays)?;
    let dist: Vec<f64> =
        hits.iter().zip(d).map(|(h, d)| h.map_or(f64::INFINITY, |h| h.t * d.norm())).collect();
    ctx.compare_per_element("ray_hit_distance", case, &dist[..], RAY);
    let ref_faces = reference_rows(case, "ray_hit_face")?;
    let scale = dist.iter().filter(|x| x.is_finite()).fold(0.0f64, |a, &b| a.max(b));
    let faces: Vec<f64> = hits
        .iter()
        .enumerate()
        .map(|(i, h)| {
            let ours = h.map_or(-1.0, |h| h.face as f64);
            let Some(rf) = ref_faces.as_ref().map(|r| r[i]) else { return ours };
            if rf == ours || rf < 0.0 || ours < 0.0 || rf as usize >= m.n_faces() {
                return ours;
            }
            // A tie: the peer's face is hit at our distance (its plane, along the ray).
            let [a, b, c] = m.triangle(rf as usize);
            let n = (b - a).cross(&(c - a));
            let t = n.dot(&(a - p[i])) / n.dot(&d[i]);
            if (t * d[i].norm() - dist[i]).abs() <= 1e-9 * scale { rf } else { ours }
        })
        .collect();
    ctx.compare_per_element("ray_hit_face", case, &faces[..], Tol::exact());
    Ok(())
}

/// The marching-cubes field attached to a mesh's rows, as `refs_spatial.py`'s `MC_FIELDS`.
fn mc_field(mesh: &str) -> Option<&'static str> {
    match mesh {
        "icosphere3" => Some("sphere"),
        "torus_48x24" => Some("torus"),
        "spot" => Some("sdf"),
        _ => None,
    }
}

fn marching(ctx: &mut Ctx, case: &MeshCase, field: &str) -> Result<()> {
    let m = &case.mesh;
    let (lo, hi) = if field == "sdf" {
        let (lo, hi) = bounds(m);
        let pad = 0.05 * (0..3).map(|k| hi[k] - lo[k]).fold(f64::NEG_INFINITY, f64::max);
        (lo.map(|x| x - pad), hi.map(|x| x + pad))
    } else {
        ([-1.5; 3], [1.5; 3])
    };
    let spacing = Vector3::from([0, 1, 2].map(|k| (hi[k] - lo[k]) / (MC_DIMS - 1) as f64));
    let grid = Grid::new(Point3::from(lo), spacing, [MC_DIMS; 3])?;
    let values = match field {
        "sphere" => grid.sample(|p| {
            ((p.x - 0.01).powi(2) + (p.y - 0.02).powi(2) + (p.z - 0.03).powi(2)).sqrt() - 1.0
        }),
        "torus" => grid.sample(|p| {
            let q = (p.x * p.x + p.y * p.y).sqrt() - 1.0;
            (q * q + p.z * p.z).sqrt() - 0.35
        }),
        _ => {
            let sd = SignedDistance::new(m)?;
            let [nx, ny, nz] = grid.dims();
            let pts: Vec<Point3<f64>> = (0..nz)
                .flat_map(|k| (0..ny).flat_map(move |j| (0..nx).map(move |i| (i, j, k))))
                .map(|(i, j, k)| grid.point(i, j, k))
                .collect();
            sd.signed_distances(&pts)?.iter().map(|s| s.distance).collect()
        }
    };
    let mc = marching_cubes(&grid, &values, 0.0)?;
    let tag = format!("mc_{field}");
    ctx.compare_scalar(&format!("{tag}_area"), case, geometry::total_area(&mc), MC);
    ctx.compare_scalar(&format!("{tag}_volume"), case, geometry::signed_volume(&mc), MC);
    let e = mc.edges();
    let closed = (0..e.len()).all(|i| e.valence(i) == 2);
    ctx.compare_count(&format!("{tag}_closed"), case, i64::from(closed));
    let chi_name = format!("{tag}_euler_characteristic");
    if case.refs.quantities.contains_key(&chi_name) {
        let chi = mc.n_vertices() as i64 - e.len() as i64 + mc.n_faces() as i64;
        ctx.compare_count(&chi_name, case, chi);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_matches_the_published_sequence() {
        // First outputs of splitmix64 seeded with 0 (state advanced by the golden gamma).
        assert_eq!(splitmix64(0), 0xE220_A839_7B1D_CDAF);
        assert_eq!(splitmix64(0x9E37_79B9_7F4A_7C15), 0x6E78_9E6A_A1B9_65F4);
    }

    #[test]
    fn queries_fill_the_grown_box() -> Result<()> {
        let mesh = meridian_mesh_core::shapes::icosphere(2)?;
        let (p, d) = queries(&mesh);
        assert_eq!((p.len(), d.len()), (N_QUERIES, N_QUERIES));
        let (lo, hi) = bounds(&mesh);
        let pad = 0.1 * (hi[0] - lo[0]);
        assert!(p.iter().all(|q| (0..3).all(|k| q[k] >= lo[k] - pad && q[k] < hi[k] + pad)));
        assert!(d.iter().all(|v| v.iter().all(|x| (-1.0..1.0).contains(x))));
        Ok(())
    }
}
