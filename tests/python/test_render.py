"""dgtex.render() against the CLI's output for the same scene and settings."""
import numpy as np
import pytest

import dgtex
from conftest import run


def test_the_built_in_scene_equals_the_cli_render(tmp_path, cli):
    out = tmp_path / "cli.exr"
    code, _, err = run([cli, "render", "-q", "-o", str(out), "--width", "96", "--height", "54",
                        "--spp", "2", "--aov", "uv,jacobian"])
    assert code == 0, err
    image, aovs = dgtex.render(width=96, height=54, spp=2, aovs=["uv", "jacobian"])
    assert image.shape == (54, 96, 3) and image.dtype == np.float32
    assert set(aovs) == {"uv", "jacobian"}
    with pytest.raises(ValueError, match="non-finite"):  # uv and J are NaN off the textures
        dgtex.load_image(out)
    cli_exr, names = dgtex.load_image(out, transfer="linear", data=True, channel_names=True)
    assert cli_exr.shape == (54, 96, 9)
    channel = {n: cli_exr[..., k] for k, n in enumerate(names)}
    np.testing.assert_array_equal(np.stack([channel[c] for c in "RGB"], axis=-1), image)
    assert np.isnan(aovs["uv"][0, 0]).all()  # the sky: no texture
    np.testing.assert_array_equal(np.stack([channel["uv.u"], channel["uv.v"]], -1), aovs["uv"])
    np.testing.assert_array_equal(
        np.stack([channel["jacobian." + c] for c in ("dudi", "dvdi", "dudj", "dvdj")], -1),
        aovs["jacobian"])
    assert image.max() > 0.1  # something was rendered
    # Depth: the first hit's ray distance, +inf where the ray hits nothing (the sky).
    _, d = dgtex.render(width=96, height=54, spp=2, aovs="depth,normal")
    z = d["depth"][..., 0]
    assert d["normal"].shape == (54, 96, 3)
    assert np.isinf(z[0]).all() and np.isfinite(z[-1]).all() and (z[-1] > 0).all()


def test_a_dict_scene_with_a_filter_override(tmp_path, cli):
    scene = dgtex.default_scene()
    scene["camera"]["width"], scene["camera"]["height"] = 64, 36
    path = tmp_path / "scene.json"
    import json
    path.write_text(json.dumps(scene))
    out = tmp_path / "cli.exr"
    code, _, err = run([cli, "render", str(path), "-q", "-o", str(out), "--filter", "trilinear",
                        "--norm", "heckbert"])
    assert code == 0, err
    from_dict, _ = dgtex.render(scene, filter="trilinear", norm="heckbert")
    from_file, _ = dgtex.render(str(path), filter="trilinear", norm="heckbert")
    np.testing.assert_array_equal(from_dict, from_file)
    np.testing.assert_array_equal(dgtex.load_image(out, transfer="linear"), from_dict)


def test_the_footprint_model_is_the_clis_and_the_scenes(tmp_path, cli):
    scene = dgtex.default_scene()
    scene["camera"]["width"], scene["camera"]["height"] = 48, 27
    assert dgtex.FOOTPRINTS == ("differentials", "wavefront", "cone", "aniso-cone", "camera")
    images = {}
    for model in dgtex.FOOTPRINTS:
        out = tmp_path / (model + ".exr")
        path = tmp_path / "scene.json"
        import json
        path.write_text(json.dumps(scene))
        code, _, err = run([cli, "render", str(path), "-q", "-o", str(out), "--footprint", model])
        assert code == 0, err
        images[model], _ = dgtex.render(scene, footprint=model)
        np.testing.assert_array_equal(dgtex.load_image(out, transfer="linear"), images[model])
        keyed = dict(scene, render=dict(scene.get("render", {}), footprint=model))
        np.testing.assert_array_equal(dgtex.render(keyed)[0], images[model])
    # The mirror and glass balls show the models apart.
    assert np.abs(images["camera"] - images["differentials"]).max() > 0.05
    with pytest.raises(ValueError, match="footprint: expected one of"):
        dgtex.render(footprint="beam")


