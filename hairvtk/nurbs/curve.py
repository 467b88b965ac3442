"""Rational B-spline (NURBS) curves and the 9-point rational circle."""

from __future__ import annotations

import numpy as np

from .._checks import check_array, check_float
from ._validate import check_degree, check_weights, homogeneous
from .basis import basis_matrix
from .knots import check_parameters, domain, validate_knots


class NurbsCurve:
    """A NURBS curve ``C(t) = sum N_i(t) w_i P_i / sum N_i(t) w_i``.

    Parameters
    ----------
    control_points : (n, dim) array_like
        Euclidean control points.
    weights : (n,) array_like
        Positive weights.
    knots : (n + degree + 1,) array_like
        Full, non-decreasing knot vector over any domain.
    degree : int
        Polynomial degree, ``1 <= degree <= n - 1``.

    Examples
    --------
    >>> import numpy as np
    >>> line = NurbsCurve([[0, 0, 0], [2, 0, 0]], [1, 1], [0, 0, 1, 1], 1)
    >>> line.evaluate([0.25])
    array([[0.5, 0. , 0. ]])
    """

    def __init__(self, control_points, weights, knots, degree):
        self.control_points = check_array(control_points, "control_points", ndim=2)
        n_control = self.control_points.shape[0]
        if n_control < 2:
            raise ValueError(f"control_points must hold at least 2 points, got {n_control}")
        self.weights = check_weights(weights, (n_control,))
        self.degree = check_degree(degree, n_control, "degree")
        self.knots = validate_knots(knots, self.degree, n_control)
        self._homogeneous = homogeneous(self.control_points, self.weights)

    @property
    def domain(self) -> tuple[float, float]:
        """Parameter interval ``(start, end)``."""
        return domain(self.knots, self.degree)

    def _contract(self, t, derivative):
        t = check_parameters(t, self.knots, self.degree, "t")
        return basis_matrix(self.knots, self.degree, t, derivative=derivative) @ self._homogeneous

    def evaluate(self, t) -> np.ndarray:
        """Points at parameters ``t``, shape ``(len(t), dim)`` (The NURBS Book eq. 4.2).

        The homogeneous curve ``sum N_i [w_i P_i, w_i]`` is one matrix product
        (Algorithm A4.1 for all parameters at once); the weight is divided out.

        Parameters
        ----------
        t : float or (n,) array_like
            Parameters inside the knot domain.

        Returns
        -------
        (n, dim) ndarray
            The curve's points.
        """
        a = self._contract(t, 0)
        return a[:, :-1] / a[:, -1:]

    def derivative(self, t) -> np.ndarray:
        """First derivative ``C'(t)``, shape ``(len(t), dim)`` (The NURBS Book eq. 4.8).

        ``C' = (A' - w' C) / w`` with ``A = sum N_i w_i P_i`` and ``w = sum N_i w_i``.

        Parameters
        ----------
        t : float or (n,) array_like
            Parameters inside the knot domain.

        Returns
        -------
        (n, dim) ndarray
            The first derivative at each parameter.

        Examples
        --------
        >>> import numpy as np
        >>> quarter = NurbsCurve([[1, 0], [1, 1], [0, 1]], [1, np.sqrt(0.5), 1],
        ...                      [0, 0, 0, 1, 1, 1], 2)
        >>> quarter.derivative([0.0, 1.0])  # along +y at (1, 0), along -x at (0, 1)
        array([[ 0.        ,  1.41421356],
               [-1.41421356,  0.        ]])
        """
        a = self._contract(t, 0)
        da = self._contract(t, 1)
        w, dw = a[:, -1:], da[:, -1:]
        points = a[:, :-1] / w
        return (da[:, :-1] - dw * points) / w


CIRCLE_KNOTS = np.array([0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1], dtype=float)
CIRCLE_WEIGHTS = np.tile([1.0, np.sqrt(0.5)], 5)[:9]
# Unit square corners and edge midpoints, counter-clockwise from (1, 0).
CIRCLE_UNIT_POINTS = np.array(
    [[1, 0], [1, 1], [0, 1], [-1, 1], [-1, 0], [-1, -1], [0, -1], [1, -1], [1, 0]], dtype=float
)


def circle(radius: float = 1.0, *, center=(0.0, 0.0, 0.0)) -> NurbsCurve:
    """The rational quadratic full circle of 9 control points (the paper's Figure 1).

    Four 90-degree arcs (The NURBS Book section 7.5, Example 7.2): control
    points at the corners and edge midpoints of the square around the
    circle, weights ``1, sqrt(2)/2`` alternating, knots
    ``0,0,0,1/4,1/4,1/2,1/2,3/4,3/4,1,1,1``. The circle lies in the plane
    ``z = center[2]`` and runs counter-clockwise seen from ``+z``.

    Parameters
    ----------
    radius : float, default: 1.0
        Circle radius, > 0.
    center : (3,) sequence of float, default: (0.0, 0.0, 0.0)
        Centre of the circle.

    Returns
    -------
    NurbsCurve
        The circle: 9 control points in 3-D, degree 2.

    Examples
    --------
    >>> import numpy as np
    >>> c = circle(2.0)
    >>> np.linalg.norm(c.evaluate(np.linspace(0, 1, 5)), axis=1)
    array([2., 2., 2., 2., 2.])
    """
    radius = check_float(radius, "radius", minimum=0.0, strict_minimum=True)
    center = check_array(center, "center", shape=(3,))
    points = np.zeros((9, 3))
    points[:, :2] = radius * CIRCLE_UNIT_POINTS
    return NurbsCurve(points + center, CIRCLE_WEIGHTS, CIRCLE_KNOTS, 2)
