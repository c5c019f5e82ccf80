"""Type stubs for dgtex (docs/python.md). Arrays are numpy arrays; "N" is the batch length."""
import enum
import os
from typing import Any, Literal, Mapping, Sequence, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
Path = Union[str, os.PathLike[str]]
Vec3Like = Union[Sequence[float], npt.NDArray[np.floating[Any]]]
NormName = Literal["L1", "Linf", "heckbert", "sigma1", "area"]
FilterName = Literal["nearest", "bilinear", "trilinear", "aniso", "sat", "ewa"]
FootprintName = Literal["differentials", "cone", "aniso-cone", "camera"]
WrapName = Literal["repeat", "clamp", "mirror", "black"]
AovName = Literal["uv", "jacobian", "sigma", "lod", "normal", "depth", "curvature"]

NORMS: tuple[str, ...]
MEASURES: tuple[str, ...]
FILTERS: tuple[str, ...]
FOOTPRINTS: tuple[str, ...]
AOVS: tuple[str, ...]

class Status(enum.IntEnum):
    """Why an element is not valid (0 = ok): the codes of every batch's status array."""
    ok = 0
    non_finite_input = 1
    degenerate_tangents = 2
    zero_gradient = 3
    singular = 4
    pole = 5
    non_finite_result = 6
    no_derivatives = 7
    behind_eye = 8
    at_infinity = 9
    edge_on = 10
    total_internal_reflection = 11
    focus = 12
    missed = 13
    invalid_parameter = 14

def status_message(code: int) -> str:
    """The library's phrase for a status code."""

class _Batch:
    fields: tuple[str, ...]
    @property
    def dtype(self) -> np.dtype[Any]:
        """float32 or float64: the precision the stage ran in."""
    @property
    def status(self) -> npt.NDArray[np.uint8]:
        """(N,) Status codes (0 = ok)."""
    @property
    def valid(self) -> npt.NDArray[np.bool_]:
        """(N,) status == ok; every other field of an invalid element is zero."""
    def as_dict(self) -> dict[str, np.ndarray]:
        """Every field as a dict of arrays."""
    def __len__(self) -> int: ...

class Neighborhoods(_Batch):
    """Neighbourhoods of N surface points (§1); read-only views of the library's records."""
    position: np.ndarray  # (N, 3)
    normal: np.ndarray  # (N, 3) unit, x_u × x_v
    uv: np.ndarray  # (N, 2)
    tangents: np.ndarray  # (N, 2, 3) rows x_u, x_v
    hessian: np.ndarray  # (N, 3, 3) rows x_uu, x_uv, x_vv
    metric: np.ndarray  # (N, 2, 2) G
    curvature: np.ndarray  # (N, 2, 2) D
    gaussian_curvature: np.ndarray  # (N,)
    mean_curvature: np.ndarray  # (N,) κ > 0 bends towards n
    kappa1: np.ndarray  # (N,) κ1 ≥ κ2
    kappa2: np.ndarray  # (N,)
    direction1: np.ndarray  # (N, 3)
    direction2: np.ndarray  # (N, 3) n × direction1
    flipped: np.ndarray  # (N,) bool

class RayDifferentials(_Batch):
    """N rays with their screen derivatives (§6)."""
    origin: np.ndarray  # (N, 3)
    direction: np.ndarray  # (N, 3) unit
    dorigin_dij: np.ndarray  # (N, 2, 3)
    ddirection_dij: np.ndarray  # (N, 2, 3)
    def __init__(self, origin: ArrayLike, direction: ArrayLike, dorigin_dij: ArrayLike,
                 ddirection_dij: ArrayLike) -> None: ...

class ScreenPoints(_Batch):
    ij: np.ndarray  # (N, 2)
    k: np.ndarray  # (N,)
    w: np.ndarray  # (N,)

class Jacobians(_Batch):
    jacobian: np.ndarray  # (N, 2, 2) rows ∂(u,v)/∂i, ∂(u,v)/∂j

