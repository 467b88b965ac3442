"""Off-screen pictures: size, hair and base present, colouring, wireframe, framing,
PNG files written atomically with the parameters, errors that name the argument."""

import os
import warnings

import numpy as np
import pytest

from hairvtk import HairParams, grow
from hairvtk.io import read_png_metadata
from hairvtk.view import default_camera, frame_view, has_display, plotter, render, show
from hairvtk.view.look import BASE_COLOR, HAIR_COLOR

SIZE = (320, 240)
WHITE = np.array([255, 255, 255])


def _rgb(hex_color):
    return np.array([int(hex_color[i:i + 2], 16) for i in (1, 3, 5)])


@pytest.fixture(scope="module")
def groom():
    return grow(HairParams(clusters=4, strands_per_cluster=5, parts=4, base_size=60.0,
                           length_range=10.0, rest_angle_range=10.0))


@pytest.fixture(scope="module")
def picture(groom):
    return render(groom, window_size=SIZE)


def _not_background(image):
    return np.any(image != WHITE, axis=-1)


def test_image_has_the_window_size(groom, picture):
    assert picture.shape == (SIZE[1], SIZE[0], 3) and picture.dtype == np.uint8
    wide = render(groom, window_size=(200, 100), lod="lines")
    assert wide.shape == (100, 200, 3)


def test_hair_is_drawn_in_hair_colours(groom):
    image = render(groom, window_size=SIZE, show_base=False)
    hair = _not_background(image)
    assert 0.02 < hair.mean() < 0.9
    colours = image[hair].astype(float)
    # warm brown: red over green over blue, like HAIR_COLOR, and darker than the background
    assert np.median(colours[:, 0]) > np.median(colours[:, 1]) > np.median(colours[:, 2])
    assert colours.mean() < 200
    # shading shows the strands' shape: many levels of brightness, not one flat colour
    assert np.ptp(colours.sum(axis=1)) > 150
    # hair shading runs from the root colour to a lighter tip: the median is near that gradient
    from hairvtk.view.look import make_look

    tip = np.array(make_look().tip_color) * 255
    t = np.linspace(0, 1, 11)[:, None]
    segment = _rgb(HAIR_COLOR) * (1 - t) + tip * t
    assert np.linalg.norm(segment - np.median(colours, axis=0), axis=1).min() < 60
    phong = render(groom, window_size=SIZE, show_base=False, shading="phong")
    flat = phong[_not_background(phong)].astype(float)
    assert np.linalg.norm(np.median(flat, axis=0) - _rgb(HAIR_COLOR)) < 80  # today's one colour


def test_base_is_drawn_under_the_hair(groom, picture):
    bald = render(groom, window_size=SIZE, show_base=False)
    base = np.any(picture != bald, axis=-1)
    assert base.mean() > 0.05
    # where only the base differs from the background it has the base's light tone
    only_base = base & ~_not_background(bald)
    colour = np.median(picture[only_base].astype(float), axis=0)
    assert np.linalg.norm(colour - _rgb(BASE_COLOR)) < 90
    assert colour.sum() > np.median(picture[_not_background(bald)].astype(float), axis=0).sum()


