"""A hair file drawn at its own detail, and the default view with the groom's up axis up.

A ``.hair`` file exported from the ``curly`` preset has 156-199 points a
strand (fewer clusters, fewer points); loaded at the paper's 20 samples
along, its ringlets were drawn as zig-zags 2.7-9.9 radii (of the strand's
tip) off the file's own polyline. The rendered centreline is
measured here from the meshes the pictures, the window and ``serve`` draw:
the rings' centres of the ``full`` tubes, the midpoints between the two
silhouettes of the ``auto`` half tubes.
"""

import numpy as np
import pytest
from scipy.spatial import cKDTree

from hairvtk import Groom, grow, load
from hairvtk.groom.presets import load_preset
from hairvtk.io import export
from hairvtk.mesh.lod import level_of_detail
from hairvtk.mesh.lod_plan import ALONG_TOLERANCE
from hairvtk.view.camera import frame_view

#: The curly preset with fewer clusters: 96 strands of 156 points, quick to tessellate.
CURLY = dict(clusters=6)
#: How far the rendered centreline may be from the file's polyline: a fraction of the radius.
WITHIN = 0.05
WINDOW = (320, 240)


@pytest.fixture(scope="module")
def curly(tmp_path_factory):
    """The curly preset (fewer clusters) grown, and written as a ``.hair`` file."""
    groom = grow(load_preset("curly", **CURLY), tessellate=False)
    path = tmp_path_factory.mktemp("curly") / "curly.hair"
    export(groom, path)
    return groom, path


# ------------------------------------------------------------------ measuring


def densify(polyline, step):
    """Points along ``polyline`` (k, 3), at most ``step`` apart, its corners included."""
    polyline = np.asarray(polyline, dtype=float)
    edges = np.diff(polyline, axis=0)
    pieces = np.maximum(1, np.ceil(np.linalg.norm(edges, axis=1) / step)).astype(int)
    edge = np.repeat(np.arange(len(edges)), pieces)
    start = np.concatenate([[0], np.cumsum(pieces)[:-1]])
    t = (np.arange(pieces.sum()) - np.repeat(start, pieces)) / np.repeat(pieces, pieces)
    return np.concatenate([polyline[edge] + t[:, None] * edges[edge], polyline[-1:]])


def to_polyline(points, polyline, *, k=8):
    """Exact distances from ``points`` (m, 3) to the polyline ``polyline`` (j, 3).

    A point's nearest segment has its midpoint within ``d + L / 2`` of it
    (``d`` the distance to the nearest vertex, ``L`` the longest segment): the
    ``k`` nearest midpoints are measured, and it is checked that they hold
    every segment that near (else twice as many are).
    """
    starts, ends = polyline[:-1], polyline[1:]
    middles = cKDTree(0.5 * (starts + ends))
    longest = np.linalg.norm(ends - starts, axis=1).max()
    nearest = cKDTree(polyline).query(points)[0]
    while True:
        k = min(k, len(starts))
        reach, index = middles.query(points, k=k)
        reach, index = reach.reshape(len(points), k), index.reshape(len(points), k)
        if k == len(starts) or np.all(reach[:, -1] > nearest + longest / 2):
            break
        k *= 2
    a, b = starts[index], ends[index]  # (m, k, 3)
    edge = b - a
    t = np.clip(np.sum((points[:, None] - a) * edge, -1) / np.maximum(np.sum(edge * edge, -1),
                                                                       1e-300), 0.0, 1.0)
    return np.linalg.norm(points[:, None] - (a + t[..., None] * edge), axis=-1).min(axis=1)


def hausdorff(a, b, step):
    """The Hausdorff distance of two polylines, as ``(low, high)`` bounds ``step / 2`` apart.

    The largest distance from a point of one polyline to the other, both ways;
    each polyline's points are taken at most ``step`` apart (:func:`densify`)
    and measured exactly to the other (:func:`to_polyline`). The distance
    changes by at most the step between two of them, so the exact value lies
    between the largest measured and ``step / 2`` more.
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    low = max(to_polyline(densify(a, step), b).max(), to_polyline(densify(b, step), a).max())
    return low, low + step / 2


def file_polylines(path):
    """Each strand's own points in the file, and its smallest radius."""
    from hairvtk.io import read_curves

    hair = read_curves(path)
    offsets = np.concatenate([[0], np.cumsum(hair.counts)])
    radius = np.broadcast_to(hair.radius, (len(hair.points),))
    return ([hair.points[a:b].astype(float) for a, b in zip(offsets[:-1], offsets[1:])],
            np.array([radius[a:b].min() for a, b in zip(offsets[:-1], offsets[1:])]))


