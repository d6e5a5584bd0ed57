"""Reference dumps of the deformation area: k-harmonic deformation and plain ARAP (libigl).

Handles (the same on both sides, dumped): the vertices in the lowest and the highest 4% of the
mesh's extent along its longest bounding-box axis. The low end stays, the high end is rotated by
0.5 rad about an axis perpendicular to the long one (through the high end's centroid) and moved
sideways by a fifth of the extent: a bend.

- `deform_handles` (vertex indices) and `deform_targets` (their target positions, row-major);
- `harmonic_k{1,2}`: igl.harmonic(V, F, b, targets - V[b], k), the displacement field, and
  `harmonic_k{1,2,3}_energy`: its energy sum_c d_c^T Q d_c with Q = (-L)(M^-1 (-L))^(k-1)
  (igl.cotmatrix, igl.massmatrix Voronoi). The k = 3 field itself is not dumped: on the camel
  head (Voronoi masses down to 1.3e-7) its free block is so ill-conditioned that libigl and
  scipy's spsolve, both with residuals below 1e-8, differ by 6% of the largest displacement
  (8.7e-5 on the armadillo); its energy is determined far better;
- `arap_sr_energies`: the spokes-and-rims ARAP energy after each of 10 plain iterations of
  igl.arap_solve (igl.ARAPData defaults: spokes and rims, started from U = V, which arap_solve
  first overwrites with the targets on the handles before its first local step; one arap_solve call
  of max_iter 1 per iteration, which is the same loop since U is its only state). The energy is
  evaluated here with numpy in double precision with the best rotations for those positions:
  sum over vertices i, faces f at i, edges (a, b) of f of c_ab |(u_a - u_b) - R_i (v_a - v_b)|^2,
  c = igl.cotmatrix_entries (half cotangents);
- `arap_sr_positions`: libigl's positions after those 10 iterations;
- `arap_sr_energies_f64`: the same 10 iterations replayed by numpy/scipy in double precision
  (snap the handles, best rotation per vertex by SVD, right-hand side of igl.arap_rhs's form,
  scipy spsolve of the free block of -igl.cotmatrix). libigl fits its rotations in single
  precision from covariances scaled by the largest entry of all of them, so small
  neighbourhoods get rotations good to far less than float precision: this replay says which
  part of a difference to libigl is that.

Skinning (BBW_MESHES only: the active set refactors per iteration, and these two keep
`cargo xtask validate` quick):

- `bbw_handles`: six point handles, the vertices extreme along -x, +x, -y, +y, -z, +z (the
  lowest index on ties, repeats dropped); `bbw_weights`: igl.bbw(V, F, b, I) with its defaults
  (unnormalised weights, #V x #handles);
- `lbs_transforms` (two bones, rows [A | t] of 3 x 4, row-major: a rotation and an anisotropic
  scale, so general affine) and `lbs_positions`: igl.lbs_matrix(V, W) @ T for the weights W of a
  smoothstep along the longest axis (1 - s, s), which both sides compute from V.

Meshes: DEFORMATION_MESHES (a disk, a closed mid-size mesh and the procedural tube that stands in
for a bar).
"""

import igl
import numpy as np
import scipy.sparse as sp

import refs_common as rc

DEFORMATION_MESHES = {"camelhead", "armadillo", "cylinder_32x8"}
BBW_MESHES = {"camelhead", "cylinder_32x8"}
# Biharmonic coordinates: libigl's biharmonic_coordinates takes triangles only in 2D (tetrahedra
# in 3D), so they are compared on a flat disk, through its xy coordinates.
BIHCOORD_MESHES = {"disk_8x32"}
ARAP_ITERATIONS = 10
END_FRACTION = 0.04
BEND_ANGLE = 0.5


def handles_and_targets(V, angle=BEND_ANGLE):
    lo, hi = V.min(axis=0), V.max(axis=0)
    ext = hi - lo
    a = int(np.argmax(ext))
    t = (V[:, a] - lo[a]) / ext[a]
    low = np.nonzero(t <= END_FRACTION)[0]
    high = np.nonzero(t >= 1.0 - END_FRACTION)[0]
    b = np.concatenate([low, high]).astype(np.int64)
    # Rotation about axis `p` (perpendicular to the long one) through the high end's centroid.
    p = (a + 1) % 3
    w = np.zeros(3)
    w[p] = 1.0
    k = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    R = np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * (k @ k)
    c = V[high].mean(axis=0)
    shift = np.zeros(3)
    shift[(a + 2) % 3] = 0.2 * ext[a]
    targets = np.concatenate([V[low], (V[high] - c) @ R.T + c + shift])
    return b, targets


