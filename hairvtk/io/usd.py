"""USD hair: ``BasisCurves`` read through usd-core (``pxr``).

Writing is :mod:`hairvtk.io.usd_write`.

Reading takes every ``BasisCurves`` prim of the stage (in world space),
its ``curveVertexCounts``, ``points`` and ``widths`` (halved: USD widths are
diameters), and evaluates cubic curves (``bspline``, ``catmullRom``,
``bezier``; ``nonperiodic``, ``periodic`` and ``pinned`` wrap) to points with
numpy, ``samples_per_segment`` per segment, before the tubes are built.

The strands' own look is read from the ``displayColor`` and ``displayOpacity``
primvars (``constant``, ``uniform``, ``vertex`` or ``varying``, indexed or
not, evaluated along cubic curves as the widths are) into the point
attributes ``color`` and ``opacity``; prims without them get
:data:`~hairvtk.io.hair.HAIR_DEFAULT_COLOR` and opacity 1 when others have them.

:func:`check_compliance` runs usd-core's validators on a stage. Reading back a groom
stage skips its guides (``purpose = "guide"``) and gives the pipeline's primvars hairvtk's
names (``root_uv``, ``cluster_id``, ``guide``, ``closest_guides``:
:func:`hairvtk.io.pipeline.pipeline_names`).
"""

from __future__ import annotations

import re

import numpy as np

from ..groom.curves import COLOR, OPACITY
from ..nurbs.cubic import BASIS_MATRICES, evaluate_cubic, segment_layout, varying_at_samples
from .errors import HairFormatError
from .hair import HAIR_DEFAULT_COLOR

#: What to install for USD files.
USD_HINT = "USD files need usd-core: pip install hairvtk[usd] (or pip install usd-core)"
USD_SUFFIXES = (".usd", ".usda", ".usdc")


def require_pxr():
    """The ``pxr`` package (usd-core), or a one-line error saying what to install.

    Returns
    -------
    module
        ``pxr``, with ``Gf``, ``Sdf``, ``Usd``, ``UsdGeom`` and ``Vt`` imported.

    Raises
    ------
    HairFormatError
        When usd-core is not installed (the message is :data:`USD_HINT`).
    """
    try:
        from pxr import Gf, Sdf, Usd, UsdGeom, Vt  # noqa: F401
    except ImportError:
        raise HairFormatError(USD_HINT) from None
    import pxr

    return pxr


def _bad(path, what):
    return HairFormatError(f"{str(path)!r} is not a valid hair USD file: {what}")


def read_usd_curves(path, *, max_memory=None, samples_per_segment: int = 4,
                    isolate: bool = True, span=None):
    """Every ``BasisCurves`` prim of a USD stage as :class:`~hairvtk.io.arrays.HairArrays`.

    Points are taken to world space (each prim's local-to-world transform at
    the default time); the radius is half the ``widths``; cubic curves are
    evaluated to ``samples_per_segment`` points per segment. Per-curve
    (``uniform``) primvars are kept as curve attributes.

    The stage is read in a child process (``isolate=True``,
    :func:`hairvtk.io.sandbox.read_isolated`): usd-core's crate reader can crash
    or exhaust memory on a damaged ``.usdc`` file (seen here: SIGSEGV and
    terabyte ``madvise`` calls on flipped bytes), and that must not take the
    caller with it. Any failure comes back as one :class:`HairFormatError` line.

    Parameters
    ----------
    path : str or Path
        A USD stage (``.usd``, ``.usda``, ``.usdc``).
    max_memory : float, optional
        Bytes the arrays read may take (:func:`hairvtk.io.arrays.read_limit`:
        by default half the available memory).
    samples_per_segment : int, default: 4
        Points per segment of a cubic curve.
    isolate : bool, default: True
        Read in a child process (``False``: in this one).
    span : (int, int), optional
        Only the curves ``start .. stop - 1`` (counted over every prim, in
        order): every prim's ``curveVertexCounts`` are read, then only the
        prims that hold those curves (a chunked file's ``Strands``,
        ``Strands_1``, ...), cut to them. The same arrays, bit for bit, as
        the whole stage's :meth:`~hairvtk.io.arrays.HairArrays.span`. A stage
        whose prims differ in having ``widths`` (the others get the median
        radius of all) is read whole and cut.

    Returns
    -------
    HairArrays
        The curves' points, counts and radius, their curve attributes and the
        stage's metadata.
    """
    from .arrays import read_limit
    from .sandbox import read_isolated

    try:
        require_pxr()
    except HairFormatError:
        raise HairFormatError(f"cannot read {str(path)!r}: {USD_HINT}") from None
    limit = read_limit(max_memory)
    lo, hi = (-1, -1) if span is None else span
    if not isolate:
        return _read_guarded(path, limit, samples_per_segment, lo, hi)
    return read_isolated("hairvtk.io.usd", "_read_guarded", path, limit, samples_per_segment,
                         lo, hi, library="usd-core")


