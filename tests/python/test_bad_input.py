"""Shapes, dtypes, NaN and empty arrays on every batched call; no copies of native input."""
import numpy as np
import pytest

import dgtex

SPHERE = dgtex.Sphere(1)
CAM = dgtex.Camera.look_at([0, -5, 0], [0, 0, 0], [0, 0, 1], 40, 32, 24)


def derivs(n, dtype=np.float64):
    rng = np.random.default_rng(1)
    return [rng.normal(size=(n, 3)).astype(dtype) for _ in range(6)]


@pytest.mark.parametrize("call,arg", [
    (lambda a: dgtex.neighborhoods(SPHERE, a), "uv"),
    (lambda a: CAM.ray_differentials(a), "ij"),
    (lambda a: dgtex.footprints(a), "J"),
    (lambda a: dgtex.norm(a), "J"),
    (lambda a: dgtex.neighborhoods_from_derivatives(a, *derivs(2)[1:]), "P"),
])
def test_wrong_shapes_name_the_argument_and_the_expected_shape(call, arg):
    for bad in (np.zeros((3, 5)), np.zeros(4), np.zeros((2, 2, 2, 2))):
        with pytest.raises(ValueError, match=rf"{arg}: expected shape \(N, "):
            call(bad)
    with pytest.raises(ValueError, match=rf"{arg}: expected real numbers, got dtype"):
        call(np.array([["a", "b"]]))
    with pytest.raises(ValueError, match=rf"{arg}: expected real numbers"):
        call(np.zeros((2, 2), complex))
    with pytest.raises(ValueError, match=rf"{arg}: expected an array"):
        call(None)


def test_a_mismatched_length_names_the_argument():
    d = derivs(4)
    d[3] = d[3][:3]
    with pytest.raises(ValueError, match=r"Puu: expected shape \(4, 3\), got \(3, 3\)"):
        dgtex.neighborhoods_from_derivatives(*d)
    with pytest.raises(ValueError, match=r"uv: expected shape \(4, 2\)"):
        dgtex.neighborhoods_from_derivatives(*derivs(4), uv=np.zeros((5, 2)))
    with pytest.raises(ValueError, match=r"uv: expected shape \(3, 2\)"):
        dgtex.pixel_footprints(CAM, SPHERE, np.zeros((3, 2)), np.zeros((2, 2)))
    rays = CAM.ray_differentials(np.zeros((3, 2)))
    with pytest.raises(ValueError, match="2 neighbourhoods for 3 rays"):
        dgtex.reflect(rays, dgtex.neighborhoods(SPHERE, np.full((2, 2), 0.5)))
    with pytest.raises(ValueError, match="precision"):
        dgtex.jacobian_at_hit(rays, dgtex.neighborhoods(SPHERE, np.full((3, 2), 0.5, np.float32)))
    with pytest.raises(TypeError, match="surface: expected a dgtex surface"):
        dgtex.neighborhoods("sphere", np.zeros((1, 2)))


@pytest.mark.parametrize("n", [0, 1, 17])
def test_empty_and_short_batches(n):
    uv = np.full((n, 2), 0.4)
    nb = dgtex.neighborhoods(SPHERE, uv)
    assert len(nb) == n and nb.position.shape == (n, 3) and nb.metric.shape == (n, 2, 2)
    assert nb.hessian.shape == (n, 3, 3) and nb.valid.shape == (n,)
    fp = dgtex.pixel_footprints(CAM, SPHERE, np.full((n, 2), 12.0), uv)
    assert fp.jacobian.shape == (n, 2, 2)
    assert dgtex.norm(np.zeros((n, 2, 2))).shape == (n,)
    rays = CAM.ray_differentials(np.full((n, 2), 3.0))
    assert dgtex.reflect(rays, nb).direction.shape == (n, 3)
    tex = dgtex.Texture(np.ones((4, 4, 3), np.float32))
    assert tex.sample(uv, np.zeros((n, 2, 2))).shape == (n, 3)
    assert dgtex.neighborhoods_from_derivatives(*derivs(n)).position.shape == (n, 3)


