"""Hair files to hair files.

:func:`save_curves` writes :class:`~hairvtk.io.arrays.HairArrays` to any format
:func:`~hairvtk.io.load.load` reads, and :func:`convert` joins the two.

The strands are written as read (their points, not a resampled centreline),
so ``convert`` between any two formats keeps counts and float32 points; the
radius goes to each format's own field (``.hair`` thickness, USD ``widths``
as twice the radius, a ``radius`` array in ``.vtp``/``.vtk``/``.npz``), and
so do the strands' own colour and opacity (``.hair`` colour array, or the
header's default colour when every point has one colour, and transparency
``1 - opacity``; USD ``displayColor`` and ``displayOpacity``, ``constant``,
``uniform`` or ``vertex`` as the values vary; Alembic ``widths``, ``groom_color``
and the ``groom_*`` ids and root UVs of the curve data; ``color`` and ``opacity`` point
arrays in ``.vtp``/``.vtk``/``.npz``). ``.data`` keeps only the points.
TressFX's ``.tfx`` holds strands of one power-of-two point count: they are
resampled to it (``vertices_per_strand``, default 32), colours and UVs alike.
CT2Hair's ``.bin`` is read, not written.
"""

from __future__ import annotations

import io as _pyio
from pathlib import Path

import numpy as np

from ..groom.curves import COLOR, OPACITY
from .arrays import HairArrays, look_arrays
from .atomic import check_output_path, write_bytes_atomic
from .load import SAVE_SUFFIXES, read_curves


def curves_of_groom(groom) -> HairArrays:
    """A groom's strands (points, counts, radius, cluster ids) as :class:`HairArrays`.

    Parameters
    ----------
    groom : hairvtk.Groom
        A grown or loaded groom.

    Returns
    -------
    HairArrays
        Its points as float32, its counts, its radius (one for all or one per point), its
        point attributes but ``radius``, its ``cluster_id`` where it has one, and its metadata.
    """
    strands = groom.strands
    curve_data = {}
    ids = strands.curve_data.get("cluster_id")
    if ids is not None:
        curve_data["cluster_id"] = np.asarray(ids)
    point_data = {k: v for k, v in strands.point_data.items() if k != "radius"}
    return HairArrays(np.asarray(strands.points, dtype=np.float32), strands.counts,
                      np.asarray(groom.radius, dtype=np.float64), point_data, curve_data,
                      dict(groom.metadata))


def save_curves(hair: HairArrays, path, *, vertices_per_strand: int | None = None) -> Path:
    """Write strands to ``path``, atomically; the format follows the suffix.

    Parameters
    ----------
    hair : HairArrays
    path : str or Path
        ``.hair``, ``.data``, ``.vtp``, ``.vtk``, ``.usd``, ``.usda``, ``.usdc``, ``.abc``,
        ``.npz`` or ``.tfx``.
    vertices_per_strand : {4, 8, 16, 32, 64}, optional
        ``.tfx`` only: the points every strand is resampled to (default 32).

    Returns
    -------
    Path
    """
    path = check_output_path(path, suffixes=set(SAVE_SUFFIXES))
    suffix = path.suffix.lower()
    if vertices_per_strand is not None and suffix != ".tfx":
        raise ValueError(f"vertices_per_strand applies to .tfx files, not {suffix} "
                         f"({str(path)!r})")
    if suffix == ".tfx":
        return _save_tfx(hair, path, vertices_per_strand)
    radius = hair.radius
    n_points = len(hair.points)
    if radius is not None and np.ndim(radius) == 1 and len(radius) == len(hair.counts) != n_points:
        radius = np.repeat(radius, hair.counts)
    color, opacity = look_arrays(hair)
    if suffix == ".hair":
        from .hair import write_hair

        extra = {}
        if color is not None:  # one colour: the header's default colour, else per point
            extra["color"] = color
        if opacity is not None:  # transparency = 1 - opacity, a header default when uniform
            extra["transparency"] = 1.0 - np.asarray(opacity, dtype=np.float64)
        return write_hair(path, hair.points, counts=hair.counts,
                          thickness=1.0 if radius is None else _compact(radius),
                          info=str(hair.metadata.get("info", ""))[:87], **extra)
    if suffix == ".data":
        from .salon import write_salon

        return write_salon(path, hair.points, hair.counts)
    if suffix == ".npz":
        arrays = {"points": hair.points, "counts": hair.counts}
        if radius is not None:
            arrays["radius"] = np.asarray(radius)
        for key, values in {**hair.point_data, **hair.curve_data}.items():
            arrays.setdefault(key, np.asarray(values))
        for key in ("up_axis", "meters_per_unit"):  # a USD file's own frame, kept for the way back
            if key in hair.metadata:
                arrays.setdefault(key, np.asarray(hair.metadata[key]))
        buffer = _pyio.BytesIO()
        np.savez(buffer, **arrays)
        return write_bytes_atomic(path, buffer.getvalue())
    if suffix in (".vtp", ".vtk"):
        from ..mesh.polydata import polylines
        from .meshes import write_mesh

        point_data = dict(hair.point_data)
        if radius is not None:
            point_data["radius"] = np.broadcast_to(np.asarray(radius, np.float64), (n_points,))
        mesh = polylines(hair.points, hair.counts, point_data=point_data,
                         cell_data=hair.curve_data)
        for key in ("up_axis", "meters_per_unit"):  # a USD file's own frame, as field data
            if key in hair.metadata:
                mesh.field_data[key] = [hair.metadata[key]]
        return write_mesh(mesh, path)
    if suffix == ".abc":
        return _save_abc(hair, path, radius, color)
    from .usd_write import stage_axes, write_usd

    curve_data = {k: v for k, v in hair.curve_data.items() if k not in (COLOR, OPACITY)}
    up_axis, meters_per_unit = stage_axes(hair.metadata)  # the file's own, else hairvtk's (+y, cm)
    return write_usd(path, hair.points, hair.counts, up_axis=up_axis,
                     meters_per_unit=meters_per_unit,
                     radius=1.0 if radius is None else _compact(radius), curve_data=curve_data,
                     color=color, opacity=opacity)


