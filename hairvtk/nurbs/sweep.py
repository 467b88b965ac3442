"""Swept sections: NURBS surfaces whose every row of control points is one planar curve moved.

A strand is a tensor-product surface whose control row ``i`` is the section
curve's control points ``(x_j, y_j)`` placed in a frame,
``P_ij = c_i + x_j f_i + y_j g_i``, with the section's weights ``w_j`` on
every row. The surface is linear in its control points, so it factors
exactly (no approximation, only a different order of the same sums)::

    S(u, v)   = C(u) + X(v) F(u) + Y(v) G(u)
    S_u       = C'(u) + X F'(u) + Y G'(u)
    S_v       = X'(v) F(u) + Y'(v) G(u)
    S_u x S_v = X' (C' x F) + Y' (C' x G) + X X' (F' x F) + X Y' (F' x G)
                + Y X' (G' x F) + Y Y' (G' x G)

where ``C = sum N_i c_i`` (``F``, ``G`` likewise) are curves in ``u`` and
``(X, Y)`` is the rational section curve itself. The general path
(:class:`hairvtk.nurbs.GridEvaluator`) contracts the full ``n_u x n_v`` net
for every point and forms ``S_u x S_v`` point by point; here the net is
contracted once per ``u`` sample (9 numbers a ring instead of 27) by the
``u`` basis's band, and the points and the unnormalized normals are these
few terms times fixed ``len(v)`` tables: for each coordinate plane, one
sparse product of the tables with the terms (:func:`hairvtk.nurbs.exact.band_matrix`:
each output summed in one fixed order, no BLAS, so a surface's bits do not
depend on the block, the threads or the CPU's BLAS kernel).
"""

from __future__ import annotations

import numpy as np

from .._checks import check_int
from ._validate import check_degree, homogeneous
from .basis import local_basis
from .batch import degenerate_tolerance
from .curve import NurbsCurve
from .exact import band_matrix, matmul
from .knots import check_parameters, validate_knots
from .surface import grid_normals

#: Surfaces per block (a block's planes stay in the L2 cache, and the copies into the
#: interleaved output stay fast: 0.6-0.7 ns a value up to 128 surfaces of 20 x 20, 2-3 at 256).
BLOCK = 64
#: Surfaces per span: a span's curves and terms (scratch made once per call) stay in the
#: cache, which is faster than all at once into fresh memory (``scripts/bench.py``).
SPAN = 1024

#: Rows of a frame: ``f`` (x, y, z), ``g`` (x, y, z), ``c`` (x, y, z).
FRAME_ROWS = 9
#: Grid points of degenerate surfaces the general path recomputes in one call: its float64
#: working arrays (about 250 bytes a point) stay bounded however many surfaces need it.
GENERAL_POINTS = 1 << 16