def best_rotations(S):
    """Closest rotations to a stack of 3x3 matrices (reflections removed)."""
    U, _, Vt = np.linalg.svd(S)
    d = np.sign(np.linalg.det(U @ Vt))
    D = np.tile(np.eye(3), (len(S), 1, 1))
    D[:, 2, 2] = d
    return U @ D @ Vt


def vertex_rotations(n, F, C, dfm, rest):
    """Spokes and rims: the best rotation of every vertex. The covariance of a face is the sum
    over its edges of c e' e^T; a vertex sums its faces'."""
    Sf = np.einsum("fe,fei,fej->fij", C, dfm, rest)
    S = np.zeros((n, 3, 3))
    for k in range(3):
        np.add.at(S, F[:, k], Sf)
    return best_rotations(S)


def spokes_and_rims_energy(V, F, C, U):
    """The spokes-and-rims energy of U with the best rotation per vertex."""
    # Face edge e is opposite corner e: (F[e+1], F[e+2]).
    ea = F[:, [1, 2, 0]]
    eb = F[:, [2, 0, 1]]
    rest = V[ea] - V[eb]  # m x 3 x 3 (face, edge, xyz)
    dfm = U[ea] - U[eb]
    R = vertex_rotations(len(V), F, C, dfm, rest)
    E = 0.0
    for k in range(3):
        Ri = R[F[:, k]]  # rotation of corner k's vertex, per face
        r = dfm - np.einsum("fij,fej->fei", Ri, rest)
        E += float(np.sum(C * np.sum(r * r, axis=2)))
    return E


def arap_double(V, F, C, b, targets, iterations):
    """libigl's arap_solve loop (spokes and rims) in double precision."""
    import scipy.sparse.linalg as sla

    n = len(V)
    A = sp.csc_matrix(-igl.cotmatrix(V, F))
    free = np.setdiff1d(np.arange(n), b)
    Auu, Aub = A[free][:, free].tocsc(), A[free][:, b]
    lu = sla.splu(Auu)
    ea, eb = F[:, [1, 2, 0]], F[:, [2, 0, 1]]
    rest = V[ea] - V[eb]
    U = V.copy()
    energies = []
    for _ in range(iterations):
        U[b] = targets
        R = vertex_rotations(n, F, C, U[ea] - U[eb], rest)
        Rs = R[F[:, 0]] + R[F[:, 1]] + R[F[:, 2]]
        t = np.einsum("fij,fej->fei", Rs, rest) * (C[:, :, None] / 3.0)
        rhs = np.zeros((n, 3))
        for e in range(3):
            np.add.at(rhs, ea[:, e], t[:, e])
            np.add.at(rhs, eb[:, e], -t[:, e])
        U = np.zeros((n, 3))
        U[b] = targets
        U[free] = lu.solve(rhs[free] - Aub @ targets)
        energies.append(spokes_and_rims_energy(V, F, C, U))
    return energies


def bbw_handles(V):
    idx = []
    for a in range(3):
        for v in (int(np.argmin(V[:, a])), int(np.argmax(V[:, a]))):
            if v not in idx:
                idx.append(v)
    return np.array(idx, dtype=np.int64)


def smoothstep_weights(V):
    lo, hi = V.min(axis=0), V.max(axis=0)
    a = int(np.argmax(hi - lo))
    t = (V[:, a] - lo[a]) / (hi[a] - lo[a])
    s = t * t * (3.0 - 2.0 * t)
    return np.stack([1.0 - s, s], axis=1)


def axis_rotation(axis, angle):
    w = np.zeros(3)
    w[axis] = 1.0
    k = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * (k @ k)


def lbs_transforms(V):
    """Two affine bone transforms [A | t] scaled to the mesh's extent."""
    ext = float(np.max(V.max(axis=0) - V.min(axis=0)))
    a0 = axis_rotation(0, 0.2)
    a1 = axis_rotation(1, 0.7) @ np.diag([1.1, 0.9, 1.0])
    t0 = np.array([0.1, 0.0, -0.05]) * ext
    t1 = np.array([-0.2, 0.3, 0.1]) * ext
    return [np.hstack([a0, t0[:, None]]), np.hstack([a1, t1[:, None]])]


