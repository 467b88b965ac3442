"""``hairvtk.load(path)``: any hair file as a :class:`~hairvtk.Groom`.

Every reader gives the same neutral result, :class:`HairArrays` (points,
counts, optional radius, named per-point and per-curve attributes, metadata),
and :func:`load` turns it into a groom through :meth:`hairvtk.Groom.from_curves`.
:func:`save_curves` writes the same arrays to any of the formats, so
``hairvtk convert`` is :func:`read_curves` then :func:`save_curves`.

This module is the dispatch: the suffix table (:data:`LOAD_SUFFIXES`),
:func:`read_curves` and :func:`load`. The neutral arrays, their memory
guard and ``.npz`` are in :mod:`hairvtk.io.arrays`; VTK's polylines and
their header checks in :mod:`hairvtk.io.vtk_lines`; the child process that
runs a reader which can crash in :mod:`hairvtk.io.sandbox`.

=================== ==============================================================
suffix              reader
=================== ==============================================================
``.hair``           :func:`hairvtk.io.hair.read_hair_arrays` (Cem Yuksel's format)
``.data``           :func:`hairvtk.io.salon.read_salon_arrays` (USC-HairSalon)
``.vtp``, ``.vtk``  VTK polylines (line cells), through VTK's readers
``.usd[a|c]``       every ``BasisCurves`` prim (:mod:`hairvtk.io.usd`, needs usd-core)
``.abc``            every ``Curves`` object (:mod:`hairvtk.io.alembic`, needs alembic3d)
``.npz``            ``points``, ``counts`` and optional ``radius``
``.bin``            :func:`hairvtk.io.ct2hair.read_ct2hair_arrays` (CT2Hair; read only)
``.tfx``            :func:`hairvtk.io.tressfx.read_tfx_arrays` (AMD TressFX 4)
=================== ==============================================================

The memory guard (:func:`~hairvtk.io.arrays.check_read_memory`) refuses a
file whose header asks for more than the limit before anything is allocated.
"""

from __future__ import annotations

import os
import warnings
from pathlib import Path

import numpy as np

from ..groom.curves import COLOR, OPACITY
from ..groom.params import BASES
from .arrays import HairArrays, look_arrays, read_limit, read_npz
from .errors import HairFormatError, HairFormatWarning

#: Suffixes :func:`load` reads, and the name of each format.
LOAD_SUFFIXES = {".hair": "Cem Yuksel's .hair", ".data": "USC-HairSalon .data",
                 ".vtp": "VTK XML polylines", ".vtk": "legacy VTK polylines",
                 ".usd": "USD", ".usda": "USD (text)", ".usdc": "USD (crate)",
                 ".abc": "Alembic", ".npz": "numpy .npz", ".bin": "CT2Hair .bin",
                 ".tfx": "TressFX .tfx"}
#: Suffixes :func:`save_curves` writes (CT2Hair's ``.bin`` is read only).
SAVE_SUFFIXES = tuple(suffix for suffix in LOAD_SUFFIXES if suffix != ".bin")
#: Without a radius in the file or from the caller: this fraction of the bounding box's diagonal.
DEFAULT_RADIUS_FRACTION = 1e-3


# ---------------------------------------------------------------- readers


def _suffix(path) -> str:
    return Path(path).suffix.lower()


def _check_input(path) -> Path:
    if not isinstance(path, (str, os.PathLike)) or not str(path):
        raise HairFormatError(f"a hair file must be a path, got {path!r}")
    path = Path(path)
    suffix = _suffix(path)
    if suffix not in LOAD_SUFFIXES:
        raise HairFormatError(f"{str(path)!r} is not a hair file hairvtk reads: unknown suffix "
                              f"{suffix or '(none)'!r} (expected one of "
                              f"{', '.join(LOAD_SUFFIXES)})")
    if not path.exists():
        raise HairFormatError(f"cannot read hair file {str(path)!r}: no such file")
    if not path.is_file():
        raise HairFormatError(f"cannot read hair file {str(path)!r}: not a file")
    return path


