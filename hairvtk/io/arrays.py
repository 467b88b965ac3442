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

    def span(self, start: int, stop: int) -> "HairArrays":
        """Strands ``start .. stop - 1`` (a contiguous run), their attributes alike.

        Parameters
        ----------
        start : int
            The first strand kept, ``0 <= start <= stop``.
        stop : int
            One past the last strand kept, ``stop <= n_strands``.

        Returns
        -------
        HairArrays
            Views of ``self``'s arrays (no copy); the radius, point and curve data
            sliced alike; the same metadata (a copy of the dict).
        """
        offsets = np.zeros(len(self.counts) + 1, dtype=np.int64)
        np.cumsum(self.counts, out=offsets[1:])
        first, last = int(offsets[start]), int(offsets[stop])
        radius = self.radius
        if isinstance(radius, np.ndarray) and radius.ndim == 1:
            radius = (radius[first:last] if len(radius) == len(self.points)
                      else radius[start:stop])
        return HairArrays(self.points[first:last], self.counts[start:stop], radius,
                          {k: v[first:last] for k, v in self.point_data.items()},
                          {k: v[start:stop] for k, v in self.curve_data.items()},
                          dict(self.metadata))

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



#: Arrays of a ``hairvtk simulate`` animation's ``.npz`` that are not the first frame's curves.
_ANIMATION_ONLY = ("times", "fps", "guides", "guide_counts", "settings", "groom")


def _animation_first_frame(points, arrays):
    """An animation's ``.npz`` (``hairvtk simulate``'s): its frame 0's points.

    The frames' own arrays are dropped (:func:`hairvtk.io.frames.read_animation` reads every frame).
    """
    for name in _ANIMATION_ONLY:
        arrays.pop(name, None)
    return points[0] if len(points) else points.reshape(0, 3)


def _npz_header(member):
    """``(shape, fortran_order, dtype)`` of an open ``.npy`` member, left at its data."""
    version = np.lib.format.read_magic(member)
    read_header = (np.lib.format.read_array_header_1_0 if version == (1, 0)
                   else np.lib.format.read_array_header_2_0)
    return read_header(member)


def _npz_rows(archive, name, first: int, count: int, row_shape: tuple) -> np.ndarray:
    """Rows ``first .. first + count - 1`` of an archive's array, read alone.

    The rows are ``row_shape`` each, counted from the start of the array's data (C order:
    an animation's points ``(n_frames, n_points, 3)`` read with ``row_shape=(3,)`` are its
    frame 0's). The member is read forward to the rows (a stored member is skipped, a
    compressed one decompressed in pieces), so what is held is the rows.
    """
    with archive.zip.open(name + ".npy") as member:
        shape, fortran, dtype = _npz_header(member)
        if fortran and len(shape) > 1:  # rows are not contiguous: the array whole, then its rows
            whole = archive[name].reshape((-1,) + row_shape)
            return np.array(whole[first:first + count])
        row = int(np.prod(row_shape, dtype=np.int64)) * dtype.itemsize
        out = np.empty((count,) + row_shape, dtype=dtype)
        member.seek(first * row, 1)
        view, done = memoryview(out.reshape(-1).view(np.uint8)), 0
        while done < view.nbytes:
            got = member.readinto(view[done:])
            if not got:
                raise ValueError(f"the array ends after {done} of {view.nbytes} bytes")
            done += got
    return out


