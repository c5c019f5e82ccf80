"""Meshes: loading, §2 tangents on a mesh with known UVs, §3 curvature of a sphere mesh."""
import numpy as np
import pytest

import dgtex


def grid(n=8, mirrored=False):
    x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    p = np.column_stack([x.ravel(), y.ravel(), np.zeros(n * n)])
    uv = p[:, :2].copy()
    if mirrored:
        uv[:, 0] = 1 - uv[:, 0]
    t = []
    for r in range(n - 1):
        for c in range(n - 1):
            a = r * n + c
            t += [[a, a + 1, a + n + 1], [a, a + n + 1, a + n]]
    return p, np.array(t), uv


@pytest.mark.parametrize("mirrored", [False, True])
def test_tangents_follow_u_and_the_sign_says_mirrored(mirrored):
    p, t, uv = grid(mirrored=mirrored)
    mesh = dgtex.Mesh(p, t, normals=np.tile([0, 0, 1.0], (len(p), 1)), uvs=uv)
    tan = dgtex.tangents(mesh)
    assert tan.shape == (len(p), 4)
    np.testing.assert_allclose(tan[:, :3], [[-1 if mirrored else 1, 0, 0]] * len(p), atol=1e-12)
    # bitangent = w · n × t must run along +v (= +y here) either way.
    b = tan[:, 3:] * np.cross([0, 0, 1.0], tan[:, :3])
    np.testing.assert_allclose(b, [[0, 1, 0]] * len(p), atol=1e-12)
    # MikkTSpace agrees here (per corner): the same frame at every corner of every triangle.
    mt, derived = dgtex.mikktspace_tangents(mesh)
    assert mt.shape == (len(t), 3, 4) and mt.dtype == np.float32 and derived.all()
    np.testing.assert_allclose(mt.reshape(-1, 4), tan[np.asarray(t).reshape(-1)], atol=1e-6)


def sphere_mesh(n=40):
    """A UV sphere of radius 1 in numpy, wound outwards (x_θ × x_φ points out)."""
    th, ph = np.meshgrid(np.linspace(0.1, np.pi - 0.1, n), np.linspace(0, 2 * np.pi, 2 * n,
                                                                          endpoint=False))
    p = np.column_stack([(np.sin(th) * np.cos(ph)).ravel(), (np.sin(th) * np.sin(ph)).ravel(),
                         np.cos(th).ravel()])
    t = []
    for a in range(2 * n):
        b = (a + 1) % (2 * n)
        for k in range(n - 1):
            t += [[a * n + k, b * n + k + 1, b * n + k], [a * n + k, a * n + k + 1, b * n + k + 1]]
    return p, np.array(t)


def test_curvature_of_a_sphere_mesh_is_one_over_r():
    p, t = sphere_mesh()
    c = dgtex.curvature(dgtex.Mesh(p, t))
    interior = np.abs(p[:, 2]) < 0.9
    assert c["valid"][interior].all()
    # The triangles wind outwards, so normals point out and the sphere bends away: κ = −1.
    np.testing.assert_allclose(c["mean_curvature"][interior], -1, atol=0.02)
    np.testing.assert_allclose(c["gaussian_curvature"][interior], 1, atol=0.04)
    assert set(c) == {"kappa1", "kappa2", "mean_curvature", "gaussian_curvature",
                      "direction1", "direction2", "valid"}


def test_load_mesh_reads_what_was_written(tmp_path):
    obj = tmp_path / "quad.obj"
    obj.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                   "f 1/1 2/2 3/3 4/4\n")
    m = dgtex.load_mesh(obj)
    assert m.positions.shape == (4, 3) and m.triangles.shape == (2, 3)
    assert m.triangles.dtype == np.int32 and m.uvs.shape == (4, 2)
    np.testing.assert_allclose(np.sort(m.positions[:, 0]), [0, 0, 1, 1])
    assert not m.positions.flags.writeable


def test_bad_meshes_say_where(tmp_path):
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nf 1 2 7\n")
    with pytest.raises(ValueError, match="bad.obj"):
        dgtex.load_mesh(bad)
    with pytest.raises(ValueError, match="not a regular file"):
        dgtex.load_mesh(tmp_path)  # a directory
    with pytest.raises(ValueError, match="no-such.obj"):
        dgtex.load_mesh(tmp_path / "no-such.obj")
    with pytest.raises(ValueError, match="face 0 has vertex index 3"):
        dgtex.Mesh(np.zeros((3, 3)), [[0, 1, 3]])
    with pytest.raises(ValueError, match="triangles: expected integer"):
        dgtex.Mesh(np.zeros((3, 3)), np.array([[0.0, 1, 2]]))
    with pytest.raises(ValueError, match="non-finite position"):
        dgtex.Mesh(np.array([[0, 0, np.nan], [1, 0, 0], [0, 1, 0]]), [[0, 1, 2]])
    with pytest.raises(ValueError, match=r"uvs: expected shape \(3, 2\)"):
        dgtex.Mesh(np.eye(3), [[0, 1, 2]], uvs=np.zeros((2, 2)))
    with pytest.raises(ValueError, match="mode"):
        dgtex.tangents(dgtex.Mesh(np.eye(3), [[0, 1, 2]]), mode="gltf")
