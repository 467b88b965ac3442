"""Level of detail: the auto mesh lies on the strands' NURBS surfaces, faces the camera,
spends fewer triangles than the paper's 20 x 20 grid and looks the same."""

import numpy as np
import pytest

from hairvtk import HairParams, grow
from hairvtk.groom.tubes import centerline_knots, control_nets
from hairvtk.mesh.camera import View, as_view
from hairvtk.mesh.lod import auto_mesh, level_of_detail, near_to_far
from hairvtk.mesh.lod_plan import (
    RIBBON_WIDTH,
    along_candidates,
    around_segments,
    choose_samples,
    line_width,
    line_widths,
    median_width,
    plan_samples,
)
from hairvtk.nurbs import circle, evaluate_surfaces

SIZE = (320, 240)


@pytest.fixture(scope="module")
def groom():
    # Fills a 320x240 picture with strands 1-4 px wide, so the plan mixes ribbons and tubes.
    return grow(HairParams(base="plane", clusters=12, strands_per_cluster=10, parts=6,
                           length_range=8.0, rest_angle_range=8.0, thickness=0.4, base_size=60.0))


@pytest.fixture(scope="module")
def view(groom):
    from hairvtk.view import default_camera

    return default_camera(groom, SIZE)


# ------------------------------------------------------------------ sampling choices


@pytest.mark.parametrize("n", [2, 3, 4, 7, 20, 33])
def test_along_candidates_keep_the_ends_and_shrink(n):
    candidates = along_candidates(n)
    assert np.array_equal(candidates[0], np.arange(n))
    sizes = [len(c) for c in candidates]
    assert sizes == sorted(sizes, reverse=True) and sizes[-1] == 2
    for kept in candidates:
        assert kept[0] == 0 and kept[-1] == n - 1
        assert np.all(np.diff(kept) > 0)


def test_around_segments_grow_with_width_and_stay_in_bounds():
    widths = np.linspace(0.0, 200.0, 401)
    segments = around_segments(widths, 9)
    assert np.all(np.diff(segments) >= 0)
    assert segments.min() == 1 and segments.max() == 9
    assert np.all(segments[widths < RIBBON_WIDTH] == 1)
    assert np.all(segments[widths >= RIBBON_WIDTH] >= 2)
    assert np.all(around_segments(widths, 1) == 1)
    fine = around_segments(widths, 9, pixels=1.5, ribbon=2.5)
    assert np.all(fine[widths < 2.5] == 1) and np.all(fine[widths >= 2.5] >= 2)


def test_nearer_camera_gets_more_samples(groom, view):
    """Per strand: the same groom seen from half as far is tessellated at least as finely."""
    near = View(view.focal_point + 0.5 * (view.position - view.focal_point), view.focal_point,
                view.up)
    fine = dict(ribbon_width=2.5, around_pixels=1.5)  # tubes from 2.5 px (default: close-ups)
    far_plan = plan_samples(groom, SIZE, view, **fine)
    near_plan = plan_samples(groom, SIZE, near, **fine)
    along_far, around_far = far_plan.samples_along, far_plan.samples_around
    around_near = near_plan.samples_around
    assert np.array_equal(choose_samples(groom, SIZE, view)[0], along_far)
    inside = np.all(np.abs(near.project(groom.spines, SIZE)) < np.array(SIZE) / 2, axis=(1, 2))
    assert inside.sum() > groom.n_strands // 4
    assert np.all(around_near[inside] >= around_far[inside])
    assert around_near[inside].sum() > around_far[inside].sum()
    assert along_far.shape == around_far.shape == (groom.n_strands,)
    assert np.all((2 <= along_far) & (along_far <= groom.params.samples_along))


def test_strands_off_screen_get_the_fewest_samples(groom, view):
    away = View(view.position, view.position + (view.position - view.focal_point), view.up)
    along, around = choose_samples(groom, SIZE, away)
    assert np.all(along == 2) and np.all(around == 2)


def test_straight_strands_keep_only_their_ends():
    straight = grow(HairParams(clusters=2, strands_per_cluster=3, parts=5, rest_angle_range=0.0,
                               base_size=50.0))
    along, _ = choose_samples(straight, SIZE, [(300, 200, 300), (0, 50, 0), (0, 1, 0)])
    assert np.all(along == 2)


