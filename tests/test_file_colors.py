"""A file's own colour and opacity: read, carried through the modifier stack, drawn, written back.

The case that failed (issue 21): Cem Yuksel's public ``straight.hair`` has a blond default
colour in its header and rendered brown. The real file is not here (no network), so the
files below are made with the writers: a blond header with no colour array, per-point
colours and transparency, and USD ``displayColor`` / ``displayOpacity``.
"""

import colorsys

import numpy as np
import pytest

import hairvtk
from hairvtk import Groom
from hairvtk.io import convert, export, read_curves
from hairvtk.io.hair import read_hair_arrays, write_hair

#: A blond like the public straight.hair's (a light, warm yellow).
BLOND = (0.87, 0.74, 0.48)
N_STRANDS, N_POINTS = 60, 8
SIZE = (200, 160)


def strands(seed=0):
    """Straight strands hanging down from a patch, a little apart: ``(n, k, 3)``."""
    rng = np.random.default_rng(seed)
    roots = np.c_[rng.uniform(-4, 4, N_STRANDS), np.zeros(N_STRANDS), rng.uniform(-4, 4, N_STRANDS)]
    t = np.linspace(0.0, 1.0, N_POINTS)
    bend = np.c_[np.zeros(N_POINTS), -12 * t, 2 * t**2]
    return roots[:, None, :] + bend[None]


def gradient_colors(dark=(0.25, 0.15, 0.08), light=(0.95, 0.85, 0.6)):
    """Per-point colours from dark roots to light tips, ``(n * k, 3)``."""
    s = np.tile(np.linspace(0.0, 1.0, N_POINTS), N_STRANDS)[:, None]
    return np.asarray(dark) * (1 - s) + np.asarray(light) * s


@pytest.fixture
def blond_file(tmp_path):
    return write_hair(tmp_path / "straight.hair", strands(), thickness=0.15, color=BLOND)


def close(actual, desired, **tolerance):
    """``assert_allclose`` with ``desired`` broadcast to ``actual``'s shape."""
    actual = np.asarray(actual)
    np.testing.assert_allclose(actual, np.broadcast_to(desired, actual.shape), **tolerance)


def hair_pixels(image):
    """Mean RGB (0-1) and HSV of the pixels that are not the white background."""
    rgb = np.asarray(image, dtype=float)[..., :3] / 255.0
    hair = rgb[rgb.sum(axis=-1) < 2.9]
    assert len(hair) > 200, "too few hair pixels"
    mean = hair.mean(axis=0)
    return mean, np.array(colorsys.rgb_to_hsv(*mean))


# ------------------------------------------------------------------ reading


def test_hair_header_colour_is_the_grooms_colour(blond_file):
    groom = hairvtk.load(blond_file)
    assert groom.color.shape == (groom.strands.n_points, 3)
    assert groom.color.strides[0] == 0  # one colour: nothing stored per point
    np.testing.assert_allclose(groom.color[0], BLOND, rtol=1e-6)
    assert groom.opacity is None  # the header's transparency 0: opaque


def test_hair_colour_and_transparency_arrays(tmp_path, rng):
    colors, transparency = rng.random((N_STRANDS * N_POINTS, 3)), rng.random(N_STRANDS * N_POINTS)
    path = write_hair(tmp_path / "a.hair", strands(), thickness=0.1, color=colors,
                      transparency=transparency)
    groom = hairvtk.load(path)
    np.testing.assert_array_equal(groom.color, colors.astype(np.float32))
    np.testing.assert_allclose(groom.opacity, 1 - transparency.astype(np.float32), rtol=1e-6)
    uniform = hairvtk.load(write_hair(tmp_path / "b.hair", strands(), transparency=0.25))
    np.testing.assert_allclose(uniform.opacity, 0.75)


def test_from_curves_colour_forms_and_errors():
    points = strands().reshape(-1, 3)
    counts = np.full(N_STRANDS, N_POINTS)
    one = Groom.from_curves(points, counts, color=BLOND, opacity=0.5)
    assert one.color.shape == (len(points), 3) and np.all(one.color == BLOND)
    assert np.all(one.opacity == 0.5)
    per_strand = np.random.default_rng(1).random((N_STRANDS, 3))
    np.testing.assert_array_equal(Groom.from_curves(points, counts, color=per_strand).color,
                                  np.repeat(per_strand, N_POINTS, axis=0))
    assert Groom.from_curves(points, counts).color is None
    with pytest.raises(ValueError, match=r"color must be in \[0, 1\]"):
        Groom.from_curves(points, counts, color=(1.5, 0, 0))
    with pytest.raises(ValueError, match="opacity must be a number, one per strand"):
        Groom.from_curves(points, counts, opacity=[0.5, 0.5])
    with pytest.raises(ValueError, match="color must be finite"):
        Groom.from_curves(points, counts, color=(np.nan, 0, 0))


