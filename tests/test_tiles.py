"""No black picture: the OpenGL context's own size limit, tiles above it, blank pictures refused.

A picture wider or taller than the context can draw (its largest renderbuffer, texture
and viewport; a fifth of that under SSAA, which draws sqrt(5) times the size) is drawn in
tiles through windows onto the same projection and stitched. A picture that comes back
of one colour where hair should show is an error in every engine: nothing is written.
"""

import dataclasses

import numpy as np
import pytest
import pyvista as pv
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image

import hairvtk.mesh._vtk as vtk_edge
from hairvtk import HairParams, grow
from hairvtk.cli import main
from hairvtk.view import render
from hairvtk.view.options import BlankPictureError, off_screen_plotter
from hairvtk.view.pictures import SSAA_SCALE, TILE_MARGIN, drawable_size, hair_in_view, tile_layout
from hairvtk.view.scene import Scene
from hairvtk.view.scene_view import still_picture

SIZE = (640, 480)
#: A context limit small enough that 640 x 480 takes several tiles (the real one is 16384 here).
SMALL_LIMIT = (300, 200)


@pytest.fixture(scope="module")
def groom():
    return grow(HairParams(clusters=20, strands_per_cluster=10, parts=6, seed=2))


def _limited(monkeypatch, limit):
    """Make the context report ``limit`` (the code path of a real limit, at a size where a
    single frame can be drawn too)."""
    monkeypatch.setattr(vtk_edge, "framebuffer_limit", lambda render_window: limit)


def _hair_pixels(image, background=255):
    return int((np.asarray(image).min(axis=-1) < background - 5).sum())


# ---------------------------------------------------------------- the context's limit


def _direct(width, height, *, ssaa):
    """A red sphere drawn by pyvista alone, in one frame: how many pixels are red."""
    pl = off_screen_plotter(window_size=[width, height])
    try:
        pl.set_background("white")
        pl.add_mesh(pv.Sphere(radius=10.0), color="red")
        pl.camera_position = [(0, 0, 30), (0, 0, 0), (0, 1, 0)]
        if ssaa:
            pl.enable_anti_aliasing("ssaa")
        image = np.asarray(pl.screenshot(return_img=True))[..., :3].astype(int)
    finally:
        pl.close()
    return int(((image[..., 0] > 150) & (image[..., 1] < 100)).sum())


def test_the_limit_is_the_contexts_own():
    """The limit read from the context is the real one: VTK draws a frame of exactly that
    width (under SSAA, the largest whose sqrt(5)-times frame fits) and gives back black one
    pixel wider."""
    pl = off_screen_plotter(window_size=[64, 64])
    try:
        limit = vtk_edge.framebuffer_limit(pl.render_window)
        state = pl.render_window.GetState()
        values = []
        for name in (vtk_edge.GL_MAX_RENDERBUFFER_SIZE, vtk_edge.GL_MAX_TEXTURE_SIZE):
            read = [0, 0]
            state.vtkglGetIntegerv(name, read)
            values.append(read[0])
        plain = drawable_size(pl)
        pl.enable_anti_aliasing("ssaa")
        supersampled = drawable_size(pl)
    finally:
        pl.close()
    assert limit[0] == limit[1] == min(values) and limit[0] >= 4096
    assert plain == limit
    side = supersampled[0]
    assert int(side * SSAA_SCALE) <= limit[0] < int((side + 1) * SSAA_SCALE)
    assert _direct(side, 32, ssaa=True) > 0
    assert _direct(side + 1, 32, ssaa=True) == 0  # the defect itself: a black frame
    assert _direct(limit[0], 16, ssaa=False) > 0


# ---------------------------------------------------------------- tiles


@settings(max_examples=300, deadline=None)
@given(width=st.integers(16, 20000), height=st.integers(16, 20000),
       limit_x=st.integers(40, 9000), limit_y=st.integers(40, 9000))
