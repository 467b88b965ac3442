"""Strands as twisted NURBS cylinders: the paper's 9-point circle swept along each curve.

Any :class:`~hairvtk.groom.Curves` becomes tubes here, grown or loaded: each
curve's points are the control points of a degree-2 B-spline centreline
(``through_points=False``, the paper's ring centres), or points it passes
through (``True``, measured hair, see :func:`interpolation_matrix`); a ring
frame at every control point (rotation-minimizing, Wang et al. 2008) places
the circle; :class:`hairvtk.nurbs.sweep.SweepEvaluator` evaluates all the
surfaces of one point count in one contraction per block of strands.

The rules, each defined once here: the centreline's knots
(:func:`centerline_knots`), the sample grids along and around
(:func:`along_parameters`, :func:`around_parameters`), how many samples
along draw curves at their own detail (:func:`own_samples_along`) and the
taper (:func:`taper_radii`).
"""

from __future__ import annotations

import functools

import numpy as np

from ..nurbs import basis_matrix, circle, clamped_uniform_knots
from ..nurbs.basis import local_basis
from ..nurbs.curve import CIRCLE_UNIT_POINTS
from ..nurbs.exact import banded, dot3, matmul
from ..nurbs.sweep import SweepEvaluator
from ._pages import empty as fresh_array

#: Degree of the centreline (and of the section circle): the paper's 2.
DEGREE = 2
#: Strands per block of the per-strand frame arithmetic.
BLOCK = 8192
#: Samples along a tube when nothing asks for more (the paper's 20 x 20 grid).
SAMPLES_ALONG = 20
#: Most samples along (and around) a tube.
MAX_SAMPLES = 4096


def centerline_knots(n_control: int) -> np.ndarray:
    """The knot rule: clamped uniform, degree ``min(2, n_control - 1)``.

    Parameters
    ----------
    n_control : int
        Control points of the centreline, at least 2.

    Returns
    -------
    (n_control + degree + 1,) float64 ndarray
        Knots from 0 to 1, the ends repeated ``degree + 1`` times and the
        inner knots evenly spaced (:func:`centerline_degree` gives ``degree``).

    Examples
    --------
    >>> centerline_knots(4)
    array([0. , 0. , 0. , 0.5, 1. , 1. , 1. ])
    """
    return clamped_uniform_knots(n_control, centerline_degree(n_control))


def centerline_degree(n_control: int) -> int:
    """Degree of a centreline of ``n_control`` points: 2, or 1 for a single segment.

    Parameters
    ----------
    n_control : int
        Control points of the centreline, at least 2.

    Returns
    -------
    int
        ``min(2, n_control - 1)``.

    Examples
    --------
    >>> centerline_degree(2), centerline_degree(5)
    (1, 2)
    """
    return min(DEGREE, n_control - 1)


def along_parameters(samples_along: int) -> np.ndarray:
    """The ``u`` (and ``s``) samples along every strand: ``samples_along`` evenly from 0 to 1.

    Parameters
    ----------
    samples_along : int
        Number of samples (rings of the tube), at least 2.

    Returns
    -------
    (samples_along,) float64 ndarray
        From 0 (the root) to 1 (the tip).
    """
    return np.linspace(0.0, 1.0, samples_along)


def own_samples_along(counts, minimum: int = SAMPLES_ALONG) -> int:
    """Samples along every tube that draw curves of ``counts`` points at their own detail.

    One sample per point of the longest strand, at least ``minimum``, at most
    :data:`MAX_SAMPLES`. A centreline through its points
    (:func:`interpolation_matrix`) passes them at ``i / (k - 1)``, which are
    :func:`along_parameters` ``(k)``: a strand of the longest strands' count
    is sampled exactly at its own points, and the tube follows the file's
    polyline however tightly it curls; the level of detail (``auto``) then
    keeps, per strand and camera, only the samples the screen needs.

    Parameters
    ----------
    counts : (n_strands,) array_like of int
        Points per strand.
    minimum : int, default: :data:`SAMPLES_ALONG`
        Fewest samples along, whatever the counts.

    Returns
    -------
    int
        Samples along, in ``[minimum, MAX_SAMPLES]``.

    Examples
    --------
    >>> own_samples_along([4, 199, 25]), own_samples_along([4, 7]), own_samples_along([])
    (199, 20, 20)
    """
    counts = np.asarray(counts)
    longest = int(counts.max()) if counts.size else 0
    return min(max(int(minimum), longest), MAX_SAMPLES)


