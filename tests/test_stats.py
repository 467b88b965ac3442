"""hairvtk.stats: known answers for density, spacing, twist and image statistics (issue 5)."""

import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hairvtk import HairParams, grow, stats
from hairvtk.groom.growth import ring_centers
from hairvtk.mesh import density_mesh

DENSITY = Path(__file__).resolve().parent.parent / "data" / "density"
#: Cheap strands: the statistics of roots and ring centres do not need a fine surface.
CHEAP = dict(parts=2, samples_along=3, samples_around=3)
BASES = ["plane", "sphere", "torus"]


# --- density -------------------------------------------------------------------------------


@pytest.mark.parametrize("base", BASES)
def test_strands_per_area_is_count_over_area(base):
    groom = grow(HairParams(base=base, clusters=7, strands_per_cluster=11, base_size=30.0, **CHEAP))
    area = {"plane": 30.0**2, "sphere": 4 * np.pi * 30.0**2,
            "torus": 4 * np.pi**2 * 30.0 * 12.0}[base]
    assert stats.strands_per_area(groom) == pytest.approx(77 / area, rel=1e-12)


def test_density_map_of_a_known_layout_is_strands_over_cell_area():
    # 16 clusters tile the 400 x 400 plane in 4 x 4 cells of 100 x 100; a 4 x 4 base puts
    # every cluster in exactly one face, so every face holds 30 strands on 10^4 units of area.
    groom = grow(HairParams(clusters=16, strands_per_cluster=30, base_resolution=4, **CHEAP))
    mesh = density_mesh(groom)
    assert mesh.n_cells == 16
    np.testing.assert_array_equal(mesh.cell_data["strand_count"], np.full(16, 30))
    np.testing.assert_allclose(mesh.cell_data["cell_area"], 1e4, rtol=1e-12)
    np.testing.assert_allclose(mesh.cell_data["strand_density"], 30 / 1e4, rtol=1e-12)
    # a finer map of the same groom: counts still add up to every strand
    fine = density_mesh(groom, resolution=10)
    assert fine.n_cells == 100 and fine.cell_data["strand_count"].sum() == 480


@pytest.mark.parametrize("base", ["sphere", "torus"])
def test_density_map_cell_areas_are_the_exact_surface_area(base):
    groom = grow(HairParams(base=base, clusters=20, strands_per_cluster=10, base_resolution=9,
                            **CHEAP))
    counts, areas = stats.cell_counts(groom.shape, groom.roots, groom.root_uv)
    assert counts.sum() == 200
    # the cells are integrated on the exact NURBS surface: they sum to 4 pi r^2 / 4 pi^2 R r
    # before the final rescaling, so the flat quads' smaller area must not be what is used
    flat = stats.density._polygon_areas(groom.shape.points, groom.shape.faces)
    assert areas.sum() == pytest.approx(groom.shape.area, rel=1e-12)
    assert flat.sum() < 0.99 * groom.shape.area
    assert np.all(areas > flat * (1 - 1e-9))


def test_density_map_cells_contain_their_roots():
    groom = grow(HairParams(base="sphere", clusters=30, strands_per_cluster=20,
                            base_resolution=12, **CHEAP))
    mesh = density_mesh(groom)
    centres = mesh.cell_centers().points
    # each root lies nearer to its own cell's centre than the cell's diameter (on a 12 x 12 sphere)
    from hairvtk.stats.density import _grid_axes, _grid_lookup

    xs, ys = _grid_axes(groom.shape)
    table = _grid_lookup(groom.shape, xs, ys)
    ix = np.clip(np.searchsorted(xs, groom.root_uv[:, 0], side="right") - 1, 0, len(xs) - 2)
    iy = np.clip(np.searchsorted(ys, groom.root_uv[:, 1], side="right") - 1, 0, len(ys) - 2)
    cell = table[ix, iy]
    corners = groom.shape.points[groom.shape.faces[cell]]
    diameter = np.linalg.norm(corners[:, 0] - corners[:, 2], axis=1)
    other = np.linalg.norm(corners[:, 1] - corners[:, 3], axis=1)
    assert np.all(np.linalg.norm(groom.roots - centres[cell], axis=1)
                  <= np.maximum(diameter, other))


