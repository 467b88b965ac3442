"""Alembic hair read: every ``Curves`` object of an archive, whole or a span of its curves.

Writing, and the layout read, are :mod:`hairvtk.io.alembic`. Reading takes every ``Curves``
object (in world space, its ``Xform`` parents' matrices applied), linear or cubic (``bezier``,
``bspline``, ``catmullrom`` bases, evaluated as USD's are), its ``widths`` (halved: the
radius), and the arbGeomParams under hairvtk's names; a span of the curves reads every
object's counts and kinds, then only the objects that hold the span. The archive is read in a
child process: Alembic's Ogawa reader can crash on a damaged file.
"""

from __future__ import annotations

import numpy as np

from .alembic import ALEMBIC_HINT, METERS_PER_UNIT, _alembic, _bad
from .errors import HairFormatError


def read_abc_curves(path, *, max_memory=None, samples_per_segment: int = 4,
                    isolate: bool = True, span=None):
    """Every ``Curves`` object of an Alembic archive as :class:`~hairvtk.io.load.HairArrays`.

    Read in a child process (``isolate=True``, :func:`hairvtk.io.sandbox.read_isolated`):
    a crash of Alembic's reader on a damaged file becomes one
    :class:`HairFormatError` line.

    Parameters
    ----------
    path : str or Path
        An ``.abc`` file (Ogawa).
    max_memory : float, optional
        Bytes the read may allocate (default: half the available memory).
    samples_per_segment : int, default: 4
        Points per segment of cubic curves (linear curves are read as they are).
    isolate : bool, default: True
        Read in a child process.
    span : (int, int), optional
        Only the curves ``start .. stop - 1`` (counted over every object, in
        order): each object's counts, curve type and per-curve parameters are
        read one object at a time, then only the objects that hold those
        curves (a chunked file's ``hair``, ``hair_1``, ...) are read whole and
        cut to them. The same arrays, bit for bit, as the whole archive's
        :meth:`~hairvtk.io.arrays.HairArrays.span`. An archive whose objects
        differ in having widths is read whole and cut.

    Returns
    -------
    HairArrays
        Points in world space (Y up, centimetres: ``metadata["up_axis"]``,
        ``["meters_per_unit"]``), the radius (half the widths), the
        ``groom_*`` parameters as curve data (``cluster_id``, ``root_uv``,
        ``guide``, ``groom_id``, others by name) and ``groom_color`` as the
        colour; the groom schema's version and tool in the metadata.

    Raises
    ------
    HairFormatError
        One line naming the file and the fault.
    """
    from .arrays import read_limit
    from .sandbox import read_isolated

    try:
        _alembic()
    except HairFormatError:
        raise HairFormatError(f"cannot read {str(path)!r}: {ALEMBIC_HINT}") from None
    limit = read_limit(max_memory)
    lo, hi = (-1, -1) if span is None else span
    if not isolate:
        return _read_guarded(path, limit, samples_per_segment, lo, hi)
    return read_isolated("hairvtk.io.alembic_read", "_read_guarded", path, limit,
                         samples_per_segment, lo, hi, library="Alembic")


def read_abc_counts(path, *, max_memory=None, samples_per_segment: int = 4,
                    isolate: bool = True) -> np.ndarray:
    """Points per curve of :func:`read_abc_curves`, one object at a time, no curve evaluated.

    Parameters
    ----------
    path : str or Path
        An ``.abc`` file (Ogawa).
    max_memory : float, optional
        Bytes the read may allocate (default: half the available memory).
    samples_per_segment : int, default: 4
        Points per segment of cubic curves (their count is their evaluation's).
    isolate : bool, default: True
        Read in a child process.

    Returns
    -------
    (n_curves,) int64 ndarray
        The curves' point counts, in :func:`read_abc_curves`' order (guides left out as it
        leaves them out).
    """
    from .arrays import read_limit
    from .sandbox import read_isolated

    try:
        _alembic()
    except HairFormatError:
        raise HairFormatError(f"cannot read {str(path)!r}: {ALEMBIC_HINT}") from None
    limit = read_limit(max_memory)
    if not isolate:
        return _read_guarded(path, limit, samples_per_segment, -2, -2).counts
    return read_isolated("hairvtk.io.alembic_read", "_read_guarded", path, limit,
                         samples_per_segment, -2, -2, library="Alembic").counts


