"""Cem Yuksel's ``.hair`` format: read and write, validated, at memory speed.

The format (https://www.cemyuksel.com/research/hairmodels/, ``cyHairFile.h``):
a 128-byte little-endian header

====== ======== =================================================
bytes  type     field
====== ======== =================================================
0-3    char[4]  ``"HAIR"``
4-7    uint32   hair (strand) count
8-11   uint32   point count (all strands)
12-15  uint32   bit flags: which arrays follow (segments 1, points 2,
                thickness 4, transparency 8, colour 16)
16-19  uint32   default segments (when there is no segments array)
20-23  float32  default thickness
24-27  float32  default transparency
28-39  float32  default colour (RGB)
40-127 char[88] file information
====== ======== =================================================

then, in the order of the bits, ``uint16`` segments per strand (its point
count minus one), ``float32`` xyz points, thickness, transparency and RGB
colour per point.

The reader follows ``cyHairFile::LoadFromFile`` where it is lenient: bytes
after the last array are ignored (with a :class:`HairFormatWarning`), flag
bits it does not know are ignored (a warning too: they name no array it
reads), a file of zero strands is a valid empty groom, and the info field
need not be NUL-terminated. It is strict where a read would be silently
wrong: a point count that disagrees with the segments (the reference reader
would index past its arrays), a file shorter than its header says, NaN or
infinite values, negative thickness, transparency outside ``[0, 1]``.

Every array is read with one ``readinto`` into a numpy buffer and viewed with
``np.frombuffer``-style casts: no Python loop over strands or points.
"""

from __future__ import annotations

import os
import struct
import warnings
from pathlib import Path

import numpy as np

from .atomic import check_output_path, write_bytes_atomic
from .errors import HairFormatError, HairFormatWarning

HAIR_HEADER = struct.Struct("<4sIIIIff3f88s")  # 128 bytes
#: Bits of the header's flags: which arrays follow the header, in this order.
HAIR_SEGMENTS, HAIR_POINTS, HAIR_THICKNESS, HAIR_TRANSPARENCY, HAIR_COLOR = (
    1 << i for i in range(5))
HAIR_FLAGS = HAIR_SEGMENTS | HAIR_POINTS | HAIR_THICKNESS | HAIR_TRANSPARENCY | HAIR_COLOR
#: Default colour written to ``.hair`` files (a mid brown).
HAIR_DEFAULT_COLOR = (0.45, 0.30, 0.18)
#: Bytes of the info field; the writer keeps one for the terminating NUL.
HAIR_INFO_SIZE = 88
#: The optional arrays: (key, flag bit, bytes per item, values per item, dtype), in file order.
HAIR_ARRAYS = (("segments", HAIR_SEGMENTS, 2, 1, "<u2"), ("points", HAIR_POINTS, 12, 3, "<f4"),
               ("thickness", HAIR_THICKNESS, 4, 1, "<f4"),
               ("transparency", HAIR_TRANSPARENCY, 4, 1, "<f4"),
               ("color", HAIR_COLOR, 12, 3, "<f4"))


def _per_point(value, name, n_points, width):
    """``None`` (a header default), or a finite float32 array of ``n_points`` rows."""
    array = np.asarray(value, dtype=np.float64)
    if array.ndim == 0 or (width == 3 and array.shape == (3,)):
        if not np.all(np.isfinite(array)):
            raise ValueError(f"{name} must be finite (no NaN or inf), got {array.tolist()}")
        return None
    if array.size != n_points * width:
        raise ValueError(f"{name} must be a number or one value per point ({n_points} points), "
                         f"got shape {array.shape}")
    array = array.reshape(n_points, width) if width == 3 else array.reshape(n_points)
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite (no NaN or inf)")
    return array.astype("<f4")


