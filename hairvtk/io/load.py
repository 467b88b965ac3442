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


def read_curves(path, *, max_memory: float | None = None, span=None) -> HairArrays:
    """The strands of any hair file :func:`load` reads, as :class:`HairArrays`.

    Parameters
    ----------
    path : str or Path
        ``.hair``, ``.data``, ``.vtp``, ``.vtk``, ``.usd``, ``.usda``,
        ``.usdc``, ``.abc``, ``.npz``, ``.bin`` or ``.tfx``.
    max_memory : float, optional
        Bytes the read may allocate (default: half the available memory).
    span : (int, int), optional
        Only strands ``start .. stop - 1`` of the whole read's (strands of
        fewer than two points left out first): the very arrays, bit for bit,
        of ``read_curves(path).span(start, stop)``. The formats of
        :data:`SPAN_SUFFIXES` read the strands' counts (:func:`strand_counts`)
        and then those strands alone; the others are read whole and cut.

    Returns
    -------
    HairArrays
        Strands of fewer than two points are removed and counted in
        ``metadata["skipped_roots"]`` (the whole file's, with a span too).

    Raises
    ------
    HairFormatError
        One line naming the file and the fault.
    ValueError
        A ``span`` that is not ``(start, stop)`` with ``0 <= start <= stop <=``
        the file's strands (one line naming ``span`` and the value).
    """
    if span is not None:
        return _read_span(path, span, max_memory)[0]
    path = _check_input(path)
    return _described(_read(path, None, max_memory), path).without_short_strands()


def _described(hair: HairArrays, path) -> HairArrays:
    hair.metadata.setdefault("source", str(path))
    hair.metadata.setdefault("format", LOAD_SUFFIXES[_suffix(path)])
    return hair


def _read(path, span, max_memory) -> HairArrays:
    """The reader of ``path``'s format: the file's strands (``span``: the file's ``(lo, hi)``).

    Formats outside :data:`SPAN_SUFFIXES` take no span.
    """
    suffix = _suffix(path)
    if suffix == ".hair":
        hair = _read_hair(path, max_memory, span)
    elif suffix == ".data":
        hair = _read_salon(path, max_memory)
    elif suffix == ".npz":
        hair = read_npz(path, max_memory=max_memory, span=span)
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
        from .alembic_read import read_abc_curves

        hair = read_abc_curves(path, max_memory=max_memory, span=span)
    else:
        from .usd import read_usd_curves

        hair = read_usd_curves(path, max_memory=max_memory, span=span)
    return hair


def _file_counts(path, max_memory) -> np.ndarray:
    """Points per strand as the format's reader gives them (before short strands are dropped)."""
    suffix = _suffix(path)
    if suffix == ".hair":
        from .hair import read_hair_arrays

        return read_hair_arrays(path, max_memory=max_memory, span=(0, 0))[1]["counts"]
    if suffix == ".npz":
        from .arrays import read_npz_counts

        return read_npz_counts(path, max_memory=max_memory)
    if suffix == ".abc":
        from .alembic_read import read_abc_counts

        return read_abc_counts(path, max_memory=max_memory)
    from .usd import read_usd_counts

    return read_usd_counts(path, max_memory=max_memory)


def strand_counts(path, *, max_memory: float | None = None) -> np.ndarray:
    """Points per strand of the groom :func:`load` makes of ``path``, its points unread.

    What a worker learns before it reads its span (``load(path, span=...)``):
    ``len(strand_counts(path))`` is the groom's strand count.

    Parameters
    ----------
    path : str or Path
        A hair file (:data:`LOAD_SUFFIXES`).
    max_memory : float, optional
        Bytes the read may allocate (default: half the available memory).

    Returns
    -------
    (n_strands,) int64 ndarray
        The strands' point counts (cubic curves' after their evaluation), strands of
        fewer than two points left out. The formats of :data:`SPAN_SUFFIXES` read their
        counts alone (``.hair``: the header and segments; ``.npz``: ``counts``; USD and
        Alembic: every curves prim's vertex counts); the others are read whole.

    Raises
    ------
    HairFormatError
        One line naming the file and the fault.
    """
    path = _check_input(path)
    if _suffix(path) not in SPAN_SUFFIXES:
        return read_curves(path, max_memory=max_memory).counts
    counts = np.asarray(_file_counts(path, max_memory), dtype=np.int64)
    return counts[counts >= 2]


