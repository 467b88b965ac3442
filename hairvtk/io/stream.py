"""A groom written chunk by chunk: one ``.usdc`` or ``.abc`` file, memory bounded by a chunk.

:func:`write_chunked` grows a groom's children a chunk at a time
(:func:`hairvtk.groom.chunks.grow_chunks`) and writes each chunk before the
next is made. Neither usd-core nor Alembic can append to one array, so a
chunk is one curves object of the one groom, in the order of the strands:

- ``.usdc``: the groom ``/Groom/Hair`` (``GroomAPI``, as
  :func:`hairvtk.io.usd_write.define_hair` makes it) holds the first chunk as
  ``Strands`` and the next as ``Strands_1``, ``Strands_2``, ... (linear
  ``BasisCurves``, the same primvars; ``groom_id`` numbers the strands of the
  whole groom, ``groom_group_id`` their cluster); the base is written once.
  The crate layer is saved after every chunk, so it holds one chunk's arrays.
  Unreal's groom translator reads every curves prim under the groom prim
  into the one groom (``ConvertGroomHierarchy`` walks its children);
  Blender's USD import makes one ``CURVES`` object a prim, all under the
  groom's empty ``Hair`` (a 1,000-strand file in chunks of 300: ``Strands``
  to ``Strands_3``, 300 + 300 + 300 + 100 curves, in bpy 4.2);
  :func:`hairvtk.load` reads every ``BasisCurves`` in order, so the strands
  come back in the order they were grown.
- ``.abc``: the ``Xform`` ``/groom`` holds ``hair``, ``hair_1``, ... (linear
  ``OCurves``, the parameters of
  :func:`hairvtk.io.alembic.write_groom_archive`); Ogawa writes each sample
  as it is set.

A groom of one chunk is the file the whole groom's writer makes.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["STREAM_SUFFIXES", "write_chunked"]

#: The suffixes a groom can be written to chunk by chunk.
STREAM_SUFFIXES = (".usdc", ".usd", ".abc")


def _values(groom, start: int, *, base: bool) -> dict:
    """A chunk's pipeline values, its ``groom_id`` counted in the whole groom."""
    from .pipeline import Attribute, groom_attributes

    values = groom_attributes(groom, base=base)
    ids = values["groom_id"]
    values["groom_id"] = Attribute(np.asarray(ids.values) + np.int32(start), ids.interpolation)
    return values


def write_chunked(params, path, *, chunk: int, shape=None, max_memory: float | None = None,
                  progress=None) -> tuple:
    """Grow a groom's children chunk by chunk and write them to one file as they come.

    Parameters
    ----------
    params : HairParams
        The groom; its stack starts with ``interpolate``
        (:func:`hairvtk.groom.chunks.grow_chunks`).
    path : str or Path
        ``.usdc`` (or ``.usd``, a crate) or ``.abc``; written atomically.
    chunk : int
        Children a chunk.
    shape : Shape, optional
        A mesh-file base, read.
    max_memory : float, optional
        The memory guard's limit for one chunk (default ``params.max_memory``).
    progress : callable, optional
        ``progress(done, total)`` after every chunk is written, in strands.

    Returns
    -------
    path : Path
    n_strands : int
    n_chunks : int

    Raises
    ------
    ValueError
        ``path``'s suffix is not one of :data:`STREAM_SUFFIXES`, or the stack
        cannot be grown in chunks.
    MemoryLimitError
        One chunk would take more than the limit (before any work).
    """
    from ..groom.chunks import _stack, grow_chunks
    from .atomic import atomic_path, check_output_path

    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in STREAM_SUFFIXES:
        raise ValueError(f"chunk: a groom is written in chunks to {', '.join(STREAM_SUFFIXES)}, "
                         f"got {str(path)!r}")
    path = check_output_path(path, suffixes=set(STREAM_SUFFIXES))
    writer = _alembic_writer if suffix == ".abc" else _usd_writer
    chunks = grow_chunks(params, chunk=chunk, shape=shape, output=".usdc"
                         if suffix != ".abc" else ".abc", max_memory=max_memory,
                         before=lambda n, m: _check_disk(path, n, m))
    total = _stack(params)[1]
    with atomic_path(path) as tmp:
        n_strands, n_chunks = writer(tmp, chunks, total, progress)
    return path, n_strands, n_chunks


#: Bytes a point of the file takes at least: its position, three float32.
POINT_FILE_BYTES = 12


def _check_disk(path, n_strands: int, n_points: int) -> None:
    """Refuse a file whose points alone will not fit its disk, before any child is grown."""
    import shutil

    need = n_strands * n_points * POINT_FILE_BYTES
    free = shutil.disk_usage(Path(path).parent).free
    if need > free:
        raise ValueError(f"--output: {n_strands} strands of {n_points} points take at least "
                         f"{need / 2**30:.1f} GiB in {Path(path).name}, over the "
                         f"{free / 2**30:.1f} GiB free on its disk")


def _check_room(tmp, written: int, total: int) -> None:
    """Refuse a file that will not fit its disk, by the bytes of its first chunk."""
    import shutil

    size = Path(tmp).stat().st_size
    need = size * total / max(written, 1)
    free = shutil.disk_usage(Path(tmp).parent).free + size
    if need > free:
        raise ValueError(f"--output: the file would take about {need / 2**30:.1f} GiB "
                         f"({total} strands, by its first {written}), over the "
                         f"{free / 2**30:.1f} GiB free on its disk")


