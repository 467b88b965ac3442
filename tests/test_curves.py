"""The open groom: Curves, Groom.from_curves, and every layer on grooms made from curves."""

import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hairvtk import Groom, HairParams, grow
from hairvtk.groom import Curves
from hairvtk.groom.tubes import (
    centerline_knots,
    interpolation_matrix,
    interpolation_parameters,
    sample_centerlines,
)
from hairvtk.nurbs import basis_matrix

SMALL = dict(clusters=4, strands_per_cluster=5, parts=4)


def mixed_curves(rng, n=7):
    """Wavy strands of 2 to 12 points, standing up from z = 0."""
    counts = rng.integers(2, 13, size=n)
    points = []
    for i, k in enumerate(counts):
        t = np.linspace(0.0, 1.0, k)
        points.append(np.column_stack([3 * i + np.sin(4 * t), np.cos(3 * t) - 1, 10 * t]))
    return np.concatenate(points), counts


# ------------------------------------------------------------------ Curves


def test_curves_layout_and_attributes():
    points = np.arange(21.0).reshape(7, 3)
    curves = Curves.from_counts(points, [2, 5], point_data={"radius": np.ones(7)},
                                curve_data={"cluster_id": np.array([3, 4])})
    assert curves.n_curves == 2 and curves.n_points == 7
    assert curves.offsets.tolist() == [0, 2, 7] and curves.counts.tolist() == [2, 5]
    assert curves.curve_ids.tolist() == [0, 0, 1, 1, 1, 1, 1]
    assert curves.uniform_count() is None
    np.testing.assert_array_equal(curves.curve(1), points[2:])
    picked = curves.subset([1])
    assert picked.counts.tolist() == [5] and picked.curve_data["cluster_id"].tolist() == [4]
    np.testing.assert_array_equal(picked.points, points[2:])
    with pytest.raises(ValueError, match="different point counts"):
        curves.as_array()


def test_curves_subset_by_mask_keeps_order_and_point_data(rng):
    points, counts = mixed_curves(rng, 9)
    curves = Curves.from_counts(points, counts, point_data={"i": np.arange(len(points))})
    mask = rng.random(9) < 0.5
    picked = curves.subset(mask)
    expected = np.concatenate([curves.curve(i) for i in np.flatnonzero(mask)] or [np.zeros((0, 3))])
    np.testing.assert_array_equal(picked.points, expected)
    np.testing.assert_array_equal(picked.points, points[picked.point_data["i"]])


@pytest.mark.parametrize("offsets, message", [
    ([0, 2, 1], "offsets must rise"), ([1, 3], "offsets must rise"), ([0, 2], "offsets must rise"),
    ([0.0, 3.0], "integer"),
])
def test_curves_errors(offsets, message):
    with pytest.raises(ValueError, match=message):
        Curves(np.zeros((3, 3)), offsets)


def test_curves_attribute_length_is_checked():
    with pytest.raises(ValueError, match=r"point_data\['radius'\] must have 3 rows"):
        Curves.from_counts(np.zeros((3, 3)), [3], point_data={"radius": np.ones(2)})


def test_grown_groom_strands_are_the_ring_centres():
    groom = grow(HairParams(**SMALL))
    n, k = groom.n_strands, SMALL["parts"] + 1
    np.testing.assert_array_equal(groom.strands.points.reshape(n, k, 3), groom.ring_centers)
    assert set(groom.strands.curve_data) == {"root", "direction", "cluster_id", "root_uv"}
    assert groom.strands.point_data["radius"].shape == (n * k,)


# ------------------------------------------------------------------ interpolation


@settings(max_examples=30, deadline=None)
@given(st.integers(2, 40))
def test_interpolation_passes_through_the_points(k):
    rng = np.random.default_rng(k)
    points = rng.normal(size=(3, k, 3))
    control = np.matmul(interpolation_matrix(k), points)
    through = (basis_matrix(centerline_knots(k), min(2, k - 1), interpolation_parameters(k))
               @ control)
    np.testing.assert_allclose(through, points, atol=1e-9)


