"""Blender files: a groom as a ``.blend`` whose hair ``Curves`` object is attached to its base.

Written through Blender itself, the ``bpy`` module (``pip install
hairvtk[blender]``: Blender 5.0.1 built as a Python module, for Python 3.11).
``bpy`` pins numpy below 2, so it may live in a Python of its own: the file
is made by :mod:`hairvtk.io._blender_child` run by :func:`blender_python`
(this interpreter when it has ``bpy``, else the one named by the environment
variable ``HAIRVTK_BPY_PYTHON``), from arrays handed over in a temporary
``.npz``.

What the file holds, in Blender's frame (Z up, metres: a Y-up groom is
turned ``(x, y, z) -> (x, -z, y)`` and scaled by its metres per unit):

- ``Base``, a ``Mesh`` object: the groom's base with its UV map ``UVMap``;
- ``Hair``, a hair ``Curves`` object parented to it and attached as
  Blender's "Add Empty Hair" attaches one (``surface`` the base,
  ``surface_uv_map`` ``"UVMap"``), each curve's root UV in the
  ``surface_uv_coordinate`` curve attribute; poly curves through points on
  the groom's centrelines (every knot and knot span's middle, as the
  Alembic export's); ``radius`` per point (metres), ``strand_id`` and
  ``cluster_id`` per curve, ``guide`` where the groom has guides, and
  ``color`` / ``opacity`` where it has its own.

Blender's hair tools then work on it as on a groom made in Blender: Snap to
Nearest Surface, Deform Curves on Surface, the sculpt brushes.
"""

from __future__ import annotations

import importlib.util
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from .hair import HairFormatError

#: What to install for Blender files.
BLENDER_HINT = (".blend files need Blender's bpy: pip install hairvtk[blender] (bpy 5.0.1, "
                "Python 3.11), or set HAIRVTK_BPY_PYTHON to a Python that has bpy")
#: The environment variable naming a Python with ``bpy`` (when this one has none).
BPY_PYTHON = "HAIRVTK_BPY_PYTHON"
#: The base's UV map (Blender's default name).
UV_MAP = "UVMap"


def blender_python() -> str:
    """The Python that runs Blender: this one if it has ``bpy``, else ``$HAIRVTK_BPY_PYTHON``.

    Raises
    ------
    HairFormatError
        Neither has it (:data:`BLENDER_HINT`), or the variable names no program.
    """
    if importlib.util.find_spec("bpy") is not None:
        return sys.executable
    named = os.environ.get(BPY_PYTHON, "").strip()
    if not named:
        raise HairFormatError(BLENDER_HINT)
    found = shutil.which(named)
    if found is None:
        raise HairFormatError(f"{BPY_PYTHON} must name a Python that has bpy, got {named!r} "
                              f"(no such program)")
    return found


def to_blender_frame(points, *, up_axis: str, meters_per_unit: float) -> np.ndarray:
    """Points of a groom's frame in Blender's: Z up, metres, float32.

    Parameters
    ----------
    points : (n, 3) array_like
    up_axis : {"Y", "Z"}
    meters_per_unit : float

    Returns
    -------
    (n, 3) float32 ndarray

    Examples
    --------
    >>> to_blender_frame([[1.0, 2.0, 3.0]], up_axis="Y", meters_per_unit=0.01).tolist()
    [[0.009999999776482582, -0.029999999329447746, 0.019999999552965164]]
    """
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    scale = float(meters_per_unit)
    out = np.empty(points.shape, dtype=np.float32)
    if up_axis == "Y":  # (x, y, z) -> (x, -z, y)
        np.multiply(points[:, 0], scale, out=out[:, 0])
        np.multiply(points[:, 2], -scale, out=out[:, 1])
        np.multiply(points[:, 1], scale, out=out[:, 2])
    else:
        np.multiply(points, scale, out=out)
    return out


