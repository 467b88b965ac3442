"""Hair shading: tangents on every mesh, Kajiya-Kay renders (EGL and the window under Xvfb),
colours, occlusion, cameras, and the picture options on the command line."""

import json

import numpy as np
import pytest

from hairvtk import HairParams, grow
from hairvtk.cli import main
from hairvtk.io import read_png_metadata
from hairvtk.mesh.lod import level_of_detail
from hairvtk.view import render
from hairvtk.view.camera import default_camera, load_camera, orbit, resolve_camera, save_camera
from hairvtk.view.figure import plotter
from hairvtk.view.look import make_look, point_colors, strand_colors, to_hex
from hairvtk.view.occlusion import hair_density, occlusion_samples

SIZE = (240, 180)
WHITE = np.array([255, 255, 255])


@pytest.fixture(scope="module")
def groom():
    return grow(HairParams(base="sphere", clusters=6, strands_per_cluster=8, parts=5,
                           base_size=40.0, length_range=12.0, rest_angle_range=12.0, seed=5))


def _hair(image):
    return np.any(image != WHITE, axis=-1)


def _hue_spread(image):
    """The standard deviation of the hue (a fraction of the circle) of the hair's pixels, leaving
    out the near-white highlights and edges."""
    from skimage.color import rgb2hsv

    pixels = image[_hair(image) & (image.astype(int).sum(axis=-1) < 600)]
    return float(rgb2hsv(pixels[None])[0, :, 0].std())


# ---------------------------------------------------------------- tangents


@pytest.mark.parametrize("lod", ["full", "auto", "lines"])
def test_every_level_of_detail_is_shaded_with_unit_nurbs_tangents(groom, lod):
    from hairvtk.view.actors import hair_mesh
    from hairvtk.view.look import as_look

    mesh = hair_mesh(level_of_detail(groom, lod, SIZE, default_camera(groom, SIZE)), groom,
                     as_look(None))
    tangents = np.asarray(mesh.point_data["Tangents"])
    assert tangents.dtype == np.float32 and tangents.shape == (mesh.n_points, 3)
    np.testing.assert_allclose(np.linalg.norm(tangents, axis=1), 1.0, atol=1e-5)
    # the groom's own derivative at the same strand and s (auto keeps a subset of the u samples)
    strand = np.asarray(mesh.point_data["strand_id"])
    sample = np.rint(np.asarray(mesh.point_data["s"]) * (groom.samples_along - 1)).astype(int)
    want = groom.tangents[strand, sample]
    np.testing.assert_allclose(tangents, want, atol=2e-4)


def test_tangents_follow_the_centreline(groom):
    # the derivative points along the spine: nearly parallel to the chord between neighbours
    chords = np.diff(groom.spines, axis=1)
    chords /= np.linalg.norm(chords, axis=-1, keepdims=True)
    middle = 0.5 * (groom.tangents[:, 1:] + groom.tangents[:, :-1])
    middle /= np.linalg.norm(middle, axis=-1, keepdims=True)
    assert np.median(np.sum(chords * middle, axis=-1)) > 0.999


# ---------------------------------------------------------------- renders


@pytest.fixture(scope="module")
def pictures(groom):
    return {shading: render(groom, window_size=SIZE, shading=shading, show_base=False)
            for shading in ("hair", "phong")}


def test_hair_shading_renders_off_screen_and_differs_from_phong(groom, pictures):
    hair, phong = pictures["hair"], pictures["phong"]
    assert _hair(hair).mean() > 0.05 and abs(_hair(hair).mean() - _hair(phong).mean()) < 0.02
    colours = hair[_hair(hair)].astype(float)
    assert np.median(colours[:, 0]) > np.median(colours[:, 1]) > np.median(colours[:, 2])
    # over the hair's pixels (29-30 grey levels measured), not the picture's, which goes with
    # how much of it the framing gives the hair
    assert np.abs(hair.astype(int) - phong.astype(int))[_hair(hair)].mean() > 20
    # phong is one colour under VTK's lights: its hue varies only at the edges (a spread of
    # 0.0031 of the hue circle here, hair shading without its per-strand spread 0.0022); hair's
    # strands each get a hue within +-color_spread/10 (0.12 / 10 / sqrt(3) = 0.0069 as a
    # spread; 0.0077 here)
    assert _hue_spread(hair) > 0.005 > _hue_spread(phong)


