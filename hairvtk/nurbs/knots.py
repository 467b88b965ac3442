"""Knot vectors: clamped uniform construction, validation and span search."""

from __future__ import annotations

import numpy as np

from .._checks import check_array, check_float, check_int


def clamped_uniform_knots(n_control: int, degree: int, *, domain=(0.0, 1.0)) -> np.ndarray:
    """Clamped (open) uniform knot vector.

    The first and last knots are repeated ``degree + 1`` times, so the curve
    interpolates its first and last control points; the interior knots are
    evenly spaced.

    Parameters
    ----------
    n_control : int
        Number of control points, at least ``degree + 1``.
    degree : int
        Polynomial degree, at least 1.
    domain : (2,) sequence of float, default: (0.0, 1.0)
        Parameter interval ``[start, end]``.

    Returns
    -------
    knots : (n_control + degree + 1,) ndarray

    Examples
    --------
    >>> clamped_uniform_knots(5, 2)
    array([0.        , 0.        , 0.        , 0.33333333, 0.66666667,
           1.        , 1.        , 1.        ])
    """
    degree = check_int(degree, "degree", minimum=1)
    n_control = check_int(n_control, "n_control", minimum=degree + 1)
    start = check_float(domain[0], "domain[0]")
    end = check_float(domain[1], "domain[1]")
    if not end > start:
        raise ValueError(f"domain must be increasing, got {tuple(domain)}")
    interior = np.linspace(start, end, n_control - degree + 1)[1:-1]
    return np.concatenate([np.full(degree + 1, start), interior, np.full(degree + 1, end)])


def validate_knots(knots, degree: int, n_control: int, name: str = "knots") -> np.ndarray:
    """Check a full knot vector for ``n_control`` control points of ``degree``.

    The vector must be finite, non-decreasing, of length
    ``n_control + degree + 1``, with a non-empty domain
    ``[knots[degree], knots[n_control]]`` and no knot repeated more than
    ``degree + 1`` times.

    Parameters
    ----------
    knots : (n_control + degree + 1,) array_like
        Full knot vector.
    degree : int
        Polynomial degree (already checked).
    n_control : int
        Number of control points.
    name : str, default: "knots"
        Argument name used in error messages.

    Returns
    -------
    knots : (n_control + degree + 1,) float ndarray

    Examples
    --------
    >>> validate_knots([-1, -1, -1, 0.5, 3, 3, 3], 2, 4)
    array([-1. , -1. , -1. ,  0.5,  3. ,  3. ,  3. ])
    >>> validate_knots([0, 0, 1, 0.5, 1, 1], 2, 3, "knots_u")
    Traceback (most recent call last):
    ...
    ValueError: knots_u must be non-decreasing, got 1.0 before 0.5 at index 3
    """
    knots = check_array(knots, name, ndim=1)
    want = n_control + degree + 1
    if knots.size != want:
        raise ValueError(
            f"{name} must have n_control + degree + 1 = {want} values, got {knots.size}"
        )
    steps = np.diff(knots)
    if np.any(steps < 0):
        i = int(np.argmax(steps < 0))
        raise ValueError(
            f"{name} must be non-decreasing, got {knots[i]} before {knots[i + 1]} at index {i + 1}"
        )
    if not knots[n_control] > knots[degree]:
        raise ValueError(f"{name} has an empty domain [{knots[degree]}, {knots[n_control]}]")
    values, counts = np.unique(knots, return_counts=True)
    if counts.max() > degree + 1:
        worst = int(np.argmax(counts))
        raise ValueError(
            f"{name} repeats the knot {values[worst]} {counts[worst]} times, "
            f"more than degree + 1 = {degree + 1}"
        )
    return knots


def domain(knots: np.ndarray, degree: int) -> tuple[float, float]:
    """The parameter interval ``[knots[degree], knots[-degree - 1]]``.

    Parameters
    ----------
    knots : (n_knots,) ndarray
        The knot vector.
    degree : int
        The basis functions' degree.

    Returns
    -------
    (float, float)
        The domain's first and last parameter.

    Examples
    --------
    >>> import numpy as np
    >>> domain(np.array([-2, -1, 0, 1, 2, 3.0]), 2)
    (0.0, 1.0)
    """
    return float(knots[degree]), float(knots[-degree - 1])


def check_parameters(t, knots: np.ndarray, degree: int, name: str = "t") -> np.ndarray:
    """Convert ``t`` to a 1-D float array inside the knot domain, or raise.

    Values within ``1e-12`` (relative) outside the domain, as ``linspace`` can
    produce, are clipped onto it; anything further out is an error.

    Parameters
    ----------
    t : float or array_like
        The parameters.
    knots : (n_knots,) ndarray
        The knot vector.
    degree : int
        The basis functions' degree.
    name : str, default: "t"
        The parameters' name, for the error.

    Returns
    -------
    (n,) float64 ndarray
        The parameters, clipped onto the domain where they were within rounding of it.

    Examples
    --------
    >>> import numpy as np
    >>> knots = np.array([0, 0, 1, 2, 2.0])
    >>> check_parameters(0.5, knots, 1)
    array([0.5])
    >>> check_parameters([2.5], knots, 1, "u")
    Traceback (most recent call last):
    ...
    ValueError: u must lie in the knot domain [0.0, 2.0], got 2.5
    """
    t = check_array(t, name, dtype=float)
    t = np.atleast_1d(t)
    if t.ndim != 1:
        raise ValueError(f"{name} must be 1-D, got shape {t.shape}")
    start, end = domain(knots, degree)
    # Allow a rounding-level excursion past the ends (linspace can land there).
    tolerance = 1e-12 * max(1.0, abs(start), abs(end))
    bad = (t < start - tolerance) | (t > end + tolerance)
    if np.any(bad):
        raise ValueError(f"{name} must lie in the knot domain [{start}, {end}], got {t[bad][0]}")
    return np.clip(t, start, end)


def find_spans(knots: np.ndarray, degree: int, t: np.ndarray) -> np.ndarray:
    """Knot span index of every parameter (vectorized Algorithm A2.1).

    Returns ``i`` with ``knots[i] <= t < knots[i + 1]`` and a non-empty span;
    the end of the domain belongs to the last non-empty span, as in
    *The NURBS Book* (Piegl and Tiller, 2nd ed.), Algorithm A2.1.

    Parameters
    ----------
    knots : (n_knots,) ndarray
        The knot vector.
    degree : int
        The basis functions' degree.
    t : (n,) ndarray
        Parameters inside the knot domain.

    Returns
    -------
    (n,) int ndarray
        Each parameter's knot span.

    Examples
    --------
    >>> import numpy as np
    >>> knots = np.array([0, 0, 0, 0.5, 1, 1, 1.0])
    >>> find_spans(knots, 2, np.array([0.0, 0.25, 0.5, 1.0]))
    array([2, 2, 3, 3])
    """
    n_control = knots.size - degree - 1
    spans = np.searchsorted(knots, t, side="right") - 1
    # The last non-empty span ends at the domain's end; knots equal to the end that sit
    # before index n_control (an unclamped vector) would otherwise give an empty span.
    last = int(np.searchsorted(knots, knots[n_control], side="left")) - 1
    return np.clip(spans, degree, last)
