"""Uniform cubic curves, numpy only: Bezier, B-spline and Catmull-Rom segments, batched.

The curves USD's ``BasisCurves`` hold (``type = "cubic"``): each segment is
four control points and a basis matrix ``M`` (rows for ``t^3, t^2, t, 1``),
so a segment's point at ``t`` is ``[t^3, t^2, t, 1] M P``. Every curve of
every length is evaluated in one contraction (:func:`evaluate_cubic`). A
groom's clamped uniform degree-2 NURBS centreline is written as cubic Bezier
segments exactly by Bezier extraction and degree elevation
(:func:`quadratic_to_cubic_bezier`; The NURBS Book, sections 5.3 and 5.5).
:mod:`hairvtk.io.usd` reads and writes USD through these.

Examples
--------
>>> control = np.array([[0, 0, 0], [1, 1, 0], [2, 0, 0]], float)
>>> bezier, counts = quadratic_to_cubic_bezier(control, [3])
>>> points, _, _ = evaluate_cubic(bezier, counts, basis="bezier", wrap="nonperiodic",
...                               samples_per_segment=2)
>>> points[:, 1].round(3).tolist()
[0.0, 0.5, 0.0]
"""

from __future__ import annotations

import numpy as np

#: Cubic basis matrices, rows for the powers ``t^3, t^2, t, 1``, columns the 4 control points.
BASIS_MATRICES = {
    "bezier": np.array([[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 3, 0, 0], [1, 0, 0, 0]], float),
    "bspline": np.array([[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 0, 3, 0], [1, 4, 1, 0]], float) / 6,
    "catmullRom": np.array([[-1, 3, -3, 1], [2, -5, 4, -1], [-1, 0, 1, 0], [0, 2, 0, 0]],
                           float) / 2,
}
#: Vertices between one segment's first control point and the next segment's.
SEGMENT_STEP = {"bezier": 3, "bspline": 1, "catmullRom": 1}


def basis_weights(basis: str, t: np.ndarray) -> np.ndarray:
    """Weights ``(len(t), 4)`` of a segment's 4 control points at parameters ``t`` in ``[0, 1]``.

    Parameters
    ----------
    basis : {"bezier", "bspline", "catmullRom"}
        The segment's basis (USD's names).
    t : (n,) array_like
        Parameters along the segment.

    Returns
    -------
    (n, 4) ndarray
        The weights of the segment's four control points at each parameter.
    """
    t = np.asarray(t, dtype=np.float64)
    powers = np.stack([t**3, t**2, t, np.ones_like(t)], axis=1)
    return powers @ BASIS_MATRICES[basis]


def segment_layout(counts, basis, wrap):
    """Per curve: number of segments, and the control-point index of each segment's 4 points.

    Parameters
    ----------
    counts : (n_curves,) array_like of int
        Control vertices per curve.
    basis : {"bezier", "bspline", "catmullRom"}
        The curves' basis.
    wrap : {"nonperiodic", "periodic", "pinned"}
        The curves' wrap (USD's rules).

    Returns
    -------
    n_segments : (n_curves,) int64 ndarray
        Segments of each curve (0 for a curve whose count the basis cannot take).
    bad : (n_curves,) bool ndarray
        The curves whose vertex count does not fit the basis and wrap.
    """
    step = SEGMENT_STEP[basis]
    counts = np.asarray(counts, dtype=np.int64)
    if wrap == "periodic":
        n_segments = counts // step
        bad = (counts < 3) if step == 1 else ((counts < 3) | (counts % 3 != 0))
    else:
        n_segments = (counts - 4) // step + 1
        bad = (counts < 4) | ((counts - 4) % step != 0)
        if wrap == "pinned" and step == 1:  # phantom end points: n - 1 segments, n >= 2
            n_segments = counts - 1
            bad = counts < 2
    return np.where(bad, 0, n_segments), bad