def test_phong_keeps_a_single_colour_and_hair_gets_per_point_arrays(groom):
    pl = plotter(groom, window_size=SIZE, shading="phong")
    try:
        mesh = pl.actors['hair'].GetMapper().GetInput()
        assert "HairColor" not in mesh.point_data.keys()
        assert not pl.actors['hair'].mapper.GetScalarVisibility()
    finally:
        pl.close()
    pl = plotter(groom, window_size=SIZE)
    try:
        mesh = pl.actors['hair'].GetMapper().GetInput()
        assert {"HairColor", "HairOcclusion", "Tangents"} <= set(mesh.point_data.keys())
        assert pl.actors['hair'].GetShaderProperty().GetNumberOfShaderReplacements() >= 6
        assert "HairColor" not in groom.surface.point_data.keys()  # the groom's mesh is not touched
    finally:
        pl.close()


@pytest.mark.parametrize("lod", ["auto", "lines"])
def test_hair_shading_at_other_levels_of_detail(groom, lod):
    # lines go through VTK's wide-line geometry shader: the tangent must reach the fragments
    image = render(groom, window_size=SIZE, lod=lod, show_base=False)
    colours = image[_hair(image)].astype(float)
    assert _hair(image).mean() > 0.03
    assert np.median(colours.sum(axis=1)) > 150  # lit, not black
    assert np.ptp(colours.sum(axis=1)) > 200  # shaded


def test_tip_colour_reaches_the_tips(groom):
    image = render(groom, window_size=SIZE, color="#c00000", tip_color="#0000c0", color_spread=0,
                   show_base=False)
    colours = image[_hair(image)].astype(int)
    assert (colours[:, 0] > colours[:, 2] + 30).mean() > 0.05  # red roots
    assert (colours[:, 2] > colours[:, 0] + 30).mean() > 0.05  # blue tips


def test_ssao_and_no_occlusion_render():
    # a groom dense enough to hide its own roots (the module's 48 strands darken themselves
    # by 0.5 of 255 on average)
    dense = grow(HairParams(base="sphere", clusters=6, strands_per_cluster=40, parts=5,
                            base_size=40.0, length_range=12.0, rest_angle_range=12.0, seed=5))
    plain = render(dense, window_size=SIZE, occlusion="none").astype(float)
    ssao = render(dense, window_size=SIZE, occlusion="ssao")
    groom_ao = render(dense, window_size=SIZE)
    shown = _hair(plain)  # the hair and the base, where the occlusions act
    # the groom's occlusion darkens them by 6.6 levels of 255 on average here, SSAO by 13.3
    assert (plain - groom_ao)[shown].mean() > 3
    assert (plain - ssao)[shown].mean() > 6  # SSAO reaches the hair through VTK's light tag


def test_hair_shading_in_the_window_under_xvfb(groom, display):
    pl = plotter(groom, off_screen=False, window_size=SIZE)
    try:
        pl.show(interactive=False, auto_close=False)
        image = np.asarray(pl.screenshot(return_img=True))[..., :3]
    finally:
        pl.close()
    colours = image[_hair(image)].astype(float)
    assert _hair(image).mean() > 0.05 and np.median(colours.sum(axis=1)) > 150