def _usd_writer(tmp, chunks, total, progress):
    """The chunks as prims of one crate layer, saved after each."""
    from pxr import Sdf, Usd, UsdGeom

    from .._version import __version__
    from .usd import require_pxr
    from .usd_write import GROOM_PATH, _define_curves, _write_base, define_hair

    require_pxr()
    layer = Sdf.Layer.CreateNew(str(tmp), args={"format": "usdc"})
    stage = Usd.Stage.Open(layer)
    n_strands = n_chunks = 0
    for start, groom in chunks:  # over the chunks: each written, then let go
        values = _values(groom, start, base=not n_chunks)
        if not n_chunks:
            UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z if values["up_axis"] == "Z"
                                   else UsdGeom.Tokens.y)
            UsdGeom.SetStageMetersPerUnit(stage, float(values["meters_per_unit"]))
            root = UsdGeom.Xform.Define(stage, "/Groom")
            stage.SetDefaultPrim(root.GetPrim())
            layer.comment = f"hairvtk {__version__}: {groom.describe()}, grown in chunks"
            define_hair(stage, GROOM_PATH, values)
            if values.get("base") is not None:
                _write_base(stage, values["base"])
        else:
            _define_curves(stage, f"{GROOM_PATH}/Strands_{n_chunks}", values, blender=True)
        layer.Save()  # the chunk's arrays go to the file
        n_strands += groom.n_strands
        n_chunks += 1
        if n_chunks == 1:
            _check_room(tmp, n_strands, total)
        del values, groom
        if progress is not None:
            progress(n_strands, total)
    if not n_chunks:
        raise ValueError("chunk: the groom has no strands to write")
    return n_strands, n_chunks


def _alembic_writer(tmp, chunks, total, progress):
    """The chunks as ``OCurves`` of one Ogawa archive, each sample written as it is set."""
    from .alembic import _alembic

    _alembic()
    n = {"strands": 0, "chunks": 0}

    def parts():
        for start, groom in chunks:  # over the chunks
            yield _values(groom, start, base=False)
            n["strands"] += groom.n_strands
            n["chunks"] += 1
            if progress is not None:
                progress(n["strands"], total)

    write_chunk_archive(tmp, parts())
    if not n["chunks"]:
        raise ValueError("chunk: the groom has no strands to write")
    return n["strands"], n["chunks"]


def write_chunk_archive(path, parts) -> None:
    """Chunks of one groom's values as one Ogawa archive, each written as it comes.

    ``/groom`` is the ``Xform`` of :func:`~hairvtk.io.alembic.write_groom_archive` (its user
    properties from the first chunk); chunk ``i`` is the linear ``OCurves``
    ``/groom/hair`` (the first), ``/groom/hair_1``, ... with the same widths
    and arbGeomParams, one sample each, set before the next chunk is made.
    Not atomic: :func:`write_chunked` writes it to a temporary path.

    Parameters
    ----------
    path : str or Path
        The archive to write.
    parts : iterable of dict
        Each chunk's :func:`~hairvtk.io.pipeline.groom_attributes` (no guides).
    """
    import imath
    from alembic3d import Abc, AbcGeom

    from .alembic import (
        ARB_PARAMS,
        GROOM_OBJECT,
        METERS_PER_UNIT,
        STRANDS_OBJECT,
        _array,
        _write_param,
        to_alembic_frame,
    )

    def write():  # every Alembic object let go inside, so the archive is complete after
        """Write every chunk, then let the archive go."""
        archive = Abc.OArchive(str(path), asOgawa=True)
        groom = None
        for i, values in enumerate(parts):  # over the chunks: each sample written, then let go
            if groom is None:
                groom = AbcGeom.OXform(archive.getTop(), GROOM_OBJECT)
                user = groom.getSchema().getUserProperties()
                for key in ("groom_version_major", "groom_version_minor"):
                    Abc.OInt16Property(user, key).setValue(int(values[key]))
                Abc.OStringProperty(user, "groom_tool").setValue(str(values["groom_tool"]))
            name = STRANDS_OBJECT if i == 0 else f"{STRANDS_OBJECT}_{i}"
            schema = AbcGeom.OCurves(groom, name, 0).getSchema()
            counts = np.asarray(values["counts"], np.int32)
            n_points = int(counts.sum())
            positions = imath.V3fArray(n_points)
            if n_points:
                to_alembic_frame(values["points"], out=np.asarray(positions),
                                 up_axis=values["up_axis"],
                                 meters_per_unit=float(values["meters_per_unit"]))
            scale = float(values["meters_per_unit"]) / METERS_PER_UNIT
            widths = np.broadcast_to(np.asarray(values["widths"].values, np.float32),
                                     (n_points,)) * scale
            for key in ARB_PARAMS:
                if key in values:
                    _write_param(schema, key, values[key].values, values[key].interpolation)
            held = _array(imath.FloatArray, widths, np.float32)
            schema.set(AbcGeom.OCurvesSchemaSample(
                positions, _array(imath.IntArray, counts, np.int32), AbcGeom.CurveType.kLinear,
                AbcGeom.CurvePeriodicity.kNonPeriodic,
                AbcGeom.OFloatGeomParamSample(held, AbcGeom.GeometryScope.kVertexScope),
                AbcGeom.OV2fGeomParamSample(), AbcGeom.ON3fGeomParamSample(),
                AbcGeom.BasisType.kNoBasis))
            del schema, positions, held, values

    write()
