"""Texture lookups: bit for bit the C++ library's, and right on textures with known answers."""
import os
import subprocess

import numpy as np
import pytest

import dgtex
from conftest import run


@pytest.fixture(scope="module")
def image_file(tmp_path_factory):
    rng = np.random.default_rng(5)
    img = rng.uniform(0, 1, (48, 80, 3)).astype(np.float32)
    path = str(tmp_path_factory.mktemp("tex") / "noise.exr")
    dgtex.save_image(path, img)
    return path, img


def lookups(n, rng):
    uv = rng.uniform(-0.5, 1.5, (n, 2)).astype(np.float32)
    j = (rng.normal(size=(n, 2, 2)) * rng.uniform(1e-4, 0.2, (n, 1, 1))).astype(np.float32)
    return uv, j


@pytest.mark.parametrize("filt", dgtex.FILTERS)
@pytest.mark.parametrize("wrap", ["repeat", "clamp", "mirror", "black"])
def test_samples_equal_the_cpp_calls_bit_for_bit(tmp_path, sample_tool, image_file, filt, wrap):
    path, _ = image_file
    uv, j = lookups(700, np.random.default_rng(9))
    records = np.concatenate([uv, j.reshape(-1, 4)], axis=1).astype(np.float32)
    (tmp_path / "in.bin").write_bytes(records.tobytes())
    code, _, err = run([sample_tool, path, wrap, filt, str(tmp_path / "in.bin"),
                        str(tmp_path / "out.bin")])
    assert code == 0, err
    cpp = np.frombuffer((tmp_path / "out.bin").read_bytes(), np.float32).reshape(-1, 4)[:, :3]
    mine = dgtex.Texture(path, wrap=wrap).sample(uv, j, filter=filt)
    assert mine.shape == (700, 3) and mine.dtype == np.float32
    np.testing.assert_array_equal(mine.view(np.uint32), cpp.view(np.uint32))


@pytest.mark.parametrize("filt", dgtex.FILTERS)
def test_a_constant_texture_samples_to_its_constant(filt, rng):
    tex = dgtex.Texture(np.full((32, 64, 2), [0.25, 0.75], np.float32), wrap="repeat")
    uv, j = lookups(300, rng)
    np.testing.assert_allclose(tex.sample(uv, j, filter=filt), [[0.25, 0.75]] * 300, rtol=1e-5)


def test_a_file_and_its_array_are_the_same_texture(image_file, rng):
    path, img = image_file
    uv, j = lookups(200, rng)
    a = dgtex.Texture(path).sample(uv, j)
    b = dgtex.Texture(img).sample(uv, j)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(dgtex.load_image(path), img)


def test_v_runs_up_and_magnified_bilinear_reads_texel_centres():
    img = np.zeros((4, 4), np.float32)
    img[0, 1] = 1.0  # top row, second column
    tex = dgtex.Texture(img, wrap="clamp")
    assert (tex.width, tex.height, tex.channels, tex.levels) == (4, 4, 1, 3)
    uv = np.array([[1.5 / 4, 1 - 0.5 / 4]], np.float32)  # that texel's centre, v up
    np.testing.assert_allclose(tex.sample(uv, np.zeros((1, 2, 2)), filter="bilinear"), [[1.0]])


@pytest.mark.parametrize("filt", ["trilinear", "ewa"])
def test_footprint_batches_are_lookups_and_invalid_ones_fall_back(filt):
    img = np.zeros((16, 16, 3), np.float32)
    img[::2, ::2] = 4.0  # level 0 is a fine checker, level 4 its mean (1.0)
    tex = dgtex.Texture(img)
    fp = dgtex.footprints(np.array([[[16.0, 0], [0, 16]], [[np.nan, 0], [0, 1]]]))
    assert list(fp.valid) == [True, False]
    uv = np.array([[0.5, 0.5], [1 / 32, 1 - 1 / 32]], np.float32)
    values, lod, status = tex.sample(uv, fp, filter=filt, details=True)
    np.testing.assert_allclose(values[0], [1, 1, 1], rtol=1e-5)  # the whole texture's mean
    # An invalid J: bilinear at level 0 (here a texel centre, 4.0), status no_derivatives.
    np.testing.assert_allclose(values[1], [4, 4, 4])
    assert list(status) == [dgtex.Status.ok, dgtex.Status.no_derivatives]
    assert lod[0] > 3 and lod[1] == 0


def test_srgb_arrays_are_decoded_and_alpha_is_not():
    img = np.full((2, 2, 4), 0.5, np.float32)
    s = dgtex.Texture(img, srgb=True).sample(np.array([[0.5, 0.5]], np.float32),
                                             np.zeros((1, 2, 2)), filter="nearest")
    np.testing.assert_allclose(s, [[0.21404114, 0.21404114, 0.21404114, 0.5]], rtol=1e-6)