def test_interpolation_follows_a_circle_to_its_ends():
    """24 points on a half circle: the centreline's curvature is the circle's to 0.6 %."""
    theta = np.linspace(0.0, np.pi, 24)
    points = np.column_stack([np.cos(theta), np.sin(theta), np.zeros(24)])
    groom = Groom.from_curves(points, [24], radius=0.01)
    u = np.linspace(0.0, 1.0, 4001)
    curve = sample_centerlines(groom.strands, groom.control_points, u)[0]
    d1 = np.gradient(curve, u, axis=0)
    d2 = np.gradient(d1, u, axis=0)
    curvature = np.linalg.norm(np.cross(d1, d2), axis=1) / np.linalg.norm(d1, axis=1) ** 3
    np.testing.assert_allclose(curvature[20:-20], 1.0, rtol=6e-3)
    np.testing.assert_allclose(np.linalg.norm(curve, axis=1), 1.0, atol=1e-3)


# ------------------------------------------------------------------ from_curves


@pytest.mark.parametrize("base", ["plane", "sphere", "torus"])
@pytest.mark.parametrize("style", ["messy", "combed"])
def test_the_papers_groom_is_a_groom_from_curves(base, style):
    """Groom.from_curves on grow's ring centres gives grow's surface to 1e-5 of the groom's size."""
    params = HairParams(base=base, style=style, thickness=1.5, **SMALL)
    g = grow(params)
    n, k = g.n_strands, params.parts + 1
    h = Groom.from_curves(g.ring_centers.reshape(-1, 3), [k] * n, radius=params.thickness,
                          through_points=False)
    size = float(np.ptp(g.points.reshape(-1, 3), axis=0).max())
    assert np.abs(h.points - g.points).max() <= 1e-5 * size
    assert np.abs(h.normals - g.normals).max() <= 1e-4


def test_taper_as_a_per_point_radius_matches_grow():
    params = HairParams(taper=0.6, **SMALL)
    g = grow(params)
    h = Groom.from_curves(g.ring_centers.reshape(-1, 3), [params.parts + 1] * g.n_strands,
                          radius=g.radius, through_points=False)
    assert np.abs(h.points - g.points).max() <= 1e-5 * np.ptp(g.points)


def test_through_points_passes_through_every_point(rng):
    points, counts = mixed_curves(rng)
    groom = Groom.from_curves(points, counts, radius=0.2)
    offsets = groom.strands.offsets
    for i, k in enumerate(counts):
        curve = sample_centerlines(groom.strands.subset([i]),
                                   groom.control_points[offsets[i]:offsets[i + 1]],
                                   interpolation_parameters(k))[0]
        np.testing.assert_allclose(curve, points[offsets[i]:offsets[i + 1]], atol=1e-9)
    np.testing.assert_allclose(groom.spines[:, 0], groom.roots, atol=1e-12)
    np.testing.assert_allclose(groom.spines[:, -1], points[offsets[1:] - 1], atol=1e-12)


def test_mixed_counts_are_each_their_own_tube(rng):
    """A groom of mixed point counts equals its strands made one count at a time."""
    points, counts = mixed_curves(rng, 9)
    whole = Groom.from_curves(points, counts, radius=0.3)
    for k in np.unique(counts):
        strands = np.flatnonzero(counts == k)
        part = whole.strands.subset(strands)
        alone = Groom.from_curves(part.points, part.counts, radius=0.3)
        np.testing.assert_array_equal(alone.points, whole.points[strands])
        np.testing.assert_array_equal(alone.normals, whole.normals[strands])


def test_tube_radius_is_the_given_radius(rng):
    points, counts = mixed_curves(rng)
    radius = rng.uniform(0.1, 0.4, size=len(counts))
    groom = Groom.from_curves(points, counts, radius=radius)
    # distance of the surface from the centreline, for a per-strand radius: exact at the
    # ends, within a few per cent between the rings (the rings are frames at control points)
    distance = np.linalg.norm(groom.points - groom.spines[:, :, None, :], axis=-1)
    np.testing.assert_allclose(distance[:, [0, -1]],
                               np.broadcast_to(radius[:, None, None], (7, 2, 20)), rtol=1e-5)
    np.testing.assert_allclose(distance, np.broadcast_to(radius[:, None, None], distance.shape),
                               rtol=0.05)