def ring_centres(rings):
    """Centres of the ellipses through the points of each ring: ``(..., around, 3) -> (..., 3)``.

    A ring of the tubes is the cross-section ``C + cos(t) A + sin(t) B`` (an
    ellipse centred on the centreline ``C``; :mod:`hairvtk.mesh.lod`). In the
    ring's plane (its points' two directions of most spread) the conic
    ``a x^2 + b xy + c y^2 + d x + e y + f = 0`` through its points is the
    smallest singular vector of their monomials, and its centre solves
    ``[[2a, b], [b, 2c]] (x, y) = -(d, e)``; for every ring at once.
    """
    rings = np.asarray(rings, dtype=float)[..., :-1, :]  # the last point repeats the first
    shape = rings.shape[:-2]
    p = rings.reshape(-1, rings.shape[-2], 3)
    mean = p.mean(axis=1, keepdims=True)
    axes = np.linalg.svd(p - mean)[2][:, :2]  # (rings, 2, 3): the ring's plane
    xy = np.einsum("rjk,rik->rji", p - mean, axes)
    xy /= np.sqrt(np.mean(xy**2, axis=(1, 2), keepdims=True))  # about 1: well conditioned
    x, y = xy[..., 0], xy[..., 1]
    monomials = np.stack([x * x, x * y, y * y, x, y, np.ones_like(x)], axis=-1)
    a, b, c, d, e, _ = np.moveaxis(np.linalg.svd(monomials)[2][:, -1], -1, 0)
    middle = np.linalg.solve(np.stack([np.stack([2 * a, b], -1), np.stack([b, 2 * c], -1)], -2),
                             -np.stack([d, e], -1)[..., None])[..., 0]
    scale = np.sqrt(np.mean(np.einsum("rjk,rik->rji", p - mean, axes) ** 2, axis=(1, 2)))
    centre = mean[:, 0] + np.einsum("ri,rik->rk", middle * scale[:, None], axes)
    return centre.reshape(*shape, 3)


def full_centrelines(mesh, groom, strands):
    """The ``full`` mesh's rendered centreline of each of ``strands``: its rings' centres."""
    n, along, around = groom.n_strands, groom.samples_along, groom.samples_around
    assert mesh.n_points == n * along * around
    points = np.asarray(mesh.points).reshape(n, along, around, 3)
    return dict(zip(strands, ring_centres(points[list(strands)])))


def auto_centrelines(mesh):
    """The ``auto`` mesh's rendered centreline of each strand, ``{strand: (kept, 3)}``.

    A strand's points run across (silhouette to silhouette through the front),
    then along; the two silhouettes are ``c +- (cos t0 a + sin t0 b)``, so
    their midpoint is the centreline ``c`` at every kept sample.
    """
    strand = np.asarray(mesh.point_data["strand_id"])
    s = np.asarray(mesh.point_data["s"])
    points = np.asarray(mesh.points, dtype=float)
    order = np.argsort(strand, kind="stable")  # each strand's points stay in their order
    firsts = np.flatnonzero(np.r_[True, np.diff(strand[order]) != 0])
    lines = {}
    for start, stop in zip(firsts, np.r_[firsts[1:], len(order)]):  # over the strands (a test)
        rows = order[start:stop]
        kept = len(np.unique(s[rows]))
        grid = points[rows].reshape(-1, kept, 3)
        lines[int(strand[rows[0]])] = 0.5 * (grid[0] + grid[-1])
    return lines


#: Points of a polyline measured per radius of the strand (and per pixel on the screen).
PER_RADIUS, PER_PIXEL = 20, 20


def worst_in_radii(lines, polylines, radii, strands):
    """``(low, high)`` bounds of the largest Hausdorff distance of ``lines[i]`` to the file's
    strand ``i``, in its radii."""
    bounds = [np.array(hausdorff(lines[i], polylines[i], radii[i] / PER_RADIUS)) / radii[i]
              for i in strands]
    return tuple(np.max(bounds, axis=0))


def on_screen(view, points):
    """Points projected to the picture (pixels), with a zero third coordinate."""
    xy = view.project(points, WINDOW)
    return np.column_stack([xy, np.zeros(len(xy))])


def worst_on_screen(lines, polylines, view, strands):
    """``(low, high)`` bounds of the largest Hausdorff distance on the screen, in pixels, of
    ``lines[i]`` to the file's strand ``i``."""
    bounds = [hausdorff(on_screen(view, lines[i]), on_screen(view, polylines[i]), 1 / PER_PIXEL)
              for i in strands]
    return tuple(np.max(bounds, axis=0))


def command_groom(path, command, *options, lod="auto"):
    """The groom a command (``render``, ``show``, ``serve``) makes of the file ``path``."""
    from hairvtk.cli import build_parser
    from hairvtk.cli import source as groom_source

    output = ["-o", "x.png"] if command == "render" else []
    args = build_parser().parse_args([command, str(path), *options, *output])
    return groom_source.source(args).groom(lod=lod, keep_points=command != "render")


