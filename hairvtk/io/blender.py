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

- ``Base``, a ``Mesh`` object: the base as the USD stage has it, a vertex at
  every root its tessellation misses (:func:`hairvtk.groom.attach.mesh_through_roots`),
  with its UV map ``UVMap``;
- ``Hair``, a hair ``Curves`` object parented to it and attached as
  Blender's "Add Empty Hair" attaches one (``surface`` the base,
  ``surface_uv_map`` ``"UVMap"``), each curve's root UV in the
  ``surface_uv_coordinate`` curve attribute; poly curves through the points the
  USD and Alembic files hold (:func:`hairvtk.io.pipeline.groom_attributes`),
  ``radius`` per point (metres), ``rest_position``, the ids of
  :data:`CURVE_ATTRIBUTES` per curve (``groom_id``, ``groom_group_id``, ...),
  and ``color`` (RGBA) where the groom has its own.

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

from .errors import HairFormatError

#: What to install for Blender files.
BLENDER_HINT = (".blend files need Blender's bpy: pip install hairvtk[blender] (bpy 5.0.1, "
                "Python 3.11), or set HAIRVTK_BPY_PYTHON to a Python that has bpy")
#: The environment variable naming a Python with ``bpy`` (when this one has none).
BPY_PYTHON = "HAIRVTK_BPY_PYTHON"
#: The base's UV map (Blender's default name).
UV_MAP = "UVMap"


def blender_python() -> str:
    """The Python that runs Blender: this one if it has ``bpy``, else ``$HAIRVTK_BPY_PYTHON``.

    Returns
    -------
    str
        The program's path.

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


#: Curve attributes of the ``.blend`` from :func:`hairvtk.io.pipeline.groom_attributes`: the
#: names Blender's USD import gives the same values (uniform primvars become curve attributes).
CURVE_ATTRIBUTES = ("groom_id", "groom_group_id", "groom_guide", "guide", "cluster_id",
                    "groom_closest_guides", "groom_guide_weights")


def blend_arrays(groom) -> dict:
    """What :mod:`hairvtk.io._blender_child` makes the file of (see the module text).

    The values of :func:`hairvtk.io.pipeline.groom_attributes`, in Blender's frame.

    Parameters
    ----------
    groom : hairvtk.Groom

    Returns
    -------
    dict
        ``points``, ``counts``, ``uv_map``; ``point:NAME`` and ``curve:NAME``
        attributes; with a base, ``base_points``, ``base_faces``,
        ``base_loop_uv`` and ``curve:surface_uv_coordinate``.
    """
    from .pipeline import groom_attributes

    values = groom_attributes(groom)
    up_axis, meters_per_unit = values["up_axis"], float(values["meters_per_unit"])
    points = to_blender_frame(values["points"], up_axis=up_axis, meters_per_unit=meters_per_unit)
    n_points = len(points)
    widths = np.broadcast_to(np.asarray(values["widths"].values, np.float32), (n_points,))
    arrays = {"points": points, "counts": values["counts"].astype(np.int32),
              "uv_map": np.array(UV_MAP),
              "point:radius": (widths * (meters_per_unit / 2)).astype(np.float32),
              "point:rest_position": points}
    for key in CURVE_ATTRIBUTES:
        if key in values:
            column = values[key].values
            arrays[f"curve:{key}"] = (column.astype(np.int32) if column.ndim == 1 else
                                      column.astype(np.float32))  # Blender has no int triplets
    if "groom_color" in values:
        color = values["groom_color"].values
        opacity = (values["opacity"].values if "opacity" in values
                   else np.ones(n_points, np.float32))
        arrays["point:color"] = np.column_stack([color, opacity]).astype(np.float32)
    if "opacity" in values:
        arrays["point:opacity"] = values["opacity"].values.astype(np.float32)
    base = values["base"]
    if base is not None:  # the base through the roots: its point at a root's uv is the root
        faces = base["face_indices"].reshape(-1, 3)
        arrays["base_points"] = to_blender_frame(base["points"], up_axis=up_axis,
                                                 meters_per_unit=meters_per_unit)
        arrays["base_faces"] = faces.astype(np.int32)
        arrays["base_loop_uv"] = base["uv"][faces.reshape(-1)].astype(np.float32)
        arrays["curve:surface_uv_coordinate"] = values["groom_root_uv"].values.astype(np.float32)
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