def read_usd_counts(path, *, max_memory=None, samples_per_segment: int = 4,
                    isolate: bool = True) -> np.ndarray:
    """Points per curve of :func:`read_usd_curves`, from the prims' ``curveVertexCounts`` alone.

    Parameters
    ----------
    path : str or Path
        A USD stage.
    max_memory : float, optional
        Bytes the read may take (default: half the available memory).
    samples_per_segment : int, default: 4
        Points per segment of a cubic curve (its count is its evaluation's).
    isolate : bool, default: True
        Read in a child process.

    Returns
    -------
    (n_curves,) int64 ndarray
        Every prim's curves' point counts, in :func:`read_usd_curves`' order.
    """
    from .arrays import read_limit
    from .sandbox import read_isolated

    try:
        require_pxr()
    except HairFormatError:
        raise HairFormatError(f"cannot read {str(path)!r}: {USD_HINT}") from None
    limit = read_limit(max_memory)
    if not isolate:
        return _read_guarded(path, limit, samples_per_segment, -2, -2).counts
    return read_isolated("hairvtk.io.usd", "_read_guarded", path, limit, samples_per_segment,
                         -2, -2, library="usd-core").counts


def _read_guarded(path, limit, samples_per_segment, lo=-1, hi=-1):
    """:func:`_read_usd_curves` with usd-core's errors turned into :class:`HairFormatError`.

    ``lo, hi``: the span (``-1, -1``: every curve; ``-2, -2``: the counts alone, as the
    arrays' ``counts`` with no points).
    """
    from ..groom.errors import MemoryLimitError

    span = None if lo == -1 else "counts" if lo == -2 else (lo, hi)
    try:
        return _read_usd_curves(path, max_memory=limit, samples_per_segment=samples_per_segment,
                                span=span)
    except (HairFormatError, MemoryLimitError):
        raise
    except Exception as error:  # noqa: BLE001 - usd-core's errors on damaged files vary
        if isinstance(error, ValueError) and str(error).startswith("span must"):
            raise  # a span outside the stage's curves (hairvtk.io.arrays.check_span)
        raise _bad(path, usd_reason(error) if "Error in '" in str(error) else
                   _shorten(f"{type(error).__name__}: {error}")) from None


