"""The odibr Python module against the command line and the library's own files.

Run by ctest (PYTHONPATH=build/python, ODIBR_BINARY=build/odibr), or by hand:
    PYTHONPATH=build/python /usr/bin/python3 -m pytest python/tests -q
"""

import copy
import json
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import odibr

SOURCE = Path(os.environ.get("ODIBR_SOURCE_DIR", Path(__file__).resolve().parents[2]))
SAMPLE = SOURCE / "data" / "classroom_front"
GT_CAMERAS = SAMPLE / "gt" / "cameras.json"
BINARY = Path(os.environ.get("ODIBR_BINARY", SOURCE / "build" / "odibr"))


def codes(unit):
    """8-bit codes of an integer image read as [0, 1] values."""
    return np.rint(unit * 255.0).astype(np.uint8)


@pytest.fixture(scope="module")
def light_field():
    return odibr.load_light_field(SAMPLE)


@pytest.fixture(scope="module")
def gt_cameras():
    return odibr.read_cameras(GT_CAMERAS)


@pytest.fixture(scope="module")
def cli_render(tmp_path_factory):
    """The folder `odibr render --method METHOD` writes for the sample's gt views."""
    if not BINARY.is_file():
        pytest.skip(f"no odibr binary at {BINARY}")
    folders = {}

    def render(method):
        if method not in folders:
            out = tmp_path_factory.mktemp(f"cli_{method}")
            subprocess.run([str(BINARY), "render", str(SAMPLE), "--views", str(GT_CAMERAS),
                            "--out", str(out), "--method", method],
                           check=True, stdout=subprocess.DEVNULL)
            folders[method] = out
        return folders[method]

    return render


@pytest.mark.parametrize("method", ["ray", "warp"])
def test_render_matches_command_line(light_field, gt_cameras, cli_render, method):
    out = cli_render(method)
    renderer = odibr.Renderer(light_field, method=method, views=gt_cameras)
    report = json.loads((out / "report.json").read_text())
    assert renderer.radius == report["radius"]

    for view in gt_cameras:
        rgb, depth, holes = renderer.render(view)
        assert rgb.shape == (view.height, view.width, 3) and rgb.dtype == np.uint8
        assert depth.shape == (view.height, view.width) and depth.dtype == np.float32
        assert holes.shape == (view.height, view.width) and holes.dtype == np.bool_
        # The arrays own the renderer's buffers.
        assert not (rgb.flags.owndata or depth.flags.owndata or holes.flags.owndata)

        png = codes(odibr.read_image(out / f"{view.name}.png"))
        psnr = odibr.evaluate(rgb, png)["psnr"]
        print(f"{method} {view.name}: PSNR {psnr:.2f} dB against the command line's PNG")
        assert psnr >= 60.0
        exr = odibr.read_image(out / f"{view.name}_depth.exr")
        assert np.max(np.abs(depth - exr)) <= 1e-6
        mask = odibr.read_image(out / f"{view.name}_holes.png") > 0.5
        assert np.array_equal(holes, mask)


def test_exact_traces_every_active_camera(light_field, gt_cameras):
    view = gt_cameras[0]
    fast = odibr.Renderer(light_field, views=[view])
    exact = odibr.Renderer(light_field, views=[view], exact=True)
    fast_rgb, fast_depth, fast_holes = fast.render(view)
    exact_rgb, exact_depth, exact_holes = exact.render(view)
    assert exact.stats["gathered"] == 0
    assert exact.stats["bvh_queries"] == exact.stats["camera_rays"]
    assert fast.stats["gathered"] > 0
    assert fast.stats["gathered"] + fast.stats["bvh_queries"] == fast.stats["camera_rays"]
    assert odibr.evaluate(fast_rgb, exact_rgb)["psnr"] >= 40.0


def test_render_without_views_chooses_the_radius_per_camera(light_field, gt_cameras):
    near = gt_cameras[0]
    far = copy.copy(near)
    far.name = "far"
    far.position = [0.0, 1.5, 0.0]
    def radius_for(views):
        return odibr.Renderer(light_field, method="warp", views=views).radius

    per_camera = odibr.Renderer(light_field, method="warp")
    assert per_camera.radius is None
    rgb, depth, holes = per_camera.render(near)
    assert per_camera.radius == radius_for([near])
    assert rgb.any() and (depth[~holes] > 0).all() and holes.mean() < 0.5
    per_camera.render(far)
    assert per_camera.radius == radius_for([far])

    # One radius for both views: the far one needs a larger disk, and the near one renders
    # with it too.
    shared = odibr.Renderer(light_field, method="warp", views=[near, far])
    assert shared.radius > radius_for([near])
    assert not np.array_equal(shared.render(near)[0], rgb)


