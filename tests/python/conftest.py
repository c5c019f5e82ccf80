"""Shared fixtures: the CLI and C++ tools CTest points at, and small independent helpers."""
import os
import shutil
import subprocess

import numpy as np
import pytest


def _tool(var):
    path = os.environ.get(var)
    if not path or not os.path.exists(path):
        pytest.fail(f"{var} is not set to a built tool (run the tests through CTest)")
    return path


@pytest.fixture(scope="session")
def cli():
    return _tool("DGTEX_CLI")


@pytest.fixture(scope="session")
def sample_tool():
    return _tool("DGTEX_SAMPLE_TOOL")


@pytest.fixture(scope="session")
def source_dir():
    return os.environ.get("DGTEX_SOURCE_DIR",
                          os.path.dirname(os.path.dirname(os.path.dirname(__file__))))


def run(cmd, **kw):
    """Runs a command; returns (exit code, stdout, stderr)."""
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    return p.returncode, p.stdout, p.stderr


@pytest.fixture
def rng():
    return np.random.default_rng(20261217)


def look_at_rays(eye, target, up, fov_y_deg, width, height, ij):
    """Pinhole rays written from the look-at parameters alone (not from dgtex's matrices):
    j runs down the image, pixel centres at (i + ½, j + ½)."""
    eye, target, up = (np.asarray(x, float) for x in (eye, target, up))
    f = target - eye
    f /= np.linalg.norm(f)
    right = np.cross(f, up)
    right /= np.linalg.norm(right)
    down = np.cross(f, right)  # −up, made ⊥ f
    t = np.tan(np.radians(fov_y_deg) / 2)
    aspect = width / height
    x = (2 * ij[:, 0] / width - 1) * t * aspect
    y = (2 * ij[:, 1] / height - 1) * t
    d = f + x[:, None] * right + y[:, None] * down
    return np.broadcast_to(eye, d.shape), d / np.linalg.norm(d, axis=1)[:, None]


def hit_sphere(o, d, radius):
    """The nearer positive hit of rays o + t d on the sphere |x| = radius (NaN for a miss)."""
    b = np.einsum("ij,ij->i", o, d)
    c = np.einsum("ij,ij->i", o, o) - radius * radius
    disc = b * b - c
    t = -b - np.sqrt(np.where(disc >= 0, disc, np.nan))
    return t


def sphere_uv(x, radius):
    """dgtex's sphere parametrization inverted: u = atan2(y, x)/2π ∈ [0,1), v = asin(z/r)/π + ½."""
    u = np.arctan2(x[:, 1], x[:, 0]) / (2 * np.pi)
    u = np.where(u < 0, u + 1, u)
    v = np.arcsin(np.clip(x[:, 2] / radius, -1, 1)) / np.pi + 0.5
    return np.stack([u, v], axis=1)