def test_png_records_the_look_and_camera(groom, tmp_path):
    path = tmp_path / "a.png"
    render(groom, path, window_size=SIZE, color="blonde", camera=(30, 10, 1.5))
    meta = read_png_metadata(path)
    look = json.loads(meta["hairvtk:look"])
    assert look["color"] == "#9c7a48" and look["shading"] == "hair"
    camera = json.loads(meta["hairvtk:camera"])
    assert set(camera) >= {"position", "focal_point", "view_up", "view_angle"}
    assert camera["view_angle"] == pytest.approx(20.0)


# ---------------------------------------------------------------- colours and occlusion


def test_strand_variation_is_seeded_and_small():
    look = make_look(color_spread=0.2)
    roots, tips = strand_colors(look, 500, seed=1)
    again, _ = strand_colors(look, 500, seed=1)
    other, _ = strand_colors(look, 500, seed=2)
    np.testing.assert_array_equal(roots, again)
    assert not np.array_equal(roots, other)
    value = roots.max(axis=1) / max(look.color)
    assert 0.75 < value.min() < 0.85 and 1.15 < value.max() < 1.25  # +-20 % in value
    assert (tips.sum(axis=1) > roots.sum(axis=1)).all()  # lighter tips, strand by strand
    flat = strand_colors(make_look(color_spread=0), 5)[0]
    assert np.allclose(flat, flat[0])


def test_a_span_of_strand_colours_is_drawn_alone():
    """A chunk's colours are its rows of the whole groom's, without the groom's table."""
    from hairvtk.view.look import sample_colors

    look = make_look(color_spread=0.3)
    roots, tips = strand_colors(look, 1000, seed=5)
    part_roots, part_tips = strand_colors(look, 1000, seed=5, span=(123, 456))
    assert len(part_roots) == 333
    np.testing.assert_array_equal(part_roots, roots[123:456])
    np.testing.assert_array_equal(part_tips, tips[123:456])
    table = sample_colors(look, 1000, 7, 5)
    np.testing.assert_array_equal(sample_colors(look, 1000, 7, 5, span=(990, 1000)),
                                  table[990 * 7:])
    assert sample_colors(look, 1000, 7, 5, span=(4, 4)).shape == (0, 3)


def test_point_colors_run_from_root_to_tip():
    look = make_look(color="#000000", tip_color="#ffffff", color_spread=0)
    rgb = point_colors(look, np.zeros(3, int), np.array([0.0, 0.5, 1.0]), 1)
    np.testing.assert_array_equal(rgb[:, 0], [0, 128, 255])


def test_occlusion_darkens_roots_and_dense_hair():
    sparse = grow(HairParams(base="sphere", clusters=10, strands_per_cluster=2, parts=5, seed=1))
    dense = grow(HairParams(base="sphere", clusters=10, strands_per_cluster=60, parts=5, seed=1))
    for groom in (sparse, dense):
        kept = occlusion_samples(groom)
        assert kept.shape == (groom.n_strands, groom.samples_along)
        assert 0 < kept.min() and kept.max() <= 1
        assert kept[:, 0].mean() < kept[:, -1].mean()
    assert occlusion_samples(dense).mean() < occlusion_samples(sparse).mean() - 0.05
    one = grow(HairParams(clusters=1, strands_per_cluster=1, parts=5))
    np.testing.assert_allclose(occlusion_samples(one)[0], 1.0, atol=0.02)  # a lone strand
    assert hair_density(one).cell >= 4 * float(np.median(one.spine_radius))


def test_look_errors_name_the_option():
    for kwargs, message in [({"color": "plaid"}, "color must be a colour"),
                            ({"tip_color": 3}, "tip_color must be a colour"),
                            ({"color_spread": -0.1}, "color_spread must be >= 0"),
                            ({"color_spread": "x"}, "color_spread must be a number"),
                            ({"base_color": "nope"}, "base_color must be a colour"),
                            ({"background": (1, 2)}, "background must be a colour"),
                            ({"shading": "toon"}, "shading must be one of"),
                            ({"occlusion": "rays"}, "occlusion must be one of")]:
        with pytest.raises((ValueError, TypeError), match=message):
            make_look(**kwargs)
    assert to_hex(make_look(color="grey").tip_color) == "#c9c6c0"