def around_parameters(samples_around: int) -> np.ndarray:
    """The ``v`` samples around every strand: ``samples_around`` evenly from 0 to 1.

    Parameters
    ----------
    samples_around : int
        Number of samples around the tube's circle, at least 2 (the first and
        last are the same point of the closed circle).

    Returns
    -------
    (samples_around,) float64 ndarray
        From 0 to 1.
    """
    return np.linspace(0.0, 1.0, samples_around)


def taper_radii(thickness, taper: float, n_rings: int) -> np.ndarray:
    """The taper rule: radius ``thickness * (1 - taper * i / (n_rings - 1))`` at ring ``i``.

    Parameters
    ----------
    thickness : float, (n_rings,) or (n, n_rings) array_like
        Radius before the taper: one for all rings, or per ring, or per
        strand and ring (then the result is ``(n, n_rings)``).
    taper : float
        Fraction by which the radius shrinks to the last ring: 0 keeps it,
        1 brings it to 0 at the tip.
    n_rings : int
        Number of rings.

    Returns
    -------
    (n_rings,) or (n, n_rings) ndarray
        Radius at each ring, the shape of ``thickness`` broadcast with ``(n_rings,)``.

    Examples
    --------
    >>> taper_radii(2.0, 0.5, 3)
    array([2. , 1.5, 1. ])
    """
    return thickness * (1.0 - taper * np.linspace(0.0, 1.0, n_rings))


@functools.lru_cache(maxsize=64)
def interpolation_matrix(n_points: int) -> np.ndarray:
    """``(n, n)`` matrix turning ``n`` points into control points of a centreline through them.

    Global interpolation (*The NURBS Book*, Algorithm A9.1) with the
    centreline's own knot vector (:func:`centerline_knots`) at evenly spaced
    parameters ``t_i = i / (n - 1)`` (:func:`interpolation_parameters`). The
    book takes chord-length parameters and averaged knots per curve; sharing
    one knot vector and one parameter set over every strand of a point count
    keeps the interpolation one matrix product for all of them and the
    evaluation one contraction, and for hair sampled at even steps along its
    length (the public models are) even parameters are its chord lengths.
    The system is regular: with clamped uniform knots ``u_{j+2} = j / (n - 2)``,
    every ``t_i`` lies inside the support ``(u_i, u_{i+3})`` of ``N_i``
    (Schoenberg-Whitney). Even parameters rather than the knots' Greville
    abscissae, whose first and last steps are half the others: measured on a
    half circle of 24 points, the curvature stays within 0.6 % of the circle's
    (25-590 % with Greville parameters) and the end tangents within 0.03
    degrees (2.8).

    Parameters
    ----------
    n_points : int
        Points each centreline passes through, at least 2.

    Returns
    -------
    (n_points, n_points) float64 ndarray
        ``control = matrix @ points``. Cached and shared: do not modify it.

    Examples
    --------
    >>> import numpy as np
    >>> points = np.array([[0.0, 0, 0], [1, 1, 0], [2, 0, 0], [3, 1, 0]])
    >>> control = interpolation_matrix(4) @ points
    >>> knots, t = centerline_knots(4), interpolation_parameters(4)
    >>> np.allclose(basis_matrix(knots, 2, t) @ control, points)
    True
    """
    knots = centerline_knots(n_points)
    basis = basis_matrix(knots, centerline_degree(n_points), interpolation_parameters(n_points))
    return np.linalg.inv(basis)


def interpolation_parameters(n_points: int) -> np.ndarray:
    """Where a centreline through ``n_points`` points passes them: ``i / (n_points - 1)``.

    Parameters
    ----------
    n_points : int
        Points the centreline passes through, at least 2.

    Returns
    -------
    (n_points,) float64 ndarray
        Evenly spaced parameters from 0 to 1.
    """
    return np.linspace(0.0, 1.0, n_points)


