"""B-spline basis functions as dense matrices (parameters x control points).

The non-zero functions at each parameter come from a vectorized form of
*The NURBS Book* (Piegl and Tiller, 2nd ed.) Algorithm A2.2 (``BasisFuns``);
first derivatives use equation (2.9),

    N'_{i,p} = p / (u_{i+p} - u_i) N_{i,p-1} - p / (u_{i+p+1} - u_{i+1}) N_{i+1,p-1}.

Every loop runs over the degree only; all parameters are handled at once.
"""

from __future__ import annotations

import numpy as np

from .knots import find_spans


def _nonzero_basis(knots: np.ndarray, degree: int, t: np.ndarray, spans: np.ndarray):
    """Algorithm A2.2 over all parameters: the table of every degree up to ``degree``.

    Returns a list ``table`` where ``table[d]`` is a list of ``d + 1`` arrays
    ``(len(t),)``, ``table[d][r] = N_{span-d+r, d}(t)`` for ``r = 0..d``
    (one contiguous array per function: every step is a pass over all
    parameters).
    """
    left = [None] + [t - knots[spans + 1 - j] for j in range(1, degree + 1)]
    right = [None] + [knots[spans + j] - t for j in range(1, degree + 1)]
    current = [np.ones(t.size)]
    table = [current]
    for j in range(1, degree + 1):
        nxt = []
        saved = None
        for r in range(j):
            temp = current[r] / (right[r + 1] + left[j - r])
            term = right[r + 1] * temp
            nxt.append(term if saved is None else saved + term)
            saved = left[j - r] * temp
        nxt.append(saved)
        current = nxt
        table.append(current)
    return table


def basis_matrix(knots: np.ndarray, degree: int, t: np.ndarray, *,
                 derivative: int = 0) -> np.ndarray:
    """Dense basis matrix ``B[k, i] = N_{i,degree}(t[k])`` (or its first derivative).

    The non-zero functions come from Algorithm A2.2 of *The NURBS Book*, their
    derivatives from equation (2.9), all parameters at once. At a knot the
    functions are continuous from the right, and the end of the domain takes
    the limit from inside it (Algorithm A2.1's last span).

    Parameters
    ----------
    knots : (n_control + degree + 1,) ndarray
        A validated, non-decreasing knot vector.
    degree : int
        Polynomial degree.
    t : (n_t,) ndarray
        Parameters inside the knot domain.
    derivative : {0, 1}, default: 0
        0 for the functions, 1 for their first derivatives.

    Returns
    -------
    (n_t, n_control) ndarray

    Examples
    --------
    >>> import numpy as np
    >>> knots = np.array([0, 0, 0, 1, 1, 1.0])
    >>> basis_matrix(knots, 2, np.array([0.0, 0.5, 1.0]))
    array([[1.  , 0.  , 0.  ],
           [0.25, 0.5 , 0.25],
           [0.  , 0.  , 1.  ]])
    >>> basis_matrix(knots, 2, np.array([0.0, 0.5, 1.0]), derivative=1)
    array([[-2.,  2.,  0.],
           [-1.,  0.,  1.],
           [ 0., -2.,  2.]])
    """
    if derivative not in (0, 1):
        raise ValueError(f"derivative must be 0 or 1, got {derivative!r}")
    return basis_matrices(knots, degree, t, derivative=bool(derivative))[derivative]


