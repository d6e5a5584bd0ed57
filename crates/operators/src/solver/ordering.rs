//! Fill-reducing orderings for sparse Cholesky: nested dissection for mesh-like graphs.
//!
//! George's automatic nested dissection: a connected graph is split by one level of a
//! breadth-first level structure rooted at a pseudo-peripheral vertex (a ring across a mesh),
//! the two sides are ordered recursively and the separator last, so that eliminating one side
//! never fills the other. Separator vertices touching one side only are moved to it. Small
//! pieces are ordered by faer's approximate minimum degree. On mesh Laplacians this is several
//! times cheaper to compute than AMD on the whole graph and gives a factor with less fill and
//! fewer flops; the two halves of every split are independent subtrees of the elimination tree.
//!
//! Deterministic: every choice depends on the graph alone (ties broken by index), and the two
//! halves, ordered on separate threads, write disjoint ranges of the permutation.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::SymbolicSparseColMatRef;
use faer::sparse::linalg::amd;

use crate::error::{OperatorsError, Result};

/// Pieces up to this many vertices are ordered by minimum degree.
const LEAF: usize = 1_000;
/// Restarts of the pseudo-peripheral search.
const PERIPHERAL_TRIES: usize = 2;

/// Pieces from this size on order their two halves in parallel.
const PAR_MIN: usize = 20_000;

/// A fill-reducing permutation `(fwd, inv)` of the symmetric pattern `a` (either triangle or
/// both; the diagonal is ignored) by nested dissection, in faer's convention: row `i` of the
/// permuted matrix is row `fwd[i]` of `a`, and `inv[fwd[i]] = i`. Pass it to faer as
/// `SymmetricOrdering::Custom(PermRef::new_checked(&fwd, &inv, n))`.
///
/// # Errors
/// [`OperatorsError::LengthMismatch`] for a non-square pattern,
/// [`OperatorsError::Resource`] when the minimum-degree scratch cannot be allocated.
pub fn nested_dissection(a: SymbolicSparseColMatRef<'_, u32>) -> Result<(Vec<u32>, Vec<u32>)> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(OperatorsError::LengthMismatch {
            what: "square pattern columns",
            expected: n,
            got: a.ncols(),
        });
    }
    let g = Graph::symmetrised(a);
    let mut fwd = vec![0u32; n];
    let ids: Vec<u32> = (0..n as u32).collect();
    if n > 0 {
        dissect(g, ids, &mut fwd, 0)?;
    }
    let mut inv = vec![0u32; n];
    for (i, &f) in fwd.iter().enumerate() {
        inv[f as usize] = i as u32;
    }
    Ok((fwd, inv))
}

/// A fill-reducing permutation `(fwd, inv)` of the symmetric pattern `a` (as for
/// [`nested_dissection`]) that orders the unknowns flagged in `last` after all the others, in
/// increasing index order, and the others by faer's approximate minimum degree on the graph
/// they induce (by [`nested_dissection`] from 200,000 of them). Eliminating the
/// others first leaves the Schur complement of the flagged ones as the factor's trailing block
/// (see [`super::SpdSolver::trailing_schur`]).
///
/// # Errors
/// [`OperatorsError::LengthMismatch`] for a non-square pattern or a `last` of another
/// length, [`OperatorsError::Resource`] when the minimum-degree scratch cannot be allocated.
pub fn order_last(
    a: SymbolicSparseColMatRef<'_, u32>,
    last: &[bool],
) -> Result<(Vec<u32>, Vec<u32>)> {
    let n = a.nrows();
    for (what, got) in [("square pattern columns", a.ncols()), ("flags of unknowns", last.len())] {
        if got != n {
            return Err(OperatorsError::LengthMismatch { what, expected: n, got });
        }
    }
    let mut local = vec![u32::MAX; n];
    let kept: Vec<u32> = (0..n as u32).filter(|&j| !last[j as usize]).collect();
    for (k, &j) in kept.iter().enumerate() {
        local[j as usize] = k as u32;
    }
    // The induced pattern: local indices increase with the original ones, so rows stay sorted.
    let mut col_ptr = Vec::with_capacity(kept.len() + 1);
    let mut row_idx = Vec::with_capacity(a.row_idx().len());
    col_ptr.push(0u32);
    for &j in &kept {
        row_idx.extend(
            a.row_idx_of_col_raw(j as usize)
                .iter()
                .map(|&r| local[r as usize])
                .filter(|&r| r != u32::MAX),
        );
        col_ptr.push(row_idx.len() as u32);
    }
    let m = kept.len();
    let sub = SymbolicSparseColMatRef::new_checked(m, m, &col_ptr, None, &row_idx);
    let perm = if m >= super::spd::ND_MIN_N {
        nested_dissection(sub)?.0
    } else {
        let mut out = vec![0u32; m];
        if m > 0 {
            let (mut perm, mut perm_inv) = (vec![0u32; m], vec![0u32; m]);
            let mut mem = MemBuffer::try_new(amd::order_scratch::<u32>(m, row_idx.len()))
                .map_err(|_| OperatorsError::Resource(faer::sparse::FaerError::OutOfMemory))?;
            amd::order(&mut perm, &mut perm_inv, sub, Default::default(), MemStack::new(&mut mem))?;
            out = perm;
        }
        out
    };
    let mut fwd: Vec<u32> = perm.iter().map(|&k| kept[k as usize]).collect();
    fwd.extend((0..n as u32).filter(|&j| last[j as usize]));
    let mut inv = vec![0u32; n];
    for (i, &f) in fwd.iter().enumerate() {
        inv[f as usize] = i as u32;
    }
    Ok((fwd, inv))
}

