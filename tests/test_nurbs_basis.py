"""Facts about B-spline bases and knot vectors (The NURBS Book, chapter 2).

Knot vectors are drawn by hypothesis: degrees 1-4, clamped or not, with
non-uniform and repeated interior knots, over domains other than [0, 1].
"""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.interpolate import BSpline

from hairvtk.nurbs import basis_matrix, clamped_uniform_knots, find_spans, validate_knots
from hairvtk.nurbs.knots import check_parameters, domain

SETTINGS = settings(max_examples=60, deadline=None)


@st.composite
def knot_vectors(draw, *, clamped=None, max_degree=4):
    """``(knots, degree, n_control)``: a valid full knot vector.

    Distinct breakpoints with random gaps over a random domain, each repeated
    1 to ``degree + 1`` times (interior ones mostly once). Clamped vectors
    repeat both end breakpoints ``degree + 1`` times; otherwise the domain
    ``[knots[degree], knots[n_control]]`` may start or end inside a run of
    repeated knots, or have knots outside it.
    """
    degree = draw(st.integers(1, max_degree))
    n_breaks = draw(st.integers(2, 8))
    start = draw(st.floats(-5.0, 5.0))
    gaps = draw(st.lists(st.floats(0.05, 3.0), min_size=n_breaks - 1, max_size=n_breaks - 1))
    breaks = start + np.concatenate([[0.0], np.cumsum(gaps)])
    any_count = st.integers(1, degree + 1)
    interior = draw(st.lists(st.one_of(st.just(1), any_count),
                             min_size=n_breaks - 2, max_size=n_breaks - 2))
    if clamped is None:
        clamped = draw(st.booleans())
    ends = [degree + 1] * 2 if clamped else [draw(any_count), draw(any_count)]
    knots = np.repeat(breaks, [ends[0], *interior, ends[1]])
    n_control = knots.size - degree - 1
    assume(n_control >= degree + 1 and knots[n_control] > knots[degree])
    return validate_knots(knots, degree, n_control), degree, n_control


def parameters(knots, degree, n_random=40, seed=0):
    """Every distinct knot inside the domain, both ends, and random parameters."""
    start, end = domain(knots, degree)
    rng = np.random.default_rng(seed)
    at_knots = knots[(knots >= start) & (knots <= end)]
    return np.concatenate([at_knots, [start, end], rng.uniform(start, end, n_random)])


@SETTINGS
@given(knot_vectors())
def test_basis_is_a_nonnegative_partition_of_unity(case):
    knots, degree, n_control = case
    t = parameters(knots, degree)
    basis = basis_matrix(knots, degree, t)
    assert basis.shape == (t.size, n_control)
    assert np.all(basis >= 0.0)
    np.testing.assert_allclose(basis.sum(axis=1), 1.0, rtol=0, atol=1e-12)


@SETTINGS
@given(knot_vectors())
def test_derivative_basis_sums_to_zero(case):
    knots, degree, _ = case
    t = parameters(knots, degree)
    derivative = basis_matrix(knots, degree, t, derivative=1)
    scale = np.abs(derivative).sum(axis=1)
    assert np.all(np.abs(derivative.sum(axis=1)) <= 1e-12 * np.maximum(scale, 1.0))


@SETTINGS
@given(knot_vectors())
def test_basis_has_local_support_on_its_span(case):
    knots, degree, _ = case
    t = parameters(knots, degree)
    spans = find_spans(knots, degree, t)
    basis = basis_matrix(knots, degree, t)
    columns = np.arange(basis.shape[1])
    outside = (columns[None, :] < spans[:, None] - degree) | (columns[None, :] > spans[:, None])
    assert np.all(basis[outside] == 0.0)


@SETTINGS
@given(knot_vectors())
def test_spans_are_nonempty_and_contain_the_parameter(case):
    knots, degree, n_control = case
    t = parameters(knots, degree)
    spans = find_spans(knots, degree, t)
    start, end = domain(knots, degree)
    assert np.all((spans >= degree) & (spans <= n_control - 1))
    assert np.all(knots[spans] < knots[spans + 1])  # never an empty span
    assert np.all(knots[spans] <= t)
    inside = t < end
    assert np.all(t[inside] < knots[spans[inside] + 1])
    assert np.all(knots[spans[~inside] + 1] == end)  # the end belongs to the last span


