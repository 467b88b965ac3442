"""NURBS surfaces: facts, agreement with geomdl, both evaluate_surfaces paths, normals."""

from unittest import mock

import numpy as np
import pytest
from geomdl import NURBS
from hypothesis import given, settings
from hypothesis import strategies as st
from test_nurbs_basis import knot_vectors, parameters

from hairvtk.groom.shapes import place, sphere_shape, sphere_surface, torus_shape, torus_surface
from hairvtk.nurbs import (
    GridEvaluator,
    NurbsCurve,
    NurbsSurface,
    basis_matrix,
    circle,
    clamped_uniform_knots,
    evaluate_surfaces,
    find_spans,
)
from hairvtk.nurbs.batch import CHUNK

SETTINGS = settings(max_examples=25, deadline=None)


def random_surface(knots_u, degree_u, knots_v, degree_v, *, seed=0, weights="random"):
    n_u, n_v = knots_u.size - degree_u - 1, knots_v.size - degree_v - 1
    rng = np.random.default_rng(seed)
    points = rng.uniform(-2.0, 2.0, size=(n_u, n_v, 3))
    if weights == "random":
        w = rng.uniform(0.3, 3.0, size=(n_u, n_v))
    else:  # separable, as strands, spheres and tori have
        w = np.outer(rng.uniform(0.3, 3.0, n_u), rng.uniform(0.3, 3.0, n_v))
    return NurbsSurface(points, w, knots_u, knots_v, degree_u, degree_v)


def geomdl_surface(surface):
    """The same surface in geomdl (control points with v running fastest, knots as given)."""
    reference = NURBS.Surface(normalize_kv=False)
    reference.degree_u, reference.degree_v = surface.degree_u, surface.degree_v
    n_u, n_v = surface.weights.shape
    reference.ctrlpts_size_u, reference.ctrlpts_size_v = n_u, n_v
    w = surface.weights[..., None]
    reference.ctrlptsw = np.concatenate([surface.control_points * w, w], -1).reshape(-1, 4).tolist()
    reference.knotvector_u = surface.knots_u.tolist()
    reference.knotvector_v = surface.knots_v.tolist()
    return reference


def geomdl_grid(reference, u, v):
    """Points, S_u and S_v on the grid u x v, each (len(u), len(v), 3)."""
    table = [[reference.derivatives(float(a), float(b), order=1) for b in v] for a in u]
    pick = lambda du, dv: np.array([[d[du][dv] for d in row] for row in table])  # noqa: E731
    return pick(0, 0), pick(1, 0), pick(0, 1)


# Non-uniform knots on [-1, 3] in u and [0.5, 2] in v; a double interior knot in degree 3.
KNOTS = {
    2: (np.array([-1, -1, -1, -0.3, 0.4, 1.9, 3, 3, 3.0]),
        np.array([0.5, 0.5, 0.5, 0.8, 1.1, 1.15, 2, 2, 2])),
    3: (np.array([-1, -1, -1, -1, 0.2, 0.2, 1.4, 3, 3, 3, 3.0]),
        np.array([0.5, 0.5, 0.5, 0.5, 0.9, 1.6, 2, 2, 2, 2])),
}


def grid_parameters(knots, degree, n_random, seed):
    start, end = knots[degree], knots[-degree - 1]
    rng = np.random.default_rng(seed)
    return np.concatenate([np.unique(knots), np.sort(rng.uniform(start, end, n_random)), [end]])