def _save_tfx(hair: HairArrays, path, vertices_per_strand):
    """The strands as a TressFX file: colours (RGBA), UVs, strand UVs and thickness kept."""
    from .tressfx import DEFAULT_VERTICES, write_tfx

    color, opacity = look_arrays(hair)
    n_points = len(hair.points)
    rgba = None
    if color is not None or opacity is not None:
        rgba = np.ones((n_points, 4))
        if color is not None:
            rgba[:, :3] = np.broadcast_to(np.asarray(color, dtype=np.float64), (n_points, 3))
        if opacity is not None:
            rgba[:, 3] = np.broadcast_to(np.asarray(opacity, dtype=np.float64), (n_points,))
    uv = hair.point_data.get("uv")
    if uv is not None and np.shape(uv) != (n_points, 2):
        uv = None
    extra = {}
    for key in ("strand_uv", "thickness"):
        values = hair.curve_data.get(key)
        if values is not None and len(values) == len(hair.counts):
            extra[key] = values
    return write_tfx(path, hair.points, hair.counts,
                     vertices_per_strand=(DEFAULT_VERTICES if vertices_per_strand is None
                                          else vertices_per_strand),
                     vertex_uv=uv, vertex_color=rgba, **extra)


def _save_abc(hair, path, radius, color):
    """Strands as an Alembic groom, in Alembic's frame (Y up, centimetres).

    Written by :func:`hairvtk.io.alembic.write_abc`: the values a USD groom stage holds.
    """
    from .alembic import write_abc
    from .usd_write import stage_axes

    curve_data = {k: v for k, v in hair.curve_data.items() if k not in (COLOR, OPACITY)}
    up_axis, meters_per_unit = stage_axes(hair.metadata)
    return write_abc(path, hair.points, hair.counts, up_axis=up_axis,
                     meters_per_unit=meters_per_unit, radius=1.0 if radius is None else radius,
                     curve_data=curve_data, color=color, metadata=hair.metadata)


def _compact(radius):
    """A constant radius as one number (the formats' header default), else the array."""
    values = np.asarray(radius, dtype=np.float64)
    if values.ndim == 0 or (values.size and np.all(values == values.flat[0])):
        return float(values.flat[0]) if values.size else 1.0
    return values


def convert(source, target, *, max_memory: float | None = None,
            vertices_per_strand: int | None = None) -> Path:
    """Read any hair file and write it in the format of ``target``'s suffix.

    Parameters
    ----------
    source : str or Path
        A hair file :func:`read_curves` reads (``.hair``, ``.data``, ``.vtp``, ``.vtk``,
        ``.usd``/``.usda``/``.usdc``, ``.abc``, ``.npz``, ``.bin``, ``.tfx``).
    target : str or Path
        The file to write, one of the same suffixes but ``.bin`` (checked before reading).
    max_memory : float, optional
        Bytes the read may allocate (default: half the available memory).
    vertices_per_strand : {4, 8, 16, 32, 64}, optional
        A ``.tfx`` target's points per strand (default 32; checked before reading).

    Returns
    -------
    Path
        ``target``, written atomically.

    Examples
    --------
    >>> import tempfile, pathlib, numpy as np
    >>> from hairvtk.io.salon import write_salon
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> _ = write_salon(folder / "a.data", np.arange(18.0).reshape(6, 3), [3, 3])
    >>> out = convert(folder / "a.data", folder / "a.hair")
    >>> read_curves(out).counts.tolist()
    [3, 3]
    """
    target = check_output_path(target, suffixes=set(SAVE_SUFFIXES))
    if vertices_per_strand is not None:
        from .tressfx import check_vertices

        check_vertices(vertices_per_strand)
        if target.suffix.lower() != ".tfx":
            raise ValueError(f"vertices_per_strand applies to .tfx files, not "
                             f"{target.suffix.lower()} ({str(target)!r})")
    return save_curves(read_curves(source, max_memory=max_memory), target,
                       vertices_per_strand=vertices_per_strand)
