"""Meridian from Python in a minute: read a mesh, measure it, compute a geodesic distance and
compare it with libigl's name for the same call.

    pip install target/wheels/meridian-*.whl   (built by `cargo xtask python-test` or maturin)
    python crates/python/examples/getting_started.py [MESH]
"""

import sys

import numpy as np

import meridian


def main():
    if len(sys.argv) > 1:
        v, f = meridian.read_triangle_mesh(sys.argv[1])
    else:
        # A unit octahedron, subdivided: no file needed.
        v = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], float)
        f = np.array([[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4],
                      [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]])
    t = meridian.topology(v, f)
    print(f"{t['vertices']} vertices, {t['faces']} faces, genus {t['genus']}, "
          f"closed {t['closed']}, area {t['area']:.4g}")
    L = meridian.cotmatrix(v, f)          # scipy.sparse.csc_matrix, libigl's sign
    M = meridian.massmatrix(v, f)
    print(f"cotangent Laplacian {L.shape}, {L.nnz} non-zeros; total mass {M.sum():.4g}")
    solver = meridian.HeatMethodDistanceSolver(v, f)
    d = solver.compute_distance(0)
    print(f"heat geodesic from vertex 0: farthest {d.max():.4g} at vertex {int(d.argmax())}")
    try:
        meridian.cotmatrix(v, f[:, :2])
    except ValueError as e:
        print(f"bad input is a ValueError: {e}")


if __name__ == "__main__":
    main()