@pytest.mark.parametrize("base", ["plane", "sphere"])
def test_black_half_of_a_density_map_has_no_roots(base):
    full = grow(HairParams(base=base, clusters=25, strands_per_cluster=40, seed=3, **CHEAP))
    groom = grow(HairParams(base=base, clusters=25, strands_per_cluster=40, seed=3,
                            density_map=str(DENSITY / "half.png"), **CHEAP))
    assert 0 < groom.n_strands < full.n_strands
    assert groom.root_uv[:, 0].min() >= 0.5  # the left half of the image is black
    assert np.sum(full.root_uv[:, 0] >= 0.5) == groom.n_strands  # the white half keeps all
    mesh = density_mesh(groom)
    uv = groom.shape.uv[groom.shape.faces]  # (n_faces, 4, 2)
    left = uv[..., 0].max(axis=1) <= 0.5
    right = uv[..., 0].min(axis=1) >= 0.5
    assert left.sum() > 0 and np.all(mesh.cell_data["strand_density"][left] == 0)
    assert mesh.cell_data["strand_count"].sum() == groom.n_strands
    # the white half keeps every root: its cells are as dense as without the map
    before = density_mesh(full).cell_data["strand_density"]
    np.testing.assert_array_equal(mesh.cell_data["strand_density"][right], before[right])
    assert np.any(before[left] > 0)


def test_cluster_hulls_lie_inside_the_clusters_cells():
    groom = grow(HairParams(clusters=25, strands_per_cluster=50, seed=2, **CHEAP))
    areas = stats.cluster_areas(groom.roots, groom.directions, groom.cluster_ids)
    cell = (400 / 5) ** 2
    assert areas.shape == (25,)
    assert np.all(areas <= cell * (1 + 1e-12))
    # Renyi-Sulanke: the hull of 50 uniform points misses about (8/3) ln(50) / 50 of a square
    assert np.mean(areas) / cell == pytest.approx(1 - 8 / 3 * np.log(50) / 50, abs=0.05)
    np.testing.assert_allclose(stats.cluster_density(groom), 50 / areas)


def test_cluster_areas_are_nan_for_tiny_clusters():
    roots = np.array([[0, 0, 0], [1, 0, 0], [0, 0, 0], [1, 0, 0], [0, 0, 1.0]])
    up = np.tile([0.0, 1.0, 0.0], (5, 1))
    areas = stats.cluster_areas(roots, up, np.array([0, 0, 1, 1, 1]))
    assert np.isnan(areas[0]) and areas[1] == pytest.approx(0.5)


# --- spacing -------------------------------------------------------------------------------


def brute_force_nn(points):
    d = np.linalg.norm(points[:, None] - points[None], axis=-1)
    np.fill_diagonal(d, np.inf)
    return d.min(axis=1)


@settings(max_examples=30, deadline=None)
@given(st.integers(2, 60), st.integers(0, 2**32 - 1))
def test_nearest_neighbor_distances_match_brute_force(n, seed):
    points = np.random.default_rng(seed).normal(size=(n, 3))
    np.testing.assert_allclose(stats.nearest_neighbor_distances(points), brute_force_nn(points))


def test_geodesic_spacing_on_the_sphere():
    groom = grow(HairParams(base="sphere", clusters=30, strands_per_cluster=3, **CHEAP))
    chord = stats.nearest_neighbor_distances(groom.roots)
    arc = stats.root_spacing(groom)
    r = groom.shape.size
    np.testing.assert_allclose(arc, 2 * r * np.arcsin(chord / (2 * r)))
    assert np.all(arc >= chord)


def test_clark_evans_of_lattices():
    # square lattice: R = 2; hexagonal lattice: R = 2 / sqrt(sqrt(3) / 2) = 2.1491 (the maximum)
    i, j = np.meshgrid(np.arange(20.0), np.arange(20.0))
    square = np.column_stack([i.ravel(), np.zeros(400), j.ravel()])
    assert stats.clark_evans(square, 400.0) == pytest.approx(2.0)
    hexagonal = np.column_stack([(i + 0.5 * (j % 2)).ravel(), np.zeros(400),
                                 (j * np.sqrt(3) / 2).ravel()])
    assert stats.clark_evans(hexagonal, 400 * np.sqrt(3) / 2) == pytest.approx(2.1491, abs=1e-4)