def test_inputs_and_inpainting(gt_cameras):
    two = odibr.load_light_field(SAMPLE, inputs=["v005", "v001"])
    assert [c.name for c in two.cameras] == ["v001", "v005"]
    plain = odibr.Renderer(two, method="warp", views=gt_cameras, threads=1, inpaint="none")
    filled = odibr.Renderer(two, method="warp", views=gt_cameras)
    _, depth, holes = plain.render(gt_cameras[0])
    _, filled_depth, filled_holes = filled.render(gt_cameras[0])
    # Fewer inputs leave holes; inpainting (the default) fills them and keeps the renderer's
    # mask.
    assert holes.any() and not (depth[holes] > 0).any()
    assert np.array_equal(filled_holes, holes) and (filled_depth > 0).all()
    assert np.array_equal(filled_depth[~holes], depth[~holes])


def assert_same_cameras(back, cameras):
    assert len(back) == len(cameras)
    for b, c in zip(back, cameras):
        assert b == c
        for field in ("name", "projection", "width", "height", "fx", "fy", "cx", "cy",
                      "distortion", "hor_range", "ver_range", "ypr", "depth_range",
                      "color_file", "depth_file", "bit_depth_color", "bit_depth_depth",
                      "has_invalid_depth", "depth_quantization", "depth_is_distance"):
            assert getattr(b, field) == getattr(c, field), field
        assert np.array_equal(b.position, c.position)
        assert np.array_equal(b.rotation, c.rotation)


@pytest.mark.parametrize("file", [SAMPLE / "cameras.json", GT_CAMERAS])
def test_cameras_round_trip_exactly(tmp_path, file):
    cameras = odibr.read_cameras(file)
    back = odibr.read_cameras(odibr.write_cameras(tmp_path / "cameras.json", cameras))
    assert_same_cameras(back, cameras)


def test_edited_cameras_round_trip_exactly(tmp_path, gt_cameras):
    perspective = copy.copy(gt_cameras[1])
    perspective.name = "edited"
    perspective.position = [1.25, -0.5, 1e-3]
    perspective.ypr = [33.3, -12.1, 5.7]
    perspective.distortion = [0.1, -0.02, 1e-4, -2e-4, 0.003]
    perspective.depth_quantization = "linear"
    perspective.depth_is_distance = True
    perspective.has_invalid_depth = True
    perspective.color_file = "edited.png"
    erp = odibr.Camera()
    erp.name = "erp"
    erp.projection = "equirectangular"
    erp.width, erp.height = 64, 32
    erp.hor_range = (-90.0, 90.0)
    erp.ver_range = (-45.0, 60.0)
    erp.depth_range = (0.25, 50.0)
    erp.depth_is_distance = True
    erp.ypr = [-135.0, 12.5, -3.0]
    cameras = [perspective, erp]
    back = odibr.read_cameras(odibr.write_cameras(tmp_path / "cameras.json", cameras))
    assert_same_cameras(back, cameras)
    assert back[0].ypr == [33.3, -12.1, 5.7]


def test_light_field_from_arrays_renders_as_the_loaded_one(light_field, gt_cameras):
    views = light_field.views
    from_floats = odibr.LightField.from_arrays([(v.camera, v.color, v.depth) for v in views])
    # 8-bit sRGB codes decode as the loader decodes the PNG files.
    from_codes = odibr.LightField.from_arrays([
        (v.camera, codes(odibr.read_image(SAMPLE / f"{v.camera.name}_color.png")), v.depth)
        for v in views
    ])
    for built in (from_floats, from_codes):
        assert len(built) == len(light_field)
        for a, b in zip(built.views, views):
            assert a.camera == b.camera
            assert np.array_equal(a.color, b.color) and np.array_equal(a.depth, b.depth)

    for method in ("ray", "warp"):
        loaded = odibr.Renderer(light_field, method=method, views=gt_cameras)
        built = odibr.Renderer(from_codes, method=method, views=gt_cameras)
        for expected, actual in zip(loaded.render(gt_cameras[2]), built.render(gt_cameras[2])):
            assert np.array_equal(expected, actual), method


def test_light_field_arrays_are_read_only_views(light_field):
    color = light_field.views[0].color
    assert color.shape == (256, 256, 3) and color.dtype == np.float32
    assert not color.flags.writeable
    with pytest.raises(ValueError):
        color[0, 0, 0] = 1.0


