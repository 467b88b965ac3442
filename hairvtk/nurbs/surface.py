"""Tensor-product NURBS surfaces, one at a time: :class:`NurbsSurface`, and unit normals.

A surface is evaluated as in splipy and *The NURBS Book* (Piegl and Tiller,
2nd ed.) Algorithm A4.3: basis matrices in u and v are contracted with the
homogeneous control net ``[w P, w]`` and the weight is divided out at the end.
Derivatives of the rational surface follow equation (4.20) for first order:

    S_u = (A_u - w_u S) / w,   S_v = (A_v - w_v S) / w,
    S_uv = (A_uv - w_uv S - w_u S_v - w_v S_u) / w.

Many surfaces sharing knots and parameters (a groom's tubes) are evaluated
in blocks by :mod:`hairvtk.nurbs.batch`.
"""

from __future__ import annotations

import numpy as np

from .._checks import check_array
from ._validate import check_degree, check_weights, homogeneous
from .basis import local_basis
from .exact import banded
from .knots import check_parameters, domain, validate_knots

#: Scattered points per block of :meth:`NurbsSurface.sample`.
SAMPLE_BLOCK = 8192


def _cross(a, b, axis):
    return np.cross(a, b, axisa=axis, axisb=axis, axisc=axis)


def _normalize(vectors, axis=-1):
    length = np.linalg.norm(vectors, axis=axis, keepdims=True)
    return np.divide(vectors, length, out=np.zeros_like(vectors), where=length > 0)


def unit_normals(s_u, s_v, s_uv, u_side, v_side):
    """Unit normals ``S_u x S_v`` with the degenerate points resolved.

    Where ``S_v`` vanishes (a pole, as on a sphere), the normal is the limit
    ``S_u x S_uv`` toward the inside of the domain; where ``S_u`` vanishes,
    ``S_uv x S_v`` likewise. ``u_side`` and ``v_side`` are +1 where the
    parameter sits in the lower half of its domain and -1 in the upper half
    (the sign of the step that leads into the domain). A point is degenerate
    when ``|S_u x S_v| <= 1e-10 max(|S_u|, |S_v|)^2``. Points degenerate in
    both directions get the zero vector.

    Parameters
    ----------
    s_u, s_v, s_uv : (..., 3) ndarray
        First partial derivatives and the mixed second derivative.
    u_side, v_side : (...) ndarray
        +1 or -1, as above.

    Returns
    -------
    (..., 3) ndarray

    Examples
    --------
    >>> import numpy as np
    >>> s_u, s_uv = np.array([[1.0, 0, 0]]), np.array([[0, 1.0, 0]])
    >>> unit_normals(s_u, np.zeros((1, 3)), s_uv, np.array([1.0]), np.array([1.0]))
    array([[0., 0., 1.]])
    """
    normals = np.cross(s_u, s_v)
    len_u = np.linalg.norm(s_u, axis=-1)
    len_v = np.linalg.norm(s_v, axis=-1)
    len_n = np.linalg.norm(normals, axis=-1)
    degenerate = len_n <= 1e-10 * np.maximum(len_u, len_v) ** 2
    if np.any(degenerate):
        v_flat = degenerate & (len_v <= len_u)
        u_flat = degenerate & ~v_flat
        limit_v = np.cross(s_u, s_uv) * u_side[..., None]
        limit_u = np.cross(s_uv, s_v) * v_side[..., None]
        normals = np.where(v_flat[..., None], limit_v, normals)
        normals = np.where(u_flat[..., None], limit_u, normals)
    return _normalize(normals)


def span_side(t, knots, degree):
    """The side of the domain each parameter lies nearer: ``+1`` towards its start, ``-1`` its end.

    The sign of a step from ``t`` into the domain: a degenerate normal's limit is taken on that
    side.

    Parameters
    ----------
    t : (n,) ndarray
        Parameters inside the knot domain.
    knots : (n_knots,) ndarray
        The knot vector.
    degree : int
        The basis functions' degree.

    Returns
    -------
    (n,) ndarray
        ``1.0`` where ``t`` is nearer the domain's start (or midway), else ``-1.0``.
    """
    start, end = domain(knots, degree)
    return np.where(t - start <= end - t, 1.0, -1.0)