def test_the_along_choice_keeps_the_centreline_within_tolerance(groom, view):
    """Every full-resolution spine vertex is within 0.5 px of the kept polyline's segment."""
    plan = plan_samples(groom, SIZE, view)
    assert (plan.samples_along < groom.params.samples_along).any()
    screen = view.project(groom.spines, SIZE)
    worst = 0.0
    for strand in range(groom.n_strands):
        kept = plan.candidates[plan.along[strand]]
        for a, b in zip(kept[:-1], kept[1:]):
            start, end = screen[strand, a], screen[strand, b]
            for j in range(a + 1, b):
                t = np.clip(np.dot(screen[strand, j] - start, end - start)
                            / max(np.dot(end - start, end - start), 1e-12), 0, 1)
                worst = max(worst, np.linalg.norm(screen[strand, j] - start - t * (end - start)))
    assert worst <= 0.5


# ------------------------------------------------------------------ the auto mesh


def test_auto_points_lie_on_the_nurbs_surface(groom, view):
    """Each auto point is on the strand's ring at its own u (the groom's u grid)."""
    params = groom.params
    n_around = 2881
    k = params.parts + 1
    nets = control_nets(groom.ring_centers, params.thickness, rings=params.rings,
                        taper=params.taper, dtype=np.float64).transpose(1, 0, 2, 3)
    fine = evaluate_surfaces(nets, np.tile(circle().weights, (k, 1)), centerline_knots(k),
                             circle().knots, min(2, params.parts), 2,
                             np.linspace(0, 1, params.samples_along), np.linspace(0, 1, n_around))
    mesh = auto_mesh(groom, SIZE, view, cells="quads")
    strand = np.asarray(mesh.point_data["strand_id"])
    s = np.asarray(mesh.point_data["s"], dtype=float)
    along = np.rint(s * (params.samples_along - 1)).astype(int)
    assert np.allclose(s * (params.samples_along - 1), along, atol=1e-4)
    points = np.asarray(mesh.points, dtype=float)
    worst = 0.0
    for start in range(0, len(points), 500):
        part = slice(start, start + 500)
        rings = fine[strand[part], along[part]]  # (500, n_around, 3)
        distance = np.linalg.norm(rings - points[part, None, :], axis=-1).min(axis=1)
        worst = max(worst, distance.max())
    # half the spacing of the fine ring, plus float32 rounding of the points
    assert worst < np.pi * params.thickness / (n_around - 1) + 1e-4


def test_auto_normals_are_unit_and_outward(groom, view):
    mesh = auto_mesh(groom, SIZE, view)
    normals = np.asarray(mesh.point_data["Normals"], dtype=float)
    assert np.allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-5)
    # outward: away from the spine at the same u
    s = np.asarray(mesh.point_data["s"])
    strand = np.asarray(mesh.point_data["strand_id"])
    along = np.rint(s * (groom.params.samples_along - 1)).astype(int)
    radial = np.asarray(mesh.points, dtype=float) - groom.spines[strand, along]
    assert np.all(np.sum(normals * radial, axis=1) > 0)


@pytest.mark.parametrize("cells", ["strips", "quads"])
def test_auto_faces_are_front_faces_and_face_the_camera(groom, view, cells):
    """Winding and normals agree (VTK flips normals of back faces), toward the camera.

    Measured as projected area: a band may twist where a strand turns through
    the view direction, but those sliver faces cover well under 1% of it.
    """
    mesh = auto_mesh(groom, SIZE, view, cells=cells).triangulate()
    triangles = mesh.regular_faces
    points = np.asarray(mesh.points, dtype=float)
    a, b, c = (points[triangles[:, i]] for i in range(3))
    geometric = np.cross(b - a, c - a)  # twice the area, along the winding's normal
    toward = view.position - (a + b + c) / 3
    toward /= np.linalg.norm(toward, axis=1, keepdims=True)
    projected = np.sum(geometric * toward, axis=1)
    assert -projected[projected < 0].sum() < 0.01 * np.abs(projected).sum()
    normals = np.asarray(mesh.point_data["Normals"], dtype=float)[triangles].mean(axis=1)
    agree = np.sum(normals * geometric, axis=1)
    weight = np.abs(projected)
    assert weight[agree < 0].sum() < 0.01 * weight.sum()


def test_auto_silhouettes_are_where_the_normal_is_perpendicular_to_the_ray(groom, view):
    # half tubes of several segments (the default makes them only for close-ups)
    plan = plan_samples(groom, SIZE, view, ribbon_width=2.5, around_pixels=1.5)
    tubes = plan.segments >= 2
    assert tubes.any()
    mesh = auto_mesh(groom, SIZE, view, plan=plan, cells="quads")
    strand = np.asarray(mesh.point_data["strand_id"])
    points = np.asarray(mesh.points, dtype=float)
    normals = np.asarray(mesh.point_data["Normals"], dtype=float)
    ray = points - view.position
    ray /= np.linalg.norm(ray, axis=1, keepdims=True)
    cosine = np.abs(np.sum(normals * ray, axis=1))
    # first and last ring samples across each strand are its silhouettes
    start = 0
    edges = []
    for index in near_to_far(groom, view):
        n_u, n_v = plan.samples_along[index], plan.samples_around[index]
        if tubes[index]:
            block = np.arange(start, start + n_u * n_v).reshape(n_v, n_u)
            assert np.all(strand[block] == index)
            edges.append(np.concatenate([block[0], block[-1]]))
        start += n_u * n_v
    assert start == mesh.n_points
    assert np.median(cosine[np.concatenate(edges)]) < 0.02