def _read_span(path, span, max_memory, counts=None):
    """``(the span's arrays, the groom's counts, a reader of file strands lo .. hi, their number)``.

    See :func:`read_curves`; the reader takes the file's own strand numbers (short strands
    included) and gives them with the short strands dropped. ``counts``: the file's counts
    (:func:`_file_counts`), when known.
    """
    from .arrays import check_span

    path = _check_input(path)
    if _suffix(path) in SPAN_SUFFIXES:
        if counts is None:
            counts = np.asarray(_file_counts(path, max_memory), dtype=np.int64)

        def block(lo, hi):
            return _described(_read(path, (lo, hi), max_memory), path)
    else:
        whole = _described(_read(path, None, max_memory), path)
        counts, block = whole.counts, whole.span
    kept = np.flatnonzero(counts >= 2)
    start, stop = check_span(span, len(kept))
    lo, hi = (int(kept[start]), int(kept[stop - 1]) + 1) if stop > start else (0, 0)
    hair = block(lo, hi)
    metadata = dict(hair.metadata)  # the whole file's skipped strands, as its whole read says
    if len(kept) < len(counts):
        ones, empty = int((counts == 1).sum()), int((counts == 0).sum())
        metadata["skipped_roots"] = metadata.get("skipped_roots", 0) + ones
        if empty:
            metadata["empty_strands"] = metadata.get("empty_strands", 0) + empty
    hair = hair.without_short_strands()
    hair.metadata = metadata
    return hair, counts[kept], lambda lo, hi: block(lo, hi).without_short_strands(), len(counts)


#: Suffixes whose readers read a span of strands alone (:func:`load` ``span=``): the header
#: and counts, then the span's bytes (``.hair``, ``.npz``) or the curves prims that hold it
#: (USD, Alembic). The others (text and VTK formats, ``.data``, ``.bin``, ``.tfx``) are read
#: whole and then cut.
SPAN_SUFFIXES = (".hair", ".npz", ".usd", ".usda", ".usdc", ".abc")
#: Strands read at a time when a span's default radius needs the whole file's bounds.
BOUNDS_BLOCK = 1 << 16


def _read_hair(path, max_memory, span=None) -> HairArrays:
    from .hair import read_hair_arrays

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", HairFormatWarning)
        arrays, header = read_hair_arrays(path, max_memory=max_memory, span=span)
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
         samples_around: int = 20, keep_points: bool = True, span=None):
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
    span : (int, int), optional
        Only strands ``start .. stop - 1`` of the groom (what a render
        worker holds, :mod:`hairvtk.sweep.composite`): the same strands, bit
        for bit, as ``load(path)``'s, and the same tessellation (the default
        ``samples_along`` and radius are the whole file's). The file's
        strand counts are read first (:func:`strand_counts`), then the span
        alone where the format allows it (:data:`SPAN_SUFFIXES`); the others
        are read whole and cut. A file without a radius of its own is read
        once more in blocks of :data:`BOUNDS_BLOCK` strands for its bounding
        box (the default radius). A named ``base`` is fitted to all the
        roots, so it is refused with a span.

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
    ValueError
        A ``span`` outside the groom's strands, or a span with a named ``base``
        (one line naming the parameter and the value).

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
    if span is not None:
        return _load_span(path, span, base=base, radius=radius, through_points=through_points,
                          max_memory=max_memory, samples_along=samples_along,
                          samples_around=samples_around, keep_points=keep_points)
    hair = read_curves(path, max_memory=max_memory)
    groom = groom_from_arrays(hair, base=base, radius=radius, through_points=through_points,
                              samples_along=samples_along, samples_around=samples_around)
    del hair  # the file's own arrays
    return groom if keep_points else control_points_only(groom)


