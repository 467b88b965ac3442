"""Swept sections: NURBS surfaces whose every row of control points is one planar curve moved.

A strand is a tensor-product surface whose control row ``i`` is the section
curve's control points ``(x_j, y_j)`` placed in a frame,
``P_ij = c_i + x_j f_i + y_j g_i``, with the section's weights ``w_j`` on
every row. The surface is linear in its control points, so it factors
exactly (no approximation, only a different order of the same sums):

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
few terms times fixed ``len(v)`` tables, summed in one fixed order on
contiguous coordinate planes (:mod:`hairvtk.nurbs.exact`: no BLAS, so a
surface's bits do not depend on the block, the threads or the CPU's BLAS
kernel).
"""

from __future__ import annotations

import numpy as np

from .basis import local_basis
from .curve import NurbsCurve
from .knots import check_parameters, validate_knots
from ._validate import check_degree
from .._checks import check_int
from .exact import banded, matmul
from ._validate import homogeneous
from .surface import _degenerate_tolerance, grid_normals

#: Surfaces per block (a block's planes stay in the L2 cache, and the copies into the
#: interleaved output stay fast: 0.6-0.7 ns a value up to 128 surfaces of 20 x 20, 2-3 at 256).
BLOCK = 64

#: Rows of a frame: ``f`` (x, y, z), ``g`` (x, y, z), ``c`` (x, y, z).
FRAME_ROWS = 9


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
        # the section under v -> 1 - v: X even, Y odd (the circle), on samples symmetric in v
        lo, hi = section.knots[section.degree], section.knots[-section.degree - 1]
        scale = max(float(np.abs(xy).max(initial=0.0)), 1e-300)
        self._mirror = bool(
            np.allclose(self.v + self.v[::-1], lo + hi, rtol=0.0, atol=1e-14 * (hi - lo))
            and np.allclose(x[::-1], x, rtol=0.0, atol=1e-12 * scale)
            and np.allclose(y[::-1], -y, rtol=0.0, atol=1e-12 * scale))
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
        """The equivalent control nets ``(n, n_u, n_v, 3)`` of ``frames`` ``(n_u, 9, n)``."""
        frames = np.asarray(frames)
        nets = matmul(frames.transpose(2, 0, 1), self._section_map.astype(frames.dtype))
        return nets.reshape(frames.shape[2], self.n_u, -1, 3)

    def _tables(self, dtype):
        """The ``v`` tables in ``dtype``, split by the section's mirror (see :meth:`_evaluate`)."""
        if dtype not in self._cast:
            cast = lambda a: np.ascontiguousarray(a, dtype=dtype)[:, None]  # noqa: E731
            x, y = self._section_xy
            table = self._normal_table
            m_v = len(x)
            if self._mirror:  # on the first half of v: X, Y' even; Y, X' odd under v -> 1 - v
                h = (m_v + 1) // 2
                odd_rows = (0, 2, 5)  # X', X X', Y Y'
                x_h, y_h, table_h = x[:h].copy(), y[:h].copy(), table[:, :h].copy()
                if m_v % 2:  # the middle sample is its own mirror: its odd parts are 0
                    y_h[-1] = 0.0
                    table_h[list(odd_rows), -1] = 0.0
                points = ([(0, cast(x_h))], [(1, cast(y_h))])
                normals = ([(t, cast(table_h[t])) for t in (1, 3, 4)],
                           [(t, cast(table_h[t])) for t in odd_rows])
            else:
                h = m_v
                points = ([(0, cast(x)), (1, cast(y))], [])
                normals = ([(t, cast(table[t])) for t in range(6)], [])
            self._cast[dtype] = (h, points, normals, np.asarray(self._local[1], dtype),
                                 np.asarray(self._local[2], dtype))
        return self._cast[dtype]

    def evaluate(self, frames, *, out, normals_out=None):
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
        self._evaluate(frames, *targets)
        for given, target in zip((out, normals_out), targets):
            if given is not None and given is not target:
                np.copyto(given, target)
        return out

    def _evaluate(self, frames, out, normals_out):
        """In :mod:`hairvtk.nurbs.exact`'s fixed order: no BLAS, nothing shared between surfaces.

        ``F, G, C`` and their ``u`` derivatives at every ``u`` by the basis's
        band, and the normal's six cross terms, for all the surfaces of the
        call at once; then block by block of :data:`BLOCK` surfaces, each
        coordinate plane ``(v, rows)`` of the points ``C + X F + Y G`` and of
        the normals (long contiguous rows, which numpy runs fast), copied into
        the interleaved output. A section symmetric under ``v -> 1 - v`` (the
        circle: ``X`` even and ``Y`` odd) is evaluated on half its samples:
        the even part plus the odd part there, minus it at the mirror samples.
        """
        n = frames.shape[2]
        m_u, m_v = self.shape
        dtype = out.dtype
        h, point_terms, normal_terms, values, d_values = self._tables(dtype)
        frames = np.ascontiguousarray(frames, dtype=dtype)
        curves = _rows(self._along(frames, values), n * m_u)  # (9, n m_u), rows (surface, u)
        if normals_out is not None:
            d_curves = _rows(self._along(frames, d_values), n * m_u)
            terms = _cross_terms(curves, d_curves, np.empty((6, 3, n * m_u), dtype),
                                 np.empty(n * m_u, dtype))
        rows = min(BLOCK, n) * m_u
        scratch = np.empty((3, h, rows), dtype)
        plane, tmp = np.empty((2, m_v, rows), dtype)
        planes = np.empty((3, m_v, rows), dtype)
        tolerance2 = _degenerate_tolerance(dtype) ** 2
        bad_strands = []
        for start in range(0, n, BLOCK):  # blocks of surfaces, each vectorized over its points
            stop = min(start + BLOCK, n)
            c = stop - start
            r = c * m_u
            block = slice(start * m_u, stop * m_u)
            work, p, q = scratch[:, :, :r], plane[:, :r], tmp[:, :r]
            by_row = out[start:stop].reshape(r, m_v, 3)
            for k in range(3):  # C + X F + Y G, one coordinate plane at a time
                _combine(point_terms, (curves[k, block], curves[3 + k, block]),
                         curves[6 + k, block], p, work)
                np.copyto(by_row[:, :, k], p.T)
            if normals_out is None:
                continue
            normals = planes[:, :, :r]
            for k in range(3):  # the six terms times X', Y', X X', X Y', Y X', Y Y'
                _combine(normal_terms, terms[:, k, block], None, normals[k], work)
            length = np.multiply(normals[0], normals[0], out=p)
            for k in (1, 2):
                np.multiply(normals[k], normals[k], out=q)
                length += q
            # degenerate where |S_u x S_v| vanishes against the surface's own largest
            largest = length.max(axis=0).reshape(c, m_u).max(axis=1)
            bad = length <= tolerance2 * np.repeat(largest, m_u)
            if bad.any():
                length[bad] = 1.0
                bad_strands.append(start + np.unique(np.nonzero(bad)[1] // m_u))
            np.sqrt(length, out=length)
            np.reciprocal(length, out=length)
            by_row = normals_out[start:stop].reshape(r, m_v, 3)
            for k in range(3):
                np.multiply(normals[k], length, out=q)
                np.copyto(by_row[:, :, k], q.T)
        if bad_strands:  # degenerate points: the general path takes the limit, in float64
            hit = np.concatenate(bad_strands)
            nets = self.control_nets(np.asarray(frames[:, :, hit], dtype=np.float64))
            weights = np.broadcast_to(self._weights, nets.shape[:-1])
            normals_out[hit] = grid_normals(homogeneous(nets, weights), self.knots_u,
                                            self.section.knots, self.degree_u,
                                            self.section.degree, self.u, self.v)

    def _along(self, frames, values):
        """``sum_t values[j, t] frames[columns[j, t]]``: ``(m_u, 9, n)`` from ``(n_u, 9, n)``."""
        columns = self._local[0]
        out = np.empty((len(columns), *frames.shape[1:]), frames.dtype)
        tmp = np.empty(frames.shape[1:], frames.dtype)
        for j in range(len(columns)):  # over the u samples, all surfaces at once
            np.multiply(frames[columns[j, 0]], values[j, 0], out=out[j])
            for t in range(1, columns.shape[1]):  # the (few) non-zero functions, in order
                np.multiply(frames[columns[j, t]], values[j, t], out=tmp)
                out[j] += tmp
        return out


def _combine(terms, sources, constant, out, work):
    """``out (m_v, r) = sum table_i (v) x sources[i] (r)`` (+ ``constant``), in a fixed order.

    ``terms`` is ``(even, odd)``: lists of ``(i, table)``, the tables on the
    first ``h`` samples. Without odd terms that is all of ``v``; with them,
    the even part plus the odd part on the first half and minus it on the
    mirrored half (``out[::-1]``). ``work`` is ``(3, h, r)`` scratch.
    """
    even, odd = terms
    h = work.shape[1]
    total, odd_total, tmp = work

    def accumulate(pairs, target):
        for number, (i, table) in enumerate(pairs):
            np.multiply(table, sources[i], out=target if number == 0 else tmp)
            if number:
                target += tmp

    accumulate(even, out[:h] if not odd else total)
    if constant is not None:
        (out[:h] if not odd else total)[...] += constant
    if odd:
        accumulate(odd, odd_total)
        np.add(total, odd_total, out=out[:h])
        np.subtract(total, odd_total, out=out[::-1][:h])


def _rows(curves, r):
    """Curves ``(m_u, 9, c)`` as contiguous planes ``(9, c m_u)``, rows in ``(surface, u)`` order."""
    return np.ascontiguousarray(curves.transpose(1, 2, 0)).reshape(FRAME_ROWS, r)


def _cross(a, b, out, tmp):
    """``out = a x b`` on planar ``(3, m)`` rows (``tmp``: ``(m,)`` scratch)."""
    for k, (i, j) in enumerate(((1, 2), (2, 0), (0, 1))):
        np.multiply(a[i], b[j], out=out[k])
        np.multiply(a[j], b[i], out=tmp)
        out[k] -= tmp


def _cross_terms(curves, d_curves, terms, tmp):
    """``C' x F, C' x G, F' x F, F' x G, G' x F, G' x G`` on planar rows into ``terms`` ``(6, 3, m)``."""
    f, g = curves[0:3], curves[3:6]
    d_f, d_g, d_c = d_curves[0:3], d_curves[3:6], d_curves[6:9]
    for t, (a, b) in enumerate(((d_c, f), (d_c, g), (d_f, f), (d_f, g), (d_g, f), (d_g, g))):
        _cross(a, b, terms[t], tmp)
    return terms