def test_tiles_cover_the_picture_once_within_the_limit(width, height, limit_x, limit_y):
    frame, tiles = tile_layout((width, height), (limit_x, limit_y))
    assert frame[0] <= min(width, limit_x) and frame[1] <= min(height, limit_y)
    columns = sorted({(left, right, x) for (left, _, right, _), (x, _) in tiles})
    rows = sorted({(top, bottom, y) for (_, top, _, bottom), (_, y) in tiles})
    assert len(tiles) == len(columns) * len(rows)  # a grid
    margin = min(TILE_MARGIN, (min(limit_x, limit_y) - 2) // 4)
    for spans, size, side in ((columns, width, frame[0]), (rows, height, frame[1])):
        # the shares follow one another from 0 to the picture's edge, once each
        assert spans[0][0] == 0 and spans[-1][1] == size
        assert all(a[1] == b[0] for a, b in zip(spans, spans[1:]))
        lengths = [stop - start for start, stop, _ in spans]
        assert max(lengths) - min(lengths) <= 1
        for start, stop, origin in spans:
            assert 0 <= origin <= start < stop <= origin + side <= size
            if len(spans) > 1:  # the margin beyond the share, on every side inside the picture
                assert start == 0 or start - origin >= margin
                assert stop == size or origin + side - stop >= margin
    if width <= limit_x and height <= limit_y:
        assert len(tiles) == 1 and frame == (width, height)


@pytest.mark.parametrize("options", [
    {}, {"lod": "auto"}, {"lod": "lines"}, {"camera": "xy"}, {"camera": (30.0, 10.0, 3.0)},
    {"color_by": "s"},  # the scalar bar (a 2-D actor) where it is in the whole picture
], ids=["full", "auto", "lines", "parallel-xy", "close-up", "scalar-bar"])
def test_stitched_tiles_are_the_single_frame_without_anti_aliasing(monkeypatch, groom, options):
    """Without super-sampling every tile is the single frame's pixels: the same projection,
    a window onto it. Measured: 30-66 pixels of 307,200 differ (rounding at triangle edges),
    286 with the scalar bar (its '0.0' label placed a pixel over)."""
    lod = options.pop("lod", "full")
    scene = Scene(groom, window_size=SIZE, lod=lod, **options)
    one = still_picture(scene, anti_aliasing=False)
    _limited(monkeypatch, SMALL_LIMIT)
    stitched = still_picture(scene, anti_aliasing=False)
    differ = int((one != stitched).any(axis=-1).sum())
    assert stitched.shape == one.shape == (SIZE[1], SIZE[0], 3)
    assert differ <= (400 if "color_by" in options else 150), differ
    assert _hair_pixels(one) > 20_000


def _mean_difference(a, b) -> float:
    return float(np.abs(a.astype(int) - b.astype(int)).max(axis=-1).mean())


@pytest.mark.parametrize("options", [{}, {"lod": "lines"}, {"camera": "xy"}],
                         ids=["full", "lines", "parallel-xy"])
def test_stitched_tiles_under_ssaa_differ_as_a_quarter_pixel_shift_does(monkeypatch, groom,
                                                                          options):
    """Under SSAA each tile samples its own grid (the tile's offset times sqrt(5) is no whole
    number of samples), so the stitched picture differs from the single frame at the strands'
    edges as a picture drawn a quarter of a pixel over does: measured 3.6 against 3.7 grey
    levels a pixel on average (a tile one pixel out would be about 10); no seam."""
    lod = options.pop("lod", "full")
    scene = Scene(groom, window_size=SIZE, lod=lod, **options)
    one = still_picture(scene)
    view = scene.view()
    shifted = still_picture(Scene(groom, window_size=SIZE, lod=lod, camera=dataclasses.replace(
        view, window_center=(view.window_center[0] + 0.5 / SIZE[0],
                             view.window_center[1] + 0.5 / SIZE[1]))))
    _limited(monkeypatch, SMALL_LIMIT)
    stitched = still_picture(scene)
    quarter = _mean_difference(one, shifted)
    assert 1.0 < quarter < 8.0
    assert _mean_difference(one, stitched) <= 1.25 * quarter
    # no seam: the columns and rows where tiles meet differ no more than the rest
    frame, tiles = tile_layout(SIZE, (int(SMALL_LIMIT[0] / SSAA_SCALE),
                                      int(SMALL_LIMIT[1] / SSAA_SCALE)))
    seams = sorted({share[0] for share, _ in tiles} - {0})
    difference = np.abs(one.astype(int) - stitched.astype(int)).max(axis=-1)
    assert seams and max(difference[:, s - 1:s + 1].mean() for s in seams) <= \
        3.0 * difference.mean() + 2.0


def test_a_poster_above_the_context_limit_is_drawn_in_tiles(tmp_path):
    """The defect: 8192 x 600 (under SSAA beyond this context's 16384 pixels) came out all
    black with exit status 0. Now it is the picture: the same hair as 4096 x 300, twice the
    size."""
    options = ["--preset", "fig13", "--clusters", "10", "--strands-per-cluster", "5",
               "--lod", "auto"]
    assert main(["render", *options, "--window-size", "8192", "600", "-o",
                 str(tmp_path / "poster.png")]) == 0
    assert main(["render", *options, "--window-size", "4096", "300", "-o",
                 str(tmp_path / "half.png")]) == 0
    poster = np.asarray(Image.open(tmp_path / "poster.png"))[..., :3]
    half = np.asarray(Image.open(tmp_path / "half.png"))[..., :3]
    assert poster.shape == (600, 8192, 3)
    assert len(np.unique(poster.reshape(-1, 3), axis=0)) > 1000
    # hair and base cover four times the pixels of the half-size picture (within 10 %)
    assert 3.6 < _hair_pixels(poster) / _hair_pixels(half) < 4.4
    # and where: the poster shrunk to half size is the half-size picture, roughly
    shrunk = poster.reshape(300, 2, 4096, 2, 3).mean(axis=(1, 3))
    assert np.abs(shrunk - half).max(axis=-1).mean() < 6.0


# ---------------------------------------------------------------- blank pictures


def test_a_black_frame_is_an_error_and_nothing_is_written(monkeypatch, tmp_path, capsys):
    """Where the context's limit is wrong (here: said to be larger than it is), VTK's black
    frame is refused: exit status 2, one line of ours last, no file."""
    _limited(monkeypatch, (65536, 65536))
    out = tmp_path / "black.png"
    status = main(["render", "--preset", "fig13", "--clusters", "5", "--strands-per-cluster",
                   "4", "--lod", "auto", "--window-size", "8192", "600", "-o", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2
    assert err[-1].startswith("hairvtk: error: VTK gave back a picture all of one colour, "
                              "rgb(0, 0, 0), at 8192 x 600 where 20 strands should show")
    assert err[-1].endswith("nothing was written")
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(BlankPictureError, match="one colour"):  # the Python API alike
        render(grow(HairParams(clusters=5, strands_per_cluster=4, parts=4)), out,
               window_size=(8192, 32), lod="auto")
    assert list(tmp_path.iterdir()) == []


def test_a_picture_without_hair_in_view_is_not_an_error(tmp_path, groom):
    """One colour is fine where no hair should show: the camera looking away."""
    view = Scene(groom, window_size=(160, 120)).view()
    away = dataclasses.replace(view, focal_point=2 * view.position - view.focal_point)
    assert not hair_in_view(groom, away, (160, 120)) and hair_in_view(groom, view, (160, 120))
    image = render(groom, tmp_path / "away.png", window_size=(160, 120), camera=away,
                   show_base=False)
    assert (image == image[0, 0]).all() and (tmp_path / "away.png").is_file()


def test_a_blank_path_traced_picture_is_an_error_too(monkeypatch, tmp_path, groom):
    """Mitsuba's picture is checked the same way: a film that comes back black (or NaN)
    writes nothing."""
    mitsuba = pytest.importorskip("mitsuba")
    from hairvtk.view.pbr import render_scene

    scene = Scene(groom, window_size=(64, 48))
    render_scene(scene, tmp_path / "ok.png", spp=2, variant="scalar_rgb")  # the real one works
    assert (tmp_path / "ok.png").is_file()
    for value in (0.0, float("nan")):
        monkeypatch.setattr(mitsuba, "render", lambda scene, spp=1, seed=0, value=value:
                            np.dstack([np.full((48, 64, 3), value), np.ones((48, 64))]))
        with pytest.raises(BlankPictureError, match="Mitsuba scalar_rgb gave back a picture "
                                                    "all of one colour, rgb.0, 0, 0."):
            render_scene(scene, tmp_path / "blank.png", spp=2, variant="scalar_rgb")
        assert not (tmp_path / "blank.png").exists()


def test_a_size_beyond_a_posters_is_one_line_before_any_work(tmp_path, capsys):
    assert main(["render", "--preset", "none", "--window-size", "16385", "600", "-o",
                 str(tmp_path / "x.png")]) == 2
    assert capsys.readouterr().err == ("hairvtk: error: --window-size must be two integers W H "
                                       "between 16 and 16384, got '16385 600'\n")
    assert list(tmp_path.iterdir()) == []
