"""Curvature, torsion, curl diameter, tortuosity and length of strands, on fine centrelines.

Every strand's centreline (the degree-2 B-spline of :mod:`hairvtk.groom.tubes`)
is sampled finely, :data:`SAMPLES_PER_SPAN` samples per knot span, at
parameters that fall on its knots (:func:`fine_parameters`), and measured as
the polyline through those samples with the discrete Frenet frame
(:func:`polyline_angles`; the Frenet-Serret frame of M. do Carmo, *Differential
Geometry of Curves and Surfaces*, 1976, section 1-5, and its discrete form in
T. Hoffmann, *Discrete Differential Geometry of Curves and Surfaces*, 2009, and
M. Bergou et al., "Discrete elastic rods", ACM TOG 27(3), 2008):

* **curvature** ``k`` (Frenet-Serret, ``|T'(s)|``): the tangent's turning
  angle at each sample over the arc length around it (the turning-angle
  curvature of discrete differential geometry); a strand's curvature is its
  arc-length mean ``integral k ds / L``, its total turning over its length;
* **torsion** ``t`` (Frenet-Serret, ``-B'(s) . N(s)``): the binormal's
  turning angle about each edge over the edge's length, a right-handed
  helix positive; the binormal is taken as a line (angles modulo pi), so the
  flip of the binormal at an inflection of a plane curve is no torsion;
* **curl diameter**: the diameter ``2 k / (k^2 + t^2)`` of the helix that has
  the strand's curvature and torsion (a helix of radius ``r`` and pitch
  ``2 pi c`` has ``k = r / (r^2 + c^2)`` and ``t = c / (r^2 + c^2)``, so this is
  ``2 r``); for a plane curl ``t = 0`` and it is ``2 / k``, the diameter of the
  osculating circle, the *curve diameter* of hair science (the diameter of
  the circle that fits a curl: de la Mettrie et al. 2007, "Shape variability
  and classification of human hair: a worldwide approach", Human Biology
  79(3), 265-281, who measure it with a template of circles);
* **tortuosity**: arc length over chord (1 straight).

Why fine samples of the spline and not its exact derivatives: a degree-2
B-spline is a plane parabola on every knot span (its third derivative is 0),
so its exact torsion is 0 inside every span and all of its twisting sits at
the knots, where the osculating plane jumps from one span's plane to the
next. Pointwise exact derivatives would report no torsion for a helix; the
polyline through samples that include the knots keeps the binormal's turn
at every knot, and the total turning over a stretch of strand divided by
its length (what is averaged here) converges to the helix's torsion. Its
curvature is piecewise smooth, and its curvature and torsion per span match
those of the curve the control points were sampled from to second order in
the control spacing.

**The curly part** of a strand: the samples whose curvature, averaged over
one knot span around them (:data:`SAMPLES_PER_SPAN` samples), is at least
:data:`CURLY_FRACTION` of the strand's own typical curvature (the
:data:`REFERENCE_QUANTILE` quantile of those averages), in strands whose
typical curvature would turn them by at least :data:`MIN_CURL_TURNING`
radians over their length (others are straight: no curly part). The curl
diameter and the torsion are measured over the curly part only (the Frenet
frame is undefined where the strand is straight); a straight strand has no
curl diameter (NaN, ``None`` in summaries) and torsion 0. The torsion is
measured from half a span after the root to half a span before the tip: no
knot lies nearer the ends, so those half-spans would add length without
twist.
"""

from __future__ import annotations

import numpy as np

from .._checks import check_int
from .twist import _curves

#: Fine samples per knot span of a centreline (the samples fall on the knots).
SAMPLES_PER_SPAN = 8
#: Samples measured at once: blocks of strands of about this many samples cap the memory.
BLOCK_SAMPLES = 1 << 15
#: A sample is curly when its span-averaged curvature is at least this fraction of the strand's.
CURLY_FRACTION = 0.25
#: The strand's own curvature scale: this quantile of its span-averaged curvatures.
REFERENCE_QUANTILE = 0.9
#: Strands whose curvature scale turns them by less than this over their length (radians) are
#: straight.
MIN_CURL_TURNING = 0.25
#: Consecutive edges whose cross product is below this fraction of their lengths' product are
#: collinear.
COLLINEAR_SINE = 1e-9

#: The per-strand measures of :func:`curl_measures` and :func:`strand_measures`.
MEASURES = ("length", "chord", "tortuosity", "curvature", "torsion", "curl_diameter",
            "curly_length")