@pytest.mark.parametrize("lod", ["full", "auto", "lines"])
def test_the_looks_arrays_are_the_samples_values_at_the_points(groom, lod, monkeypatch):
    """Colours, occlusion and tangents gathered in blocks: each point gets its spine sample's."""
    from hairvtk.mesh.lod import level_of_detail
    from hairvtk.view import look as looks
    from hairvtk.view import occlusion, spine_samples
    from hairvtk.view.actors import hair_mesh

    for module in (looks, occlusion, spine_samples):  # several blocks, a short last one
        monkeypatch.setattr(module, "COLOR_BLOCK", 1000)
    look = looks.as_look(None)
    mesh = level_of_detail(groom, lod, (320, 240), default_camera(groom, (320, 240)))
    if lod == "full" and "Tangents" in mesh.point_data:  # without them: gathered from the groom's
        mesh = mesh.copy(deep=False)
        mesh.point_data.remove("Tangents")
    shaded = hair_mesh(mesh, groom, look)
    strand = np.asarray(mesh.point_data["strand_id"])
    n, m = groom.n_strands, groom.samples_along
    flat = strand * m + np.rint(np.asarray(mesh.point_data["s"]) * (m - 1)).astype(int)
    colors = looks.point_colors(look, np.repeat(np.arange(n), m),
                                np.tile(np.linspace(0, 1, m), n), n, looks.groom_seed(groom, look))
    np.testing.assert_array_equal(shaded.point_data["HairColor"], colors[flat])
    np.testing.assert_array_equal(looks.sample_colors(look, n, m, looks.groom_seed(groom, look)),
                                  colors)
    kept = occlusion.occlusion_samples(groom).reshape(-1)
    np.testing.assert_array_equal(shaded.point_data["HairOcclusion"], kept[flat])
    if lod == "full":
        np.testing.assert_array_equal(shaded.point_data["Tangents"],
                                      groom.tangents.astype(np.float32).reshape(-1, 3)[flat])


def test_default_camera_frames_the_whole_groom():
    for base in ("plane", "sphere", "torus"):
        groom = grow(HairParams(base=base, clusters=6, strands_per_cluster=4, parts=5))
        view = default_camera(groom, SIZE)
        points = np.concatenate([groom.spines.reshape(-1, 3), groom.shape.points])
        screen = view.project(points, SIZE)
        half = np.array(SIZE) / 2
        assert np.all(np.abs(screen) <= half), base
        extent = (screen.max(axis=0) - screen.min(axis=0)) / np.array(SIZE)
        assert extent.max() > 0.85, base  # fills the window in one direction


def test_frame_view_centres_and_fits():
    rng = np.random.default_rng(7)
    points = rng.normal(size=(500, 3)) * [3.0, 1.0, 0.5] + [10.0, -4.0, 2.0]
    view = frame_view(points, (1, 2, 3), (0, 0, 1), (400, 300), fill=0.8)
    screen = view.project(points, (400, 300))
    low, high = screen.min(axis=0), screen.max(axis=0)
    assert np.allclose(low + high, 0.0, atol=1e-3 * 400)  # centred
    assert np.isclose(max(high[0] / 200, high[1] / 150), 0.8, atol=1e-3)  # fits tightly


