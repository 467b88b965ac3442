"""Alembic hair: ``.abc`` out and in, through alembic3d.

alembic3d holds Alembic's own ``alembic`` and ``imath`` Python bindings, built for PyPI.

Writing makes an Ogawa archive in the layout Unreal's Alembic groom importer
reads (``AlembicHairTranslator.cpp``, Epic's "Alembic for Grooms" schema 1.5):

- ``/groom``, an ``Xform`` whose user properties are ``groom_version_major``
  and ``groom_version_minor`` (``int16``, 1 and 5) and ``groom_tool``;
- ``/groom/hair``, a ``Curves`` object of the strands: linear curves,
  ``widths`` in ``vertex`` scope (diameters), and the arbGeomParams of
  :data:`ARB_PARAMS`, the values the USD stage holds
  (:func:`hairvtk.io.pipeline.groom_attributes`: strand id, cluster as group
  id, guide flags, root UV, colour, closest guides and their weights);
- ``/groom/guides``, where the groom has guides: the guides again, apart
  (``groom_guide`` 1: what Unreal simulates; the strands all have 0);
- an animation as time samples of the points (and widths once they change),
  one per frame at ``1 / fps`` seconds.

Unreal's importer takes curve vertices as a polyline whatever their basis
(its translator records the basis and nothing evaluates it), so the points
are those the USD stage holds: on the centreline, at the tube's samples
along it (a loaded file's own points). No mesh goes in: the importer refuses
an archive holding a ``PolyMesh``. Alembic has no units or up axis; the
convention it is read with, by Unreal (centimetres, its ``UNIT_TO_CM`` = 1)
and by Blender (Y up), is what is written: points in centimetres, Y up (a
Z-up groom is turned, ``(x, y, z) -> (x, z, -y)``), and read back as such.

Arrays go to Alembic through Imath arrays whose memory numpy fills in place
(``numpy.asarray`` of an ``imath.V3fArray`` is a writable view), with no Python
loop over strands or points.

Reading takes every ``Curves`` object (in world space, its ``Xform`` parents'
matrices applied), linear or cubic (``bezier``, ``bspline``, ``catmullrom``
bases, evaluated as USD's are), its ``widths`` (halved: the radius), and the
arbGeomParams under hairvtk's names (:func:`hairvtk.io.pipeline.pipeline_names`:
``groom_root_uv`` as ``root_uv``, ``groom_group_id`` as ``cluster_id``, the
closest guides), ``groom_color`` as the strands' colour; other per-curve numbers keep their
name. The archive is read in a child process: Alembic's Ogawa reader can
crash on a damaged file.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .errors import HairFormatError

#: What to install for Alembic files.
ALEMBIC_HINT = ("Alembic files need alembic3d: pip install hairvtk[alembic] "
                "(or pip install alembic3d==1.8.12.1)")
ALEMBIC_SUFFIXES = (".abc",)
#: Epic's "Alembic for Grooms" schema version written (``groom_version_major``, ``_minor``).
GROOM_VERSION = (1, 5)
#: Alembic's convention as Unreal reads it: centimetres (Unreal's ``UNIT_TO_CM`` is 1).
METERS_PER_UNIT = 0.01

def _alembic():
    try:
        import imath  # noqa: F401  (alembic3d's top-level Imath module)
        from alembic3d import Abc, AbcCoreAbstract, AbcGeom  # noqa: F401
    except ImportError:
        raise HairFormatError(ALEMBIC_HINT) from None
    import alembic3d

    return alembic3d


def _bad(path, what):
    return HairFormatError(f"{str(path)!r} is not a valid hair Alembic file: {what}")


# ---------------------------------------------------------------- writing


def _array(kind, values, dtype):
    """An Imath array of ``kind`` filled from ``values`` through a numpy view of its memory."""
    values = np.asarray(values)
    array = kind(len(values))
    if len(values):
        np.asarray(array)[...] = values.astype(dtype, copy=False)
    return array


def to_alembic_frame(points, *, up_axis: str, meters_per_unit: float, out=None) -> np.ndarray:
    """Points of a groom's frame as Alembic's: Y up, centimetres, float32.

    Parameters
    ----------
    points : (n, 3) array_like
    up_axis : {"Y", "Z"}
    meters_per_unit : float
    out : (n, 3) float32 ndarray, optional
        Where to write them (an Imath array's memory).

    Returns
    -------
    (n, 3) float32 ndarray

    Examples
    --------
    >>> to_alembic_frame([[1.0, 2.0, 3.0]], up_axis="Z", meters_per_unit=0.01).tolist()
    [[1.0, 3.0, -2.0]]
    """
    points = np.asarray(points)
    scale = float(meters_per_unit) / METERS_PER_UNIT
    if out is None:
        out = np.empty(points.shape, dtype=np.float32)
    if up_axis == "Z":  # (x, y, z) -> (x, z, -y)
        np.multiply(points[:, 0], scale, out=out[:, 0])
        np.multiply(points[:, 2], scale, out=out[:, 1])
        np.multiply(points[:, 1], -scale, out=out[:, 2])
    elif scale == 1.0:  # hairvtk's own frame: the points as they are
        out[...] = points
    else:
        np.multiply(points, scale, out=out)
    return out
    if up_axis == "Z":  # (x, y, z) -> (x, z, -y)
        np.multiply(points[:, 0], scale, out=out[:, 0])
        np.multiply(points[:, 2], scale, out=out[:, 1])
        np.multiply(points[:, 1], -scale, out=out[:, 2])
    else:
        np.multiply(points, scale, out=out)
    return out


_KINDS = {  # (dtype kind, width) -> (Imath array, GeomParam, its sample, numpy dtype)
    ("i", 1): ("IntArray", "OInt32GeomParam", "OInt32GeomParamSample", np.int32),
    ("i", 3): ("V3iArray", "OV3iGeomParam", "OV3iGeomParamSample", np.int32),
    ("f", 1): ("FloatArray", "OFloatGeomParam", "OFloatGeomParamSample", np.float32),
    ("f", 2): ("V2fArray", "OV2fGeomParam", "OV2fGeomParamSample", np.float32),
    ("f", 3): ("V3fArray", "OV3fGeomParam", "OV3fGeomParamSample", np.float32),
}


def _write_param(schema, name, values, scope):
    import imath
    from alembic3d import AbcGeom

    values = np.asarray(values)
    width = 1 if values.ndim == 1 else values.shape[1]
    kind = "i" if values.dtype.kind in "iub" else "f"
    if name == "groom_color" and width == 3:  # a colour, as Unreal's and Houdini's are
        imath_array, param, sample = "C3fArray", "OC3fGeomParam", "OC3fGeomParamSample"
        dtype = np.float32
    elif (kind, width) in _KINDS:
        imath_array, param, sample, dtype = _KINDS[kind, width]
    else:
        raise ValueError(f"curve parameter {name!r}: {values.dtype} values of width {width} "
                         f"cannot be written to Alembic")
    geometry_scope = (AbcGeom.GeometryScope.kUniformScope if scope == "uniform"
                      else AbcGeom.GeometryScope.kVertexScope)
    prop = getattr(AbcGeom, param)(schema.getArbGeomParams(), name, False, geometry_scope, 1)
    if imath_array == "C3fArray":  # no numpy view of a C3fArray: filled from a V3fArray's
        array = imath.C3fArray(_array(imath.V3fArray, values, dtype))
    else:
        array = _array(getattr(imath, imath_array), values, dtype)  # held until written: a sample
    prop.set(getattr(AbcGeom, sample)(array, geometry_scope))  # does not keep its array alive


def write_abc(path, points, counts, *, radius, up_axis: str = "Y", meters_per_unit: float = 0.01,
              curve_data=None, color=None, frames=None, fps=None, metadata=None) -> Path:
    """Strands given as arrays, as a groom archive (:func:`write_groom_archive`), atomically.

    The points are the curves' (linear): a file's strands as read (``hairvtk
    convert``), or any polylines. The values are those of
    :func:`hairvtk.io.pipeline.groom_attributes`, as for USD's
    :func:`~hairvtk.io.usd_write.write_usd`.

    Parameters
    ----------
    path : str or Path
        ``.abc``.
    points : (n_points, 3) array_like
        Curve vertices, one curve after another (an animation's frame 0), in
        the frame ``up_axis``, ``meters_per_unit`` says: written Y up in
        centimetres.
    counts : (n_curves,) array_like of int
    radius : float or (n_points,) array_like
        Written as vertex ``widths = 2 * radius`` (in centimetres).
    up_axis : {"Y", "Z"}, default: "Y"
    meters_per_unit : float, default: 0.01
    curve_data : dict, optional
        Curve attributes: ``cluster_id``, ``root_uv``, ``guide``,
        ``closest_guides``, ``guide_weights`` (hairvtk's names, written as
        Unreal's ``groom_*``).
    color : (3,) or (n_points, 3) array_like, optional
        RGB in [0, 1]: ``groom_color``, per vertex.
    frames : iterable of ((n_points, 3) array_like, radius or None), optional
        An animation (:func:`write_groom_archive`).
    fps : float, optional
        With ``frames``.
    metadata : dict, optional
        ``groom_tool`` kept from a file read.

    Returns
    -------
    Path
    """
    from ..groom.curves import COLOR
    from .arrays import HairArrays
    from .pipeline import groom_attributes

    if up_axis not in ("Y", "Z"):
        raise ValueError(f"up_axis must be 'Y' or 'Z', got {up_axis!r}")
    points = np.asarray(points, dtype=np.float32).reshape(-1, 3)
    looks = {}
    if color is not None:
        looks[COLOR] = np.broadcast_to(np.asarray(color, np.float32), (len(points), 3))
    hair = HairArrays(points, np.asarray(counts, np.int64), radius, looks,
                      {k: np.asarray(v) for k, v in (curve_data or {}).items()},
                      {"up_axis": up_axis, "meters_per_unit": float(meters_per_unit)})
    values = groom_attributes(hair, base=False)
    if metadata and metadata.get("groom_tool"):
        values["groom_tool"] = str(metadata["groom_tool"])
    return write_groom_archive(path, values, frames=frames, fps=fps)


#: The Alembic objects of a groom archive: the groom ``Xform`` and, under it, its strands and
#: its guides apart (``groom_guide`` 1, what Unreal simulates).
GROOM_OBJECT, STRANDS_OBJECT, GUIDES_OBJECT = "groom", "hair", "guides"
#: The pipeline's values written as arbGeomParams (:func:`hairvtk.io.pipeline.groom_attributes`):
#: Unreal's ``groom_*`` and hairvtk's own ``guide`` and ``cluster_id``.
ARB_PARAMS = ("groom_id", "groom_group_id", "groom_guide", "groom_root_uv", "groom_color",
              "groom_closest_guides", "groom_guide_weights", "guide", "cluster_id")


def write_groom_archive(path, values, *, frames=None, fps=None) -> Path:
    """A groom's values as an Ogawa archive, atomically.

    The values are those of :func:`hairvtk.io.pipeline.groom_attributes`.

    ``/groom`` is an ``Xform`` with the user properties ``groom_version_major``,
    ``_minor`` (int16) and ``groom_tool``; ``/groom/hair`` the strands and, where
    the groom has guides, ``/groom/guides`` (``groom_guide`` 1), each a linear
    ``Curves`` with ``vertex`` widths (diameters, centimetres) and the
    arbGeomParams of :data:`ARB_PARAMS` that the values hold. Points are
    written Y up in centimetres (:func:`to_alembic_frame`).

    Parameters
    ----------
    path : str or Path
        ``.abc``.
    values : dict
        :func:`~hairvtk.io.pipeline.groom_attributes`.
    frames : iterable of ((n_points, 3) array_like, radius or None), optional
        An animation, one frame at a time, as :func:`hairvtk.io.usd_write.write_groom_stage`
        takes it: the strands' points (the guides' follow) and radius
        (``None``: the first frame's), time samples at ``0, 1 / fps, ...``
        seconds, the same counts on every frame.
    fps : float, optional
        With ``frames``.

    Returns
    -------
    Path
    """
    try:
        _alembic()
    except HairFormatError:
        raise HairFormatError(f"cannot write {str(path)!r}: {ALEMBIC_HINT}") from None
    import imath
    from alembic3d import Abc, AbcCoreAbstract, AbcGeom

    from .atomic import atomic_path, check_output_path

    if frames is not None and fps is None:
        raise ValueError("fps: an animation's frames need their frames per second")
    path = check_output_path(path, suffixes=set(ALEMBIC_SUFFIXES))
    up_axis, meters_per_unit = values["up_axis"], float(values["meters_per_unit"])
    scale = meters_per_unit / METERS_PER_UNIT
    parts = [(STRANDS_OBJECT, values, None)]
    if values.get("guides") is not None:
        parts.append((GUIDES_OBJECT, values["guides"], values["guides"]["point_rows"]))
    n_all = len(values["points"])

    with atomic_path(path) as tmp:
        # every Alembic object is let go inside this function, so the archive is complete
        # (Alembic writes its index when the last reference to it goes) before the rename
        def write():
            archive = Abc.OArchive(str(tmp), asOgawa=True)
            sampling = 0
            if frames is not None:
                sampling = archive.addTimeSampling(AbcCoreAbstract.TimeSampling(1.0 / fps, 0.0))
            groom = AbcGeom.OXform(archive.getTop(), GROOM_OBJECT)
            user = groom.getSchema().getUserProperties()
            Abc.OInt16Property(user, "groom_version_major").setValue(
                int(values["groom_version_major"]))
            Abc.OInt16Property(user, "groom_version_minor").setValue(
                int(values["groom_version_minor"]))
            Abc.OStringProperty(user, "groom_tool").setValue(str(values["groom_tool"]))
            written = []  # (schema, counts, positions, its view, point rows, rest diameters)
            for name, part, rows in parts:
                schema = AbcGeom.OCurves(groom, name, sampling).getSchema()
                counts = np.asarray(part["counts"], np.int32)
                n_points = int(counts.sum())
                positions = imath.V3fArray(n_points)
                widths = part["widths"].values
                rest = np.broadcast_to(np.asarray(widths, np.float32), (n_points,)) \
                    if widths.size == 1 else np.asarray(widths, np.float32)
                written.append((schema, _array(imath.IntArray, counts, np.int32), positions,
                                np.asarray(positions) if n_points else None, rows, rest))
                for key in ARB_PARAMS:
                    if key in part:
                        _write_param(schema, key, part[key].values, part[key].interpolation)

            def sample(frame, diameters):
                for schema, counts, positions, view, rows, rest in written:
                    if view is not None:  # into the Imath array's memory
                        to_alembic_frame(frame if rows is None else frame[rows], out=view,
                                         up_axis=up_axis, meters_per_unit=meters_per_unit)
                    here = rest if diameters is None else (
                        diameters if rows is None or diameters.size == 1 else diameters[rows])
                    held = _array(imath.FloatArray, np.broadcast_to(
                        here, (len(positions),)) * scale, np.float32)  # until written
                    schema.set(AbcGeom.OCurvesSchemaSample(
                        positions, counts, AbcGeom.CurveType.kLinear,
                        AbcGeom.CurvePeriodicity.kNonPeriodic,
                        AbcGeom.OFloatGeomParamSample(held, AbcGeom.GeometryScope.kVertexScope),
                        AbcGeom.OV2fGeomParamSample(), AbcGeom.ON3fGeomParamSample(),
                        AbcGeom.BasisType.kNoBasis))
                    del held

            if frames is None:
                sample(values["points"], None)
            else:
                for frame, frame_radius in frames:  # over the frames: one sample each
                    frame = np.asarray(frame, np.float32).reshape(n_all, 3)
                    sample(frame, None if frame_radius is None else
                           2 * np.broadcast_to(np.asarray(frame_radius, np.float32), (n_all,)))

        write()
    return path


def write_groom_abc(groom, path):
    """A groom as Alembic, atomically.

    :func:`write_groom_archive` of :func:`hairvtk.io.pipeline.groom_attributes` (the values its USD
    has).

    Parameters
    ----------
    groom : hairvtk.Groom
    path : str or Path
        ``.abc``.

    Returns
    -------
    Path

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from hairvtk import grow
    >>> from hairvtk.io import read_curves
    >>> groom = grow(clusters=2, strands_per_cluster=2, parts=3)
    >>> path = write_groom_abc(groom, pathlib.Path(tempfile.mkdtemp()) / "groom.abc")
    >>> hair = read_curves(path)
    >>> hair.n_strands, hair.counts.tolist(), sorted(hair.curve_data)
    (4, [20, 20, 20, 20], ['cluster_id', 'guide', 'root_uv'])
    """
    from .pipeline import groom_attributes

    return write_groom_archive(path, groom_attributes(groom, base=False))


def write_animation_abc(animation, path):
    """An :class:`~hairvtk.groom.dynamics.Animation` as Alembic: one time sample per frame.

    A sample of the points (and of the widths when a frame's radius differs) per frame, frame 0's
    values otherwise (:func:`hairvtk.io.groom_attributes`, as the USD animation); frames are made
    one at a time.

    Parameters
    ----------
    animation : hairvtk.groom.dynamics.Animation
    path : str or Path
        ``.abc``.

    Returns
    -------
    Path
    """
    from .pipeline import groom_attributes, strand_points

    rest = animation.rest
    values = groom_attributes(rest, base=False)
    meters_per_unit = animation.settings.get("meters_per_unit")
    if meters_per_unit is not None:
        values["meters_per_unit"] = float(meters_per_unit)

    def frames():
        """Yield every frame's points and radius, one at a time."""
        for i in range(animation.n_frames):  # over the frames, one at a time
            groom = rest if i == 0 else animation.frame(i)
            points, _, radius = strand_points(groom)
            same = i == 0 or np.array_equal(np.asarray(groom.radius), np.asarray(rest.radius))
            yield points, None if same else radius

    return write_groom_archive(path, values, frames=frames(), fps=animation.fps)


# ---------------------------------------------------------------- reading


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
    return read_isolated("hairvtk.io.alembic", "_read_guarded", path, limit, samples_per_segment,
                         lo, hi, library="Alembic")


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
    return read_isolated("hairvtk.io.alembic", "_read_guarded", path, limit, samples_per_segment,
                         -2, -2, library="Alembic").counts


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


def _abc_layout(path, curves, samples_per_segment):
    """An object's sample, ``counts`` and curve kind, checked.

    ``(sample, counts, kind, basis, periodic, counts read)``; ``counts read``: a cubic
    curve's evaluation's.
    """
    from ..nurbs.cubic import segment_layout

    where = curves.getFullName()
    sample = curves.getSchema().getValue()
    counts = np.asarray(sample.getCurvesNumVertices(), dtype=np.int64).copy()
    if counts.size and counts.min() < 0:
        raise _bad(path, f"{where}: negative curve vertex counts ({int(counts.min())})")
    kind, basis = str(sample.getType()), str(sample.getBasis())
    periodic = str(sample.getWrap()).endswith("kPeriodic")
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


def _read_abc_object(path, curves, matrix, layout, limit, samples_per_segment):
    """One object's curves as read: ``(points, counts, radius, color, uniform)``."""
    from ..nurbs.cubic import evaluate_cubic
    from .arrays import check_read_memory

    where = curves.getFullName()
    sample, counts, kind, basis, periodic, _ = layout
    points = np.asarray(sample.getPositions(), dtype=np.float64).reshape(-1, 3)
    if int(counts.sum()) != len(points):
        raise _bad(path, f"{where}: its vertex counts add up to {int(counts.sum())} points, "
                         f"it has {len(points)}")
    if not np.all(np.isfinite(points)):
        raise _bad(path, f"{where}: points have NaN or infinite values")
    if not np.allclose(matrix, np.eye(4)):
        points = points @ matrix[:3, :3] + matrix[3, :3]  # row vectors, as Alembic's
    radius = _abc_widths(path, curves, counts)
    color, uniform = _abc_params(path, curves, counts)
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
    return points, counts, radius, color, uniform


def _read_abc(path, limit, samples_per_segment, span=None):
    from pathlib import Path

    _alembic()
    from alembic3d import Abc, AbcGeom

    from ..groom.curves import COLOR
    from .arrays import HairArrays, check_read_memory, check_span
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
        for curves, _ in found:  # one object at a time, its arrays let go
            infos.append(_abc_info(path, curves, _abc_layout(path, curves, samples_per_segment)))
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
    else:
        ends = np.cumsum([len(info["counts"]) for info in infos])
        start, stop = check_span(span, int(ends[-1]))
        mixed = len({info["radius"] for info in infos}) > 1  # the median radius of all
        low = min(int(np.searchsorted(ends, start, side="right")), len(ends) - 1)
        high = max(low, int(np.searchsorted(ends, stop, side="left")))
        chosen = range(len(kept)) if mixed else range(low, high + 1)
        first = int(ends[chosen[0] - 1]) if chosen and chosen[0] else 0
        parts = []
        for j in chosen:
            curves, matrix = found[kept[j]]
            layout = _abc_layout(path, curves, samples_per_segment)
            parts.append(_read_abc_object(path, curves, matrix, layout, limit,
                                          samples_per_segment))
    curve_parts = {}
    for _, _, _, _, uniform in parts:
        for key, values in uniform.items():
            curve_parts.setdefault(key, []).append(values)
    points = np.concatenate([p for p, *_ in parts]).astype(np.float32)
    counts = np.concatenate([c for _, c, *_ in parts])
    radius = None
    if any(info["radius"] for info in infos):
        radii = [r for _, _, r, *_ in parts]
        fill = (float(np.median(np.concatenate([r for r in radii if r is not None])))
                if any(r is None for r in radii) else None)
        radius = np.concatenate([r if r is not None else np.full(int(c.sum()), fill)
                                 for _, c, r, *_ in parts])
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