# ---------------------------------------------------------------- cameras


def test_orbit_turns_about_the_focal_point(groom):
    start = default_camera(groom, SIZE)
    turned = orbit(start, 90.0, 30.0, 2.0)
    np.testing.assert_allclose(np.linalg.norm(turned.position - turned.focal_point),
                               np.linalg.norm(start.position - start.focal_point))
    np.testing.assert_allclose(turned.focal_point, start.focal_point)
    assert turned.view_angle == pytest.approx(start.view_angle / 2)
    back = start.position - start.focal_point
    new = turned.position - turned.focal_point
    cos = np.dot(back, new) / np.dot(back, back)
    assert cos == pytest.approx(np.cos(np.radians(90)) * np.cos(np.radians(30)), abs=1e-6)
    same = resolve_camera(groom, (0, 0, 1), SIZE)
    np.testing.assert_allclose(same.position, start.position)


def test_camera_file_round_trip_and_render(groom, tmp_path):
    view = orbit(default_camera(groom, SIZE), 40.0, -20.0, 1.3)
    path = save_camera(view, tmp_path / "cam.json")
    data = json.loads(path.read_text())
    assert set(data) == {"position", "focal_point", "view_up", "view_angle"}
    loaded = load_camera(path)
    np.testing.assert_allclose(loaded.position, view.position)
    assert loaded.view_angle == pytest.approx(view.view_angle)
    a = render(groom, window_size=SIZE, camera=str(path))
    b = render(groom, window_size=SIZE, camera=(40.0, -20.0, 1.3))
    np.testing.assert_array_equal(a, b)
    assert np.abs(a.astype(int) - render(groom, window_size=SIZE).astype(int)).mean() > 1


def test_camera_errors_name_the_key(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"position": [0, 0, 1], "focal_point": [0, 0, 0]}))
    with pytest.raises(ValueError, match="has no 'view_up'"):
        load_camera(bad)
    bad.write_text(json.dumps({"position": [0, 0, 1], "focal_point": [0, 0, 0],
                               "view_up": [0, 1], "view_angle": 30}))
    with pytest.raises(ValueError, match="camera view_up"):
        load_camera(bad)
    bad.write_text("{")
    with pytest.raises(ValueError, match="not JSON"):
        load_camera(bad)
    with pytest.raises(ValueError, match="cannot be read"):
        load_camera(tmp_path / "missing.json")
    with pytest.raises(ValueError, match="camera zoom must be > 0"):
        orbit(default_camera(grow(HairParams(clusters=1, strands_per_cluster=1)), SIZE), 0, 0, 0)


# ---------------------------------------------------------------- the command line


def run(*args):
    return main(["render", "--preset", "none", "--clusters", "2", "--strands-per-cluster", "3",
                 "--parts", "3", "--window-size", "160", "120", *args])


#: A groom dense enough for its occlusion to show (the one of test_ssao_and_no_occlusion_render).
DENSE = dict(base="sphere", clusters=6, strands_per_cluster=40, parts=5, base_size=40.0,
             length_range=12.0, rest_angle_range=12.0, seed=5)