def _usd_prim_layout(path, curves, where, samples_per_segment):
    """A prim's ``(counts, kind, basis, wrap, counts read)``, checked; None for an empty prim.

    ``counts read``: each curve's points as the reader gives them (a cubic curve's
    evaluation's, a periodic linear curve closed).
    """
    from pxr import Tf

    try:
        counts = np.asarray(curves.GetCurveVertexCountsAttr().Get() or [], dtype=np.int64)
    except Tf.ErrorException as error:
        raise _bad(path, f"{where}: {usd_reason(error)}") from None
    if counts.size == 0:
        return None
    if counts.min() < 0:
        raise _bad(path, f"{where}: negative curveVertexCounts ({int(counts.min())})")
    kind = curves.GetTypeAttr().Get() or "cubic"
    basis = curves.GetBasisAttr().Get() or "bezier"
    wrap = curves.GetWrapAttr().Get() or "nonperiodic"
    if kind not in ("linear", "cubic") or basis not in BASIS_MATRICES or wrap not in (
            "nonperiodic", "periodic", "pinned"):
        raise _bad(path, f"{where}: unknown curve type {_said(kind)}, basis {_said(basis)} "
                         f"or wrap {_said(wrap)}")
    if kind == "linear":
        out = counts + 1 if wrap == "periodic" else counts
    else:
        n_segments, bad = segment_layout(counts, basis, wrap)
        if bad.any():
            index = int(np.argmax(bad))
            raise _bad(path, f"{where}: curve {index} has {int(counts[index])} vertices, which "
                             f"is not a {wrap} cubic {basis} curve")
        out = samples_per_segment * n_segments + 1
    return counts, kind, basis, wrap, out


def _usd_widths(path, curves, where):
    """A prim's widths as float64, checked, or None without any."""
    widths = curves.GetWidthsAttr().Get()
    if widths is None or not len(widths):
        return None
    widths = np.asarray(widths, dtype=np.float64)
    if not np.all(np.isfinite(widths)) or widths.min() <= 0:
        raise _bad(path, f"{where}: widths must be finite and > 0")
    return widths


def _usd_looks(path, curves, where):
    """A prim's ``displayColor`` and ``displayOpacity``: ``{key: (primvar, values)}``, checked."""
    out = {}
    for key, primvar in ((COLOR, curves.GetDisplayColorPrimvar()),
                         (OPACITY, curves.GetDisplayOpacityPrimvar())):
        values = primvar.ComputeFlattened() if primvar and primvar.HasValue() else None
        if values is None or len(values) == 0:
            continue
        values = np.asarray(values, dtype=np.float64)
        if not np.all(np.isfinite(values)):
            raise _bad(path, f"{where}: {primvar.GetPrimvarName()} has NaN or infinite values")
        out[key] = (primvar, values)
    return out


def _usd_uniform(prim, n_curves):
    """A prim's per-curve (``uniform``) primvars other than the look, as numpy arrays."""
    from pxr import UsdGeom

    uniform = {}
    for primvar in UsdGeom.PrimvarsAPI(prim).GetPrimvars():
        if (primvar.GetInterpolation() != UsdGeom.Tokens.uniform
                or primvar.GetPrimvarName() in ("displayColor", "displayOpacity")):
            continue
        values = primvar.Get()
        if values is None:
            continue
        values = np.asarray(values)
        if values.ndim >= 1 and len(values) == n_curves and values.dtype.kind in "fiub":
            uniform[primvar.GetPrimvarName()] = values
    return uniform


def _usd_prim_info(path, prim, curves, where, layout):
    """What the stage's whole read takes from a prim it does not read: its counts and kinds."""
    return {"counts": layout[4], "radius": _usd_widths(path, curves, where) is not None,
            "look": set(_usd_looks(path, curves, where)),
            "uniform": {k: v.dtype.kind for k, v in _usd_uniform(prim, len(layout[0])).items()}}