def write_hair(path, points, *, segments=None, counts=None, thickness=1.0, transparency=0.0,
               color=HAIR_DEFAULT_COLOR, info: str = "") -> Path:
    """Write strands as Cem Yuksel's HAIR file, atomically.

    Parameters
    ----------
    path : str or Path
        Destination ``.hair`` file.
    points : (n_hairs, n_points_per_hair, 3) or (n_points, 3) array_like
        Equal-length strands (then no segments array is written, the
        header's default segments say it), or all points one strand after
        another with ``segments`` or ``counts``.
    segments : (n_hairs,) array_like of int, optional
        Segments of each strand (its point count minus one), in ``[0, 65535]``.
    counts : (n_hairs,) array_like of int, optional
        Points of each strand (``segments + 1``); give one of the two.
        Strands of equal length are written without a segments array.
    thickness, transparency : float or (n_points,) array_like, default: 1.0, 0.0
        A header default, or one value per point. hairvtk writes the strand
        *radius* as the thickness (see :func:`read_hair_arrays`).
    color : (3,) or (n_points, 3) array_like, default: HAIR_DEFAULT_COLOR
    info : str, default: ""
        File information: at most 87 bytes of ASCII (longer is cut), always
        NUL-terminated.

    Returns
    -------
    Path

    Examples
    --------
    >>> import tempfile, pathlib, numpy as np
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "two.hair"
    >>> _ = write_hair(path, np.zeros((5, 3)), counts=[2, 3], thickness=0.05)
    >>> arrays, header = read_hair_arrays(path)
    >>> arrays["counts"].tolist(), bool(header["default_thickness"] == np.float32(0.05))
    ([2, 3], True)
    """
    path = check_output_path(path, suffixes={".hair"})
    points = np.asarray(points, dtype=np.float64)
    if segments is not None and counts is not None:
        raise ValueError("give segments or counts, not both")
    if counts is not None:
        counts = np.asarray(counts)
        if counts.ndim != 1 or (counts.size and counts.dtype.kind not in "iu"):
            raise ValueError(f"counts must be a 1-D integer array, got {counts.dtype} "
                             f"{counts.shape}")
        if counts.size and counts.min() < 1:
            raise ValueError(f"counts must be >= 1 (a .hair strand has a point), got "
                             f"{int(counts.min())}")
        segments = counts.astype(np.int64) - 1
    if segments is None:
        if points.ndim != 3 or points.shape[-1] != 3 or points.shape[1] < 1:
            raise ValueError(f"points must have shape (n_hairs, n_points_per_hair, 3) without "
                             f"segments, got {points.shape}")
        n_hairs, per_hair = points.shape[:2]
        if per_hair - 1 > 0xFFFF:
            raise ValueError(f"a .hair strand holds at most 65536 points, got {per_hair}")
        default_segments, segment_array = per_hair - 1, None
        points = points.reshape(-1, 3)
    else:
        segment_array = np.asarray(segments)
        if segment_array.ndim != 1 or (segment_array.size and segment_array.dtype.kind not in "iu"):
            raise ValueError(f"segments must be a 1-D integer array, got {segment_array.dtype} "
                             f"{segment_array.shape}")
        if segment_array.size and (segment_array.min() < 0 or segment_array.max() > 0xFFFF):
            raise ValueError(f"segments must be in [0, 65535] (a .hair strand holds at most "
                             f"65536 points), got [{int(segment_array.min())}, "
                             f"{int(segment_array.max())}]")
        n_hairs = segment_array.size
        if points.ndim != 2 or points.shape[-1] != 3:
            raise ValueError(f"points must have shape (n_points, 3) with segments, "
                             f"got {points.shape}")
        total = int(segment_array.sum()) + n_hairs
        if total != len(points):
            raise ValueError(f"segments add up to {total} points, got {len(points)} points")
        if n_hairs and np.all(segment_array == segment_array[0]):  # the header says it
            default_segments, segment_array = int(segment_array[0]), None
        else:
            default_segments, segment_array = 0, segment_array.astype("<u2")
    n_points = len(points)
    if n_hairs > 0xFFFFFFFF or n_points > 0xFFFFFFFF:
        raise ValueError(f"too many strands or points for a .hair file: {n_hairs}, {n_points}")
    if not np.all(np.isfinite(points)):
        raise ValueError("points must be finite (no NaN or inf)")
    thickness_array = _per_point(thickness, "thickness", n_points, 1)
    transparency_array = _per_point(transparency, "transparency", n_points, 1)
    color_array = _per_point(color, "color", n_points, 3)
    if np.any(np.asarray(thickness) < 0):
        raise ValueError("thickness must be >= 0")
    flags = HAIR_POINTS
    arrays = []
    if segment_array is not None:
        flags |= HAIR_SEGMENTS
        arrays.append(segment_array)
    arrays.append(points.astype("<f4"))
    for bit, array in ((HAIR_THICKNESS, thickness_array), (HAIR_TRANSPARENCY, transparency_array),
                       (HAIR_COLOR, color_array)):
        if array is not None:
            flags |= bit
            arrays.append(array)
    default_color = (np.asarray(color, dtype=float).reshape(-1, 3)[0] if color_array is None
                     else HAIR_DEFAULT_COLOR)
    info_bytes = info.encode("ascii", "replace")[:HAIR_INFO_SIZE - 1]
    header = HAIR_HEADER.pack(
        b"HAIR", n_hairs, n_points, flags, default_segments,
        float(thickness) if thickness_array is None else 1.0,
        float(transparency) if transparency_array is None else 0.0,
        *map(float, default_color),
        info_bytes,  # struct pads with NULs: always terminated
    )
    return write_bytes_atomic(path, header + b"".join(a.tobytes() for a in arrays))


