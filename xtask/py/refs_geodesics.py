"""Reference dumps of the geodesics area: heat-method and exact distances from one source vertex.

Peers, each with its own settings (the Rust side, xtask/src/validate/geodesics.rs, reproduces
them):
- potpourri3d.MeshHeatMethodDistanceSolver(V, F, t_coef=1, use_robust=False): geometry-central's
  heat method: barycentric lumped mass, t = (mean edge length)², heat (M + tL)u = δ with Neumann
  boundaries only, and a Poisson solve on L + 1e-6·I (a shift by the identity, not the mass);
- libigl heat_geodesics_precompute(V, F, t) / heat_geodesics_solve: Voronoi mass, the t given
  here (the same mean edge length², over unique edges), the average of the Neumann and Dirichlet
  heat solutions on meshes with boundary, Poisson constrained by Σ M_i φ_i = 0;
- pygeodesic.PyGeodesicAlgorithmExact and libigl exact_geodesic (both Surazhsky et al.'s exact
  algorithm as implemented by Kirsanov).

The peers see only the referenced vertices (a compacted copy; unreferenced vertices are +inf in
the dumps, as Meridian reports them). Each peer call runs in a forked child with a time limit, so
that a crash (Kirsanov's code on non-manifold input) or a run of minutes skips that peer on that
mesh; a skip is recorded as a count without value whose `peer` field gives the reason.
Measured (December 2026, 2 vCPUs at load ~15-20): libigl exact_geodesic with every vertex as a
target exceeds the limit on icosphere6, beetle, stanford-bunny and igea; pygeodesic on igea
(268k faces); everything else finishes.
"""

import multiprocessing as mp
import time

import numpy as np

import refs_common as rc

# Peers slower than this on one mesh are skipped (reported, see the module docs).
TIME_LIMIT_S = 150.0
# Meshes on which no peer is run, and why.
SKIP = {
    "edge-cases/fan3": "non-manifold edge: outside every peer's domain",
    "edge-cases/hourglass_ico": "non-manifold vertex joining two sheets: outside the exact peers' domain",
    "edge-cases/moebius": "non-orientable: outside every peer's domain",
}
# Meshes on which the exact peers are not run (Kirsanov's code needs manifold input).
SKIP_EXACT = {
    "cow": "1 non-manifold vertex: Kirsanov's exact code needs manifold input",
    "teapot": "38 non-manifold vertices: Kirsanov's exact code needs manifold input",
}


def source_vertex(F, n):
    """The source: the referenced interior vertex of smallest index, else the referenced vertex of
    smallest index (Meridian applies the same rule and checks it against the dump). A source on
    the boundary would make the Dirichlet heat solution zero and hide the boundary conditions."""
    used = np.zeros(n, dtype=bool)
    used[F.ravel()] = True
    e = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    und, counts = np.unique(e, axis=0, return_counts=True)
    interior = used.copy()
    interior[und[counts == 1].ravel()] = False
    pick = np.flatnonzero(interior) if interior.any() else np.flatnonzero(used)
    return int(pick[0])


def mean_edge_length(V, F):
    e = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    e = np.unique(np.sort(e, axis=1), axis=0)
    return float(np.linalg.norm(V[e[:, 0]] - V[e[:, 1]], axis=1).mean())


def _pp3d(V, F, s):
    import potpourri3d as pp3d

    return pp3d.MeshHeatMethodDistanceSolver(V, F, t_coef=1.0, use_robust=False).compute_distance(s)


def _igl_heat(V, F, s, t):
    import igl

    data = igl.HeatGeodesicsData()
    igl.heat_geodesics_precompute(V, F, t, data)
    return igl.heat_geodesics_solve(data, np.array([s], dtype=np.int64))


def _pygeodesic(V, F, s):
    import pygeodesic.geodesic as geodesic

    alg = geodesic.PyGeodesicAlgorithmExact(V, F.astype(np.int32))
    d, _ = alg.geodesicDistances(np.array([s], dtype=np.int32), None)
    return d


def _igl_exact(V, F, s):
    import igl

    vt = np.arange(len(V), dtype=np.int64)
    return igl.exact_geodesic(V, F, np.array([s], dtype=np.int64), np.zeros(0, np.int64), vt, np.zeros(0, np.int64))


