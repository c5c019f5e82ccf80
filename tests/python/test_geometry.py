"""Neighbourhoods against closed forms, and the numpy-surface path against the built-ins."""
import numpy as np
import pytest

import dgtex


@pytest.mark.parametrize("dtype,tol", [(np.float64, 1e-12), (np.float32, 2e-5)])
def test_sphere_matches_its_closed_form(rng, dtype, tol):
    r = 2.5
    uv = np.column_stack([rng.uniform(0, 1, 500), rng.uniform(0.05, 0.95, 500)]).astype(dtype)
    nb = dgtex.neighborhoods(dgtex.Sphere(r), uv)
    assert nb.dtype == dtype and len(nb) == 500
    assert nb.valid.all() and (nb.status == dgtex.Status.ok).all()
    phi, theta = 2 * np.pi * uv[:, 0].astype(float), np.pi * (uv[:, 1].astype(float) - 0.5)
    x = r * np.column_stack([np.cos(theta) * np.cos(phi), np.cos(theta) * np.sin(phi),
                             np.sin(theta)])
    np.testing.assert_allclose(nb.position, x, atol=tol * r * 10)
    # The normal x_u × x_v points outwards; κ > 0 bends towards n, so an outward sphere has
    # κ = −1/r (docs/conventions.md).
    np.testing.assert_allclose(nb.normal, x / r, atol=tol * 10)
    np.testing.assert_allclose(nb.gaussian_curvature, 1 / r**2, rtol=tol * 10)
    np.testing.assert_allclose(nb.mean_curvature, -1 / r, rtol=tol * 10)
    np.testing.assert_allclose(nb.kappa1, -1 / r, rtol=tol * 10)
    np.testing.assert_allclose(nb.kappa2, -1 / r, rtol=tol * 10)
    # G = T Tᵀ of x_u = 2π ∂x/∂φ, x_v = π ∂x/∂θ: diag((2π r cos θ)², (π r)²).
    g = nb.metric.astype(float)
    np.testing.assert_allclose(g[:, 0, 0], (2 * np.pi * r * np.cos(theta)) ** 2, rtol=tol * 10)
    np.testing.assert_allclose(g[:, 1, 1], (np.pi * r) ** 2, rtol=tol * 10)
    np.testing.assert_allclose(g[:, 0, 1], 0, atol=tol * 100 * r * r)
    t = nb.tangents.astype(float)
    np.testing.assert_allclose(np.einsum("nij,nkj->nik", t, t), g, rtol=tol * 10, atol=tol * 100)