def _where(path) -> str:
    return repr(str(path))


class BinaryReader:
    """A hair file open for reading, whose faults become one-line :class:`HairFormatError` errors.

    ``kind`` (``".hair"``, ``".data"``) names the format in the messages:
    ``cannot read .hair file 'x': ...`` for the system's errors, ``'x' is not
    a valid .hair file: ...`` for :meth:`bad`.

    Parameters
    ----------
    path : str or Path
        The file, opened by ``with`` (which gives the reader, its ``handle`` and ``size`` in
        bytes set).
    kind : str
        The format's name in the messages (``".hair"``, ``".data"``, ``".tfx"``).
    """

    def __init__(self, path, kind: str):
        self.path, self.kind, self.where = path, kind, _where(path)

    def bad(self, what) -> HairFormatError:
        """The error for a malformed file: ``what`` is wrong.

        Parameters
        ----------
        what : str
            What is wrong, as the end of the message.

        Returns
        -------
        HairFormatError
            ``'x' is not a valid KIND file: WHAT``, to raise.
        """
        return HairFormatError(f"{self.where} is not a valid {self.kind} file: {what}")

    def _cannot(self, error) -> HairFormatError:
        return HairFormatError(f"cannot read {self.kind} file {self.where}: "
                               f"{error.strerror or error}")

    def __enter__(self) -> "BinaryReader":
        try:
            self.handle = open(self.path, "rb")
        except OSError as error:
            raise self._cannot(error) from None
        try:
            self.size = os.fstat(self.handle.fileno()).st_size
        except OSError as error:
            self.handle.close()
            raise self._cannot(error) from None
        return self

    def __exit__(self, *exc):
        self.handle.close()

    def read(self, n: int) -> bytes:
        """Up to ``n`` bytes.

        Parameters
        ----------
        n : int
            How many bytes to read.

        Returns
        -------
        bytes
            The bytes read: fewer than ``n`` at the end of the file.

        Raises
        ------
        HairFormatError
            When the system cannot read the file.
        """
        try:
            return self.handle.read(n)
        except OSError as error:
            raise self._cannot(error) from None

    def read_header(self, n: int, what: str = "header") -> bytes:
        """The file's first ``n`` bytes, its fixed header (or strand count), whole.

        Parameters
        ----------
        n : int
            The header's size in bytes.
        what : str, default: "header"
            What the bytes are, in the message (``"strand count"``).

        Returns
        -------
        bytes
            ``n`` bytes.

        Raises
        ------
        HairFormatError
            ``'x' is not a valid KIND file: truncated: M bytes, shorter than the N-byte WHAT``
            when the file is shorter, or when the system cannot read it.
        """
        head = self.read(n)
        if len(head) < n:
            raise self.bad(f"truncated: {len(head)} bytes, shorter than the {n}-byte {what}")
        return head

    def readinto(self, array) -> int:
        """Fill ``array``'s bytes; returns the bytes read.

        Parameters
        ----------
        array : ndarray
            A C-contiguous array, filled from the file's next bytes.

        Returns
        -------
        int
            The bytes read: fewer than ``array.nbytes`` at the end of the file.

        Raises
        ------
        HairFormatError
            When the system cannot read the file.
        """
        try:
            return self.handle.readinto(memoryview(array).cast("B"))
        except OSError as error:
            raise self._cannot(error) from None