@pytest.mark.parametrize("degree_u, degree_v", [(2, 2), (3, 2), (2, 3), (3, 3)])
def test_points_and_derivatives_match_geomdl(degree_u, degree_v):
    knots_u, knots_v = KNOTS[degree_u][0], KNOTS[degree_v][1]
    surface = random_surface(knots_u, degree_u, knots_v, degree_v, seed=degree_u * 10 + degree_v)
    assert np.ptp(surface.weights) > 1.0
    u = grid_parameters(knots_u, degree_u, 6, seed=1)
    v = grid_parameters(knots_v, degree_v, 6, seed=2)
    points, s_u, s_v = geomdl_grid(geomdl_surface(surface), u, v)
    np.testing.assert_allclose(surface.evaluate(u, v), points, rtol=0, atol=1e-10)
    ours_u, ours_v = surface.derivatives(u, v)
    scale = max(np.abs(s_u).max(), np.abs(s_v).max())
    np.testing.assert_allclose(ours_u, s_u, rtol=0, atol=1e-10 * scale)
    np.testing.assert_allclose(ours_v, s_v, rtol=0, atol=1e-10 * scale)
    # Scattered pairs give the same values as the grid.
    a, b = np.meshgrid(u, v, indexing="ij")
    pairs, normals = surface.sample(a.ravel(), b.ravel())
    np.testing.assert_allclose(pairs, points.reshape(-1, 3), rtol=0, atol=1e-10)
    np.testing.assert_allclose(normals, surface.normals(u, v).reshape(-1, 3), rtol=0, atol=1e-12)
    pair_u, pair_v = surface.derivatives_at(a.ravel(), b.ravel())
    np.testing.assert_allclose(pair_u, s_u.reshape(-1, 3), rtol=0, atol=1e-10 * scale)
    np.testing.assert_allclose(pair_v, s_v.reshape(-1, 3), rtol=0, atol=1e-10 * scale)


# -- facts ----------------------------------------------------------------------------


@SETTINGS
@given(knot_vectors(clamped=True), knot_vectors(clamped=True))
def test_clamped_surface_interpolates_corners_and_boundary_curves(case_u, case_v):
    (knots_u, p, _), (knots_v, q, _) = case_u, case_v
    surface = random_surface(knots_u, p, knots_v, q, seed=3)
    (u0, u1), (v0, v1) = surface.domain_u, surface.domain_v
    corners = surface.evaluate([u0, u1], [v0, v1])
    np.testing.assert_allclose(corners, surface.control_points[[0, -1]][:, [0, -1]],
                               rtol=0, atol=1e-12)
    # The boundary u = u0 is the NURBS curve of the first row of the net.
    v = parameters(knots_v, q, n_random=10)
    row = NurbsCurve(surface.control_points[0], surface.weights[0], knots_v, q)
    np.testing.assert_allclose(surface.evaluate([u0], v)[0], row.evaluate(v), rtol=0, atol=1e-12)


@SETTINGS
@given(knot_vectors(), knot_vectors(), st.integers(0, 3))
def test_affine_invariance(case_u, case_v, which):
    (knots_u, p, _), (knots_v, q, _) = case_u, case_v
    surface = random_surface(knots_u, p, knots_v, q, seed=4)
    rng = np.random.default_rng(which)
    matrix, shift = rng.normal(size=(3, 3)), rng.normal(size=3)
    moved = NurbsSurface(surface.control_points @ matrix.T + shift, surface.weights,
                         knots_u, knots_v, p, q)
    u, v = parameters(knots_u, p, n_random=8), parameters(knots_v, q, n_random=8)
    np.testing.assert_allclose(moved.evaluate(u, v), surface.evaluate(u, v) @ matrix.T + shift,
                               rtol=0, atol=1e-11)


@SETTINGS
@given(knot_vectors(), knot_vectors())
def test_strong_convex_hull_per_patch(case_u, case_v):
    """For positive weights S(u, v) lies in the hull (here: the box) of its local net."""
    (knots_u, p, _), (knots_v, q, _) = case_u, case_v
    surface = random_surface(knots_u, p, knots_v, q, seed=5)
    u, v = parameters(knots_u, p, n_random=15), parameters(knots_v, q, n_random=15)
    points = surface.evaluate(u, v)
    rows = find_spans(knots_u, p, u)[:, None] - p + np.arange(p + 1)  # (len(u), p + 1)
    cols = find_spans(knots_v, q, v)[:, None] - q + np.arange(q + 1)
    local = surface.control_points[rows[:, None, :, None], cols[None, :, None, :]]
    assert np.all(points >= local.min(axis=(2, 3)) - 1e-12)
    assert np.all(points <= local.max(axis=(2, 3)) + 1e-12)


