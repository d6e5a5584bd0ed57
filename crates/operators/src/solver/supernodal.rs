//! Triangular solves with a supernodal Cholesky factor, as plain loops.
//!
//! faer's supernodal solve calls a dense triangular solve and a matrix product per supernode;
//! mesh Laplacians have tens of thousands of small supernodes (a few columns each), where that
//! per-call overhead made a single-column solve about 3× slower than a simplicial one. Here each
//! supernode column is one contiguous slice of the factor, swept once for all right-hand sides:
//! the work is held row-major (`x[i·k + j]`), so every factor entry updates `k` contiguous values.
//!
//! Two independent subtrees of the elimination tree ([`Split`]) are swept on two threads: in
//! the forward sweep each accumulates its updates of the rows above both (their common
//! ancestors) in its own buffer, added afterwards in a fixed order; the backward sweep only reads
//! those rows. The arithmetic depends on the structure alone, not on the thread schedule:
//! deterministic.

use faer::MatMut;
use faer::sparse::linalg::cholesky::supernodal::SymbolicSupernodalCholesky;

/// Below this many factor values per side, a split is not worth a thread.
const SPLIT_MIN_VALUES: usize = 100_000;

/// Two independent groups of supernodes, `lo..mid` and `mid..top`: no supernode of the first has
/// a row in the columns of the second, and both update only their own columns and those of
/// supernodes `top..`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Split {
    lo: usize,
    mid: usize,
    top: usize,
}

impl Split {
    /// The most balanced split of the elimination tree into two groups of sibling subtrees,
    /// or `None` when the tree has no two large independent parts (or is not postordered).
    pub(crate) fn plan(symbolic: &SymbolicSupernodalCholesky<u32>) -> Option<Self> {
        let ns = symbolic.n_supernodes();
        let (begin, end) = (symbolic.supernode_begin(), symbolic.supernode_end());
        let col_ptr_rows = symbolic.col_ptr_for_row_idx();
        let col_ptr_vals = symbolic.col_ptr_for_val();
        let row_idx = symbolic.row_idx();
        let n = symbolic.nrows();
        let mut super_of = vec![0u32; n];
        for s in 0..ns {
            super_of[begin[s] as usize..end[s] as usize].fill(s as u32);
        }
        let pattern = |s: usize| &row_idx[col_ptr_rows[s] as usize..col_ptr_rows[s + 1] as usize];
        // Parent: the supernode of the first row below the diagonal block. Work: values.
        let mut parent = vec![usize::MAX; ns];
        let mut work = vec![0usize; ns];
        let mut first = (0..ns).collect::<Vec<_>>();
        for s in 0..ns {
            work[s] += (col_ptr_vals[s + 1] - col_ptr_vals[s]) as usize;
            if let Some(&r) = pattern(s).first() {
                let p = super_of[r as usize] as usize;
                parent[s] = p;
                work[p] += work[s];
                first[p] = first[p].min(first[s]);
            }
        }
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); ns];
        for s in 0..ns {
            if parent[s] != usize::MAX {
                children[parent[s]].push(s);
            }
        }
        // From the heaviest root, descend while one child carries most of the work.
        let mut v = (0..ns).filter(|&s| parent[s] == usize::MAX).max_by_key(|&s| (work[s], s))?;
        loop {
            let ch = &children[v];
            let total: usize = ch.iter().map(|&c| work[c]).sum();
            let heavy = *ch.iter().max_by_key(|&&c| (work[c], c))?;
            if ch.len() > 1 && 3 * work[heavy] <= 2 * total {
                // Sibling subtrees in index order; cut where the prefix is nearest half.
                let mut acc = 0usize;
                let mut cut = 1;
                let mut best = usize::MAX;
                for (i, &c) in ch.iter().enumerate().take(ch.len() - 1) {
                    acc += work[c];
                    let gap = acc.abs_diff(total - acc);
                    if gap < best {
                        (best, cut) = (gap, i + 1);
                    }
                }
                let left: usize = ch[..cut].iter().map(|&c| work[c]).sum();
                if left.min(total - left) < SPLIT_MIN_VALUES {
                    return None;
                }
                let split =
                    Self { lo: first[ch[0]], mid: first[ch[cut]], top: ch[ch.len() - 1] + 1 };
                return split.is_valid(symbolic, &first, ch).then_some(split);
            }
            if work[heavy] < 2 * SPLIT_MIN_VALUES {
                return None;
            }
            v = heavy;
        }
    }

    /// The subtrees are contiguous ranges (postorder) and the first group has no row in the
    /// second's columns.
    fn is_valid(
        &self,
        symbolic: &SymbolicSupernodalCholesky<u32>,
        first: &[usize],
        children: &[usize],
    ) -> bool {
        let contiguous = children.windows(2).all(|w| first[w[1]] == w[0] + 1);
        if !contiguous || self.lo >= self.mid || self.mid >= self.top {
            return false;
        }
        let begin = symbolic.supernode_begin();
        let (c_mid, c_top) = (begin[self.mid], begin[self.top]);
        let col_ptr_rows = symbolic.col_ptr_for_row_idx();
        let rows =
            &symbolic.row_idx()[col_ptr_rows[self.lo] as usize..col_ptr_rows[self.mid] as usize];
        rows.iter().all(|&r| r < c_mid || r >= c_top)
    }
}