def load_chunk(path, k: int, n_chunks: int, **options) -> tuple:
    """Chunk ``k`` of ``n_chunks`` of a file's groom, read alone: what a render worker holds.

    The file's strand counts are read (:func:`strand_counts`), then strands
    ``[k n / n_chunks, (k + 1) n / n_chunks)`` of its ``n`` (:func:`load` with ``span``).

    Parameters
    ----------
    path : str or Path
        A hair file (:data:`LOAD_SUFFIXES`; read in part for :data:`SPAN_SUFFIXES`).
    k : int
        The chunk, ``0 <= k < n_chunks``.
    n_chunks : int
        Chunks the groom is split into, at least 1.
    **options
        Keywords of :func:`load` (not ``span``).

    Returns
    -------
    groom : hairvtk.Groom
        The chunk's strands, bit for bit those of ``load(path, **options)``.
    start, stop : int
        The chunk's strands in the whole groom.
    n : int
        The whole groom's strands.

    Raises
    ------
    ValueError
        ``n_chunks`` below 1, or ``k`` outside ``[0, n_chunks)`` (one line naming it).
    """
    from .._checks import check_int

    n_chunks = check_int(n_chunks, "n_chunks", minimum=1)
    k = check_int(k, "k", minimum=0, maximum=n_chunks - 1)
    path = _check_input(path)
    counts = None
    if _suffix(path) in SPAN_SUFFIXES:
        counts = np.asarray(_file_counts(path, options.get("max_memory")), dtype=np.int64)
        n = int((counts >= 2).sum())
    else:
        n = len(strand_counts(path, max_memory=options.get("max_memory")))
    start, stop = k * n // n_chunks, (k + 1) * n // n_chunks
    return _load_span(path, (start, stop), counts=counts, **options), start, stop, n


def _load_span(path, span, *, base=None, radius=None, through_points=True, max_memory=None,
               samples_along=None, samples_around=20, keep_points=True, counts=None):
    """:func:`load` of strands ``span`` alone, with the whole groom's defaults."""
    from ..groom.tubes import own_samples_along

    if isinstance(base, str) and base in BASES:
        raise ValueError(f"span: a named base is fitted to every root of the file, so a span "
                         f"is read with base=None or a mesh, got base={base!r} with "
                         f"span={span!r}")
    hair, counts, block, n = _read_span(path, span, max_memory, counts)
    if samples_along is None:
        samples_along = own_samples_along(counts)  # the whole file's longest strand
    default = radius is None and hair.radius is None
    if default:  # the whole file's bounding box, a block of strands at a time
        low = high = None
        for lo in range(0, n, BOUNDS_BLOCK):
            points = block(lo, min(lo + BOUNDS_BLOCK, n)).points
            if len(points):
                low = points.min(axis=0) if low is None else np.minimum(low, points.min(axis=0))
                high = points.max(axis=0) if high is None else np.maximum(high, points.max(axis=0))
        radius = 1.0 if low is None else _diagonal_radius(low, high)
    groom = groom_from_arrays(hair, base=base, radius=radius, through_points=through_points,
                              samples_along=samples_along, samples_around=samples_around)
    if default:
        groom.metadata["radius_source"] = _DEFAULT_SOURCE
    del hair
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
        metadata["radius_source"] = _DEFAULT_SOURCE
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


_DEFAULT_SOURCE = f"default: {DEFAULT_RADIUS_FRACTION:g} of the bounding box's diagonal"


def _default_radius(points) -> float:
    if len(points) == 0:
        return 1.0
    return _diagonal_radius(points.min(axis=0), points.max(axis=0))


def _diagonal_radius(low, high) -> float:
    """:data:`DEFAULT_RADIUS_FRACTION` of the diagonal from ``low`` to ``high`` (1 when flat)."""
    diagonal = float(np.linalg.norm(high.astype(np.float64) - low.astype(np.float64)))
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