def test_color_by_changes_the_picture(groom, picture):
    images = {key: render(groom, window_size=SIZE, color_by=key)
              for key in ("strand_id", "cluster_id", "s")}
    for key, image in images.items():
        assert np.mean(np.any(image != picture, axis=-1)) > 0.01, key
    assert np.any(images["strand_id"] != images["cluster_id"])
    # colouring by cluster shows several distinct hues among the hair pixels
    hair = _not_background(render(groom, window_size=SIZE, color_by="cluster_id", show_base=False))
    hues = {tuple(c) for c in (render(groom, window_size=SIZE, color_by="cluster_id",
                                      show_base=False)[hair] // 64)}
    assert len(hues) >= 4


def test_wireframe_differs_from_smooth(groom, picture):
    wire = render(groom, window_size=SIZE, wireframe=True)
    assert np.mean(np.any(wire != picture, axis=-1)) > 0.005
    pl = plotter(groom, window_size=SIZE, wireframe=True)
    try:
        assert pl.actors["hair"].prop.style == "Wireframe"
    finally:
        pl.close()
    pl = plotter(groom, window_size=SIZE, wireframe=True, lod="auto")
    try:  # the auto wireframe shows its sampling grid as quads
        mesh = pl.actors["hair"].GetMapper().GetInput()
        assert mesh.GetNumberOfPolys() > 0 and mesh.GetNumberOfStrips() == 0
    finally:
        pl.close()


def test_renders_are_repeatable(groom, picture):
    assert np.array_equal(render(groom, window_size=SIZE), picture)


def test_camera_argument(groom, picture):
    from_top = render(groom, window_size=SIZE, camera="xz")
    assert np.mean(np.any(from_top != picture, axis=-1)) > 0.05
    view = default_camera(groom, SIZE)
    same = render(groom, window_size=SIZE, camera=view.camera_position())
    assert np.mean(np.any(same != picture, axis=-1)) < 0.01


def test_background(groom):
    image = render(groom, window_size=SIZE, background="black")
    assert np.all(image[0, 0] == 0)


def test_png_is_written_atomically_with_the_parameters(groom, picture, tmp_path):
    from PIL import Image

    path = tmp_path / "hair.png"
    image = render(groom, path, window_size=SIZE, lod="auto")
    assert sorted(os.listdir(tmp_path)) == ["hair.png"]  # no temporary left behind
    with Image.open(path) as png:
        assert png.size == SIZE
        assert np.array_equal(np.asarray(png.convert("RGB")), image)
    metadata = read_png_metadata(path)
    assert HairParams.from_json(metadata["hairvtk:params"]) == groom.params
    assert metadata["hairvtk:lod"] == "auto" and metadata["hairvtk:window_size"] == "320x240"


def test_a_failed_render_leaves_the_old_file(groom, tmp_path, monkeypatch):
    import pyvista as pv

    path = tmp_path / "hair.png"
    path.write_bytes(b"old picture")

    def broken(*args, **kwargs):
        raise RuntimeError("the renderer broke")

    monkeypatch.setattr(pv.Plotter, "screenshot", broken)
    with pytest.raises(RuntimeError, match="renderer broke"):
        render(groom, path, window_size=SIZE)
    assert path.read_bytes() == b"old picture"
    assert sorted(os.listdir(tmp_path)) == ["hair.png"]


def test_rendering_prints_no_warnings(groom, capfd):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        render(groom, window_size=(64, 48), lod="lines")
        render(groom, window_size=(64, 48), lod="auto", color_by="s")
    captured = capfd.readouterr()
    assert captured.out == "" and captured.err == ""


@pytest.mark.parametrize("kwargs, error, match", [
    ({"window_size": (0, 240)}, ValueError, "window_size width"),
    ({"window_size": (320, 10**6)}, ValueError, "window_size height"),
    ({"window_size": "320x240"}, TypeError, "window_size"),
    ({"window_size": (320.5, 240)}, TypeError, "window_size width"),
    ({"color_by": "hue"}, ValueError, "color_by"),
    ({"wireframe": "yes"}, TypeError, "wireframe"),
    ({"show_base": 1}, TypeError, "show_base"),
    ({"lod": "medium"}, ValueError, "lod"),
    ({"background": "not-a-colour"}, ValueError, "background"),
    ({"camera": "top"}, ValueError, "camera"),
    ({"camera": [(0, 0, 0), (0, 0, 0), (0, 1, 0)]}, ValueError, "camera position"),
    ({"camera": 3}, TypeError, "camera"),
])
def test_bad_arguments_name_the_argument(groom, kwargs, error, match):
    with pytest.raises(error, match=match):
        render(groom, **{"window_size": SIZE, **kwargs})


def test_bad_filename_is_refused_before_rendering(groom, tmp_path):
    with pytest.raises(ValueError, match="filename"):
        render(groom, tmp_path / "hair.jpg", window_size=SIZE)
    with pytest.raises(ValueError, match="filename"):
        render(groom, tmp_path / "missing" / "hair.png", window_size=SIZE)
    assert os.listdir(tmp_path) == []


def test_not_a_groom():
    with pytest.raises(TypeError, match="groom must be a hairvtk.Groom, a HairParams or a hair"):
        render(3, window_size=SIZE)
    with pytest.raises(TypeError, match="groom"):
        plotter(["hair"])
    with pytest.raises(ValueError, match="hair"):  # a path: read as a hair file
        plotter("hair.nosuchsuffix")


def test_show_without_a_display_says_so(monkeypatch, tmp_path):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert not has_display()
    with pytest.raises(RuntimeError, match="DISPLAY is not set.*hairvtk render -o"):
        show(HairParams(clusters=2, strands_per_cluster=2, parts=3),
             screenshot=tmp_path / "window.png")
    assert os.listdir(tmp_path) == []


def test_offscreen_plotter_uses_egl_and_restores_the_environment(groom, monkeypatch):
    import pyvista as pv

    monkeypatch.delenv("VTK_DEFAULT_OPENGL_WINDOW", raising=False)
    pl = plotter(groom, window_size=SIZE)
    try:
        assert type(pl.render_window).__name__ == "vtkEGLRenderWindow"
        assert type(pl) is pv.Plotter and not [k for k in vars(pl) if k.startswith("hair")]
    finally:
        pl.close()
    assert "VTK_DEFAULT_OPENGL_WINDOW" not in os.environ


def test_the_window_without_a_display_says_so(monkeypatch):
    from hairvtk.view import interactive

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(RuntimeError, match="DISPLAY is not set"):
        interactive(HairParams(clusters=2, strands_per_cluster=2, parts=3))


def test_readme_shows_every_argument_of_render():
    import inspect
    import re
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "guide" / "pictures.md").read_text()
    match = re.search(r"`hairvtk\.view\.render\((.*?)\)`", text, re.S)
    assert match, "the manual's pictures page has no render(...) signature"
    shown = " ".join(match.group(1).split())
    parts = []
    for parameter in inspect.signature(render).parameters.values():
        if parameter.kind == parameter.KEYWORD_ONLY and "*" not in parts:
            parts.append("*")
        parts.append(str(parameter))
    wanted = ", ".join(parts)
    assert shown.replace("'", '"') == wanted.replace("'", '"')


def test_ssaa_filter_is_vtks_own_anti_aliasing():
    # a frame drawn plain at the SSAA pass's size, filtered: the picture that pass draws itself
    import pyvista as pv

    from hairvtk.view.pictures import new_plotter, ssaa_filter, ssaa_size

    size = (96, 72)

    def draw(window_size, anti_aliasing):
        pl = new_plotter(off_screen=True, window_size=window_size)
        try:
            pl.add_mesh(pv.Sphere(theta_resolution=40, phi_resolution=40), color="tan",
                        smooth_shading=True)
            pl.add_mesh(pv.Line((-1, -1, 0), (1, 1, 0.2)).tube(radius=0.02), color="black")
            pl.camera_position = [(3, 2, 4), (0, 0, 0), (0, 1, 0)]
            pl.set_background("white")
            pl.camera.SetUseExplicitAspectRatio(True)  # the SSAA frame keeps the window's
            pl.camera.SetExplicitAspectRatio(size[0] / size[1])
            if anti_aliasing:
                pl.enable_anti_aliasing("ssaa")
            else:
                pl.disable_anti_aliasing()
            return np.array(pl.screenshot(return_img=True)[..., :3])
        finally:
            pl.close()

    assert ssaa_size((640, 480)) == (1431, 1073)
    frame = draw(ssaa_size(size), False)
    filtered = ssaa_filter(frame, size)
    assert filtered.shape == (72, 96, 3)
    assert np.array_equal(filtered, draw(size, True))
    assert not np.array_equal(filtered, frame[::3, ::3][:72, :96])  # (a filter, not a pick)
    with pytest.raises(ValueError, match=r"image must be the SSAA frame of \(96, 72\), "
                                         r"214 x 160 pixels \(width x height\), got 96 x 72"):
        ssaa_filter(np.zeros((72, 96, 3), np.uint8), size)
