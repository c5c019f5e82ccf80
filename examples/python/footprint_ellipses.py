#!/usr/bin/env python3
"""Footprint ellipses of a rendered checker floor, from Python.

Renders a checker plane running to the horizon with dgtex.render(), then follows a grid of its
pixels through the library's stages from Python — the camera's rays, their hits on the plane,
dgtex.pixel_footprints() — and draws the footprint ellipses in texture space over the checker:
each ellipse is the region of the texture that pixel's filter reads. Near the camera they are
small and round; towards the horizon they stretch along the view. The J found this way is
checked against the renderer's own (its `jacobian` AOV): one data path.

    python3 examples/python/footprint_ellipses.py [OUTPUT.png]   (default python-footprints.png)
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Ellipse  # noqa: E402

import dgtex  # noqa: E402

SQUARES = 8  # checker squares per unit of u and v
SCENE = {
    "camera": {"eye": [0, 1.6, 6], "target": [0, 0, -4], "up": [0, 1, 0], "fov_y": 40,
               "width": 480, "height": 270},
    "render": {"spp": 1, "filter": "ewa", "background": [0.55, 0.7, 0.9],
               "ambient": [0.25, 0.25, 0.25]},
    "textures": {"checker": {"type": "checker", "squares": SQUARES,
                             "colors": [[0.9, 0.9, 0.9], [0.1, 0.1, 0.1]]}},
    "materials": {"floor": {"type": "diffuse", "color": [1, 1, 1], "texture": "checker",
                            "uv_scale": [0.125, 0.125]}},
    "objects": [{"type": "plane", "name": "floor", "material": "floor",
                 "transform": {"rotate": [1, 0, 0, -90]}}],
    "lights": [{"type": "directional", "direction": [-0.3, -1, -0.4], "intensity": 0.8}],
}


def main(output):
    image, aovs = dgtex.render(SCENE, aovs=["jacobian"])
    h, w, _ = image.shape
    c = SCENE["camera"]
    camera = dgtex.Camera.look_at(c["eye"], c["target"], c["up"], c["fov_y"], w, h)
    # The floor: the scene's plane rotated onto y = 0 (object v → world −z), (u, v) scaled by
    # uv_scale 1/8, so one unit of texture is 8 world units.
    floor = dgtex.Plane(origin=[0, 0, 0], edge_u=[8, 0, 0], edge_v=[0, 0, -8])
    jj, ii = np.mgrid[h // 2 + 6:h:22, 12:w:40]
    ij = np.column_stack([ii.ravel(), jj.ravel()]) + 0.5  # pixel centres
    rays = camera.ray_differentials(ij)
    t = -rays.origin[:, 1] / rays.direction[:, 1]
    keep = t > 0
    ij, t = ij[keep], t[keep]
    hit = rays.origin[keep] + t[:, None] * rays.direction[keep]
    uv = floor.uv_of(hit)
    fp = dgtex.pixel_footprints(camera, floor, ij, uv)
    assert fp.valid.all()
    # The renderer's J at the same pixels (AOV channels: du/di, dv/di, du/dj, dv/dj).
    rendered = aovs["jacobian"][ij[:, 1].astype(int), ij[:, 0].astype(int)].reshape(-1, 2, 2)
    np.testing.assert_allclose(fp.jacobian, rendered, rtol=1e-4, atol=1e-9)
    ii, jj = ij[:, 0] - 0.5, ij[:, 1] - 0.5
    scale = 6.0  # ellipses drawn 6× their size, so the near ones are visible

    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 4.6))
    left.imshow(np.clip(image, 0, 1) ** (1 / 2.2))
    left.plot(ii + 0.5, jj + 0.5, "r.", ms=3)
    left.set_title("dgtex.render(): the pixels sampled")
    left.axis("off")

    u0, v0 = uv.min(0) - 0.05
    u1, v1 = uv.max(0) + 0.05
    us, vs = np.meshgrid(np.linspace(u0, u1, 600), np.linspace(v0, v1, 600))
    checker = (np.floor(us * SQUARES) + np.floor(vs * SQUARES)) % 2
    right.imshow(checker, extent=(u0, u1, v0, v1), origin="lower", cmap="Greys_r", vmin=-0.3,
                 vmax=1.6)
    for c, a, b, axis in zip(uv, fp.major_diameter, fp.minor_diameter, fp.major_axis):
        right.add_patch(Ellipse(c, a * scale, b * scale,
                                angle=np.degrees(np.arctan2(axis[1], axis[0])),
                                fill=False, color="red", lw=1))
    right.set_xlim(u0, u1)
    right.set_ylim(v0, v1)
    right.set_aspect("equal")
    right.set_xlabel("u")
    right.set_ylabel("v")
    right.set_title(f"their footprints in texture space (×{scale:g}): dgtex.pixel_footprints")
    fig.tight_layout()
    # The figure's pixels (display values already) through dgtex's atomic, checked write.
    fig.set_dpi(110)
    fig.canvas.draw()
    pixels = np.asarray(fig.canvas.buffer_rgba())[:, :, :3] / 255.0
    dgtex.save_image(output, pixels, transfer="linear")
    print(f"footprint_ellipses: wrote {os.path.abspath(output)} ({len(uv)} footprints)")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "python-footprints.png")
