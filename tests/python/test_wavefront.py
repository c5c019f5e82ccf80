"""Ray differentials through a mirror and glass sphere against finite differences of the
reflected and refracted rays of neighbouring pixels, traced in numpy."""
import numpy as np
import pytest

import dgtex
from conftest import hit_sphere, look_at_rays, sphere_uv

EYE, TARGET, UP, FOV, W, H = [0, -5, 1], [0, 0, 0], [0, 0, 1], 30, 120, 90
R = 1.2


def trace(ij, event, eta=1.5):
    """Hit point and outgoing direction of each pixel's ray at the sphere, in numpy."""
    o, d = look_at_rays(EYE, TARGET, UP, FOV, W, H, ij)
    x = o + hit_sphere(o, d, R)[:, None] * d
    n = x / R  # outward: faces the incoming ray
    c = -np.einsum("ij,ij->i", d, n)
    if event == "reflect":
        out = d + 2 * c[:, None] * n
    else:
        mu = 1 / eta
        ct = np.sqrt(1 - mu * mu * (1 - c * c))
        out = mu * d + (mu * c - ct)[:, None] * n
    return x, out


def fd(ij, event, h=1e-4):
    dx, dd = [], []
    for e in (np.array([h, 0]), np.array([0, h])):
        xp, dp = trace(ij + e, event)
        xm, dm = trace(ij - e, event)
        dx.append((xp - xm) / (2 * h))
        dd.append((dp - dm) / (2 * h))
    return np.stack(dx, 1), np.stack(dd, 1)


@pytest.fixture
def setup(rng):
    cam = dgtex.Camera.look_at(EYE, TARGET, UP, FOV, W, H)
    ij = np.column_stack([rng.uniform(45, 75, 200), rng.uniform(30, 60, 200)])
    o, d = look_at_rays(EYE, TARGET, UP, FOV, W, H, ij)
    t = hit_sphere(o, d, R)
    x = o + t[:, None] * d
    ok = np.isfinite(t) & (np.abs(np.einsum("ij,ij->i", x / R, d)) > 0.4)
    ij, t, x = ij[ok], t[ok], x[ok]
    uv = sphere_uv(x, R)
    ok = (uv[:, 0] > 0.02) & (uv[:, 0] < 0.98)
    return cam, ij[ok], t[ok], uv[ok]


@pytest.mark.parametrize("event", ["reflect", "refract"])
def test_differentials_after_the_event_equal_finite_differences(setup, event):
    cam, ij, t, uv = setup
    assert len(ij) > 100
    rays = cam.ray_differentials(ij)
    # Transfer from the rays' own origins: a pinhole camera's rays start on the near plane
    # (numpy's t runs from the eye).
    t_ray = t - np.linalg.norm(rays.origin - np.asarray(EYE, float), axis=1)
    rays = dgtex.advance(rays, t_ray)
    hits = dgtex.neighborhoods(dgtex.Sphere(R), uv)
    out = dgtex.reflect(rays, hits) if event == "reflect" else dgtex.refract(rays, hits, 1.0, 1.5)
    assert out.valid.all()
    x, d = trace(ij, event)
    np.testing.assert_allclose(out.origin, x, atol=1e-9)
    np.testing.assert_allclose(out.direction, d, atol=1e-9)
    dx, dd = fd(ij, event)
    np.testing.assert_allclose(out.dorigin_dij, dx, atol=1e-6)
    np.testing.assert_allclose(out.ddirection_dij, dd, atol=1e-6)


def test_total_internal_reflection_is_a_status():
    # Inside glass (n = 1.5), a ray at 60° from the normal of a flat interface cannot leave.
    d = np.array([[np.sin(np.radians(60)), 0, np.cos(np.radians(60))]])
    rays = dgtex.RayDifferentials(np.zeros((1, 3)), d, np.zeros((1, 2, 3)), np.zeros((1, 2, 3)))
    hits = dgtex.neighborhoods(dgtex.Plane([0, 0, 0], [1, 0, 0], [0, 1, 0]), np.array([[0.0, 0.0]]))
    out = dgtex.refract(rays, hits, 1.5, 1.0)
    assert not out.valid[0]
    assert out.status[0] == dgtex.Status.total_internal_reflection
    assert dgtex.refract(rays, hits, 1.0, 1.5).valid[0]
    with pytest.raises(ValueError, match="eta_t"):
        dgtex.refract(rays, hits, 1.0, -1.0)


def test_advance_moves_origin_and_spread_and_keeps_failures(rng):
    o = rng.normal(size=(5, 3))
    d = rng.normal(size=(5, 3))
    x, dd = rng.normal(size=(5, 2, 3)), rng.normal(size=(5, 2, 3))
    o[4, 0] = np.nan
    rays = dgtex.RayDifferentials(o, d, x, dd)
    assert list(rays.valid) == [True] * 4 + [False]
    t = np.array([0.5, 1, 2, np.inf, 1])
    moved = dgtex.advance(rays, t)
    unit = d / np.linalg.norm(d, axis=1)[:, None]
    np.testing.assert_allclose(moved.origin[:3], o[:3] + t[:3, None] * unit[:3])
    np.testing.assert_allclose(moved.dorigin_dij[:3], x[:3] + t[:3, None, None] * dd[:3])
    assert list(moved.status[3:]) == [dgtex.Status.non_finite_input] * 2