def _read_usd_prim(path, prim, curves, where, layout, cache, max_memory, samples_per_segment,
                   rows=None):
    """One prim's curves as the reader gives them: ``(points, counts, radius, look, uniform)``.

    ``rows = (a, b)``: only the prim's curves ``a .. b - 1``. Linear curves in place (no
    transform) are cut before their points are converted; others are read whole and cut.
    """
    from pxr import Tf

    from .arrays import check_read_memory

    counts, kind, basis, wrap, _ = layout
    try:
        points = np.asarray(curves.GetPointsAttr().Get() or [])  # usd-core's float32, a view
    except Tf.ErrorException as error:
        raise _bad(path, f"{where}: {usd_reason(error)}") from None
    if points.ndim != 2 or points.shape[1] != 3 or int(counts.sum()) != len(points):
        raise _bad(path, f"{where}: curveVertexCounts add up to {int(counts.sum())} points, "
                         f"points has {len(points)}")
    if not np.all(np.isfinite(points)):
        raise _bad(path, f"{where}: points have NaN or infinite values")
    matrix = np.asarray(cache.GetLocalToWorldTransform(prim), dtype=np.float64)
    moved = not np.allclose(matrix, np.eye(4))
    cut = None  # the vertices and curves kept before the values are made
    if rows is not None and kind == "linear" and not moved:
        offsets = np.zeros(len(counts) + 1, dtype=np.int64)
        np.cumsum(counts, out=offsets[1:])
        cut = (slice(int(offsets[rows[0]]), int(offsets[rows[1]])), slice(*rows))
        rows = None
    factor = 1 if kind == "linear" else samples_per_segment
    n_points = len(points) if cut is None else cut[0].stop - cut[0].start
    check_read_memory(path, 64 * factor * n_points + 64 * len(counts), max_memory=max_memory)
    points = np.asarray(points if cut is None else points[cut[0]], dtype=np.float64)
    widths = _usd_widths(path, curves, where)
    radius = None
    if widths is not None:
        radius = _widths_per_vertex(widths / 2, curves.GetWidthsInterpolation(), counts, kind,
                                    basis, wrap, path, where)
    look = {}
    for key, (primvar, values) in _usd_looks(path, curves, where).items():
        look[key] = _widths_per_vertex(values, primvar.GetInterpolation(), counts, kind, basis,
                                       wrap, path, where, name=primvar.GetPrimvarName())
    if moved:
        points = points @ matrix[:3, :3] + matrix[3, :3]  # row vectors, as USD's
    uniform = _usd_uniform(prim, len(counts))
    if cut is not None:  # linear curves: one value a vertex (or a curve) already
        radius = None if radius is None else radius[cut[0]]
        look = {key: v[cut[0]] for key, v in look.items()}
        uniform = {key: v[cut[1]] for key, v in uniform.items()}
        counts = counts[cut[1]]
    if kind == "cubic":
        # the radius, colour and opacity per vertex evaluated with the points, in one go
        fields = {"radius": radius, **look}
        vertex = {key: v.reshape(len(v), -1) for key, v in fields.items()
                  if v is not None and not isinstance(v, _Varying)}
        try:
            points, new_counts, vertex_out = evaluate_cubic(
                points, counts, basis=basis, wrap=wrap, samples_per_segment=samples_per_segment,
                values=np.hstack(list(vertex.values())) if vertex else None)
        except ValueError as error:
            raise _bad(path, f"{where}: {error}") from None
        column = 0
        for key, v in vertex.items():
            out = vertex_out[:, column:column + v.shape[1]]
            fields[key] = out if fields[key].ndim == 2 else out[:, 0]
            column += v.shape[1]
        for key, v in fields.items():
            if isinstance(v, _Varying):  # a colour's rows one at a time
                fields[key] = (v.at_samples(samples_per_segment) if v.values.ndim == 1 else
                               np.stack([_Varying(v.values[:, i], v.n_segments, v.periodic)
                                         .at_samples(samples_per_segment)
                                         for i in range(v.values.shape[1])], axis=1))
        radius = fields.pop("radius")
        look = fields
        counts = new_counts
    elif wrap == "periodic":  # a closed polyline: the first point again at the end
        look = {key: _close(points, counts, v)[2] for key, v in look.items()}
        points, counts, radius = _close(points, counts, radius)
    if rows is not None:  # read whole: cut to the curves
        offsets = np.zeros(len(counts) + 1, dtype=np.int64)
        np.cumsum(counts, out=offsets[1:])
        vertices = slice(int(offsets[rows[0]]), int(offsets[rows[1]]))
        points, radius = points[vertices], None if radius is None else radius[vertices]
        look = {key: v[vertices] for key, v in look.items()}
        uniform = {key: v[slice(*rows)] for key, v in uniform.items()}
        counts = counts[slice(*rows)]
    return points, counts, radius, look, uniform


