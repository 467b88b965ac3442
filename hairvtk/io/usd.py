"""USD hair: ``BasisCurves`` in and out, through usd-core (``pxr``).

Reading takes every ``BasisCurves`` prim of the stage (in world space),
its ``curveVertexCounts``, ``points`` and ``widths`` (halved: USD widths are
diameters), and evaluates cubic curves (``bspline``, ``catmullRom``,
``bezier``; ``nonperiodic``, ``periodic`` and ``pinned`` wrap) to points with
numpy, ``samples_per_segment`` per segment, before the tubes are built.

Writing puts the strands in one ``BasisCurves`` prim. A groom's centreline
is a clamped uniform degree-2 B-spline, which USD's uniform cubic
``bspline`` basis cannot say; it is converted *exactly* instead: Bezier
extraction gives one quadratic Bezier segment per knot span, and degree
elevation makes each a cubic Bezier segment (``type = "cubic"``, ``basis =
"bezier"``, ``3 * n_segments + 1`` vertices per strand). The radius, a
B-spline over the same knots, is converted the same way and written as
``widths`` (twice the radius) with ``vertex`` interpolation, so a USD
renderer sees the groom's own tubes. Per-strand ``cluster_id`` and
``strand_id`` are ``uniform`` primvars; the base is a ``Mesh`` prim; the
stage's up axis and metres per unit are set.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .hair import HairFormatError

#: What to install for USD files.
USD_HINT = "USD files need usd-core: pip install hairvtk[usd] (or pip install usd-core)"
USD_SUFFIXES = (".usd", ".usda", ".usdc")

#: Cubic basis matrices, rows for the powers ``t^3, t^2, t, 1``, columns the 4 control points.
BASIS_MATRICES = {
    "bezier": np.array([[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 3, 0, 0], [1, 0, 0, 0]], float),
    "bspline": np.array([[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 0, 3, 0], [1, 4, 1, 0]], float) / 6,
    "catmullRom": np.array([[-1, 3, -3, 1], [2, -5, 4, -1], [-1, 0, 1, 0], [0, 2, 0, 0]],
                           float) / 2,
}
#: Vertices between one segment's first control point and the next segment's.
VSTEP = {"bezier": 3, "bspline": 1, "catmullRom": 1}


def _pxr():
    try:
        from pxr import Gf, Sdf, Usd, UsdGeom, Vt  # noqa: F401
    except ImportError:
        raise HairFormatError(USD_HINT) from None
    import pxr

    return pxr


def basis_weights(basis: str, t: np.ndarray) -> np.ndarray:
    """Weights ``(len(t), 4)`` of a segment's 4 control points at parameters ``t`` in ``[0, 1]``."""
    t = np.asarray(t, dtype=np.float64)
    powers = np.stack([t**3, t**2, t, np.ones_like(t)], axis=1)
    return powers @ BASIS_MATRICES[basis]


def _segment_layout(counts, basis, wrap):
    """Per curve: number of segments, and the control-point index of each segment's 4 points."""
    step = VSTEP[basis]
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
    """Cubic USD curves evaluated to polylines, all curves at once.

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
    n_segments, bad = _segment_layout(counts, basis, wrap)
    if bad.any():
        index = int(np.argmax(bad))
        raise ValueError(f"curve {index} has {int(counts[index])} vertices, which is not a "
                         f"{wrap} cubic {basis} curve")
    data = points if values is None else np.hstack([points, np.asarray(values, float).reshape(
        len(points), -1)])
    offsets = np.zeros(len(counts) + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    if wrap == "pinned" and VSTEP[basis] == 1:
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
    step = VSTEP[basis]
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


def _bad(path, what):
    return HairFormatError(f"{str(path)!r} is not a valid hair USD file: {what}")


def read_usd_curves(path, *, max_memory=None, samples_per_segment: int = 4,
                    isolate: bool = True):
    """Every ``BasisCurves`` prim of a USD stage as :class:`~hairvtk.io.load.HairArrays`.

    Points are taken to world space (each prim's local-to-world transform at
    the default time); the radius is half the ``widths``; cubic curves are
    evaluated to ``samples_per_segment`` points per segment. Per-curve
    (``uniform``) primvars are kept as curve attributes.

    The stage is read in a child process (``isolate=True``,
    :func:`hairvtk.io.load.read_isolated`): usd-core's crate reader can crash
    or exhaust memory on a damaged ``.usdc`` file (seen here: SIGSEGV and
    terabyte ``madvise`` calls on flipped bytes), and that must not take the
    caller with it. Any failure comes back as one :class:`HairFormatError` line.
    """
    from .load import read_isolated, read_limit

    try:
        _pxr()
    except HairFormatError:
        raise HairFormatError(f"cannot read {str(path)!r}: {USD_HINT}") from None
    limit = read_limit(max_memory)
    if not isolate:
        return _read_guarded(path, limit, samples_per_segment)
    return read_isolated("hairvtk.io.usd", "_read_guarded", path, limit, samples_per_segment,
                         library="usd-core")


def _read_guarded(path, limit, samples_per_segment):
    """:func:`_read_usd_curves` with usd-core's errors turned into :class:`HairFormatError`."""
    from ..groom.memory import MemoryLimitError

    try:
        return _read_usd_curves(path, max_memory=limit, samples_per_segment=samples_per_segment)
    except (HairFormatError, MemoryLimitError):
        raise
    except Exception as error:  # noqa: BLE001 - usd-core's errors on damaged files vary
        raise _bad(path, f"{type(error).__name__}: {_first_line(error)}") from None