# ------------------------------------------------------------------ the modifier stack


def test_modifiers_carry_the_colour_along_the_strand():
    from hairvtk.groom.modifiers import Curl, Cut, Interpolate, modify

    points = strands().reshape(-1, 3)
    groom = Groom.from_curves(points, np.full(N_STRANDS, N_POINTS), radius=0.1, base="plane",
                              color=gradient_colors(), opacity=0.6)
    colors = groom.color.reshape(N_STRANDS, N_POINTS, 3)
    curled = modify(groom, [Curl(radius=1, frequency=0.2)])
    curl = curled.color.reshape(curled.n_strands, -1, 3)
    np.testing.assert_allclose(curl[:, 0], colors[:, 0], atol=1e-6)  # roots and tips kept
    np.testing.assert_allclose(curl[:, -1], colors[:, -1], atol=1e-6)
    # a cut strand's tip has the colour the uncut strand had half way along (as the radius)
    from hairvtk.groom import tubes

    cut = modify(groom, [Cut(fraction=0.5)])
    u = tubes.along_parameters(4001)
    fine = tubes.sample_centerlines(groom.strands, groom.control_points, u)[0]
    length = np.r_[0, np.cumsum(np.linalg.norm(np.diff(fine, axis=0), axis=1))]
    half = np.interp(length[-1] / 2, length, u)
    middle = tubes.sample_centerlines(groom.strands, groom.color, [half])[:, 0]
    np.testing.assert_allclose(cut.color.reshape(N_STRANDS, -1, 3)[:, -1], middle, atol=1e-3)
    np.testing.assert_allclose(cut.opacity, 0.6, atol=1e-6)
    # children: the weighted mean of their guides' colours (the guides, of one shape, have
    # one colour profile once resampled, so the children have it too)
    both = modify(groom, [Interpolate(count=40, keep_guides=True)])
    both = both.color.reshape(N_STRANDS + 40, -1, 3)
    guide, child = both[:N_STRANDS], both[N_STRANDS:]
    np.testing.assert_allclose(guide, np.broadcast_to(guide[:1], guide.shape), atol=1e-6)
    np.testing.assert_allclose(child, np.broadcast_to(guide[:1], child.shape), atol=1e-5)
    # a groom without a colour gets none
    assert modify(Groom.from_curves(points, np.full(N_STRANDS, N_POINTS), base="plane"),
                  [Cut(fraction=0.5)]).color is None


# ------------------------------------------------------------------ pictures


def test_a_blond_header_renders_blond_not_brown(blond_file):
    from hairvtk.view import render

    groom = hairvtk.load(blond_file)
    own = render(groom, window_size=SIZE)
    brown = render(groom, window_size=SIZE, color="brown")  # a colour given wins
    blond_rgb, blond_hsv = hair_pixels(own)
    brown_rgb, brown_hsv = hair_pixels(brown)
    target = np.array(colorsys.rgb_to_hsv(*BLOND))
    assert abs(blond_hsv[0] - target[0]) < 0.03  # the file's hue (about 40 degrees)
    assert blond_hsv[2] > brown_hsv[2] + 0.15  # and much lighter than brown
    assert blond_hsv[1] < brown_hsv[1]  # and less saturated
    assert np.linalg.norm(blond_rgb - BLOND) < np.linalg.norm(brown_rgb - BLOND)
    # one colour is drawn exactly as color= that colour is
    np.testing.assert_array_equal(own, render(groom, window_size=SIZE, color=BLOND))
    plain = Groom.from_curves(groom.strands.points, groom.strands.counts, radius=groom.radius)
    np.testing.assert_array_equal(brown, render(plain, window_size=SIZE, color="brown"))