def test_torus_gaussian_curvature_changes_sign_as_the_closed_form(rng):
    big_r, r = 3.0, 1.0
    uv = rng.uniform(0, 1, (400, 2))
    nb = dgtex.neighborhoods(dgtex.Torus(big_r, r), uv)
    psi = 2 * np.pi * uv[:, 1]
    k = np.cos(psi) / (r * (big_r + r * np.cos(psi)))
    np.testing.assert_allclose(nb.gaussian_curvature, k, rtol=1e-10, atol=1e-12)
    # Principal curvatures: −1/r across the tube, −cos ψ/(R + r cos ψ) around the axis.
    both = np.sort(np.column_stack([-1 / r * np.ones_like(psi),
                                    -np.cos(psi) / (big_r + r * np.cos(psi))]), axis=1)
    np.testing.assert_allclose(nb.kappa1, both[:, 1], rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(nb.kappa2, both[:, 0], rtol=1e-10, atol=1e-12)
    # Directions: unit, orthogonal, tangent, and direction2 = n × direction1.
    d1, d2, n = nb.direction1, nb.direction2, nb.normal
    np.testing.assert_allclose(np.linalg.norm(d1, axis=1), 1, atol=1e-12)
    np.testing.assert_allclose(np.einsum("ij,ij->i", d1, n), 0, atol=1e-12)
    np.testing.assert_allclose(np.cross(n, d1), d2, atol=1e-12)


def paraboloid_derivatives(x, y, a, b):
    """z = a x² + b y² with (u, v) = (x, y), written in numpy: what a user surface hands over."""
    n = len(x)
    zero, one = np.zeros(n), np.ones(n)
    P = np.column_stack([x, y, a * x * x + b * y * y])
    Pu = np.column_stack([one, zero, 2 * a * x])
    Pv = np.column_stack([zero, one, 2 * b * y])
    Puu = np.column_stack([zero, zero, 2 * a * one])
    Puv = np.zeros((n, 3))
    Pvv = np.column_stack([zero, zero, 2 * b * one])
    return P, Pu, Pv, Puu, Puv, Pvv


def test_a_numpy_surface_at_its_vertex_has_the_textbook_curvatures():
    a, b = 0.7, -0.2
    d = paraboloid_derivatives(np.zeros(3), np.zeros(3), a, b)
    nb = dgtex.neighborhoods_from_derivatives(*d)
    # n = +z there; z = a x² + b y² bends towards +z along x with κ = 2a.
    np.testing.assert_allclose(nb.normal, [[0, 0, 1]] * 3)
    np.testing.assert_allclose(nb.kappa1, 2 * a)
    np.testing.assert_allclose(nb.kappa2, 2 * b)
    np.testing.assert_allclose(nb.gaussian_curvature, 4 * a * b)
    np.testing.assert_allclose(nb.mean_curvature, a + b)
    np.testing.assert_allclose(np.abs(nb.direction1), [[1, 0, 0]] * 3, atol=1e-15)
    np.testing.assert_allclose(nb.uv, 0)


def test_a_numpy_surface_off_its_vertex_matches_monge_closed_forms(rng):
    a, b = 0.7, -0.2
    x, y = rng.uniform(-1, 1, 300), rng.uniform(-1, 1, 300)
    nb = dgtex.neighborhoods_from_derivatives(*paraboloid_derivatives(x, y, a, b),
                                              uv=np.column_stack([x, y]))
    fx, fy = 2 * a * x, 2 * b * y
    w = 1 + fx**2 + fy**2
    k = 4 * a * b / w**2
    h = ((1 + fy**2) * 2 * a + (1 + fx**2) * 2 * b) / (2 * w**1.5)
    np.testing.assert_allclose(nb.gaussian_curvature, k, rtol=1e-12)
    np.testing.assert_allclose(nb.mean_curvature, h, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(nb.uv, np.column_stack([x, y]))


def test_numpy_derivatives_equal_the_built_in_surface(rng):
    # The sphere's derivatives written in numpy, through the same kernel as dgtex.Sphere.
    r = 1.5
    uv = np.column_stack([rng.uniform(0, 1, 200), rng.uniform(0.1, 0.9, 200)])
    a, b = 2 * np.pi, np.pi
    phi, th = a * uv[:, 0], b * (uv[:, 1] - 0.5)
    cp, sp, ct, st = np.cos(phi), np.sin(phi), np.cos(th), np.sin(th)
    P = r * np.column_stack([ct * cp, ct * sp, st])
    Pu = r * a * np.column_stack([-ct * sp, ct * cp, 0 * st])
    Pv = r * b * np.column_stack([-st * cp, -st * sp, ct])
    Puu = r * a * a * np.column_stack([-ct * cp, -ct * sp, 0 * st])
    Puv = r * a * b * np.column_stack([st * sp, -st * cp, 0 * st])
    Pvv = r * b * b * np.column_stack([-ct * cp, -ct * sp, -st])
    mine = dgtex.neighborhoods_from_derivatives(P, Pu, Pv, Puu, Puv, Pvv, uv)
    theirs = dgtex.neighborhoods(dgtex.Sphere(r), uv)
    for f in ("position", "normal", "metric", "curvature", "kappa1", "kappa2",
              "gaussian_curvature", "mean_curvature"):
        np.testing.assert_allclose(getattr(mine, f), getattr(theirs, f), rtol=1e-12,
                                   atol=1e-12, err_msg=f)


def test_poles_and_nan_are_statuses_not_exceptions():
    uv = np.array([[0.3, 0.0], [np.nan, 0.5], [0.2, 0.5]])
    nb = dgtex.neighborhoods(dgtex.Sphere(1), uv)
    assert list(nb.valid) == [False, False, True]
    assert nb.status[0] == dgtex.Status.degenerate_tangents
    assert nb.status[1] == dgtex.Status.non_finite_input
    assert "tangent" in dgtex.status_message(nb.status[0])
    # Invalid elements hold zeros, never NaN, in every field but position and uv.
    for f in ("normal", "metric", "curvature", "kappa1", "direction1"):
        assert np.isfinite(getattr(nb, f)).all(), f
        assert not np.any(getattr(nb, f)[:2]), f


@pytest.mark.parametrize("surface,points", [
    (dgtex.Plane(), None), (dgtex.Cylinder(1, 2), None), (dgtex.Cone(1, 2), None),
    (dgtex.Torus(3, 1), None), (dgtex.BilinearPatch([0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 1]),
                                None), (dgtex.BezierPatch.example(), None)])
def test_every_surface_reports_the_positions_its_neighbourhoods_hold(rng, surface, points):
    uv = rng.uniform(0.05, 0.9, (64, 2))
    nb = dgtex.neighborhoods(surface, uv)
    assert nb.valid.all()
    np.testing.assert_allclose(nb.position, surface.positions(uv), atol=1e-12)
    if hasattr(surface, "uv_of"):
        np.testing.assert_allclose(surface.uv_of(nb.position), uv, atol=1e-9)
    # Normals are unit and ⊥ both tangents.
    np.testing.assert_allclose(np.linalg.norm(nb.normal, axis=1), 1, atol=1e-12)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", nb.tangents, nb.normal), 0, atol=1e-9)


def test_the_bezier_patch_takes_its_control_points():
    cp = np.zeros((4, 4, 3))
    cp[..., 0], cp[..., 1] = np.meshgrid(np.arange(4) / 3, np.arange(4) / 3, indexing="ij")
    nb = dgtex.neighborhoods(dgtex.BezierPatch(cp), np.array([[0.25, 0.5]]))
    np.testing.assert_allclose(nb.position, [[0.25, 0.5, 0]], atol=1e-15)
    np.testing.assert_allclose(nb.gaussian_curvature, 0)


def test_results_are_read_only_views_that_outlive_their_batch():
    nb = dgtex.neighborhoods(dgtex.Sphere(1), np.array([[0.1, 0.4], [0.2, 0.6]]))
    k = nb.gaussian_curvature
    assert not k.flags.writeable
    with pytest.raises(ValueError):
        k[0] = 3
    d = nb.as_dict()
    assert set(d) == set(nb.fields)
    del nb
    np.testing.assert_allclose(k, 1)  # the view keeps the records alive
    assert d["metric"].shape == (2, 2, 2) and d["hessian"].shape == (2, 3, 3)