def _read_guarded(path, limit, samples_per_segment, lo=-1, hi=-1):
    """:func:`_read_abc` with Alembic's errors as one :class:`HairFormatError` line.

    ``lo, hi``: the span (``-1, -1``: every curve; ``-2, -2``: the counts alone).
    """
    from ..groom.errors import MemoryLimitError

    span = None if lo == -1 else "counts" if lo == -2 else (lo, hi)
    try:
        return _read_abc(path, limit, samples_per_segment, span)
    except (HairFormatError, MemoryLimitError):
        raise
    except Exception as error:  # noqa: BLE001 - Alembic's errors on damaged files vary
        if isinstance(error, ValueError) and str(error).startswith("span must"):
            raise  # a span outside the archive's curves (hairvtk.io.arrays.check_span)
        raise _bad(path, alembic_reason(error)) from None


def alembic_reason(error) -> str:
    """Alembic's error as a few words: the innermost of its ``ERROR: EXCEPTION:`` chain.

    Parameters
    ----------
    error : Exception
        What Alembic raised.

    Returns
    -------
    str

    Examples
    --------
    >>> alembic_reason(RuntimeError("IObject::getChild() ERROR: EXCEPTION: Ogawa IStreams::read "
    ...                             "failed."))
    'the archive is damaged or truncated (Ogawa IStreams::read failed)'
    """
    text = " ".join(str(error).split()) or type(error).__name__
    if "Unknown core type" in text:  # an Ogawa header, and no archive Alembic can open
        return "the archive is damaged or truncated (Alembic cannot open it)"
    inner = text.split("EXCEPTION:")[-1].strip().rstrip(".")
    return f"the archive is damaged or truncated ({inner[:160]})"


_BASES = {"kBezierBasis": "bezier", "kBsplineBasis": "bspline", "kCatmullromBasis": "catmullRom"}


def _abc_layout(path, curves, samples_per_segment, *, light: bool = False):
    """An object's sample, ``counts`` and curve kind, checked.

    ``(sample, counts, kind, basis, periodic, counts read)``; ``counts read``: a cubic
    curve's evaluation's. ``light``: the vertex counts and the curve kind read alone, not
    the sample's positions (``sample`` None).
    """
    from ..nurbs.cubic import segment_layout

    where = curves.getFullName()
    sample = None if light else curves.getSchema().getValue()
    if light:
        try:
            kind, basis, periodic, counts = _abc_kind(curves)
        except Exception:  # noqa: BLE001 - an archive without them: the sample says
            return _abc_layout(path, curves, samples_per_segment)
    else:
        counts = np.asarray(sample.getCurvesNumVertices(), dtype=np.int64).copy()
        kind, basis = str(sample.getType()), str(sample.getBasis())
        periodic = str(sample.getWrap()).endswith("kPeriodic")
    if counts.size and counts.min() < 0:
        raise _bad(path, f"{where}: negative curve vertex counts ({int(counts.min())})")
    if kind.endswith("kVariableOrder") or (kind.endswith("kCubic") and
                                            basis.split(".")[-1] not in _BASES):
        raise _bad(path, f"{where}: curves of type {kind.split('.')[-1]} and basis "
                         f"{basis.split('.')[-1]} are not read (linear, or cubic bezier, "
                         f"bspline or catmullrom)")
    out = counts
    if kind.endswith("kCubic"):
        name, wrap = _BASES[basis.split(".")[-1]], "periodic" if periodic else "nonperiodic"
        n_segments, bad = segment_layout(counts, name, wrap)
        if bad.any():
            index = int(np.argmax(bad))
            raise _bad(path, f"{where}: curve {index} has {int(counts[index])} vertices, which "
                             f"is not a {wrap} cubic {name} curve")
        out = samples_per_segment * n_segments + 1
    return sample, counts, kind, basis, periodic, out


def _abc_kind(curves):
    """``(kind, basis, periodic, counts)`` from the schema's properties, as the sample names them.

    ``curveBasisAndType`` (type, wrap, basis) and ``nVertices``: the positions unread.
    """
    from alembic3d import Abc, AbcGeom

    geom = Abc.ICompoundProperty(curves.getProperties(), ".geom")
    kind, wrap, basis = list(Abc.IScalarProperty(geom, "curveBasisAndType").getValue())[:3]
    counts = np.asarray(curves.getSchema().getNumVerticesProperty().getValue(),
                        dtype=np.int64).copy()
    return (str(AbcGeom.CurveType.values[int(kind)]), str(AbcGeom.BasisType.values[int(basis)]),
            str(AbcGeom.CurvePeriodicity.values[int(wrap)]).endswith("kPeriodic"), counts)