@SETTINGS
@given(knot_vectors(), knot_vectors(), st.floats(0.01, 100.0))
def test_scaling_all_weights_changes_nothing(case_u, case_v, factor):
    (knots_u, p, _), (knots_v, q, _) = case_u, case_v
    surface = random_surface(knots_u, p, knots_v, q, seed=6)
    scaled = NurbsSurface(surface.control_points, factor * surface.weights, knots_u, knots_v, p, q)
    u, v = parameters(knots_u, p, n_random=8), parameters(knots_v, q, n_random=8)
    np.testing.assert_allclose(scaled.evaluate(u, v), surface.evaluate(u, v), rtol=0, atol=1e-12)


@SETTINGS
@given(knot_vectors(), knot_vectors())
def test_normals_are_unit_and_follow_su_cross_sv(case_u, case_v):
    (knots_u, p, _), (knots_v, q, _) = case_u, case_v
    surface = random_surface(knots_u, p, knots_v, q, seed=7)
    u, v = parameters(knots_u, p, n_random=8), parameters(knots_v, q, n_random=8)
    normals = surface.normals(u, v)
    s_u, s_v = surface.derivatives(u, v)
    cross = np.cross(s_u, s_v)
    size = np.linalg.norm(cross, axis=-1)
    regular = size > 1e-6 * np.linalg.norm(s_u, axis=-1) * np.linalg.norm(s_v, axis=-1)
    np.testing.assert_allclose(np.linalg.norm(normals, axis=-1)[regular], 1.0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(normals[regular], (cross / size[..., None])[regular],
                               rtol=0, atol=1e-9)
    np.testing.assert_allclose(surface.area_elements(u, v), size, rtol=1e-12, atol=1e-14)


# -- evaluate_surfaces: the many-surface paths agree with NurbsSurface ------------------

N_SURFACES = CHUNK + 3  # a full block and a short one


def many_surfaces(weights_kind, seed):
    knots_u, knots_v = KNOTS[2][0], KNOTS[3][1]
    n_u, n_v = knots_u.size - 3, knots_v.size - 4
    rng = np.random.default_rng(seed)
    nets = rng.uniform(-2.0, 2.0, size=(N_SURFACES, n_u, n_v, 3))
    if weights_kind == "per-surface":
        weights = rng.uniform(0.3, 3.0, size=(N_SURFACES, n_u, n_v))
    elif weights_kind == "shared-separable":
        weights = np.outer(rng.uniform(0.3, 3.0, n_u), rng.uniform(0.3, 3.0, n_v))
    else:  # shared, not a product: the homogeneous path with one weight net
        weights = rng.uniform(0.3, 3.0, size=(n_u, n_v))
    u = grid_parameters(knots_u, 2, 5, seed=1)
    v = grid_parameters(knots_v, 3, 5, seed=2)
    each = weights if weights.ndim == 3 else np.broadcast_to(weights, nets.shape[:3])
    surfaces = [NurbsSurface(c, w, knots_u, knots_v, 2, 3) for c, w in zip(nets, each)]
    points = np.stack([s.evaluate(u, v) for s in surfaces])
    normals = np.stack([s.normals(u, v) for s in surfaces])
    return (nets, weights, knots_u, knots_v, 2, 3, u, v), points, normals


@pytest.mark.parametrize("weights_kind", ["per-surface", "shared-separable", "shared-general"])
def test_evaluate_surfaces_matches_nurbs_surface(weights_kind):
    args, points, normals = many_surfaces(weights_kind, seed=12)
    separable = weights_kind == "shared-separable"
    # The separable weights must take the fast path (the homogeneous one must not run).
    guard = (mock.patch.object(GridEvaluator, "_evaluate_homogeneous",
                               side_effect=AssertionError("homogeneous path taken"))
             if separable else mock.patch.object(GridEvaluator, "_evaluate_separable",
                                                 side_effect=AssertionError("fast path taken")))
    with guard:
        ours, ours_normals = evaluate_surfaces(*args, normals=True)
        only_points = evaluate_surfaces(*args)
    assert ours.dtype == np.float64 and ours.shape == points.shape
    np.testing.assert_allclose(ours, points, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(only_points, ours)
    np.testing.assert_allclose(ours_normals, normals, rtol=0, atol=1e-12)


@pytest.mark.parametrize("weights_kind", ["per-surface", "shared-separable"])
def test_evaluate_surfaces_float32_out(weights_kind):
    args, points, normals = many_surfaces(weights_kind, seed=13)
    out = np.empty(points.shape, dtype=np.float32)
    result, result_normals = evaluate_surfaces(*args, out=out, normals=True)
    assert result is out and result_normals.dtype == np.float32
    np.testing.assert_allclose(out, points, rtol=0, atol=1e-5 * np.abs(points).max())
    np.testing.assert_allclose(result_normals, normals, rtol=0, atol=1e-4)
    same = evaluate_surfaces(*args, dtype=np.float32)
    assert same.dtype == np.float32
    np.testing.assert_allclose(same, out, rtol=0, atol=1e-6 * np.abs(points).max())


@pytest.mark.parametrize("order", ["F", "sliced"])
def test_evaluate_surfaces_into_a_non_contiguous_out(order):
    args, points, _ = many_surfaces("shared-separable", seed=14)
    if order == "F":
        out = np.zeros(points.shape, order="F")
    else:
        out = np.zeros((*points.shape[:3], 6))[..., ::2]
    evaluate_surfaces(*args, out=out)
    np.testing.assert_allclose(out, points, rtol=0, atol=1e-12)


def test_grid_evaluator_reads_ring_major_nets_as_strands_do():
    """strands.py passes an (n_u, n, n_v, 3) buffer transposed to (n, n_u, n_v, 3)."""
    rng = np.random.default_rng(15)
    n, n_u = CHUNK + 5, 6  # a short last block, read through the ring-major view
    knots_u = clamped_uniform_knots(n_u, 2)
    u = np.linspace(0.0, 1.0, 20)
    v = np.linspace(0.0, 1.0, 20)
    grid = GridEvaluator(knots_u, circle().knots, 2, 2, u, v, n_u=n_u, n_v=9)
    np.testing.assert_array_equal(grid.basis_u, basis_matrix(knots_u, 2, u))
    assert grid.shape == (20, 20)
    by_ring = rng.normal(size=(n_u, n, 9, 3))
    weights = np.tile(circle().weights, (n_u, 1))
    out = np.empty((n, 20, 20, 3), dtype=np.float32)
    normals_out = np.empty_like(out)
    grid.evaluate(by_ring.transpose(1, 0, 2, 3), weights, out=out, normals_out=normals_out)
    for k in (0, CHUNK - 1, CHUNK, n - 1):
        surface = NurbsSurface(by_ring[:, k], weights, knots_u, circle().knots, 2, 2)
        np.testing.assert_allclose(out[k], surface.evaluate(u, v), rtol=0, atol=1e-5)
        np.testing.assert_allclose(normals_out[k], surface.normals(u, v), rtol=0, atol=1e-3)


# -- exact shapes: sphere and torus ------------------------------------------------------

# Indices 0 and 6 are the poles; 1 and 5 are 1e-9 away from them.
SPHERE_U = np.concatenate([[0.0, 1e-9, 0.25, 0.5, 0.75, 1.0 - 1e-9, 1.0], np.linspace(0, 1, 13)])
SPHERE_V = np.linspace(0.0, 1.0, 17)


def rotation(seed):
    q, _ = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    return q if np.linalg.det(q) > 0 else -q


def test_sphere_normals_are_radial_with_exact_poles():
    sphere = sphere_surface(1.7)
    points = sphere.evaluate(SPHERE_U, SPHERE_V)
    np.testing.assert_allclose(np.linalg.norm(points, axis=-1), 1.7, rtol=1e-12)
    normals = sphere.normals(SPHERE_U, SPHERE_V)
    np.testing.assert_allclose(normals[0], np.broadcast_to([0, 0, 1], normals[0].shape),
                               rtol=0, atol=1e-12)
    np.testing.assert_allclose(normals[6], np.broadcast_to([0, 0, -1], normals[0].shape),
                               rtol=0, atol=1e-12)
    np.testing.assert_allclose(normals, points / 1.7, rtol=0, atol=1e-7)  # 1e-9 off a pole
    np.testing.assert_allclose(normals[2:5], points[2:5] / 1.7, rtol=0, atol=1e-12)


@pytest.mark.parametrize("dtype, atol", [(np.float64, 1e-12), (np.float32, 1e-6)])
@pytest.mark.parametrize("weights_kind", ["shared", "per-surface"])
def test_sphere_poles_through_evaluate_surfaces(dtype, atol, weights_kind):
    """Poles of moved, turned spheres: the derivative vanishes only up to rounding."""
    sphere = sphere_surface(1.5)
    turns = [np.eye(3), rotation(1), rotation(2)]
    shifts = [np.zeros(3), np.array([0.3, -0.7, 2.1]), np.array([-4.0, 1.0, 0.5])]
    nets = np.stack([sphere.control_points @ r.T + s for r, s in zip(turns, shifts)])
    weights = sphere.weights if weights_kind == "shared" else np.stack([sphere.weights] * 3)
    u = np.array([0.0, 0.3, 1.0])
    points, normals = evaluate_surfaces(nets, weights, sphere.knots_u, sphere.knots_v, 2, 2,
                                        u, SPHERE_V, normals=True, dtype=dtype)
    for k, (r, s) in enumerate(zip(turns, shifts)):
        axis = r[:, 2]  # the turned z axis
        np.testing.assert_allclose(normals[k, 0], np.broadcast_to(axis, (17, 3)), rtol=0, atol=atol)
        np.testing.assert_allclose(normals[k, 2], np.broadcast_to(-axis, (17, 3)),
                                   rtol=0, atol=atol)
        radial = (points[k].astype(float) - s) / 1.5
        np.testing.assert_allclose(normals[k], radial, rtol=0, atol=10 * atol)


def test_sphere_area_is_four_pi_r_squared():
    sphere = sphere_surface(2.0)
    nodes, weights = np.polynomial.legendre.leggauss(24)

    def rule(breaks):  # Gauss-Legendre on every knot span
        lo, hi = breaks[:-1, None], breaks[1:, None]
        points = (0.5 * (hi - lo) * nodes + 0.5 * (hi + lo)).ravel()
        return points, (0.5 * (hi - lo) * weights).ravel()

    u, wu = rule(np.unique(sphere.knots_u))
    v, wv = rule(np.unique(sphere.knots_v))
    area = wu @ sphere.area_elements(u, v) @ wv
    assert area == pytest.approx(4 * np.pi * 2.0**2, rel=1e-10)


def test_torus_normals_point_outward():
    torus = torus_surface(3.0, 1.0)
    u = np.linspace(0.0, 1.0, 23)
    v = np.linspace(0.0, 1.0, 19)
    points = torus.evaluate(u, v)
    rho = np.hypot(points[..., 0], points[..., 1])
    np.testing.assert_allclose(np.hypot(rho - 3.0, points[..., 2]), 1.0, rtol=1e-12)
    core = points.copy()
    core[..., :2] *= (3.0 / rho)[..., None]
    core[..., 2] = 0.0
    outward = points - core  # unit vectors from the tube's core circle
    np.testing.assert_allclose(torus.normals(u, v), outward, rtol=0, atol=1e-12)
    _, normals = evaluate_surfaces(torus.control_points[None], torus.weights, torus.knots_u,
                                   torus.knots_v, 2, 2, u, v, normals=True)
    np.testing.assert_allclose(normals[0], outward, rtol=0, atol=1e-12)


@settings(max_examples=20, deadline=None)
@given(knot_vectors(max_degree=3), knot_vectors(max_degree=3), st.booleans())
def test_evaluate_surfaces_on_random_knots_matches_nurbs_surface(case_u, case_v, separable):
    (knots_u, p, n_u), (knots_v, q, n_v) = case_u, case_v
    rng = np.random.default_rng(16)
    nets = rng.uniform(-2.0, 2.0, size=(3, n_u, n_v, 3))
    weights = (np.outer(rng.uniform(0.3, 3.0, n_u), rng.uniform(0.3, 3.0, n_v)) if separable
               else rng.uniform(0.3, 3.0, size=(3, n_u, n_v)))
    u, v = parameters(knots_u, p, n_random=6), parameters(knots_v, q, n_random=6)
    points, normals = evaluate_surfaces(nets, weights, knots_u, knots_v, p, q, u, v, normals=True)
    each = weights if weights.ndim == 3 else [weights] * 3
    for k, (net, w) in enumerate(zip(nets, each)):
        surface = NurbsSurface(net, w, knots_u, knots_v, p, q)
        np.testing.assert_allclose(points[k], surface.evaluate(u, v), rtol=0, atol=1e-12)
        expected = surface.normals(u, v)
        # Where the surface is nearly degenerate the normal is ill-conditioned: compare
        # where |S_u x S_v| is well above rounding.
        s_u, s_v = surface.derivatives(u, v)
        size = np.linalg.norm(np.cross(s_u, s_v), axis=-1)
        regular = size > 1e-6 * (np.linalg.norm(s_u, axis=-1) * np.linalg.norm(s_v, axis=-1))
        np.testing.assert_allclose(normals[k][regular], expected[regular], rtol=0, atol=1e-8)


def test_tiny_surface_among_big_ones_gets_exact_float32_normals():
    """The fast path's degenerate test is relative to its block: a tiny strand next to big
    ones is flagged and recomputed exactly, so its normals are still right."""
    args, points, normals = many_surfaces("shared-separable", seed=17)
    nets = args[0].copy()
    nets[5] *= 1e-4  # a strand ten thousand times smaller
    surface = NurbsSurface(nets[5], args[1], *args[2:6])
    _, ours = evaluate_surfaces(nets, *args[1:], normals=True, dtype=np.float32)
    np.testing.assert_allclose(ours[5], surface.normals(*args[6:]), rtol=0, atol=1e-5)
    np.testing.assert_allclose(ours[6], normals[6], rtol=0, atol=1e-4)


@pytest.mark.parametrize("make", [lambda: sphere_shape(250.0), lambda: torus_shape(100.0, 40.0)])
@pytest.mark.parametrize("moved", [False, True])
def test_revolved_surface_agrees_with_its_net_at_scattered_points(make, moved):
    """The factored sums (profile times circle) give the tensor product's S, S_u, S_v, normals."""
    from hairvtk.nurbs.revolution import RevolvedSurface

    shape = make()
    if moved:  # a turned and moved base stays a RevolvedSurface
        shape = place(shape, [[0.0, 0, 1], [1, 0, 0], [0, 1, 0]], [5.0, -3.0, 2.0])
    surface = shape.surface
    assert isinstance(surface, RevolvedSurface)
    net = NurbsSurface(surface.control_points, surface.weights, surface.knots_u, surface.knots_v,
                       2, 2)
    rng = np.random.default_rng(4)
    u, v = rng.random(500), rng.random(500)
    u[:6], v[:6] = [0, 1, 0.5, 0.25, 0, 1], [0, 1, 0.25, 0.5, 0.75, 0]  # ends, knots and poles
    scale = np.abs(surface.control_points).max()
    np.testing.assert_allclose(surface.points_at(u, v), net.points_at(u, v), rtol=0,
                               atol=1e-13 * scale)
    for mine, theirs in zip(surface.derivatives_at(u, v), net.derivatives_at(u, v)):
        np.testing.assert_allclose(mine, theirs, rtol=0, atol=1e-12 * scale)
    points, normals = surface.sample(u, v)
    ref_points, ref_normals = net.sample(u, v)
    np.testing.assert_allclose(points, ref_points, rtol=0, atol=1e-13 * scale)
    np.testing.assert_allclose(normals, ref_normals, rtol=0, atol=1e-11)