def skinning(d, V, F):
    b = bbw_handles(V)
    d.small_array("bbw_handles", b, peer="numpy: the vertices extreme along -x, +x, -y, +y, -z, +z")
    W = igl.bbw(V, F, b, np.eye(len(b)))
    d.per_element("bbw_weights", W, peer="igl.bbw(V, F, b, I), defaults, unnormalised")
    W = smoothstep_weights(V)
    T = lbs_transforms(V)
    m = len(T)
    # igl.lbs_matrix (the Python binding, checked on random data) holds W[:, i] * V[:, j] in
    # column 4i + j (j < 3) and W[:, i] in column 4i + 3, so row 4i + j of the stacked
    # transforms is column j of bone i's [A | t]; the assert below checks it.
    S = np.zeros((4 * m, 3))
    for i, At in enumerate(T):
        for j in range(4):
            S[4 * i + j] = At[:, j]
    U = igl.lbs_matrix(V, W) @ S
    direct = sum(W[:, [i]] * (V @ At[:, :3].T + At[:, 3]) for i, At in enumerate(T))
    assert np.abs(U - direct).max() <= 1e-12 * max(1.0, np.abs(direct).max())
    d.small_array("lbs_transforms", np.concatenate([At.ravel() for At in T]),
                  peer="numpy: two affine maps [A | t], row-major 3 x 4")
    d.per_element("lbs_positions", U, peer="igl.lbs_matrix(V, W) @ T, W a smoothstep along the longest axis")


def biharmonic_coordinates(d, V, F):
    """igl.biharmonic_coordinates (k = 2) of a flat mesh in its xy plane: one region handle (the
    seven vertices nearest the centroid) and four point handles (the vertices extreme along -x,
    +x, -y, +y), in that order; columns: the region's x, y, 1, then one per point."""
    c = V.mean(axis=0)
    region = np.argsort(np.linalg.norm(V - c, axis=1), kind="stable")[:7]
    points = np.array([V[:, 0].argmin(), V[:, 0].argmax(), V[:, 1].argmin(), V[:, 1].argmax()])
    d.small_array("bihcoord_region", region, peer="numpy: the 7 vertices nearest the centroid")
    d.small_array("bihcoord_points", points, peer="numpy: the vertices extreme along -x, +x, -y, +y")
    S = [[int(v) for v in region]] + [[int(v)] for v in points]
    W = igl.biharmonic_coordinates(np.ascontiguousarray(V[:, :2]), F, S, 2)
    d.per_element("bihcoord_weights_k2", W, peer="igl.biharmonic_coordinates(V[:, :2], F, S, 2)")


def deformation(mesh, out):
    V, F = np.asarray(mesh.V, dtype=np.float64), mesh.F.astype(np.int64)
    d = rc.Dump("deformation", mesh, out)
    if mesh.name in BIHCOORD_MESHES:
        biharmonic_coordinates(d, V, F)
    if mesh.name not in DEFORMATION_MESHES:
        d.close()
        return
    b, targets = handles_and_targets(V)
    d.small_array("deform_handles", b, peer="numpy: lowest and highest 4% along the longest axis")
    d.small_array("deform_targets", targets, peer="numpy: the high end rotated 0.5 rad and shifted")
    disp = targets - V[b]
    L = igl.cotmatrix(V, F)
    Mi = sp.diags(1.0 / igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI).diagonal())
    Q = -L
    for k in (1, 2, 3):
        if k > 1:
            Q = Q @ Mi @ (-L)
        D = igl.harmonic(V, F, b, disp, k)
        if k < 3:
            d.per_element(f"harmonic_k{k}", D, peer=f"igl.harmonic(V, F, b, targets - V[b], {k})")
        d.scalar(f"harmonic_k{k}_energy", float(np.sum(D * (Q @ D))), peer=f"numpy: energy of igl.harmonic(..., {k})")
    data = igl.ARAPData()
    data.max_iter = 1
    igl.arap_precomputation(V, F.astype(np.int32), 3, b.astype(np.int32), data)
    C = igl.cotmatrix_entries(V, F)
    U = V.copy()
    energies = []
    for _ in range(ARAP_ITERATIONS):
        U = igl.arap_solve(targets, data, U)
        energies.append(spokes_and_rims_energy(V, F, C, U))
    d.small_array("arap_sr_energies", energies, peer="igl.arap_solve (spokes and rims, 10 plain iterations), energy by numpy")
    d.per_element("arap_sr_positions", U, peer="igl.arap_solve after 10 iterations")
    d.small_array("arap_sr_energies_f64", arap_double(V, F, C, b, targets, ARAP_ITERATIONS),
                  peer="numpy/scipy replay of arap_solve in double precision")
    if mesh.name in BBW_MESHES:
        skinning(d, V, F)
    d.close()


def main():
    rc.run("deformation", deformation, ["libigl", "numpy", "scipy"],
           only=DEFORMATION_MESHES | BIHCOORD_MESHES)


if __name__ == "__main__":
    main()