def test_evaluate(light_field):
    rng = np.random.default_rng(7)
    image = rng.integers(0, 256, size=(32, 48, 3), dtype=np.uint8)
    same = odibr.evaluate(image, image.copy())
    assert same["psnr"] >= 100.0 and same["ssim"] == pytest.approx(1.0)

    # Every sample one code off: MSE 1, PSNR 20 log10(255).
    reference = np.full((32, 48, 3), 100, np.uint8)
    off_by_one = reference + 1
    assert odibr.evaluate(off_by_one, reference)["psnr"] == pytest.approx(20 * math.log10(255))
    # Ten codes off in the holes: they lower psnr, and psnr_valid leaves them out.
    holes = np.zeros((32, 48), bool)
    holes[:, :24] = True
    prediction = off_by_one.copy()
    prediction[holes] = 110
    scores = odibr.evaluate(prediction, reference, holes=holes)
    assert scores["psnr_valid"] == pytest.approx(20 * math.log10(255))
    assert scores["psnr"] == pytest.approx(10 * math.log10(255**2 / ((100 + 1) / 2)))
    # [0, 1] floats are the same codes.
    assert odibr.evaluate(off_by_one / 255.0, reference)["psnr"] == pytest.approx(
        20 * math.log10(255))


def test_errors_name_the_input(tmp_path, light_field):
    missing = tmp_path / "no_such_light_field"
    with pytest.raises(odibr.Error, match="no_such_light_field"):
        odibr.load_light_field(missing)
    assert issubclass(odibr.Error, ValueError)
    with pytest.raises(ValueError, match="no_such.json"):
        odibr.read_cameras(tmp_path / "no_such.json")
    with pytest.raises(odibr.Error, match="camera = v999"):
        odibr.load_light_field(SAMPLE, inputs=["v999"])
    # A still light field holds one frame.
    assert len(odibr.load_light_field(SAMPLE, frame=0)) == len(light_field)
    with pytest.raises(odibr.Error, match="frame = 3"):
        odibr.load_light_field(SAMPLE, frame=3)
    with pytest.raises(odibr.Error, match="method = bogus"):
        odibr.Renderer(light_field, method="bogus")
    with pytest.raises(odibr.Error, match="zband"):
        odibr.Renderer(light_field, zband=-1.0)
    with pytest.raises(odibr.Error, match=r"views\[0\] rgb"):
        odibr.LightField.from_arrays([(light_field.views[0].camera, np.zeros((4, 4)), None)])
    camera = light_field.views[0].camera
    with pytest.raises(odibr.Error, match="image size differs"):
        odibr.LightField.from_arrays(
            [(camera, np.zeros((8, 8, 3), np.uint8), np.ones((8, 8), np.float32))])


def test_render_views_is_a_batch_with_one_radius(light_field, gt_cameras):
    batch = odibr.Renderer(light_field, threads=1).render_views(gt_cameras)
    together = odibr.Renderer(light_field, views=gt_cameras, threads=1)
    assert len(batch) == len(gt_cameras)
    for (rgb, depth, holes), camera in zip(batch, gt_cameras):
        one_rgb, one_depth, one_holes = together.render(camera)
        assert np.array_equal(rgb, one_rgb) and np.array_equal(depth, one_depth)
        assert np.array_equal(holes, one_holes)


def test_cameras_from_opencv_and_mpeg_arrays(gt_cameras):
    c = gt_cameras[0]
    K = np.array([[c.fx, 0, c.cx], [0, c.fy, c.cy], [0, 0, 1]])
    pose = np.eye(4)
    pose[:3, :3] = c.rotation
    pose[:3, 3] = c.position
    opencv = odibr.Camera.perspective(c.name, c.width, c.height, K, pose)
    mpeg = odibr.Camera.perspective_mpeg(c.name, c.width, c.height, (c.fx, c.fy), (c.cx, c.cy),
                                         c.position, c.ypr)
    for made in (opencv, mpeg):
        assert (made.width, made.height, made.fx, made.cy) == (c.width, c.height, c.fx, c.cy)
        assert np.allclose(made.rotation, c.rotation, atol=1e-12)
        assert np.allclose(made.position, c.position)
    assert "OpenCV" in odibr.Camera.perspective.__doc__
    assert "render_views" in dir(odibr.Renderer) and "inpaint" in odibr.Renderer.__doc__


# The sample has no view-dependent surface, and its depth is exact (sharp steps): each option's
# auto default renders exactly as off, and an unknown mode is refused by name.
@pytest.mark.parametrize("option", ["view_dependent", "depth_repair"])
def test_auto_options_leave_the_sample_as_off(light_field, gt_cameras, option):
    off = odibr.Renderer(light_field, views=gt_cameras, threads=1, **{option: "off"})
    auto = odibr.Renderer(light_field, views=gt_cameras, threads=1)
    assert np.array_equal(off.render(gt_cameras[0])[0], auto.render(gt_cameras[0])[0])
    with pytest.raises(ValueError, match=option):
        odibr.Renderer(light_field, **{option: "sometimes"})


def test_cubemap_faces(gt_cameras):
    faces = odibr.cubemap_faces(gt_cameras[0])
    assert [f.name for f in faces] == [gt_cameras[0].name + s
                                       for s in ("_px", "_nx", "_py", "_ny", "_pz", "_nz")]