class NurbsSurface:
    """A NURBS surface of degree ``(degree_u, degree_v)``.

    Parameters
    ----------
    control_points : (n_u, n_v, 3) array_like
        Euclidean control net.
    weights : (n_u, n_v) array_like
        Positive weights.
    knots_u : (n_u + degree_u + 1,) array_like
        Full knot vector in u, over any domain.
    knots_v : (n_v + degree_v + 1,) array_like
        Full knot vector in v.
    degree_u, degree_v : int
        Degrees, ``1 <= degree <= n - 1``.

    Notes
    -----
    :meth:`normals` are ``S_u x S_v`` normalised: the factories in
    :mod:`hairvtk.mesh.bases` order u and v so that this points outward.

    Examples
    --------
    >>> import numpy as np
    >>> net = np.zeros((2, 2, 3)); net[1, :, 0] = 1; net[:, 1, 1] = 1
    >>> square = NurbsSurface(net, np.ones((2, 2)), [0, 0, 1, 1], [0, 0, 1, 1], 1, 1)
    >>> square.evaluate([0.5], [0.5])
    array([[[0.5, 0.5, 0. ]]])
    >>> square.normals([0.5], [0.5])
    array([[[0., 0., 1.]]])
    """

    def __init__(self, control_points, weights, knots_u, knots_v, degree_u, degree_v):
        self.control_points = check_array(control_points, "control_points", shape=(None, None, 3))
        n_u, n_v, _ = self.control_points.shape
        if n_u < 2 or n_v < 2:
            raise ValueError(f"control_points must be at least 2 x 2, got {n_u} x {n_v}")
        self.weights = check_weights(weights, (n_u, n_v))
        self.degree_u = check_degree(degree_u, n_u, "degree_u")
        self.degree_v = check_degree(degree_v, n_v, "degree_v")
        self.knots_u = validate_knots(knots_u, self.degree_u, n_u, "knots_u")
        self.knots_v = validate_knots(knots_v, self.degree_v, n_v, "knots_v")
        self._homogeneous = homogeneous(self.control_points, self.weights)

    @property
    def domain_u(self) -> tuple[float, float]:
        """Parameter interval in u."""
        return domain(self.knots_u, self.degree_u)

    @property
    def domain_v(self) -> tuple[float, float]:
        """Parameter interval in v."""
        return domain(self.knots_v, self.degree_v)

    def _params(self, u, v):
        return (check_parameters(u, self.knots_u, self.degree_u, "u"),
                check_parameters(v, self.knots_v, self.degree_v, "v"))

    def _grid_derivatives(self, u, v):
        return _grid_derivatives(self._homogeneous, self.knots_u, self.knots_v, self.degree_u,
                                 self.degree_v, u, v)

    def evaluate(self, u, v) -> np.ndarray:
        """Points on the grid ``u x v``, shape ``(len(u), len(v), 3)``.

        Parameters
        ----------
        u : (n_u,) array_like
            Parameters in ``u``, inside the knot domain.
        v : (n_v,) array_like
            Parameters in ``v``, inside the knot domain.

        Returns
        -------
        (n_u, n_v, 3) ndarray
            The surface's points.
        """
        u, v = self._params(u, v)
        a = _grid(local_basis(self.knots_u, self.degree_u, u, derivative=False)[:2],
                  local_basis(self.knots_v, self.degree_v, v, derivative=False)[:2],
                  self._homogeneous)
        return a[..., :3] / a[..., 3:]

    def derivatives(self, u, v):
        """First partial derivatives ``(S_u, S_v)`` on the grid, each ``(len(u), len(v), 3)``.

        Equation (4.20) of The NURBS Book: ``S_u = (A_u - w_u S) / w``, likewise
        in v, with ``A`` the homogeneous surface and ``w`` its weight.

        Parameters
        ----------
        u : (n_u,) array_like
            Parameters in ``u``, inside the knot domain.
        v : (n_v,) array_like
            Parameters in ``v``, inside the knot domain.

        Returns
        -------
        S_u, S_v : (n_u, n_v, 3) ndarray
            The first partial derivatives.

        Examples
        --------
        >>> import numpy as np
        >>> net = np.zeros((2, 2, 3)); net[1, :, 0] = 2; net[:, 1, 1] = 3
        >>> plane = NurbsSurface(net, np.ones((2, 2)), [0, 0, 1, 1], [0, 0, 1, 1], 1, 1)
        >>> s_u, s_v = plane.derivatives([0.5], [0.5])
        >>> s_u[0, 0], s_v[0, 0]
        (array([2., 0., 0.]), array([0., 3., 0.]))
        """
        u, v = self._params(u, v)
        _, s_u, s_v, _ = self._grid_derivatives(u, v)
        return s_u, s_v

    def normals(self, u, v) -> np.ndarray:
        """Unit normals ``S_u x S_v / |S_u x S_v|`` on the grid, ``(len(u), len(v), 3)``.

        At points where one derivative vanishes (a sphere's poles) the
        normal is its limit from inside the domain, ``S_u x S_uv`` or
        ``S_uv x S_v`` with the sign of the step inward; see
        :func:`unit_normals`.

        Parameters
        ----------
        u : (n_u,) array_like
            Parameters in ``u``, inside the knot domain.
        v : (n_v,) array_like
            Parameters in ``v``, inside the knot domain.

        Returns
        -------
        (n_u, n_v, 3) ndarray
            The unit normals.

        Examples
        --------
        >>> from hairvtk.groom.shapes import sphere_surface
        >>> sphere_surface(2.0).normals([0.0, 0.5, 1.0], [0.0]).round(12)[:, 0] + 0.0
        array([[ 0.,  0.,  1.],
               [ 1.,  0.,  0.],
               [ 0.,  0., -1.]])
        """
        u, v = self._params(u, v)
        return grid_normals(self._homogeneous, self.knots_u, self.knots_v, self.degree_u,
                            self.degree_v, u, v)

    def sample(self, u, v):
        """Points and unit normals at scattered parameter pairs ``(u[k], v[k])``.

        Returns ``(points, normals)``, each ``(len(u), 3)``.

        Parameters
        ----------
        u, v : (n,) array_like
            The parameter pairs, inside the knot domains.

        Returns
        -------
        points, normals : (n, 3) ndarray
            The points and their unit normals.

        Examples
        --------
        >>> from hairvtk.groom.shapes import sphere_surface
        >>> points, normals = sphere_surface(2.0).sample([0.5, 0.5], [0.0, 0.25])
        >>> points.round(12) + 0.0
        array([[2., 0., 0.],
               [0., 2., 0.]])
        """
        u, v = self._params(u, v)
        if u.shape != v.shape:
            raise ValueError(f"u and v must have the same length, got {u.size} and {v.size}")
        points, normals = np.empty((u.size, 3)), np.empty((u.size, 3))
        for start in range(0, u.size, SAMPLE_BLOCK):  # blocks: the temporaries stay in cache
            block = slice(start, start + SAMPLE_BLOCK)
            points[block], normals[block] = self._sample(u[block], v[block])
        return points, normals

    def _local_sums(self, u, v):
        """Homogeneous ``A, A_u, A_v, A_uv`` at scattered pairs, from the non-zero bases only."""
        cu, bu, dbu = local_basis(self.knots_u, self.degree_u, u)
        cv, bv, dbv = local_basis(self.knots_v, self.degree_v, v)
        net = self._homogeneous[cu[:, :, None], cv[:, None, :]]  # (n, p + 1, q + 1, 4)

        def pairs(b_u, b_v):
            return np.einsum("nij,nijk->nk", b_u[:, :, None] * b_v[:, None, :], net)

        return pairs(bu, bv), pairs(dbu, bv), pairs(bu, dbv), pairs(dbu, dbv)

    def points_at(self, u, v) -> np.ndarray:
        """Points at scattered parameter pairs ``(u[k], v[k])``, ``(len(u), 3)``.

        Parameters
        ----------
        u, v : (n,) array_like
            The parameter pairs, inside the knot domains.

        Returns
        -------
        (n, 3) ndarray
            The points.

        Examples
        --------
        >>> from hairvtk.groom.shapes import sphere_surface
        >>> sphere_surface(2.0).points_at([0.5, 0.5], [0.0, 0.25]).round(12) + 0.0
        array([[2., 0., 0.],
               [0., 2., 0.]])
        """
        u, v = self._params(u, v)
        if u.shape != v.shape:
            raise ValueError(f"u and v must have the same length, got {u.size} and {v.size}")
        out = np.empty((u.size, 3))
        for start in range(0, u.size, SAMPLE_BLOCK):  # blocks: the temporaries stay in cache
            block = slice(start, start + SAMPLE_BLOCK)
            a = self._point_sums(u[block], v[block])
            out[block] = a[:, :3] / a[:, 3:]
        return out

    def _point_sums(self, u, v):
        """Homogeneous ``A`` ``(n, 4)`` at scattered pairs, from the non-zero bases only."""
        cu, bu, _ = local_basis(self.knots_u, self.degree_u, u, derivative=False)
        cv, bv, _ = local_basis(self.knots_v, self.degree_v, v, derivative=False)
        net = self._homogeneous[cu[:, :, None], cv[:, None, :]]
        return np.einsum("nij,nijk->nk", bu[:, :, None] * bv[:, None, :], net)

    def moved(self, axes, origin) -> "NurbsSurface":
        """The surface after the rigid motion ``world = axes @ p + origin``.

        Parameters
        ----------
        axes : (3, 3) array_like
            A rotation (columns: the surface's own axes in the world).
        origin : (3,) array_like

        Returns
        -------
        NurbsSurface
            Of the same kind (a :class:`~hairvtk.nurbs.RevolvedSurface` stays one).
        """
        axes, origin = np.asarray(axes, dtype=float), np.asarray(origin, dtype=float)
        return NurbsSurface(self.control_points @ axes.T + origin, self.weights, self.knots_u,
                            self.knots_v, self.degree_u, self.degree_v)

    def _sample(self, u, v):
        s, s_u, s_v, s_uv = rational_derivatives(*self._local_sums(u, v))
        normals = unit_normals(s_u, s_v, s_uv, span_side(u, self.knots_u, self.degree_u),
                               span_side(v, self.knots_v, self.degree_v))
        return s, normals

    def derivatives_at(self, u, v):
        """``(S_u, S_v)`` at scattered parameter pairs, each ``(len(u), 3)``.

        Parameters
        ----------
        u, v : (n,) array_like
            The parameter pairs, inside the knot domains.

        Returns
        -------
        S_u, S_v : (n, 3) ndarray
            The first partial derivatives.

        Examples
        --------
        >>> import numpy as np
        >>> net = np.zeros((2, 2, 3)); net[1, :, 0] = 2; net[:, 1, 1] = 3
        >>> plane = NurbsSurface(net, np.ones((2, 2)), [0, 0, 1, 1], [0, 0, 1, 1], 1, 1)
        >>> np.round(plane.derivatives_at([0.1, 0.9], [0.3, 0.7])[0], 12)
        array([[2., 0., 0.],
               [2., 0., 0.]])
        """
        u, v = self._params(u, v)
        _, s_u, s_v, _ = rational_derivatives(*self._local_sums(u, v))
        return s_u, s_v

    def area_elements(self, u, v) -> np.ndarray:
        """``|S_u x S_v|`` on the grid ``u x v`` (the surface's area density).

        Parameters
        ----------
        u : (n_u,) array_like
            Parameters in ``u``, inside the knot domain.
        v : (n_v,) array_like
            Parameters in ``v``, inside the knot domain.

        Returns
        -------
        (n_u, n_v) ndarray
            ``|S_u x S_v|`` at each grid point.

        Examples
        --------
        >>> import numpy as np
        >>> net = np.zeros((2, 2, 3)); net[1, :, 0] = 2; net[:, 1, 1] = 3
        >>> plane = NurbsSurface(net, np.ones((2, 2)), [0, 0, 1, 1], [0, 0, 1, 1], 1, 1)
        >>> plane.area_elements([0.0, 1.0], [0.5])  # a 2 x 3 rectangle on [0, 1]^2
        array([[6.],
               [6.]])
        """
        s_u, s_v = self.derivatives(u, v)
        return np.linalg.norm(np.cross(s_u, s_v), axis=-1)


