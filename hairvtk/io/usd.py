"""USD hair: ``BasisCurves`` in and out, through usd-core (``pxr``).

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

Writing puts the strands in one ``BasisCurves`` prim. A groom's centreline
is a clamped uniform degree-2 B-spline, which USD's uniform cubic
``bspline`` basis cannot say; it is converted *exactly* instead: Bezier
extraction gives one quadratic Bezier segment per knot span, and degree
elevation makes each a cubic Bezier segment (``type = "cubic"``, ``basis =
"bezier"``, ``3 * n_segments + 1`` vertices per strand). The radius, a
B-spline over the same knots, is converted the same way and written as
``widths`` (twice the radius) with ``vertex`` interpolation, so a USD
renderer sees the groom's own tubes; a colour and opacity (a loaded file's)
are ``displayColor`` and ``displayOpacity``, ``constant``, ``uniform`` or
``vertex`` as they vary, converted along the curve in the same way. Per-strand ``cluster_id`` and
``strand_id`` are ``uniform`` primvars; the base is a ``Mesh`` prim; the
stage's up axis and metres per unit are set.
"""

from __future__ import annotations

import contextlib
import re
from pathlib import Path

import numpy as np

from ..nurbs.cubic import (BASIS_MATRICES, evaluate_cubic, quadratic_to_cubic_bezier,
                           segment_layout, varying_at_samples)
from ..groom.curves import COLOR, OPACITY
from .errors import HairFormatError
from .hair import HAIR_DEFAULT_COLOR

#: What to install for USD files.
USD_HINT = "USD files need usd-core: pip install hairvtk[usd] (or pip install usd-core)"
USD_SUFFIXES = (".usd", ".usda", ".usdc")


def _pxr():
    try:
        from pxr import Gf, Sdf, Usd, UsdGeom, Vt  # noqa: F401
    except ImportError:
        raise HairFormatError(USD_HINT) from None
    import pxr

    return pxr


def _bad(path, what):
    return HairFormatError(f"{str(path)!r} is not a valid hair USD file: {what}")