def basis_matrices(knots: np.ndarray, degree: int, t: np.ndarray, *, derivative: bool = True):
    """``(B, dB)``: the basis matrix and its first derivative from one A2.2 table.

    Same conventions as :func:`basis_matrix`; ``dB`` is ``None`` when
    ``derivative`` is false. Sharing the table halves the work of building
    both, which :class:`~hairvtk.nurbs.GridEvaluator` needs.

    Parameters
    ----------
    knots : (n_knots,) ndarray
        The knot vector, non-decreasing.
    degree : int
        The basis functions' degree.
    t : (n,) ndarray
        Parameters inside the knot domain.
    derivative : bool, default: True
        Whether to build ``dB`` too.

    Returns
    -------
    B : (n, n_control) ndarray
        The basis matrix: ``B[k, i] = N_{i, degree}(t[k])``.
    dB : (n, n_control) ndarray or None
        Its first derivative, or ``None`` when ``derivative`` is false.

    Examples
    --------
    >>> import numpy as np
    >>> b, db = basis_matrices(np.array([0, 0, 1, 2, 2.0]), 1, np.array([0.5, 2.0]))
    >>> b
    array([[0.5, 0.5, 0. ],
           [0. , 0. , 1. ]])
    >>> db
    array([[-1.,  1.,  0.],
           [ 0., -1.,  1.]])
    """
    t = np.asarray(t, dtype=float)
    n_control = knots.size - degree - 1
    columns, values, d_values = local_basis(knots, degree, t, derivative=derivative)

    def dense(entries):
        matrix = np.zeros((t.size, n_control))
        np.put_along_axis(matrix, columns, entries, axis=1)
        return matrix

    return dense(values), None if d_values is None else dense(d_values)


def local_basis(knots: np.ndarray, degree: int, t: np.ndarray, *, derivative: bool = True):
    """The ``degree + 1`` non-zero basis functions at each parameter, and where they sit.

    Returns ``(columns, values, d_values)``, each ``(len(t), degree + 1)``:
    ``values[k, r] = N_{columns[k, r], degree}(t[k])`` and ``d_values`` their
    first derivatives (``None`` when ``derivative`` is false). Scattered
    parameters are evaluated from these directly (a few products a point
    instead of a row of the dense matrix).

    Parameters
    ----------
    knots : (n_knots,) ndarray
        The knot vector, non-decreasing.
    degree : int
        The basis functions' degree.
    t : (n,) ndarray
        Parameters inside the knot domain.
    derivative : bool, default: True
        Whether to return ``d_values`` too.

    Returns
    -------
    columns : (n, degree + 1) int ndarray
        The indices of the non-zero basis functions at each parameter.
    values : (n, degree + 1) ndarray
        Their values.
    d_values : (n, degree + 1) ndarray or None
        Their first derivatives, or ``None`` when ``derivative`` is false.

    Examples
    --------
    >>> import numpy as np
    >>> columns, values, _ = local_basis(np.array([0, 0, 0, 0.5, 1, 1, 1.0]), 2, np.array([0.25]))
    >>> columns, values
    (array([[0, 1, 2]]), array([[0.25 , 0.625, 0.125]]))
    """
    t = np.asarray(t, dtype=float)
    spans = find_spans(knots, degree, t)
    table = _nonzero_basis(knots, degree, t, spans)
    columns = spans[:, None] - degree + np.arange(degree + 1)
    values = np.stack(table[degree], axis=1)
    if not derivative:
        return columns, values, None
    # Equation (2.9): N'_{i,p} = p N_{i,p-1} / (u_{i+p} - u_i)
    #                        - p N_{i+1,p-1} / (u_{i+p+1} - u_{i+1}),
    # with lower[r] = N_{span-p+1+r, p-1}. On a non-empty span no gap below is zero.
    lower = table[degree - 1]
    first = spans - degree  # index of N_{i,p} for r = 0
    up = [degree * lower[r - 1] / (knots[first + r + degree] - knots[first + r])
          for r in range(1, degree + 1)]  # the first term, for r = 1..p
    down = [degree * lower[r] / (knots[first + r + degree + 1] - knots[first + r + 1])
            for r in range(degree)]  # the second, for r = 0..p-1
    d_values = np.empty_like(values)
    np.subtract(0.0, down[0], out=d_values[:, 0])  # 0 - x, not -x: no negative zeros
    for r in range(1, degree):
        d_values[:, r] = up[r - 1] - down[r]
    d_values[:, degree] = up[degree - 1]
    return columns, values, d_values
