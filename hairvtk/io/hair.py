"""Cem Yuksel's ``.hair`` format: read and write, validated."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np

from .atomic import write_bytes_atomic


class HairFormatError(ValueError):
    """A hair file is malformed; the message names the file and what is wrong."""


HAIR_HEADER = struct.Struct("<4sIIIIff3f88s")  # 128 bytes
#: Bits of the header's flags: which arrays follow the header, in this order.
HAIR_SEGMENTS, HAIR_POINTS, HAIR_THICKNESS, HAIR_TRANSPARENCY, HAIR_COLOR = (
    1 << i for i in range(5))
HAIR_FLAGS = HAIR_SEGMENTS | HAIR_POINTS | HAIR_THICKNESS | HAIR_TRANSPARENCY | HAIR_COLOR
#: Default colour written to ``.hair`` files (a mid brown).
HAIR_DEFAULT_COLOR = (0.45, 0.30, 0.18)


def _per_point(value, name, n_points, width):
    """``None`` (use the default), or a finite float32 array of ``n_points`` rows."""
    array = np.asarray(value, dtype=np.float64)
    if array.ndim == 0 or (width == 3 and array.shape == (3,)):
        return None
    array = array.reshape(n_points, width) if width == 3 else array.reshape(n_points)
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite (no NaN or inf)")
    return array.astype("<f4")


def write_hair(path, points, *, segments=None, thickness=1.0, transparency=0.0,
               color=HAIR_DEFAULT_COLOR, info: str = "") -> Path:
    """Write strands as Cem Yuksel's HAIR file, atomically.

    The format (https://www.cemyuksel.com/research/hairmodels/): a 128-byte
    little-endian header (``"HAIR"``, hair count, point count, bit flags,
    default segments, thickness, transparency and colour, 88 bytes of file
    information), then the arrays the flags name: ``uint16`` segments per
    hair, ``float32`` points, thickness, transparency and RGB colours.

    Parameters
    ----------
    path : str or Path
        Destination ``.hair`` file.
    points : (n_hairs, n_points_per_hair, 3) or (n_points, 3) array_like
        Equal-length strands (then no segments array is written), or all
        points one strand after another with ``segments``.
    segments : (n_hairs,) array_like of int, optional
        Segments of each strand (its point count minus one), <= 65535.
    thickness, transparency : float or (n_points,) array_like, default: 1.0, 0.0
        A header default, or one value per point.
    color : (3,) or (n_points, 3) array_like, default: HAIR_DEFAULT_COLOR
    info : str, default: ""
        File information, at most 88 bytes of ASCII (longer is cut).

    Returns
    -------
    Path
    """
    path = check_output_path(path, suffixes={".hair"})
    points = np.asarray(points, dtype=np.float64)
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
        if segment_array.ndim != 1 or segment_array.dtype.kind not in "iu":
            raise ValueError(f"segments must be a 1-D integer array, got {segment_array.dtype} "
                             f"{segment_array.shape}")
        if segment_array.size and (segment_array.min() < 0 or segment_array.max() > 0xFFFF):
            raise ValueError("segments must be in [0, 65535]")
        n_hairs, default_segments = segment_array.size, 0
        if points.ndim != 2 or points.shape[-1] != 3:
            raise ValueError(f"points must have shape (n_points, 3) with segments, "
                             f"got {points.shape}")
        if int(segment_array.sum()) + n_hairs != len(points):
            raise ValueError(f"segments add up to {int(segment_array.sum()) + n_hairs} points, "
                             f"got {len(points)} points")
        segment_array = segment_array.astype("<u2")
    n_points = len(points)
    if n_hairs == 0:
        raise ValueError("a .hair file needs at least one strand")
    if n_hairs > 0xFFFFFFFF or n_points > 0xFFFFFFFF:
        raise ValueError(f"too many strands or points for a .hair file: {n_hairs}, {n_points}")
    if not np.all(np.isfinite(points)):
        raise ValueError("points must be finite (no NaN or inf)")
    thickness_array = _per_point(thickness, "thickness", n_points, 1)
    transparency_array = _per_point(transparency, "transparency", n_points, 1)
    color_array = _per_point(color, "color", n_points, 3)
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
    header = HAIR_HEADER.pack(
        b"HAIR", n_hairs, n_points, flags, default_segments,
        float(thickness) if thickness_array is None else 1.0,
        float(transparency) if transparency_array is None else 0.0,
        *map(float, default_color),
        info.encode("ascii", "replace")[:88],
    )
    return write_bytes_atomic(path, header + b"".join(a.tobytes() for a in arrays))


def hair_thickness(groom) -> np.ndarray | float:
    """Strand radius at every spine sample (a float when there is no taper)."""
    p = groom.params
    if p.taper == 0:
        return p.thickness
    from ..groom.strands import StrandEvaluator

    basis = StrandEvaluator(p.parts, p.samples_along, 3).grid.basis_u  # (samples_along, parts + 1)
    scale = p.thickness * (1.0 - p.taper * np.linspace(0.0, 1.0, p.parts + 1))
    return np.tile(np.asarray(basis) @ scale, groom.n_strands)


def write_groom_hair(groom, path) -> Path:
    """A groom's centrelines as a ``.hair`` file; thickness is the strand radius
    (``params.thickness``, per point when ``params.taper > 0``)."""
    from .. import __version__

    p = groom.params
    info = f"hairvtk {__version__} {p.base} {p.style} seed={p.seed}"
    if groom.n_strands == 0:
        raise ValueError("the groom has no strands to write")
    return write_hair(path, groom.spines, thickness=hair_thickness(groom), info=info)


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
        If the file is not a well-formed HAIR file (bad signature, counts
        that disagree with the file size or with each other, unknown flags,
        no points, NaN or inf values, negative thickness).
    """
    import pyvista as pv

    arrays, header = read_hair_arrays(path)
    points, segments = arrays["points"], arrays["segments"]
    counts = segments.astype(np.int64) + 1
    offsets = np.zeros(len(counts) + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    mesh = pv.PolyData()
    mesh.points = points
    mesh.lines = pv.CellArray.from_arrays(offsets, np.arange(len(points), dtype=np.int64))
    mesh.point_data["strand_id"] = np.repeat(np.arange(len(counts), dtype=np.int32), counts)
    for name in ("thickness", "transparency", "color"):
        if arrays[name] is not None:
            mesh.point_data[name] = arrays[name]
    mesh.field_data["info"] = [header["info"]]
    for name in ("default_thickness", "default_transparency", "default_segments"):
        mesh.field_data[name] = [header[name]]
    mesh.field_data["default_color"] = np.asarray(header["default_color"], dtype=np.float32)
    return mesh


def read_hair_arrays(path) -> tuple[dict, dict]:
    """The arrays and header of a ``.hair`` file, validated (see :func:`read_hair`).

    Returns ``(arrays, header)``: ``arrays`` has ``segments (n_hairs,)``,
    ``points (n_points, 3)`` and ``thickness``, ``transparency`` ``(n_points,)``
    and ``color (n_points, 3)`` (``None`` when absent).
    """
    name = repr(str(path))
    try:
        data = Path(path).read_bytes()
    except OSError as error:
        raise HairFormatError(f"cannot read .hair file {name}: {error.strerror or error}") from None

    def bad(what):
        return HairFormatError(f"{name} is not a valid .hair file: {what}")

    if len(data) < HAIR_HEADER.size:
        raise bad(f"{len(data)} bytes, shorter than the {HAIR_HEADER.size}-byte header")
    (signature, n_hairs, n_points, flags, default_segments, default_thickness,
     default_transparency, r, g, b, info) = HAIR_HEADER.unpack_from(data)
    if signature != b"HAIR":
        raise bad(f"signature {signature!r}, expected b'HAIR'")
    if flags & ~HAIR_FLAGS:
        raise bad(f"unknown flag bits {flags & ~HAIR_FLAGS:#x} in flags {flags:#x}")
    if not flags & HAIR_POINTS:
        raise bad("it has no points array (flag bit 1 is not set)")
    if n_hairs == 0:
        raise bad("it holds 0 hairs")
    if n_points < n_hairs:
        raise bad(f"{n_points} points cannot make {n_hairs} hairs")
    sizes = [("segments", HAIR_SEGMENTS, 2 * n_hairs), ("points", HAIR_POINTS, 12 * n_points),
             ("thickness", HAIR_THICKNESS, 4 * n_points),
             ("transparency", HAIR_TRANSPARENCY, 4 * n_points),
             ("color", HAIR_COLOR, 12 * n_points)]
    expected = HAIR_HEADER.size + sum(size for _, bit, size in sizes if flags & bit)
    if len(data) != expected:
        have = "truncated" if len(data) < expected else "has trailing bytes"
        raise bad(f"{have}: {len(data)} bytes, but the header's {n_hairs} hairs and {n_points} "
                  f"points with flags {flags:#x} need {expected} bytes")
    arrays, offset = {}, HAIR_HEADER.size
    for key, bit, size in sizes:
        if not flags & bit:
            arrays[key] = None
            continue
        dtype = "<u2" if key == "segments" else "<f4"
        array = np.frombuffer(data, dtype=dtype, count=size // np.dtype(dtype).itemsize,
                              offset=offset)
        offset += size
        if key in ("points", "color"):
            array = array.reshape(-1, 3)
        arrays[key] = array.astype(np.int64 if key == "segments" else np.float32)
    if arrays["segments"] is None:
        if n_points != n_hairs * (default_segments + 1):
            raise bad(f"{n_hairs} hairs of {default_segments} default segments need "
                      f"{n_hairs * (default_segments + 1)} points, the header says {n_points}")
        arrays["segments"] = np.full(n_hairs, default_segments, dtype=np.int64)
    else:
        total = int(arrays["segments"].sum()) + n_hairs
        if total != n_points:
            raise bad(f"the segments array adds up to {total} points (segments + 1 per hair), "
                      f"the header says {n_points}")
    for key in ("points", "thickness", "transparency", "color"):
        array = arrays[key]
        if array is not None and not np.all(np.isfinite(array)):
            bad_rows = (~np.isfinite(array.reshape(len(array), -1))).any(axis=1)
            index = int(np.flatnonzero(bad_rows)[0])
            raise bad(f"{key} of point {index} is not finite ({array[index]})")
    if arrays["thickness"] is not None and (arrays["thickness"] < 0).any():
        index = int(np.flatnonzero(arrays["thickness"] < 0)[0])
        raise bad(f"thickness of point {index} is negative ({arrays['thickness'][index]})")
    defaults = np.array([default_thickness, default_transparency, r, g, b])
    if not np.all(np.isfinite(defaults)):
        raise bad(f"the header's default values are not finite: {defaults.tolist()}")
    header = {
        "n_hairs": n_hairs, "n_points": n_points, "flags": flags,
        "default_segments": default_segments, "default_thickness": default_thickness,
        "default_transparency": default_transparency, "default_color": (r, g, b),
        "info": info.split(b"\0", 1)[0].decode("ascii", "backslashreplace"),
    }
    return arrays, header