def read_usd_curves(path, *, max_memory=None, samples_per_segment: int = 4,
                    isolate: bool = True):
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
    """
    from .arrays import read_limit
    from .sandbox import read_isolated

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
    from ..groom.errors import MemoryLimitError

    try:
        return _read_usd_curves(path, max_memory=limit, samples_per_segment=samples_per_segment)
    except (HairFormatError, MemoryLimitError):
        raise
    except Exception as error:  # noqa: BLE001 - usd-core's errors on damaged files vary
        raise _bad(path, usd_reason(error) if "Error in '" in str(error) else
                   _shorten(f"{type(error).__name__}: {error}")) from None


def _read_usd_curves(path, *, max_memory=None, samples_per_segment: int = 4):
    """The reading itself, in this process (see :func:`read_usd_curves`)."""
    _pxr()
    from pxr import Tf, Usd, UsdGeom

    from .arrays import HairArrays, check_read_memory

    try:
        stage = Usd.Stage.Open(str(path))
    except Tf.ErrorException as error:
        raise _bad(path, usd_reason(error)) from None
    if stage is None:
        raise _bad(path, "USD could not open it")
    if stage.HasAuthoredMetadata("upAxis") and stage.GetMetadata("upAxis") not in ("Y", "Z"):
        raise _bad(path, f"upAxis must be \"Y\" or \"Z\", got {_said(stage.GetMetadata('upAxis'))}")
    cache = UsdGeom.XformCache(Usd.TimeCode.Default())
    parts, radii, looks, curve_parts, names, empty_prims = [], [], [], {}, [], []
    for prim in stage.Traverse():
        if not prim.IsA(UsdGeom.BasisCurves):
            continue
        curves = UsdGeom.BasisCurves(prim)
        where = str(prim.GetPath())
        try:
            counts = np.asarray(curves.GetCurveVertexCountsAttr().Get() or [], dtype=np.int64)
            points = np.asarray(curves.GetPointsAttr().Get() or [], dtype=np.float64)
        except Tf.ErrorException as error:
            raise _bad(path, f"{where}: {usd_reason(error)}") from None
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
            raise _bad(path, f"{where}: unknown curve type {_said(kind)}, basis {_said(basis)} "
                             f"or wrap {_said(wrap)}")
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
        look = {}
        for key, primvar in ((COLOR, curves.GetDisplayColorPrimvar()),
                             (OPACITY, curves.GetDisplayOpacityPrimvar())):
            values = primvar.ComputeFlattened() if primvar and primvar.HasValue() else None
            if values is None or len(values) == 0:
                continue
            values = np.asarray(values, dtype=np.float64)
            if not np.all(np.isfinite(values)):
                raise _bad(path, f"{where}: {primvar.GetPrimvarName()} has NaN or infinite values")
            look[key] = _widths_per_vertex(values, primvar.GetInterpolation(), counts, kind, basis,
                                           wrap, path, where, name=primvar.GetPrimvarName())
        matrix = np.asarray(cache.GetLocalToWorldTransform(prim), dtype=np.float64)
        if not np.allclose(matrix, np.eye(4)):
            points = points @ matrix[:3, :3] + matrix[3, :3]  # row vectors, as USD's
        uniform = {}
        for primvar in UsdGeom.PrimvarsAPI(prim).GetPrimvars():
            if (primvar.GetInterpolation() != UsdGeom.Tokens.uniform
                    or primvar.GetPrimvarName() in ("displayColor", "displayOpacity")):
                continue
            values = primvar.Get()
            if values is None:
                continue
            values = np.asarray(values)
            if values.ndim >= 1 and len(values) == len(counts) and values.dtype.kind in "fiub":
                uniform[primvar.GetPrimvarName()] = values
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
        parts.append((points, counts))
        radii.append(radius)
        looks.append(look)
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
    point_data = {}
    for key, fill in ((COLOR, HAIR_DEFAULT_COLOR), (OPACITY, 1.0)):
        if any(key in look for look in looks):  # prims without it: the format's default
            point_data[key] = np.concatenate([
                look[key] if key in look else np.broadcast_to(fill, (int(c.sum()),) + np.shape(fill))
                for look, (_, c) in zip(looks, parts)]).astype(np.float32)
    metadata = {"prims": names}
    if UsdGeom.StageHasAuthoredMetersPerUnit(stage):  # the unit (simulate's gravity follows it)
        metadata["meters_per_unit"] = float(UsdGeom.GetStageMetersPerUnit(stage))
    if stage.HasAuthoredMetadata("upAxis"):  # and which way is up (gravity points down it)
        metadata["up_axis"] = str(stage.GetMetadata("upAxis"))
    return HairArrays(points, counts, radius, point_data, curve_data, metadata)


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
    """USD widths as one radius per control vertex (``vertex`` interpolation's layout);
    any other primvar ``name`` too (``displayColor``: rows of 3)."""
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
    """Cubic curves' ``varying`` widths: one per segment boundary, linear within a segment."""

    def __init__(self, values, n_segments, periodic):
        self.values, self.n_segments, self.periodic = values, n_segments, periodic

    def at_samples(self, m: int) -> np.ndarray:
        """The values at :func:`evaluate_cubic`'s ``m * n_segments + 1`` samples per curve."""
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
    >>> usd_reason("Error in 'pxrInternal_v0_26_11__pxrReserved__::Sdf_TextFileFormatParser::"
    ...            "_RaiseErrorPEGTL' at line 48 in file /opt/USD/textParserHelpers.h : '/tmp/h.usda:14:35: "
    ...            "parse error matching pxrInternal_v0_26_11__pxrReserved__::Sdf_TextFileFormatParser::"
    ...            "TupleValueClose at '' in </Groom/Hair.points>'")
    "line 14, column 35: expected ')' closing a tuple, at the end of the text, in /Groom/Hair.points"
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


# ---------------------------------------------------------------- writing


#: The up axis and unit of hairvtk's own hair (the bases, the simulation's gravity: see
#: :data:`hairvtk.groom.dynamics.animation.UP`), when a groom or file does not say.
UP_AXIS = "Y"
#: Frames of an animation set between two saves of the layer: the memory a write holds.
FRAMES_PER_SAVE = 4


def stage_axes(metadata) -> tuple[str, float]:
    """The up axis and metres per unit that hair with ``metadata`` means.

    A USD file's own (``metadata["up_axis"]``, ``["meters_per_unit"]``, as
    :func:`read_usd_curves` reads them), else hairvtk's: :data:`UP_AXIS`
    and a centimetre (:data:`hairvtk.groom.dynamics.animation.METERS_PER_UNIT`).

    Parameters
    ----------
    metadata : dict

    Returns
    -------
    up_axis : {"Y", "Z"}
    meters_per_unit : float
    """
    from ..groom.dynamics.animation import METERS_PER_UNIT

    up = str(metadata.get("up_axis", UP_AXIS)).upper()
    return ("Z" if up == "Z" else "Y"), float(metadata.get("meters_per_unit", METERS_PER_UNIT))


def write_usd(path, points, counts, *, radius, up_axis: str, meters_per_unit: float,
              basis: str = "linear", cluster_ids=None, curve_data=None, base=None,
              comment: str = "", color=None, opacity=None, frames=None, fps=None,
              custom_data=None) -> Path:
    """Strands as one ``BasisCurves`` prim (and a base ``Mesh``) in a USD stage, atomically.

    Parameters
    ----------
    path : str or Path
        ``.usda`` (text), ``.usdc`` (crate) or ``.usd`` (crate).
    points : (n_points, 3) array_like
        Vertices, one curve after another (an animation's frame 0).
    counts : (n_curves,) array_like of int
    radius : float or (n_points,) array_like
        Written as ``widths = 2 * radius`` (``constant`` or ``vertex``).
    up_axis : {"Y", "Z"}
        The stage's ``upAxis``: the axis the points mean as up (every writer
        says which; :func:`stage_axes` gives a groom's or a file's).
    meters_per_unit : float
        The stage's ``metersPerUnit``.
    basis : {"linear", "bezier", "bspline"}, default: "linear"
        ``linear`` polylines, or ``cubic`` curves: ``bezier`` (``points`` are
        Bezier vertices, ``3 * n_segments + 1`` per curve) or ``bspline``
        (uniform, nonperiodic: ``n_segments + 3`` per curve).
    cluster_ids : (n_curves,) array_like of int, optional
        The ``cluster_id`` primvar; ``strand_id`` is always written.
    curve_data : dict, optional
        More ``uniform`` primvars (numbers, one per curve).
    base : pyvista.PolyData, optional
        Written as the ``/Groom/Base`` ``Mesh`` prim (triangulated).
    color : (3,) or (n_points, 3) array_like, optional
        RGB in [0, 1]: the ``displayColor`` primvar, ``constant`` when one
        colour, ``uniform`` when each curve has one, else ``vertex``.
    opacity : float or (n_points,) array_like, optional
        The ``displayOpacity`` primvar, the same way.
    frames : iterable of ((n_points, 3) array_like, radius or None), optional
        An animation, one frame at a time: its points, and its radius
        (``None``: ``radius``), at time codes ``0, 1, ...``. Only what changes
        is time-sampled: ``points`` (and the extent) on every frame, the
        ``widths`` only once a frame's radius differs from ``radius``. The
        layer is saved every :data:`FRAMES_PER_SAVE` frames, so the write
        holds a few frames, not all (a ``.usda`` is written through a crate
        file beside it and exported).
    fps : float, optional
        With ``frames``: the stage's time codes (and frames) per second.
    custom_data : dict, optional
        The layer's ``customLayerData``, read after the last frame (a frames
        generator may fill it in).

    Returns
    -------
    Path
    """
    try:
        _pxr()
    except HairFormatError:
        raise HairFormatError(f"cannot write {str(path)!r}: {USD_HINT}") from None
    from pxr import Sdf, Usd, UsdGeom

    from .atomic import atomic_path, check_output_path, scratch_path

    if up_axis not in ("Y", "Z"):
        raise ValueError(f"up_axis must be 'Y' or 'Z', got {up_axis!r}")
    path = check_output_path(path, suffixes=set(USD_SUFFIXES))
    text = path.suffix.lower() == ".usda"
    # an animation is written to a crate file, saved as it grows, and a text file made from it
    crate_file = (scratch_path(path, ".usdc") if text and frames is not None
                  else contextlib.nullcontext(None))
    with atomic_path(path) as tmp, crate_file as crate:
        crate = crate or tmp
        layer = Sdf.Layer.CreateNew(str(crate), args={"format": "usda" if crate.suffix.lower()
                                                      == ".usda" else "usdc"})
        stage = Usd.Stage.Open(layer)
        UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z if up_axis == "Z" else UsdGeom.Tokens.y)
        UsdGeom.SetStageMetersPerUnit(stage, float(meters_per_unit))
        root = UsdGeom.Xform.Define(stage, "/Groom")
        stage.SetDefaultPrim(root.GetPrim())
        if comment:
            layer.comment = comment
        curves = define_hair(stage, "/Groom/Hair", points, counts, radius=radius, basis=basis,
                             cluster_ids=cluster_ids, curve_data=curve_data, color=color,
                             opacity=opacity)
        if base is not None:
            _write_base(stage, base)
        if frames is not None:
            _write_frames(stage, layer, curves, frames, fps, radius)
        if custom_data:
            layer.customLayerData = dict(custom_data)
        layer.Save()
        if crate != tmp:
            layer.Export(str(tmp))
    return path