def test_clark_evans_area_uniform_roots_are_random_and_clusters_are_clustered():
    uniform = grow(HairParams(base="sphere", clusters=2000, strands_per_cluster=1, seed=1, **CHEAP))
    clustered = grow(HairParams(base="sphere", clusters=10, strands_per_cluster=200, seed=1,
                                **CHEAP))
    r = uniform.shape.size
    ratio = stats.clark_evans(uniform.roots, uniform.shape.area, sphere_radius=r)
    assert 0.95 < ratio < 1.05  # the standard error is 0.523 / sqrt(2000) = 0.012
    # clusters tile the base (Voronoi cells, hairvtk.groom.roots): roots stay unclumped
    assert stats.clark_evans(clustered.roots, clustered.shape.area, sphere_radius=r) > 0.9
    assert stats.summarize(uniform)["clark_evans"] == pytest.approx(ratio)


def test_clark_evans_edge_correction_on_the_plane():
    # one cluster of 2000 strands is uniform over the whole square
    groom = grow(HairParams(clusters=1, strands_per_cluster=2000, seed=4, **CHEAP))
    corrected = stats.clark_evans(groom.roots, 400.0**2, perimeter=1600.0)
    naive = stats.clark_evans(groom.roots, 400.0**2)
    assert abs(corrected - 1) < 0.04
    assert naive > corrected  # points near the edges have farther neighbours
    assert stats.base_perimeter(groom.shape) == 1600.0


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**32 - 1), st.floats(0.01, 100.0), st.floats(0.0, 2 * np.pi))
def test_clark_evans_is_invariant_to_scale_and_rotation(seed, scale, angle):
    points = np.random.default_rng(seed).random((200, 3)) * [1, 0, 1]
    rotation = np.array([[np.cos(angle), 0, -np.sin(angle)],
                         [0, 1, 0],
                         [np.sin(angle), 0, np.cos(angle)]])
    base = stats.clark_evans(points, 1.0, perimeter=4.0)
    moved = stats.clark_evans(scale * points @ rotation.T, scale**2, perimeter=4.0 * scale)
    assert moved == pytest.approx(base, rel=1e-9)


def test_spacing_errors_name_the_parameter():
    with pytest.raises(ValueError, match="at least 2 points"):
        stats.nearest_neighbor_distances(np.zeros((1, 3)))
    with pytest.raises(ValueError, match=r"points must have shape \(any, 3\)"):
        stats.clark_evans(np.zeros((5, 2)), 1.0)
    with pytest.raises(ValueError, match="area must be > 0"):
        stats.clark_evans(np.eye(3), 0.0)


# --- twist ---------------------------------------------------------------------------------


@pytest.mark.parametrize("base", BASES)
@pytest.mark.parametrize("style", ["messy", "combed"])
def test_zero_rest_angle_range_gives_straight_untwisted_strands(base, style):
    groom = grow(HairParams(base=base, style=style, rest_angle_range=0.0, clusters=6,
                            strands_per_cluster=5, parts=6))
    assert np.all(stats.offset_angles(groom) == 0)
    assert np.all(stats.twist_per_part(groom) == 0)
    assert np.all(stats.winding(groom) == 0)
    np.testing.assert_allclose(stats.lateral_rms(groom), 0.0, atol=1e-9)
    np.testing.assert_allclose(stats.tortuosity(groom.spines), 1.0, rtol=1e-12)
    np.testing.assert_allclose(stats.curvature(groom.spines), 0.0, atol=1e-9)
    np.testing.assert_allclose(stats.torsion(groom.spines), 0.0, atol=1e-9)
    np.testing.assert_array_equal(stats.cluster_coherence(groom), 1.0)
    summary = stats.summarize(groom)
    assert summary["twist_per_part_mean"] == 0 and summary["winding_mean"] == 0
    assert summary["tortuosity_mean"] == pytest.approx(1.0, rel=1e-12)


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 8), st.floats(0.1, 100.0))
def test_lateral_offsets_recover_the_twist_draws(seed, parts, rest_angle_range):
    rng = np.random.default_rng(seed)
    normals = rng.normal(size=(12, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    roots = rng.normal(scale=50.0, size=(12, 3))
    draws = rng.random((12, parts, 3))
    centers = ring_centers(roots, normals, draws, length_range=10.0,
                           rest_angle_range=rest_angle_range)
    expected = (draws[..., [0, 2]] - 0.5) * rest_angle_range
    np.testing.assert_allclose(stats.lateral_offsets(centers, normals), expected, atol=1e-9)
    angles = stats.offset_angles(centers, normals)
    np.testing.assert_allclose(angles, np.arctan2(expected[..., 1], expected[..., 0]), atol=1e-9)


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(-3.0, 3.0), min_size=1, max_size=12), st.floats(-np.pi, np.pi),
       st.floats(0.5, 20.0))