def read_hair_arrays(path, *, max_memory: float | None = None, span=None) -> tuple[dict, dict]:
    """The arrays and header of a ``.hair`` file, validated.

    Thickness is read as given; hairvtk takes it for the strand **radius**
    (the format says only "thickness"; hairvtk has always written the
    radius there, so its own files round-trip exactly, and renderers that
    read the format directly, such as Embree's hair tutorials, put it in the
    curve's radius). Give ``radius=`` to :func:`hairvtk.load` for files
    that hold diameters.

    Parameters
    ----------
    path : str or Path
    max_memory : float, optional
        Bytes the read may allocate; by default the loading memory guard's
        limit (half the available memory). Checked from the header, before
        any array is allocated.
    span : (int, int) or None, default: None
        Read only strands ``start .. stop - 1``: the header and the segments
        array (two bytes a strand), then only those strands' bytes of each
        per-point array (the file is seeked to them). The same arrays, bit
        for bit, as the whole file's rows; ``header`` is the whole file's.

    Returns
    -------
    arrays : dict
        ``counts (n_hairs,) int64`` points per strand, ``segments (n_hairs,)
        uint16`` (or ``None`` without a segments array), ``points (n_points, 3)
        float32``, and ``thickness``, ``transparency`` ``(n_points,) float32``
        and ``color (n_points, 3) float32`` (``None`` when absent).
    header : dict
        ``n_hairs``, ``n_points``, ``flags``, ``default_segments``,
        ``default_thickness``, ``default_transparency``, ``default_color``,
        ``info`` (text up to the first NUL), ``trailing_bytes`` and ``counts``
        (the whole file's points per strand, with a ``span`` too).

    Raises
    ------
    HairFormatError
        If the file cannot be read or is not a well-formed HAIR file (bad
        signature, truncated, counts that disagree with each other, no
        points, NaN or inf values, negative thickness, transparency outside
        ``[0, 1]``), naming the file and the fault.
    hairvtk.groom.MemoryLimitError
        If the header asks for more memory than ``max_memory``.
    """
    with BinaryReader(path, ".hair") as reader:
        where, bad, size = reader.where, reader.bad, reader.size
        head = reader.read_header(HAIR_HEADER.size)
        (signature, n_hairs, n_points, flags, default_segments, default_thickness,
         default_transparency, r, g, b, info) = HAIR_HEADER.unpack(head)
        if signature != b"HAIR":
            raise bad(f"signature {signature!r}, expected b'HAIR'")
        unknown = flags & ~HAIR_FLAGS
        if unknown:
            warnings.warn(f"{where}: ignoring unknown flag bits {unknown:#x} in flags {flags:#x} "
                          f"(as cyHairFile does)", HairFormatWarning, stacklevel=2)
            flags &= HAIR_FLAGS
        if n_hairs and not flags & HAIR_POINTS:
            raise bad(f"it has {n_hairs} hairs but no points array (flag bit 1 is not set)")
        if n_points < n_hairs:
            raise bad(f"{n_points} points cannot make {n_hairs} hairs (each has at least one)")
        items = {"segments": n_hairs}
        sizes = [(key, (n_hairs if key == "segments" else n_points) * nbytes)
                 for key, bit, nbytes, _, _ in HAIR_ARRAYS if flags & bit]
        expected = HAIR_HEADER.size + sum(n for _, n in sizes)
        if size < expected:
            raise bad(f"truncated: {size} bytes, but the header's {n_hairs} hairs and {n_points} "
                      f"points with flags {flags:#x} need {expected} bytes")
        if not flags & HAIR_SEGMENTS and n_points != n_hairs * (default_segments + 1):
            raise bad(f"{n_hairs} hairs of {default_segments} default segments need "
                      f"{n_hairs * (default_segments + 1)} points, the header says {n_points}")
        defaults = np.array([default_thickness, default_transparency, r, g, b])
        if not np.all(np.isfinite(defaults)):
            raise bad(f"the header's default values are not finite: {defaults.tolist()}")
        if default_thickness < 0:
            raise bad(f"the header's default thickness is negative ({default_thickness})")
        from .arrays import check_read_memory

        if span is None:
            check_read_memory(path, expected - HAIR_HEADER.size + 8 * n_hairs,
                              max_memory=max_memory)
            body = np.empty(expected - HAIR_HEADER.size, dtype=np.uint8)
            got = reader.readinto(body)
            if got != body.size:  # the file shrank while it was read
                raise bad(f"truncated: read {HAIR_HEADER.size + got} bytes of {expected}")
        else:
            arrays, counts = _read_hair_span(reader, span, flags, n_hairs, n_points,
                                             default_segments, max_memory)
    trailing = size - expected
    if trailing:
        warnings.warn(f"{where}: ignoring {trailing} trailing bytes after the arrays "
                      f"(as cyHairFile does)", HairFormatWarning, stacklevel=2)
    if span is None:
        arrays, offset = {}, 0
        for key, bit, nbytes, width, dtype in HAIR_ARRAYS:
            if not flags & bit:
                arrays[key] = None
                continue
            count = items.get(key, n_points)
            array = body[offset:offset + count * nbytes].view(dtype)
            offset += count * nbytes
            arrays[key] = array.reshape(count, 3) if width == 3 else array
        counts = arrays["counts"] = _hair_counts(arrays["segments"], n_hairs, n_points,
                                                 default_segments, bad)
    if arrays["points"] is None:
        arrays["points"] = np.empty((0, 3), dtype=np.float32)
    for key in ("points", "thickness", "transparency", "color"):
        array = arrays[key]
        if array is None:
            continue
        finite = np.isfinite(array)
        if not finite.all():
            rows = ~finite.reshape(len(array), -1).all(axis=1)
            index = int(np.argmax(rows))
            raise bad(f"{key} of point {index} is not finite ({array[index]})")
    thickness = arrays["thickness"]
    if thickness is not None and (thickness < 0).any():
        index = int(np.argmax(thickness < 0))
        raise bad(f"thickness of point {index} is negative ({thickness[index]})")
    transparency = arrays["transparency"]
    if transparency is not None and ((transparency < 0) | (transparency > 1)).any():
        index = int(np.argmax((transparency < 0) | (transparency > 1)))
        raise bad(f"transparency of point {index} is outside [0, 1] ({transparency[index]})")
    header = {
        "n_hairs": n_hairs, "n_points": n_points, "flags": flags,
        "default_segments": default_segments, "default_thickness": default_thickness,
        "default_transparency": default_transparency, "default_color": (r, g, b),
        "info": info.split(b"\0", 1)[0].decode("ascii", "backslashreplace"),
        "trailing_bytes": trailing, "counts": counts,
    }
    return arrays, header


