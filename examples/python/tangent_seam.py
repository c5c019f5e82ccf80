#!/usr/bin/env python3
"""MikkTSpace and the seed's §2 tangents at a mirrored-UV seam, from Python.

A flat strip whose right half repeats the left half's texture mirrored (u runs back from the
seam), sharing the seam's vertices, as a mirrored UV island does. MikkTSpace
(dgtex.mikktspace_tangents) splits each seam vertex: the corners on the left get +x with sign
+1, those on the right −x with sign −1, so a normal map baked on either half reads right. The
seed's method (dgtex.tangents) keeps one tangent per vertex: across the seam the two halves'
directions cancel, and those vertices fall back to an arbitrary frame. The figure draws both;
the script checks the split and the fallback.

    python3 examples/python/tangent_seam.py [OUTPUT.png]   (default tangent-seam.png)
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import dgtex  # noqa: E402

N = 4  # quads per half along x, and along y


def strip():
    """Vertices on a (2N + 1) × (N + 1) grid in z = 0; u = |x| mirrored about x = 0."""
    xs = np.linspace(-1, 1, 2 * N + 1)
    ys = np.linspace(0, 1, N + 1)
    x, y = np.meshgrid(xs, ys)
    p = np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])
    uv = np.column_stack([1 - np.abs(p[:, 0]), p[:, 1]])  # the seam x = 0 is u = 1
    t = []
    w = 2 * N + 1
    for r in range(N):
        for c in range(2 * N):
            a = r * w + c
            t += [[a, a + 1, a + w + 1], [a, a + w + 1, a + w]]
    return p, np.array(t), uv


def main(output):
    p, t, uv = strip()
    mesh = dgtex.Mesh(p, t, normals=np.tile([0, 0, 1.0], (len(p), 1)), uvs=uv)
    mt, derived = dgtex.mikktspace_tangents(mesh)
    seed = dgtex.tangents(mesh)
    assert derived.all()
    # MikkTSpace: +x with sign +1 on the left half, −x with sign −1 on the mirrored right half.
    centroid_x = p[t][:, :, 0].mean(axis=1)
    left = centroid_x < 0
    assert np.allclose(mt[left][:, :, :3], [1, 0, 0], atol=1e-6) and (mt[left][:, :, 3] == 1).all()
    assert np.allclose(mt[~left][:, :, :3], [-1, 0, 0], atol=1e-6)
    assert (mt[~left][:, :, 3] == -1).all()
    seam = np.isclose(p[:, 0], 0)
    split = sum(len({tuple(mt[f, k]) for f, k in zip(*np.nonzero(t == v))}) > 1
                for v in np.nonzero(seam)[0])
    assert split == seam.sum(), split
    print(f"{seam.sum()} seam vertices: MikkTSpace splits {split}; "
          f"the seed's tangents there: {np.round(seed[seam][:, :3], 3).tolist()}")

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6), sharey=True)
    for ax, title in zip(axes, ["MikkTSpace: one tangent per corner (split at the seam)",
                                "seed §2: one tangent per vertex"]):
        ax.triplot(p[:, 0], p[:, 1], t, color="0.8", lw=0.8)
        ax.axvline(0, color="tab:red", lw=1, ls="--")
        ax.set_aspect("equal")
        ax.set_title(title, fontsize=10)
        ax.set_xlim(-1.15, 1.15)
        ax.set_ylim(-0.15, 1.15)
    # Corners drawn a little inside their triangle, so a split vertex shows both of its tangents.
    corners = p[t][:, :, :2]
    inside = corners + 0.25 * (corners.mean(axis=1, keepdims=True) - corners)
    colour = np.where(mt[:, :, 3] > 0, "tab:blue", "tab:orange")
    axes[0].quiver(inside[..., 0].ravel(), inside[..., 1].ravel(), mt[..., 0].ravel(),
                   mt[..., 1].ravel(), color=colour.ravel(), scale=28, width=0.004)
    axes[1].quiver(p[:, 0], p[:, 1], seed[:, 0], seed[:, 1],
                   color=np.where(seed[:, 3] > 0, "tab:blue", "tab:orange"), scale=14, width=0.006)
    axes[0].text(-1.1, -0.12, "orange: sign −1 (mirrored), blue: +1", fontsize=8)
    axes[1].text(-1.1, -0.12, "seam vertices: the halves cancel, a fallback frame", fontsize=8)
    fig.tight_layout()
    # The figure's pixels (display values already) through dgtex's atomic, checked write.
    fig.set_dpi(110)
    fig.canvas.draw()
    pixels = np.asarray(fig.canvas.buffer_rgba())[:, :, :3] / 255.0
    dgtex.save_image(output, pixels, transfer="linear")
    print(f"wrote {output}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "tangent-seam.png")