def test_winding_adds_the_turns_of_a_known_sequence(steps, start, radius):
    angles = start + np.concatenate([[0.0], np.cumsum(steps)])  # every step within (-pi, pi)
    centers = np.zeros((1, angles.size + 1, 3))
    centers[0, 1:, 0] = radius * np.cos(angles)
    centers[0, 1:, 1] = np.arange(1, angles.size + 1)  # growing along +y
    centers[0, 1:, 2] = radius * np.sin(angles)
    up = np.array([[0.0, 1.0, 0.0]])
    np.testing.assert_allclose(stats.twist_per_part(centers, up)[0], steps, atol=1e-9)
    assert stats.winding(centers, up)[0] == pytest.approx(sum(steps) / (2 * np.pi), abs=1e-9)
    np.testing.assert_allclose(stats.lateral_rms(centers, up), radius)


def test_lateral_rms_matches_uniform_twist_draws():
    # offsets uniform in [-r/2, r/2]^2: E|offset|^2 = r^2 / 6
    groom = grow(HairParams(clusters=40, strands_per_cluster=50, parts=10, rest_angle_range=40.0,
                            samples_along=3, samples_around=3, seed=7))
    assert np.mean(stats.lateral_rms(groom) ** 2) == pytest.approx(40.0**2 / 6, rel=0.02)
    # independent uniform angles differ by a wrapped angle of mean magnitude ~ pi / 2
    assert np.mean(np.abs(stats.twist_per_part(groom))) == pytest.approx(np.pi / 2, rel=0.03)


@settings(max_examples=30, deadline=None)
@given(st.floats(0.01, 1e3), st.integers(3, 50), st.floats(0.05, 2 * np.pi))
def test_curvature_of_circles_is_the_inverse_radius(radius, n, span):
    t = np.linspace(0.0, span, n)
    arc = np.column_stack([radius * np.cos(t), np.zeros(n), radius * np.sin(t)])
    np.testing.assert_allclose(stats.curvature(arc), 1.0 / radius, rtol=1e-6)
    np.testing.assert_allclose(stats.torsion(arc), 0.0, atol=1e-6)  # a plane curve


@pytest.mark.parametrize("a, b", [(1.0, 0.5), (2.0, -1.0), (0.5, 3.0)])
def test_curvature_and_torsion_of_helices(a, b):
    t = np.linspace(0.0, 6 * np.pi, 3000)
    helix = np.column_stack([a * np.cos(t), a * np.sin(t), b * t])
    np.testing.assert_allclose(stats.curvature(helix), a / (a**2 + b**2), rtol=1e-4)
    np.testing.assert_allclose(stats.torsion(helix), b / (a**2 + b**2), rtol=1e-4)
    length = 6 * np.pi * np.hypot(a, b)
    assert stats.tortuosity(helix) == pytest.approx(length / abs(6 * np.pi * b), rel=1e-4)


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(2, 30))
def test_tortuosity_is_at_least_one(seed, m):
    curve = np.random.default_rng(seed).normal(size=(m, 3))
    assert stats.tortuosity(curve) >= 1 - 1e-12