def test_nan_is_a_status_everywhere():
    nan = np.nan
    nb = dgtex.neighborhoods(SPHERE, np.array([[nan, 0.5]]))
    assert nb.status[0] == dgtex.Status.non_finite_input
    d = derivs(2)
    d[1][1, 0] = nan
    assert list(dgtex.neighborhoods_from_derivatives(*d).valid) == [True, False]
    assert not CAM.ray_differentials(np.array([[nan, 1.0]])).valid[0]
    fp = dgtex.footprints(np.array([[[nan, 0], [0, 1]]]))
    assert fp.status[0] == dgtex.Status.non_finite_input and fp.major_diameter[0] == 0
    assert np.isnan(dgtex.norm(np.array([[[nan, 0], [0, 1]]]))[0])  # a norm of NaN is NaN
    tex = dgtex.Texture(np.ones((4, 4), np.float32))
    np.testing.assert_array_equal(tex.sample(np.array([[nan, 0.5]]), np.zeros((1, 2, 2))), [[0]])


def test_bad_parameters_raise_value_errors():
    with pytest.raises(ValueError, match="radius"):
        dgtex.Sphere(-1)
    with pytest.raises(ValueError, match="R"):
        dgtex.Torus(np.nan, 1)
    with pytest.raises(ValueError, match="eye equals target"):
        dgtex.Camera.look_at([0, 0, 0], [0, 0, 0], [0, 0, 1], 40, 10, 10)
    with pytest.raises(ValueError, match="fov_y_deg"):
        dgtex.Camera.look_at([0, 0, 1], [0, 0, 0], [0, 1, 0], 180, 10, 10)
    with pytest.raises(ValueError, match="width"):
        dgtex.Camera.look_at([0, 0, 1], [0, 0, 0], [0, 1, 0], 40, 0, 10)
    with pytest.raises(ValueError, match=r"eye: expected shape \(3,\)"):
        dgtex.Camera.look_at([0, 1], [0, 0, 0], [0, 1, 0], 40, 10, 10)
    with pytest.raises(ValueError, match="singular"):
        dgtex.Camera(np.zeros((4, 4)), 10, 10)
    with pytest.raises(ValueError, match=r"control_points: expected shape \(4, 4, 3\)"):
        dgtex.BezierPatch(np.zeros((3, 4, 3)))


def test_a_texture_over_the_texel_budget_is_refused_naming_it():
    ribs = "/usr/share/assimp/models/glTF2/ClearCoat-glTF/RibsNormal.png"  # 512 x 512
    scene = {"camera": {"width": 4, "height": 4},
             "textures": {"r": {"type": "image", "path": ribs}},
             "materials": {"m": {"type": "diffuse", "texture": "r"}},
             "objects": [{"type": "sphere", "material": "m"}]}
    with pytest.raises(ValueError, match=r"textures\.r: .*RibsNormal\.png: 512x512 is over the "
                                         r"texture budget of 262143 texels"):
        dgtex.render(scene, max_texture_texels=512 * 512 - 1)
    image, _ = dgtex.render(scene, max_texture_texels=512 * 512)
    assert image.shape == (4, 4, 3)
    with pytest.raises(ValueError, match="max_texture_texels"):
        dgtex.render(scene, max_texture_texels=0)


def test_contiguous_native_input_is_not_copied():
    uv64 = np.full((100, 2), 0.3)
    uv32 = uv64.astype(np.float32)
    before = dgtex._core._conversions()
    dgtex.neighborhoods(SPHERE, uv64)
    dgtex.neighborhoods(SPHERE, uv32)
    dgtex.neighborhoods_from_derivatives(*derivs(50))
    dgtex.neighborhoods_from_derivatives(*derivs(50, np.float32))
    CAM.ray_differentials(uv64)
    dgtex.footprints(np.zeros((10, 2, 2)))
    assert dgtex._core._conversions() == before
    # Anything else is converted, once per argument, and counted.
    dgtex.neighborhoods(SPHERE, np.full((10, 2), 1, dtype=np.int64))
    dgtex.neighborhoods(SPHERE, np.asfortranarray(np.full((10, 2), 0.3)))
    dgtex.neighborhoods(SPHERE, uv64[::2])
    assert dgtex._core._conversions() == before + 3
    # A misaligned float64 view is copied rather than read unaligned.
    raw = np.zeros(201 * 8 + 8, np.uint8)[4:4 + 200 * 8].view(np.float64).reshape(100, 2)
    raw[:] = 0.3
    assert dgtex.neighborhoods(SPHERE, raw).valid.all()
    assert dgtex._core._conversions() == before + 4