def rational_derivatives(a, a_u, a_v, a_uv):
    """Rational point and first derivatives from homogeneous ones (weight last).

    Parameters
    ----------
    a : (..., 4) ndarray
        The homogeneous surface ``(w S, w)``.
    a_u, a_v, a_uv : (..., 4) ndarray
        Its derivatives in ``u``, ``v`` and the mixed one.

    Returns
    -------
    s, s_u, s_v, s_uv : (..., 3) ndarray
        The point and its derivatives in ``u``, ``v`` and the mixed one.
    """
    w, w_u, w_v, w_uv = a[..., 3:], a_u[..., 3:], a_v[..., 3:], a_uv[..., 3:]
    s = a[..., :3] / w
    s_u = (a_u[..., :3] - w_u * s) / w
    s_v = (a_v[..., :3] - w_v * s) / w
    s_uv = (a_uv[..., :3] - w_uv * s - w_u * s_v - w_v * s_u) / w
    return s, s_u, s_v, s_uv


def _grid(band_u, band_v, homogeneous):
    """``sum_ij N_i(u_a) N_j(v_b) h[..., i, j]``: surfaces on a grid, ``(..., len(u), len(v), 4)``.

    Each basis by its band (``(columns, values)`` of
    :func:`~hairvtk.nurbs.basis.local_basis`), in
    :func:`hairvtk.nurbs.exact.banded`'s fixed order: the bases a groom is
    rooted on, and a degenerate strand's limit, do not depend on the BLAS kernel.
    """
    along_u = banded(*band_u, homogeneous, axis=-3)
    return banded(*band_v, along_u, axis=-2)


