"""Tensor-product NURBS surfaces, one at a time or many sharing knots.

A surface is evaluated as in splipy and *The NURBS Book* (Piegl and Tiller,
2nd ed.) Algorithm A4.3: basis matrices in u and v are contracted with the
homogeneous control net ``[w P, w]`` and the weight is divided out at the end.
Derivatives of the rational surface follow equation (4.20) for first order:

    S_u = (A_u - w_u S) / w,   S_v = (A_v - w_v S) / w,
    S_uv = (A_uv - w_uv S - w_u S_v - w_v S_u) / w.
"""

from __future__ import annotations

import numpy as np

from .._checks import check_array, check_int
from ._validate import check_degree, check_weights, homogeneous
from .basis import basis_matrices, basis_matrix, local_basis
from .exact import banded
from .knots import check_parameters, domain, validate_knots

#: Strands per BLAS block in :func:`evaluate_surfaces`: large enough for fast
#: GEMMs, small enough that the temporaries stay in cache.
CHUNK = 128
#: Scattered points per block of :meth:`NurbsSurface.sample`.
SAMPLE_BLOCK = 8192

#: Strands per block for the points of the separable path (its intermediate is
#: ``n_u x 3 m_v`` per strand and stays in L1/L2 at this size).
POINTS_CHUNK = 32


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