def define_hair(stage, where: str, points, counts, *, radius, basis: str = "linear",
                cluster_ids=None, curve_data=None, color=None, opacity=None):
    """Define the ``BasisCurves`` prim ``where`` of ``stage``: the one place a hair prim is made.

    Its curves (type, basis, wrap, ``curveVertexCounts``), ``points``,
    ``widths``, ``extent``, the ``uniform`` primvars ``strand_id``,
    ``cluster_id`` and ``curve_data``, and ``displayColor`` /
    ``displayOpacity``. Parameters as :func:`write_usd`'s.

    Returns
    -------
    pxr.UsdGeom.BasisCurves
    """
    from pxr import Sdf, UsdGeom, Vt

    if basis not in ("linear", "bezier", "bspline"):
        raise ValueError(f"basis must be 'linear', 'bezier' or 'bspline', got {basis!r}")
    points = np.ascontiguousarray(points, dtype=np.float32)
    counts = np.asarray(counts, dtype=np.int32)
    curves = UsdGeom.BasisCurves.Define(stage, where)
    curves.CreateTypeAttr(UsdGeom.Tokens.linear if basis == "linear" else UsdGeom.Tokens.cubic)
    if basis != "linear":
        curves.CreateBasisAttr(getattr(UsdGeom.Tokens, basis))
    curves.CreateWrapAttr(UsdGeom.Tokens.nonperiodic)
    curves.CreateCurveVertexCountsAttr(Vt.IntArray.FromNumpy(counts))
    curves.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(points))
    radius = np.asarray(radius, dtype=np.float32)
    curves.CreateWidthsAttr(_widths(radius))
    curves.SetWidthsInterpolation(UsdGeom.Tokens.constant if radius.ndim == 0
                                  else UsdGeom.Tokens.vertex)
    if len(points):
        curves.CreateExtentAttr(_extent(points, radius))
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
    for values, create, width in ((color, curves.CreateDisplayColorPrimvar, 3),
                                  (opacity, curves.CreateDisplayOpacityPrimvar, 1)):
        if values is not None:
            interpolation, values = _look_interpolation(values, counts, width)
            create(interpolation).Set(Vt.Vec3fArray.FromNumpy(values) if width == 3
                                      else Vt.FloatArray.FromNumpy(values))
    return curves


