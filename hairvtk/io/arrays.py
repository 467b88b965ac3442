"""The readers' neutral result, :class:`HairArrays`, its memory guard and ``.npz`` files.

Every reader gives a :class:`HairArrays` (points, counts, optional radius,
named per-point and per-curve attributes, metadata); :func:`hairvtk.load`
turns it into a groom (:mod:`hairvtk.io.load`). The memory guard
(:func:`check_read_memory`) refuses a file whose header asks for more than
the limit before anything is allocated. :func:`save_arrays` and
:func:`load_arrays` carry the arrays through an ``.npz`` (a child reader's
answer, :mod:`hairvtk.io.sandbox`); :func:`read_npz` reads a hair ``.npz``.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..groom.curves import COLOR, OPACITY
from .errors import HairFormatError


@dataclasses.dataclass
class HairArrays:
    """Strands as a reader gives them, before they become a groom.

    Parameters
    ----------
    points : (n_points, 3) float32 ndarray
        Every strand's points, one strand after another.
    counts : (n_strands,) int64 ndarray
        Points per strand (they add up to ``n_points``).
    radius : float, (n_strands,) or (n_points,) ndarray, or None, default: None
        The file's radius (``None``: the file says none).
    point_data : dict of str to (n_points, ...) ndarray, default: {}
        Named per-point attributes (``color``, ``opacity``, ...).
    curve_data : dict of str to (n_strands, ...) ndarray, default: {}
        Named per-strand attributes.
    metadata : dict, default: {}
        ``source``, ``format``, and what the reader skipped or noted.
    """

    points: np.ndarray
    counts: np.ndarray
    radius: object = None
    point_data: dict = dataclasses.field(default_factory=dict)
    curve_data: dict = dataclasses.field(default_factory=dict)
    metadata: dict = dataclasses.field(default_factory=dict)

    @property
    def n_strands(self) -> int:
        """The number of strands (the length of ``counts``).

        Returns
        -------
        int
            ``len(counts)``, strands of fewer than two points included.
        """
        return len(self.counts)

    def without_short_strands(self) -> "HairArrays":
        """Strands of fewer than two points removed (vectorized), counted in ``skipped_roots``.

        Returns
        -------
        HairArrays
            ``self`` when every strand has two points or more; else a new one, its
            radius, point and curve data subset alike, ``metadata["skipped_roots"]``
            raised by the one-point strands and ``metadata["empty_strands"]`` by the
            empty ones.
        """
        keep = self.counts >= 2
        if keep.all():
            return self
        rows = np.repeat(keep, self.counts)
        radius = self.radius
        if isinstance(radius, np.ndarray) and radius.ndim == 1:
            radius = radius[rows] if len(radius) == len(self.points) else radius[keep]
        metadata = dict(self.metadata)
        metadata["skipped_roots"] = metadata.get("skipped_roots", 0) + int((self.counts == 1).sum())
        empty = int((self.counts == 0).sum())
        if empty:
            metadata["empty_strands"] = metadata.get("empty_strands", 0) + empty
        return HairArrays(self.points[rows], self.counts[keep], radius,
                          {k: v[rows] for k, v in self.point_data.items()},
                          {k: v[keep] for k, v in self.curve_data.items()}, metadata)


def look_arrays(hair) -> tuple:
    """The strands' own colour and opacity, from point or curve attributes ``color``, ``opacity``.

    Parameters
    ----------
    hair : HairArrays or hairvtk.groom.Curves

    Returns
    -------
    color : (3,) or (n_points, 3) float ndarray, or None
        One RGB triple when every point has the same colour, else one per
        point; 8-bit colours (``uint8``) are scaled to [0, 1]; the alpha of an
        RGBA array is the opacity when there is no ``opacity``.
    opacity : float, (n_points,) float ndarray, or None
        One number when every point has the same.
    """
    point_data, curve_data = hair.point_data, hair.curve_data
    counts = np.diff(hair.offsets) if hasattr(hair, "offsets") else hair.counts

    def per_point(name):
        """Attribute ``name`` with one row per point (a curve's repeated), or None.

        Parameters
        ----------
        name : str
            The attribute (``color`` or ``opacity``).

        Returns
        -------
        ndarray or None
            One row per point, or None when neither the points nor the curves have it.
        """
        if name in point_data:
            return np.asarray(point_data[name])
        if name in curve_data:
            values = np.asarray(curve_data[name])
            return values if len(values) == 0 else np.repeat(values, counts, axis=0)
        return None

    color, opacity = per_point(COLOR), per_point(OPACITY)
    if color is not None:
        scale = 255.0 if color.dtype == np.uint8 else 1.0
        if color.ndim == 2 and color.shape[1] == 4:  # RGBA
            if opacity is None:
                opacity = color[:, 3] / scale
            color = color[:, :3]
        if color.ndim != 2 or color.shape[1] != 3 or color.dtype.kind not in "fiu":
            color = None  # not a colour: left as an attribute
        else:
            color = _uniform(color) / scale if scale != 1.0 else _uniform(color)
    if opacity is not None:
        opacity = _uniform(opacity) if opacity.ndim == 1 and opacity.dtype.kind == "f" else None
        if isinstance(opacity, np.ndarray) and opacity.ndim == 0:
            opacity = float(opacity)
    return color, opacity


def _uniform(values):
    """``values[0]`` when every row is the same, else ``values``.

    A broadcast view is seen at once.
    """
    values = np.asarray(values)
    if len(values) == 0:
        return values
    if values.strides[0] == 0 or np.all(values == values[0]):
        return values[0].astype(np.float64)
    return values



# ---------------------------------------------------------------- the memory guard


def read_limit(max_memory: float | None = None) -> float:
    """Bytes a read may allocate: ``max_memory``, else half the available memory.

    Parameters
    ----------
    max_memory : float or None, default: None
        The limit in bytes (``--max-memory``); None: half the memory available now.

    Returns
    -------
    float
        The limit in bytes.
    """
    from ..groom.memory import available_memory

    return available_memory() / 2 if max_memory is None else float(max_memory)


def check_read_memory(path, need: float, *, max_memory: float | None = None) -> float:
    """Refuse to read ``path`` when its header asks for ``need`` bytes, over the limit.

    Parameters
    ----------
    path : str or Path
        The file, for the message.
    need : float
        The bytes the read would allocate, from the file's header.
    max_memory : float or None, default: None
        The limit in bytes (None: :func:`read_limit`'s half of the available memory).

    Returns
    -------
    float
        ``need``, when it is within the limit.

    Raises
    ------
    hairvtk.groom.MemoryLimitError
        Naming the file, the bytes its header asks for and the limit.
    """
    from ..groom.errors import MemoryLimitError

    limit = read_limit(max_memory)
    if need > limit:
        raise MemoryLimitError(
            f"{str(path)!r}: its header asks for about {need / 2**30:.3g} GiB, over the memory "
            f"limit of {limit / 2**30:.3g} GiB (max_memory / --max-memory)",
            need=int(need), limit=limit)
    return need



# ---------------------------------------------------------------- .npz


def save_arrays(hair: "HairArrays", out) -> None:
    """:class:`HairArrays` to an uncompressed ``.npz`` (the child's answer).

    Parameters
    ----------
    hair : HairArrays
        The arrays to write; the metadata is written as JSON (what JSON cannot hold as text).
    out : str, Path or file
        Where :func:`numpy.savez` writes (not atomically: the child writes a temporary file).
    """
    import json

    arrays = {"points": hair.points, "counts": hair.counts}
    if hair.radius is not None:
        arrays["radius"] = np.asarray(hair.radius)
    for prefix, data in (("point_data:", hair.point_data), ("curve_data:", hair.curve_data)):
        for key, values in data.items():
            arrays[prefix + key] = values
    arrays["metadata"] = np.array(json.dumps(hair.metadata, default=str))
    np.savez(out, **arrays)


def load_arrays(out) -> "HairArrays":
    """The :class:`HairArrays` :func:`save_arrays` wrote.

    Parameters
    ----------
    out : str, Path or file
        The ``.npz`` (pickled objects are refused).

    Returns
    -------
    HairArrays
        The arrays, a 0-d radius as a float.
    """
    import json

    with np.load(out, allow_pickle=False) as archive:
        arrays = {name: archive[name] for name in archive.files}
    radius = arrays.pop("radius", None)
    if radius is not None and radius.ndim == 0:
        radius = float(radius)
    data = {"point_data:": {}, "curve_data:": {}}
    for name, values in arrays.items():
        for prefix in data:
            if name.startswith(prefix):
                data[prefix][name[len(prefix):]] = values
    return HairArrays(arrays["points"], arrays["counts"], radius, data["point_data:"],
                      data["curve_data:"], json.loads(str(arrays["metadata"])))



def _animation_first_frame(points, arrays):
    """An animation's ``.npz`` (``hairvtk simulate``'s): its frame 0's points.

    The frames' own arrays are dropped (:func:`hairvtk.io.frames.read_animation` reads every frame).
    """
    for name in ("times", "fps", "guides", "guide_counts", "settings", "groom"):
        arrays.pop(name, None)
    return points[0] if len(points) else points.reshape(0, 3)


def read_npz(path, *, max_memory: float | None = None) -> HairArrays:
    """``points (n_points, 3)``, ``counts (n_strands,)`` and optional ``radius`` from a ``.npz``.

    Other arrays of ``n_points`` or ``n_strands`` rows are kept as point or
    curve attributes (``cluster_id`` among them). Pickled objects are refused.

    Parameters
    ----------
    path : str or Path
        The ``.npz``: ``points`` ``(n_points, 3)``, ``counts`` ``(n_strands,)``, optional
        ``radius`` (a number, one per strand or one per point), ``up_axis``,
        ``meters_per_unit``; an animation's ``.npz`` (``points`` ``(n_frames, n_points, 3)``
        with ``fps``) gives its frame 0.
    max_memory : float or None, default: None
        The memory guard's limit in bytes (None: half the available memory).

    Returns
    -------
    HairArrays
        The points as float32, counts as int64, the radius, the other arrays of ``n_points``
        or ``n_strands`` rows as attributes, ``up_axis`` and ``meters_per_unit`` in the metadata.

    Raises
    ------
    HairFormatError
        A damaged archive, a missing or badly shaped array, counts that do not add up, or a
        value that is not finite; the message names the file.
    hairvtk.groom.MemoryLimitError
        When the arrays' headers ask for more than the limit (before they are read).
    """
    where = repr(str(path))

    def bad(what):
        """The format error naming the file.

        Parameters
        ----------
        what : str
            What is wrong with it.

        Returns
        -------
        HairFormatError
            To raise.
        """
        return HairFormatError(f"{where} is not a valid hair .npz file: {what}")

    try:
        archive = np.load(path, allow_pickle=False)
    except Exception as error:  # zipfile and numpy raise many kinds on a damaged archive
        raise bad(f"{type(error).__name__}: {error}") from None
    if not isinstance(archive, np.lib.npyio.NpzFile):
        raise bad("it holds one array, not an archive of points and counts")
    with archive:
        names = set(archive.files)
        missing = {"points", "counts"} - names
        if missing:
            raise bad(f"it has no {' or '.join(sorted(missing))} array (it has "
                      f"{', '.join(sorted(names)) or 'none'})")
        need = 0
        for name in archive.files:  # the memory guard, from the arrays' headers
            try:
                with archive.zip.open(name + ".npy") as member:
                    version = np.lib.format.read_magic(member)
                    read_header = (np.lib.format.read_array_header_1_0 if version == (1, 0)
                                   else np.lib.format.read_array_header_2_0)
                    shape, _, dtype = read_header(member)
            except Exception as error:  # noqa: BLE001 - any damage is one line
                raise bad(f"array {name!r}: {type(error).__name__}: {error}") from None
            need += int(np.prod(shape, dtype=np.float64)) * max(dtype.itemsize, 4) * 2
        check_read_memory(path, need, max_memory=max_memory)
        arrays = {}
        for name in archive.files:
            try:
                arrays[name] = archive[name]
            except Exception as error:  # noqa: BLE001 - any damage is one line
                raise bad(f"array {name!r}: {type(error).__name__}: {error}") from None
    points, counts = arrays.pop("points"), arrays.pop("counts")
    if points.ndim == 3 and "fps" in arrays:
        points = _animation_first_frame(points, arrays)
    if points.ndim != 2 or points.shape[1:] != (3,) or points.dtype.kind not in "fiu":
        raise bad(f"points must be a (n_points, 3) number array, got {points.dtype} "
                  f"{points.shape}")
    if counts.ndim != 1 or (counts.size and counts.dtype.kind not in "iu"):
        raise bad(f"counts must be a 1-D integer array, got {counts.dtype} {counts.shape}")
    counts = counts.astype(np.int64)
    if counts.size and counts.min() < 0:
        raise bad(f"counts must be >= 0, got {int(counts.min())}")
    if int(counts.sum()) != len(points):
        raise bad(f"counts add up to {int(counts.sum())} points, points has {len(points)}")
    points = points.astype(np.float32, copy=False)
    check_finite(points, "points", bad)
    radius = arrays.pop("radius", None)
    if radius is not None:
        radius = np.asarray(radius, dtype=np.float64)
        if radius.ndim == 0:
            radius = float(radius)
        elif radius.shape not in ((len(points),), (len(counts),)):
            raise bad(f"radius must be a number, one per strand ({len(counts)}) or one per point "
                      f"({len(points)}), got shape {radius.shape}")
        check_radius(radius, bad)
    metadata = {}  # the up axis and unit a USD file said (save_curves keeps them)
    up = arrays.pop("up_axis", None)
    if up is not None:
        if up.ndim != 0 or str(up) not in ("Y", "Z"):
            raise bad(f"up_axis must be 'Y' or 'Z', got {up.tolist()!r}")
        metadata["up_axis"] = str(up)
    unit = arrays.pop("meters_per_unit", None)
    if unit is not None:
        if unit.ndim != 0 or unit.dtype.kind not in "fiu" or not np.isfinite(unit) or unit <= 0:
            raise bad(f"meters_per_unit must be a number > 0, got {unit.tolist()!r}")
        metadata["meters_per_unit"] = float(unit)
    point_data, curve_data = {}, {}
    for name, values in arrays.items():
        if values.ndim >= 1 and len(values) == len(points) and values.dtype.kind in "fiub":
            point_data[name] = values
        elif values.ndim >= 1 and len(values) == len(counts) and values.dtype.kind in "fiub":
            curve_data[name] = values
    return HairArrays(points, counts, radius, point_data, curve_data, metadata)


def check_finite(values, name, bad):
    """Refuse points with a NaN or infinite coordinate, naming the first such point.

    Parameters
    ----------
    values : numpy.ndarray, shape (n, ...)
        The values read, one row a point.
    name : str
        What the values are, for the message (``"points"``).
    bad : callable
        Makes the exception to raise from a message (the reader's format error).

    Raises
    ------
    Exception
        ``bad(message)`` when a value is not finite.
    """
    finite = np.isfinite(values)
    if not finite.all():
        index = int(np.argmax(~finite.reshape(len(values), -1).all(axis=1)))
        raise bad(f"{name} of point {index} is not finite ({values[index]})")


def check_radius(radius, bad):
    """Refuse radii that are not finite or not above zero.

    Parameters
    ----------
    radius : array_like
        The radii read (one per point or per strand).
    bad : callable
        Makes the exception to raise from a message (the reader's format error).

    Raises
    ------
    Exception
        ``bad(message)`` when a radius is NaN, infinite or at most zero.
    """
    values = np.asarray(radius, dtype=np.float64)
    if not np.all(np.isfinite(values)):
        raise bad("radius has NaN or infinite values")
    if values.size and values.min() <= 0:
        raise bad(f"radius must be > 0, got {float(values.min())}")

