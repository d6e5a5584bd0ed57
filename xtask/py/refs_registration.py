"""Reference dumps of the registration area: the known rigid motions, built independently with
numpy (Rodrigues' formula), as row-major 4x4 matrices.

The Rust side (xtask/src/validate/registration.rs) checks that its motion builder gives the same
matrices, moves whole and partial scans of each mesh by them, registers them back with both ICP
methods and compares the recovered motions with these (the known truth needs no peer; Open3D's
and libigl's results on the same cases are in docs/registration-validation.md).

Motions (as crates/registration/examples/validate.rs): rotations of 5°, 20°, 40°, 60° about
(0.3, 1, 0.2) through the bounding-box centre, then shifts of 0.05, 0.1, 0.2, 0.2 diagonals along
(1, -0.5, 0.5)/|.|.
"""

import numpy as np

import refs_common as rc

MESHES = {"spot", "fandisk", "camelhead"}
MOTIONS = [(5, 0.05), (20, 0.1), (40, 0.2), (60, 0.2)]


def motion(axis, deg, centre, shift):
    a = np.asarray(axis, float)
    a /= np.linalg.norm(a)
    t = np.radians(deg)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    R = np.eye(3) + np.sin(t) * K + (1 - np.cos(t)) * K @ K
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = centre + shift - R @ centre
    return T


def registration(mesh, out):
    d = rc.Dump("registration", mesh, out)
    lo, hi = mesh.V.min(0), mesh.V.max(0)
    diag, centre = float(np.linalg.norm(hi - lo)), (lo + hi) / 2
    sdir = np.array([1.0, -0.5, 0.5]) / np.linalg.norm([1.0, -0.5, 0.5])
    for deg, shift in MOTIONS:
        G = motion([0.3, 1.0, 0.2], deg, centre, sdir * shift * diag)
        d.small_array(f"motion_{deg}deg", G.ravel(), peer="numpy (Rodrigues' formula)")
    d.close()


def main():
    rc.run("registration", registration, ["numpy"], only=MESHES)


if __name__ == "__main__":
    main()