@SETTINGS
@given(knot_vectors())
def test_basis_and_derivative_match_scipy(case):
    """scipy's BSpline (de Boor's recursion) is an independent implementation."""
    knots, degree, n_control = case
    t = parameters(knots, degree)
    start, end = domain(knots, degree)
    if knots[n_control - 1] == end:
        # The end sits inside a run of equal knots, so the spline breaks there and
        # scipy takes the right-hand piece, outside the domain; hairvtk takes the limit
        # from inside (The NURBS Book A2.1), checked by the next test.
        t = t[t < end]
    reference = BSpline(knots, np.eye(n_control), degree, extrapolate=False)
    np.testing.assert_allclose(basis_matrix(knots, degree, t), reference(t), rtol=0, atol=1e-12)
    # At a knot where the derivative jumps both take the limit from the right (from
    # the left at the end of the domain), so every parameter is compared.
    derivative = basis_matrix(knots, degree, t, derivative=1)
    expected = reference(t, nu=1)
    scale = np.abs(expected).max(initial=1.0)
    np.testing.assert_allclose(derivative, expected, rtol=0, atol=1e-11 * scale)


@SETTINGS
@given(knot_vectors())
def test_basis_at_the_end_is_the_limit_from_inside(case):
    knots, degree, _ = case
    start, end = domain(knots, degree)
    last_span = end - knots[knots < end].max()
    t = np.array([end - 1e-9 * last_span, end])
    basis = basis_matrix(knots, degree, t)
    np.testing.assert_allclose(basis[1], basis[0], rtol=0, atol=1e-7 * degree)
    derivative = basis_matrix(knots, degree, t, derivative=1)
    scale = np.abs(derivative[1]).max(initial=1.0)
    np.testing.assert_allclose(derivative[1], derivative[0], rtol=0, atol=1e-6 * scale)


@SETTINGS
@given(knot_vectors())
def test_derivative_matches_central_differences(case):
    knots, degree, _ = case
    start, end = domain(knots, degree)
    rng = np.random.default_rng(11)
    inner = np.unique(knots[(knots > start) & (knots < end)])
    t = rng.uniform(start, end, 20)
    h = 1e-6 * (end - start)
    # Stay at least 2h away from every knot so the difference does not straddle a break.
    near = np.abs(t[:, None] - np.concatenate([inner, [start, end]])[None, :]).min(axis=1)
    t = t[near > 2 * h]
    if t.size == 0:
        return
    difference = (basis_matrix(knots, degree, t + h) - basis_matrix(knots, degree, t - h)) / (2 * h)
    derivative = basis_matrix(knots, degree, t, derivative=1)
    scale = np.abs(derivative).max(initial=1.0)
    np.testing.assert_allclose(derivative, difference, rtol=0, atol=1e-5 * scale)


def test_unclamped_end_with_repeated_knot_uses_last_nonempty_span():
    # knots[4] == knots[5] == end of the domain: span 4 is empty.
    knots = np.array([0, 0, 0, 0.5, 1, 1, 2, 2.0])
    t = np.array([1.0 - 1e-9, 1.0])
    assert find_spans(knots, 2, t).tolist() == [3, 3]
    basis = basis_matrix(knots, 2, t)
    np.testing.assert_allclose(basis[1], [0, 0, 0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(basis[0], basis[1], atol=1e-8)


def test_quadratic_bernstein_values():
    basis = basis_matrix(np.array([0, 0, 0, 1, 1, 1.0]), 2, np.array([0.0, 0.5, 1.0]))
    np.testing.assert_array_equal(basis, [[1, 0, 0], [0.25, 0.5, 0.25], [0, 0, 1]])
    derivative = basis_matrix(np.array([0, 0, 0, 1, 1, 1.0]), 2, np.array([0.0, 0.5, 1.0]),
                              derivative=1)
    np.testing.assert_array_equal(derivative, [[-2, 2, 0], [-1, 0, 1], [0, -2, 2]])


@pytest.mark.parametrize("degree", [1, 2, 3, 4])
@pytest.mark.parametrize("domain_", [(0.0, 1.0), (-1.0, 3.0), (10.0, 10.5)])
def test_clamped_uniform_knots(degree, domain_):
    n_control = degree + 5
    knots = clamped_uniform_knots(n_control, degree, domain=domain_)
    assert knots.shape == (n_control + degree + 1,)
    assert np.all(knots[: degree + 1] == domain_[0])
    assert np.all(knots[-degree - 1:] == domain_[1])
    np.testing.assert_allclose(np.diff(knots[degree:n_control + 1]),
                               (domain_[1] - domain_[0]) / (n_control - degree), rtol=1e-12)
    assert domain(knots, degree) == domain_
    validate_knots(knots, degree, n_control)


def test_parameters_within_rounding_of_the_ends_are_clipped():
    knots = clamped_uniform_knots(4, 2, domain=(-1.0, 3.0))
    t = check_parameters([-1.0 - 1e-13, 3.0 + 1e-13, 0.5], knots, 2)
    assert t.tolist() == [-1.0, 3.0, 0.5]