# ------------------------------------------------------------------ a file's own detail


def test_a_file_is_sampled_at_its_own_points_unless_told_otherwise(curly):
    """One sample along per point of the longest strand (at least 20); a number given wins."""
    from hairvtk.groom.tubes import MAX_SAMPLES, own_samples_along

    grown, path = curly
    loaded = load(path)
    assert loaded.strands.counts.max() == grown.samples_along == loaded.samples_along > 150
    assert load(path, samples_along=20).samples_along == 20
    assert load(path, samples_along=300).samples_along == 300
    assert Groom.from_curves(loaded.strands.points, loaded.strands.counts).samples_along \
        == loaded.samples_along
    assert Groom.from_curves([[0, 0, 0], [0, 1, 0], [0, 2, 0]], [3]).samples_along == 20
    assert own_samples_along([5, 9000]) == MAX_SAMPLES
    for command in ("render", "show", "serve"):
        assert command_groom(path, command).samples_along == loaded.samples_along
        assert command_groom(path, command, "--samples-along", "20").samples_along == 20


def test_the_full_tubes_follow_the_files_polyline(curly):
    """``render --lod full``'s tubes (the command's groom) and the scene's (the window's and
    the page's): their centrelines within 5 % of the strand's radius of the file's
    polyline, both ways (up to 8.6 radii at 20 samples along)."""
    from hairvtk.view.scene import Scene
    from hairvtk.view.scene_view import SceneView

    _, path = curly
    polylines, radii = file_polylines(path)
    some = range(0, len(polylines), 6)  # 16 strands of 96
    groom = command_groom(path, "render", "--lod", "full", lod="full")
    mesh = level_of_detail(groom, "full", WINDOW, [(500, 500, 500), (0, 0, 0), (0, 1, 0)])
    assert worst_in_radii(full_centrelines(mesh, groom, some), polylines, radii, some)[1] < WITHIN
    scene = Scene(path, lod="full", window_size=WINDOW)
    shown = SceneView.open(scene)
    try:
        lines = full_centrelines(shown.mesh, scene.groom, some)
    finally:
        shown.close()
    assert worst_in_radii(lines, polylines, radii, some)[1] < WITHIN
    coarse = load(path, samples_along=20)  # what every file got before
    lines = full_centrelines(coarse.surface, coarse, some)
    assert worst_in_radii(lines, polylines, radii, some)[0] > 1.0


def test_auto_follows_the_files_polyline(curly):
    """``render --lod auto``, the window's and the page's still mesh (one scene): within the
    level of detail's half pixel of the file's polyline on the screen in the default camera
    (over a pixel at 20 samples along); in a camera that frames one strand (4-8 px a
    radius), within 5 % of its radius in space."""
    from hairvtk.view.scene import Scene
    from hairvtk.view.scene_view import SceneView

    _, path = curly
    polylines, radii = file_polylines(path)
    some = range(0, len(polylines), 6)
    scene = Scene(command_groom(path, "show"), window_size=WINDOW)
    assert scene.lod == "auto"
    shown = SceneView.open(scene)
    try:
        view, lines = shown.camera, auto_centrelines(shown.mesh)
    finally:
        shown.close()
    assert worst_on_screen(lines, polylines, view, some)[1] <= ALONG_TOLERANCE + 0.01
    coarse = load(path, samples_along=20)
    lines = auto_centrelines(level_of_detail(coarse, "auto", WINDOW, view))
    assert worst_on_screen(lines, polylines, view, some)[0] > 1.0
    groom = command_groom(path, "render", "--lod", "auto")
    for strand in (0, 50, 95):
        close = frame_view(polylines[strand], (1, 1, 1), (0, 1, 0), WINDOW)
        line = auto_centrelines(level_of_detail(groom, "auto", WINDOW, close))[strand]
        assert worst_in_radii({strand: line}, polylines, radii, [strand])[1] < WITHIN


@pytest.mark.parametrize("lod", ["full", "auto"])
def test_render_draws_the_file_as_the_preset(curly, tmp_path, lod):
    """``hairvtk render FILE`` and ``hairvtk render curly``, one camera close to the ringlets:
    the same picture (pixels more than 40 grey levels apart: 0.003 %), where the file at 20
    samples along differs on 7 % of them."""
    import imageio.v3 as iio

    from hairvtk.cli import main

    _, path = curly
    picture = ["--lod", lod, "--window-size", *map(str, WINDOW), "--camera", "25", "5", "2.2",
               "--color", "blonde", "--samples-around", "10"]

    def render(*source):
        out = tmp_path / f"{len(list(tmp_path.iterdir()))}.png"
        assert main(["render", *source, *picture, "-o", str(out)]) == 0
        return iio.imread(out)[..., :3].astype(int)

    preset = render("curly", "--clusters", str(CURLY["clusters"]))

    def apart(image):  # the fraction of pixels more than 40 grey levels from the preset's
        return np.mean(np.abs(image - preset).max(axis=-1) > 40)

    assert apart(render(str(path), "--base", "sphere")) < 0.001
    assert apart(render(str(path), "--base", "sphere", "--samples-along", "20")) > 0.03