def _read_usd_curves(path, *, max_memory=None, samples_per_segment: int = 4, span=None):
    """The reading itself, in this process (see :func:`read_usd_curves`).

    ``span``: None (every curve), ``(start, stop)``, or ``"counts"`` (the counts alone, as
    the arrays' ``counts``, with no points).
    """
    require_pxr()
    from pxr import Tf, Usd, UsdGeom

    from .arrays import HairArrays, join_parts, span_parts

    try:
        stage = Usd.Stage.Open(str(path))
    except Tf.ErrorException as error:
        raise _bad(path, usd_reason(error)) from None
    if stage is None:
        raise _bad(path, "USD could not open it")
    if stage.HasAuthoredMetadata("upAxis") and stage.GetMetadata("upAxis") not in ("Y", "Z"):
        raise _bad(path, f"upAxis must be \"Y\" or \"Z\", got {_said(stage.GetMetadata('upAxis'))}")
    cache = UsdGeom.XformCache(Usd.TimeCode.Default())
    found, empty_prims = [], []
    for prim in stage.Traverse():
        if not prim.IsA(UsdGeom.BasisCurves):
            continue
        if UsdGeom.Imageable(prim).ComputePurpose() == UsdGeom.Tokens.guide:
            continue  # guides (a groom's, again apart): not hair to draw
        curves = UsdGeom.BasisCurves(prim)
        where = str(prim.GetPath())
        if span is None:  # read as it is found, so a damaged prim is named in order
            layout = _usd_prim_layout(path, curves, where, samples_per_segment)
            part = None if layout is None else _read_usd_prim(
                path, prim, curves, where, layout, cache, max_memory, samples_per_segment)
            if part is None:
                empty_prims.append(where)
            else:
                found.append((prim, curves, where, layout, part))
            continue
        layout = _usd_prim_layout(path, curves, where, samples_per_segment)
        if layout is None:
            empty_prims.append(where)
        else:
            found.append((prim, curves, where, layout, None))
    if not found and not empty_prims:
        raise _bad(path, "it has no BasisCurves prim, so no strands")
    if span == "counts":
        counts = [f[3][4] for f in found]
        return HairArrays(np.empty((0, 3), np.float32),
                          np.concatenate(counts) if counts else np.empty(0, np.int64))
    if not found:
        return HairArrays(np.empty((0, 3), np.float32), np.empty(0, np.int64), None, {}, {},
                          {"prims": empty_prims})
    names = [f[2] for f in found]
    first = 0
    if span is None:
        infos = [{"counts": part[1], "radius": part[2] is not None, "look": set(part[3]),
                  "uniform": {k: v.dtype.kind for k, v in part[4].items()}}
                 for *_, part in found]
        parts = [f[4] for f in found]
    else:
        infos = [_usd_prim_info(path, prim, curves, where, layout)
                 for prim, curves, where, layout, _ in found]
        # the prims holding curves start .. stop - 1 (each's curves of the span alone);
        # every prim whole when some lack widths (theirs is the median of all the others')
        start, stop, first, picks = span_parts([len(info["counts"]) for info in infos],
                                               [info["radius"] for info in infos], span)
        parts = [_read_usd_prim(path, *found[i][:4], cache, max_memory, samples_per_segment,
                                rows=rows) for i, rows in picks]
    points, counts, radius = join_parts(parts)
    curve_data = {}
    for key in dict.fromkeys(key for info in infos for key in info["uniform"]):  # in order
        kinds = [info["uniform"].get(key) for info in infos]
        if None not in kinds and len(set(kinds)) == 1:
            curve_data[key] = np.concatenate([part[4][key] for part in parts])
    from .pipeline import pipeline_names

    curve_data = pipeline_names(curve_data)
    point_data = {}
    for key, fill in ((COLOR, HAIR_DEFAULT_COLOR), (OPACITY, 1.0)):
        if any(key in info["look"] for info in infos):  # prims without it: the format's default
            point_data[key] = np.concatenate([
                look[key] if key in look
                else np.broadcast_to(fill, (int(c.sum()),) + np.shape(fill))
                for _, c, _, look, _ in parts]).astype(np.float32)
    metadata = {"prims": names}
    if UsdGeom.StageHasAuthoredMetersPerUnit(stage):  # the unit (simulate's gravity follows it)
        metadata["meters_per_unit"] = float(UsdGeom.GetStageMetersPerUnit(stage))
    if stage.HasAuthoredMetadata("upAxis"):  # and which way is up (gravity points down it)
        metadata["up_axis"] = str(stage.GetMetadata("upAxis"))
    hair = HairArrays(points, counts, radius, point_data, curve_data, metadata)
    return hair if span is None else hair.span(start - first, stop - first)