def test_cli_picture_options(tmp_path):
    """Each picture option is seen in the picture (and the camera in the PNG's metadata)."""
    from PIL import Image

    groom, size = grow(HairParams(**DENSE)), (240, 180)
    command = ["render", "--preset", "none", "--window-size", *map(str, size)]
    for name, value in DENSE.items():
        command += [f"--{name.replace('_', '-')}", str(value)]

    def picture(*options):
        out = tmp_path / f"{len(list(tmp_path.iterdir()))}.png"
        assert main([*command, *options, "-o", str(out)]) == 0
        with Image.open(out) as png:
            return np.asarray(png.convert("RGB")).astype(int), read_png_metadata(out)

    plain, _ = picture()
    hair = _hair(picture("--no-base")[0])  # the hair alone, seen from the same camera
    base = _hair(plain) & ~hair
    background = ~_hair(plain)
    assert hair.sum() > 2000 and base.sum() > 500

    changed, _ = picture("--color", "auburn", "--tip-color", "gold", "--base-color", "#303030",
                         "--background", "black")
    assert (changed[background] == 0).all(axis=-1).mean() > 0.99  # black (99.9 % here)
    grey = changed[base]  # #303030 lit: the median 34/32/30 here (plain: 148/127/99)
    assert (np.abs(grey[:, 0] - grey[:, 2]) < 8).mean() > 0.9 and np.median(grey) < 80
    # auburn roots (red more than twice the green: 9 % of the hair's pixels here) and gold
    # tips (green over 0.7 of the red, blue under 0.6 of the green: 52 %); the default brown
    # has neither
    def auburn_and_gold(image):
        r, g, b = image[hair].T
        return (r > 2 * g).mean(), ((g > 0.7 * r) & (b < 0.6 * g)).mean()

    roots, tips = auburn_and_gold(changed)
    assert roots > 0.03 and tips > 0.25
    assert max(auburn_and_gold(plain)) < 0.01  # none here

    # per-strand hue: 0.0070 of the circle at the default spread of 0.12, 0.0168 at 0.3
    assert _hue_spread(picture("--no-base", "--color-spread", "0.3")[0]) > 2 * _hue_spread(
        picture("--no-base")[0])

    # the groom's occlusion off: the hair and the base brighter by 6.6 levels of 255 here
    brighter, _ = picture("--occlusion", "none")
    assert (brighter - plain)[~background].mean() > 3

    turned, meta = picture("--camera", "-30", "20", "1.2")
    want = resolve_camera(groom, (-30.0, 20.0, 1.2), size)
    camera = json.loads(meta["hairvtk:camera"])
    np.testing.assert_allclose(camera["position"], want.position, rtol=1e-6)
    np.testing.assert_allclose(camera["view_up"], want.up, atol=1e-6)
    assert (turned != plain).any(axis=-1).mean() > 0.2  # 49 % of the pixels here

    cam = save_camera(orbit(default_camera(groom, size), 10, 10, 1.0), tmp_path / "cam.json")
    phong, meta = picture("--no-base", "--shading", "phong", "--camera", str(cam))
    assert json.loads(meta["hairvtk:look"])["shading"] == "phong"
    np.testing.assert_allclose(json.loads(meta["hairvtk:camera"])["position"],
                               load_camera(cam).position, rtol=1e-6)
    assert _hue_spread(phong) < 0.004  # one colour (0.0027 here)


@pytest.mark.parametrize("args, message", [
    (["--color-spread", "2"], "--color-spread must be <= 1.0, got 2.0"),
    (["--color-spread", "lots"], "--color-spread must be a number, got 'lots'"),
    (["--color", "plaid"], "--color must be a colour"),
    (["--tip-color", "#12"], "--tip-color must be a colour"),
    (["--base-color", "x"], "--base-color must be a colour"),
    (["--background", "x"], "--background must be a colour"),
    (["--shading", "toon"], "invalid choice: 'toon'"),
    (["--camera", "1", "2"], "--camera must be AZIMUTH ELEVATION ZOOM"),
    (["--camera", "0", "95", "1"], "--camera elevation must be < 90.0"),
    (["--camera", "0", "0", "0"], "--camera zoom must be > 0.0"),
    (["--camera", "0", "x", "1"], "--camera must be a number, got 'x'"),
    (["--camera", "nowhere.json"], "camera file cannot be read"),
])
def test_cli_picture_errors(tmp_path, capsys, args, message):
    out = tmp_path / "a.png"
    assert run("-o", str(out), *args) == 2
    err = capsys.readouterr().err
    assert err.startswith("hairvtk: error: ") and message in err and err.count("\n") == 1
    assert not out.exists()