def _side(t, knots, degree):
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
        """Points on the grid ``u x v``, shape ``(len(u), len(v), 3)``."""
        u, v = self._params(u, v)
        a = _grid(local_basis(self.knots_u, self.degree_u, u, derivative=False)[:2],
                  local_basis(self.knots_v, self.degree_v, v, derivative=False)[:2],
                  self._homogeneous)
        return a[..., :3] / a[..., 3:]

    def derivatives(self, u, v):
        """First partial derivatives ``(S_u, S_v)`` on the grid, each ``(len(u), len(v), 3)``.

        Equation (4.20) of The NURBS Book: ``S_u = (A_u - w_u S) / w``, likewise
        in v, with ``A`` the homogeneous surface and ``w`` its weight.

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
        """This surface after the rigid motion ``world = axes @ p + origin``.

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
        s, s_u, s_v, s_uv = _rational(*self._local_sums(u, v))
        normals = unit_normals(s_u, s_v, s_uv, _side(u, self.knots_u, self.degree_u),
                               _side(v, self.knots_v, self.degree_v))
        return s, normals

    def derivatives_at(self, u, v):
        """``(S_u, S_v)`` at scattered parameter pairs, each ``(len(u), 3)``.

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
        _, s_u, s_v, _ = _rational(*self._local_sums(u, v))
        return s_u, s_v

    def area_elements(self, u, v) -> np.ndarray:
        """``|S_u x S_v|`` on the grid ``u x v`` (the surface's area density).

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


def _rational(a, a_u, a_v, a_uv):
    """Rational point and first derivatives from homogeneous ones (weight last)."""
    w, w_u, w_v, w_uv = a[..., 3:], a_u[..., 3:], a_v[..., 3:], a_uv[..., 3:]
    s = a[..., :3] / w
    s_u = (a_u[..., :3] - w_u * s) / w
    s_v = (a_v[..., :3] - w_v * s) / w
    s_uv = (a_uv[..., :3] - w_uv * s - w_u * s_v - w_v * s_u) / w
    return s, s_u, s_v, s_uv


class GridEvaluator:
    """Evaluate many surfaces that share knots, degrees and a parameter grid.

    The basis matrices are computed once. When the weights are shared and
    separable, ``w[i, j] = a[i] * b[j]`` (true of strands, spheres, tori and
    every surface of revolution), the rational surface factors exactly into
    rational bases, ``S = sum R_i(u) R_j(v) P_ij`` with
    ``R_i = N_i a_i / sum_k N_k a_k``: no homogeneous coordinate and no
    division per point, and the contraction runs in the output's dtype
    (float32 GEMMs for a float32 ``out``). Other weights go through the
    homogeneous form with the weight divided out at the end. Either way a
    block of surfaces takes two GEMMs (v first, with ``kron(R_v^T, I_3)`` so
    that x, y, z come out interleaved, then ``R_u`` surface by surface).

    Parameters
    ----------
    knots_u, knots_v : array_like
        Full knot vectors of lengths ``n_u + degree_u + 1`` and ``n_v + degree_v + 1``.
    degree_u, degree_v : int
        Degrees.
    u, v : (m_u,), (m_v,) array_like
        The parameter grid, inside the knot domains.
    n_u, n_v : int
        Control points per surface in u and v.

    Examples
    --------
    >>> import numpy as np
    >>> from hairvtk.nurbs import circle, clamped_uniform_knots
    >>> grid = GridEvaluator(clamped_uniform_knots(3, 2), circle().knots, 2, 2,
    ...                      np.linspace(0, 1, 5), np.linspace(0, 1, 8), n_u=3, n_v=9)
    >>> grid.shape, grid.basis_u.shape
    ((5, 8), (5, 3))
    """

    def __init__(self, knots_u, knots_v, degree_u, degree_v, u, v, *, n_u: int, n_v: int):
        self.n_u = n_u = check_int(n_u, "n_u", minimum=2)
        self.n_v = n_v = check_int(n_v, "n_v", minimum=2)
        self.degree_u = check_degree(degree_u, n_u, "degree_u")
        self.degree_v = check_degree(degree_v, n_v, "degree_v")
        self.knots_u = validate_knots(knots_u, self.degree_u, n_u, "knots_u")
        self.knots_v = validate_knots(knots_v, self.degree_v, n_v, "knots_v")
        self.u = check_parameters(u, self.knots_u, self.degree_u, "u")
        self.v = check_parameters(v, self.knots_v, self.degree_v, "v")
        self._bu, self._dbu = basis_matrices(self.knots_u, self.degree_u, self.u)
        self._bv, self._dbv = basis_matrices(self.knots_v, self.degree_v, self.v)
        self._u_side = _side(self.u, self.knots_u, self.degree_u)
        self._v_side = _side(self.v, self.knots_v, self.degree_v)

    @property
    def shape(self) -> tuple[int, int]:
        """Grid size ``(len(u), len(v))``."""
        return self.u.size, self.v.size

    @property
    def basis_u(self) -> np.ndarray:
        """Non-rational basis matrix in u, ``(len(u), n_u)``."""
        return self._bu

    def evaluate(self, control_points, weights, *, out, normals_out=None):
        """Fill ``out`` (and ``normals_out`` if given), each ``(n, len(u), len(v), 3)``.

        ``control_points`` may be a transposed view of an ``(n_u, n, n_v, 3)``
        buffer: the fast path then reads it without a copy. Only shapes are
        checked here (this is the strands' hot path); values are the caller's
        responsibility, as in :func:`evaluate_surfaces`, which checks them.

        Parameters
        ----------
        control_points : (n, n_u, n_v, 3) ndarray
            Euclidean control nets.
        weights : (n_u, n_v) or (n, n_u, n_v) ndarray
            Positive weights, shared or per surface.
        out : (n, len(u), len(v), 3) float ndarray
            Points, written in place.
        normals_out : (n, len(u), len(v), 3) float ndarray, optional
            Unit normals ``S_u x S_v``, written in place.

        Returns
        -------
        out : (n, len(u), len(v), 3) ndarray

        Examples
        --------
        >>> import numpy as np
        >>> from hairvtk.nurbs import circle, clamped_uniform_knots
        >>> grid = GridEvaluator(clamped_uniform_knots(2, 1), circle().knots, 1, 2,
        ...                      [0.0, 1.0], [0.0, 0.25, 0.5], n_u=2, n_v=9)
        >>> nets = np.stack([circle().control_points, circle().control_points + [0, 0, 1]])
        >>> weights = np.tile(circle().weights, (2, 1))
        >>> out, normals = np.empty((1, 2, 3, 3)), np.empty((1, 2, 3, 3))
        >>> np.round(grid.evaluate(nets[None], weights, out=out, normals_out=normals)[0, 1], 12)
        array([[ 1.,  0.,  1.],
               [ 0.,  1.,  1.],
               [-1.,  0.,  1.]])
        >>> np.round(normals[0, 0], 12) + 0.0  # the tube's normals S_u x S_v point inward
        array([[-1.,  0.,  0.],
               [ 0., -1.,  0.],
               [ 1.,  0.,  0.]])
        """
        n = control_points.shape[0] if np.ndim(control_points) == 4 else -1
        if n < 0 or control_points.shape[1:] != (self.n_u, self.n_v, 3):
            raise ValueError(f"control_points must have shape (n, {self.n_u}, {self.n_v}, 3), "
                             f"got {np.shape(control_points)}")
        if np.shape(weights) not in ((self.n_u, self.n_v), (n, self.n_u, self.n_v)):
            raise ValueError(f"weights must have shape ({self.n_u}, {self.n_v}) or "
                             f"({n}, {self.n_u}, {self.n_v}), got {np.shape(weights)}")
        shape = (n, *self.shape, 3)
        for name, array in (("out", out), ("normals_out", normals_out)):
            if array is not None and np.shape(array) != shape:
                raise ValueError(f"{name} must have shape {shape}, got {np.shape(array)}")
        factors = _separable(weights) if weights.ndim == 2 else None
        if factors is None:
            self._evaluate_homogeneous(control_points, weights, out, normals_out)
        elif out.flags.c_contiguous:
            self._evaluate_separable(control_points, *factors, out, normals_out)
        else:  # the GEMMs write through reshaped views, which need a C-contiguous target
            target = np.empty(out.shape, dtype=out.dtype)
            self._evaluate_separable(control_points, *factors, target, normals_out)
            np.copyto(out, target)
        return out

    # -- separable weights: rational bases, real GEMMs in the output dtype --------------

    def _rational_bases(self, a, b, dtype):
        def rational(n, dn, w):
            total, d_total = n @ w, dn @ w
            r = n * w / total[:, None]
            dr = (dn * w - r * d_total[:, None]) / total[:, None]
            return r, dr

        ru, dru = rational(self._bu, self._dbu, a)
        rv, drv = rational(self._bv, self._dbv, b)
        eye = np.eye(3)
        # Kronecker factors kron(R_v^T, I_3): columns (b, k), so a GEMM writes xyz interleaved.
        k_points = np.einsum("bj,kl->jkbl", rv, eye).reshape(self.n_v * 3, -1)
        cast = lambda m: np.ascontiguousarray(m, dtype=dtype)  # noqa: E731
        return cast(ru), cast(dru), cast(rv), cast(drv), cast(k_points)

    def _points_block(self, block, out_block, ru, k_points, scratch):
        """Points of a block of surfaces on the separable path, written into ``out_block``.

        ``block`` is ``(c, n_u, n_v, 3)`` in the output's dtype, either C-contiguous or
        a view of a ring-major ``(n_u, n, n_v, 3)`` buffer; ``out_block`` is a
        C-contiguous ``(c, m_u, m_v, 3)``. v first: one GEMM with
        ``kron(R_v^T, I_3)`` gives ``T = (c, n_u, m_v * 3)`` with x, y, z already
        interleaved; then ``R_u @ T[s]`` for every surface, straight into ``out``.
        """
        c, n_u = block.shape[:2]
        m_u, m_v = self.shape
        rows = block.reshape(c, n_u, -1)  # a view: (n_v, 3) are adjacent in both layouts
        target = out_block.reshape(c, m_u, m_v * 3)
        size = c * n_u * m_v * 3
        if rows.flags.c_contiguous:
            t = scratch[:size].reshape(c, n_u, m_v * 3)
            np.matmul(rows.reshape(c * n_u, -1), k_points, out=t.reshape(c * n_u, m_v * 3))
            np.matmul(ru, t, out=target)
        else:  # ring-major: n_u GEMMs of (c, n_v * 3) rows, T kept ring-major too
            t = scratch[:size].reshape(n_u, c, m_v * 3)
            np.matmul(rows.transpose(1, 0, 2), k_points, out=t)
            np.matmul(ru, t.transpose(1, 0, 2), out=target)

    def _evaluate_separable(self, control_points, a, b, out, normals_out):
        n = control_points.shape[0]
        m_u, m_v = self.shape
        n_u, n_v = self.n_u, self.n_v
        dtype = out.dtype
        ru, dru, rv, drv, k_points = self._rational_bases(a, b, dtype)
        if control_points.dtype != dtype:
            control_points = control_points.astype(dtype)
        points_scratch = np.empty(POINTS_CHUNK * n_u * m_v * 3, dtype=dtype)
        if normals_out is None:
            for start in range(0, n, POINTS_CHUNK):  # small blocks: T stays in cache
                stop = min(start + POINTS_CHUNK, n)
                self._points_block(control_points[start:stop], out[start:stop], ru, k_points,
                                   points_scratch)
            return
        # flat scratch for the derivatives, reused by every block
        r_both = np.vstack([ru, dru])  # (2 m_u, n_u)
        rv_t, drv_t = np.ascontiguousarray(rv.T), np.ascontiguousarray(drv.T)
        block_size = min(CHUNK, n)
        planes_buffer = np.empty(3 * n_u * block_size * n_v, dtype=dtype)
        grid_buffers = np.empty((3, 3 * m_u * block_size * m_v), dtype=dtype)
        tmp_buffer = np.empty(m_u * block_size * m_v, dtype=dtype)
        tolerance = _degenerate_tolerance(dtype)

        for start in range(0, n, CHUNK):  # blocks of surfaces, not single ones
            stop = min(start + CHUNK, n)
            c = stop - start
            block = control_points[start:stop]  # (c, n_u, n_v, 3)
            for first in range(start, stop, POINTS_CHUNK):
                last = min(first + POINTS_CHUNK, stop)
                self._points_block(control_points[first:last], out[first:last], ru, k_points,
                                   points_scratch)
            # Derivatives component by component on contiguous planes (a, s, b). Views of
            # the flat buffers stay contiguous for a short last block, so every reshape
            # below is a view and every GEMM writes in place.
            p = planes_buffer[: 3 * n_u * c * n_v].reshape(3, n_u, c, n_v)
            np.copyto(p, block.transpose(3, 1, 0, 2))
            su, sv, nrm = (grid_buffers[i, : 3 * m_u * c * m_v].reshape(3, m_u, c, m_v)
                           for i in range(3))
            scratch = tmp_buffer[: m_u * c * m_v].reshape(m_u, c, m_v)
            for k in range(3):
                both = (r_both @ p[k].reshape(n_u, c * n_v)).reshape(2 * m_u * c, n_v)
                np.matmul(both[: m_u * c], drv_t, out=sv[k].reshape(m_u * c, m_v))
                np.matmul(both[m_u * c:], rv_t, out=su[k].reshape(m_u * c, m_v))
            bad, inverse = _cross_inverse_length(su, sv, nrm, scratch, tolerance)
            nrm *= inverse  # contiguous planes
            # (a, s, b) planes to strand-major (s, a, b) with contiguous runs of m_v, in the
            # s_u scratch (no longer needed); then one strided pass per component.
            by_strand = su.reshape(3, c, m_u, m_v)
            np.copyto(by_strand, nrm.transpose(0, 2, 1, 3))
            for k in range(3):
                np.copyto(normals_out[start:stop, ..., k], by_strand[k])
            if np.any(bad):  # degenerate points (poles): resolve exactly, surface by surface
                hit = start + np.unique(np.nonzero(bad)[1])
                fixed = np.empty((hit.size, m_u, m_v, 3))
                self._evaluate_homogeneous(control_points[hit], np.outer(a, b),
                                           np.empty_like(fixed), fixed)
                normals_out[hit] = fixed

    # -- general weights: homogeneous coordinates, divide at the end -----------------------

    def _evaluate_homogeneous(self, control_points, weights, out, normals_out):
        """Homogeneous form: ``[w P, w]`` contracted with the bases, the weight divided out.

        Per block of surfaces, v first: one GEMM of the ``(c n_u, n_v 4)`` homogeneous
        rows with ``kron(B_v^T, I_4)`` (``[B_v; B_v']`` with normals), then
        ``B_u @ T[s]`` (``[B_u; B_u']``) for every surface. The grid comes out
        as ``(c, rows_u, rows_v, 4)``, so the division reads and writes
        contiguous memory. Always float64, whatever ``out``'s dtype.
        """
        n = control_points.shape[0]
        m_u, m_v = self.shape
        n_u, n_v = self.n_u, self.n_v
        with_normals = normals_out is not None
        b_u = np.vstack([self._bu, self._dbu]) if with_normals else self._bu  # (rows_u, n_u)
        b_v = np.vstack([self._bv, self._dbv]) if with_normals else self._bv  # (rows_v, n_v)
        rows_u, rows_v = b_u.shape[0], b_v.shape[0]
        k_homogeneous = np.einsum("bj,kl->jkbl", b_v, np.eye(4)).reshape(n_v * 4, rows_v * 4)
        block_size = min(CHUNK if with_normals else POINTS_CHUNK, n)
        h = np.empty((block_size, n_u, n_v, 4))
        t = np.empty((block_size, n_u, rows_v * 4))
        grid = np.empty((block_size, rows_u, rows_v, 4))
        for start in range(0, n, block_size):
            stop = min(start + block_size, n)
            c = stop - start
            hb, tb, gb = h[:c], t[:c], grid[:c]
            w = weights[None] if weights.ndim == 2 else weights[start:stop]
            # Component by component: each call is one long strided loop, where
            # broadcasting over a trailing axis of 3 would loop 3 elements at a time.
            block = control_points[start:stop]
            for k in range(3):
                np.multiply(block[..., k], w, out=hb[..., k])
            hb[..., 3] = w
            np.matmul(hb.reshape(c * n_u, n_v * 4), k_homogeneous,
                      out=tb.reshape(c * n_u, rows_v * 4))
            np.matmul(b_u, tb, out=gb.reshape(c, rows_u, rows_v * 4))
            a = gb[:, :m_u, :m_v]
            for k in range(3):
                np.divide(a[..., k], a[..., 3], out=out[start:stop, ..., k])
            if with_normals:
                s, s_u, s_v, s_uv = _rational(a, gb[:, m_u:, :m_v], gb[:, :m_u, m_v:],
                                              gb[:, m_u:, m_v:])
                shape = s_u.shape[:-1]
                normals_out[start:stop] = unit_normals(
                    s_u, s_v, s_uv,
                    np.broadcast_to(self._u_side[None, :, None], shape),
                    np.broadcast_to(self._v_side[None, None, :], shape),
                )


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
    return _rational(_grid(u0, v0, h), _grid(u1, v0, h), _grid(u0, v1, h), _grid(u1, v1, h))


def grid_normals(homogeneous, knots_u, knots_v, degree_u, degree_v, u, v):
    """Unit normals ``(..., len(u), len(v), 3)`` of surfaces sharing knots, on the grid ``u x v``.

    ``homogeneous`` is ``(..., n_u, n_v, 4)`` (weight last). Degenerate points
    take their limit from inside the domain (:func:`unit_normals`). Summed in
    a fixed order, so each surface's normals depend on its own net only.
    """
    _, s_u, s_v, s_uv = _grid_derivatives(homogeneous, knots_u, knots_v, degree_u, degree_v, u, v)
    shape = s_u.shape[:-1]
    u_side = np.broadcast_to(_side(u, knots_u, degree_u)[:, None], shape)
    v_side = np.broadcast_to(_side(v, knots_v, degree_v)[None, :], shape)
    return unit_normals(s_u, s_v, s_uv, u_side, v_side)


def _degenerate_tolerance(dtype) -> float:
    """Relative size of ``|S_u x S_v|`` below which a fast-path normal is recomputed.

    ``1e-10`` for float64; at lower precision the rounding noise of a vanishing
    derivative is larger, so the threshold grows with the machine epsilon
    (``1.2e-3`` for float32). Points under it are recomputed exactly, in float64,
    by the homogeneous path, so a generous threshold costs time, never accuracy.
    """
    return max(1e-10, 1e4 * float(np.finfo(dtype).eps))


def _cross_inverse_length(s_u, s_v, normals, tmp, tolerance):
    """``normals = s_u x s_v`` on component planes, and ``1 / |s_u x s_v|``.

    ``s_u``, ``s_v`` and ``normals`` are ``(3, ...)`` (x, y, z planes, so every
    operation runs on contiguous memory); ``tmp`` is scratch of shape ``(...)``
    and receives the inverse lengths. Returns ``(bad, inverse)``: a point is
    flagged ``bad`` when ``|s_u x s_v| <= tolerance * max |s_u x s_v|`` over
    the block (at a pole the cross product is rounding noise, far below the
    block's largest normal); its inverse length is 1. The test is cheap (one
    reduction) and may flag more than the poles (a tiny surface next to big
    ones); flagged surfaces are recomputed exactly, so that costs time only.
    """
    for k, (i, j) in enumerate(((1, 2), (2, 0), (0, 1))):
        np.multiply(s_u[i], s_v[j], out=normals[k])
        np.multiply(s_u[j], s_v[i], out=tmp)
        normals[k] -= tmp
    length = np.einsum("k...,k...->...", normals, normals, out=tmp)
    bad = length <= (tolerance * tolerance) * length.max(initial=0.0)
    length[bad] = 1.0
    np.sqrt(length, out=length)
    np.reciprocal(length, out=length)
    return bad, length


def _separable(weights):
    """``(a, b)`` with ``weights == outer(a, b)`` to rounding, else ``None``."""
    a = weights[:, 0] / weights[0, 0]
    b = weights[0, :]
    if np.allclose(np.outer(a, b), weights, rtol=1e-13, atol=0):
        return a, b
    return None


def evaluate_surfaces(control_points, weights, knots_u, knots_v, degree_u, degree_v, u, v, *,
                      out=None, dtype=None, normals: bool = False):
    """Evaluate many NURBS surfaces that share knots, degrees and parameters.

    This is the hot path for hair: every strand is one surface. The basis
    matrices are built once (:class:`GridEvaluator`) and each block of
    surfaces is contracted with them in two GEMMs, v then u. Shared weights
    that factor as ``outer(a, b)`` (strands, spheres, tori) fold into
    rational bases, so the GEMMs run in ``out``'s dtype with no division;
    other weights use the homogeneous net ``[w P, w]`` in float64 and divide
    the weight out while writing the result.

    Parameters
    ----------
    control_points : (n_surfaces, n_u, n_v, 3) array_like
        Euclidean control nets.
    weights : (n_u, n_v) or (n_surfaces, n_u, n_v) array_like
        Positive weights, shared or per surface.
    knots_u, knots_v : array_like
        Full knot vectors of lengths ``n_u + degree_u + 1`` and ``n_v + degree_v + 1``.
    degree_u, degree_v : int
        Degrees.
    u, v : (m_u,), (m_v,) array_like
        Parameters of the grid, inside the knot domains.
    out : (n_surfaces, m_u, m_v, 3) ndarray, optional
        Where to write the points (any float dtype, float32 included).
    dtype : numpy dtype, default: float64
        Dtype of a newly allocated ``out``.
    normals : bool, default: False
        Also return unit normals ``S_u x S_v`` (same shape and dtype).

    Returns
    -------
    points : (n_surfaces, m_u, m_v, 3) ndarray
        Or ``(points, normals)`` when ``normals=True``.

    Examples
    --------
    >>> import numpy as np
    >>> from hairvtk.nurbs import circle, clamped_uniform_knots
    >>> ring = circle(1.0).control_points
    >>> nets = np.stack([ring + [0, 0, z] for z in (0.0, 1.0, 2.0)])[None]  # one tube
    >>> weights = np.tile(circle().weights, (3, 1))
    >>> pts = evaluate_surfaces(nets, weights, clamped_uniform_knots(3, 2), circle().knots,
    ...                         2, 2, [0.0, 0.5, 1.0], [0.0, 0.25])
    >>> pts.shape
    (1, 3, 2, 3)
    >>> np.round(pts[0, 1], 12)
    array([[1., 0., 1.],
           [0., 1., 1.]])
    """
    control_points = check_array(control_points, "control_points", shape=(None, None, None, 3))
    n_surfaces, n_u, n_v, _ = control_points.shape
    if n_u < 2 or n_v < 2:
        raise ValueError(f"control_points must be at least 2 x 2 per surface, got {n_u} x {n_v}")
    weights = check_array(weights, "weights")
    if weights.ndim == 3:
        weights = check_weights(weights, (n_surfaces, n_u, n_v))
    else:
        weights = check_weights(weights, (n_u, n_v))
    evaluator = GridEvaluator(knots_u, knots_v, degree_u, degree_v, u, v, n_u=n_u, n_v=n_v)
    shape = (n_surfaces, *evaluator.shape, 3)
    out = _output(out, shape, dtype, "out")
    normals_out = _output(None, shape, out.dtype, "normals_out") if normals else None
    evaluator.evaluate(control_points, weights, out=out, normals_out=normals_out)
    return (out, normals_out) if normals else out


def _float_dtype(dtype, name="dtype") -> np.dtype:
    """``dtype`` as a numpy floating dtype, or raise naming ``name``."""
    try:
        result = np.dtype(dtype)
    except TypeError:
        raise TypeError(f"{name} must be a float dtype, got {dtype!r}") from None
    if result.kind != "f":
        raise TypeError(f"{name} must be a float dtype, got {result}")
    return result


def _output(out, shape, dtype, name):
    """A new array of ``shape`` and ``dtype`` (float64 by default), or ``out`` checked."""
    if dtype is not None:
        dtype = _float_dtype(dtype)
    if out is None:
        return np.empty(shape, dtype=np.float64 if dtype is None else dtype)
    if not isinstance(out, np.ndarray):
        raise TypeError(f"{name} must be a numpy array, got {type(out).__name__}")
    if out.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got {out.shape}")
    if out.dtype.kind != "f":
        raise TypeError(f"{name} must have a float dtype, got {out.dtype}")
    if dtype is not None and dtype != out.dtype:
        raise ValueError(f"dtype must match {name}.dtype = {out.dtype}, got {dtype}")
    if not out.flags.writeable:
        raise ValueError(f"{name} must be writeable, got a read-only array of shape {out.shape}")
    return out