class TubeEvaluator:
    """Basis matrices for strands of ``n_control`` control points on one sample grid, built once.

    Parameters
    ----------
    n_control : int
        Control points of every centreline (the paper's ``parts + 1``), >= 2.
    samples_along, samples_around : int, default: 20
        Samples along (rings) and around each tube.

    Attributes
    ----------
    knots_u : ndarray
        The centreline's knots (:func:`centerline_knots`).
    degree_u : int
        The centreline's degree (:func:`centerline_degree`).
    u, v : ndarray
        Parameters along (:func:`along_parameters`) and around
        (:func:`around_parameters`).
    sweep : hairvtk.nurbs.sweep.SweepEvaluator
        Evaluates the tubes of ring frames (:func:`ring_frames`) on this grid.
    """

    def __init__(self, n_control: int, samples_along: int = 20, samples_around: int = 20):
        self.n_control = n_control
        self.degree_u = centerline_degree(n_control)
        self.knots_u = centerline_knots(n_control)
        self.u = along_parameters(samples_along)
        self.v = around_parameters(samples_around)
        self.sweep = SweepEvaluator(circle(), self.knots_u, self.degree_u, n_control,
                                    self.u, self.v)


@functools.lru_cache(maxsize=64)
def tube_evaluator(n_control: int, samples_along: int = 20,
                   samples_around: int = 20) -> TubeEvaluator:
    """The shared :class:`TubeEvaluator` of a grid (it is never modified).

    Parameters
    ----------
    n_control : int
        Control points of every centreline, at least 2.
    samples_along, samples_around : int, default: 20
        Samples along (rings) and around each tube.

    Returns
    -------
    TubeEvaluator
        One per argument tuple, cached: do not modify it.
    """
    return TubeEvaluator(n_control, samples_along, samples_around)


def count_groups(counts: np.ndarray):
    """``[(count, strands)]``: the strands of each point count.

    ``strands`` is a slice when all strands share one count.

    Parameters
    ----------
    counts : (n_strands,) array_like of int
        Points per strand.

    Returns
    -------
    list of (int, slice or ndarray)
        Each distinct count in increasing order with its strands: ``slice(None)``
        when every strand has that count, else the int64 indices of the
        strands, in their order.

    Examples
    --------
    >>> count_groups([3, 3])
    [(3, slice(None, None, None))]
    >>> count_groups([4, 3, 4])
    [(3, array([1])), (4, array([0, 2]))]
    """
    counts = np.asarray(counts)
    if counts.size and np.all(counts == counts[0]):
        return [(int(counts[0]), slice(None))]
    order = np.argsort(counts, kind="stable")
    values, starts = np.unique(counts[order], return_index=True)
    return [(int(k), index) for k, index in zip(values, np.split(order, starts[1:]))]


def _rows(offsets, strands, k):
    """Point indices ``(n, k)`` of ``strands``, all of ``k`` points."""
    return offsets[:-1][strands][:, None] + np.arange(k)


def _gather(values, offsets, strands, k):
    """Values ``(n_points, d)`` of ``strands`` (all of ``k`` points) as ``(n, k, d)``.

    A view when ``strands`` is all of them.
    """
    if isinstance(strands, slice):
        return values.reshape(-1, k, *values.shape[1:])
    return values[_rows(offsets, strands, k)]


def control_points(curves, *, through_points: bool) -> np.ndarray:
    """Centreline control points ``(n_points, 3)`` for ``curves``' points (same offsets).

    ``through_points=False``: the points themselves. ``True``: the control
    points of the centreline through them, :func:`interpolation_matrix`
    applied to all curves of a point count at once.

    Parameters
    ----------
    curves : hairvtk.groom.Curves
        The strands, each of at least 2 points.
    through_points : bool
        Whether the centrelines pass through the points (measured hair) or
        take them as control points (grown hair, the paper's ring centres).

    Returns
    -------
    (n_points, 3) ndarray
        Control points laid out as ``curves.points`` (``curves.points`` itself
        when ``through_points`` is False).
    """
    if not through_points:
        return curves.points
    out = np.empty(curves.points.shape, dtype=float)
    for k, strands in count_groups(curves.counts):
        points = _gather(curves.points, curves.offsets, strands, k)
        planar = np.ascontiguousarray(points.transpose(1, 0, 2)).reshape(k, -1)  # (k, n 3)
        control = matmul(interpolation_matrix(k), planar).reshape(k, -1, 3).transpose(1, 0, 2)
        if isinstance(strands, slice):
            out.reshape(-1, k, 3)[...] = control
        else:
            out[_rows(curves.offsets, strands, k)] = control
    return out


