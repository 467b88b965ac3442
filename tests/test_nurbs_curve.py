"""NURBS curves: mathematical facts, the rational circle, and agreement with geomdl."""

import numpy as np
import pytest
from geomdl import NURBS
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import BSpline
from test_nurbs_basis import knot_vectors, parameters

from hairvtk.nurbs import NurbsCurve, circle, find_spans
from hairvtk.nurbs.knots import domain

SETTINGS = settings(max_examples=40, deadline=None)


def random_curve(knots, degree, n_control, *, seed=0, dim=3):
    rng = np.random.default_rng(seed)
    points = rng.uniform(-2.0, 2.0, size=(n_control, dim))
    weights = rng.uniform(0.3, 3.0, size=n_control)
    return NurbsCurve(points, weights, knots, degree)


def geomdl_curve(curve):
    """The same curve in geomdl, knots kept as they are (no rescaling to [0, 1])."""
    reference = NURBS.Curve(normalize_kv=False)
    reference.degree = curve.degree
    weighted = np.hstack([curve.control_points * curve.weights[:, None], curve.weights[:, None]])
    reference.ctrlptsw = weighted.tolist()
    reference.knotvector = curve.knots.tolist()
    return reference


def geomdl_points_and_derivatives(reference, t):
    pairs = [reference.derivatives(float(x), order=1) for x in t]
    return np.array([p for p, _ in pairs]), np.array([d for _, d in pairs])


# Non-uniform knots on [-1, 3]; the degree 3 vector has a double interior knot.
GEOMDL_CASES = {
    "degree2": (2, [-1, -1, -1, -0.4, 0.1, 1.7, 2.2, 3, 3, 3]),
    "degree3": (3, [-1, -1, -1, -1, -0.2, 0.9, 0.9, 2.5, 3, 3, 3, 3]),
    "degree3-unit": (3, [0, 0, 0, 0, 0.15, 0.6, 1, 1, 1, 1]),
}


@pytest.mark.parametrize("case", sorted(GEOMDL_CASES))
def test_points_and_derivatives_match_geomdl(case):
    degree, knots = GEOMDL_CASES[case]
    knots = np.array(knots, dtype=float)
    n_control = knots.size - degree - 1
    curve = random_curve(knots, degree, n_control, seed=3)
    assert np.ptp(curve.weights) > 1.0  # unequal weights
    start, end = curve.domain
    rng = np.random.default_rng(5)
    t = np.concatenate([np.unique(knots), rng.uniform(start, end, 25), [end]])
    points, derivatives = geomdl_points_and_derivatives(geomdl_curve(curve), t)
    np.testing.assert_allclose(curve.evaluate(t), points, rtol=0, atol=1e-10)
    scale = np.abs(derivatives).max()
    np.testing.assert_allclose(curve.derivative(t), derivatives, rtol=0, atol=1e-10 * scale)


@settings(max_examples=15, deadline=None)
@given(knot_vectors(clamped=True, max_degree=3))
def test_random_clamped_curves_match_geomdl(case):
    knots, degree, n_control = case
    curve = random_curve(knots, degree, n_control, seed=8)
    t = parameters(knots, degree, n_random=10)
    points, derivatives = geomdl_points_and_derivatives(geomdl_curve(curve), t)
    np.testing.assert_allclose(curve.evaluate(t), points, rtol=0, atol=1e-10)
    scale = np.abs(derivatives).max(initial=1.0)
    np.testing.assert_allclose(curve.derivative(t), derivatives, rtol=0, atol=1e-10 * scale)


@SETTINGS
@given(knot_vectors(clamped=True))
def test_clamped_curve_interpolates_its_end_points(case):
    knots, degree, n_control = case
    curve = random_curve(knots, degree, n_control, seed=1)
    ends = curve.evaluate(list(curve.domain))
    np.testing.assert_allclose(ends, curve.control_points[[0, -1]], rtol=0, atol=1e-12)


@SETTINGS
@given(knot_vectors(), st.integers(0, 3))
def test_affine_invariance(case, which):
    knots, degree, n_control = case
    curve = random_curve(knots, degree, n_control, seed=2)
    rng = np.random.default_rng(which)  # a few fixed affine maps
    matrix, shift = rng.normal(size=(3, 3)), rng.normal(size=3)
    moved = NurbsCurve(curve.control_points @ matrix.T + shift, curve.weights, knots, degree)
    t = parameters(knots, degree)
    np.testing.assert_allclose(moved.evaluate(t), curve.evaluate(t) @ matrix.T + shift,
                               rtol=0, atol=1e-11)
    # Derivatives transform with the linear part only.
    np.testing.assert_allclose(moved.derivative(t), curve.derivative(t) @ matrix.T,
                               rtol=1e-9, atol=1e-9 * np.abs(curve.derivative(t)).max())


@SETTINGS
@given(knot_vectors())
def test_strong_convex_hull_per_span(case):
    """For positive weights, C(t) on span i lies in the hull of P[i-p..i] (its box here)."""
    knots, degree, n_control = case
    curve = random_curve(knots, degree, n_control, seed=4)
    t = parameters(knots, degree, n_random=100)
    points = curve.evaluate(t)
    spans = find_spans(knots, degree, t)
    local = curve.control_points[spans[:, None] - degree + np.arange(degree + 1)]
    assert np.all(points >= local.min(axis=1) - 1e-12)
    assert np.all(points <= local.max(axis=1) + 1e-12)


