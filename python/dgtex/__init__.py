"""dgtex: the differential geometry of texture mapping and shading, batched over numpy arrays.

Every call takes (N, k) arrays and returns arrays: float32 inputs run the library's float
instantiation, anything else float64 (other dtypes are converted once). Per-element failures
are a ``status`` array of :class:`Status` codes and a ``valid`` bool array, never an
exception; shapes and dtypes that cannot be used raise ``ValueError`` naming the argument.
The GIL is released inside every batched call. See docs/python.md.

    >>> import numpy as np, dgtex
    >>> nb = dgtex.neighborhoods(dgtex.Torus(3, 1), np.array([[0.1, 0.2]]))
    >>> float(nb.gaussian_curvature[0]) > 0
    True
"""
import enum as _enum
import json as _json
import os as _os

from . import _core
from ._core import (  # noqa: F401  (the public names)
    BezierPatch,
    BilinearPatch,
    Camera,
    Cone,
    Cylinder,
    Footprints,
    Jacobians,
    Mesh,
    Neighborhoods,
    Plane,
    RayDifferentials,
    ScreenPoints,
    Sphere,
    Texture,
    Torus,
    advance,
    curvature,
    footprints,
    jacobian_at_hit,
    load_image,
    load_mesh,
    mikktspace_tangents,
    neighborhoods,
    neighborhoods_from_derivatives,
    norm,
    pixel_footprints,
    reflect,
    refract,
    save_image,
    tangents,
)

__version__ = _core.__version__

Status = _enum.IntEnum("Status", dict(_core._status_codes))
Status.__doc__ = "Why an element is not valid (0 = ok): the codes of every batch's status array."


def status_message(code):
    """The library's phrase for a status code ("degenerate tangents (x_u × x_v = 0)", …)."""
    return _core._status_phrases[int(code)]

NORMS = ("L1", "Linf", "heckbert", "sigma1", "area")  # the filters' LOD norms (the CLI's --norm)
MEASURES = NORMS + ("sigma2", "seed_printed_l2_incorrect")  # everything dgtex.norm() takes
FILTERS = ("nearest", "bilinear", "trilinear", "aniso", "sat", "ewa")
FOOTPRINTS = _core._footprint_names  # dgtex.render(footprint=): the library's name table
AOVS = ("uv", "jacobian", "sigma", "lod", "normal", "depth", "curvature")


def pixel_centers(width, height, dtype="float64"):
    """The centres (i + 0.5, j + 0.5) of every pixel of a width × height image, row by row:
    an (height·width, 2) array whose row j·width + i is pixel (i, j)."""
    import numpy as np
    j, i = np.mgrid[0:height, 0:width]
    return np.stack([i.ravel() + 0.5, j.ravel() + 0.5], axis=1).astype(dtype)


def default_scene():
    """The built-in scene (what ``dgtex render`` renders with no scene file) as a dict."""
    return _json.loads(_core._default_scene_json())


def render(scene=None, *, width=None, height=None, spp=None, filter=None, norm=None,
           footprint=None, fast_ewa=False, max_anisotropy=None, lod_bias=None, ewa_cutoff=None,
           ewa_minor_texels=None, aovs=(), threads=0, base_dir=None, specular_aa=None,
           texture_cache_mb=None, max_texture_texels=None):
    """Renders a scene as ``dgtex render`` does, returning ``(image, aovs)``.

    scene: None (the built-in scene), a path to a scene file (str or os.PathLike), or a dict
    in the scene format (docs/scene-format.md; its relative paths resolve against base_dir,
    default the working directory). The keyword arguments are the CLI's flags: they override
    the scene's size, samples per pixel, footprint model (FOOTPRINTS) and, for every material,
    the texture filter; specular_aa=False is ``--no-specular-aa`` (None: the scene's);
    texture_cache_mb is ``--texture-cache-mb``, the tile cache's budget for tiled (.tx)
    textures (None: the scene's render.texture_cache_mb); max_texture_texels is
    ``--max-texture-texels``, the most texels an image texture read whole may have (None: the
    scene's render.max_texture_texels, 16384²).

    image: (height, width, 3) float32, linear RGB. aovs: dict of name → (height, width, k)
    float32 for each requested AOV (uv, jacobian, sigma, lod, normal, depth, curvature), with
    the channels of the CLI's EXR AOVs in the same order.
    """
    if isinstance(aovs, str):
        aovs = [a for a in aovs.split(",") if a]
    text = path = None
    if scene is None:
        pass
    elif isinstance(scene, dict):
        text = _json.dumps(scene)
    elif isinstance(scene, (str, _os.PathLike)):
        path = _os.fspath(scene)
    else:
        raise ValueError("scene: expected None, a path or a dict, got %s" % type(scene).__name__)
    return _core._render(text, path, _os.fspath(base_dir) if base_dir else _os.getcwd(),
                         width, height, spp, filter, norm, footprint, bool(fast_ewa),
                         max_anisotropy,
                         lod_bias, ewa_cutoff, ewa_minor_texels, list(aovs), int(threads),
                         None if specular_aa is None else bool(specular_aa),
                         None if texture_cache_mb is None else int(texture_cache_mb),
                         None if max_texture_texels is None else int(max_texture_texels))


__all__ = [
    "AOVS", "MEASURES", "BezierPatch", "BilinearPatch", "Camera", "Cone", "Cylinder", "FILTERS",
    "FOOTPRINTS",
    "Footprints", "Jacobians", "Mesh", "NORMS", "Neighborhoods", "Plane", "RayDifferentials",
    "ScreenPoints", "Sphere", "Status", "Texture", "Torus", "advance", "curvature",
    "default_scene", "footprints", "jacobian_at_hit", "load_image", "load_mesh",
    "mikktspace_tangents", "neighborhoods", "neighborhoods_from_derivatives", "norm", "pixel_centers",
    "pixel_footprints", "reflect", "refract", "render", "save_image", "status_message", "tangents",
]