/// Solves `A X = B` in place, with `A = P⁻¹ L Lᵀ P` given by the supernodal `symbolic`
/// structure, the factor `values` and the fill-reducing permutation `perm` (forward, inverse);
/// `split` (from [`Split::plan`] on the same structure) runs two subtrees in parallel.
pub(crate) fn solve(
    symbolic: &SymbolicSupernodalCholesky<u32>,
    perm: Option<(&[u32], &[u32])>,
    values: &[f64],
    split: Option<Split>,
    mut rhs: MatMut<'_, f64>,
) {
    let (n, k) = (rhs.nrows(), rhs.ncols());
    if n == 0 || k == 0 {
        return;
    }
    let mut x = vec![0.0; n * k];
    for j in 0..k {
        for i in 0..n {
            let src = perm.map_or(i, |(fwd, _)| fwd[i] as usize);
            x[i * k + j] = rhs[(src, j)];
        }
    }
    let f = Factor { symbolic, values };
    // Constant propagation gives the single-column case its own scalar loops.
    if k == 1 {
        f.sweep(&mut x, 1, split)
    } else {
        f.sweep(&mut x, k, split)
    }
    for j in 0..k {
        for i in 0..n {
            let src = perm.map_or(i, |(_, inv)| inv[i] as usize);
            rhs[(i, j)] = x[src * k + j];
        }
    }
}

/// The row-major work `x` cut at rows `c_lo`, `c_mid` and `c_top` (`k` values per row): the two
/// subtrees' rows and the rows above both.
#[inline(always)]
fn split_rows(
    x: &mut [f64],
    c_lo: usize,
    c_mid: usize,
    c_top: usize,
    k: usize,
) -> (&mut [f64], &mut [f64], &mut [f64]) {
    let (head, tail) = x.split_at_mut(c_top * k);
    let (_, groups) = head.split_at_mut(c_lo * k);
    let (g0, g1) = groups.split_at_mut((c_mid - c_lo) * k);
    (g0, g1, tail)
}

/// Runs `f(k)`, with a literal 1 when `k == 1` so that the single-column loops stay
/// specialised inside the closures that `rayon::join` runs.
#[inline(always)]
fn columns(k: usize, f: impl FnOnce(usize)) {
    if k == 1 { f(1) } else { f(k) }
}

/// A supernodal factor: structure and values.
#[derive(Clone, Copy)]
struct Factor<'a> {
    symbolic: &'a SymbolicSupernodalCholesky<u32>,
    values: &'a [f64],
}

impl<'a> Factor<'a> {
    /// Supernode s: columns b..b+m, a dense column-major block of nr × m values whose first m
    /// rows are the diagonal block and whose last nr − m rows are the rows `pattern`.
    #[inline(always)]
    fn block(&self, s: usize) -> (usize, usize, usize, &'a [f64], &'a [u32]) {
        let sym = self.symbolic;
        let (b, e) = (sym.supernode_begin()[s] as usize, sym.supernode_end()[s] as usize);
        let m = e - b;
        let cp = sym.col_ptr_for_val();
        let vals = &self.values[cp[s] as usize..cp[s + 1] as usize];
        let nr = vals.len() / m;
        let p0 = sym.col_ptr_for_row_idx()[s] as usize;
        (b, m, nr, vals, &sym.row_idx()[p0..p0 + (nr - m)])
    }