@pytest.mark.parametrize("base", BASES)
def test_combed_clusters_are_coherent_and_messy_ones_are_not(base):
    kwargs = dict(base=base, clusters=12, strands_per_cluster=30, parts=10, seed=5,
                  samples_along=3, samples_around=3)
    combed = stats.cluster_coherence(grow(HairParams(style="combed", **kwargs)))
    messy = stats.cluster_coherence(grow(HairParams(style="messy", **kwargs)))
    np.testing.assert_allclose(combed, 1.0, atol=1e-9)
    assert np.all(np.abs(messy) < 0.3)
    assert abs(np.mean(messy)) < 0.05


def test_cluster_coherence_ignores_lean():
    # straight strands leaning every way have no twist: their sequences are all lean
    rng = np.random.default_rng(0)
    lean = rng.normal(size=(20, 3)) * [1, 0, 1]
    centers = np.arange(5)[None, :, None] * (lean[:, None, :] + [0, 1, 0])
    up = np.tile([0.0, 1.0, 0.0], (20, 1))
    np.testing.assert_allclose(stats.cluster_coherence(centers, up, np.zeros(20, int)), 1.0)
    # one bend shared, leans different: near 1; bends drawn apart: near 0
    bend = np.sin(np.pi * np.arange(5) / 4)[None, :, None] * [5.0, 0, 0]
    shared = stats.cluster_coherence(centers + bend, up, np.zeros(20, int))
    own = stats.cluster_coherence(centers + bend * rng.normal(size=(20, 1, 1)) * [[[1, 0, 0]]]
                                  + rng.normal(size=(20, 5, 3)) * [1, 0, 1], up, np.zeros(20, int))
    assert shared[0] > 0.99 and abs(own[0]) < 0.3


def test_clump_tightness_one_makes_a_cluster_coherent():
    # the check: clumped into its guide at the tip, a messy cluster bends alike
    from hairvtk.groom.modifiers import Clump

    params = HairParams(base="sphere", base_size=250.0, clusters=100, strands_per_cluster=8,
                        parts=6, seed=2)
    loose = np.nanmean(stats.cluster_coherence(grow(params, tessellate=False)))
    tight = grow(params.replace(modifiers=[Clump(tightness=1.0)]), tessellate=False)
    assert abs(loose) < 0.05
    assert np.nanmean(stats.cluster_coherence(tight)) > 0.95


def test_cluster_coherence_of_known_sequences():
    up = np.tile([0.0, 1.0, 0.0], (4, 1))
    centers = np.zeros((4, 3, 3))
    centers[:, 1:, 1] = [1, 2]
    centers[0, 1:, 0] = [1, 0]    # sequences in (t1, t2) = (x, z): (1,0, 0,0)
    centers[1, 1:, 0] = [2, 0]    # parallel to the first: cosine 1
    centers[2, 1:, 2] = [1, 0]    # (0,1, 0,0): orthogonal to both
    centers[3, 1:, 0] = [-1, 0]   # opposite: cosine -1 with the first two
    coherence = stats.cluster_coherence(centers, up, np.array([0, 0, 1, 1]))
    np.testing.assert_allclose(coherence, [1.0, 0.0], atol=1e-12)
    everyone = stats.cluster_coherence(centers, up, np.zeros(4, int))
    # pairs: (0,1)=1, (0,2)=0, (0,3)=-1, (1,2)=0, (1,3)=-1, (2,3)=0 -> -1/6
    assert everyone[0] == pytest.approx(-1 / 6)
    single = stats.cluster_coherence(centers[:1], up[:1], np.array([0]))
    assert np.isnan(single[0])


def test_twist_errors():
    with pytest.raises(TypeError, match="directions are required"):
        stats.offset_angles(np.zeros((2, 3, 3)))
    with pytest.raises(ValueError, match=r"directions must have shape \(2, 3\)"):
        stats.twist_per_part(np.zeros((2, 3, 3)), np.zeros((3, 3)))
    with pytest.raises(ValueError, match="curves must have shape"):
        stats.curvature(np.zeros((4, 2)))


# --- images --------------------------------------------------------------------------------