/// An undirected graph without self-loops in compressed rows (sorted neighbours).
struct Graph {
    xadj: Vec<u32>,
    adj: Vec<u32>,
}

impl Graph {
    fn n(&self) -> usize {
        self.xadj.len() - 1
    }

    fn neighbours(&self, v: usize) -> &[u32] {
        &self.adj[self.xadj[v] as usize..self.xadj[v + 1] as usize]
    }

    /// The graph of `a + aᵀ` without the diagonal.
    fn symmetrised(a: SymbolicSparseColMatRef<'_, u32>) -> Self {
        let n = a.nrows();
        let col = |j: usize| a.row_idx_of_col_raw(j);
        let mut deg = vec![0u32; n + 1];
        for j in 0..n {
            for &i in col(j) {
                if i as usize != j {
                    deg[i as usize] += 1;
                    deg[j] += 1;
                }
            }
        }
        let mut xadj = vec![0u32; n + 1];
        for v in 0..n {
            xadj[v + 1] = xadj[v] + deg[v];
        }
        let mut fill = xadj[..n].to_vec();
        let mut adj = vec![0u32; xadj[n] as usize];
        for j in 0..n {
            for &i in col(j) {
                let i = i as usize;
                if i != j {
                    adj[fill[i] as usize] = j as u32;
                    fill[i] += 1;
                    adj[fill[j] as usize] = i as u32;
                    fill[j] += 1;
                }
            }
        }
        // Sort and deduplicate every row (a full pattern lists each edge twice).
        let mut out = 0usize;
        let mut start = 0usize;
        for v in 0..n {
            let end = xadj[v + 1] as usize;
            adj[start..end].sort_unstable();
            let begin = out;
            let mut last = u32::MAX;
            for k in start..end {
                let u = adj[k];
                if u != last {
                    adj[out] = u;
                    out += 1;
                    last = u;
                }
            }
            start = end;
            xadj[v] = begin as u32;
        }
        xadj[n] = out as u32;
        adj.truncate(out);
        Self { xadj, adj }
    }

    /// The subgraph on the vertices with `keep[v] == Some(local)`, numbered by `local` (which
    /// increase with `v`, so rows stay sorted); `count` vertices.
    fn induced(&self, keep: &[u32], count: usize) -> Self {
        let mut xadj = Vec::with_capacity(count + 1);
        xadj.push(0u32);
        let mut adj = Vec::new();
        for v in 0..self.n() {
            if keep[v] == u32::MAX {
                continue;
            }
            adj.extend(
                self.neighbours(v).iter().map(|&u| keep[u as usize]).filter(|&u| u != u32::MAX),
            );
            xadj.push(adj.len() as u32);
        }
        Self { xadj, adj }
    }

