//! Checks and parallel evaluation shared by every method.

use meridian_mesh_core::spatial::{MortonGrid, morton_order, morton_points};
use nalgebra::Point3;
use rayon::prelude::*;

use crate::error::{InsideOutsideError, Result};

/// Fails on the first query with a NaN or infinite coordinate, or one beyond the safe range of
/// `mesh_core::geometry::range` (the mesh layer's error, as [`InsideOutsideError::Mesh`]).
pub(crate) fn check_queries(queries: &[Point3<f64>]) -> Result<()> {
    match queries.iter().position(|q| !(q.x.is_finite() && q.y.is_finite() && q.z.is_finite())) {
        Some(index) => Err(InsideOutsideError::NonFiniteQuery { index }),
        None => Ok(meridian_mesh_core::geometry::range::check_queries(queries)?),
    }
}

/// Queries per rayon task: large enough to amortise scheduling, small enough to balance.
const QUERY_CHUNK: usize = 256;

/// Below this many queries they are evaluated in input order; above, in Morton order.
const SORT_FROM: usize = 4096;

/// `f` at every query, in parallel; each value depends on its query only, so the output is the
/// same for any thread count. Large batches are evaluated in Morton (Z-curve) order, so that
/// consecutive queries walk the same part of a hierarchy and find it in cache.
pub(crate) fn map_queries<F>(queries: &[Point3<f64>], f: F) -> Result<Vec<f64>>
where
    F: Fn([f64; 3]) -> f64 + Sync,
{
    check_queries(queries)?;
    if queries.len() < SORT_FROM {
        let mut out = vec![0.0; queries.len()];
        out.par_chunks_mut(QUERY_CHUNK).zip(queries.par_chunks(QUERY_CHUNK)).for_each(|(o, q)| {
            for (o, q) in o.iter_mut().zip(q) {
                *o = f([q.x, q.y, q.z]);
            }
        });
        return Ok(out);
    }
    let order = morton_order(queries, MortonGrid::PerAxis);
    let sorted: Vec<f64> = order
        .par_chunks(QUERY_CHUNK)
        .flat_map_iter(|c| {
            c.iter().map(|&i| {
                let q = &queries[i as usize];
                f([q.x, q.y, q.z])
            })
        })
        .collect();
    let mut out = vec![0.0; queries.len()];
    for (&i, v) in order.iter().zip(sorted) {
        out[i as usize] = v;
    }
    Ok(out)
}

/// Queries per block of [`map_blocks`].
pub(crate) const BLOCK: usize = 16;

/// `f` over blocks of up to [`BLOCK`] queries (consecutive in Z-order for large batches, see
/// [`morton_points`], which carries the points with their keys), writing one value per query. Blocks are fixed slices of a total order,
/// so the output is the same for any thread count.
pub(crate) fn map_blocks<F>(queries: &[Point3<f64>], f: F) -> Result<Vec<f64>>
where
    F: Fn(&[[f64; 3]], &mut [f64]) + Sync,
{
    check_queries(queries)?;
    let mut out = vec![0.0; queries.len()];
    if queries.len() < SORT_FROM {
        out.par_chunks_mut(QUERY_CHUNK).zip(queries.par_chunks(QUERY_CHUNK)).for_each(|(o, qs)| {
            let mut q = [[0.0; 3]; BLOCK];
            for (o, qs) in o.chunks_mut(BLOCK).zip(qs.chunks(BLOCK)) {
                for (q, p) in q.iter_mut().zip(qs) {
                    *q = [p.x, p.y, p.z];
                }
                f(&q[..qs.len()], o);
            }
        });
        return Ok(out);
    }
    let keyed = morton_points(queries);
    let mut sorted = vec![0.0; queries.len()];
    sorted.par_chunks_mut(QUERY_CHUNK).zip(keyed.par_chunks(QUERY_CHUNK)).for_each(|(o, ks)| {
        let mut q = [[0.0; 3]; BLOCK];
        for (o, ks) in o.chunks_mut(BLOCK).zip(ks.chunks(BLOCK)) {
            for (q, k) in q.iter_mut().zip(ks) {
                *q = k.p;
            }
            f(&q[..ks.len()], o);
        }
    });
    for (k, v) in keyed.iter().zip(sorted) {
        out[k.index as usize] = v;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sorted_evaluation_keeps_input_order() {
        let q: Vec<Point3<f64>> =
            (0..10_000).map(|i| Point3::new((i * 7919 % 10007) as f64, i as f64, 0.5)).collect();
        let out = map_queries(&q, |p| p[0] + 1e-6 * p[1]).expect("finite");
        for (o, p) in out.iter().zip(&q) {
            assert_eq!(*o, p.x + 1e-6 * p.y);
        }
    }
}