def test_per_point_colours_are_drawn_at_their_points(tmp_path):
    from hairvtk.view import render
    from hairvtk.view.groom_colors import groom_sample_colors
    from hairvtk.view.look import make_look

    path = write_hair(tmp_path / "ombre.hair", strands(), thickness=0.15, color=gradient_colors())
    groom = hairvtk.load(path)
    table = groom_sample_colors(groom, make_look(color_spread=0)).reshape(N_STRANDS, -1, 3)
    close(table[:, 0] / 255, [0.25, 0.15, 0.08], atol=0.5 / 255)
    close(table[:, -1] / 255, [0.95, 0.85, 0.6], atol=0.5 / 255)
    image = render(groom, window_size=SIZE, camera="front")
    rows = np.flatnonzero((np.asarray(image, float).sum(axis=-1) < 2.9 * 255).any(axis=1))
    top, bottom = image[rows[0]:rows[0] + 12], image[rows[-1] - 12:rows[-1]]
    # the roots (at the top) dark, the tips (at the bottom) light
    assert hair_pixels(top)[1][2] + 0.2 < hair_pixels(bottom)[1][2]


def test_a_grooms_colour_table_is_made_once_for_its_moving_and_still_meshes(tmp_path):
    """The last groom's table is given again for the same look and layers (read-only), and
    made anew for another look, other layers or another groom, with the same values."""
    import gc
    import weakref

    from hairvtk.view.groom_colors import groom_sample_colors
    from hairvtk.view.look import make_look

    path = write_hair(tmp_path / "ombre.hair", strands(), thickness=0.15, color=gradient_colors())
    groom, look = hairvtk.load(path), make_look(color_spread=0.2)
    table = groom_sample_colors(groom, look)
    assert groom_sample_colors(groom, make_look(color_spread=0.2)) is table
    assert not table.flags.writeable
    with pytest.raises(ValueError):
        table[0, 0] = 0
    other = groom_sample_colors(groom, make_look(color_spread=0.1))
    assert other is not table and not np.array_equal(other, table)
    again = groom_sample_colors(groom, look)
    assert again is not table and np.array_equal(again, table)
    assert groom_sample_colors(groom, look, layers=2) is not again
    twin = hairvtk.load(path)
    assert groom_sample_colors(twin, look) is not again
    np.testing.assert_array_equal(groom_sample_colors(twin, look), again)
    kept = weakref.ref(twin)
    del groom, twin
    gc.collect()
    assert kept() is None  # the kept table keeps no groom alive


@pytest.mark.parametrize("see_through", [False, True])
def test_the_moving_meshs_colours_are_the_tables_at_its_few_samples(tmp_path, rng, see_through):
    """The moving mesh (7 of the spine samples) gets its colours from a table of those
    samples alone, value for value those of the whole table (RGB, or RGBA with an opacity)."""
    import hairvtk.view.groom_colors as groom_colors
    from hairvtk.mesh.lod import moving_mesh
    from hairvtk.view.groom_colors import groom_point_colors, groom_sample_colors
    from hairvtk.view.look import make_look

    transparency = rng.uniform(0.0, 0.6, N_STRANDS * N_POINTS) if see_through else 0.0
    path = write_hair(tmp_path / "ombre.hair", strands(), thickness=0.15, color=gradient_colors(),
                      transparency=transparency)
    groom = hairvtk.load(path)
    mesh = moving_mesh(groom)
    strand_id, s = np.asarray(mesh["strand_id"]), np.asarray(mesh["s"])
    assert len(np.unique(s)) * 2 <= groom.samples_along
    for look in (make_look(color_spread=0.3), make_look(color="#804020", color_spread=0.3),
                 make_look(tip_color="white", color_spread=0.0)):
        groom_colors._last_table = None
        few = groom_point_colors(groom, look, strand_id, s)
        assert groom_colors._last_table is None  # no whole table was made for them
        table = groom_sample_colors(groom, look)
        assert few.shape == (mesh.n_points, 4 if see_through else 3)
        np.testing.assert_array_equal(few, groom_point_colors(groom, look, strand_id, s))
        sample = np.rint(s * (groom.samples_along - 1)).astype(int)
        np.testing.assert_array_equal(few, table[strand_id * groom.samples_along + sample])


def test_opacity_makes_the_hair_lighter(tmp_path):
    from hairvtk.view import render

    opaque = hairvtk.load(write_hair(tmp_path / "o.hair", strands(), thickness=0.3, color=BLOND))
    clear = hairvtk.load(write_hair(tmp_path / "t.hair", strands(), thickness=0.3, color=BLOND,
                                    transparency=0.7))
    for lod in ("full", "auto"):
        a, b = (render(g, window_size=SIZE, lod=lod).astype(float) for g in (opaque, clear))
        mask = (a.sum(axis=-1) < 2.9 * 255)
        assert b[mask].mean() > a[mask].mean() + 15, lod  # the background shows through
    fully = hairvtk.load(write_hair(tmp_path / "f.hair", strands(), thickness=0.3, color=BLOND,
                                    transparency=np.zeros(N_STRANDS * N_POINTS)))
    np.testing.assert_array_equal(render(fully, window_size=SIZE), render(opaque, window_size=SIZE))