    /// Breadth-first levels from `root` over the vertices reachable from it: `level[v]`
    /// (`u32::MAX` if unreached), the visit order, and the level boundaries in that order.
    fn bfs(&self, root: usize, level: &mut [u32], order: &mut Vec<u32>, bounds: &mut Vec<usize>) {
        level.iter_mut().for_each(|l| *l = u32::MAX);
        order.clear();
        bounds.clear();
        level[root] = 0;
        order.push(root as u32);
        bounds.push(0);
        let mut head = 0;
        let mut depth = 0u32;
        while head < order.len() {
            let end = order.len();
            bounds.push(end);
            for k in head..end {
                let v = order[k] as usize;
                for &u in self.neighbours(v) {
                    if level[u as usize] == u32::MAX {
                        level[u as usize] = depth + 1;
                        order.push(u);
                    }
                }
            }
            head = end;
            depth += 1;
        }
        // bounds: [0, end of level 0, end of level 1, ..., end of the last level]
        bounds.dedup();
    }
}

/// Orders the piece `g` (global ids `ids`) into `out` (`out[i]` = the global id placed at
/// position `i` of the piece).
fn dissect(g: Graph, ids: Vec<u32>, out: &mut [u32], hint: usize) -> Result<()> {
    let m = g.n();
    if m <= LEAF {
        return leaf(&g, &ids, out);
    }
    let mut level = vec![u32::MAX; m];
    let (mut order, mut bounds) = (Vec::with_capacity(m), Vec::new());
    // Pseudo-peripheral root: from the hint (a vertex far from the parent's separator), restart
    // from a least-degree vertex of the last level while the eccentricity grows.
    let mut root = hint;
    g.bfs(root, &mut level, &mut order, &mut bounds);
    if order.len() < m {
        // Disconnected: the component of the hint and the rest are independent.
        let mut side = vec![1u8; m];
        for &v in &order {
            side[v as usize] = 0;
        }
        let other = (0..m).find(|&v| side[v] == 1).unwrap_or(0);
        return split(&g, &ids, &side, out, [hint, other]);
    }
    // A trial structure goes into spare buffers, so that a root which does not deepen the
    // levels is dropped without searching from the previous root again.
    let mut spare = (vec![u32::MAX; m], Vec::with_capacity(m), Vec::new());
    for _ in 0..PERIPHERAL_TRIES {
        let depth = bounds.len();
        let last = &order[bounds[depth - 2]..];
        // A BFS level is never empty; the guard only keeps this path panic-free.
        let Some(&cand) = last.iter().min_by_key(|&&v| (g.neighbours(v as usize).len(), v)) else {
            break;
        };
        let cand = cand as usize;
        g.bfs(cand, &mut spare.0, &mut spare.1, &mut spare.2);
        if spare.2.len() <= depth {
            break;
        }
        std::mem::swap(&mut level, &mut spare.0);
        std::mem::swap(&mut order, &mut spare.1);
        std::mem::swap(&mut bounds, &mut spare.2);
        root = cand;
    }
    drop(spare);
    let far = order[order.len() - 1] as usize;
    let n_levels = bounds.len() - 1;
    if n_levels < 3 {
        // No level strictly inside: too dense to dissect.
        return leaf(&g, &ids, out);
    }
    // The separating level: the smallest one among those leaving both sides at least 40% of
    // the rest (the median level if none does).
    let mut best = None;
    for k in 1..n_levels - 1 {
        let (below, size) = (bounds[k], bounds[k + 1] - bounds[k]);
        let above = m - below - size;
        let rest = (m - size) as f64;
        let balanced = below as f64 >= 0.4 * rest && above as f64 >= 0.4 * rest;
        if balanced && best.is_none_or(|(_, s)| size < s) {
            best = Some((k, size));
        }
    }
    let k = best.map_or_else(
        || (1..n_levels - 1).find(|&k| bounds[k + 1] >= m / 2).unwrap_or(n_levels / 2),
        |(k, _)| k,
    );
    let mut side = vec![0u8; m];
    for (v, s) in side.iter_mut().enumerate() {
        *s = match level[v].cmp(&(k as u32)) {
            std::cmp::Ordering::Less => 0,
            std::cmp::Ordering::Equal => 2,
            std::cmp::Ordering::Greater => 1,
        };
    }
    // Thin the separator: a separator vertex without a neighbour beyond it joins the near side.
    for &v in &order[bounds[k]..bounds[k + 1]] {
        let v = v as usize;
        if !g.neighbours(v).iter().any(|&u| side[u as usize] == 1) {
            side[v] = 0;
        }
    }
    split(&g, &ids, &side, out, [root, far])
}