def read_curves(path, *, max_memory: float | None = None) -> HairArrays:
    """The strands of any hair file :func:`load` reads, as :class:`HairArrays`.

    Parameters
    ----------
    path : str or Path
        ``.hair``, ``.data``, ``.vtp``, ``.vtk``, ``.usd``, ``.usda``,
        ``.usdc`` or ``.npz``.
    max_memory : float, optional
        Bytes the read may allocate (default: half the available memory).

    Returns
    -------
    HairArrays
        Strands of fewer than two points are removed and counted in
        ``metadata["skipped_roots"]``.

    Raises
    ------
    HairFormatError
        One line naming the file and the fault.
    """
    path = _check_input(path)
    suffix = _suffix(path)
    if suffix == ".hair":
        hair = _read_hair(path, max_memory)
    elif suffix == ".data":
        hair = _read_salon(path, max_memory)
    elif suffix == ".npz":
        hair = read_npz(path, max_memory=max_memory)
    elif suffix == ".bin":
        from .ct2hair import read_ct2hair

        hair = read_ct2hair(path, max_memory=max_memory)
    elif suffix == ".tfx":
        from .tressfx import read_tfx

        hair = read_tfx(path, max_memory=max_memory)
    elif suffix == ".vtp":
        from .vtk_lines import read_polylines

        hair = read_polylines(path, max_memory=max_memory)
    elif suffix == ".vtk":  # VTK's legacy reader can crash on a damaged file: in a child
        from .sandbox import read_isolated

        hair = read_isolated("hairvtk.io.vtk_lines", "_read_polylines_child", path,
                             read_limit(max_memory), library="VTK")
    elif suffix == ".abc":
        from .alembic import read_abc_curves

        hair = read_abc_curves(path, max_memory=max_memory)
    else:
        from .usd import read_usd_curves

        hair = read_usd_curves(path, max_memory=max_memory)
    hair.metadata.setdefault("source", str(path))
    hair.metadata.setdefault("format", LOAD_SUFFIXES[suffix])
    return hair.without_short_strands()


def _read_hair(path, max_memory) -> HairArrays:
    from .hair import read_hair_arrays

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", HairFormatWarning)
        arrays, header = read_hair_arrays(path, max_memory=max_memory)
    for warning in caught:
        warnings.warn(str(warning.message), HairFormatWarning, stacklevel=3)
    thickness = arrays["thickness"]
    radius = thickness if thickness is not None else float(header["default_thickness"])
    point_data = {"thickness": thickness} if thickness is not None else {}
    n_points = len(arrays["points"])
    # the file's look: its colour array or the header's default colour (which every .hair
    # file has, as cyHairFile's readers use it), and opacity = 1 - transparency (float64:
    # 1 - (1 - t) gives the float32 transparency back exactly)
    color = arrays["color"]
    if color is None:
        color = np.broadcast_to(np.asarray(header["default_color"], np.float32), (n_points, 3))
    point_data[COLOR] = color
    transparency = arrays["transparency"]
    if transparency is not None:
        point_data[OPACITY] = 1.0 - transparency.astype(np.float64)
    elif header["default_transparency"] != 0:
        point_data[OPACITY] = np.broadcast_to(1.0 - np.float64(header["default_transparency"]),
                                              (n_points,))
    metadata = {"info": header["info"], "default_thickness": header["default_thickness"],
                "default_transparency": header["default_transparency"],
                "default_color": list(header["default_color"])}
    if header["trailing_bytes"]:
        metadata["trailing_bytes"] = header["trailing_bytes"]
    return HairArrays(arrays["points"], arrays["counts"], radius, point_data, {}, metadata)


def _read_salon(path, max_memory) -> HairArrays:
    from .salon import read_salon_arrays

    arrays, info = read_salon_arrays(path, max_memory=max_memory)
    metadata = {key: value for key, value in info.items() if value or key == "skipped_roots"}
    return HairArrays(arrays["points"], arrays["counts"], None, {}, {}, metadata)



# ---------------------------------------------------------------- load