def _abc_widths(path, curves, counts):
    """An object's radius per vertex (half its widths), or None without widths."""
    where = curves.getFullName()
    widths_param = curves.getSchema().getWidthsParam()
    if not widths_param.valid():
        return None
    widths = np.asarray(widths_param.getExpandedValue().getVals(), dtype=np.float64)
    if not len(widths):
        return None
    if not np.all(np.isfinite(widths)) or widths.min() <= 0:
        raise _bad(path, f"{where}: widths must be finite and > 0")
    return _per_vertex(widths / 2, counts, path, where, "widths")


def _abc_params(path, curves, counts):
    """An object's ``groom_color`` per vertex (or None) and per-curve parameters."""
    where = curves.getFullName()
    arb = curves.getSchema().getArbGeomParams()
    uniform, color = {}, None
    if arb.valid():
        for i in range(arb.getNumProperties()):
            header = arb.getPropertyHeader(i)
            name = header.getName()
            values = _param_values(arb, header)
            if values is None:
                continue
            if name == "groom_color" and values.ndim == 2 and values.shape[1] == 3:
                color = _per_vertex(values.astype(np.float64), counts, path, where, name)
            elif len(values) == len(counts) and values.dtype.kind in "fiu":
                uniform[name] = values
    return color, uniform


def _guide_only(uniform) -> bool:
    """Every curve a guide (``groom_guide`` 1): the guides written again beside the strands."""
    return len(uniform.get("groom_guide", ())) > 0 and bool(np.all(uniform["groom_guide"] == 1))


def _abc_info(path, curves, layout):
    """What the whole read takes from an object it does not read: its counts and kinds."""
    counts = layout[1]
    color, uniform = _abc_params(path, curves, counts)
    return {"counts": layout[5], "radius": _abc_widths(path, curves, counts) is not None,
            "color": color is not None, "uniform": {k: v.dtype.kind for k, v in uniform.items()},
            "guide": _guide_only(uniform)}


def _read_abc_object(path, curves, matrix, layout, limit, samples_per_segment, rows=None):
    """One object's curves as read: ``(points, counts, radius, color, uniform)``.

    ``rows = (a, b)``: only its curves ``a .. b - 1``. Linear curves in place (no transform)
    are cut before their points are converted; others are read whole and cut.
    """
    from ..nurbs.cubic import evaluate_cubic
    from .arrays import check_read_memory

    where = curves.getFullName()
    sample, counts, kind, basis, periodic, _ = layout
    points = np.asarray(sample.getPositions()).reshape(-1, 3)  # Imath's float32, a view
    if int(counts.sum()) != len(points):
        raise _bad(path, f"{where}: its vertex counts add up to {int(counts.sum())} points, "
                         f"it has {len(points)}")
    if not np.all(np.isfinite(points)):
        raise _bad(path, f"{where}: points have NaN or infinite values")
    moved = not np.allclose(matrix, np.eye(4))
    vertices = None
    if rows is not None and not moved and not kind.endswith("kCubic"):
        offsets = np.zeros(len(counts) + 1, dtype=np.int64)
        np.cumsum(counts, out=offsets[1:])
        vertices = slice(int(offsets[rows[0]]), int(offsets[rows[1]]))
    points = np.asarray(points if vertices is None else points[vertices], dtype=np.float64)
    if moved:
        points = points @ matrix[:3, :3] + matrix[3, :3]  # row vectors, as Alembic's
    radius = _abc_widths(path, curves, counts)
    color, uniform = _abc_params(path, curves, counts)
    if vertices is not None:  # linear curves: one value a vertex (or a curve) already
        radius = None if radius is None else radius[vertices]
        color = None if color is None else color[vertices]
        uniform = {key: v[slice(*rows)] for key, v in uniform.items()}
        counts, rows = counts[slice(*rows)], None
    if kind.endswith("kCubic"):  # as the USD reader counts an evaluation
        check_read_memory(path, 64.0 * samples_per_segment * len(points), max_memory=limit)
        fields = [v.reshape(len(points), -1) for v in (radius, color) if v is not None]
        try:
            points, new_counts, out = evaluate_cubic(
                points, counts, basis=_BASES[basis.split(".")[-1]],
                wrap="periodic" if periodic else "nonperiodic",
                samples_per_segment=samples_per_segment,
                values=np.hstack(fields) if fields else None)
        except ValueError as error:
            raise _bad(path, f"{where}: {error}") from None
        column = 0
        if radius is not None:
            radius, column = out[:, 0], 1
        if color is not None:
            color = out[:, column:column + 3]
        counts = new_counts
    if rows is not None:  # read whole: cut to the curves
        offsets = np.zeros(len(counts) + 1, dtype=np.int64)
        np.cumsum(counts, out=offsets[1:])
        vertices = slice(int(offsets[rows[0]]), int(offsets[rows[1]]))
        points, counts = points[vertices], counts[slice(*rows)]
        radius = None if radius is None else radius[vertices]
        color = None if color is None else color[vertices]
        uniform = {key: v[slice(*rows)] for key, v in uniform.items()}
    return points, counts, radius, color, uniform