def sample_centerlines(curves, control, u, *, derivative: bool = False) -> np.ndarray:
    """Centrelines of every strand at parameters ``u``: ``(n_curves, len(u), d)``.

    ``control`` holds the control values ``(n_points, d)`` laid out as
    ``curves`` (points, or any per-point quantity: radius, colour).
    ``derivative=True`` gives unit tangents ``C'(u) / |C'(u)|`` instead.

    Parameters
    ----------
    curves : hairvtk.groom.Curves
        The strands (their ``offsets`` and ``counts`` say which control values are whose).
    control : (n_points, d) or (n_points,) array_like
        Control values of every strand's centreline (:func:`control_points`).
    u : (n_u,) array_like
        Parameters in ``[0, 1]`` along every centreline.
    derivative : bool, default: False
        Return unit tangents instead of values.

    Returns
    -------
    (n_curves, n_u, d) or (n_curves, n_u) float64 ndarray
        The centrelines' values (or unit tangents) at ``u``, 2-D when
        ``control`` is 1-D.
    """
    u = np.asarray(u, dtype=float)
    control = np.asarray(control)
    if control.ndim == 1:
        return sample_centerlines(curves, control[:, None], u, derivative=derivative)[..., 0]
    out = np.empty((curves.n_curves, u.size, control.shape[1]))
    for k, strands in count_groups(curves.counts):
        columns, values, d_values = local_basis(centerline_knots(k), centerline_degree(k), u,
                                                derivative=derivative)
        planar = np.moveaxis(_gather(control, curves.offsets, strands, k), 1, 0)  # (k, n, d)
        planar = np.ascontiguousarray(planar, dtype=float)
        sampled = banded(columns, d_values if derivative else values, planar)  # (len(u), n, d)
        out[strands] = sampled.transpose(1, 0, 2)
    if derivative:
        length = np.linalg.norm(out, axis=-1, keepdims=True)
        np.divide(out, length, out=out, where=length > 0)
    return out


def tessellate(curves, control, radius, *, rings: str = "aligned", samples_along: int = 20,
               samples_around: int = 20, dtype=np.float32, progress: bool = False):
    """Points and unit normals of every strand's tube.

    Two arrays ``(n, samples_along, samples_around, 3)``.

    Parameters
    ----------
    curves : hairvtk.groom.Curves
        The strands (their ``offsets`` say which control points are whose).
    control : (n_points, 3) ndarray
        Centreline control points (:func:`control_points`).
    radius : (n_points,) ndarray
        Tube radius at every control point.
    rings : {"aligned", "translate"}, default: "aligned"
        See :func:`ring_frames`.
    samples_along, samples_around : int, default: 20
        Samples along (rings) and around each tube.
    dtype : numpy dtype, default: float32
        Type of the points and normals.
    progress : bool, default: False
        Show a tqdm bar.

    Returns
    -------
    points, normals : (n, samples_along, samples_around, 3) ndarray
        The tubes' points and unit normals ``S_u x S_v``
        (:meth:`hairvtk.nurbs.sweep.SweepEvaluator.evaluate`), of ``dtype``.
    """
    n = curves.n_curves
    shape = (n, samples_along, samples_around, 3)
    points, normals = fresh_array(shape, dtype), fresh_array(shape, dtype)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=n, unit="strand", desc="tessellating", leave=False)
    for k, strands in count_groups(curves.counts):
        evaluator = tube_evaluator(k, samples_along, samples_around)
        centers = _gather(control, curves.offsets, strands, k)
        frames = ring_frames(centers, _gather(radius, curves.offsets, strands, k), rings=rings,
                             dtype=dtype)
        whole = isinstance(strands, slice)
        pts = points if whole else np.empty((len(centers), *shape[1:]), dtype)
        nrm = normals if whole else np.empty_like(pts)
        evaluator.sweep.evaluate(frames, out=pts, normals_out=nrm,
                                 progress=None if bar is None else bar.update)
        if not whole:
            points[strands], normals[strands] = pts, nrm
    if bar is not None:
        bar.close()
    return points, normals


def centerline_tangents(centers: np.ndarray) -> np.ndarray:
    """Unit tangents ``(n, k, 3)`` of the control polygon at every ring centre.

    By central differences (one-sided at the ends).

    Parameters
    ----------
    centers : (n, k, 3) ndarray
        Ring centres of ``n`` strands, ``k >= 2`` each.

    Returns
    -------
    (n, k, 3) ndarray
        Unit tangents; a zero step gives a zero tangent.
    """
    planar = np.ascontiguousarray(centers.transpose(1, 2, 0))  # (k, 3, n)
    return _planar_tangents(planar).transpose(2, 0, 1)


