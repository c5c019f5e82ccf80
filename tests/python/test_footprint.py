"""J against finite differences of (u, v) from numpy ray casting; ellipses and norms against
numpy's SVD and the norms' definitions."""
import numpy as np
import pytest

import dgtex
from conftest import hit_sphere, look_at_rays, sphere_uv

EYE, TARGET, UP, FOV, W, H = [0.3, -6, 2], [0, 0, 0.2], [0, 0, 1], 35, 160, 120
R = 1.7


def uv_at_pixels(ij):
    o, d = look_at_rays(EYE, TARGET, UP, FOV, W, H, ij)
    t = hit_sphere(o, d, R)
    return sphere_uv(o + t[:, None] * d, R)


def pixels_on_the_sphere(rng, n=300):
    """Pixels whose rays (and their ±h neighbours) hit the sphere away from the silhouette,
    the poles and the u seam."""
    ij = np.column_stack([rng.uniform(40, 120, 4 * n), rng.uniform(30, 90, 4 * n)])
    uv = uv_at_pixels(ij)
    ok = np.isfinite(uv).all(1) & (uv[:, 1] > 0.15) & (uv[:, 1] < 0.85)
    ok &= (uv[:, 0] > 0.02) & (uv[:, 0] < 0.98)
    o, d = look_at_rays(EYE, TARGET, UP, FOV, W, H, ij)
    x = o + hit_sphere(o, d, R)[:, None] * d
    ok &= np.abs(np.einsum("ij,ij->i", x / R, d)) > 0.3  # not grazing
    return ij[ok][:n], uv[ok][:n]


def finite_difference_jacobian(ij, h=1e-3):
    rows = []
    for e in (np.array([h, 0]), np.array([0, h])):
        du = (uv_at_pixels(ij + e) - uv_at_pixels(ij - e)) / (2 * h)
        rows.append(du)
    return np.stack(rows, axis=1)  # (N, 2, 2): rows ∂(u,v)/∂i, ∂(u,v)/∂j


@pytest.fixture(scope="module")
def camera():
    return dgtex.Camera.look_at(EYE, TARGET, UP, FOV, W, H)


def test_the_camera_is_the_look_at_camera_numpy_builds(camera, rng):
    ij = rng.uniform(0, [W, H], (100, 2))
    rays = camera.ray_differentials(ij)
    _, d = look_at_rays(EYE, TARGET, UP, FOV, W, H, ij)
    np.testing.assert_allclose(rays.direction, d, atol=1e-12)
    p = camera.project(np.asarray(EYE) + 5 * d)
    np.testing.assert_allclose(p.ij, ij, atol=1e-9)
    assert p.valid.all() and (p.w > 0).all()


def test_pixel_footprints_equal_finite_differences_of_ray_cast_uv(camera, rng):
    ij, uv = pixels_on_the_sphere(rng)
    assert len(ij) >= 200
    fp = dgtex.pixel_footprints(camera, dgtex.Sphere(R), ij, uv)
    assert fp.valid.all()
    fd = finite_difference_jacobian(ij)
    scale = np.abs(fd).max(axis=(1, 2))[:, None, None]
    np.testing.assert_allclose(fp.jacobian / scale, fd / scale, atol=2e-6)


def test_the_jacobian_stage_equals_the_batched_pixel_footprints(camera, rng):
    ij, uv = pixels_on_the_sphere(rng, 150)
    rays = camera.ray_differentials(ij)
    hits = dgtex.neighborhoods(dgtex.Sphere(R), uv)
    j_stage = dgtex.jacobian_at_hit(rays, hits)
    assert j_stage.valid.all()
    fp, nb = dgtex.pixel_footprints(camera, dgtex.Sphere(R), ij, uv, neighborhoods=True)
    np.testing.assert_allclose(j_stage.jacobian, fp.jacobian, rtol=1e-10, atol=1e-14)
    np.testing.assert_allclose(nb.gaussian_curvature, hits.gaussian_curvature, rtol=1e-12)
    # The same J from plain arrays.
    j_arrays = dgtex.jacobian_at_hit(rays, hits.position, hits.normal, hits.tangents)
    np.testing.assert_array_equal(j_arrays.jacobian, j_stage.jacobian)