def _grid_derivatives(homogeneous, knots_u, knots_v, degree_u, degree_v, u, v):
    """``(S, S_u, S_v, S_uv)`` of surfaces sharing knots, on the grid ``u x v``."""
    columns_u, b_u, db_u = local_basis(knots_u, degree_u, u)
    columns_v, b_v, db_v = local_basis(knots_v, degree_v, v)
    u0, u1, v0, v1 = (columns_u, b_u), (columns_u, db_u), (columns_v, b_v), (columns_v, db_v)
    h = homogeneous
    return rational_derivatives(_grid(u0, v0, h), _grid(u1, v0, h), _grid(u0, v1, h),
                                _grid(u1, v1, h))


def grid_normals(homogeneous, knots_u, knots_v, degree_u, degree_v, u, v):
    """Unit normals ``(..., len(u), len(v), 3)`` of surfaces sharing knots, on the grid ``u x v``.

    ``homogeneous`` is ``(..., n_u, n_v, 4)`` (weight last). Degenerate points
    take their limit from inside the domain (:func:`unit_normals`). Summed in
    a fixed order, so each surface's normals depend on its own net only.

    Parameters
    ----------
    homogeneous : (..., n_u, n_v, 4) ndarray
        The control nets, the weight last (``w P, w``).
    knots_u, knots_v : (n_knots,) ndarray
        The knot vectors in ``u`` and ``v``.
    degree_u, degree_v : int
        The degrees in ``u`` and ``v``.
    u : (len_u,) ndarray
        Parameters in ``u``.
    v : (len_v,) ndarray
        Parameters in ``v``.

    Returns
    -------
    (..., len_u, len_v, 3) ndarray
        The unit normals.
    """
    _, s_u, s_v, s_uv = _grid_derivatives(homogeneous, knots_u, knots_v, degree_u, degree_v, u, v)
    shape = s_u.shape[:-1]
    u_side = np.broadcast_to(span_side(u, knots_u, degree_u)[:, None], shape)
    v_side = np.broadcast_to(span_side(v, knots_v, degree_v)[None, :], shape)
    return unit_normals(s_u, s_v, s_uv, u_side, v_side)