class Footprints(_Batch):
    jacobian: np.ndarray  # (N, 2, 2)
    major_diameter: np.ndarray  # (N,) σ₁
    minor_diameter: np.ndarray  # (N,) σ₂
    major_axis: np.ndarray  # (N, 2) unit
    minor_axis: np.ndarray  # (N, 2) unit

class Plane:
    def __init__(self, origin: Vec3Like = ..., edge_u: Vec3Like = ...,
                 edge_v: Vec3Like = ...) -> None: ...
    def positions(self, uv: ArrayLike) -> np.ndarray: ...
    def uv_of(self, points: ArrayLike) -> np.ndarray: ...

class Sphere:
    radius: float
    def __init__(self, radius: float = 1.0) -> None: ...
    def positions(self, uv: ArrayLike) -> np.ndarray: ...
    def uv_of(self, points: ArrayLike) -> np.ndarray: ...

class Cylinder:
    radius: float
    height: float
    def __init__(self, radius: float = 1.0, height: float = 2.0) -> None: ...
    def positions(self, uv: ArrayLike) -> np.ndarray: ...
    def uv_of(self, points: ArrayLike) -> np.ndarray: ...

class Cone:
    radius: float
    height: float
    def __init__(self, radius: float = 1.0, height: float = 2.0) -> None: ...
    def positions(self, uv: ArrayLike) -> np.ndarray: ...
    def uv_of(self, points: ArrayLike) -> np.ndarray: ...

class Torus:
    R: float
    r: float
    def __init__(self, R: float = 3.0, r: float = 1.0) -> None: ...
    def positions(self, uv: ArrayLike) -> np.ndarray: ...
    def uv_of(self, points: ArrayLike) -> np.ndarray: ...

class BilinearPatch:
    def __init__(self, p00: Vec3Like, p10: Vec3Like, p01: Vec3Like, p11: Vec3Like) -> None: ...
    def positions(self, uv: ArrayLike) -> np.ndarray: ...

class BezierPatch:
    def __init__(self, control_points: ArrayLike) -> None: ...
    @staticmethod
    def example() -> BezierPatch: ...
    def positions(self, uv: ArrayLike) -> np.ndarray: ...

Surface = Union[Plane, Sphere, Cylinder, Cone, Torus, BilinearPatch, BezierPatch]

def neighborhoods_from_derivatives(P: ArrayLike, Pu: ArrayLike, Pv: ArrayLike, Puu: ArrayLike,
                                   Puv: ArrayLike, Pvv: ArrayLike,
                                   uv: ArrayLike | None = None) -> Neighborhoods: ...
def neighborhoods(surface: Surface, uv: ArrayLike) -> Neighborhoods: ...

class Camera:
    width: int
    height: int
    screen_from_world: np.ndarray  # (4, 4) A
    world_from_screen: np.ndarray  # (4, 4) B = A⁻¹
    def __init__(self, screen_from_world: ArrayLike, width: int, height: int) -> None: ...
    @staticmethod
    def look_at(eye: Vec3Like, target: Vec3Like, up: Vec3Like, fov_y_deg: float, width: int,
                height: int, near: float = 0.01, far: float = 1e4) -> Camera: ...
    @staticmethod
    def orthographic(eye: Vec3Like, target: Vec3Like, up: Vec3Like, view_height: float,
                     width: int, height: int, near: float = 0.01, far: float = 1e4) -> Camera: ...
    def ray_differentials(self, ij: ArrayLike) -> RayDifferentials: ...
    def project(self, points: ArrayLike) -> ScreenPoints: ...

def pixel_centers(width: int, height: int, dtype: Any = "float64") -> np.ndarray: ...

@overload
def jacobian_at_hit(rays: RayDifferentials, hits: Neighborhoods) -> Jacobians: ...
@overload
def jacobian_at_hit(rays: RayDifferentials, position: ArrayLike, normal: ArrayLike,
                    tangents: ArrayLike) -> Jacobians: ...
def footprints(J: Union[ArrayLike, Jacobians, Footprints]) -> Footprints: ...
@overload
def pixel_footprints(camera: Camera, surface: Surface, ij: ArrayLike, uv: ArrayLike,
                     neighborhoods: Literal[False] = ...) -> Footprints: ...