def _read_usd_curves(path, *, max_memory=None, samples_per_segment: int = 4):
    """The reading itself, in this process (see :func:`read_usd_curves`)."""
    _pxr()
    from pxr import Tf, Usd, UsdGeom

    from .load import HairArrays, check_read_memory

    try:
        stage = Usd.Stage.Open(str(path))
    except Tf.ErrorException as error:
        raise _bad(path, _first_line(error)) from None
    if stage is None:
        raise _bad(path, "USD could not open it")
    cache = UsdGeom.XformCache(Usd.TimeCode.Default())
    parts, radii, curve_parts, names, empty_prims = [], [], {}, [], []
    for prim in stage.Traverse():
        if not prim.IsA(UsdGeom.BasisCurves):
            continue
        curves = UsdGeom.BasisCurves(prim)
        where = str(prim.GetPath())
        try:
            counts = np.asarray(curves.GetCurveVertexCountsAttr().Get() or [], dtype=np.int64)
            points = np.asarray(curves.GetPointsAttr().Get() or [], dtype=np.float64)
        except Tf.ErrorException as error:
            raise _bad(path, f"{where}: {_first_line(error)}") from None
        if counts.size == 0:
            empty_prims.append(where)
            continue
        if counts.min() < 0:
            raise _bad(path, f"{where}: negative curveVertexCounts ({int(counts.min())})")
        if points.ndim != 2 or points.shape[1] != 3 or int(counts.sum()) != len(points):
            raise _bad(path, f"{where}: curveVertexCounts add up to {int(counts.sum())} points, "
                             f"points has {len(points)}")
        if not np.all(np.isfinite(points)):
            raise _bad(path, f"{where}: points have NaN or infinite values")
        kind = curves.GetTypeAttr().Get() or "cubic"
        basis = curves.GetBasisAttr().Get() or "bezier"
        wrap = curves.GetWrapAttr().Get() or "nonperiodic"
        if kind not in ("linear", "cubic") or basis not in BASIS_MATRICES or wrap not in (
                "nonperiodic", "periodic", "pinned"):
            raise _bad(path, f"{where}: unknown curve type {kind!r}, basis {basis!r} or wrap "
                             f"{wrap!r}")
        factor = 1 if kind == "linear" else samples_per_segment
        check_read_memory(path, 64 * factor * len(points) + 64 * len(counts),
                          max_memory=max_memory)
        widths = curves.GetWidthsAttr().Get()
        interpolation = curves.GetWidthsInterpolation()
        radius = None
        if widths is not None and len(widths):
            widths = np.asarray(widths, dtype=np.float64)
            if not np.all(np.isfinite(widths)) or widths.min() <= 0:
                raise _bad(path, f"{where}: widths must be finite and > 0")
            radius = _widths_per_vertex(widths / 2, interpolation, counts, kind, basis, wrap,
                                        path, where)
        matrix = np.asarray(cache.GetLocalToWorldTransform(prim), dtype=np.float64)
        if not np.allclose(matrix, np.eye(4)):
            points = points @ matrix[:3, :3] + matrix[3, :3]  # row vectors, as USD's
        uniform = {}
        for primvar in UsdGeom.PrimvarsAPI(prim).GetPrimvars():
            if primvar.GetInterpolation() != UsdGeom.Tokens.uniform:
                continue
            values = primvar.Get()
            if values is None:
                continue
            values = np.asarray(values)
            if values.ndim >= 1 and len(values) == len(counts) and values.dtype.kind in "fiub":
                uniform[primvar.GetPrimvarName()] = values
        if kind == "cubic":
            varying = radius if isinstance(radius, _Varying) else None
            per_vertex = None if radius is None or varying is not None else radius[:, None]
            try:
                points, new_counts, radius_out = evaluate_cubic(
                    points, counts, basis=basis, wrap=wrap, samples_per_segment=samples_per_segment,
                    values=per_vertex)
            except ValueError as error:
                raise _bad(path, f"{where}: {error}") from None
            if varying is not None:
                radius = varying.at_samples(samples_per_segment)
            else:
                radius = None if radius is None else radius_out[:, 0]
            counts = new_counts
        elif wrap == "periodic":  # a closed polyline: the first point again at the end
            points, counts, radius = _close(points, counts, radius)
        parts.append((points, counts))
        radii.append(radius)
        for key, values in uniform.items():
            curve_parts.setdefault(key, []).append((len(names), values))
        names.append(where)
    if not names and not empty_prims:
        raise _bad(path, "it has no BasisCurves prim, so no strands")
    if not parts:
        return HairArrays(np.empty((0, 3), np.float32), np.empty(0, np.int64), None, {}, {},
                          {"prims": empty_prims})
    points = np.concatenate([p for p, _ in parts]).astype(np.float32)
    counts = np.concatenate([c for _, c in parts])
    radius = None
    if any(r is not None for r in radii):
        fill = float(np.median(np.concatenate([r for r in radii if r is not None])))
        radius = np.concatenate([r if r is not None else np.full(int(c.sum()), fill)
                                 for r, (_, c) in zip(radii, parts)])
    curve_data = {}
    for key, pieces in curve_parts.items():
        if len(pieces) == len(parts) and len({v.dtype.kind for _, v in pieces}) == 1:
            curve_data[key] = np.concatenate([v for _, v in pieces])
    curve_data.pop("strand_id", None)
    return HairArrays(points, counts, radius, {}, curve_data, {"prims": names})


