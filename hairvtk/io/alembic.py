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
crash on a damaged file. Reading is :mod:`hairvtk.io.alembic_read`.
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