def _dot(a, b):
    """Dot product of planar vectors ``(3, ...)``."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b):
    """Cross product of planar vectors ``(3, ...)``."""
    return np.stack([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def _planar_angles(points):
    """:func:`polyline_angles` of planar polylines ``(3, m, n)``.

    Along axis 1, strands on axis 2.
    """
    edges = np.diff(points, axis=1)  # (3, m - 1, n)
    lengths = np.sqrt(_dot(edges, edges))
    e0, e1 = edges[:, :-1], edges[:, 1:]
    cross = _cross(e0, e1)  # e_{i-1} x e_i: the binormal's direction at every interior point
    sine = np.sqrt(_dot(cross, cross))
    turning = np.arctan2(sine, _dot(e0, e1))
    collinear = sine <= COLLINEAR_SINE * lengths[:-1] * lengths[1:]
    # the angle from c_i = e_{i-1} x e_i to c_{i+1} = e_i x e_{i+1} about e_i, without
    # normalizing either: c_i x c_{i+1} = det(e_{i-1}, e_i, e_{i+1}) e_i, so its component
    # along e_i / |e_i| is det |e_i|, with det = e_{i-1} . c_{i+1}
    along = _dot(edges[:, :-2], cross[:, 1:]) * lengths[1:-1]
    angle = np.arctan2(along, _dot(cross[:, :-1], cross[:, 1:]))
    twisting = np.mod(angle + np.pi / 2, np.pi) - np.pi / 2
    defined = ~(collinear[:-1] | collinear[1:]) & (lengths[1:-1] > 0)
    return lengths, turning, np.where(defined, twisting, 0.0), defined


def polyline_angles(curves):
    """Edge lengths, tangent turning angles and binormal turning angles of polylines.

    Parameters
    ----------
    curves : (..., m, 3) ndarray
        Polylines of ``m >= 2`` points.

    Returns
    -------
    lengths : (..., m - 1) ndarray
        Edge lengths.
    turning : (..., m - 2) ndarray
        Angle between consecutive edges at every interior point, in ``[0, pi]``.
    twisting : (..., m - 3) ndarray
        Signed angle of the binormal about each interior edge, from the
        binormal at its first point to that at its second, modulo pi in
        ``[-pi/2, pi/2)``; 0 where either binormal is undefined (collinear
        edges). Positive for a right-handed helix.
    defined : (..., m - 3) bool ndarray
        Where ``twisting`` is defined.

    Examples
    --------
    >>> import numpy as np
    >>> square = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    >>> lengths, turning, twisting, defined = polyline_angles(square)
    >>> lengths, np.degrees(turning), twisting, defined
    (array([1., 1., 1.]), array([90., 90.]), array([0.]), array([ True]))
    """
    curves = _curves(curves)
    lead, m = curves.shape[:-2], curves.shape[-2]
    planar = np.ascontiguousarray(curves.reshape(-1, m, 3).transpose(2, 1, 0))
    if m < 3:  # one edge: no turning
        edges = np.diff(planar, axis=1)
        empty = np.zeros((0, planar.shape[2]))
        results = (np.sqrt(_dot(edges, edges)), empty, empty, empty.astype(bool))
    else:
        results = _planar_angles(planar)
    return tuple(np.moveaxis(r, 0, -1).reshape(*lead, r.shape[0]) for r in results)


def _window_sums(values, half_width):
    """Sums of ``values`` ``(m, n)`` over rows ``[i - half_width, i + half_width]`` (clipped)."""
    m = values.shape[0]
    cumulative = np.zeros((m + 1,) + values.shape[1:])
    np.cumsum(values, axis=0, out=cumulative[1:])
    index = np.arange(m)
    low, high = np.maximum(index - half_width, 0), np.minimum(index + half_width + 1, m)
    return cumulative[high] - cumulative[low]


def curl_measures(curves, *, window: int = SAMPLES_PER_SPAN) -> dict:
    """Length, tortuosity, curvature, torsion and curl diameter of every polyline.

    The definitions are in :mod:`hairvtk.stats.curl`: curvature as turning
    angle over arc length, torsion as binormal turning angle over arc length,
    the curl diameter ``2 k / (k^2 + t^2)`` from the curly part's mean
    curvature ``k`` and mean ``|t|``.

    Parameters
    ----------
    curves : (n, m, 3) ndarray
        Finely sampled polylines (for strands: :func:`strand_measures`
        samples the centrelines for you).
    window : int, default: SAMPLES_PER_SPAN
        Samples over which the curvature is averaged to find the curly part
        (one knot span of the centreline); torsion is measured from half a
        window after the root to half a window before the tip.

    Returns
    -------
    dict of (n,) ndarray
        ``length`` (arc length), ``chord`` (root to tip distance),
        ``tortuosity`` (``length / chord``, inf for a closed strand),
        ``curvature`` (arc-length mean over the whole polyline), ``torsion``
        (arc-length mean of ``|t|`` over the curly part, 0 without one),
        ``curl_diameter`` (NaN without a curly part), ``curly_length`` (arc
        length of the curly part).

    Examples
    --------
    >>> import numpy as np
    >>> s = np.linspace(0, 6 * np.pi, 400)
    >>> helix = np.column_stack([2 * np.cos(s), 2 * np.sin(s), 0.5 * s])[None]  # r = 2, c = 0.5
    >>> measures = curl_measures(helix)
    >>> [round(float(measures[key][0]), 3) for key in ("curvature", "torsion", "curl_diameter")]
    [0.471, 0.118, 4.0]
    """
    curves = _curves(curves)
    if curves.ndim != 3:
        raise ValueError(f"curves must have shape (n, m, 3), got {curves.shape}")
    window = check_int(window, "window", minimum=1)
    return _planar_measures(np.ascontiguousarray(curves.transpose(2, 1, 0)), window)


def _planar_measures(points, window):
    """:func:`curl_measures` of planar polylines ``(3, m, n)``."""
    _, m, n = points.shape
    chord_vector = points[:, -1] - points[:, 0]
    chord = np.sqrt(_dot(chord_vector, chord_vector))
    if m < 3:
        length = np.sqrt(_dot(chord_vector, chord_vector))
        zero, nan = np.zeros(n), np.full(n, np.nan)
        with np.errstate(divide="ignore", invalid="ignore"):
            tortuosity = np.where(chord > 0, 1.0, np.inf)
        return {"length": length, "chord": chord, "tortuosity": tortuosity, "curvature": zero,
                "torsion": zero, "curl_diameter": nan, "curly_length": zero}
    lengths, turning, twisting, defined = _planar_angles(points)
    length = lengths.sum(axis=0)
    dual = 0.5 * (lengths[:-1] + lengths[1:])  # arc length around every interior sample
    half = window // 2
    with np.errstate(divide="ignore", invalid="ignore"):
        tortuosity = np.where(chord > 0, length / np.where(chord > 0, chord, 1.0), np.inf)
        curvature = turning.sum(axis=0) / dual.sum(axis=0)
        smooth = _window_sums(turning, half) / _window_sums(dual, half)
    smooth = np.nan_to_num(smooth, nan=0.0, posinf=0.0)
    scale = np.quantile(smooth, REFERENCE_QUANTILE, axis=0)
    curly = (smooth >= CURLY_FRACTION * scale) & (smooth > 0) & \
        (scale * length >= MIN_CURL_TURNING)
    curly_dual = np.where(curly, dual, 0.0).sum(axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        curly_length = length * curly_dual / dual.sum(axis=0)  # the end half-edges in proportion
    # torsion away from the ends by half a window: a spline's twist sits at its knots, and the
    # first and last half-spans (no knot at the strand's ends) would count length without twist
    interior = np.zeros((m - 3, 1), bool)
    interior[max(half - 1, 0):max(m - 2 - half, 0)] = True
    curly_edges = curly[:-1] & curly[1:] & defined & interior
    edge_length = np.where(curly_edges, lengths[1:-1], 0.0).sum(axis=0)
    has_curl = curly_dual > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        curly_k = np.where(curly, turning, 0.0).sum(axis=0) / curly_dual
        curly_t = np.where(curly_edges, np.abs(twisting), 0.0).sum(axis=0) / edge_length
        curly_t = np.where(has_curl & (edge_length > 0), curly_t, 0.0)
        diameter = np.where(has_curl, 2 * curly_k / (curly_k**2 + curly_t**2), np.nan)
    return {"length": length, "chord": chord, "tortuosity": tortuosity,
            "curvature": np.where(length > 0, curvature, np.nan), "torsion": curly_t,
            "curl_diameter": diameter, "curly_length": np.where(has_curl, curly_length, 0.0)}


def fine_parameters(n_control: int, *, samples_per_span: int = SAMPLES_PER_SPAN) -> np.ndarray:
    """The ``u`` at which a centreline of ``n_control`` points is measured.

    On its knots and between them.

    ``samples_per_span`` even samples in every knot span of
    :func:`hairvtk.groom.tubes.centerline_knots`, and the last knot: every
    knot is a sample (``samples_per_span * n_spans + 1`` in all, even for the
    clamped uniform knots).

    Parameters
    ----------
    n_control : int
        The centreline's control points.
    samples_per_span : int, default: 8
        Even samples in every knot span.

    Returns
    -------
    (samples_per_span * n_spans + 1,) ndarray
        The parameters, increasing from 0 to 1.

    Examples
    --------
    >>> fine_parameters(4, samples_per_span=2)  # knots 0, 0.5, 1
    array([0.  , 0.25, 0.5 , 0.75, 1.  ])
    """
    from ..groom.tubes import centerline_knots

    n_control = check_int(n_control, "n_control", minimum=2)
    samples_per_span = check_int(samples_per_span, "samples_per_span", minimum=1)
    breaks = np.unique(centerline_knots(n_control))
    steps = np.arange(samples_per_span) / samples_per_span
    inside = breaks[:-1, None] + steps[None, :] * np.diff(breaks)[:, None]
    return np.append(inside.ravel(), breaks[-1])


def strand_measures(groom, *, samples_per_span: int = SAMPLES_PER_SPAN) -> dict:
    """:func:`curl_measures` of every strand of a groom, on its finely sampled centreline.

    Strands are grouped by point count (one basis matrix per count, from
    :func:`fine_parameters`) and measured in blocks of about
    :data:`BLOCK_SAMPLES` samples, so memory stays bounded for any groom.

    Parameters
    ----------
    groom : hairvtk.Groom
    samples_per_span : int, default: SAMPLES_PER_SPAN

    Returns
    -------
    dict of (n_strands,) ndarray
        The keys of :data:`MEASURES` (see :func:`curl_measures`).

    Examples
    --------
    >>> import numpy as np
    >>> from hairvtk import HairParams, grow
    >>> groom = grow(HairParams(rest_angle_range=0.0, clusters=2, strands_per_cluster=3))
    >>> measures = strand_measures(groom)
    >>> measures["tortuosity"], np.round(measures["curvature"], 9), measures["curl_diameter"]
    ... # doctest: +NORMALIZE_WHITESPACE
    (array([1., 1., 1., 1., 1., 1.]), array([0., 0., 0., 0., 0., 0.]),
     array([nan, nan, nan, nan, nan, nan]))
    """
    from ..groom.tubes import centerline_degree, centerline_knots, count_groups
    from ..nurbs import basis_matrix

    samples_per_span = check_int(samples_per_span, "samples_per_span", minimum=1)
    strands = groom.strands
    out = {key: np.empty(strands.n_curves) for key in MEASURES}
    if strands.n_curves == 0:
        return out
    control = groom.control_points
    starts = strands.offsets[:-1]
    for k, members in count_groups(strands.counts):
        members = np.arange(strands.n_curves)[members]
        u = fine_parameters(k, samples_per_span=samples_per_span)
        degree = centerline_degree(k)
        basis = basis_matrix(centerline_knots(k), degree, u)  # (m, k), degree + 1 nonzeros a row
        first = np.minimum(np.argmax(basis != 0, axis=1), k - 1 - degree)  # each row's first
        columns = first[:, None] + np.arange(degree + 1)  # (m, degree + 1)
        weights = np.take_along_axis(basis, columns, axis=1)
        block = max(1, BLOCK_SAMPLES // u.size)
        for start in range(0, members.size, block):  # blocks of strands, all at once within
            chunk = members[start:start + block]
            planar = control[starts[chunk][:, None] + np.arange(k)].transpose(2, 1, 0)  # (3, k, b)
            points = weights[None, :, 0, None] * planar[:, columns[:, 0]]  # (3, m, b)
            for r in range(1, degree + 1):  # the spline's few nonzero basis functions per sample
                points += weights[None, :, r, None] * planar[:, columns[:, r]]
            measures = _planar_measures(points, samples_per_span)
            for key in MEASURES:
                out[key][chunk] = measures[key]
    return out