def _close(points, counts, radius):
    offsets = np.zeros(len(counts) + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    rows = np.insert(np.arange(len(points)), offsets[1:], offsets[:-1])
    return points[rows], counts + 1, (None if radius is None else radius[rows])


def _widths_per_vertex(radius, interpolation, counts, kind, basis, wrap, path, where):
    """USD widths as one radius per control vertex (``vertex`` interpolation's layout)."""
    from pxr import UsdGeom

    n_points = int(counts.sum())
    tokens = UsdGeom.Tokens
    if interpolation == tokens.constant or len(radius) == 1:
        return np.full(n_points, radius[0])
    if interpolation == tokens.uniform:
        if len(radius) != len(counts):
            raise _bad(path, f"{where}: {len(radius)} uniform widths for {len(counts)} curves")
        return np.repeat(radius, counts)
    if interpolation == tokens.vertex:
        if len(radius) != n_points:
            raise _bad(path, f"{where}: {len(radius)} vertex widths for {n_points} vertices")
        return radius
    # varying / faceVarying: one per segment end; spread linearly over each curve's vertices
    if kind == "linear":
        expected = counts
    else:
        n_segments, _ = _segment_layout(counts, basis, wrap)
        expected = n_segments + (wrap != "periodic")
    if len(radius) != int(expected.sum()):
        raise _bad(path, f"{where}: {len(radius)} varying widths, the curves need "
                         f"{int(expected.sum())}")
    if kind == "linear":
        return radius
    return _Varying(radius, n_segments, wrap == "periodic")


class _Varying:
    """Cubic curves' ``varying`` widths: one per segment boundary, linear within a segment."""

    def __init__(self, values, n_segments, periodic):
        self.values, self.n_segments, self.periodic = values, n_segments, periodic

    def at_samples(self, m: int) -> np.ndarray:
        """The values at :func:`evaluate_cubic`'s ``m * n_segments + 1`` samples per curve."""
        n_seg = self.n_segments
        per_curve = n_seg + (0 if self.periodic else 1)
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
        if self.periodic:
            following %= n_seg[curve]
        low = self.values[starts[:-1][curve] + segment]
        high = self.values[starts[:-1][curve] + following]
        return (1 - t) * low + t * high


def _first_line(error) -> str:
    text = str(error).strip().splitlines()
    lines = [line.strip() for line in text if line.strip()]
    for line in lines:
        if "Error" in line or "error" in line or "failed" in line.lower():
            return line[:200]
    return (lines[0] if lines else type(error).__name__)[:200]


# ---------------------------------------------------------------- writing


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


def write_usd(path, points, counts, *, radius, basis: str = "linear", cluster_ids=None,
              curve_data=None, base=None, up_axis: str = "Z", meters_per_unit: float = 0.01,
              comment: str = "") -> Path:
    """Strands as one ``BasisCurves`` prim (and a base ``Mesh``) in a USD stage, atomically.

    Parameters
    ----------
    path : str or Path
        ``.usda`` (text), ``.usdc`` (crate) or ``.usd`` (crate).
    points : (n_points, 3) array_like
        Vertices, one curve after another.
    counts : (n_curves,) array_like of int
    radius : float or (n_points,) array_like
        Written as ``widths = 2 * radius`` (``constant`` or ``vertex``).
    basis : {"linear", "bezier"}, default: "linear"
        ``linear`` polylines, or ``cubic`` ``bezier`` curves (``points`` are
        then Bezier vertices, ``3 * n_segments + 1`` per curve).
    cluster_ids : (n_curves,) array_like of int, optional
        The ``cluster_id`` primvar; ``strand_id`` is always written.
    curve_data : dict, optional
        More ``uniform`` primvars (numbers, one per curve).
    base : pyvista.PolyData, optional
        Written as the ``/Groom/Base`` ``Mesh`` prim (triangulated).
    up_axis : {"Y", "Z"}, default: "Z"
    meters_per_unit : float, default: 0.01

    Returns
    -------
    Path
    """
    try:
        _pxr()
    except HairFormatError:
        raise HairFormatError(f"cannot write {str(path)!r}: {USD_HINT}") from None
    from pxr import Sdf, Usd, UsdGeom, Vt

    from .atomic import atomic_path, check_output_path

    path = check_output_path(path, suffixes=set(USD_SUFFIXES))
    points = np.ascontiguousarray(points, dtype=np.float32)
    counts = np.asarray(counts, dtype=np.int32)
    with atomic_path(path) as tmp:
        layer = Sdf.Layer.CreateNew(str(tmp), args={"format": "usda" if path.suffix.lower() ==
                                                    ".usda" else "usdc"})
        stage = Usd.Stage.Open(layer)
        UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z if up_axis == "Z" else UsdGeom.Tokens.y)
        UsdGeom.SetStageMetersPerUnit(stage, meters_per_unit)
        root = UsdGeom.Xform.Define(stage, "/Groom")
        stage.SetDefaultPrim(root.GetPrim())
        if comment:
            layer.comment = comment
        curves = UsdGeom.BasisCurves.Define(stage, "/Groom/Hair")
        curves.CreateTypeAttr(UsdGeom.Tokens.linear if basis == "linear" else UsdGeom.Tokens.cubic)
        if basis != "linear":
            curves.CreateBasisAttr(UsdGeom.Tokens.bezier)
        curves.CreateWrapAttr(UsdGeom.Tokens.nonperiodic)
        curves.CreateCurveVertexCountsAttr(Vt.IntArray.FromNumpy(counts))
        curves.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(points))
        radius = np.asarray(radius, dtype=np.float32)
        widths = curves.CreateWidthsAttr(Vt.FloatArray.FromNumpy(
            np.ascontiguousarray(2 * radius.reshape(-1))))
        curves.SetWidthsInterpolation(UsdGeom.Tokens.constant if radius.ndim == 0
                                      else UsdGeom.Tokens.vertex)
        del widths
        if len(points):
            low, high = points.min(axis=0), points.max(axis=0)
            pad = float(radius.max()) if radius.size else 0.0
            curves.CreateExtentAttr(Vt.Vec3fArray.FromNumpy(
                np.stack([low - pad, high + pad]).astype(np.float32)))
        primvars = UsdGeom.PrimvarsAPI(curves.GetPrim())
        ids = {"strand_id": np.arange(len(counts), dtype=np.int32)}
        if cluster_ids is not None:
            ids["cluster_id"] = np.asarray(cluster_ids, dtype=np.int32)
        for key, values in (curve_data or {}).items():
            values = np.asarray(values)
            if key not in ids and values.ndim == 1 and values.dtype.kind in "iuf":
                ids[key] = values
        for key, values in ids.items():
            if values.dtype.kind in "iu":
                primvar = primvars.CreatePrimvar(key, Sdf.ValueTypeNames.IntArray,
                                                 UsdGeom.Tokens.uniform)
                primvar.Set(Vt.IntArray.FromNumpy(values.astype(np.int32)))
            else:
                primvar = primvars.CreatePrimvar(key, Sdf.ValueTypeNames.FloatArray,
                                                 UsdGeom.Tokens.uniform)
                primvar.Set(Vt.FloatArray.FromNumpy(values.astype(np.float32)))
        if base is not None:
            _write_base(stage, base)
        layer.Save()
    return path