def _child(conn, fn, args):
    try:
        conn.send(("ok", np.asarray(fn(*args), dtype=np.float64)))
    except Exception as e:  # the reason goes into the dump
        conn.send(("error", f"{type(e).__name__}: {e}"))


def isolated(fn, *args):
    """Runs fn(*args) in a forked child: (values, None, seconds) or (None, reason, seconds)."""
    ctx = mp.get_context("fork")
    parent, child = ctx.Pipe(duplex=False)
    p = ctx.Process(target=_child, args=(child, fn, args))
    t0 = time.perf_counter()
    p.start()
    if not parent.poll(TIME_LIMIT_S):
        p.kill()
        p.join()
        return None, f"skipped: over {TIME_LIMIT_S:.0f} s", time.perf_counter() - t0
    try:
        status, value = parent.recv()
    except EOFError:
        p.join()
        return None, f"peer crashed (exit code {p.exitcode})", time.perf_counter() - t0
    p.join()
    dt = time.perf_counter() - t0
    return (value, None, dt) if status == "ok" else (None, value, dt)


def geodesics(mesh, out):
    V, F = np.asarray(mesh.V, dtype=np.float64), mesh.F.astype(np.int64)
    n = len(V)
    d = rc.Dump("geodesics", mesh, out)
    if mesh.name in SKIP:
        d.count("geodesics_skipped", None, peer=SKIP[mesh.name])
        d.close()
        return
    s = source_vertex(F, n)
    d.count("geodesic_source", s, peer="numpy: smallest referenced interior vertex (else smallest referenced)")
    # Compact to the referenced vertices.
    used = np.zeros(n, dtype=bool)
    used[F.ravel()] = True
    old = np.flatnonzero(used)
    new_of = -np.ones(n, dtype=np.int64)
    new_of[old] = np.arange(len(old))
    Vc, Fc, sc = np.ascontiguousarray(V[old]), new_of[F], int(new_of[s])
    h = mean_edge_length(Vc, Fc)
    d.scalar("heat_time", h * h, peer="numpy: (mean unique-edge length)^2")

    # Vertices of other components are unreachable (+inf, Meridian's convention); the heat peers
    # return arbitrary finite values there.
    import scipy.sparse as sp
    from scipy.sparse.csgraph import connected_components

    nc = len(old)
    adj = sp.coo_matrix((np.ones(3 * len(Fc)), (Fc.ravel(), np.roll(Fc, 1, axis=1).ravel())), shape=(nc, nc))
    _, label = connected_components(adj, directed=False)
    reached = label == label[sc]

    def scatter(x):
        full = np.full(n, np.inf)
        full[old[reached]] = x[reached]
        return full

    peers = [
        ("heat_pp3d", "potpourri3d.MeshHeatMethodDistanceSolver(t_coef=1, use_robust=False)", _pp3d, (Vc, Fc, sc)),
        ("heat_igl", "igl.heat_geodesics_precompute(V, F, t=h^2)/solve", _igl_heat, (Vc, Fc, sc, h * h)),
        ("exact_pygeodesic", "pygeodesic.PyGeodesicAlgorithmExact.geodesicDistances", _pygeodesic, (Vc, Fc, sc)),
        ("exact_igl", "igl.exact_geodesic (all vertices as targets)", _igl_exact, (Vc, Fc, sc)),
    ]
    for name, peer, fn, args in peers:
        if name.startswith("exact") and mesh.name in SKIP_EXACT:
            d.count(name, None, peer=SKIP_EXACT[mesh.name])
            continue
        values, reason, dt = isolated(fn, *args)
        print(f"    {name}: {dt:.1f} s" + (f" ({reason})" if reason else ""), flush=True)
        if reason is not None:
            d.count(name, None, peer=reason)
        elif values.shape != (len(old),) or not np.isfinite(values[reached]).all():
            bad = int((~np.isfinite(values)).sum()) if values.ndim == 1 else -1
            d.count(name, None, peer=f"peer returned {values.shape} values, {bad} not finite")
        else:
            d.per_element(name, scatter(values), peer=peer)
    d.close()


def main():
    rc.run("geodesics", geodesics, ["potpourri3d", "pygeodesic", "libigl", "numpy"])


if __name__ == "__main__":
    main()