def _widths(radius):
    from pxr import Vt

    return Vt.FloatArray.FromNumpy(np.ascontiguousarray(2 * np.asarray(radius, np.float32)
                                                        .reshape(-1)))


def _extent(points, radius):
    """The curves' box: the control points' (which hold every basis's curve), padded by the
    largest radius."""
    from pxr import Vt

    pad = float(np.max(radius)) if np.size(radius) else 0.0
    return Vt.Vec3fArray.FromNumpy(np.stack([points.min(axis=0) - pad,
                                             points.max(axis=0) + pad]).astype(np.float32))


def _write_frames(stage, layer, curves, frames, fps, radius):
    """Time samples of ``points`` and the extent, one per frame, and of ``widths`` once they
    change; the layer saved every :data:`FRAMES_PER_SAVE` frames that differ from the one
    before (a crate layer then holds the frames written in its file, not in memory; a frame
    like the one before is the same value again, which a crate file keeps once)."""
    from pxr import Usd, Vt

    if fps is None:
        raise ValueError("fps: an animation's frames need their frames per second")
    stage.SetStartTimeCode(0)
    stage.SetTimeCodesPerSecond(float(fps))
    stage.SetFramesPerSecond(float(fps))
    points_attr, widths_attr, extent_attr = (curves.GetPointsAttr(), curves.GetWidthsAttr(),
                                             curves.GetExtentAttr())
    crate = layer.GetFileFormat().formatId == "usdc"
    rest = np.asarray(radius, dtype=np.float32)
    last = {}  # name -> (numpy value, its USD value) of the frame before
    sampled = False  # widths time-sampled (from the first frame whose radius differs)
    changed = n_frames = 0

    def value(name, array, make):
        """The USD value of ``array``: the frame before's when equal (one value in a crate)."""
        nonlocal changed
        if name in last and np.array_equal(last[name][0], array):
            return last[name][1]
        changed += name == "points"
        last[name] = (array, make(array))
        return last[name][1]

    for i, (frame, frame_radius) in enumerate(frames):  # over the frames: one sample each
        time = Usd.TimeCode(i)
        frame = np.ascontiguousarray(frame, dtype=np.float32)
        here = rest if frame_radius is None else np.asarray(frame_radius, dtype=np.float32)
        if not sampled and not np.array_equal(here, rest):
            for j in range(i):  # the frames before: the radius they had
                widths_attr.Set(value("widths", rest, _widths), Usd.TimeCode(j))
            sampled = True
        if sampled:
            widths_attr.Set(value("widths", here, _widths), time)
        points_attr.Set(value("points", frame, Vt.Vec3fArray.FromNumpy), time)
        if extent_attr:
            extent_attr.Set(_extent(frame, here), time)
        n_frames = i + 1
        if crate and changed >= FRAMES_PER_SAVE:
            layer.Save()
            changed = 0
    stage.SetEndTimeCode(max(n_frames - 1, 0))


