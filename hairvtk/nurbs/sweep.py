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
contracted once per ``u`` sample (9 numbers a ring instead of 27), and both
the points and the unnormalized normals come out of one matrix product each
against a fixed ``(terms, len(v))`` table. Only the normalization is done
point by point, on contiguous component planes.
"""

from __future__ import annotations

import numpy as np

from .basis import basis_matrices
from .curve import NurbsCurve
from .knots import check_parameters, validate_knots
from ._validate import check_degree
from .._checks import check_int
from .surface import GridEvaluator, _degenerate_tolerance

#: Surfaces per block of the normalization (its scratch stays in the L2 cache).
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
        b_u, db_u = basis_matrices(self.knots_u, self.degree_u, self.u)
        self._bases_t = (np.ascontiguousarray(b_u.T), np.ascontiguousarray(db_u.T))  # (n_u, m_u)
        xy, dxy = section.evaluate(self.v)[:, :2], section.derivative(self.v)[:, :2]
        x, y, dx, dy = xy[:, 0], xy[:, 1], dxy[:, 0], dxy[:, 1]
        eye = np.eye(3)
        # Points: [f | g | c] rows times (X, Y, 1); columns (v, xyz) so the product is interleaved.
        self._point_table = np.einsum("mb,kl->mkbl", np.stack([x, y, np.ones_like(x)]),
                                      eye).reshape(FRAME_ROWS, -1)
        # Normals: the six cross products times X', Y', X X', X Y', Y X', Y Y'.
        self._normal_table = np.stack([dx, dy, x * dx, x * dy, y * dx, y * dy])
        # The full net's weights and a general evaluator, for degenerate points only.
        self._weights = np.tile(section.weights, (n_u, 1))
        self._grid = GridEvaluator(self.knots_u, section.knots, self.degree_u, section.degree,
                                   self.u, self.v, n_u=n_u, n_v=len(section.weights))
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
        nets = np.matmul(frames.transpose(2, 0, 1), self._section_map.astype(frames.dtype))
        return nets.reshape(frames.shape[2], self.n_u, -1, 3)

    def _tables(self, dtype):
        if dtype not in self._cast:
            cast = lambda a: np.ascontiguousarray(a, dtype=dtype)  # noqa: E731
            self._cast[dtype] = (*map(cast, self._bases_t), cast(self._point_table),
                                 cast(self._normal_table))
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
            vanishes (to rounding, relative to the block's largest), the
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
        n = frames.shape[2]
        m_u, m_v = self.shape
        dtype = out.dtype
        basis_t, d_basis_t, point_table, normal_table = self._tables(dtype)
        rows = np.ascontiguousarray(frames.transpose(1, 2, 0), dtype=dtype)  # (9, n, n_u)
        flat = rows.reshape(FRAME_ROWS * n, self.n_u)
        curves = np.matmul(flat, basis_t).reshape(FRAME_ROWS, n * m_u)  # F, G, C at each u
        np.matmul(curves.T, point_table, out=out.reshape(n * m_u, m_v * 3))
        if normals_out is None:
            return
        d_curves = np.matmul(flat, d_basis_t).reshape(FRAME_ROWS, n * m_u)
        terms = _cross_terms(curves, d_curves)  # (3, 6, n m_u)
        self._normalize_blocks(terms, normal_table, normals_out, frames)

    def _normalize_blocks(self, terms, normal_table, normals_out, frames):
        n, m_u, m_v, _ = normals_out.shape
        dtype = normals_out.dtype
        tolerance2 = _degenerate_tolerance(dtype) ** 2
        block_rows = min(BLOCK, n) * m_u
        planes_buffer = np.empty((3, block_rows, m_v), dtype=dtype)
        length_buffer = np.empty((2, block_rows, m_v), dtype=dtype)
        by_row = normals_out.reshape(n * m_u, m_v, 3)
        bad_rows = []
        for start in range(0, n * m_u, block_rows):
            stop = min(start + block_rows, n * m_u)
            planes = planes_buffer[:, : stop - start]
            length, tmp = length_buffer[:, : stop - start]
            for k in range(3):  # the normal's x, y, z planes, one product each
                np.matmul(terms[k, :, start:stop].T, normal_table, out=planes[k])
            np.multiply(planes[0], planes[0], out=length)
            for k in (1, 2):
                np.multiply(planes[k], planes[k], out=tmp)
                length += tmp
            bad = length <= tolerance2 * length.max(initial=0.0)
            if bad.any():
                length[bad] = 1.0
                bad_rows.append(start + np.nonzero(bad.any(axis=1))[0])
            np.sqrt(length, out=length)
            np.reciprocal(length, out=length)
            for k in range(3):  # one long strided pass per component into the output
                np.multiply(planes[k], length, out=by_row[start:stop, :, k])
        if bad_rows:  # degenerate points: the general path takes the limit, surface by surface
            hit = np.unique(np.concatenate(bad_rows) // m_u)
            nets = self.control_nets(np.asarray(frames[:, :, hit], dtype=np.float64))
            fixed = np.empty((hit.size, m_u, m_v, 3))
            self._grid.evaluate(nets, self._weights, out=np.empty_like(fixed), normals_out=fixed)
            normals_out[hit] = fixed


def _cross(a, b, out, tmp):
    """``out = a x b`` on planar ``(3, m)`` rows (``tmp``: ``(m,)`` scratch)."""
    for k, (i, j) in enumerate(((1, 2), (2, 0), (0, 1))):
        np.multiply(a[i], b[j], out=out[k])
        np.multiply(a[j], b[i], out=tmp)
        out[k] -= tmp


def _cross_terms(curves, d_curves):
    """``C' x F, C' x G, F' x F, F' x G, G' x F, G' x G`` on planar rows, ``(3, 6, m)``."""
    f, g = curves[0:3], curves[3:6]
    d_f, d_g, d_c = d_curves[0:3], d_curves[3:6], d_curves[6:9]
    terms = np.empty((3, 6, curves.shape[1]), dtype=curves.dtype)
    tmp = np.empty(curves.shape[1], dtype=curves.dtype)
    for t, (a, b) in enumerate(((d_c, f), (d_c, g), (d_f, f), (d_f, g), (d_g, f), (d_g, g))):
        _cross(a, b, terms[:, t], tmp)
    return terms