def _planar_tangents(planar: np.ndarray) -> np.ndarray:
    """:func:`centerline_tangents` for planar centres ``(k, 3, n)``."""
    tangents = np.empty_like(planar)
    tangents[1:-1] = planar[2:] - planar[:-2]
    tangents[0] = planar[1] - planar[0]
    tangents[-1] = planar[-1] - planar[-2]
    planes = tangents.transpose(1, 0, 2)
    length = np.sqrt(dot3(planes, planes))[:, None, :]
    return np.divide(tangents, length, out=tangents, where=length > 0)  # a zero step stays 0


def _dot(a, b):
    """Row-wise dot product of planar vectors ``(3, n)``: contiguous adds, no short reduction."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b):
    """Cross product of planar vectors ``(3, n)``."""
    return np.stack([a[1] * b[2] - a[2] * b[1],
                     a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def _reflect(x, normal, norm2):
    """Reflect planar ``x`` in the plane through 0 normal to ``normal`` (``|normal|^2 = norm2``)."""
    safe = norm2 > 1e-30
    factor = np.where(safe, 2.0 / np.where(safe, norm2, 1.0), 0.0) * _dot(normal, x)
    return x - factor * normal


def _planar_rmf(centers, tangents, first):
    """Double-reflection frames on planar arrays.

    Centres and tangents ``(k, 3, n)``, ``first`` ``(3, n)``.
    """
    frames = np.empty_like(centers)
    r = first - _dot(first, tangents[0]) * tangents[0]
    frames[0] = r / np.sqrt(_dot(r, r))
    for i in range(centers.shape[0] - 1):  # over the (few) rings, all strands at once
        v1 = centers[i + 1] - centers[i]
        c1 = _dot(v1, v1)
        r_l = _reflect(frames[i], v1, c1)
        t_l = _reflect(tangents[i], v1, c1)
        v2 = tangents[i + 1] - t_l
        r_next = _reflect(r_l, v2, _dot(v2, v2))
        r_next -= _dot(r_next, tangents[i + 1]) * tangents[i + 1]  # keep it exact
        frames[i + 1] = r_next / np.sqrt(_dot(r_next, r_next))
    return frames


def rotation_minimizing_frames(centers, tangents, first):
    """Reference vectors along each centreline by the double reflection method.

    W. Wang, B. Juttler, D. Zheng and Y. Liu, "Computation of rotation
    minimizing frames", ACM TOG 27(1), 2008, Algorithm 1. Vectorized over
    strands (on planar x, y, z rows); the loop runs over the (few) rings.

    Parameters
    ----------
    centers, tangents : (n, k, 3) ndarray
        Ring centres and unit tangents there (:func:`centerline_tangents`).
    first : (n, 3) ndarray
        Initial reference vectors, projected perpendicular to ``tangents[:, 0]``.

    Returns
    -------
    (n, k, 3) ndarray
        Unit reference vectors ``r_i`` perpendicular to ``tangents[:, i]``.

    Examples
    --------
    >>> import numpy as np
    >>> centers = np.array([[[0, 0, 0], [0, 0, 1], [0, 0, 2.0]]])
    >>> tangents = centerline_tangents(centers)
    >>> rotation_minimizing_frames(centers, tangents, np.array([[1.0, 0, 0]]))[0]
    array([[1., 0., 0.],
           [1., 0., 0.],
           [1., 0., 0.]])
    """
    planar = lambda a: np.ascontiguousarray(a.transpose(1, 2, 0))  # noqa: E731
    frames = _planar_rmf(planar(centers), planar(tangents), np.ascontiguousarray(first.T))
    return frames.transpose(2, 0, 1)


def ring_frames(centers, radius, *, rings="aligned", taper=0.0, first_reference=None,
                dtype=np.float32):
    """Each ring's frame ``[f, s, c]``: the circle ``c + X_j f + Y_j s`` at every ring centre.

    Parameters
    ----------
    centers : (n, k, 3) ndarray
        Ring centres (centreline control points).
    radius : float, (k,) or (n, k) ndarray
        Circle radius: one for all, per ring, or per strand and ring.
    rings : {"aligned", "translate"}, default: "aligned"
        ``"translate"`` moves the original circle (in the x-z plane) to each
        centre, as the paper does. ``"aligned"`` turns each ring
        perpendicular to the centreline with rotation-minimizing frames.
    taper : float, default: 0.0
        Fraction by which the radius shrinks to the last ring (:func:`taper_radii`).
    first_reference : (n, 3) ndarray, optional
        Start of the rotation-minimizing frames (default: the x axis, or the
        z axis where the first tangent is within 45 degrees of x).
    dtype : numpy dtype, default: float32
        Type of the frames.

    Returns
    -------
    (k, 9, n) ndarray
        Planar rows ``f`` (x, y, z), ``s`` (x, y, z), ``c`` (x, y, z) for each
        ring and strand, ``f`` and ``s`` scaled by the ring's radius; the
        layout :class:`hairvtk.nurbs.sweep.SweepEvaluator` evaluates.
    """
    n, k, _ = centers.shape
    radii = taper_radii(np.asarray(radius, dtype=float), taper, k)  # (k,) or (n, k)
    scale = radii[:, None] if radii.ndim == 1 else radii.T  # (k, 1) or (k, n)
    frames = np.empty((k, 9, n), dtype=dtype)
    if rings == "translate":
        frames[:, 6:9] = centers.transpose(1, 2, 0)
        frames[:, 0:6] = 0.0
        frames[:, 0] = scale  # f = x
        frames[:, 5] = scale  # s = z
        return frames
    for start in range(0, n, BLOCK):  # blocks: the per-ring rows stay in cache
        block = slice(start, start + BLOCK)
        reference = None if first_reference is None else np.asarray(first_reference)[block]
        _aligned_frames(centers[block], scale[:, block] if scale.shape[1] > 1 else scale,
                        reference, frames[:, :, block])
    return frames


def _aligned_frames(centers, scale, first_reference, out):
    """Rotation-minimizing ``[f, s, c]`` rows ``(k, 9, n)`` of :func:`ring_frames`, into ``out``.

    ``scale`` is ``(k, 1)`` or ``(k, n)``.
    """
    n, k, _ = centers.shape
    planar = np.ascontiguousarray(centers.transpose(1, 2, 0))  # (k, 3, n)
    out[:, 6:9] = planar
    tangents = _planar_tangents(planar)
    if first_reference is None:
        along_x = np.abs(tangents[0, 0]) > np.sqrt(0.5)
        first_reference = np.zeros((3, n))
        first_reference[0] = ~along_x
        first_reference[2] = along_x
    else:
        first_reference = np.ascontiguousarray(np.asarray(first_reference, dtype=float).T)
    first = _planar_rmf(planar, tangents, first_reference)
    np.multiply(first, scale[:, None, :], out=out[:, 0:3], casting="same_kind")
    for i in range(k):  # s = f x t, ring by ring on planar rows
        out[i, 3:6] = _cross(first[i], tangents[i]) * scale[i]


def control_nets(centers, radius, *, rings="aligned", taper=0.0, first_reference=None,
                 dtype=np.float32):
    """The paper's Figure 10: a 9-point circle at every ring centre.

    Parameters
    ----------
    centers : (n, k, 3) ndarray
        Ring centres (centreline control points).
    radius : float, (k,) or (n, k) ndarray
        Circle radius: one for all, per ring, or per strand and ring.
    rings : {"aligned", "translate"}, default: "aligned"
        How the circles turn (:func:`ring_frames`).
    taper : float, default: 0.0
        Fraction by which the radius shrinks to the last ring (:func:`taper_radii`).
    first_reference : (n, 3) ndarray, optional
        Start of the rotation-minimizing frames (:func:`ring_frames`).
    dtype : numpy dtype, default: float32
        Type of the control points.

    Returns
    -------
    (k, n, 9, 3) ndarray
        Control points ordered ring-major, the layout
        :class:`hairvtk.nurbs.GridEvaluator` reads without a copy; use
        ``.transpose(1, 0, 2, 3)`` for ``(n, k, 9, 3)``.
    """
    frames = ring_frames(centers, radius, rings=rings, taper=taper,
                         first_reference=first_reference, dtype=dtype)
    # CIRCLE_MAP (9, 27) turns the planar rows into the nets (summed in a fixed order).
    nets = matmul(frames.transpose(0, 2, 1), CIRCLE_MAP.astype(dtype))  # (k, n, 27)
    return nets.reshape(frames.shape[0], centers.shape[0], 9, 3)


#: Maps ``[f, s, c]`` to the 9 circle control points ``c + X_j f + Y_j s`` (x, y, z interleaved).
CIRCLE_MAP = np.concatenate([
    np.kron(CIRCLE_UNIT_POINTS[:, 0][None, :], np.eye(3)),
    np.kron(CIRCLE_UNIT_POINTS[:, 1][None, :], np.eye(3)),
    np.kron(np.ones((1, 9)), np.eye(3)),
])