def _look_interpolation(values, counts, width):
    """A colour (``width`` 3) or opacity (1) as a USD interpolation and its values, float32:
    ``constant`` (one value), ``uniform`` (one per curve) or ``vertex``."""
    from pxr import UsdGeom

    values = np.asarray(values, dtype=np.float32)
    one = (width,) if width == 3 else ()
    if values.shape == one or (len(values) and np.all(values == values[0])):
        return UsdGeom.Tokens.constant, np.ascontiguousarray(values.reshape((-1,) + one)[:1])
    offsets = np.zeros(len(counts) + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    first = values[offsets[:-1]]
    if np.array_equal(np.repeat(first, counts, axis=0), values):
        return UsdGeom.Tokens.uniform, np.ascontiguousarray(first)
    return UsdGeom.Tokens.vertex, np.ascontiguousarray(values)


def _write_base(stage, mesh):
    from pxr import UsdGeom, Vt

    from ..mesh._vtk import vtk_to_numpy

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
    from .._version import __version__

    strands = groom.strands
    control = np.asarray(groom.control_points, dtype=np.float64)
    counts = strands.counts
    bezier, bezier_counts = quadratic_to_cubic_bezier(control, counts)
    radius = np.asarray(groom.radius, dtype=np.float64)
    bezier_radius, _ = quadratic_to_cubic_bezier(radius, counts)
    constant = radius.size and np.all(radius == radius[0])
    look = {}  # a loaded groom's own colour and opacity: B-splines too, converted the same way
    for key, values in (("color", groom.color), ("opacity", groom.opacity)):
        if values is not None:
            values = np.asarray(values, dtype=np.float64)
            look[key] = (values[0] if np.all(values == values[0])
                         else np.clip(quadratic_to_cubic_bezier(values, counts)[0], 0.0, 1.0))
    up_axis, meters_per_unit = stage_axes(groom.metadata)
    return write_usd(path, bezier, bezier_counts, basis="bezier", up_axis=up_axis,
                     meters_per_unit=meters_per_unit,
                     radius=float(radius[0]) if constant else bezier_radius,
                     cluster_ids=groom.cluster_ids, base=groom.base,
                     comment=f"hairvtk {__version__}: {groom.describe()}", **look)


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