@SETTINGS
@given(knot_vectors(), st.floats(0.01, 100.0))
def test_scaling_all_weights_changes_nothing(case, factor):
    knots, degree, n_control = case
    curve = random_curve(knots, degree, n_control, seed=6)
    scaled = NurbsCurve(curve.control_points, factor * curve.weights, knots, degree)
    t = parameters(knots, degree)
    np.testing.assert_allclose(scaled.evaluate(t), curve.evaluate(t), rtol=0, atol=1e-12)


@SETTINGS
@given(knot_vectors())
def test_equal_weights_give_the_bspline(case):
    knots, degree, n_control = case
    curve = random_curve(knots, degree, n_control, seed=9)
    flat = NurbsCurve(curve.control_points, np.full(n_control, 0.7), knots, degree)
    start, end = domain(knots, degree)
    rng = np.random.default_rng(10)
    t = rng.uniform(start, end, 50)
    expected = BSpline(knots, curve.control_points, degree, extrapolate=False)(t)
    np.testing.assert_allclose(flat.evaluate(t), expected, rtol=0, atol=1e-12)


def test_two_dimensional_curve():
    curve = NurbsCurve([[0, 0], [1, 2], [3, 0]], [1, 2, 1], [0, 0, 0, 5, 5, 5], 2)
    # Quadratic rational Bezier at the middle: (P0 + 2 w1 P1 + P2) / (2 + 2 w1) with t=1/2.
    np.testing.assert_allclose(curve.evaluate([2.5]), [[(0 + 4 + 3) / 6, 8 / 6]], atol=1e-15)
    assert curve.derivative([0.0, 5.0]).shape == (2, 2)


# -- the rational circle ----------------------------------------------------------------

CIRCLE_T = np.concatenate([np.linspace(0.0, 1.0, 2001), [0.25, 0.5, 0.75, 1.0]])


@settings(max_examples=40, deadline=None)
@given(st.floats(1e-3, 1e3), st.tuples(*[st.floats(-100.0, 100.0)] * 3))
def test_circle_radius_is_constant_and_derivative_is_tangent(radius, center):
    centred = np.linalg.norm(circle(radius).evaluate(CIRCLE_T), axis=1)
    np.testing.assert_allclose(centred, radius, rtol=1e-12, atol=0)
    curve = circle(radius, center=center)
    offsets = curve.evaluate(CIRCLE_T) - np.array(center)
    # Moved away from the origin, rounding of the centre's coordinates adds up.
    rounding = 1e-12 * max(1.0, *np.abs(center))
    np.testing.assert_allclose(np.linalg.norm(offsets, axis=1), radius, rtol=1e-12, atol=rounding)
    assert np.abs(offsets[:, 2]).max() <= rounding
    derivative = curve.derivative(CIRCLE_T)
    cosine = np.einsum("ij,ij->i", offsets, derivative) / (
        np.linalg.norm(offsets, axis=1) * np.linalg.norm(derivative, axis=1))
    assert np.abs(cosine).max() < 1e-10
    # Counter-clockwise seen from +z.
    assert np.all(np.cross(offsets, derivative)[:, 2] > 0)


def test_circle_construction_matches_the_paper():
    curve = circle()
    np.testing.assert_array_equal(curve.knots, [0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1])
    np.testing.assert_allclose(curve.weights, [1, np.sqrt(0.5)] * 4 + [1], rtol=0, atol=1e-16)
    assert curve.degree == 2 and curve.control_points.shape == (9, 3)
    quarters = curve.evaluate([0, 0.25, 0.5, 0.75, 1.0])
    np.testing.assert_allclose(quarters, [[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0], [1, 0, 0]],
                               atol=1e-15)
    # The speed is not constant (a rational parametrization): 4 sqrt(2) at the arcs'
    # ends (degree / knot gap * w1 / w0 * |P1 - P0|), faster inside them, 2 pi on average.
    speed = np.linalg.norm(curve.derivative(CIRCLE_T), axis=1)
    assert speed.min() == pytest.approx(4 * np.sqrt(2), rel=1e-14)
    np.testing.assert_allclose(speed[[0, 500, 1000, 1500, 2000]], 4 * np.sqrt(2), rtol=1e-14)
    assert speed.max() > 2 * np.pi


def test_circle_area_by_green():
    """The enclosed area from the exact derivative, (1/2) integral of x y' - y x', is pi r^2."""
    curve = circle(1.5, center=(2.0, -1.0, 0.0))
    # Gauss-Legendre on each of the four arcs (the integrand is smooth within an arc).
    nodes, weights = np.polynomial.legendre.leggauss(40)
    t = np.concatenate([0.125 * (nodes + 1) + a for a in (0, 0.25, 0.5, 0.75)])
    w = np.tile(weights * 0.125, 4)
    xy = curve.evaluate(t)[:, :2] - [2.0, -1.0]
    d = curve.derivative(t)[:, :2]
    area = 0.5 * np.sum(w * (xy[:, 0] * d[:, 1] - xy[:, 1] * d[:, 0]))
    assert area == pytest.approx(np.pi * 1.5**2, rel=1e-12)