def read_npz(path, *, max_memory: float | None = None, span=None) -> HairArrays:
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
    span : (int, int) or None, default: None
        Read only the file's strands ``start .. stop - 1`` (``counts`` whole, then only
        those strands' rows of the point and curve arrays, compressed or not): the same
        arrays, bit for bit, as the whole file's :meth:`HairArrays.span`.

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
        headers = {}
        for name in archive.files:  # the memory guard, from the arrays' headers
            try:
                with archive.zip.open(name + ".npy") as member:
                    headers[name] = _npz_header(member)
            except Exception as error:  # noqa: BLE001 - any damage is one line
                raise bad(f"array {name!r}: {type(error).__name__}: {error}") from None
        if span is None:
            need = sum(int(np.prod(shape, dtype=np.float64)) * max(dtype.itemsize, 4) * 2
                       for shape, _, dtype in headers.values())
            check_read_memory(path, need, max_memory=max_memory)
            arrays = {}
            for name in archive.files:
                try:
                    arrays[name] = archive[name]
                except Exception as error:  # noqa: BLE001 - any damage is one line
                    raise bad(f"array {name!r}: {type(error).__name__}: {error}") from None
        else:
            arrays = _npz_span(archive, headers, span, path, max_memory, bad)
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
    # the whole file's sizes say which arrays are per point and per strand (a span's may agree)
    n_points, n_strands = arrays.pop(_WHOLE, (len(points), len(counts)))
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
    for name, item in arrays.items():
        rows, values = item if isinstance(item, tuple) else (len(item) if item.ndim else 0, item)
        if values.ndim >= 1 and rows == n_points and values.dtype.kind in "fiub":
            point_data[name] = values
        elif values.ndim >= 1 and rows == n_strands and values.dtype.kind in "fiub":
            curve_data[name] = values
    return HairArrays(points, counts, radius, point_data, curve_data, metadata)


#: Key of the whole file's ``(n_points, n_strands)`` among a span's arrays (not an array name).
_WHOLE = ("whole",)


