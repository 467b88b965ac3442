"""Roots bound to their surface, guides told from children, and the values a pipeline is handed."""

import numpy as np
import pytest

from hairvtk import Groom, HairParams, grow
from hairvtk.groom.attach import (
    _closest_on_triangles,
    locate_uv,
    mesh_through_roots,
    points_at_uv,
    project_roots,
    triangles,
)
from hairvtk.groom.shapes import Shape, sphere_shape, torus_shape
from hairvtk.io.pipeline import ROOT_TOLERANCE, groom_attributes, groom_size, unreal_guides

#: What the issue asks: a root's (u, v) on the base mesh is the root, within this of the size.
WITHIN = 1e-5


def root_error(values, roots):
    """The largest distance, over the roots, between a root and the base mesh's point at its uv."""
    base = values["base"]
    faces = base["face_indices"].reshape(-1, 3)
    at = points_at_uv(base["points"], base["uv"], faces, values["groom_root_uv"].values, near=roots)
    return float(np.max(np.linalg.norm(at - roots, axis=1)))


@pytest.mark.parametrize("base", ["plane", "sphere", "torus"])
def test_a_grown_groom_s_roots_are_on_its_base_mesh_at_their_uv(base):
    groom = grow(base=base, clusters=16, strands_per_cluster=20, tessellate=False)
    values = groom_attributes(groom)
    size = groom_size(groom)
    roots = np.asarray(values["points"][np.concatenate([[0], np.cumsum(values["counts"])[:-1]])],
                       float)
    np.testing.assert_allclose(roots, groom.roots, atol=1e-5 * size)  # the curves start there
    np.testing.assert_array_equal(values["groom_root_uv"].values, groom.root_uv.astype(np.float32))
    assert root_error(values, roots) <= WITHIN * size
    # the tessellation alone misses the roots of a curved base (what the new vertices fix)
    plain = points_at_uv(groom.shape.points, groom.shape.uv, triangles(groom.shape),
                         groom.root_uv, near=groom.roots)
    missed = np.linalg.norm(plain - groom.roots, axis=1).max() / size
    if base == "plane":
        assert missed < 1e-12 and values["base"]["inserted"] == 0
    else:
        assert missed > 1e-3 and values["base"]["inserted"] == groom.n_strands


def test_the_sphere_projection_inverts_the_sampling_exactly():
    groom = grow(base="sphere", clusters=30, strands_per_cluster=30, tessellate=False)
    uv, normals, nearest = project_roots(groom.shape, groom.roots)
    np.testing.assert_allclose(nearest, groom.roots, atol=1e-10)
    wrapped = (uv - groom.root_uv + 0.5) % 1.0 - 0.5  # v = 0 and 1 are one meridian
    assert np.abs(wrapped).max() < 1e-9
    np.testing.assert_allclose(np.einsum("ij,ij->i", normals, groom.roots / 100.0), 1.0, atol=1e-9)
    # off the surface: the radial foot, on both sides
    lifted = groom.roots * 1.3
    _, _, foot = project_roots(groom.shape, lifted)
    np.testing.assert_allclose(foot, groom.roots, atol=1e-9)


def test_the_torus_projection_from_off_the_tube():
    shape = torus_shape(10.0, 3.0)
    rng = np.random.default_rng(4)
    u, v = rng.random(400), rng.random(400)
    on, normals = shape.surface.sample(u, v)
    _, _, foot = project_roots(shape, on + 0.5 * normals)
    np.testing.assert_allclose(foot, on, atol=1e-9)


def test_the_mesh_projection_is_the_nearest_point_of_every_triangle():
    ball = sphere_shape(10.0, resolution=(9, 13))
    mesh = Shape("mesh", ball.points, ball.normals, ball.uv, triangles(ball), 1.0, None, 10.0)
    points = np.random.default_rng(1).normal(size=(300, 3)) * 8
    _, _, nearest = project_roots(mesh, points)
    corners = ball.points[triangles(ball)]
    brute = np.min([np.linalg.norm(_closest_on_triangles(points, np.repeat(corners[j:j + 1],
                                                                           len(points), 0))[0]
                                   - points, axis=1) for j in range(len(corners))], axis=0)
    np.testing.assert_allclose(np.linalg.norm(nearest - points, axis=1), brute, atol=1e-12)


