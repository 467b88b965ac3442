"""Uniform cubic curves, numpy only: Bezier, B-spline and Catmull-Rom segments, batched.

The curves USD's ``BasisCurves`` hold (``type = "cubic"``): each segment is
four control points and a basis matrix ``M`` (rows for ``t^3, t^2, t, 1``),
so a segment's point at ``t`` is ``[t^3, t^2, t, 1] M P``. Every curve of
every length is evaluated in one contraction (:func:`evaluate_cubic`). A
groom's clamped uniform degree-2 NURBS centreline is turned into cubic Bezier
segments exactly by Bezier extraction and degree elevation
(:func:`quadratic_to_cubic_bezier`; The NURBS Book, sections 5.3 and 5.5), and
from those into uniform cubic B-splines for the path tracer
(:func:`quadratic_to_uniform_bspline`). :mod:`hairvtk.io.usd` reads USD's cubic
curves through these.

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
    """Values given at segment ends at :func:`evaluate_cubic`'s samples.

    Linear within each segment.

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
    control = np.asarray(control, dtype=np.float64)  # (n_points,) or (n_points, d)
    control, counts, offsets = _as_quadratics(control, np.asarray(counts, dtype=np.int64))
    n, tail = len(counts), control.shape[1:]
    # Per curve of k points the Bezier vertices are the k - 1 "knot" vertices K (c_0, the
    # midpoints (c_j + c_j+1) / 2 between, c_k-1) every third row, and between K_j and K_j+1
    # (K_j + 2 c_j+1) / 3 and (2 c_j+1 + K_j+1) / 3: a few whole-array sums, no gathers.
    cubic_counts = 3 * counts - 5
    if n and np.all(counts == counts[0]):  # one count (a grown groom): strided views
        k = int(counts[0])
        c = control.reshape(n, k, *tail)
        out = np.empty((n, 3 * k - 5, *tail))
        knots = out[:, ::3]
        np.add(c[:, :-1], c[:, 1:], out=knots)
        knots /= 2
        knots[:, 0], knots[:, -1] = c[:, 0], c[:, -1]
        twice = c[:, 1:-1] * 2
        for rows, knot in ((out[:, 1::3], knots[:, :-1]), (out[:, 2::3], knots[:, 1:])):
            np.add(knot, twice, out=rows)
            rows /= 3
        return out.reshape(-1, *tail), cubic_counts
    knots, twice, not_last, not_first = _knots(control, counts, offsets)  # any counts: masks
    out_offsets = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(cubic_counts, out=out_offsets[1:])
    phase = (np.arange(int(out_offsets[-1])) - np.repeat(out_offsets[:-1], cubic_counts)) % 3
    out = np.empty((int(out_offsets[-1]), *tail))
    out[phase == 0] = knots
    out[phase == 1] = (knots[not_last] + twice) / 3
    out[phase == 2] = (twice + knots[not_first]) / 3
    return out, cubic_counts




def _as_quadratics(control, counts):
    """Curves of two points as the quadratic with the midpoint inserted (the same line).

    Returns ``control, counts, offsets``.
    """
    counts = np.asarray(counts, dtype=np.int64)
    offsets = np.zeros(len(counts) + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    two = counts == 2
    if two.any():
        mids = (control[offsets[:-1][two]] + control[offsets[:-1][two] + 1]) / 2
        control = np.insert(control, offsets[:-1][two] + 1, mids, axis=0)
        counts = counts + two
        np.cumsum(counts, out=offsets[1:])
    return control, counts, offsets


def _knots(control, counts, offsets):
    """Clamped quadratics' points at their knots, twice their inner control points, and masks.

    The points at the knots are ``k - 1`` per curve (``c_0``, the midpoints, ``c_{k-1}``), the inner
    control points ``k - 2``; the masks mark the knots that are not a curve's last / first.
    """
    n = len(counts)
    knot_offsets = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(counts - 1, out=knot_offsets[1:])
    between = np.ones(max(len(control) - 1, 0), dtype=bool)
    between[offsets[1:-1] - 1] = False  # the midpoint across two curves
    knots = ((control[:-1] + control[1:]) / 2)[between]
    knots[knot_offsets[:-1]] = control[offsets[:-1]]
    knots[knot_offsets[1:] - 1] = control[offsets[1:] - 1]
    inner = np.ones(len(control), dtype=bool)
    inner[offsets[:-1]] = inner[offsets[1:] - 1] = False
    not_last, not_first = np.ones(len(knots), dtype=bool), np.ones(len(knots), dtype=bool)
    not_last[knot_offsets[1:] - 1] = not_first[knot_offsets[:-1]] = False
    return knots, control[inner] * 2, not_last, not_first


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
    """Per curve, the largest distance from ``points`` to the ``reference`` polyline near them.

    ``points`` ``(c, p, 4)`` hold xyz and radius, ``reference`` ``(c, r, 4)``: point ``i`` is
    measured against the reference's segments within ``window`` of its sample ``step * i``. The
    radius's difference there comes with it.
    """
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
    """``(samples, n_control)``: a uniform cubic B-spline of ``n_control`` points at its samples.

    ``samples_per_segment`` even parameters per segment (end included): :func:`evaluate_cubic` of
    the identity.
    """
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
    >>> points, radii, n, strand, error = quadratic_to_uniform_bspline(control, [4],
    ...                                                                np.full(4, 0.5))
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