def test_coverage_of_empty_and_filled_images():
    white = np.full((40, 60, 3), 255, np.uint8)
    assert stats.image_coverage(white) == 0.0
    filled = np.full((40, 60, 3), (120, 70, 30), np.uint8)
    assert stats.image_coverage(filled, background=(255, 255, 255)) == 1.0
    shaded = filled.astype(float) / 255 * np.linspace(0.3, 1.0, 60)[None, :, None]  # float image
    assert stats.image_coverage(shaded, background=(1.0, 1.0, 1.0)) == 1.0


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 39), st.integers(1, 59), st.integers(0, 2**32 - 1))
def test_coverage_of_a_rectangle_is_its_area_fraction(h, w, seed):
    rng = np.random.default_rng(seed)
    background = rng.integers(0, 256, 3)
    image = np.tile(background.astype(np.uint8), (40, 60, 1))
    hair = (background + 128) % 256  # at least 128 levels away in every channel
    image[1:1 + h, 1:1 + w] = hair  # one pixel of border stays background
    assert stats.image_coverage(image) == pytest.approx(h * w / 2400)
    assert stats.hair_mask(image)[1:1 + h, 1:1 + w].all()


def test_coverage_of_a_shaded_render_like_image_uses_otsu():
    rng = np.random.default_rng(11)
    image = np.full((100, 100, 3), 0.9)
    disk = np.hypot(*np.mgrid[-50:50, -50:50]) < 30
    image[disk] = rng.uniform(0.1, 0.5, (disk.sum(), 1)) * [1.0, 0.7, 0.4]  # shaded brown
    assert stats.image_coverage(image) == pytest.approx(disk.mean())


def test_orientation_coherence_of_stripes_and_noise():
    x = np.arange(128)
    stripes = np.tile(np.sin(x / 3.0), (128, 1))
    everywhere = np.ones((128, 128), bool)
    assert stats.orientation_coherence(stripes, mask=everywhere) > 0.99
    diagonal = np.sin((x[:, None] + x[None, :]) / 4.0)
    assert stats.orientation_coherence(diagonal, mask=everywhere) > 0.99
    noise = np.random.default_rng(0).random((128, 128))
    assert stats.orientation_coherence(noise, mask=everywhere) < 0.3
    flat = np.zeros((32, 32))
    assert stats.orientation_coherence(flat, mask=np.ones((32, 32), bool)) == 0.0