    /// Forward (`L y = b`) then backward (`Lᵀ x = y`) substitution on the row-major work `x`.
    #[inline(always)]
    fn sweep(&self, x: &mut [f64], k: usize, split: Option<Split>) {
        let ns = self.symbolic.n_supernodes();
        let n = x.len() / k;
        let Some(Split { lo, mid, top }) = split else {
            self.forward(0..ns, x, 0, n, &mut [], n, k);
            self.backward_reading(0..ns, x, 0, n, &[], n, k);
            return;
        };
        let begin = self.symbolic.supernode_begin();
        let (c_lo, c_mid, c_top) = (begin[lo] as usize, begin[mid] as usize, begin[top] as usize);
        self.forward(0..lo, x, 0, n, &mut [], n, k);
        {
            let (g0, g1, tail) = split_rows(x, c_lo, c_mid, c_top, k);
            let mut buf = [vec![0.0; tail.len()], vec![0.0; tail.len()]];
            let [b0, b1] = &mut buf;
            rayon::join(
                || columns(k, |k| self.forward(lo..mid, g0, c_lo, c_mid, b0, c_top, k)),
                || columns(k, |k| self.forward(mid..top, g1, c_mid, c_top, b1, c_top, k)),
            );
            for b in &buf {
                for (t, v) in tail.iter_mut().zip(b) {
                    *t += v;
                }
            }
        }
        self.forward(top..ns, x, 0, n, &mut [], n, k);
        self.backward_reading(top..ns, x, 0, n, &[], n, k);
        {
            let (g0, g1, tail) = split_rows(x, c_lo, c_mid, c_top, k);
            let tail = &*tail;
            rayon::join(
                || columns(k, |k| self.backward_reading(lo..mid, g0, c_lo, c_mid, tail, c_top, k)),
                || {
                    columns(k, |k| {
                        self.backward_reading(mid..top, g1, c_mid, c_top, tail, c_top, k)
                    })
                },
            );
        }
        self.backward_reading(0..lo, x, 0, n, &[], n, k);
    }

