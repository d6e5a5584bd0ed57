//! Checks and parallel evaluation shared by every method.

use nalgebra::Point3;
use rayon::prelude::*;

use crate::error::{InsideOutsideError, Result};

/// Fails on the first query with a NaN or infinite coordinate.
pub(crate) fn check_queries(queries: &[Point3<f64>]) -> Result<()> {
    match queries.iter().position(|q| !(q.x.is_finite() && q.y.is_finite() && q.z.is_finite())) {
        Some(index) => Err(InsideOutsideError::NonFiniteQuery { index }),
        None => Ok(()),
    }
}

/// Queries per rayon task: large enough to amortise scheduling, small enough to balance.
const QUERY_CHUNK: usize = 256;

/// `f` at every query, in parallel; each value depends on its query only, so the output is the
/// same for any thread count.
pub(crate) fn map_queries<F>(queries: &[Point3<f64>], f: F) -> Result<Vec<f64>>
where
    F: Fn([f64; 3]) -> f64 + Sync,
{
    check_queries(queries)?;
    let mut out = vec![0.0; queries.len()];
    out.par_chunks_mut(QUERY_CHUNK).zip(queries.par_chunks(QUERY_CHUNK)).for_each(|(o, q)| {
        for (o, q) in o.iter_mut().zip(q) {
            *o = f([q.x, q.y, q.z]);
        }
    });
    Ok(out)
}
