"""Type stubs of the extension module `meridian` (crates/python). Arrays are NumPy arrays;
`ArrayLike` inputs accept any dtype and memory order (converted once)."""

from os import PathLike
from typing import Any, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt
import scipy.sparse

__version__: str

Path = Union[str, PathLike]
F64 = npt.NDArray[np.float64]
F32 = npt.NDArray[np.float32]
I64 = npt.NDArray[np.int64]
ArrayLike = npt.ArrayLike

# files and topology
def read_triangle_mesh(path: Path) -> Tuple[F64, I64]: ...

# memory
def set_max_memory(bytes: int) -> None: ...
def max_memory() -> Tuple[int, str]: ...
def write_triangle_mesh(path: Path, v: ArrayLike, f: ArrayLike) -> None: ...
def topology(v: ArrayLike, f: ArrayLike) -> dict[str, Any]: ...

# operators and curvature
def cotmatrix(v: ArrayLike, f: ArrayLike) -> scipy.sparse.csc_matrix: ...
def massmatrix(v: ArrayLike, f: ArrayLike, type: Any = None) -> scipy.sparse.csc_matrix: ...
def grad(v: ArrayLike, f: ArrayLike) -> scipy.sparse.csc_matrix: ...
def gaussian_curvature(v: ArrayLike, f: ArrayLike) -> F64: ...
def principal_curvature(
    v: ArrayLike, f: ArrayLike, radius: int = 5, use_k_ring: bool = True
) -> Tuple[F64, F64, F64, F64]: ...

# geodesics
class HeatMethodDistanceSolver:
    def __init__(
        self,
        v: ArrayLike,
        f: ArrayLike,
        t_coef: float = 1.0,
        use_robust: bool = False,
        boundary: str = "average",
    ) -> None: ...
    def compute_distance(self, v: Union[int, Sequence[int], ArrayLike]) -> F64: ...
    def compute_distance_multisource(self, v_list: Union[Sequence[int], ArrayLike]) -> F64: ...
    @property
    def time_step(self) -> float: ...

MeshHeatMethodDistanceSolver = HeatMethodDistanceSolver

def exact_geodesic(
    v: ArrayLike,
    f: ArrayLike,
    vs: ArrayLike,
    fs: Optional[ArrayLike] = None,
    vt: Optional[ArrayLike] = None,
    ft: Optional[ArrayLike] = None,
) -> F64: ...

# spatial queries and sampling
def signed_distance(p: ArrayLike, v: ArrayLike, f: ArrayLike) -> Tuple[F64, I64, F64]: ...
def winding_number(v: ArrayLike, f: ArrayLike, o: ArrayLike) -> F64: ...
def fast_winding_number(
    v: ArrayLike, f: ArrayLike, q: ArrayLike, expansion_order: int = 2, beta: float = 2.0
) -> F64: ...
def sample_surface(
    v: ArrayLike, f: ArrayLike, count: int, seed: int = 0, blue_noise: bool = False
) -> Tuple[F64, I64]: ...

# registration
def icp(
    a: ArrayLike,
    b: ArrayLike,
    initial: Optional[ArrayLike] = None,
    method: str = "point",
    max_iterations: int = 100,
    max_distance: float = ...,
    b_faces: Optional[ArrayLike] = None,
) -> Tuple[F64, F64, float]: ...

# parameterization and harmonic interpolation
def harmonic(v: ArrayLike, f: ArrayLike, b: ArrayLike, bc: ArrayLike, k: int) -> F64: ...
def lscm(
    v: ArrayLike, f: ArrayLike, b: Optional[ArrayLike] = None, bc: Optional[ArrayLike] = None
) -> F64: ...
def tutte(v: ArrayLike, f: ArrayLike, weights: str = "uniform") -> F64: ...
def spectral_conformal(v: ArrayLike, f: ArrayLike) -> F64: ...

# fairing
def fair(v: ArrayLike, f: ArrayLike, method: str = "taubin", iterations: Optional[int] = None) -> F64: ...
def smooth(
    v: ArrayLike, f: ArrayLike, lamb: float = 0.5, iterations: int = 10, volume_constraint: bool = True
) -> F64: ...

# deformation
class ARAP:
    def __init__(
        self,
        v: ArrayLike,
        f: ArrayLike,
        b: ArrayLike,
        energy: str = "spokes_and_rims",
        max_iter: int = 100,
        tolerance: float = 1e-6,
        acceleration: Union[bool, str, None] = True,
    ) -> None: ...
    @overload
    def solve(self, bc: ArrayLike, initial_guess: Optional[ArrayLike] = None) -> F64: ...
    @overload
    def solve(
        self, bc: ArrayLike, initial_guess: Optional[ArrayLike] = None, *, return_energies: bool
    ) -> Union[F64, Tuple[F64, F64]]: ...

class KHarmonic:
    def __init__(self, v: ArrayLike, f: ArrayLike, b: ArrayLike, k: int = 2) -> None: ...
    def solve(self, bc: ArrayLike) -> F64: ...
    @property
    def k(self) -> int: ...