def test_directions_without_a_base_are_the_first_segments(rng):
    points, counts = mixed_curves(rng)
    groom = Groom.from_curves(points, counts)
    first = points[groom.strands.offsets[:-1] + 1] - points[groom.strands.offsets[:-1]]
    np.testing.assert_allclose(groom.directions,
                               first / np.linalg.norm(first, axis=1, keepdims=True))
    assert groom.shape is None and groom.base is None and groom.root_uv is None
    assert (groom.cluster_ids == -1).all()


def test_a_base_gives_directions_and_texture_coordinates():
    g = grow(HairParams(base="sphere", **SMALL))
    h = Groom.from_curves(g.ring_centers.reshape(-1, 3), [5] * g.n_strands, base="sphere",
                          cluster_ids=g.cluster_ids, through_points=False)
    assert h.base_kind == "sphere" and h.root_uv.shape == (g.n_strands, 2)
    assert np.all(np.einsum("ij,ij->i", h.directions, g.directions) > 0.9)
    np.testing.assert_array_equal(h.cluster_ids, g.cluster_ids)


@pytest.mark.parametrize("kwargs, message", [
    (dict(points=np.zeros((3, 3)), counts=[1, 2]), "counts must be >= 2 points per strand, got 1"),
    (dict(points=np.zeros((3, 3)), counts=[2, 2]), "counts add up to 4 points, but points has 3"),
    (dict(points=np.zeros((3, 2)), counts=[3]), r"points must have shape \(any, 3\)"),
    (dict(points=np.full((2, 3), np.nan), counts=[2]), "points must be finite"),
    (dict(points=np.zeros((4, 3)), counts=[2, 2], radius=[1, 2, 3]),
     "radius must be a number, one per strand"),
    (dict(points=np.zeros((2, 3)), counts=[2], radius=-1.0), "radius must be > 0"),
    (dict(points=np.zeros((2, 3)), counts=[2.0]), "counts must be a 1-d array of integers"),
    (dict(points=np.zeros((2, 3)), counts=[2], base="cube"), "base"),
])
def test_from_curves_errors_name_the_argument(kwargs, message):
    with pytest.raises((ValueError, TypeError), match=message):
        Groom.from_curves(**kwargs)


# ------------------------------------------------------------------ downstream


@pytest.fixture(scope="module")
def curve_groom():
    points, counts = mixed_curves(np.random.default_rng(7), 12)
    return Groom.from_curves(points, counts, radius=0.15)


def test_surface_and_centerlines_of_a_groom_from_curves(curve_groom):
    surface = curve_groom.surface
    n = curve_groom.n_strands
    assert surface.n_points == n * 20 * 20 and surface.n_strips == n * 19
    assert surface.active_scalars_name is None
    assert curve_groom.centerlines.n_lines == n
    assert '"from_curves": true' in surface.field_data["params"][0]


@pytest.mark.parametrize("lod", ["full", "auto", "lines"])
def test_render_a_groom_from_curves(curve_groom, lod):
    from hairvtk.stats import image_coverage
    from hairvtk.view import render

    image = render(curve_groom, window_size=(320, 240), lod=lod)
    assert image.shape == (240, 320, 3) and image_coverage(image) > 0.01


def test_export_and_stats_of_a_groom_from_curves(curve_groom, tmp_path):
    import pyvista as pv

    from hairvtk.io import export
    from hairvtk.stats import summarize

    path = export(curve_groom, tmp_path / "curves.vtp")
    assert pv.read(path).n_points == curve_groom.points.size // 3
    summary = summarize(curve_groom)
    assert summary["n_strands"] == curve_groom.n_strands and summary["base"] is None
    assert summary["length_mean"] > 0


def test_the_numpy_layers_load_no_vtk():
    code = ("import sys, hairvtk, hairvtk.stats\n"
            "g = hairvtk.grow(hairvtk.HairParams(clusters=2, strands_per_cluster=3, parts=3))\n"
            "hairvtk.stats.summarize(g)\n"
            "h = hairvtk.Groom.from_curves(g.ring_centers.reshape(-1, 3), [4] * 6)\n"
            "h.points, hairvtk.stats.summarize(h)\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('vtk', "
            "'vtkmodules', 'pyvista')))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "[]"