def test_the_page_draws_the_same_mesh(curly):
    """``hairvtk serve FILE``'s still mesh: the file's polyline on the screen."""
    from hairvtk.view.web import HairApp  # trame: the test extra

    _, path = curly
    polylines, _ = file_polylines(path)
    app = HairApp(groom=command_groom(path, "serve"), window_size=WINDOW)
    try:
        lines, view = auto_centrelines(app.view.mesh), app.view.camera
    finally:
        app.close()
    assert worst_on_screen(lines, polylines, view, range(0, len(polylines), 6))[1] \
        <= ALONG_TOLERANCE + 0.01


# ------------------------------------------------------------------ the default view's up


def screen_direction(view, point, vector, window_size=WINDOW):
    """The pixels a short step along ``vector`` from ``point`` moves on the screen (y up)."""
    step = 1e-4 * np.linalg.norm(view.position - view.focal_point)
    unit = np.asarray(vector, dtype=float) / np.linalg.norm(vector)
    return np.diff(view.project(np.array([point, point + step * unit]), window_size), axis=0)[0]


def assert_points_up(direction, what):
    """``direction`` (pixels, y up) points straight up: within 0.01 degrees."""
    angle = np.degrees(np.arctan2(direction[0], direction[1]))
    assert direction[1] > 0 and abs(angle) < 0.01, f"{what}: up is {angle:.2f} degrees off"


def up_grooms(tmp_path):
    """``(name, groom)``: every kind of base, grown, loaded and fitted, and a Z-up file."""
    from hairvtk.groom.presets import preset_names

    for name in preset_names():
        yield name, grow(load_preset(name, clusters=10), tessellate=False)
    for name, base in (("fig11", "plane"), ("fig13", "sphere"), ("fig15", "torus")):
        path = tmp_path / f"{name}.hair"
        export(grow(load_preset(name, clusters=10), tessellate=False), path)
        yield f"{name}.hair on a fitted {base}", load(path, base=base)
        yield f"{name}.hair", load(path)
    points = np.array([[0, 0, 0], [0, 0, 1], [0.3, 0, 2], [5, 0, 0], [5, 0.2, 1], [5, 0, 2.0]])
    yield "a Z-up file", Groom.from_curves(points, [3, 3], metadata={"up_axis": "Z"})


def test_the_default_view_shows_gravity_pointing_down(tmp_path):
    """The default camera of every groom shows its up axis (against gravity) straight up on the
    screen: projected from its focal point, ``-gravity`` points up (on the sphere it pointed
    up-left, 35 degrees off, before)."""
    from hairvtk.groom.dynamics import default_gravity
    from hairvtk.view.camera import default_camera, orbit

    for name, groom in up_grooms(tmp_path):
        up = -default_gravity(groom)
        view = default_camera(groom, WINDOW)
        assert_points_up(screen_direction(view, view.focal_point, up), name)
        high = orbit(view, 0.0, 30.0, 2.0)  # raised and zoomed: still up
        assert_points_up(screen_direction(high, high.focal_point, up), f"{name}, raised")


def test_the_window_and_pictures_show_it_up_through_vtk(tmp_path):
    """The scene's plotter (pictures; the window with its panel's margins): VTK's own camera
    maps the up axis to the screen's up, at the framed groom's focal point."""
    from hairvtk.view.scene import Scene
    from hairvtk.view.scene_view import SceneView

    groom = grow(load_preset("fig13", clusters=10), tessellate=False)
    for margins in ((0.0, 0.0), (0.25, 0.05)):
        scene = Scene(groom, lod="lines", window_size=WINDOW)
        shown = SceneView.open(scene, margins=margins)
        pl = shown.plotter
        try:
            renderer = pl.renderer
            focal = np.array(pl.camera.focal_point)
            step = 1e-3 * pl.camera.distance

            def display(point):
                renderer.SetWorldPoint(*point, 1.0)
                renderer.WorldToDisplay()
                return np.array(renderer.GetDisplayPoint()[:2])  # VTK's display: y up

            assert_points_up(display(focal + [0.0, step, 0.0]) - display(focal),
                             f"margins {margins}")
        finally:
            pl.close()
