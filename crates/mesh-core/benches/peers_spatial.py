"""Peer timings for benches/spatial.rs: libigl closest point, trimesh rays, skimage marching cubes.

Same workloads as the criterion bench (sizes, not the same random numbers):
1M uniform queries in armadillo's bounding box grown by 10%, rays from a sphere around it towards
uniform points in the box, and a 256^3 sphere SDF. Usage: python peers_spatial.py MESHES_DIR [N_RAYS]
"""
import sys, time, os
import numpy as np

data = sys.argv[1]
n_rays = int(sys.argv[2]) if len(sys.argv) > 2 else 100_000
import trimesh, igl

m = trimesh.load(os.path.join(data, "armadillo.obj"), process=False)
V = np.ascontiguousarray(m.vertices, dtype=np.float64)
F = np.ascontiguousarray(m.faces, dtype=np.int64)
lo, hi = V.min(0), V.max(0)
pad = 0.1 * (hi - lo)
lo, hi = lo - pad, hi + pad
rng = np.random.default_rng(1)
P = rng.uniform(lo, hi, size=(1_000_000, 3))

def best(f, reps=3):
    t = []
    for _ in range(reps):
        s = time.perf_counter(); f(); t.append(time.perf_counter() - s)
    return min(t)

print(f"faces {len(F)}")
t = best(lambda: igl.point_mesh_squared_distance(P, V, F))
print(f"igl.point_mesh_squared_distance 1M: {t:.3f} s")
t = best(lambda: igl.signed_distance(P, V, F, sign_type=igl.SIGNED_DISTANCE_TYPE_PSEUDONORMAL), reps=1)
print(f"igl.signed_distance pseudonormal 1M: {t:.3f} s")

c = 0.5 * (lo + hi); r = np.linalg.norm(hi - lo)
d = rng.uniform(-1, 1, size=(n_rays, 3)); d /= np.linalg.norm(d, axis=1, keepdims=True)
O = c + d * r
T = rng.uniform(lo, hi, size=(n_rays, 3))
D = T - O
eng = m.ray
print("trimesh ray engine:", type(eng).__module__)
t = best(lambda: eng.intersects_first(O, D), reps=1)
print(f"trimesh intersects_first {n_rays}: {t:.3f} s -> {t * 1e6 / n_rays:.3f} s per 1M")

try:
    from skimage import measure
    n = 256
    x = np.linspace(-1.2, 1.2, n)
    X, Y, Z = np.meshgrid(x, x, x, indexing="ij")
    S = np.sqrt(X * X + Y * Y + Z * Z) - 1.0
    t = best(lambda: measure.marching_cubes(S, 0.0))
    v, f, _, _ = measure.marching_cubes(S, 0.0)
    print(f"skimage marching_cubes 256^3: {t:.3f} s ({len(v)} V, {len(f)} F)")
except ImportError:
    print("skimage missing")