def _write_base(stage, mesh):
    from pxr import UsdGeom, Vt

    from vtk.util.numpy_support import vtk_to_numpy

    triangles = mesh.triangulate() if mesh.n_cells else mesh
    faces = vtk_to_numpy(triangles.GetPolys().GetConnectivityArray()).astype(np.int32)
    prim = UsdGeom.Mesh.Define(stage, "/Groom/Base")
    points = np.ascontiguousarray(triangles.points, dtype=np.float32)
    prim.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(points))
    prim.CreateFaceVertexCountsAttr(Vt.IntArray.FromNumpy(np.full(len(faces) // 3, 3, np.int32)))
    prim.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy(np.ascontiguousarray(faces)))
    prim.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)
    if len(points):
        prim.CreateExtentAttr(Vt.Vec3fArray.FromNumpy(
            np.stack([points.min(axis=0), points.max(axis=0)]).astype(np.float32)))
    normals = triangles.point_data.get("Normals")
    if normals is not None:
        prim.CreateNormalsAttr(Vt.Vec3fArray.FromNumpy(np.ascontiguousarray(normals, np.float32)))
        prim.SetNormalsInterpolation(UsdGeom.Tokens.vertex)


def write_groom_usd(groom, path) -> Path:
    """A groom as USD: its NURBS centrelines as exact cubic Bezier ``BasisCurves``, the base a ``Mesh``."""
    from .. import __version__

    strands = groom.strands
    control = np.asarray(groom.control_points, dtype=np.float64)
    counts = strands.counts
    bezier, bezier_counts = quadratic_to_cubic_bezier(control, counts)
    radius = np.asarray(groom.radius, dtype=np.float64)
    bezier_radius, _ = quadratic_to_cubic_bezier(radius, counts)
    constant = radius.size and np.all(radius == radius[0])
    return write_usd(path, bezier, bezier_counts, basis="bezier", up_axis="Y",
                     radius=float(radius[0]) if constant else bezier_radius,
                     cluster_ids=groom.cluster_ids, base=groom.base,
                     comment=f"hairvtk {__version__}: {groom.describe()}")


def check_compliance(path) -> list[str]:
    """Errors of usd-core's validators (``usdchecker``'s rules) on a stage; empty when it passes.

    Runs every registered validator that applies to a plain layer (the
    ``usdz`` package rules are left out: the stage is not a package).
    """
    _pxr()
    from pxr import Usd, UsdValidation

    registry = UsdValidation.ValidationRegistry()
    validators = [v for v in registry.GetOrLoadAllValidators()
                  if "usdz" not in v.GetMetadata().name.lower()
                  and "Package" not in v.GetMetadata().name]
    context = UsdValidation.ValidationContext(validators)
    stage = Usd.Stage.Open(str(path))
    errors = context.Validate(stage)
    return [f"{e.GetName()}: {e.GetMessage()}" for e in errors
            if e.GetType() in (UsdValidation.ValidationErrorType.Error,
                               UsdValidation.ValidationErrorType.Warn)]