def test_orientation_coherence_defaults_to_the_hair_pixels():
    image = np.full((64, 64, 3), 255, np.uint8)
    image[:, 16:48] = np.where((np.arange(32) // 4 % 2 == 0)[None, :, None], 40, 160)
    # the stripes are vertical; the background around them is not counted
    assert stats.orientation_coherence(image) > 0.95


def strokes(angles, *, size=160, length=40, seed=0):
    """White image with dark straight strokes at the given angles, at random places."""
    from skimage.draw import line_aa

    rng = np.random.default_rng(seed)
    image = np.ones((size, size))
    for angle in angles:
        r, c = rng.uniform(length, size - length, 2)
        dr, dc = 0.5 * length * np.sin(angle), 0.5 * length * np.cos(angle)
        rr, cc, value = line_aa(int(r - dr), int(c - dc), int(r + dr), int(c + dc))
        image[rr, cc] = np.minimum(image[rr, cc], 1 - value)
    return (np.stack([image] * 3, axis=-1) * 255).astype(np.uint8)


def test_parallel_strokes_read_more_ordered_than_crossing_ones():
    rng = np.random.default_rng(8)
    combed = strokes(np.full(60, 1.2) + rng.normal(0, 0.05, 60), seed=1)
    messy = strokes(rng.uniform(0, np.pi, 60), seed=1)
    assert stats.orientation_coherence(combed) > stats.orientation_coherence(messy) + 0.2


def test_density_map_resolution_needs_a_grid_base(tmp_path):
    import pyvista as pv

    path = tmp_path / "ball.vtp"
    pv.Sphere(radius=50.0).save(path)
    groom = grow(HairParams(base=str(path), clusters=5, strands_per_cluster=4, **CHEAP))
    mesh = density_mesh(groom)  # nearest face centroid on a triangle mesh
    assert mesh.cell_data["strand_count"].sum() == 20
    assert mesh.cell_data["cell_area"].sum() == pytest.approx(groom.shape.area)
    with pytest.raises(ValueError, match="resolution applies to the plane, sphere and torus"):
        density_mesh(groom, resolution=8)
    with pytest.raises(ValueError, match="resolution must be an integer >= 3"):
        density_mesh(grow(HairParams(clusters=2, strands_per_cluster=2, **CHEAP)), resolution=2)


def test_image_errors():
    with pytest.raises(ValueError, match="image must be"):
        stats.image_coverage(np.zeros((3, 3, 2)))
    with pytest.raises(ValueError, match="background must have 3 components"):
        stats.hair_mask(np.zeros((3, 3, 3)), background=(1, 2))
    with pytest.raises(ValueError, match="mask must have shape"):
        stats.orientation_coherence(np.zeros((8, 8)), mask=np.ones((4, 4), bool))


# --- summaries -----------------------------------------------------------------------------


REQUIRED = ["n_strands", "base_area", "strands_per_area", "clark_evans", "twist_per_part_mean",
            "winding_mean", "tortuosity_mean", "curvature_mean", "cluster_coherence_mean"]


@pytest.mark.parametrize("base", BASES)
def test_summary_is_json_ready_and_consistent(base):
    groom = grow(HairParams(base=base, style="combed", clusters=9, strands_per_cluster=8, parts=5))
    summary = stats.summarize(groom)
    assert set(REQUIRED) <= set(summary)
    assert json.loads(json.dumps(summary, allow_nan=False)) == summary
    assert all(type(v) in (int, float, str) or v is None for v in summary.values())
    assert summary["n_strands"] == 72 and summary["base"] == base
    assert summary["base_area"] == groom.shape.area
    assert summary["strands_per_area"] == stats.strands_per_area(groom)
    assert summary["cluster_coherence_mean"] == pytest.approx(1.0, abs=1e-9)
    measures = stats.strand_measures(groom)
    assert summary["tortuosity_mean"] == pytest.approx(np.mean(measures["tortuosity"]))
    # the fine centreline is longer than the coarse spine polyline, and close to it
    spine_tortuosity = np.mean(stats.tortuosity(groom.spines))
    assert spine_tortuosity <= summary["tortuosity_mean"] <= 1.01 * spine_tortuosity
    assert summary["n_points"] == groom.strands.n_points == 72 * 6
    assert summary["winding_mean"] == pytest.approx(np.mean(np.abs(stats.winding(groom))))
    text = stats.format_summary(summary)
    for key in summary:
        assert key in text


def test_summary_with_one_strand_and_with_an_image():
    one = stats.summarize(grow(HairParams(clusters=1, strands_per_cluster=1, parts=3)))
    assert (one["n_strands"] == 1 and one["clark_evans"] is None
            and one["cluster_coherence_mean"] is None)
    json.dumps(one, allow_nan=False)
    image = np.full((20, 20, 3), 255, np.uint8)
    image[5:15, 5:10] = 0
    with_image = stats.summarize(grow(HairParams(clusters=2, strands_per_cluster=2, parts=3)),
                                 image=image)
    assert with_image["image_coverage"] == 0.125


def test_compare_puts_two_summaries_side_by_side():
    kwargs = dict(clusters=6, strands_per_cluster=10, parts=6, seed=9)
    messy = grow(HairParams(style="messy", **kwargs))
    combed = grow(HairParams(style="combed", **kwargs))
    table = stats.compare(messy, combed, labels=("messy", "combed"))
    lines = table.splitlines()
    assert lines[0].split() == ["statistic", "messy", "combed", "combed", "/", "messy"]
    row = next(line for line in lines if line.startswith("n_strands"))
    assert row.split() == ["n_strands", "60", "60", "1"]
    row = next(line for line in lines if line.startswith("cluster_coherence_mean"))
    assert float(row.split()[2]) == pytest.approx(1.0)
    with pytest.raises(TypeError, match="a must be a summary dict or a Groom"):
        stats.compare(3, {})


@pytest.mark.parametrize("call, error, match", [
    (lambda: stats.summarize("groom"), TypeError, "groom must be a hairvtk.Groom, got str"),
    (lambda: stats.tortuosity(np.zeros((2, 1, 3))), ValueError, "at least 2 points"),
    (lambda: stats.curvature(np.zeros((4, 2))), ValueError,
     r"curves must have shape \(\.\.\., m, 3\)"),
])
def test_more_bad_inputs(call, error, match):
    with pytest.raises(error, match=match):
        call()