def load(path, *, base=None, radius=None, through_points: bool = True,
         max_memory: float | None = None, samples_along: int | None = None,
         samples_around: int = 20, keep_points: bool = True):
    """Read a hair file as a :class:`~hairvtk.Groom`: every strand a twisted NURBS cylinder.

    Parameters
    ----------
    path : str or Path
        ``.hair`` (Cem Yuksel's format), ``.data`` (USC-HairSalon), ``.vtp``
        or ``.vtk`` (polylines), ``.usd``, ``.usda``, ``.usdc`` (every
        ``BasisCurves`` prim; needs ``pip install hairvtk[usd]``) or ``.npz``
        (``points``, ``counts``, optional ``radius``).
    base : {"plane", "sphere", "torus"}, mesh file path, or None, default: None
        The surface under the hair. ``None``: nothing is drawn under it and
        the statistics that need a base are absent.
    radius : float or array_like, optional
        Tube radius, overriding the file's (``.hair`` thickness, USD
        ``widths / 2``, a ``radius`` array). Files without one get
        :data:`DEFAULT_RADIUS_FRACTION` of their bounding box's diagonal.
    through_points : bool, default: True
        The centrelines pass through the file's points (``False``: the
        points are control points).
    max_memory : float, optional
        Bytes the read may allocate (default: half the available memory).
    samples_along : int, optional
        Samples along every tube. Default: the file's own detail, one per
        point of its longest strand and at least 20
        (:func:`hairvtk.groom.tubes.own_samples_along`): a file's strands are
        drawn through their own points, however tightly they curl. A number
        given wins (``--samples-along`` on the command line).
    samples_around : int, default: 20
        Samples around every tube.
    keep_points : bool, default: True
        ``False``, for a groom that is only drawn (``hairvtk render FILE``):
        with ``through_points``, the strands hold the centrelines' control
        points in place of the file's points (one array of points, not two:
        the same tubes, pictures and description; statistics and exports of
        such a groom see the control polygon).

    Returns
    -------
    hairvtk.Groom
        With ``metadata`` ``source``, ``format``, ``radius_source`` and what
        the reader skipped (``skipped_roots``). The file's own colour and
        opacity (``.hair`` colour array or header default colour, ``1 -``
        transparency; USD ``displayColor``, ``displayOpacity``; ``color``,
        ``opacity`` arrays of ``.vtp``, ``.vtk``, ``.npz``) are
        ``groom.color`` / ``groom.opacity`` (``strands.point_data["color"]``,
        ``["opacity"]``), which pictures use unless given a colour; its other
        attributes (USD primvars) are in ``groom.strands.point_data`` / ``curve_data``.

    Raises
    ------
    HairFormatError
        The file is missing, not a hair file, or damaged (one line naming it
        and the fault).

    Examples
    --------
    >>> import tempfile, pathlib, numpy as np
    >>> from hairvtk.io.hair import write_hair
    >>> path = write_hair(pathlib.Path(tempfile.mkdtemp()) / "two.hair",
    ...                   np.zeros((2, 4, 3)) + np.arange(4)[:, None], thickness=0.1)
    >>> groom = load(path)
    >>> groom.n_strands, groom.metadata["format"], groom.shape is None
    (2, "Cem Yuksel's .hair", True)
    """
    hair = read_curves(path, max_memory=max_memory)
    groom = groom_from_arrays(hair, base=base, radius=radius, through_points=through_points,
                              samples_along=samples_along, samples_around=samples_around)
    del hair  # the file's own arrays
    return groom if keep_points else control_points_only(groom)


def control_points_only(groom):
    """The same groom with its centrelines' control points as its points (the points dropped).

    A groom whose centrelines pass through its points (``through_points``)
    keeps both the points and the control points computed from them; for
    drawing, the control points are enough. The result has the same control
    points (the very array), per-strand data (roots, directions, from the
    points) and description, so the same tubes and pictures; its
    ``strands.points`` are the control polygon.

    Parameters
    ----------
    groom : hairvtk.Groom
        A loaded (or grown) groom.

    Returns
    -------
    hairvtk.Groom
        ``groom`` itself when its points are already control points, else the new groom
        (``through_points`` False, ``metadata["through_points"]`` True).
    """
    from ..groom.model import Groom

    if not groom.through_points:
        return groom
    control = groom.control_points
    metadata = dict(groom.metadata)
    # describe() names how the file's points were taken (passed through), as before
    metadata.setdefault("through_points", True)
    return Groom(groom.strands.replace(points=control), through_points=False, base=groom.shape,
                 params=groom.params, samples_along=groom.samples_along,
                 samples_around=groom.samples_around, rings=groom.rings, metadata=metadata)