def _read_abc(path, limit, samples_per_segment, span=None):
    from pathlib import Path

    _alembic()
    from alembic3d import Abc, AbcGeom

    from ..groom.curves import COLOR
    from .arrays import HairArrays, check_read_memory, join_parts, span_parts
    from .pipeline import pipeline_names

    size = Path(path).stat().st_size
    if size == 0:
        raise _bad(path, "it is empty")
    with open(path, "rb") as handle:
        magic = handle.read(5)
    if magic != b"Ogawa":
        raise _bad(path, "it is not an Alembic (Ogawa) archive")
    # Ogawa stores arrays uncompressed: what a read holds is bounded by the file's size (float32
    # points read as float64 and kept as float32), and cubic curves by their evaluation (below)
    check_read_memory(path, 4.0 * size, max_memory=limit)
    archive = Abc.IArchive(str(path))
    wrap = Abc.WrapExistingFlag.kWrapExisting
    found = []  # (object, world matrix)

    def walk(obj, matrix):  # the object tree (a few objects, not strands)
        header = obj.getMetaData()
        if AbcGeom.ICurves.matches(header):
            found.append((AbcGeom.ICurves(obj, wrap), matrix))
        elif AbcGeom.IXform.matches(header):
            local = AbcGeom.IXform(obj, wrap).getSchema().getValue().getMatrix()
            matrix = np.array([[local[i][j] for j in range(4)] for i in range(4)]) @ matrix
        for i in range(obj.getNumChildren()):
            walk(obj.getChild(i), matrix)

    walk(archive.getTop(), np.eye(4))
    if not found:
        raise _bad(path, "it has no Curves object, so no strands")
    if span is None:
        parts, infos = [], []
        for curves, matrix in found:
            layout = _abc_layout(path, curves, samples_per_segment)
            part = _read_abc_object(path, curves, matrix, layout, limit, samples_per_segment)
            parts.append(part)
            infos.append({"counts": part[1], "radius": part[2] is not None,
                          "color": part[3] is not None,
                          "uniform": {k: v.dtype.kind for k, v in part[4].items()},
                          "guide": _guide_only(part[4])})
    else:
        infos = []
        for curves, _ in found:  # one object at a time, its positions unread
            infos.append(_abc_info(path, curves, _abc_layout(path, curves, samples_per_segment,
                                                             light=True)))
    # the guides again, apart (groom_guide 1 on every curve, as written beside the strands):
    # left out as USD's purpose "guide" curves are, when other curves hold the strands
    guide_only = [info["guide"] for info in infos]
    kept = [i for i, g in enumerate(guide_only) if not g] if not all(guide_only) else list(
        range(len(found)))
    infos = [infos[i] for i in kept]
    names = [found[i][0].getFullName() for i in kept]
    if span == "counts":
        return HairArrays(np.empty((0, 3), np.float32),
                          np.concatenate([info["counts"] for info in infos]))
    first = 0
    if span is None:
        parts = [parts[i] for i in kept]
    else:  # every object whole when the radius is mixed (the median of all), else its curves
        start, stop, first, picks = span_parts([len(info["counts"]) for info in infos],
                                               [info["radius"] for info in infos], span)
        parts = []
        for j, rows in picks:
            curves, matrix = found[kept[j]]
            parts.append(_read_abc_object(path, curves, matrix,
                                          _abc_layout(path, curves, samples_per_segment), limit,
                                          samples_per_segment, rows))
    curve_parts = {}
    for _, _, _, _, uniform in parts:
        for key, values in uniform.items():
            curve_parts.setdefault(key, []).append(values)
    points, counts, radius = join_parts(parts)
    shared = [key for key in dict.fromkeys(k for info in infos for k in info["uniform"])
              if all(key in info["uniform"] for info in infos)
              and len({info["uniform"][key] for info in infos}) == 1]
    curve_data = pipeline_names({key: np.concatenate(curve_parts[key]) for key in shared})
    point_data = {}
    if all(info["color"] for info in infos):
        point_data[COLOR] = np.clip(np.concatenate([c for _, _, _, c, _ in parts]), 0.0,
                                    1.0).astype(np.float32)
    metadata = {"objects": names, "up_axis": "Y", "meters_per_unit": METERS_PER_UNIT}
    user = _groom_user_properties(found[0][0])
    if user:
        metadata.update(user)
    hair = HairArrays(points, counts, radius, point_data, curve_data, metadata)
    return hair if span is None else hair.span(start - first, stop - first)