def evaluate_cubic(points, counts, *, basis: str, wrap: str, samples_per_segment: int = 4,
                   values=None):
    """Uniform cubic curves (USD's ``BasisCurves`` rules) evaluated to polylines, all at once.

    Parameters
    ----------
    points : (n_points, 3) ndarray
        Control vertices, one curve after another.
    counts : (n_curves,) array_like of int
        Control vertices per curve.
    basis : {"bezier", "bspline", "catmullRom"}
    wrap : {"nonperiodic", "periodic", "pinned"}
        ``pinned`` B-spline and Catmull-Rom curves get the phantom end points
        ``2 P_0 - P_1`` and ``2 P_{n-1} - P_{n-2}`` (USD's rule), so they end
        at their end vertices.
    samples_per_segment : int, default: 4
    values : (n_points, d) ndarray, optional
        Other vertex values (``vertex`` widths) evaluated with the same basis.

    Raises
    ------
    ValueError
        A curve whose vertex count does not fit the basis and wrap.

    Returns
    -------
    points : (m, 3) ndarray
    counts : (n_curves,) int64 ndarray
        ``samples_per_segment * n_segments + 1`` per curve (periodic curves
        are closed: their first point repeated at the end).
    values : (m, d) ndarray or None
    """
    points = np.asarray(points, dtype=np.float64)
    counts = np.asarray(counts, dtype=np.int64)
    n_segments, bad = segment_layout(counts, basis, wrap)
    if bad.any():
        index = int(np.argmax(bad))
        raise ValueError(f"curve {index} has {int(counts[index])} vertices, which is not a "
                         f"{wrap} cubic {basis} curve")
    data = points if values is None else np.hstack([points, np.asarray(values, float).reshape(
        len(points), -1)])
    offsets = np.zeros(len(counts) + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    if wrap == "pinned" and SEGMENT_STEP[basis] == 1:
        # pad every curve with its phantom points: n + 2 vertices per curve
        first, last = offsets[:-1], offsets[1:] - 1
        front = 2 * data[first] - data[first + 1]
        back = 2 * data[last] - data[last - 1]
        padded_counts = counts + 2
        padded_offsets = np.zeros(len(counts) + 1, dtype=np.int64)
        np.cumsum(padded_counts, out=padded_offsets[1:])
        padded = np.empty((int(padded_offsets[-1]), data.shape[1]))
        body = np.ones(len(padded), dtype=bool)
        body[padded_offsets[:-1]] = False
        body[padded_offsets[1:] - 1] = False
        padded[body] = data
        padded[padded_offsets[:-1]] = front
        padded[padded_offsets[1:] - 1] = back
        data, counts, offsets = padded, padded_counts, padded_offsets
    step = SEGMENT_STEP[basis]
    curve_of_segment = np.repeat(np.arange(len(counts)), n_segments)
    segment_starts = np.zeros(len(n_segments) + 1, dtype=np.int64)
    np.cumsum(n_segments, out=segment_starts[1:])
    local = np.arange(int(segment_starts[-1])) - segment_starts[:-1][curve_of_segment]
    index = local[:, None] * step + np.arange(4)[None, :]  # (n_seg, 4) within the curve
    if wrap == "periodic":
        index %= counts[curve_of_segment][:, None]
    index += offsets[:-1][curve_of_segment][:, None]
    m = int(samples_per_segment)
    weights = basis_weights(basis, np.arange(m) / m)  # (m, 4)
    samples = np.einsum("mk,skd->smd", weights, data[index])  # (n_seg, m, d)
    samples = samples.reshape(-1, data.shape[1])
    # each curve's end point: t = 1 of its last segment
    ends = np.einsum("k,skd->sd", basis_weights(basis, np.ones(1))[0],
                     data[index[segment_starts[1:] - 1]])
    out_counts = m * n_segments + 1
    out_offsets = np.zeros(len(counts) + 1, dtype=np.int64)
    np.cumsum(out_counts, out=out_offsets[1:])
    out = np.empty((int(out_offsets[-1]), data.shape[1]))
    body = np.ones(len(out), dtype=bool)
    body[out_offsets[1:] - 1] = False
    out[body] = samples
    out[out_offsets[1:] - 1] = ends
    return out[:, :3], out_counts, (out[:, 3:] if values is not None else None)


def varying_at_samples(values, n_segments, samples_per_segment: int, *, periodic: bool):
    """Values given at segment ends, linear within each segment, at :func:`evaluate_cubic`'s samples.

    USD's ``varying`` interpolation on cubic curves: one value per segment
    boundary (``n_segments + 1`` per curve, ``n_segments`` when periodic).

    Parameters
    ----------
    values : (n_values,) ndarray
    n_segments : (n_curves,) ndarray of int
    samples_per_segment : int
    periodic : bool

    Returns
    -------
    (sum(samples_per_segment * n_segments + 1),) ndarray

    Examples
    --------
    >>> varying_at_samples(np.array([0.0, 1.0, 3.0]), np.array([2]), 2, periodic=False)
    array([0. , 0.5, 1. , 2. , 3. ])
    """
    values = np.asarray(values, dtype=np.float64)
    n_seg = np.asarray(n_segments, dtype=np.int64)
    m = int(samples_per_segment)
    per_curve = n_seg + (0 if periodic else 1)
    starts = np.zeros(len(n_seg) + 1, dtype=np.int64)
    np.cumsum(per_curve, out=starts[1:])
    out_counts = m * n_seg + 1
    curve = np.repeat(np.arange(len(n_seg)), out_counts)
    first = np.zeros(len(n_seg) + 1, dtype=np.int64)
    np.cumsum(out_counts, out=first[1:])
    j = np.arange(int(first[-1])) - first[:-1][curve]
    segment = np.minimum(j // m, n_seg[curve] - 1)
    t = (j - segment * m) / m
    following = segment + 1
    if periodic:
        following %= n_seg[curve]
    low = values[starts[:-1][curve] + segment]
    high = values[starts[:-1][curve] + following]
    return (1 - t) * low + t * high


def quadratic_to_cubic_bezier(control, counts):
    """Clamped uniform degree-2 B-splines as cubic Bezier control points, exactly.

    Bezier extraction: over knot span ``j`` of a clamped uniform quadratic of
    ``k`` control points, the Bezier points are ``(c_j + c_{j+1}) / 2`` (``c_0``
    on the first span), ``c_{j+1}``, and ``(c_{j+1} + c_{j+2}) / 2``
    (``c_{k-1}`` on the last); degree elevation then gives
    ``B_0, (B_0 + 2 B_1) / 3, (2 B_1 + B_2) / 3, B_2``. A strand of two points
    (degree 1) is the quadratic with its midpoint as middle control point.

    Parameters
    ----------
    control : (n_points, d) ndarray
        Control points (or any values on the same B-spline: the radius).
    counts : (n_curves,) array_like of int, each >= 2

    Returns
    -------
    (m, d) ndarray
        ``3 * (k - 2) + 1`` Bezier vertices per curve (4 for ``k = 2``).
    (n_curves,) int64 ndarray
        Their counts.
    """
    control = np.asarray(control, dtype=np.float64)
    if control.ndim == 1:
        return tuple(a[:, 0] if i == 0 else a for i, a in
                     enumerate(quadratic_to_cubic_bezier(control[:, None], counts)))
    counts = np.asarray(counts, dtype=np.int64)
    offsets = np.zeros(len(counts) + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    two = counts == 2
    if two.any():  # degree 1 -> the same line as a quadratic: insert each midpoint
        mids = (control[offsets[:-1][two]] + control[offsets[:-1][two] + 1]) / 2
        control = np.insert(control, offsets[:-1][two] + 1, mids, axis=0)
        counts = counts + two
        np.cumsum(counts, out=offsets[1:])
    n_spans = counts - 2
    curve = np.repeat(np.arange(len(counts)), n_spans)
    span_start = np.zeros(len(counts) + 1, dtype=np.int64)
    np.cumsum(n_spans, out=span_start[1:])
    j = np.arange(int(span_start[-1])) - span_start[:-1][curve]
    base = offsets[:-1][curve] + j  # c_j of every span
    first, last = j == 0, j == n_spans[curve] - 1
    b0 = np.where(first[:, None], control[base], (control[base] + control[base + 1]) / 2)
    b1 = control[base + 1]
    b2 = np.where(last[:, None], control[base + 2], (control[base + 1] + control[base + 2]) / 2)
    cubic_counts = 3 * n_spans + 1
    out_offsets = np.zeros(len(counts) + 1, dtype=np.int64)
    np.cumsum(cubic_counts, out=out_offsets[1:])
    out = np.empty((int(out_offsets[-1]), control.shape[1]))
    rows = out_offsets[:-1][curve] + 3 * j
    out[rows] = b0
    out[rows + 1] = (b0 + 2 * b1) / 3
    out[rows + 2] = (2 * b1 + b2) / 3
    out[out_offsets[1:] - 1] = control[offsets[1:] - 1]
    return out, cubic_counts



#: Samples per cubic segment at which :func:`quadratic_to_uniform_bspline` fits, and twice
#: as many at which it measures the error (every fitting sample and one between each two).
FIT_SAMPLES = 4
#: Samples per cubic segment of the exact curve a fit is measured against (as a polyline).
REFERENCE_SAMPLES = 32
#: A fit whose miss at equal parameters is over this many tolerances is not measured further.
SCREEN = 10.0
#: Cubic segments per quadratic knot span :func:`quadratic_to_uniform_bspline` fits with, in
#: order, before it takes the exact segments (measured on the paper's strands, 11 control
#: points 1.5 thick: 2.3, 0.31, 0.091, 0.024 radii off at 1, 2, 4 and 8 segments a span).
SEGMENTS_PER_SPAN = (1, 2)
#: Curves of more knot spans than this take the exact segments without a fit (a fit's
#: least squares grow with the square of the spans; the segments are as many either way).
FIT_MAX_SPANS = 64
#: A cubic Bezier segment's four points -> the four control points of the uniform cubic
#: B-spline segment that is the same polynomial (``M_bspline^-1 M_bezier``).
BEZIER_TO_BSPLINE = np.linalg.solve(BASIS_MATRICES["bspline"], BASIS_MATRICES["bezier"])


def _polyline_miss(points, reference, step: int, window: int, block: int = 256) -> np.ndarray:
    """Per curve, the largest distance from ``points`` ``(c, p, 4)`` (xyz and radius) to the
    ``reference`` polyline ``(c, r, 4)`` near them (point ``i`` against the reference's
    segments within ``window`` of its sample ``step * i``), plus the radius's difference there."""
    c, p, _ = points.shape
    n_segments = reference.shape[1] - 1
    offsets = np.arange(-window, window)
    out = np.empty(c)
    index = np.clip(step * np.arange(p)[:, None] + offsets[None, :], 0, n_segments - 1)  # (p, w)
    for start in range(0, c, block):
        ref = reference[start:start + block]
        a, b = ref[:, index], ref[:, index + 1]  # (k, p, w, 4)
        here = points[start:start + block, :, None, :]
        ab = b[..., :3] - a[..., :3]
        t = np.clip(np.einsum("kpwd,kpwd->kpw", here[..., :3] - a[..., :3], ab)
                    / np.maximum(np.einsum("kpwd,kpwd->kpw", ab, ab), 1e-300), 0.0, 1.0)
        nearest = a + t[..., None] * (b - a)
        off = (np.linalg.norm(here[..., :3] - nearest[..., :3], axis=-1)
               + np.abs(here[..., 3] - nearest[..., 3]))
        out[start:start + block] = off.min(axis=2).max(axis=1)
    return out


def _bspline_basis(n_control: int, samples_per_segment: int) -> np.ndarray:
    """``(samples, n_control)``: a uniform cubic B-spline of ``n_control`` points at
    ``samples_per_segment`` even parameters per segment (end included): :func:`evaluate_cubic`
    of the identity."""
    _, _, basis = evaluate_cubic(np.zeros((n_control, 3)), [n_control], basis="bspline",
                                 wrap="nonperiodic", samples_per_segment=samples_per_segment,
                                 values=np.eye(n_control))
    return basis


def quadratic_to_uniform_bspline(control, counts, radius, *, tolerance: float = 0.01):
    """Clamped uniform degree-2 B-splines, with their radii, as uniform cubic B-spline curves.

    Each curve of ``k`` control points (``k - 2`` knot spans; a curve of two
    points is its line) becomes either

    - **one** uniform cubic B-spline of ``q (k - 2)`` segments (``q (k - 2) + 3``
      control points, nonperiodic: the curves of Mitsuba's ``bsplinecurve`` and
      USD's ``bspline`` basis), the least-squares fit to the exact curve at
      :data:`FIT_SAMPLES` even parameters per segment (one pseudo-inverse for all
      curves of one length), for the first ``q`` of :data:`SEGMENTS_PER_SPAN` at
      which the fit's distance from the exact curve (at twice as many samples; to
      the exact curve as a polyline of :data:`REFERENCE_SAMPLES` points a segment
      where the distance at equal parameters, which bounds it, is over the
      tolerance but within :data:`SCREEN` times it) plus the difference of the radii
      stays within ``tolerance`` times the curve's largest radius; or
    - ``k - 2`` uniform cubic B-splines of **one segment** each, exactly its knot
      spans: Bezier extraction and degree elevation
      (:func:`quadratic_to_cubic_bezier`), then each Bezier segment's points
      times :data:`BEZIER_TO_BSPLINE`. They meet end to end with one tangent
      (the quadratic is C1 at its knots; a C2 cubic cannot follow its jumps of
      curvature, which is why a fit may not do).

    Parameters
    ----------
    control : (n_points, 3) ndarray
        Control points, one curve after another.
    counts : (n_curves,) array_like of int, each >= 2
    radius : (n_points,) ndarray
        The radius's control values (a B-spline over the same knots).
    tolerance : float, default: 0.01
        Allowed error of a fit, as a fraction of each curve's largest radius.

    Returns
    -------
    points : (m, 3) ndarray
        Control points of the cubic curves, one after another.
    radii : (m,) ndarray
    counts : (n_cubic,) int64 ndarray
        Control points of each cubic curve.
    strand : (n_cubic,) int64 ndarray
        The input curve each cubic curve belongs to (ascending).
    error : (n_curves,) ndarray
        Each input curve's largest error over its largest radius (0 for exact segments).

    Examples
    --------
    >>> control = np.array([[0, 0, 0], [0, 1, 0], [1, 2, 0], [2, 2, 0]], float)
    >>> points, radii, n, strand, error = quadratic_to_uniform_bspline(control, [4], np.full(4, 0.5))
    >>> n.tolist(), strand.tolist(), bool(error[0] <= 0.01)
    ([5], [0], True)
    """
    control = np.asarray(control, dtype=np.float64).reshape(-1, 3)
    radius = np.asarray(radius, dtype=np.float64).reshape(-1)
    counts = np.asarray(counts, dtype=np.int64)
    tolerance = float(tolerance)
    if not len(counts):
        return (np.zeros((0, 3)), np.zeros(0), np.zeros(0, dtype=np.int64),
                np.zeros(0, dtype=np.int64), np.zeros(0))
    data, cubic_counts = quadratic_to_cubic_bezier(np.column_stack([control, radius]), counts)
    spans = (cubic_counts - 1) // 3
    starts = np.zeros(len(counts) + 1, dtype=np.int64)
    np.cumsum(cubic_counts, out=starts[1:])
    scale = np.maximum.reduceat(np.abs(radius), np.concatenate([[0], np.cumsum(counts)[:-1]]))
    scale = np.where(scale > 0, scale, 1.0)
    pieces = [None] * len(counts)  # per curve: (control values (c, 4), their counts)
    error = np.zeros(len(counts))
    for n_spans in np.unique(spans):
        curves = np.flatnonzero(spans == n_spans)
        bezier = data[starts[curves][:, None] + np.arange(3 * n_spans + 1)[None, :]]
        left = np.arange(len(curves))  # positions in curves still without a fit
        group = np.full(len(curves), 3 * n_spans + 1)
        for q in SEGMENTS_PER_SPAN:
            if not len(left) or n_spans > FIT_MAX_SPANS:
                break
            n_control = int(q * n_spans) + 3
            if n_control >= 4 * n_spans:  # no fewer points than the exact segments
                break
            flat = bezier[left].reshape(-1, 4)
            targets = []
            for samples in (FIT_SAMPLES, REFERENCE_SAMPLES):
                xyz, _, r = evaluate_cubic(flat[:, :3], group[left], basis="bezier",
                                           wrap="nonperiodic", samples_per_segment=q * samples,
                                           values=flat[:, 3:])
                targets.append(np.concatenate([xyz, r], axis=1).reshape(len(left), -1, 4))
            solution = np.einsum("kr,crd->ckd", np.linalg.pinv(_bspline_basis(n_control,
                                                                               FIT_SAMPLES)),
                                 targets[0], optimize=True)
            again = np.einsum("rk,ckd->crd", _bspline_basis(n_control, 2 * FIT_SAMPLES), solution,
                              optimize=True)
            reference = targets[1][:, ::REFERENCE_SAMPLES // (2 * FIT_SAMPLES)]
            miss = (np.linalg.norm(again[..., :3] - reference[..., :3], axis=2)
                    + np.abs(again[..., 3] - reference[..., 3])).max(axis=1) / scale[curves[left]]
            # at equal parameters the miss bounds the distance; near it, measure the distance
            near = (miss > tolerance) & (miss <= SCREEN * tolerance)
            if near.any():
                miss[near] = _polyline_miss(again[near], targets[1][near],
                                            REFERENCE_SAMPLES // (2 * FIT_SAMPLES),
                                            REFERENCE_SAMPLES) / scale[curves[left[near]]]
            for index in np.flatnonzero(miss <= tolerance):
                curve = curves[left[index]]
                pieces[curve] = (solution[index], np.array([n_control], dtype=np.int64))
                error[curve] = miss[index]
            left = left[miss > tolerance]
        if len(left):  # exact: one B-spline segment per knot span
            rows = 3 * np.arange(n_spans)[:, None] + np.arange(4)[None, :]  # (spans, 4)
            exact = np.einsum("ij,csjd->csid", BEZIER_TO_BSPLINE, bezier[left][:, rows],
                              optimize=True)
            spans_counts = np.full(int(n_spans), 4, dtype=np.int64)
            for index, values in zip(left, exact):
                pieces[curves[index]] = (values.reshape(-1, 4), spans_counts)
    out = np.concatenate([values for values, _ in pieces])
    out_counts = np.concatenate([n for _, n in pieces]).astype(np.int64)
    strand = np.repeat(np.arange(len(counts)), [len(n) for _, n in pieces])
    return out[:, :3], out[:, 3], out_counts, strand, error


#: Segments per knot span tried, in order, by :func:`fit_strands` (a strand of ``k`` control
#: points gets ``q (k - 2) + 3`` B-spline control points; at ``q = 3`` as many as its exact
#: Bezier segments).
STRAND_FIT_SEGMENTS = (1, 2, 3)
#: Curves of more knot spans than this are not fitted by :func:`fit_strands` (its least squares
#: grow with the cube of the control points).
STRAND_FIT_MAX_SPANS = 1024


def _quadratic_at(n_control: int, per_span: int) -> np.ndarray:
    """``(per_span * n_spans + 1, n_control)``: a clamped uniform quadratic of ``n_control``
    points (a line for two) at ``per_span`` even parameters per knot span, end included."""
    bezier, counts = quadratic_to_cubic_bezier(np.eye(n_control), [n_control])
    _, _, values = evaluate_cubic(np.zeros((len(bezier), 3)), counts, basis="bezier",
                                  wrap="nonperiodic", samples_per_segment=per_span, values=bezier)
    return values


class StrandFit:
    """Uniform cubic B-splines fitted to clamped quadratic strands: one linear map per strand length.

    Made by :func:`fit_strands`. Every strand keeps the number of B-spline
    control points chosen there, so the same map turns any later position of
    the strands (an animation's frames) into curves of the same layout.

    Attributes
    ----------
    counts : (n_curves,) int64 ndarray
        B-spline control points per strand.
    error : (n_curves,) ndarray
        Each strand's error on the control points it was fitted to (see
        :meth:`miss`), as a fraction of its largest radius.

    Parameters
    ----------
    in_counts : (n_curves,) array_like of int
        Quadratic control points per strand, as fitted.
    groups : list of tuple
        The fit's maps, one per (strand length, segments) group: ``(k, q, strands, fit, rows)``.
    counts : (n_curves,) int64 ndarray
        B-spline control points per strand.
    error : (n_curves,) ndarray
        Each strand's fitting error, as a fraction of its largest radius.
    """

    def __init__(self, in_counts, groups, counts, error):
        self._in_counts = np.asarray(in_counts, dtype=np.int64)
        self._in_offsets = np.concatenate([[0], np.cumsum(in_counts)]).astype(np.int64)
        self._groups = groups  # (k, q, strands, fit map (m, k), output rows)
        self.counts = counts
        self.error = error

    def points(self, control) -> np.ndarray:
        """``(counts.sum(), d)``: the B-spline control points (or any values: the radius) of
        strands whose quadratic control values are ``control (n_points, d)``.

        Parameters
        ----------
        control : (n_points, ...) array_like
            The strands' quadratic control values, one strand after another, in the layout fitted.

        Returns
        -------
        (counts.sum(), ...) ndarray
            The B-spline control values, one strand after another.
        """
        control = np.asarray(control, dtype=np.float64)
        flat = control.reshape(len(control), -1)
        out = np.empty((int(self.counts.sum()), flat.shape[1]))
        for k, _, strands, fit, rows in self._groups:  # over (length, segments) groups
            values = flat[self._in_offsets[strands][:, None] + np.arange(k)]  # (c, k, d)
            out[rows] = np.einsum("mk,ckd->cmd", fit, values, optimize=True).reshape(-1, flat.shape[1])
        return out.reshape((-1,) + control.shape[1:])

    def miss(self, control, radius, fitted=None) -> np.ndarray:
        """Each strand's largest distance from its exact curve, plus the radius's difference
        there, at ``2 *`` :data:`FIT_SAMPLES` even parameters per B-spline segment, over its
        largest radius.

        Parameters
        ----------
        control : (n_points, 3) ndarray
        radius : (n_points,) ndarray
        fitted : (counts.sum(), 4) ndarray, optional
            :meth:`points` of ``control`` and ``radius`` side by side, if already made.

        Returns
        -------
        (n_curves,) ndarray
        """
        data = np.column_stack([np.asarray(control, np.float64).reshape(-1, 3),
                                np.asarray(radius, np.float64).reshape(-1)])
        fitted = self.points(data) if fitted is None else fitted
        out = np.zeros(len(self.counts))
        for k, q, strands, fit, rows in self._groups:
            values = data[self._in_offsets[strands][:, None] + np.arange(k)]
            out[strands] = _miss(values, fitted[rows].reshape(len(strands), len(fit), 4), q)
        return out


def _quadratic_spans(values, per_span: int) -> np.ndarray:
    """``(c, n_spans, d, per_span + 1)``: clamped uniform quadratics of ``values (c, k, d)``
    (a line for ``k = 2``) at ``t = 0, 1 / per_span, ..., 1`` of each knot span."""
    t = np.arange(per_span + 1) / per_span
    b0, b1, b2 = (1 - t) ** 2, 2 * t * (1 - t), t**2
    dtype = values.dtype
    k = values.shape[1]
    if k == 2:
        return np.matmul(np.swapaxes(values, 1, 2), np.stack([1 - t, t]).astype(dtype))[:, None]
    windows = np.lib.stride_tricks.sliding_window_view(values, 3, axis=1)  # (c, k - 2, d, 3)
    # a span's Bezier points from its three control points (Bezier extraction, clamped ends)
    out = np.matmul(windows, np.stack([b0 / 2, b0 / 2 + b1 + b2 / 2, b2 / 2]).astype(dtype))
    ends = ([(0, [b0, b1, b2])] if k == 3 else
            [(0, [b0, b1 + b2 / 2, b2 / 2]), (-1, [b0 / 2, b0 / 2 + b1, b2])])
    for span, weights in ends:
        out[:, span] = windows[:, span] @ np.stack(weights).astype(dtype)
    return out


def _miss(values, fitted, q: int, block: int = 256) -> np.ndarray:
    """Per curve of ``values (c, k, 4)`` (xyz and radius): the largest distance of its
    ``fitted`` B-spline ``(c, m, 4)`` (``q`` segments a span) from it, plus the radius's
    difference, at ``2 *`` :data:`FIT_SAMPLES` ``+ 1`` equal parameters per segment, over the
    curve's largest radius (in float32: a measure, not a result)."""
    samples = 2 * FIT_SAMPLES
    weights = basis_weights("bspline", np.arange(samples + 1) / samples).T.astype(np.float32)
    out = np.empty(len(values))
    for start in range(0, len(values), block):  # blocks of curves: the samples stay small
        here = values[start:start + block].astype(np.float32)
        near = fitted[start:start + block].astype(np.float32)
        n = len(here)
        exact = _quadratic_spans(here, q * samples)  # (c, spans, 4, q * l + 1)
        spans = exact.shape[1]
        windows = np.lib.stride_tricks.sliding_window_view(near, 4, axis=1)  # (c, m - 3, 4, 4)
        curve = np.matmul(windows, weights).reshape(n, spans, q, 4, samples + 1)
        off = curve[..., :samples] - exact[..., :-1].reshape(n, spans, 4, q, samples).swapaxes(2, 3)
        off[..., 3, :] = np.abs(off[..., 3, :])
        miss = np.sqrt(np.square(off[..., :3, :]).sum(axis=-2)) + off[..., 3, :]
        end = curve[:, -1, -1, :, -1] - exact[:, -1, :, -1]  # the curve's end
        end = np.sqrt(np.square(end[:, :3]).sum(axis=1)) + np.abs(end[:, 3])
        scale = np.abs(here[..., 3]).max(axis=1)
        out[start:start + n] = (np.maximum(miss.reshape(n, -1).max(axis=1), end)
                                / np.where(scale > 0, scale, 1.0))
    return out


def fit_strands(counts, frames, *, tolerance: float):
    """Clamped uniform degree-2 B-splines as uniform cubic B-splines (USD's ``bspline``), if
    within ``tolerance`` on every frame and fewer points than their exact Bezier segments.

    Each strand of ``k`` control points gets the least-squares fit (at
    :data:`FIT_SAMPLES` even parameters per segment) of ``q (k - 2) + 3``
    control points, for the first ``q`` of :data:`STRAND_FIT_SEGMENTS` at
    which its distance from the exact curve, plus the radius's difference,
    at twice as many parameters, stays within ``tolerance`` times its
    largest radius on every frame (:meth:`StrandFit.miss`). The fit is one
    matrix per strand length and ``q``, so an animation keeps one layout on
    every frame. The frames are gone through once per ``q`` tried, one at a time.

    Parameters
    ----------
    counts : (n_curves,) array_like of int, each >= 2
        Control points per strand (the same on every frame).
    frames : callable
        ``frames()`` gives the frames again from the first, each ``(control
        (n_points, 3), radius (n_points,))``: the control points and the
        radius's control values (a B-spline over the same knots).
    tolerance : float
        A fraction of each strand's largest radius.

    Returns
    -------
    StrandFit or None
        Its ``error`` each strand's largest over the frames. ``None`` when a
        strand misses at every ``q``, has more than
        :data:`STRAND_FIT_MAX_SPANS` spans, or the fit has no fewer points than
        :func:`quadratic_to_cubic_bezier` gives: take the exact Bezier segments.

    Examples
    --------
    A helix of 40 control points, 0.1 thick: 41 B-spline points hold it within 5 %.

    >>> t = np.linspace(0, 1, 40)[:, None]
    >>> control = np.hstack([np.cos(6 * t), np.sin(6 * t), t])
    >>> fit = fit_strands([40], lambda: [(control, np.full(40, 0.1))], tolerance=0.05)
    >>> fit.counts.tolist(), round(float(fit.error[0]), 3)
    ([41], 0.021)
    """
    counts = np.asarray(counts, dtype=np.int64)
    offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    spans = np.maximum(counts - 2, 1)
    if len(counts) and spans.max() > STRAND_FIT_MAX_SPANS:
        return None
    chosen, error = np.zeros(len(counts), dtype=np.int64), np.zeros(len(counts))
    maps = {}
    left = np.arange(len(counts))
    for q in STRAND_FIT_SEGMENTS:
        if not len(left):
            break
        lengths = [int(k) for k in np.unique(counts[left])]
        for k in lengths:
            basis = _bspline_basis(q * max(k - 2, 1) + 3, FIT_SAMPLES)  # by the normal equations
            maps[k, q] = np.linalg.solve(basis.T @ basis,
                                         basis.T @ _quadratic_at(k, q * FIT_SAMPLES))
        worst = np.zeros(len(left))
        for control, radius in frames():  # over the frames, one at a time
            data = np.column_stack([np.asarray(control, np.float64).reshape(-1, 3),
                                    np.asarray(radius, np.float64).reshape(-1)])
            for k in lengths:
                here = np.flatnonzero(counts[left] == k)
                values = data[offsets[left[here]][:, None] + np.arange(k)]
                fitted = np.einsum("mk,ckd->cmd", maps[k, q], values, optimize=True)
                worst[here] = np.maximum(worst[here], _miss(values, fitted, q))
        good = worst <= tolerance
        chosen[left[good]], error[left[good]] = q, worst[good]
        left = left[~good]
    if len(left):
        return None
    fit_counts = chosen * spans + 3
    if fit_counts.sum() >= (3 * spans + 1).sum():
        return None
    out_offsets = np.concatenate([[0], np.cumsum(fit_counts)]).astype(np.int64)
    groups = []
    for (k, q), fit in maps.items():
        strands = np.flatnonzero((counts == k) & (chosen == q))
        if len(strands):
            rows = (out_offsets[strands][:, None] + np.arange(len(fit))).reshape(-1)
            groups.append((k, q, strands, fit, rows))
    return StrandFit(counts, groups, fit_counts, error)