class SweepEvaluator:
    """Points and unit normals of many swept-section surfaces on one ``(u, v)`` grid.

    Parameters
    ----------
    section : NurbsCurve
        The section, a curve in the ``z = 0`` plane (its ``x`` and ``y`` are
        used); row ``i`` of every surface is this curve in the frame ``i``.
    knots_u : array_like
        Knot vector in ``u`` (non-rational: every row has the same weights).
    degree_u : int
    n_u : int
        Rows (frames) per surface.
    u, v : array_like
        Sample parameters along (``u``) and around (``v``, the section's).

    Examples
    --------
    >>> import numpy as np
    >>> from hairvtk.nurbs import circle, clamped_uniform_knots
    >>> sweep = SweepEvaluator(circle(), clamped_uniform_knots(2, 1), 1, 2,
    ...                        [0.0, 1.0], [0.0, 0.25])
    >>> frames = np.zeros((2, 9, 1))  # one straight unit tube along z, from 0 to 1
    >>> frames[:, 0, 0] = 1.0        # f = x
    >>> frames[:, 4, 0] = 1.0        # g = y
    >>> frames[1, 8, 0] = 1.0        # c = (0, 0, 1) at the top
    >>> out, normals = np.empty((1, 2, 2, 3)), np.empty((1, 2, 2, 3))
    >>> np.round(sweep.evaluate(frames, out=out, normals_out=normals)[0, 1], 12) + 0.0
    array([[1., 0., 1.],
           [0., 1., 1.]])
    >>> np.round(normals[0, 0], 12) + 0.0  # S_u x S_v: inward for a counter-clockwise section
    array([[-1.,  0.,  0.],
           [ 0., -1.,  0.]])
    """

    def __init__(self, section: NurbsCurve, knots_u, degree_u: int, n_u: int, u, v):
        if not isinstance(section, NurbsCurve):
            raise TypeError(f"section must be a NurbsCurve, got {type(section).__name__}")
        points = section.control_points
        if points.shape[1] not in (2, 3):
            raise ValueError(f"section must be a curve in the z = 0 plane, got control points "
                             f"of shape {points.shape}")
        if points.shape[1] == 3 and np.any(points[:, 2] != 0):
            raise ValueError(f"section must be a curve in the z = 0 plane, got control points "
                             f"with z in [{points[:, 2].min():g}, {points[:, 2].max():g}]")
        self.section = section
        self.n_u = n_u = check_int(n_u, "n_u", minimum=2)
        self.degree_u = check_degree(degree_u, n_u, "degree_u")
        self.knots_u = validate_knots(knots_u, self.degree_u, n_u, "knots_u")
        self.u = check_parameters(u, self.knots_u, self.degree_u, "u")
        self.v = check_parameters(v, section.knots, section.degree, "v")
        self._local = local_basis(self.knots_u, self.degree_u, self.u)  # the u basis's band
        xy, dxy = section.evaluate(self.v)[:, :2], section.derivative(self.v)[:, :2]
        x, y, dx, dy = xy[:, 0], xy[:, 1], dxy[:, 0], dxy[:, 1]
        self._section_xy = (x, y)
        eye = np.eye(3)
        # Normals: the six cross products times X', Y', X X', X Y', Y X', Y Y'.
        self._normal_table = np.stack([dx, dy, x * dx, x * dy, y * dx, y * dy])
        # The full net's weights, for degenerate points only.
        self._weights = np.tile(section.weights, (n_u, 1))
        self._section_map = np.concatenate([
            np.kron(section.control_points[:, 0][None, :], eye),
            np.kron(section.control_points[:, 1][None, :], eye),
            np.kron(np.ones((1, len(section.weights))), eye),
        ])  # [f, g, c] -> the row's control points, xyz interleaved
        self._cast = {}

    @property
    def shape(self) -> tuple[int, int]:
        """Grid size ``(len(u), len(v))``."""
        return self.u.size, self.v.size

    def control_nets(self, frames) -> np.ndarray:
        """The equivalent control nets ``(n, n_u, n_v, 3)`` of ``frames`` ``(n_u, 9, n)``.

        Parameters
        ----------
        frames : (n_u, 9, n) ndarray
            Each ring's frame and centre, rows ``[f | g | c]``, for ``n`` strands.

        Returns
        -------
        (n, n_u, n_v, 3) ndarray
            The full control nets of the strands.
        """
        frames = np.asarray(frames)
        nets = matmul(frames.transpose(2, 0, 1), self._section_map.astype(frames.dtype))
        return nets.reshape(frames.shape[2], self.n_u, -1, 3)

    def _tables(self, dtype):
        """The ``v`` tables as sparse matrices, and the ``u`` band's values, in ``dtype``.

        Points: row ``(k, j)`` of a ``(3 len(v), 9)`` matrix takes coordinate
        ``k`` of ``F, G, C`` times ``X_j, Y_j, 1``; normals: of a
        ``(3 len(v), 18)`` one, coordinate ``k`` of the six cross terms times
        ``X', Y', X X', X Y', Y X', Y Y'`` at ``v_j``.
        """
        if dtype not in self._cast:
            x, y = self._section_xy
            points = _plane_matrix(np.stack([x, y, np.ones_like(x)]), dtype)
            normals = _plane_matrix(self._normal_table, dtype)
            self._cast[dtype] = (points, normals, np.asarray(self._local[1], dtype),
                                 np.asarray(self._local[2], dtype))
        return self._cast[dtype]

    def evaluate(self, frames, *, out, normals_out=None, progress=None):
        """Fill ``out`` (and ``normals_out``), each ``(n, len(u), len(v), 3)``, from the frames.

        Parameters
        ----------
        frames : (n_u, 9, n) ndarray
            Row frames on planar rows: ``frames[i, 0:3]`` is ``f_i``,
            ``frames[i, 3:6]`` is ``g_i`` and ``frames[i, 6:9]`` is ``c_i``,
            for each of the ``n`` surfaces (the layout ring-by-ring code
            builds without a transpose).
        out : (n, len(u), len(v), 3) float ndarray
            Points, written in place; its dtype is the arithmetic's.
        normals_out : (n, len(u), len(v), 3) float ndarray, optional
            Unit normals ``S_u x S_v``, written in place. Where ``S_u x S_v``
            vanishes (to rounding, relative to the surface's own largest), the
            surface is evaluated again by the general path, which takes the
            limit (see :func:`hairvtk.nurbs.unit_normals`).
        progress : callable, optional
            Called with the number of surfaces done after each span of :data:`SPAN`.

        Returns
        -------
        out : (n, len(u), len(v), 3) ndarray
        """
        if np.ndim(frames) != 3 or frames.shape[:2] != (self.n_u, FRAME_ROWS):
            raise ValueError(f"frames must have shape ({self.n_u}, {FRAME_ROWS}, n), "
                             f"got {np.shape(frames)}")
        n = frames.shape[2]
        shape = (n, *self.shape, 3)
        for name, array in (("out", out), ("normals_out", normals_out)):
            if array is not None and np.shape(array) != shape:
                raise ValueError(f"{name} must have shape {shape}, got {np.shape(array)}")
        targets = [a if a is None or a.flags.c_contiguous else np.empty(a.shape, a.dtype)
                   for a in (out, normals_out)]
        self._evaluate(frames, *targets, progress)
        for given, target in zip((out, normals_out), targets):
            if given is not None and given is not target:
                np.copyto(given, target)
        return out

    def _evaluate(self, frames, out, normals_out, progress):
        """In :mod:`hairvtk.nurbs.exact`'s fixed order: no BLAS, nothing shared between surfaces.

        Span by span of :data:`SPAN` surfaces, into scratch made once per
        call: ``F, G, C`` and their ``u`` derivatives at every ``u`` by the
        basis's band, and the normal's six cross terms, for all the span's
        surfaces at once; then block by block of :data:`BLOCK` surfaces, the
        coordinate planes ``(v, rows)`` of the points ``C + X F + Y G`` and of
        the normals, each one sparse product of a table with the terms (long
        contiguous rows), copied into the interleaved output. Degenerate
        surfaces of the whole call are recomputed at the end, in one call of
        the general path (:data:`GENERAL_POINTS` grid points a call).
        """
        n = frames.shape[2]
        if n == 0:
            return
        m_u, m_v = self.shape
        dtype = out.dtype
        point_table, normal_table, values, d_values = self._tables(dtype)
        span = min(max(SPAN, 1), n)
        along = np.empty((m_u, FRAME_ROWS, span), dtype)  # F, G, C at each u
        curves = np.empty((FRAME_ROWS, span * m_u), dtype)  # ... as rows (surface, u)
        if normals_out is not None:
            d_curves = np.empty_like(curves)
            terms = np.empty((6, 3, span * m_u), dtype)
            scratch = np.empty(span * m_u, dtype)
        plane, tmp = np.empty((2, m_v, min(BLOCK, n) * m_u), dtype)
        tolerance2 = degenerate_tolerance(dtype) ** 2
        bad_strands = []
        for span_start in range(0, n, span):
            span_stop = min(span_start + span, n)
            s = span_stop - span_start
            part = np.ascontiguousarray(frames[:, :, span_start:span_stop], dtype=dtype)
            rows = slice(0, s * m_u)
            _rows(self._along(part, values, along[:, :, :s]), curves[:, rows])
            if normals_out is not None:
                _rows(self._along(part, d_values, along[:, :, :s]), d_curves[:, rows])
                _cross_terms(curves[:, rows], d_curves[:, rows], terms[:, :, rows],
                             scratch[rows])
            # blocks, each vectorized over its points
            for start in range(span_start, span_stop, BLOCK):
                stop = min(start + BLOCK, span_stop)
                c = stop - start
                r = c * m_u
                block = slice((start - span_start) * m_u, (stop - span_start) * m_u)
                p, q = plane[:, :r], tmp[:, :r]
                points = (point_table @ curves[:, block]).reshape(3, m_v, r)  # C + X F + Y G
                by_row = out[start:stop].reshape(r, m_v, 3)
                for k in range(3):
                    np.copyto(by_row[:, :, k], points[k].T)
                if normals_out is None:
                    continue
                normals = (normal_table @ terms[:, :, block].reshape(18, r)).reshape(3, m_v, r)
                length = np.multiply(normals[0], normals[0], out=p)
                for k in (1, 2):
                    np.multiply(normals[k], normals[k], out=q)
                    length += q
                # degenerate where |S_u x S_v| vanishes against the surface's own largest
                largest = np.repeat(length.max(axis=0).reshape(c, m_u).max(axis=1), m_u)
                if np.any(length.min(axis=0) <= tolerance2 * largest):
                    bad = length <= tolerance2 * largest
                    length[bad] = 1.0
                    bad_strands.append(start + np.unique(np.nonzero(bad)[1] // m_u))
                np.sqrt(length, out=length)
                np.reciprocal(length, out=length)
                by_row = normals_out[start:stop].reshape(r, m_v, 3)
                for k in range(3):
                    np.multiply(normals[k], length, out=q)
                    np.copyto(by_row[:, :, k], q.T)
            if progress is not None:
                progress(s)
        if bad_strands:  # degenerate points: the general path takes the limit, in float64
            hit = np.concatenate(bad_strands)
            step = max(1, GENERAL_POINTS // (m_u * m_v))
            for start in range(0, len(hit), step):  # over chunks of GENERAL_POINTS points
                chunk = hit[start:start + step]
                nets = self.control_nets(np.asarray(frames[:, :, chunk], dtype=np.float64))
                weights = np.broadcast_to(self._weights, nets.shape[:-1])
                normals_out[chunk] = grid_normals(homogeneous(nets, weights), self.knots_u,
                                                  self.section.knots, self.degree_u,
                                                  self.section.degree, self.u, self.v)

    def _along(self, frames, values, out):
        """``sum_t values[j, t] frames[columns[j, t]]`` into ``out`` ``(m_u, 9, n)``.

        ``frames`` is ``(n_u, 9, n)``.
        """
        columns = self._local[0]
        tmp = np.empty(frames.shape[1:], frames.dtype)
        for j in range(len(columns)):  # over the u samples, all surfaces at once
            np.multiply(frames[columns[j, 0]], values[j, 0], out=out[j])
            for t in range(1, columns.shape[1]):  # the (few) non-zero functions, in order
                np.multiply(frames[columns[j, t]], values[j, t], out=tmp)
                out[j] += tmp
        return out


def _plane_matrix(table, dtype):
    """A sparse ``(3 m_v, 3 t)`` matrix of ``table``.

    Row ``(k, j)`` is ``table[i, j]`` at column ``3 i + k``, for each ``i``.

    Times sources laid out ``(t, 3, rows)`` (source ``i``'s coordinate ``k`` at
    row ``3 i + k``), it gives the coordinate planes ``(3, m_v, rows)`` of
    ``sum_i table[i, v] source_i``, each summed in increasing ``i``.
    """
    t, m_v = table.shape
    sources = 3 * np.arange(t)
    columns = np.stack([sources + k for k in range(3) for _ in range(m_v)])
    values = np.concatenate([table.T] * 3)
    return band_matrix(columns, values, 3 * t, dtype)


def _rows(along, out):
    """Curves ``(m_u, 9, c)`` into contiguous planes ``out`` ``(9, c m_u)``.

    Rows in ``(surface, u)`` order.
    """
    m_u, rows, c = along.shape
    np.copyto(out.reshape(rows, c, m_u), along.transpose(1, 2, 0))
    return out


def _cross(a, b, out, tmp):
    """``out = a x b`` on planar ``(3, m)`` rows (``tmp``: ``(m,)`` scratch)."""
    for k, (i, j) in enumerate(((1, 2), (2, 0), (0, 1))):
        np.multiply(a[i], b[j], out=out[k])
        np.multiply(a[j], b[i], out=tmp)
        out[k] -= tmp


def _cross_terms(curves, d_curves, terms, tmp):
    """The cross products ``C' x F, C' x G, F' x F, F' x G, G' x F, G' x G``.

    On planar rows, into ``terms`` ``(6, 3, m)``.
    """
    f, g = curves[0:3], curves[3:6]
    d_f, d_g, d_c = d_curves[0:3], d_curves[3:6], d_curves[6:9]
    for t, (a, b) in enumerate(((d_c, f), (d_c, g), (d_f, f), (d_f, g), (d_g, f), (d_g, g))):
        _cross(a, b, terms[t], tmp)
    return terms