def groom_from_arrays(hair: HairArrays, *, base=None, radius=None, through_points: bool = True,
                      samples_along: int | None = None, samples_around: int = 20):
    """A groom from :class:`HairArrays` (see :func:`load`).

    Parameters
    ----------
    hair : HairArrays
        What a reader gave; its point and curve attributes go to the groom's strands
        (``color`` and ``opacity``, clipped to [0, 1], are the groom's own look).
    base : {"plane", "sphere", "torus"}, mesh, mesh file path, or None, default: None
        The surface under the hair (a mesh file is read here).
    radius : float or array_like, optional
        Tube radius, overriding the file's; without either,
        :data:`DEFAULT_RADIUS_FRACTION` of the bounding box's diagonal.
    through_points : bool, default: True
        The centrelines pass through the points (``False``: they are control points).
    samples_along : int, optional
        Samples along every tube (default: the file's own detail, as for :func:`load`).
    samples_around : int, default: 20
        Samples around every tube.

    Returns
    -------
    hairvtk.Groom
        With ``metadata`` the reader's, and ``radius_source`` (``"given"``, ``"file"`` or
        the default).

    Raises
    ------
    HairFormatError
        Strands the groom refuses (the message names the file).
    hairvtk.groom.MemoryLimitError
        When the tubes would need more than the memory limit (naming the file).
    """
    from ..groom.errors import MemoryLimitError
    from ..groom.model import Groom

    where = repr(hair.metadata.get("source", "the curves"))
    metadata = dict(hair.metadata)
    if radius is not None:
        metadata["radius_source"] = "given"
    elif hair.radius is not None:
        radius = hair.radius
        metadata["radius_source"] = "file"
    else:
        radius = _default_radius(hair.points)
        metadata["radius_source"] = (f"default: {DEFAULT_RADIUS_FRACTION:g} of the bounding "
                                     f"box's diagonal")
    if np.ndim(radius) == 0:
        metadata["radius"] = float(radius)
        # one radius for every point as a read-only view: nothing per point is stored
        radius = np.broadcast_to(np.float64(radius), (len(hair.points),))
    cluster_ids = hair.curve_data.get("cluster_id")
    if cluster_ids is not None and (np.ndim(cluster_ids) != 1
                                    or cluster_ids.dtype.kind not in "iu"):
        cluster_ids = None
    # the file's own look; values outside [0, 1] (a high-dynamic-range displayColor) are clipped
    color, opacity = (None if v is None else np.clip(v, 0.0, 1.0) for v in look_arrays(hair))
    if base is not None and not hasattr(base, "faces") and not (isinstance(base, str)
                                                                and base in BASES):
        from ..mesh.bases import mesh_shape  # a mesh file, read here: the groom reads none

        base = mesh_shape(os.fspath(base) if isinstance(base, os.PathLike) else base)
    try:
        groom = Groom.from_curves(hair.points, hair.counts, radius=radius, base=base,
                                  cluster_ids=cluster_ids, through_points=through_points,
                                  samples_along=samples_along, samples_around=samples_around,
                                  metadata=metadata, color=color, opacity=opacity)
    except MemoryLimitError as error:
        raise MemoryLimitError(f"{where}: {error}", need=error.need, limit=error.limit) from None
    except (ValueError, TypeError) as error:
        if "base" in str(error) or isinstance(error, HairFormatError):
            raise
        raise HairFormatError(f"{where}: {error}") from None
    strands = groom.strands
    for key, values in hair.point_data.items():
        if key not in (COLOR, OPACITY):  # those are the groom's own, from look_arrays
            strands.point_data.setdefault(key, values)
    for key, values in hair.curve_data.items():
        if key not in (COLOR, OPACITY):
            strands.curve_data.setdefault(key, values)
    return groom


def _default_radius(points) -> float:
    if len(points) == 0:
        return 1.0
    diagonal = float(np.linalg.norm(points.max(axis=0).astype(np.float64)
                                    - points.min(axis=0).astype(np.float64)))
    return diagonal * DEFAULT_RADIUS_FRACTION if diagonal > 0 else 1.0


def is_hair_file(text) -> bool:
    """Whether ``text`` names a file by a suffix :func:`load` reads (the CLI's ``FILE``).

    Parameters
    ----------
    text : object
        A command-line text or a path; anything else is not a file name.

    Returns
    -------
    bool
        True when its suffix (any case) is one of :data:`LOAD_SUFFIXES`.

    Examples
    --------
    >>> is_hair_file("strands00001.data"), is_hair_file("fig13")
    (True, False)
    """
    return isinstance(text, (str, os.PathLike)) and _suffix(text) in LOAD_SUFFIXES