/// Orders the sides 0 and 1 of `g` recursively, then the separator (side 2) last.
fn split(g: &Graph, ids: &[u32], side: &[u8], out: &mut [u32], hints: [usize; 2]) -> Result<()> {
    let m = g.n();
    // Per side: the local numbering of its vertices (`u32::MAX` elsewhere) and their ids.
    let mut local = [vec![u32::MAX; m], vec![u32::MAX; m]];
    let mut pids: [Vec<u32>; 2] = Default::default();
    let mut sep = Vec::new();
    for v in 0..m {
        match side[v] {
            2 => sep.push(ids[v]),
            s => {
                let s = s as usize;
                local[s][v] = pids[s].len() as u32;
                pids[s].push(ids[v]);
            }
        }
    }
    let [ids0, ids1] = pids;
    // A hint on the separator (thinning never moves a level-0 or last-level vertex, but
    // disconnected pieces may) falls back to the first vertex.
    let hint =
        |s: usize| local[s].get(hints[s]).copied().filter(|&h| h != u32::MAX).unwrap_or(0) as usize;
    let (h0, h1) = (hint(0), hint(1));
    let (out0, rest) = out.split_at_mut(ids0.len());
    let (out1, out_sep) = rest.split_at_mut(ids1.len());
    out_sep.copy_from_slice(&sep);
    let run = |keep: &[u32], pids: Vec<u32>, o: &mut [u32], h: usize| -> Result<()> {
        if pids.is_empty() {
            return Ok(());
        }
        dissect(g.induced(keep, pids.len()), pids, o, h)
    };
    if m >= PAR_MIN {
        let (a, b) =
            rayon::join(|| run(&local[0], ids0, out0, h0), || run(&local[1], ids1, out1, h1));
        a.and(b)
    } else {
        run(&local[0], ids0, out0, h0)?;
        run(&local[1], ids1, out1, h1)
    }
}

/// Minimum-degree order of a small piece.
fn leaf(g: &Graph, ids: &[u32], out: &mut [u32]) -> Result<()> {
    let m = g.n();
    if m <= 2 {
        out.copy_from_slice(ids);
        return Ok(());
    }
    let nnz = g.adj.len();
    let pattern =
        // The rows are sorted and in range by construction.
        faer::sparse::SymbolicSparseColMatRef::new_checked(m, m, &g.xadj, None, &g.adj);
    let (mut perm, mut perm_inv) = (vec![0u32; m], vec![0u32; m]);
    let mut mem = MemBuffer::try_new(amd::order_scratch::<u32>(m, nnz))
        .map_err(|_| OperatorsError::Resource(faer::sparse::FaerError::OutOfMemory))?;
    amd::order(&mut perm, &mut perm_inv, pattern, Default::default(), MemStack::new(&mut mem))?;
    for (o, &p) in out.iter_mut().zip(&perm) {
        *o = ids[p as usize];
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{nested_dissection, order_last};
    use crate::laplacian::cotan_laplacian;

    #[test]
    fn is_a_permutation_and_deterministic() {
        let s = meridian_mesh_core::shapes::torus(1.0, 0.3, 120, 60).unwrap();
        let l = cotan_laplacian(&s).unwrap();
        let (fwd, inv) = nested_dissection(l.symbolic()).unwrap();
        let n = s.n_vertices();
        let mut seen = vec![false; n];
        for (i, &f) in fwd.iter().enumerate() {
            assert!(!seen[f as usize]);
            seen[f as usize] = true;
            assert_eq!(inv[f as usize] as usize, i);
        }
        let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let again = pool.install(|| nested_dissection(l.symbolic()).unwrap());
        assert_eq!(again.0, fwd);
    }

    #[test]
    fn order_last_puts_the_flagged_unknowns_last() {
        let s = meridian_mesh_core::shapes::torus(1.0, 0.3, 40, 20).unwrap();
        let l = cotan_laplacian(&s).unwrap();
        let n = s.n_vertices();
        let last: Vec<bool> = (0..n).map(|i| i % 37 == 3).collect();
        let t = last.iter().filter(|&&b| b).count();
        let (fwd, inv) = order_last(l.symbolic(), &last).unwrap();
        let mut seen = vec![false; n];
        for (i, &f) in fwd.iter().enumerate() {
            assert!(!seen[f as usize]);
            seen[f as usize] = true;
            assert_eq!(inv[f as usize] as usize, i);
            assert_eq!(last[f as usize], i >= n - t, "position {i}");
        }
        assert!(fwd[n - t..].windows(2).all(|w| w[0] < w[1]));
        assert!(order_last(l.symbolic(), &last[1..]).is_err());
    }
}