def test_a_loaded_file_on_a_fitted_sphere_gets_projected_uv_and_a_mesh_through_its_roots():
    rng = np.random.default_rng(3)
    d = rng.normal(size=(300, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    roots = 50.0 * d * (1 + 0.01 * rng.normal(size=(300, 1)))  # a scan: off the sphere a little
    tips = roots + 8 * d
    points = np.stack([roots, (roots + tips) / 2, tips], axis=1).reshape(-1, 3)
    groom = Groom.from_curves(points, np.full(300, 3), radius=0.2, base="sphere")
    uv, _, nearest = project_roots(groom.shape, roots)
    np.testing.assert_array_equal(groom.root_uv, uv)
    # the uv is the base's nearest point to the root, not a tessellation vertex's
    center = groom.shape.origin
    radius = float(groom.shape.size)
    np.testing.assert_allclose(nearest, center + radius * (roots - center)
                               / np.linalg.norm(roots - center, axis=1, keepdims=True), atol=1e-8)
    values = groom_attributes(groom)
    assert values["base"]["inserted"] == 300 and values["base"]["missed"] == 0
    assert root_error(values, roots) <= WITHIN * groom_size(groom)


def test_a_loaded_file_on_a_given_mesh_file(tmp_path):
    import pyvista as pv

    x, y = np.meshgrid(np.linspace(-10, 10, 15), np.linspace(-10, 10, 15))
    surface = pv.StructuredGrid(x, y, 0.05 * (x**2 - y**2)).extract_surface(
        algorithm="dataset_surface")
    surface.active_texture_coordinates = np.column_stack([(surface.points[:, 0] + 10) / 20,
                                                          (surface.points[:, 1] + 10) / 20])
    surface.save(tmp_path / "saddle.vtp")
    rng = np.random.default_rng(5)
    xy = rng.uniform(-9, 9, size=(200, 2))
    roots = np.column_stack([xy, 0.05 * (xy[:, 0] ** 2 - xy[:, 1] ** 2) + 0.05])
    points = np.stack([roots, roots + [0, 0, 2], roots + [0, 0, 4]], axis=1).reshape(-1, 3)
    from hairvtk.mesh.bases import mesh_shape  # a mesh file is read above the groom layer

    groom = Groom.from_curves(points, np.full(200, 3), base=mesh_shape(tmp_path / "saddle.vtp"))
    uv, _, nearest = project_roots(groom.shape, roots)
    np.testing.assert_array_equal(groom.root_uv, uv)
    assert np.linalg.norm(nearest - roots, axis=1).max() < 0.2  # on the saddle, by the root
    values = groom_attributes(groom)
    assert values["base"]["inserted"] == 200
    assert root_error(values, roots) <= WITHIN * groom_size(groom)


def test_roots_that_share_a_uv_make_one_vertex_and_a_mesh_holds_them_all():
    ball = sphere_shape(10.0, resolution=(7, 7))
    uv = np.array([[0.3, 0.4], [0.3, 0.4], [0.8, 0.9]])
    roots, _ = ball.surface.sample(1 - uv[:, 1], uv[:, 0])
    mesh = mesh_through_roots(ball, roots, uv, tolerance=1e-9)
    assert mesh["inserted"] == 2 and len(mesh["points"]) == len(ball.points) + 2
    a = mesh["uv"][mesh["faces"]]
    area = 0.5 * np.abs((a[:, 1, 0] - a[:, 0, 0]) * (a[:, 2, 1] - a[:, 0, 1])
                        - (a[:, 2, 0] - a[:, 0, 0]) * (a[:, 1, 1] - a[:, 0, 1]))
    assert area.sum() == pytest.approx(1.0)  # the split triangles still tile the uv square


def test_locate_uv_says_where_no_triangle_holds_a_query():
    triangle, weights = locate_uv([[0, 0], [1, 0], [0, 1]], [[0, 1, 2]], [[0.2, 0.2], [0.9, 0.9]])
    assert triangle.tolist() == [0, -1]
    np.testing.assert_allclose(weights.sum(axis=1), 1.0)


def test_interpolate_tells_guides_from_children_and_children_know_their_guides():
    stack = [{"type": "interpolate", "count": 300, "keep_guides": True, "neighbors": 4}]
    groom = grow(HairParams(clusters=9, strands_per_cluster=4, modifiers=stack), tessellate=False)
    data = groom.strands.curve_data
    guide, closest, weights = data["guide"], data["closest_guides"], data["guide_weights"]
    assert guide.dtype == np.int8 and closest.dtype == np.int32 and weights.dtype == np.float32
    assert guide[:36].tolist() == [1] * 36 and guide[36:].tolist() == [0] * 300
    assert np.all(closest[:36] == -1) and np.all(weights[:36] == 0)
    assert np.all(guide[closest[36:]] == 1)  # every child names guides of the groom
    np.testing.assert_allclose(weights[36:].sum(axis=1), 1.0, rtol=1e-6)
    # the nearest guide by root is among them, with the largest weight
    roots = groom.roots
    nearest = np.argmin(np.linalg.norm(roots[36:, None] - roots[None, :36], axis=2), axis=1)
    assert np.all(closest[36:, 0] == nearest)
    # without the guides kept: children only, naming none
    stack[0]["keep_guides"] = False
    children = grow(HairParams(clusters=9, strands_per_cluster=4, modifiers=stack),
                    tessellate=False).strands.curve_data
    assert children["guide"].tolist() == [0] * 300 and "closest_guides" not in children


def test_a_group_smaller_than_the_neighbours_names_minus_one():
    stack = [{"type": "interpolate", "count": 100, "keep_guides": True, "neighbors": 6,
              "guide_group": "cluster_id"}]
    groom = grow(HairParams(clusters=4, strands_per_cluster=3, modifiers=stack), tessellate=False)
    data = groom.strands.curve_data
    children = slice(12, None)
    assert np.all(data["closest_guides"][children, 3:] == -1)
    assert np.all(data["guide_weights"][children, 3:] == 0)
    ids = data["cluster_id"]
    named = data["closest_guides"][children, :3]
    assert np.all(ids[named] == ids[children, None])


def test_the_pipeline_s_guides_for_unreal():
    stack = [{"type": "interpolate", "count": 200, "keep_guides": True, "neighbors": 5}]
    groom = grow(HairParams(clusters=9, strands_per_cluster=3, modifiers=stack), tessellate=False)
    values = groom_attributes(groom)
    ids, weights = values["groom_closest_guides"].values, values["groom_guide_weights"].values
    group = values["groom_group_id"].values
    assert ids.shape == (227, 3) and weights.shape == (227, 3)
    np.testing.assert_allclose(weights.sum(axis=1), 1.0, rtol=1e-6)
    assert np.all(group[ids] == group[:, None])  # Unreal looks guides up in the child's group
    np.testing.assert_array_equal(ids[:27, 0], np.arange(27))  # a guide follows itself
    guides = values["guides"]
    assert guides["groom_guide"].values.tolist() == [1] * 27
    assert values["groom_guide"].values.tolist() == [0] * 227  # every strand is rendered
    np.testing.assert_array_equal(guides["groom_id"].values, np.arange(27))
    first = np.concatenate([[0], np.cumsum(values["counts"])[:27]])
    np.testing.assert_array_equal(guides["points"].reshape(27, -1, 3),
                                  values["points"][:first[-1]].reshape(27, -1, 3))
    assert values["guide"].values[:27].tolist() == [1] * 27


def test_unreal_guides_keep_the_heaviest_three():
    closest = [[1, 2, 3, 4]] + [[-1] * 4] * 4
    weights = [[0.1, 0.4, 0.2, 0.3]] + [[0] * 4] * 4
    ids, weights = unreal_guides(closest, weights, [0] * 5, [0, 1, 1, 1, 1])
    assert ids[0].tolist() == [2, 4, 3]
    np.testing.assert_allclose(weights[0], [4 / 9, 3 / 9, 2 / 9], rtol=1e-6)


def test_widths_are_the_diameter_and_a_loaded_colour_goes_per_vertex():
    points = [[0, 0, 0], [0, 1, 0], [0, 2, 0], [1, 0, 0], [1, 1, 0], [1, 2, 0.5]]
    groom = Groom.from_curves(points, [3, 3], radius=[0.1, 0.2], color=[(1, 0, 0), (0, 0, 1)])
    values = groom_attributes(groom)
    assert values["widths"].interpolation == "vertex"
    np.testing.assert_allclose(values["widths"].values, [0.2] * 3 + [0.4] * 3, rtol=1e-6)
    assert values["groom_color"].interpolation == "vertex"
    np.testing.assert_array_equal(values["groom_color"].values[:, 2], [0, 0, 0, 1, 1, 1])
    assert values["base"] is None and "groom_root_uv" not in values


def test_root_tolerance_is_well_below_what_is_asked():
    assert ROOT_TOLERANCE <= WITHIN / 10