def test_bad_textures_and_knobs_say_what(tmp_path):
    with pytest.raises(ValueError, match="no-such.png"):
        dgtex.Texture(str(tmp_path / "no-such.png"))
    with pytest.raises(ValueError, match="non-finite"):
        dgtex.Texture(np.full((2, 2), np.nan))
    with pytest.raises(ValueError, match="channels"):
        dgtex.Texture(np.zeros((2, 2, 5)))
    with pytest.raises(ValueError, match="wrap: expected one of repeat"):
        dgtex.Texture(np.zeros((2, 2)), wrap="tile")
    tex = dgtex.Texture(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="filter: expected one of nearest"):
        tex.sample(np.zeros((1, 2)), np.zeros((1, 2, 2)), filter="cubic")
    with pytest.raises(ValueError, match="ewa_cutoff"):
        tex.sample(np.zeros((1, 2)), np.zeros((1, 2, 2)), ewa_cutoff=9)
    with pytest.raises(ValueError, match=r"J: expected shape \(N, 2, 2\)"):
        tex.sample(np.zeros((1, 2)), np.zeros((1, 2)))
    with pytest.raises(ValueError, match="2 Jacobians for 1"):
        tex.sample(np.zeros((1, 2)), np.zeros((2, 2, 2)))
    out = tmp_path / "x.png"
    with pytest.raises(ValueError):
        dgtex.save_image(str(tmp_path / "missing-dir" / "x.png"), np.zeros((2, 2)))
    dgtex.save_image(out, np.zeros((2, 2, 3)))
    assert os.path.exists(out) and [p.name for p in tmp_path.iterdir()] == ["x.png"]


def _maketx(src, dst, tile=32):
    """A tiled, MIP-mapped .tx as renderers keep textures (maketx: openimageio-tools)."""
    subprocess.run(["maketx", str(src), "-o", str(dst), "--tile", str(tile), str(tile)],
                   check=True, capture_output=True)


def test_tiled_files_read_through_a_small_cache_equal_their_levels_in_memory(tmp_path, rng):
    image = rng.uniform(0, 1, (96, 128, 3)).astype(np.float32)
    dgtex.save_image(tmp_path / "r.exr", image)
    _maketx(tmp_path / "r.exr", tmp_path / "r.tx")
    whole = dgtex.Texture(tmp_path / "r.tx", wrap="mirror")
    cached = dgtex.Texture(tmp_path / "r.tx", wrap="mirror", cache_mb=1)
    assert (whole.storage, cached.storage) == ("resident", "cached")
    assert (cached.width, cached.height, cached.levels) == (128, 96, whole.levels)
    uv = rng.uniform(-0.5, 1.5, (500, 2))
    J = rng.uniform(-1, 1, (500, 2, 2)) * np.exp2(rng.uniform(-10, -2, (500, 1, 1)))
    for filt in ("nearest", "bilinear", "aniso"):
        np.testing.assert_array_equal(cached.sample(uv, J, filt), whole.sample(uv, J, filt))
    # Trilinear: the resident texture's batch takes the SIMD LOD (equal to float rounding),
    # the cached one the one-lookup call's; EWA: its sums across a level's edge round apart
    # (docs/texture.md).
    for filt, tol in (("trilinear", 1e-6), ("ewa", 1e-5)):
        np.testing.assert_allclose(cached.sample(uv, J, filt), whole.sample(uv, J, filt), atol=tol)
    # Level 0 is the image itself.
    centres = np.stack([(np.arange(128) + 0.5) / 128, np.full(128, 1 - 0.5 / 96)], axis=1)
    np.testing.assert_array_equal(cached.sample(centres, np.zeros((128, 2, 2)), "nearest"),
                                  image[0])
    assert cached.errors() == []
    with pytest.raises(ValueError, match="tile cache"):
        cached.level(0)


def test_a_udim_set_picks_tiles_by_uv_and_warns_once_of_a_missing_one(tmp_path):
    for number, value in ((1001, 0.25), (1002, 0.75)):
        dgtex.save_image(tmp_path / f"u.{number}.exr", np.full((32, 32, 3), value, np.float32))
        _maketx(tmp_path / f"u.{number}.exr", tmp_path / f"u.{number}.tx", 16)
    t = dgtex.Texture(str(tmp_path / "u.<UDIM>.tx"), cache_mb=4)
    assert t.storage == "udim"
    uv = np.array([[0.5, 0.5], [1.5, 0.5], [2.5, 0.5], [2.7, 0.2]])
    got = t.sample(uv, np.full((4, 2, 2), 1e-3), "ewa")
    np.testing.assert_allclose(got[:2, 0], [0.25, 0.75], atol=1e-6)
    np.testing.assert_array_equal(got[2:], 0)  # the missing colour (black)
    warnings = t.warnings()
    assert len(warnings) == 1 and "UDIM tile 1003" in warnings[0] and "u.1003.tx" in warnings[0]
    with pytest.raises(ValueError, match="no UDIM tiles"):
        dgtex.Texture(str(tmp_path / "none.<UDIM>.tx"))