def test_usd_display_color_renders_blond(tmp_path):
    pytest.importorskip("pxr")
    from hairvtk.io.usd_write import write_usd
    from hairvtk.view import render

    points = strands().reshape(-1, 3)
    path = write_usd(tmp_path / "blond.usda", points, np.full(N_STRANDS, N_POINTS), radius=0.15,
                     color=BLOND, up_axis="Y", meters_per_unit=0.01)
    assert "color3f[] primvars:displayColor = [(0.87" in path.read_text()
    groom = hairvtk.load(path)
    np.testing.assert_allclose(groom.color[0], BLOND, rtol=1e-6)
    _, hsv = hair_pixels(render(groom, window_size=SIZE))
    assert abs(hsv[0] - colorsys.rgb_to_hsv(*BLOND)[0]) < 0.03 and hsv[2] > 0.6


# ------------------------------------------------------------------ USD interpolations


def _stage_with_colors(path, interpolation, values, *, basis=None, opacity=None, indices=None):
    from pxr import Sdf, Usd, UsdGeom, Vt

    stage = Usd.Stage.CreateNew(str(path))
    curves = UsdGeom.BasisCurves.Define(stage, "/Hair")
    counts = [4, 4]
    curves.CreateCurveVertexCountsAttr(counts)
    points = np.c_[np.zeros(8), np.r_[np.arange(4.0), np.arange(4.0)], np.repeat([0.0, 1.0], 4)]
    curves.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(points.astype(np.float32)))
    curves.CreateTypeAttr("linear" if basis is None else "cubic")
    if basis is not None:
        curves.CreateBasisAttr(basis)
    primvar = curves.CreateDisplayColorPrimvar(interpolation)
    primvar.Set(Vt.Vec3fArray.FromNumpy(np.asarray(values, np.float32)))
    if indices is not None:
        primvar.SetIndices(Vt.IntArray(indices))
    if opacity is not None:
        curves.CreateDisplayOpacityPrimvar(UsdGeom.Tokens.uniform).Set(
            Vt.FloatArray(opacity))
    stage.GetRootLayer().Save()
    del Sdf
    return path


def test_usd_display_color_interpolations(tmp_path):
    pytest.importorskip("pxr")
    red, blue = [1, 0, 0], [0, 0, 1]
    uniform = read_curves(_stage_with_colors(tmp_path / "u.usda", "uniform", [red, blue],
                                             opacity=[0.5, 1.0]))
    np.testing.assert_array_equal(uniform.point_data["color"], [red] * 4 + [blue] * 4)
    np.testing.assert_array_equal(uniform.point_data["opacity"], [0.5] * 4 + [1.0] * 4)
    assert "displayColor" not in uniform.curve_data
    indexed = read_curves(_stage_with_colors(tmp_path / "i.usda", "uniform", [red, blue],
                                             indices=[1, 0]))
    np.testing.assert_array_equal(indexed.point_data["color"], [blue] * 4 + [red] * 4)
    ramp = np.linspace(0, 1, 8)[:, None] * [1, 1, 1]
    vertex = read_curves(_stage_with_colors(tmp_path / "v.usda", "vertex", ramp))
    np.testing.assert_allclose(vertex.point_data["color"], ramp, rtol=1e-6)
    # cubic curves: the colour evaluated with the points (one Bezier segment: 4 samples + 1)
    cubic = read_curves(_stage_with_colors(tmp_path / "c.usda", "vertex", ramp, basis="bezier"))
    assert cubic.counts.tolist() == [5, 5]
    np.testing.assert_allclose(cubic.point_data["color"][[0, 4, 5, 9], 0], ramp[[0, 3, 4, 7], 0],
                               atol=1e-6)
    varying = read_curves(_stage_with_colors(tmp_path / "w.usda", "varying", [red, blue, blue, red],
                                             basis="bezier"))
    np.testing.assert_allclose(varying.point_data["color"][2], [0.5, 0, 0.5], atol=1e-6)