def _said(value) -> str:
    """A token of the file as quoted text (one USD could not read: said so)."""
    return repr(str(value)) if isinstance(value, str) else "a value USD cannot read"


def _close(points, counts, radius):
    offsets = np.zeros(len(counts) + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    rows = np.insert(np.arange(len(points)), offsets[1:], offsets[:-1])
    return points[rows], counts + 1, (None if radius is None else radius[rows])


def _widths_per_vertex(radius, interpolation, counts, kind, basis, wrap, path, where,
                       name="widths"):
    """USD widths as one radius per control vertex (``vertex`` interpolation's layout).

    Any other primvar ``name`` too (``displayColor``: rows of 3).
    """
    from pxr import UsdGeom

    n_points = int(counts.sum())
    tokens = UsdGeom.Tokens
    if interpolation == tokens.constant or len(radius) == 1:
        return np.repeat(radius[:1], n_points, axis=0)
    if interpolation == tokens.uniform:
        if len(radius) != len(counts):
            raise _bad(path, f"{where}: {len(radius)} uniform {name} for {len(counts)} curves")
        return np.repeat(radius, counts, axis=0)
    if interpolation == tokens.vertex:
        if len(radius) != n_points:
            raise _bad(path, f"{where}: {len(radius)} vertex {name} for {n_points} vertices")
        return radius
    # varying / faceVarying: one per segment end; spread linearly over each curve's vertices
    if kind == "linear":
        expected = counts
    else:
        n_segments, _ = segment_layout(counts, basis, wrap)
        expected = n_segments + (wrap != "periodic")
    if len(radius) != int(expected.sum()):
        raise _bad(path, f"{where}: {len(radius)} varying {name}, the curves need "
                         f"{int(expected.sum())}")
    if kind == "linear":
        return radius
    return _Varying(radius, n_segments, wrap == "periodic")


class _Varying:
    """Cubic curves' ``varying`` widths: one per segment boundary, linear within a segment.

    Parameters
    ----------
    values : (n_values,) ndarray
        One per segment boundary of each curve, curve after curve.
    n_segments : (n_curves,) ndarray of int
        Each curve's segments.
    periodic : bool
        Closed curves (``n_segments`` values each, not ``n_segments + 1``).
    """

    def __init__(self, values, n_segments, periodic):
        self.values, self.n_segments, self.periodic = values, n_segments, periodic

    def at_samples(self, m: int) -> np.ndarray:
        """The values at :func:`evaluate_cubic`'s ``m * n_segments + 1`` samples per curve.

        Parameters
        ----------
        m : int
            Samples per segment.

        Returns
        -------
        (n_samples,) ndarray
            Linear within each segment, curve after curve.
        """
        return varying_at_samples(self.values, self.n_segments, m, periodic=self.periodic)


#: One error of usd-core's: ``Error in 'FUNCTION' at line N in file FILE : 'MESSAGE'``.
_USD_ERROR = re.compile(r"Error in '(?P<function>[^']*)' at line \d+ in file \S+ : "
                        r"'(?P<message>.*?)'\s*(?=\n\s*Error in '|\Z)", re.S)
#: The text parser's position prefix: ``FILE:LINE:COLUMN: ``.
_POSITION = re.compile(r"^\S.*?:(?P<line>\d+):(?P<column>\d+): ")
#: Rules of USD's text grammar (PEGTL) a parse error names, in words.
_RULES = {"eof": "the end of the file", "TupleValueClose": "')' closing a tuple",
          "TupleValueOpen": "'(' opening a tuple", "ListValueClose": "']' closing a list",
          "ListValueOpen": "'[' opening a list", "DictionaryValueClose": "'}' closing a dictionary",
          "PrimName": "a prim name", "Identifier": "a name", "String": "a quoted string",
          "Number": "a number", "AssetRef": "an asset path", "PathRef": "a path",
          "TupleValueItem": "a tuple's values", "ListValueItem": "a list's values",
          "eolf": "the end of the line", "eol": "the end of the line"}
#: Names in a grammar rule that say nothing of what was expected (its combinators, padding).
_RULE_NOISE = {"pad", "seq", "sor", "star", "plus", "opt", "must", "until", "not_one", "one",
               "internal", "ascii", "utf8", "ListOf", "MultilinePadding", "InlinePadding",
               "TokenSeparator", "if_must", "list", "rep", "pegtl"}
#: Longest reason given, in characters (cut at a word, with an ellipsis).
REASON_LENGTH = 160


def usd_reason(error) -> str:
    """usd-core's error as one line of words: where USD says it is, and why.

    usd-core raises its C++ errors (``Tf.ErrorException``) as a list of
    ``Error in 'pxrInternal_...::Function' at line N in file ...`` entries.
    Here the first entry that names a position in the file (else the first)
    becomes ``line L, column C: <reason>``: the C++ function, the source file
    and the library's namespaces are left out, a grammar rule is said in words
    (``TupleValueClose``: "expected ')' closing a tuple"), the quoted text is
    cut to a few words, and the whole is at most :data:`REASON_LENGTH`
    characters, cut at a word.

    Parameters
    ----------
    error : BaseException or str

    Returns
    -------
    str
        One line.

    Examples
    --------
    >>> print(usd_reason(
    ...     "Error in 'pxrInternal_v0_26_11__pxrReserved__::Sdf_TextFileFormatParser::"
    ...     "_RaiseErrorPEGTL' at line 48 in file /opt/USD/textParserHelpers.h : "
    ...     "'/tmp/h.usda:14:35: parse error matching "
    ...     "pxrInternal_v0_26_11__pxrReserved__::Sdf_TextFileFormatParser::"
    ...     "TupleValueClose at '' in </Groom/Hair.points>'"))
    line 14, column 35: expected ')' closing a tuple, at the end of the text, in /Groom/Hair.points
    """
    text = str(error)
    entries = [(m["function"], m["message"].strip()) for m in _USD_ERROR.finditer(text)]
    if not entries:
        lines = [line.strip() for line in text.splitlines() if line.strip()]
        return _shorten(lines[0] if lines else type(error).__name__)
    entries = [e for e in entries if not e[1].startswith("Failed to open layer")] or entries
    function, message = next((e for e in entries if _POSITION.match(e[1])), entries[0])
    where = ""
    position = _POSITION.match(message)
    if position:
        where = f"line {position['line']}, column {position['column']}: "
        message = message[position.end():]
    return _shorten(where + _words(message, function))


def _words(message: str, function: str) -> str:
    """One usd-core message without its C++ names, its grammar rules in words."""
    message = " ".join(message.split())
    message = re.sub(r"pxrInternal_v\w*?__pxrReserved__(_?)::", "", message)
    quoted = []

    def keep(match):  # the texts USD quotes may hold any character: set aside
        quoted.append(match[1])
        return f" at \x00{len(quoted) - 1}\x00"

    message = re.sub(r" at '(.*?)'(?= in <|$)", keep, message)
    rule = re.match(r"parse error matching (?P<rule>.*?)(?P<rest> at \x00.*|$)", message)
    if rule:
        one = re.search(r"one<'\\?(.)'>", rule["rule"])  # a character: a quote's end
        names = [n for n in re.findall(r"[A-Za-z_]\w*", rule["rule"]) if n not in _RULE_NOISE
                 and not n.startswith("_")]
        names = ["eolf" if "eolf" in n else n for n in names]
        name = one and f"'{one[1]}'" or next((_RULES[n] for n in reversed(names) if n in _RULES),
                                            None) or _split_words(names[-1] if names else "text")
        message = f"expected {name}{rule['rest']}"
    message = re.sub(r"^Expected (\S+?)(?= at \x00|$)", r"expected '\1'", message)
    message = re.sub(r" ?\(at sub-part \d+ if there are multiple parts\)", "", message)
    message = message.replace("Error parsing simple value: Failed to parse value",
                              "a value cannot be read")
    message = re.sub(r"Error parsing shaped value: Failed to parse at element (\d+)",
                     r"element \1 of an array cannot be read", message)
    message = re.sub(r"^Corrupt asset @[^@]*@( - )?", "", message)
    message = re.sub(r"^Encountered: ", "", message)
    message = re.sub(r",? while reading @[^@]*@", "", message)
    message = message.replace("std::bad_alloc", "a size in it is too large to hold in memory")
    message = re.sub(r"^<[^>]*> is not a valid usda layer$",
                     "it is not a USD file (a text layer starts with '#usda 1.0')", message)
    message = re.sub(r" in </>$", "", message)
    message = re.sub(r" in <(/[^>]*)>$", r", in \1", message)
    message = re.sub(r"[.!]? at \x00", ", at \x00", message)
    for i, snippet in enumerate(quoted):  # the quoted text back, cut to a few words
        short = " ".join(snippet.split())
        short = repr(short[:24].rsplit(" ", 1)[0] + " ..." if len(short) > 24 else short)
        message = message.replace(f"\x00{i}\x00", short if snippet else "the end of the text")
    message = message.strip().rstrip(".")
    if "Crate" in function and "crate" not in message.lower():
        message = "the crate (binary) file is damaged" + (f": {message}" if message else "")
    return message or "USD could not read it"


def _split_words(name: str) -> str:
    """``TupleValueClose`` as ``tuple value close``."""
    return " ".join(re.findall(r"[A-Z]?[a-z]+|[A-Z]+(?![a-z])|\d+", name)).lower() or name


def _shorten(text: str, limit: int = REASON_LENGTH) -> str:
    """``text`` on one line, at most ``limit`` characters, cut at a word with an ellipsis."""
    text = " ".join(str(text).split())
    if len(text) <= limit:
        return text
    return text[:limit - 4].rsplit(" ", 1)[0] + " ..."


def check_compliance(path) -> list[str]:
    """Errors of usd-core's validators (``usdchecker``'s rules) on a stage; empty when it passes.

    Runs every registered validator that applies to a plain layer (the
    ``usdz`` package rules are left out: the stage is not a package).

    Parameters
    ----------
    path : str or Path
        The stage.

    Returns
    -------
    list of str
        ``"NAME: MESSAGE"``, one for each error or warning.
    """
    require_pxr()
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