def _hair_counts(segments, n_hairs, n_points, default_segments, bad):
    """Points per strand from the segments array (or the header's default), checked."""
    if segments is None:
        return np.full(n_hairs, default_segments + 1, dtype=np.int64)
    counts = segments.astype(np.int64)
    counts += 1
    total = int(counts.sum())
    if total != n_points:
        raise bad(f"the segments array adds up to {total} points (segments + 1 per hair), "
                  f"the header says {n_points}")
    return counts


def _read_hair_span(reader, span, flags, n_hairs, n_points, default_segments, max_memory):
    """The arrays of strands ``span`` of an open ``.hair`` file, its header read and checked.

    The segments array is read whole (two bytes a strand); each per-point array's bytes of
    the span's points alone, by seeking to them.
    """
    from .arrays import check_read_memory, check_span

    segments = None
    if flags & HAIR_SEGMENTS:
        check_read_memory(reader.path, 10 * n_hairs, max_memory=max_memory)
        segments = np.empty(n_hairs, dtype="<u2")
        if n_hairs and reader.readinto(segments) != segments.nbytes:
            raise reader.bad("truncated: the segments array ends early")
    counts = _hair_counts(segments, n_hairs, n_points, default_segments, reader.bad)
    start, stop = check_span(span, n_hairs)
    first = int(counts[:start].sum())
    n = int(counts[start:stop].sum())
    check_read_memory(reader.path, 8 * n_hairs + n * sum(b for _, bit, b, _, _ in HAIR_ARRAYS
                                                           if flags & bit), max_memory=max_memory)
    arrays = {"segments": None if segments is None else segments[start:stop],
              "counts": counts[start:stop]}
    at = HAIR_HEADER.size + (2 * n_hairs if segments is not None else 0)
    for key, bit, nbytes, width, dtype in HAIR_ARRAYS[1:]:
        if not flags & bit:
            arrays[key] = None
            continue
        array = np.empty((n, 3) if width == 3 else n, dtype=dtype)
        if not n:
            arrays[key] = array
            continue
        try:
            reader.handle.seek(at + first * nbytes)
        except OSError as error:
            raise reader._cannot(error) from None
        if reader.readinto(array) != array.nbytes:  # the file shrank while it was read
            raise reader.bad(f"truncated: the {key} array ends early")
        arrays[key] = array
        at += n_points * nbytes
    return arrays, counts