def test_usd_writes_the_smallest_interpolation(tmp_path):
    pytest.importorskip("pxr")
    from pxr import Usd, UsdGeom

    from hairvtk.io.usd import check_compliance
    from hairvtk.io.usd_write import write_usd

    points, counts = strands().reshape(-1, 3), np.full(N_STRANDS, N_POINTS)
    per_strand = np.repeat(np.random.default_rng(2).random((N_STRANDS, 3)), N_POINTS, axis=0)
    for name, color, want in (("one", BLOND, "constant"), ("strand", per_strand, "uniform"),
                              ("point", gradient_colors(), "vertex")):
        path = write_usd(tmp_path / f"{name}.usda", points, counts, radius=0.1, color=color,
                         opacity=np.full(len(points), 0.5), up_axis="Y", meters_per_unit=0.01)
        stage = Usd.Stage.Open(str(path))  # kept: its prims live as long as it does
        curves = UsdGeom.BasisCurves(stage.GetPrimAtPath("/Groom/Hair/Strands"))
        assert curves.GetDisplayColorPrimvar().GetInterpolation() == want
        assert curves.GetDisplayOpacityPrimvar().GetInterpolation() == "constant"
        assert check_compliance(path) == []
        np.testing.assert_allclose(read_curves(path).point_data["color"],
                                   np.broadcast_to(color, points.shape), rtol=1e-6)


# ------------------------------------------------------------------ writing back


@pytest.mark.parametrize("kind", ["header", "per point"])
def test_hair_usda_hair_round_trip_keeps_the_colours(tmp_path, rng, kind):
    pytest.importorskip("pxr")
    n = N_STRANDS * N_POINTS
    if kind == "header":
        look = {"color": BLOND, "transparency": 0.2}
    else:
        look = {"color": rng.random((n, 3)), "transparency": rng.random(n)}
    first = write_hair(tmp_path / "a.hair", strands(), thickness=0.1, **look)
    back = convert(convert(first, tmp_path / "a.usda"), tmp_path / "b.hair")
    (a, header_a), (b, header_b) = read_hair_arrays(first), read_hair_arrays(back)
    if kind == "header":  # still one colour in the header, no arrays
        assert b["color"] is None and b["transparency"] is None
        assert header_b["default_color"] == header_a["default_color"]
        assert header_b["default_transparency"] == pytest.approx(0.2, abs=1e-7)
    else:
        np.testing.assert_array_equal(b["color"], a["color"])  # float32 all the way
        np.testing.assert_allclose(b["transparency"], a["transparency"], atol=1e-7)
    # .hair -> .hair is exact, transparency too (opacity is 1 - t in float64)
    again, _ = read_hair_arrays(convert(first, tmp_path / "c.hair"))
    for key in ("color", "transparency"):
        if a[key] is not None:
            np.testing.assert_array_equal(again[key], a[key])


def test_vtp_and_npz_keep_the_colours_as_point_data(tmp_path, rng):
    n = N_STRANDS * N_POINTS
    colors, transparency = rng.random((n, 3)), rng.random(n)
    first = write_hair(tmp_path / "a.hair", strands(), thickness=0.1, color=colors,
                       transparency=transparency)
    for suffix in (".vtp", ".npz"):
        hair = read_curves(convert(first, tmp_path / f"a{suffix}"))
        np.testing.assert_array_equal(hair.point_data["color"], colors.astype(np.float32))
        np.testing.assert_allclose(hair.point_data["opacity"], 1 - transparency.astype(np.float32),
                                   rtol=1e-6)
        groom = hairvtk.load(tmp_path / f"a{suffix}")
        np.testing.assert_allclose(groom.color, colors.astype(np.float32), rtol=1e-6)


def test_export_writes_the_grooms_colour(tmp_path):
    groom = hairvtk.load(write_hair(tmp_path / "a.hair", strands(), thickness=0.1,
                                    color=gradient_colors(), transparency=0.5))
    arrays, header = read_hair_arrays(export(groom, tmp_path / "e.hair"))
    colors = arrays["color"].reshape(N_STRANDS, groom.samples_along, 3)
    close(colors[:, 0], [0.25, 0.15, 0.08], atol=1e-6)
    close(colors[:, -1], [0.95, 0.85, 0.6], atol=1e-6)
    assert arrays["transparency"] is None and header["default_transparency"] == 0.5
    blond = hairvtk.load(write_hair(tmp_path / "b.hair", strands(), color=BLOND))
    _, header = read_hair_arrays(export(blond, tmp_path / "f.hair"))
    np.testing.assert_allclose(header["default_color"], BLOND, rtol=1e-6)
    if pytest.importorskip("pxr"):
        again = hairvtk.load(export(groom, tmp_path / "e.usda"))
        tips = again.color.reshape(N_STRANDS, -1, 3)[:, -1]
        close(tips, [0.95, 0.85, 0.6], atol=1e-6)