def test_float32_follows_float64(camera, rng):
    ij, uv = pixels_on_the_sphere(rng, 100)
    f64 = dgtex.pixel_footprints(camera, dgtex.Sphere(R), ij, uv)
    f32 = dgtex.pixel_footprints(camera, dgtex.Sphere(R), ij.astype(np.float32),
                                 uv.astype(np.float32))
    assert f32.dtype == np.float32 and f32.jacobian.dtype == np.float32
    scale = np.abs(f64.jacobian).max(axis=(1, 2))[:, None, None]
    np.testing.assert_allclose(f32.jacobian / scale, f64.jacobian / scale, atol=2e-4)


def test_ellipses_are_the_singular_value_decomposition(rng):
    j = rng.normal(size=(500, 2, 2)) * rng.uniform(1e-3, 10, (500, 1, 1))
    fp = dgtex.footprints(j)
    assert fp.valid.all()
    s = np.linalg.svd(j, compute_uv=False)
    np.testing.assert_allclose(fp.major_diameter, s[:, 0], rtol=1e-12)
    np.testing.assert_allclose(fp.minor_diameter, s[:, 1], rtol=1e-9)
    # The major axis is the direction [du dv] of largest stretch: |a|·σ₁ = max |[di dj] J|,
    # the right singular vector of J in the row convention.
    _, _, vt = np.linalg.svd(j)
    np.testing.assert_allclose(np.abs(np.einsum("ni,ni->n", fp.major_axis, vt[:, 0])), 1,
                               atol=1e-9)
    np.testing.assert_allclose(np.einsum("ni,ni->n", fp.major_axis, fp.minor_axis), 0, atol=1e-12)


def test_norms_are_their_definitions(rng):
    j = rng.normal(size=(400, 2, 2))
    a = np.abs(j)
    expected = {
        # Row convention: [du dv] = [di dj]·J, so ‖J‖₁ is the largest row sum, ‖J‖∞ the column.
        "L1": a.sum(axis=2).max(axis=1),
        "Linf": a.sum(axis=1).max(axis=1),
        "heckbert": np.linalg.norm(j, axis=2).max(axis=1),
        "sigma1": np.linalg.svd(j, compute_uv=False)[:, 0],
        "area": np.sqrt(np.abs(np.linalg.det(j))),
    }
    assert set(expected) == set(dgtex.NORMS)
    # §13's two that are not norms: σ₂, and the seed's printed "L2" (formulas.md §13: it is
    # √((|tr J| + √(tr² − 4 det J))/2), undefined where the radicand is negative).
    expected["sigma2"] = np.linalg.svd(j, compute_uv=False)[:, 1]
    tr, det = np.trace(j, axis1=1, axis2=2), np.linalg.det(j)
    rad = tr * tr - 4 * det
    with np.errstate(invalid="ignore"):
        expected["seed_printed_l2_incorrect"] = np.where(
            rad >= 0, np.sqrt((np.abs(tr) + np.sqrt(np.maximum(rad, 0))) / 2), np.nan)
    assert set(expected) == set(dgtex.MEASURES)
    assert np.isnan(expected["seed_printed_l2_incorrect"]).any()
    for kind, want in expected.items():
        np.testing.assert_allclose(dgtex.norm(j, kind), want, rtol=1e-9, atol=1e-15,
                                   err_msg=kind)
    j3 = rng.normal(size=(50, 2, 3))
    np.testing.assert_allclose(dgtex.norm(j3, "sigma1"),
                               np.linalg.svd(j3, compute_uv=False)[:, 0], rtol=1e-12)
    with pytest.raises(ValueError, match="kind: expected one of L1"):
        dgtex.norm(j, "L2")


def test_an_orthographic_camera_has_one_jacobian_on_a_plane():
    cam = dgtex.Camera.orthographic([0, 0, 5], [0, 0, 0], [0, 1, 0], 4.0, 100, 50)
    ij = dgtex.pixel_centers(100, 50)
    rays = cam.ray_differentials(ij)
    assert rays.valid.all()
    # Plane z = 0 with (u, v) = (x, y): 4 world units over 50 pixels each way, j down = −y.
    t = -rays.origin[:, 2] / rays.direction[:, 2]
    x = rays.origin + t[:, None] * rays.direction
    hits = dgtex.neighborhoods(dgtex.Plane(), x[:, :2].copy())
    j = dgtex.jacobian_at_hit(dgtex.advance(rays, 0.0), hits).jacobian
    np.testing.assert_allclose(j, np.broadcast_to([[0.08, 0], [0, -0.08]], j.shape), atol=1e-12)