    /// `L y = b` over the supernodes `range`, on rows `c0..c1` held in `own`; updates of rows
    /// from `top` on are subtracted into `tail` (rows in between are never touched).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn forward(
        &self,
        range: std::ops::Range<usize>,
        own: &mut [f64],
        c0: usize,
        c1: usize,
        tail: &mut [f64],
        top: usize,
        k: usize,
    ) {
        let mut tmp = vec![0.0; k];
        for s in range {
            let (b, m, nr, vals, pattern) = self.block(s);
            let bl = b - c0;
            for c in 0..m {
                let col = &vals[c * nr..(c + 1) * nr];
                let d = col[c];
                let xc = &mut own[(bl + c) * k..(bl + c + 1) * k];
                for (t, v) in tmp.iter_mut().zip(xc.iter_mut()) {
                    *v /= d;
                    *t = *v;
                }
                for (i, &l) in col[c + 1..m].iter().enumerate() {
                    let row = bl + c + 1 + i;
                    for (v, t) in own[row * k..(row + 1) * k].iter_mut().zip(&tmp) {
                        *v -= l * t;
                    }
                }
                for (&l, &row) in col[m..].iter().zip(pattern) {
                    let row = row as usize;
                    let dst = if row < c1 {
                        &mut own[(row - c0) * k..(row - c0 + 1) * k]
                    } else {
                        &mut tail[(row - top) * k..(row - top + 1) * k]
                    };
                    for (v, t) in dst.iter_mut().zip(&tmp) {
                        *v -= l * t;
                    }
                }
            }
        }
    }

    /// `Lᵀ x = y` over the supernodes `range` (descending), writing rows `c0..c1` held in `own`
    /// and reading rows from `top` on in `tail` (rows in between are never read).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn backward_reading(
        &self,
        range: std::ops::Range<usize>,
        own: &mut [f64],
        c0: usize,
        c1: usize,
        tail: &[f64],
        top: usize,
        k: usize,
    ) {
        let mut tmp = vec![0.0; k];
        for s in range.rev() {
            let (b, m, nr, vals, pattern) = self.block(s);
            let bl = b - c0;
            for c in (0..m).rev() {
                let col = &vals[c * nr..(c + 1) * nr];
                tmp.copy_from_slice(&own[(bl + c) * k..(bl + c + 1) * k]);
                for (i, &l) in col[c + 1..m].iter().enumerate() {
                    let row = bl + c + 1 + i;
                    for (t, v) in tmp.iter_mut().zip(&own[row * k..(row + 1) * k]) {
                        *t -= l * v;
                    }
                }
                for (&l, &row) in col[m..].iter().zip(pattern) {
                    let row = row as usize;
                    let src = if row < c1 {
                        &own[(row - c0) * k..(row - c0 + 1) * k]
                    } else {
                        &tail[(row - top) * k..(row - top + 1) * k]
                    };
                    for (t, v) in tmp.iter_mut().zip(src) {
                        *t -= l * v;
                    }
                }
                let d = col[c];
                for (v, t) in own[(bl + c) * k..(bl + c + 1) * k].iter_mut().zip(&tmp) {
                    *v = t / d;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use faer::Mat;

    use crate::solver::{FillOrdering, SUPERNODAL_MIN_N, SpdSolver, SpdSymbolic, add_scaled};
    use crate::{laplacian::cotan_laplacian, mass};

    #[test]
    fn supernodal_solve_matches_the_system() {
        // icosphere(4): 2,562 vertices, above the supernodal threshold.
        let s = meridian_mesh_core::shapes::icosphere(4).unwrap();
        assert!(s.n_vertices() >= SUPERNODAL_MIN_N);
        let l = cotan_laplacian(&s).unwrap();
        let m = mass::diagonal(&mass::vertex_areas(&s, mass::MassKind::Voronoi));
        let a = add_scaled(&m, &l, -1e-2).unwrap();
        let solver = SpdSolver::new(&a).unwrap();
        let n = s.n_vertices();
        for k in [1, 3] {
            let b = Mat::<f64>::from_fn(n, k, |i, j| ((i * 7 + j * 13) % 11) as f64 - 5.0);
            let x = solver.solve(b.as_ref()).unwrap();
            let r = &a * &x - &b;
            let rel = r.norm_l2() / b.norm_l2();
            assert!(rel < 1e-12, "k = {k}: relative residual {rel}");
        }
    }

    #[test]
    fn split_solve_matches_the_system_and_any_thread_count() {
        // 20,000 vertices: large enough for two subtrees solved in parallel.
        let s = meridian_mesh_core::shapes::torus(1.0, 0.3, 200, 100).unwrap();
        let l = cotan_laplacian(&s).unwrap();
        let m = mass::diagonal(&mass::vertex_areas(&s, mass::MassKind::Barycentric));
        let a = add_scaled(&m, &l, -1e-3).unwrap();
        for ordering in [FillOrdering::Amd, FillOrdering::NestedDissection] {
            let sym = SpdSymbolic::with_ordering(&a, ordering).unwrap();
            assert!(sym.parallel_solve(), "{ordering:?}: no split");
            let solver = SpdSolver::with_symbolic(&sym, &a).unwrap();
            let n = s.n_vertices();
            for k in [1, 3] {
                let b = Mat::<f64>::from_fn(n, k, |i, j| ((i * 7 + j * 13) % 11) as f64 - 5.0);
                let x = solver.solve(b.as_ref()).unwrap();
                let rel = (&a * &x - &b).norm_l2() / b.norm_l2();
                assert!(rel < 1e-12, "{ordering:?}, k = {k}: relative residual {rel}");
                let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
                let y = pool.install(|| solver.solve(b.as_ref()).unwrap());
                assert_eq!(x, y, "{ordering:?}, k = {k}: depends on the thread count");
            }
        }
    }
}