def read_hair(path):
    """Read a ``.hair`` file as polylines.

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    pyvista.PolyData
        One polyline per strand; point data ``strand_id`` and, when the file
        has them, ``thickness``, ``transparency`` and ``color``; field data
        ``info`` and the header defaults (``default_thickness``,
        ``default_transparency``, ``default_color``, ``default_segments``).

    Raises
    ------
    HairFormatError
        See :func:`read_hair_arrays`.
    """
    from ..mesh.polydata import polylines

    arrays, header = read_hair_arrays(path)
    points, counts = arrays["points"], arrays["counts"]
    point_data = {"strand_id": np.repeat(np.arange(len(counts), dtype=np.int32), counts)}
    for name in ("thickness", "transparency", "color"):
        if arrays[name] is not None and len(points):
            point_data[name] = arrays[name]
    field_data = {"info": [header["info"]]}
    for name in ("default_thickness", "default_transparency", "default_segments"):
        field_data[name] = [header[name]]
    field_data["default_color"] = np.asarray(header["default_color"], dtype=np.float32)
    return polylines(points, counts, point_data=point_data, field_data=field_data)


def hair_thickness(groom) -> np.ndarray | float:
    """Strand radius at every centreline sample of a groom (:attr:`~hairvtk.Groom.spines`).

    A float when it is the same everywhere, else ``(n_strands * samples_along,)``.

    Parameters
    ----------
    groom : hairvtk.Groom
        A grown or loaded groom.

    Returns
    -------
    float or (n_strands * samples_along,) float64 ndarray
        The radius, as a ``.hair`` file's thickness.
    """
    radius = np.asarray(groom.spine_radius, dtype=np.float64).reshape(-1)
    if radius.size and np.allclose(radius, radius[0], rtol=1e-12, atol=0):
        return float(radius[0])
    return radius


def spine_values(groom, values):
    """Per-point ``values`` of a groom's strands (its colour, opacity) at every centreline sample.

    As the radius is (:attr:`~hairvtk.Groom.spine_radius`): a float or a triple when
    they are the same everywhere, else ``(n_strands * samples_along, ...)``.

    Parameters
    ----------
    groom : hairvtk.Groom
        A grown or loaded groom.
    values : (n_points,) or (n_points, 3) array_like
        One value (an opacity) or one RGB triple (a colour) per point of the groom's strands,
        from 0 to 1.

    Returns
    -------
    float, (3,) ndarray or (n_strands * samples_along, ...) float64 ndarray
        The one value when every point has it, else the values sampled along the centrelines
        as the points are, clipped to [0, 1].
    """
    from ..groom import tubes

    values = np.asarray(values, dtype=np.float64)
    if values.size and np.all(values == values[0]):
        first = values[0]
        return float(first) if first.ndim == 0 else first
    u = tubes.along_parameters(groom.samples_along)
    samples = tubes.sample_centerlines(groom.strands, values, u)
    return np.clip(samples.reshape((-1,) + values.shape[1:]), 0.0, 1.0)


def write_groom_hair(groom, path) -> Path:
    """A groom's centrelines as a ``.hair`` file.

    Thickness is the strand radius (per point when it varies: the taper); the groom's own
    colour and opacity (a loaded file's) as the colour and transparency, the header's
    defaults when uniform.

    Parameters
    ----------
    groom : hairvtk.Groom
        A grown or loaded groom; its info line names hairvtk's version (and a grown groom's
        base, style and seed).
    path : str or Path
        The ``.hair`` file, written atomically.

    Returns
    -------
    Path
        ``path``, written.
    """
    from .._version import __version__

    p = getattr(groom, "params", None)
    info = (f"hairvtk {__version__} {p.base} {p.style} seed={p.seed}" if p is not None
            and hasattr(p, "style") else f"hairvtk {__version__}")
    spines = np.asarray(groom.spines)
    look = {}
    if groom.color is not None:
        look["color"] = spine_values(groom, groom.color)
    if groom.opacity is not None:
        look["transparency"] = 1.0 - np.asarray(spine_values(groom, groom.opacity))
    return write_hair(path, spines, thickness=hair_thickness(groom), info=info, **look)