def test_auto_is_stored_near_to_far(groom, view):
    mesh = auto_mesh(groom, SIZE, view)
    strand = np.asarray(mesh.point_data["strand_id"])
    first = strand[np.sort(np.unique(strand, return_index=True)[1])]
    assert np.array_equal(first, near_to_far(groom, view))
    depth = (groom.spines.mean(axis=1) - view.position) @ view.forward
    assert np.all(np.diff(depth[first]) >= 0)
    assert set(np.unique(strand)) == set(range(groom.n_strands))
    cluster = np.asarray(mesh.point_data["cluster_id"])
    assert np.array_equal(cluster, groom.cluster_ids[strand])


def test_auto_is_the_same_whatever_the_block_of_strands(groom, view, monkeypatch):
    import hairvtk.mesh.lod as lod
    import hairvtk.mesh.lod_plan as lod_plan

    whole = auto_mesh(groom, SIZE, view)
    for module in (lod, lod_plan):  # blocks of several layouts, and a short last one
        monkeypatch.setattr(module, "BLOCK", 7)
    blocks = auto_mesh(groom, SIZE, view)
    for name in ("Normals", "Tangents", "strand_id", "s", "cluster_id"):
        np.testing.assert_array_equal(blocks.point_data[name], whole.point_data[name])
    np.testing.assert_array_equal(blocks.points, whole.points)
    np.testing.assert_array_equal(blocks.strips, whole.strips)


def test_auto_has_far_fewer_triangles_than_full(groom, view):
    full = level_of_detail(groom, "full", SIZE, view)
    auto = level_of_detail(groom, "auto", SIZE, view)
    assert full is groom.surface
    n_auto = auto.triangulate().n_cells
    assert n_auto == plan_samples(groom, SIZE, view).n_triangles
    assert n_auto * 5 < full.triangulate().n_cells


def test_auto_looks_the_same_as_full(groom, view):
    """SSIM >= 0.97 against full; a groom of another seed is far below that."""
    from skimage.metrics import structural_similarity

    from hairvtk.view import render

    full = render(groom, window_size=SIZE)
    auto = render(groom, window_size=SIZE, lod="auto")
    lines = render(groom, window_size=SIZE, lod="lines")
    other = render(grow(groom.params.replace(seed=1)), window_size=SIZE)
    assert structural_similarity(full, auto, channel_axis=2) >= 0.97
    assert structural_similarity(full, lines, channel_axis=2) >= 0.9
    assert structural_similarity(full, other, channel_axis=2) < 0.8


def test_lines_are_ribbons_along_the_centrelines_a_line_width_wide(groom, view):
    lines = level_of_detail(groom, "lines", SIZE, view)
    n, m = groom.n_strands, groom.samples_along
    assert lines.n_lines == 0 and lines.GetStrips().GetNumberOfCells() == n
    width = float(lines.field_data["line_width"][0])
    assert width == pytest.approx(line_width(groom, SIZE, view))
    expected = 2 * groom.params.thickness * np.median(view.pixels_per_unit(groom.spines, SIZE[1]))
    assert width == pytest.approx(max(1.0, expected), rel=0.05)
    # each strand (nearest first): two rows across, m samples along, centred on its spine
    points = np.asarray(lines.points, dtype=float).reshape(n, 2, m, 3)
    order = near_to_far(groom, view)
    strand = np.asarray(lines.point_data["strand_id"]).reshape(n, 2 * m)
    assert np.array_equal(strand[:, 0], order) and np.all(strand == strand[:, :1])
    np.testing.assert_allclose(points.mean(axis=1), groom.spines[order], atol=1e-3)
    # a line_width wide on screen, across the strand
    screen = view.project(points, SIZE)
    across = np.linalg.norm(screen[:, 0] - screen[:, 1], axis=-1)
    np.testing.assert_allclose(np.median(across), width, rtol=0.05)
    normals = np.asarray(lines.point_data["Normals"], dtype=float)
    assert np.allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-5)
    # front faces: the strips' winding agrees with the normals (toward the camera)
    triangles = lines.triangulate().regular_faces
    flat = np.asarray(lines.points, dtype=float)
    a, b, c = (flat[triangles[:, i]] for i in range(3))
    geometric = np.cross(b - a, c - a)
    toward = view.position - (a + b + c) / 3
    toward /= np.linalg.norm(toward, axis=1, keepdims=True)
    projected = np.sum(geometric * toward, axis=1)  # a band twists where its strand turns end on
    assert -projected[projected < 0].sum() < 0.01 * np.abs(projected).sum()
    agree = np.sum(normals[triangles].mean(axis=1) * geometric, axis=1)
    assert np.abs(projected)[agree < 0].sum() < 0.01 * np.abs(projected).sum()