def _per_vertex(values, counts, path, where, name):
    """A constant, per-curve or per-vertex array as one value per vertex."""
    n_points = int(counts.sum())
    if len(values) == n_points:
        return values
    if len(values) == 1:
        return np.repeat(values, n_points, axis=0)
    if len(values) == len(counts):
        return np.repeat(values, counts, axis=0)
    raise _bad(path, f"{where}: {len(values)} {name} for {len(counts)} curves of {n_points} "
                     f"vertices")


def _param_values(arb, header):
    """An arbGeomParam's values (expanded) as numpy, or ``None`` for kinds not read."""
    from alembic3d import AbcGeom

    if not header.isArray():
        return None
    pod = str(header.getDataType().getPod()).split(".")[-1]
    extent = header.getDataType().getExtent()
    interpretation = header.getMetaData().get("interpretation")
    table = {("kInt32POD", 1): "IInt32GeomParam", ("kInt16POD", 1): "IInt16GeomParam",
             ("kInt8POD", 1): "ICharGeomParam", ("kInt32POD", 3): "IV3iGeomParam",
             ("kFloat32POD", 1): "IFloatGeomParam", ("kFloat32POD", 2): "IV2fGeomParam",
             ("kFloat32POD", 3): ("IC3fGeomParam" if interpretation == "rgb"
                                  else "IN3fGeomParam" if interpretation == "normal"
                                  else "IP3fGeomParam" if interpretation == "point"
                                  else "IV3fGeomParam")}
    kind = table.get((pod, extent))
    if kind is None or not hasattr(AbcGeom, kind):
        return None
    param = getattr(AbcGeom, kind)(arb, header.getName())
    values = np.asarray(param.getExpandedValue().getVals()).copy()
    if extent == 1:
        return values.reshape(-1)
    return values.reshape(len(values), extent)


def _groom_user_properties(curves) -> dict:
    """``groom_version_major``/``_minor`` and ``groom_tool`` of the first ``Xform`` above."""
    from alembic3d import Abc, AbcGeom

    out = {}
    obj = curves.getParent()
    while obj.valid() and obj.getName() != "ABC":
        if AbcGeom.IXform.matches(obj.getMetaData()):
            user = AbcGeom.IXform(obj, Abc.WrapExistingFlag.kWrapExisting).getSchema() \
                .getUserProperties()
            if user.valid():
                for i in range(user.getNumProperties()):
                    header = user.getPropertyHeader(i)
                    name = header.getName()
                    if name in ("groom_version_major", "groom_version_minor") and header.isScalar():
                        prop = (Abc.IInt16Property if "Int16" in str(header.getDataType().getPod())
                                else Abc.IInt32Property)(user, name)
                        out[name] = int(prop.getValue())
                    elif name == "groom_tool" and header.isScalar():
                        out[name] = str(Abc.IStringProperty(user, name).getValue())
            break
        obj = obj.getParent()
    return out