def biharmonic_coordinates(v: ArrayLike, f: ArrayLike, s: Sequence[Sequence[int]], k: int = 2) -> F64: ...

# cages
def mean_value_coordinates(p: ArrayLike, cv: ArrayLike, cf: ArrayLike, allow_outside: bool = False) -> F64: ...
def harmonic_coordinates(
    p: ArrayLike, cv: ArrayLike, cf: ArrayLike, resolution: int = 64, allow_outside: bool = False
) -> F64: ...
def cage_deform(
    p: ArrayLike,
    cv: ArrayLike,
    cf: ArrayLike,
    cv_deformed: ArrayLike,
    method: str = "mvc",
    resolution: int = 64,
    allow_outside: bool = False,
) -> F64: ...

# skeletons and skinning
def read_tgf(path: Path) -> Tuple[F64, I64]: ...
def boundary_conditions(
    v: ArrayLike, f: ArrayLike, c: ArrayLike, be: ArrayLike, tolerance: float = 3.1622776601683795e-4
) -> Tuple[I64, F64]: ...
def bbw(
    v: ArrayLike,
    f: ArrayLike,
    b: ArrayLike,
    bc: ArrayLike,
    partition_unity: bool = False,
    max_iter: int = 100,
    inactive_threshold: float = 1e-14,
    solution_diff_threshold: float = 1e-14,
) -> F64: ...
def lbs_matrix(v: ArrayLike, w: ArrayLike) -> F64: ...
def skin(v: ArrayLike, w: ArrayLike, t: ArrayLike, dqs: bool = False) -> F64: ...

# reconstruction
def estimate_normals(p: ArrayLike, k: int = 12) -> F64: ...
def orient_normals(p: ArrayLike, n: ArrayLike, k: int = 12) -> Tuple[F64, int]: ...
def poisson_reconstruction(
    p: ArrayLike, n: ArrayLike, depth: int = 8, screening: float = 4.0, max_memory: Optional[int] = None
) -> Tuple[F64, I64, F64]: ...
def trim_by_density(
    v: ArrayLike, f: ArrayLike, density: ArrayLike, quantile: float = 0.1, island_fraction: float = 0.001
) -> Tuple[F64, I64, F64]: ...

# remeshing
def decimate(v: ArrayLike, f: ArrayLike, max_m: int) -> Tuple[F64, I64]: ...
def remesh(
    v: ArrayLike,
    f: ArrayLike,
    edge_length: Optional[float] = None,
    faces: Optional[int] = None,
    features: Optional[float] = 30.0,
    iterations: int = 10,
) -> Tuple[F64, I64]: ...
def fill_holes(v: ArrayLike, f: ArrayLike, max_edges: int = 1000) -> Tuple[F64, I64, int]: ...

class ProgressiveMesh:
    def __init__(self, v: ArrayLike, f: ArrayLike, base_faces: int) -> None: ...
    @staticmethod
    def load(path: Path) -> "ProgressiveMesh": ...
    def save(self, path: Path) -> None: ...
    def mesh_at(self, faces: int) -> Tuple[F64, I64]: ...
    @property
    def n_base_faces(self) -> int: ...
    @property
    def n_full_faces(self) -> int: ...
    @property
    def n_splits(self) -> int: ...

# neural-sdf
def sdf_samples(
    v: ArrayLike,
    f: ArrayLike,
    radius: float = 0.02,
    copies: int = 5,
    sigma: float = 0.02,
    uniform_ratio: float = 1.0,
    seed: int = 0,
    max_samples: int = 50_000_000,
) -> Tuple[F32, F32]: ...

class SdfModel:
    @staticmethod
    def train(
        meshes: Sequence[Tuple[ArrayLike, ArrayLike]],
        epochs: int = 500,
        latent: int = 16,
        hidden: int = 124,
        layers: int = 8,
        batch_size: int = 16384,
        radius: float = 0.02,
        seed: int = 0,
    ) -> "SdfModel": ...
    @staticmethod
    def load(path: Path) -> "SdfModel": ...
    def save(self, path: Path) -> None: ...
    @property
    def n_shapes(self) -> int: ...
    @property
    def latent_dim(self) -> int: ...
    @property
    def losses(self) -> list[float]: ...
    def latent(self, i: int) -> F32: ...
    def evaluate(self, points: ArrayLike, shape: Optional[int] = None, z: Optional[ArrayLike] = None) -> F32: ...
    def extract(
        self, shape: Optional[int] = None, z: Optional[ArrayLike] = None, resolution: int = 128
    ) -> Tuple[F64, I64]: ...
    def interpolate(
        self,
        a: Union[int, ArrayLike, None] = None,
        b: Union[int, ArrayLike, None] = None,
        steps: int = 9,
        resolution: int = 64,
    ) -> Tuple[list[dict[str, Any]], list[Optional[Tuple[F64, I64]]]]: ...
    def keep_genus_path(
        self,
        a: Union[int, ArrayLike, None] = None,
        b: Union[int, ArrayLike, None] = None,
        resolution: int = 64,
        budget: int = 400,
        seed: int = 0,
    ) -> dict[str, Any]: ...