def _npz_span(archive, headers, span, path, max_memory, bad) -> dict:
    """The arrays of strands ``span = (start, stop)`` of a hair ``.npz`` (see :func:`read_npz`).

    ``counts`` is read whole; the point and curve arrays' rows of the span alone.
    """
    try:
        counts = archive["counts"]
    except Exception as error:  # noqa: BLE001 - any damage is one line
        raise bad(f"array 'counts': {type(error).__name__}: {error}") from None
    if counts.ndim != 1 or (counts.size and counts.dtype.kind not in "iu"):
        raise bad(f"counts must be a 1-D integer array, got {counts.dtype} {counts.shape}")
    counts = counts.astype(np.int64)
    if counts.size and counts.min() < 0:
        raise bad(f"counts must be >= 0, got {int(counts.min())}")
    start, stop = check_span(span, len(counts))
    shape, _, dtype = headers["points"]
    animation = len(shape) == 3 and "fps" in headers
    n_points = shape[1] if animation else (shape[0] if len(shape) else 0)
    if len(shape) != (3 if animation else 2) or shape[-1] != 3 or dtype.kind not in "fiu":
        raise bad(f"points must be a (n_points, 3) number array, got {dtype} {tuple(shape)}")
    if int(counts.sum()) != n_points:
        raise bad(f"counts add up to {int(counts.sum())} points, points has {n_points}")
    offsets = np.zeros(len(counts) + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    first, last = int(offsets[start]), int(offsets[stop])
    plan = {"points": (first, last - first, (3,))}
    for name, (shape, _, dtype) in headers.items():
        if name in ("points", "counts") or (animation and name in _ANIMATION_ONLY):
            continue
        if len(shape) and shape[0] == n_points and dtype.kind in "fiub":
            plan[name] = (first, last - first, tuple(shape[1:]))
        elif len(shape) and shape[0] == len(counts) and dtype.kind in "fiub":
            plan[name] = (start, stop - start, tuple(shape[1:]))
        elif len(shape) == 0 or name == "radius":  # scalars; a radius of a wrong shape, said
            plan[name] = None
    need = 8 * len(counts) + sum(
        (int(np.prod(headers[name][0], dtype=np.float64)) if rows is None else
         rows[1] * int(np.prod(rows[2], dtype=np.float64))) * max(headers[name][2].itemsize, 4) * 2
        for name, rows in plan.items())
    check_read_memory(path, need, max_memory=max_memory)
    arrays = {"counts": counts[start:stop], _WHOLE: (n_points, len(counts))}
    for name, rows in plan.items():
        try:
            values = archive[name] if rows is None else _npz_rows(archive, name, *rows)
        except Exception as error:  # noqa: BLE001 - any damage is one line
            raise bad(f"array {name!r}: {type(error).__name__}: {error}") from None
        whole_rows = headers[name][0][0] if len(headers[name][0]) else None
        arrays[name] = values if name in ("points", "radius") or rows is None else (
            whole_rows, values)
    return arrays


def read_npz_counts(path, *, max_memory: float | None = None) -> np.ndarray:
    """A hair ``.npz``'s ``counts``, checked against its points' header (the points unread).

    Parameters
    ----------
    path : str or Path
        The ``.npz`` (see :func:`read_npz`).
    max_memory : float or None, default: None
        The memory guard's limit in bytes (None: half the available memory).

    Returns
    -------
    (n_strands,) int64 ndarray
        Points per strand, as :func:`read_npz` reads them.

    Raises
    ------
    HairFormatError
        As :func:`read_npz`.
    """
    read_npz(path, max_memory=max_memory, span=(0, 0))  # the archive and its arrays, checked
    with np.load(path, allow_pickle=False) as archive:
        return archive["counts"].astype(np.int64)


def check_span(span, n_strands: int) -> tuple:
    """``span = (start, stop)`` checked against a file's ``n_strands``: ``(start, stop)``.

    Parameters
    ----------
    span : (int, int)
        The first strand and one past the last, ``0 <= start <= stop <= n_strands``.
    n_strands : int
        The strands there are.

    Returns
    -------
    (int, int)
        ``span`` as two ints.

    Raises
    ------
    ValueError
        ``span must be (start, stop) with 0 <= start <= stop <= N, got ...``: one line
        naming the parameter and the value.
    """
    try:
        start, stop = span
        ok = all(isinstance(v, (int, np.integer)) and not isinstance(v, bool)
                 for v in (start, stop)) and 0 <= start <= stop <= n_strands
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise ValueError(f"span must be (start, stop) with 0 <= start <= stop <= {n_strands} "
                         f"(the file's strands), got {span!r}")
    return int(start), int(stop)


def span_parts(sizes, radius, span) -> tuple:
    """Which parts of a file (prims, objects) hold strands ``span``, and which of their rows.

    Parameters
    ----------
    sizes : list of int
        Strands in each part, in the file's order.
    radius : list of bool
        Whether each part has its own radius. When some have and some have not, the
        others get the median radius of all of them: every part is then read whole.
    span : (int, int)
        ``(start, stop)`` of the whole file's strands (:func:`check_span`).

    Returns
    -------
    start, stop : int
        ``span``, checked.
    first : int
        The first strand of the parts read (``span`` is ``start - first`` on in them).
    picks : list of (int, (int, int) or None)
        Each part to read and its rows ``(a, b)``, or None for the whole part.
    """
    ends = np.cumsum(sizes)
    start, stop = check_span(span, int(ends[-1]))
    if len(set(radius)) > 1:  # every part whole (the median radius of all), then the span
        return start, stop, 0, [(i, None) for i in range(len(sizes))]
    low = min(int(np.searchsorted(ends, start, side="right")), len(ends) - 1)
    high = max(low, int(np.searchsorted(ends, stop, side="left")))
    picks = []
    for i in range(low, high + 1):  # a few parts, each's rows of the span
        begin = int(ends[i - 1]) if i else 0
        a = max(start, begin) - begin
        picks.append((i, (a, max(a, min(stop, int(ends[i])) - begin))))
    return start, stop, start, picks


def join_parts(parts) -> tuple:
    """The parts' points, counts and radius as one groom's, in order.

    Parameters
    ----------
    parts : list of tuple
        Each ``(points, counts, radius, ...)``: ``(k, 3)`` points, its curves' counts and
        its ``(k,)`` radius or None.

    Returns
    -------
    points : (n, 3) float32 ndarray
    counts : (n_curves,) ndarray
    radius : (n,) ndarray or None
        None when no part has one; a part without one gets the median radius of the
        others' points.
    """
    points = np.concatenate([p for p, *_ in parts]).astype(np.float32)
    counts = np.concatenate([c for _, c, *_ in parts])
    radii = [r for _, _, r, *_ in parts]
    if all(r is None for r in radii):
        return points, counts, None
    fill = (float(np.median(np.concatenate([r for r in radii if r is not None])))
            if any(r is None for r in radii) else None)
    radius = np.concatenate([r if r is not None else np.full(int(c.sum()), fill)
                             for _, c, r, *_ in parts])
    return points, counts, radius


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