def base_with_uv(groom):
    """The base as triangles with one UV per point: ``(points, faces, uv)`` or ``None``.

    .. note:: A stand-in for the base mesh of ``hairvtk.io.pipeline.groom_attributes``
       (issue 33's USD part), to be replaced by it.
    """
    from ..mesh._vtk import vtk_to_numpy

    mesh = groom.base
    if mesh is None or not mesh.n_cells:
        return None
    triangles = mesh.triangulate()
    faces = vtk_to_numpy(triangles.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    uv = triangles.point_data.get("TCoords")
    if uv is None:
        return None
    return (np.asarray(triangles.points, dtype=np.float64), faces.astype(np.int32),
            np.asarray(uv, dtype=np.float32))


def blend_arrays(groom) -> dict:
    """What :mod:`hairvtk.io._blender_child` makes the file of (see the module text)."""
    from ..nurbs.cubic import quadratic_polyline
    from .usd import stage_axes

    up_axis, meters_per_unit = stage_axes(groom.metadata)
    counts = groom.strands.counts
    points, curve_counts = quadratic_polyline(groom.control_points, counts)
    radius = quadratic_polyline(np.asarray(groom.radius, dtype=np.float64), counts)[0]
    arrays = {"points": to_blender_frame(points, up_axis=up_axis, meters_per_unit=meters_per_unit),
              "counts": curve_counts.astype(np.int32), "uv_map": np.array(UV_MAP),
              "point:radius": (radius * meters_per_unit).astype(np.float32),
              "curve:strand_id": np.arange(groom.n_strands, dtype=np.int32),
              "curve:cluster_id": groom.cluster_ids.astype(np.int32)}
    data = groom.strands.curve_data
    if "guide" in data:
        arrays["curve:guide"] = np.asarray(data["guide"], dtype=np.int32)
    if groom.color is not None:
        color = np.clip(quadratic_polyline(np.asarray(groom.color, np.float64), counts)[0], 0, 1)
        opacity = (np.ones(len(color)) if groom.opacity is None else
                   np.clip(quadratic_polyline(np.asarray(groom.opacity, np.float64), counts)[0],
                           0, 1))
        arrays["point:color"] = np.column_stack([color, opacity]).astype(np.float32)
    if groom.opacity is not None:
        arrays["point:opacity"] = np.clip(quadratic_polyline(
            np.asarray(groom.opacity, np.float64), counts)[0], 0, 1).astype(np.float32)
    base = base_with_uv(groom)
    if base is not None and groom.root_uv is not None:
        base_points, faces, uv = base
        arrays["base_points"] = to_blender_frame(base_points, up_axis=up_axis,
                                                 meters_per_unit=meters_per_unit)
        arrays["base_faces"] = faces
        arrays["base_loop_uv"] = uv[faces.reshape(-1)]
        arrays["curve:surface_uv_coordinate"] = np.asarray(groom.root_uv, dtype=np.float32)
    return arrays


def write_blend(path, arrays: dict, *, python: str | None = None) -> Path:
    """Write ``arrays`` (:func:`blend_arrays`) as a ``.blend`` through Blender, atomically.

    Parameters
    ----------
    path : str or Path
    arrays : dict
    python : str, optional
        The Python with ``bpy`` (default: :func:`blender_python`).

    Returns
    -------
    Path
    """
    from .atomic import atomic_path, check_output_path

    try:
        python = python or blender_python()
    except HairFormatError as error:
        raise HairFormatError(f"cannot write {str(path)!r}: {error}") from None
    path = check_output_path(path, suffixes={".blend"})
    child = Path(__file__).with_name("_blender_child.py")
    with tempfile.TemporaryDirectory(prefix="hairvtk-blend-") as folder:
        source = Path(folder) / "arrays.npz"
        np.savez(source, **arrays)
        with atomic_path(path) as tmp:
            done = subprocess.run([python, str(child), str(source), str(tmp)],
                                  capture_output=True, text=True, errors="replace")
            if done.returncode != 0:
                lines = [line for line in done.stderr.splitlines() if line.strip()]
                raise OSError(f"Blender could not write {str(path)!r} (exit status "
                              f"{done.returncode}{': ' + lines[-1][:200] if lines else ''})")
    return path


def write_groom_blend(groom, path) -> Path:
    """A groom as a ``.blend``, its curves attached to its base (see the module text), atomically.

    Parameters
    ----------
    groom : hairvtk.Groom
    path : str or Path
        ``.blend``.

    Returns
    -------
    Path

    Raises
    ------
    HairFormatError
        No Python with ``bpy`` (:data:`BLENDER_HINT`).
    OSError
        Blender could not write the file (one line, its last message).
    """
    return write_blend(path, blend_arrays(groom))