def test_bad_scenes_and_settings_say_what(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"camera": {"width": -3}}')
    with pytest.raises(ValueError, match="bad.json:1:"):
        dgtex.render(str(bad))
    with pytest.raises(ValueError, match="<scene>:1:"):
        dgtex.render({"camera": {"fov_y_degrees": "wide"}})
    with pytest.raises(ValueError, match="spp: expected 1"):
        dgtex.render(spp=0)
    with pytest.raises(ValueError, match="aovs: expected one of uv"):
        dgtex.render(width=8, height=8, aovs=["albedo"])
    with pytest.raises(ValueError, match="filter: expected one of"):
        dgtex.render(width=8, height=8, filter="gauss")
    with pytest.raises(ValueError, match="scene: expected None, a path or a dict"):
        dgtex.render(42)


def test_specular_aa_is_the_clis_flag_and_the_scenes_key(tmp_path, cli):
    sky = tmp_path / "sky.exr"
    dgtex.save_image(sky, np.full((8, 16, 3), 0.7, np.float32))
    scene = {"camera": {"eye": [0, 0, 4], "target": [0, 0, 0], "width": 32, "height": 32},
             "environment": {"path": str(sky), "samples": 2},
             "materials": {"m": {"type": "glossy", "roughness": 0.05, "color": [1, 1, 1]}},
             "objects": [{"type": "torus", "material": "m", "radius": 1, "minor_radius": 0.3}],
             "lights": [{"type": "point", "position": [1, 2, 3], "intensity": 30}]}
    path = tmp_path / "glossy.json"
    import json
    path.write_text(json.dumps(scene))
    on, _ = dgtex.render(scene)
    off, _ = dgtex.render(scene, specular_aa=False)
    assert not np.array_equal(on, off)  # the torus's curvature widens its highlights
    scene["render"] = {"specular_aa": False}
    np.testing.assert_array_equal(dgtex.render(scene)[0], off)
    out = tmp_path / "off.exr"
    code, _, err = run([cli, "render", str(path), "-q", "-o", str(out), "--no-specular-aa"])
    assert code == 0, err
    np.testing.assert_array_equal(dgtex.load_image(out, transfer="linear"), off)


def test_crops_rendered_apart_and_merged_by_the_cli_equal_the_full_render(tmp_path, cli):
    # A render farm's way: each node renders a window (--crop) into an EXR whose data window is
    # the crop; `dgtex merge` puts them together, bit for bit the full render.
    size = ["--width", "40", "--height", "24", "--spp", "2", "-q"]
    full = tmp_path / "full.exr"
    code, _, err = run([cli, "render", *size, "-o", str(full)])
    assert code == 0, err
    crops = []
    for k, window in enumerate(["0,0,40,9", "0,9,25,24", "25,9,40,24"]):
        crops.append(tmp_path / ("crop%d.exr" % k))
        code, out, err = run([cli, "render", *size, "--crop", window, "-o", str(crops[-1])])
        assert code == 0, err
        assert "cropped to" in out
    merged = tmp_path / "merged.exr"
    code, _, err = run([cli, "merge", *map(str, crops), "-o", str(merged)])
    assert code == 0, err
    np.testing.assert_array_equal(dgtex.load_image(merged, transfer="linear"),
                                  dgtex.load_image(full, transfer="linear"))
    # Overlapping or incomplete sets say which files, exit 1; the output may not be an input.
    code, _, err = run([cli, "merge", str(crops[0]), str(crops[0]), "-o", str(merged)])
    assert code == 1 and "overlaps" in err and str(crops[0]) in err
    code, _, err = run([cli, "merge", str(crops[0]), "-o", str(merged)])
    assert code == 1 and "do not cover pixel (0, 9)" in err
    code, _, err = run([cli, "merge", str(crops[0]), str(crops[1]), str(crops[2]),
                        "-o", str(crops[1])])
    assert code == 2 and "is one of the crops" in err
    # A cropped PNG is just the window.
    png = tmp_path / "crop.png"
    code, _, err = run([cli, "render", *size, "--crop", "5,3,15,11", "-o", str(png)])
    assert code == 0, err
    assert dgtex.load_image(png).shape == (8, 10, 3)
