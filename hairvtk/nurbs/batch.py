"""Many tensor-product NURBS surfaces sharing knots and parameters, evaluated in blocks.

:class:`GridEvaluator` evaluates surfaces of one layout (a groom's tubes)
on one parameter grid, the basis matrices made once and contracted with
every block's control nets (BLAS); :func:`evaluate_surfaces` is it in one
call. The single surface, the rational derivatives and the unit normals are
in :mod:`hairvtk.nurbs.surface`.
"""

from __future__ import annotations

import numpy as np

from .._checks import check_array, check_int
from ._validate import check_degree, check_weights
from .basis import basis_matrices
from .knots import check_parameters, validate_knots
from .surface import rational_derivatives, span_side, unit_normals

#: Strands per BLAS block in :func:`evaluate_surfaces`: large enough for fast
#: GEMMs, small enough that the temporaries stay in cache.
CHUNK = 128

#: Strands per block for the points of the separable path (its intermediate is
#: ``n_u x 3 m_v`` per strand and stays in L1/L2 at this size).
POINTS_CHUNK = 32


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
        self._u_side = span_side(self.u, self.knots_u, self.degree_u)
        self._v_side = span_side(self.v, self.knots_v, self.degree_v)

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
        tolerance = degenerate_tolerance(dtype)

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
                s, s_u, s_v, s_uv = rational_derivatives(a, gb[:, m_u:, :m_v], gb[:, :m_u, m_v:],
                                              gb[:, m_u:, m_v:])
                shape = s_u.shape[:-1]
                normals_out[start:stop] = unit_normals(
                    s_u, s_v, s_uv,
                    np.broadcast_to(self._u_side[None, :, None], shape),
                    np.broadcast_to(self._v_side[None, None, :], shape),
                )


def degenerate_tolerance(dtype) -> float:
    """Relative size of ``|S_u x S_v|`` below which a fast-path normal is recomputed.

    ``1e-10`` for float64; at lower precision the rounding noise of a vanishing
    derivative is larger, so the threshold grows with the machine epsilon
    (``1.2e-3`` for float32). Points under it are recomputed exactly, in float64,
    by the homogeneous path, so a generous threshold costs time, never accuracy.

    Parameters
    ----------
    dtype : numpy dtype
        The evaluation's float type.

    Returns
    -------
    float
        The threshold, relative to the largest ``|S_u x S_v|`` of the block.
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