@overload
def pixel_footprints(camera: Camera, surface: Surface, ij: ArrayLike, uv: ArrayLike,
                     neighborhoods: Literal[True]) -> tuple[Footprints, Neighborhoods]: ...
def norm(J: ArrayLike, kind: Union[NormName, Literal["sigma2", "seed_printed_l2_incorrect"]] = "sigma1") -> np.ndarray: ...

def advance(rays: RayDifferentials, t: Union[float, ArrayLike]) -> RayDifferentials: ...
def reflect(rays: RayDifferentials, hits: Neighborhoods) -> RayDifferentials: ...
def refract(rays: RayDifferentials, hits: Neighborhoods, eta_i: float,
            eta_t: float) -> RayDifferentials: ...

class Texture:
    width: int
    height: int
    channels: int
    levels: int
    wrap: str
    storage: Literal["resident", "cached", "udim"]
    def __init__(self, image: Union[Path, ArrayLike], wrap: WrapName = "repeat",
                 srgb: bool | None = None, cache_mb: int | None = None) -> None: ...
    def level(self, l: int) -> np.ndarray: ...
    def errors(self) -> list[str]: ...
    def warnings(self) -> list[str]: ...
    @overload
    def sample(self, uv: ArrayLike, J: Union[ArrayLike, Jacobians, Footprints],
               filter: FilterName = "ewa", norm: NormName = "sigma1",
               max_anisotropy: float = 16, lod_bias: float = 0, ewa_sigma: float = 0.2887,
               ewa_cutoff: float = 3, ewa_minor_texels: float = 1,
               details: Literal[False] = ...) -> np.ndarray: ...
    @overload
    def sample(self, uv: ArrayLike, J: Union[ArrayLike, Jacobians, Footprints],
               filter: FilterName = "ewa", norm: NormName = "sigma1",
               max_anisotropy: float = 16, lod_bias: float = 0, ewa_sigma: float = 0.2887,
               ewa_cutoff: float = 3, ewa_minor_texels: float = 1, *,
               details: Literal[True]) -> tuple[np.ndarray, np.ndarray, np.ndarray]: ...

def load_image(path: Path, transfer: Literal["auto", "srgb", "linear"] = "auto",
               data: bool = False, channel_names: bool = False) -> Any: ...
def save_image(path: Path, image: ArrayLike,
               transfer: Literal["auto", "srgb", "linear"] = "auto") -> None: ...

class Mesh:
    positions: np.ndarray  # (V, 3)
    normals: np.ndarray  # (V, 3) or (0, 3)
    uvs: np.ndarray  # (V, 2) or (0, 2)
    triangles: np.ndarray  # (F, 3) int32
    face_materials: np.ndarray  # (F,) or (0,)
    def __init__(self, positions: ArrayLike, triangles: ArrayLike,
                 normals: ArrayLike | None = None, uvs: ArrayLike | None = None) -> None: ...

def load_mesh(path: Path) -> Mesh: ...
def tangents(mesh: Mesh, mode: Literal["mikktspace"] = "mikktspace") -> np.ndarray: ...
def mikktspace_tangents(mesh: Mesh) -> tuple[np.ndarray, np.ndarray]: ...
def curvature(mesh: Mesh) -> dict[str, np.ndarray]: ...

def default_scene() -> dict[str, Any]: ...
def render(scene: Union[None, Path, Mapping[str, Any]] = None, *, width: int | None = None,
           height: int | None = None, spp: int | None = None, filter: FilterName | None = None,
           norm: NormName | None = None, footprint: FootprintName | None = None,
           fast_ewa: bool = False,
           max_anisotropy: float | None = None, lod_bias: float | None = None,
           ewa_cutoff: float | None = None, ewa_minor_texels: float | None = None,
           aovs: Union[str, Sequence[AovName]] = (), threads: int = 0,
           base_dir: Path | None = None, specular_aa: bool | None = None,
           texture_cache_mb: int | None = None,
           max_texture_texels: int | None = None) -> tuple[np.ndarray, dict[str, np.ndarray]]: ...