@pytest.mark.parametrize("measured", [4096, 16], ids=["every strand", "every 7th"])
def test_chunks_of_a_groom_draw_lines_at_the_whole_groom_width(groom, view, monkeypatch,
                                                               measured):
    from hairvtk.mesh import lod_plan
    from hairvtk.sweep.chunk_tasks import subset

    monkeypatch.setattr(lod_plan, "WIDTH_STRANDS", measured)
    n = groom.n_strands
    whole = line_width(groom, SIZE, view)
    for k in (2, 3):
        bounds = [(i * n // k, (i + 1) * n // k) for i in range(k)]
        chunks = [subset(groom, a, b) for a, b in bounds]
        widths = [line_widths(c, SIZE, view, start=a, n_strands=n)
                  for c, (a, _) in zip(chunks, bounds)]
        # the chunks' shares are the whole groom's measured strands, bit for bit
        assert np.array_equal(np.concatenate(widths), line_widths(groom, SIZE, view))
        assert median_width(widths[::-1]) == whole
        # each chunk's own median is another width: drawn alone, it would be
        assert any(line_width(c, SIZE, view) != whole for c in chunks)
        mesh = level_of_detail(chunks[0], "lines", SIZE, view, line_width=whole)
        assert float(mesh.field_data["line_width"][0]) == whole
        points = np.asarray(mesh.points, dtype=float).reshape(chunks[0].n_strands, 2, -1, 3)
        across = np.linalg.norm(np.diff(view.project(points, SIZE), axis=1), axis=-1)
        np.testing.assert_allclose(np.median(across), whole, rtol=0.05)
    assert median_width([]) == 1.0
    with pytest.raises(ValueError, match="line_width must be > 0.0, got -1.0"):
        level_of_detail(groom, "lines", SIZE, view, line_width=-1.0)


# ------------------------------------------------------------------ cameras


def test_as_view_reads_a_pyvista_camera():
    import pyvista as pv

    camera = pv.Camera()
    camera.position = (1.0, 2.0, 30.0)
    camera.focal_point = (1.0, 2.0, 0.0)
    camera.up = (0.0, 1.0, 0.0)
    camera.view_angle = 40.0
    view = as_view(camera)
    assert np.allclose(view.position, (1, 2, 30)) and view.view_angle == 40.0
    assert view.parallel_scale is None
    camera.enable_parallel_projection()
    camera.parallel_scale = 10.0
    parallel = as_view(camera)
    assert parallel.parallel_scale == 10.0
    assert np.allclose(parallel.pixels_per_unit(np.zeros((5, 3)), 240), 12.0)


def test_projection_puts_the_focal_point_at_the_centre():
    view = as_view([(0, 0, 10), (0, 0, 0), (0, 1, 0)])
    xy = view.project(np.array([[0.0, 0.0, 0.0], [0.0, 1.0, 0.0]]), (200, 100))
    assert np.allclose(xy[0], 0.0)
    # 30 degrees vertical field of view, 100 px tall: tan(15) * 10 units is 50 px
    assert xy[1, 1] == pytest.approx(50.0 / (np.tan(np.radians(15.0)) * 10.0))


@pytest.mark.parametrize("lod, window_size, camera, error, match", [
    ("medium", SIZE, [(0, 0, 10), (0, 0, 0), (0, 1, 0)], ValueError, "lod"),
    ("auto", (0, 240), [(0, 0, 10), (0, 0, 0), (0, 1, 0)], ValueError, "window_size width"),
    ("auto", "320x240", [(0, 0, 10), (0, 0, 0), (0, 1, 0)], TypeError, "window_size"),
    ("auto", SIZE, "top", TypeError, "camera"),
    ("auto", SIZE, [(0, 0, 0), (0, 0, 0), (0, 1, 0)], ValueError, "camera position"),
    ("auto", SIZE, [(0, 0, 10), (0, 0, 0), (0, 0, 0)], ValueError, "camera up"),
    ("auto", SIZE, [(0, 0, 10), (0, 0, 0)], TypeError, "camera"),
])
def test_bad_arguments_name_themselves(groom, lod, window_size, camera, error, match):
    with pytest.raises(error, match=match):
        level_of_detail(groom, lod, window_size, camera)
