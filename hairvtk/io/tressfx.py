"""AMD TressFX 4's ``.tfx`` hair: read and write, validated, without a loop over strands.

The format (``TressFXTFXFileHeader`` in ``TressFXFileFormat.h`` of AMD
GPUOpen's TressFX 4; its Maya and Blender exporters write it): a 160-byte
little-endian header

====== ============ =====================================================
bytes  type         field
====== ============ =====================================================
0-3    float32      ``version`` (4.0; TressFX 4 refuses files below 4)
4-7    uint32       ``numHairStrands``
8-11   uint32       ``numVerticesPerStrand``: 4, 8, 16, 32 or 64
12-15  uint32       ``offsetVertexPosition``: ``float4[strands * vertices]``
16-19  uint32       ``offsetStrandUV``: ``float2[strands]``, 0 if none
20-23  uint32       ``offsetVertexUV``: ``float2[strands * vertices]``, 0 if none
24-27  uint32       ``offsetStrandThickness``: ``float[strands]``, 0 if none
28-31  uint32       ``offsetVertexColor``: ``float4[strands * vertices]``, 0 if none
32-159 uint32[32]   reserved
====== ============ =====================================================

Offsets are bytes from the start of the file (the exporters put the
positions right after the header, at 160, and align arrays on 8 bytes).
Every strand has the same number of vertices, a power of two from 4 to 64
(the simulation runs a strand per group of a 64-thread GPU group). A
position's fourth value is its inverse mass: 0 for the two vertices at the
root (held by the scalp), 1 for the others, as the exporters write them.

Reading keeps what the file holds: strand UVs as curve data ``strand_uv``, the
per-strand thickness (a factor of the renderer's fibre width, not a length)
as curve data ``thickness``, vertex UVs as point data ``uv``, vertex colours
as point data ``color`` (RGBA: the groom's own colour and opacity), the
inverse masses as point data ``inverse_mass``. Writing resamples every strand
to ``vertices_per_strand`` points evenly spaced along its length (linear
interpolation of the polyline; a strand that has that many points already is
written as it is) and writes strand UVs, thickness, vertex UVs and colours
when the strands have them.
"""

from __future__ import annotations

import struct
import warnings
from pathlib import Path

import numpy as np

from .atomic import check_output_path, write_bytes_atomic
from .errors import HairFormatWarning
from .hair import BinaryReader

#: The header: version, strands, vertices per strand, five array offsets, 32 reserved words.
TFX_HEADER = struct.Struct("<fII5I32I")  # 160 bytes
#: The version written (TressFX 4's loader refuses files whose version is below 4).
TFX_VERSION = 4.0
#: Vertices per strand TressFX simulates: the powers of two from 4 to 64.
TFX_VERTICES = (4, 8, 16, 32, 64)
#: Vertices per strand written by default.
DEFAULT_VERTICES = 32
#: The optional arrays after the positions, in the header's order: (key, per strand?, floats).
TFX_ARRAYS = (("strand_uv", True, 2), ("vertex_uv", False, 2), ("thickness", True, 1),
              ("vertex_color", False, 4))


def check_vertices(value, name: str = "vertices_per_strand") -> int:
    """``value`` as one of :data:`TFX_VERTICES`, or raise ``ValueError`` naming ``name``.

    Parameters
    ----------
    value : int
        The vertices per strand asked for (a bool is refused).
    name : str, default: "vertices_per_strand"
        The parameter or option named in the error (``--vertices-per-strand``).

    Returns
    -------
    int
        ``value``, one of 4, 8, 16, 32 and 64.

    Raises
    ------
    ValueError
        When ``value`` is not one of them.

    Examples
    --------
    >>> check_vertices(16)
    16
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) \
            or int(value) not in TFX_VERTICES:
        raise ValueError(f"{name} must be a power of two from 4 to 64 (4, 8, 16, 32 or 64), "
                         f"got {value!r}")
    return int(value)


# ---------------------------------------------------------------- writing


def resample_strands(points, counts, n: int, values=()):
    """Every strand at ``n`` points evenly spaced along its length, vectorized over all of them.

    A strand of ``n`` points already keeps its points as they are; a strand of
    zero length gets ``n`` copies of its point.

    Parameters
    ----------
    points : (n_points, 3) array_like
        All points, one strand after another.
    counts : (n_strands,) array_like of int
        Points per strand, each >= 2.
    n : int
        Points per strand wanted, >= 2.
    values : sequence of (n_points, ...) array_like
        Per-point values interpolated alike (colours, UVs).

    Returns
    -------
    points : (n_strands, n, 3) float64 ndarray
    values : list of (n_strands, n, ...) float64 ndarray

    Examples
    --------
    >>> points = np.array([[0, 0, 0], [1, 0, 0], [3, 0, 0], [0, 0, 0], [0, 2, 0.0]])
    >>> out, _ = resample_strands(points, [3, 2], 4)
    >>> out[0, :, 0].tolist(), np.round(out[1, :, 1], 3).tolist()
    ([0.0, 1.0, 2.0, 3.0], [0.0, 0.667, 1.333, 2.0])
    """
    points = np.asarray(points, dtype=np.float64)
    counts = np.asarray(counts, dtype=np.int64)
    n_strands = len(counts)
    starts = np.zeros(n_strands, dtype=np.int64)
    np.cumsum(counts[:-1], out=starts[1:])
    edges = np.linalg.norm(np.diff(points, axis=0), axis=1)
    if len(edges):
        edges[starts[1:] - 1] = 0.0  # no length between one strand's tip and the next root
    along = np.zeros(len(points))
    np.cumsum(edges, out=along[1:])  # arc length over all strands, flat across their joins
    first, last = along[starts], along[starts + counts - 1]
    fraction = np.linspace(0.0, 1.0, n)
    targets = first[:, None] + (last - first)[:, None] * fraction[None, :]
    index = np.searchsorted(along, targets, side="right") - 1
    np.clip(index, starts[:, None], (starts + counts - 2)[:, None], out=index)
    low, high = along[index], along[index + 1]
    span = high - low
    t = np.divide(targets - low, span, out=np.zeros_like(span), where=span > 0)
    np.clip(t, 0.0, 1.0, out=t)
    same = counts == n  # as they are: no interpolation
    if same.any():
        index[same] = starts[same][:, None] + np.arange(n)
        t[same] = 0.0

    def lerp(array):
        """``array``'s rows at the resampled positions, interpolated linearly.

        Parameters
        ----------
        array : (n_points, ...) array_like
            Per-point values of the strands (the points themselves, colours, UVs).

        Returns
        -------
        (n_strands, n, ...) float64 ndarray
            The values at the ``n`` positions of every strand.
        """
        array = np.asarray(array, dtype=np.float64)
        a, b = array[index], array[np.minimum(index + 1, len(array) - 1)]
        weight = t.reshape(t.shape + (1,) * (array.ndim - 1))
        return a + (b - a) * weight

    return lerp(points), [lerp(v) for v in values]


def write_tfx(path, points, counts, *, vertices_per_strand: int = DEFAULT_VERTICES,
              strand_uv=None, thickness=None, vertex_uv=None, vertex_color=None) -> Path:
    """Write strands as a TressFX 4 ``.tfx`` file, atomically, resampled to a power of two.

    Parameters
    ----------
    path : str or Path
        Destination ``.tfx`` file.
    points : (n_points, 3) array_like
        All points, one strand after another.
    counts : (n_strands,) array_like of int
        Points per strand, each >= 2.
    vertices_per_strand : {4, 8, 16, 32, 64}, default: 32
        Points each strand is resampled to (evenly along its length; a strand of
        that many points is written as it is).
    strand_uv : (n_strands, 2) array_like, optional
        Each root's texture coordinates on the scalp.
    thickness : (n_strands,) array_like, optional
        TressFX's per-strand thickness factor.
    vertex_uv : (n_points, 2) array_like, optional
    vertex_color : (n_points, 3) or (n_points, 4) array_like, optional
        RGB(A) in [0, 1] (alpha 1 when RGB).

    Returns
    -------
    Path

    Examples
    --------
    >>> import tempfile, pathlib, numpy as np
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "two.tfx"
    >>> points = np.column_stack([np.zeros(7), np.arange(7.0), np.zeros(7)])
    >>> _ = write_tfx(path, points, [3, 4], vertices_per_strand=4)
    >>> arrays, header = read_tfx_arrays(path)
    >>> header["n_strands"], header["vertices_per_strand"], arrays["points"].shape
    (2, 4, (8, 3))
    """
    path = check_output_path(path, suffixes={".tfx"})
    n = check_vertices(vertices_per_strand)
    points = np.asarray(points, dtype=np.float64)
    counts = np.asarray(counts)
    if counts.ndim != 1 or (counts.size and counts.dtype.kind not in "iu"):
        raise ValueError(f"counts must be a 1-D integer array, got {counts.dtype} {counts.shape}")
    if counts.size and counts.min() < 2:
        raise ValueError(f"counts must be >= 2 (a strand to resample has two points), got "
                         f"{int(counts.min())}")
    if points.ndim != 2 or points.shape[1] != 3:
        raise ValueError(f"points must have shape (n_points, 3), got {points.shape}")
    counts = counts.astype(np.int64)
    if int(counts.sum()) != len(points):
        raise ValueError(f"counts add up to {int(counts.sum())} points, got {len(points)} points")
    if len(counts) * n > 0xFFFFFFFF // 16:
        raise ValueError(f"too many strands for a .tfx file: {len(counts)}")
    if not np.all(np.isfinite(points)):
        raise ValueError("points must be finite (no NaN or inf)")
    n_strands = len(counts)
    per_point = {}
    for key, value, width in (("vertex_uv", vertex_uv, 2), ("vertex_color", vertex_color, 4)):
        if value is None:
            continue
        array = np.asarray(value, dtype=np.float64)
        if key == "vertex_color" and array.ndim == 2 and array.shape[1] == 3:
            array = np.column_stack([array, np.ones(len(array))])
        if array.shape != (len(points), width):
            raise ValueError(f"{key} must have shape ({len(points)}, {width}), got {array.shape}")
        if not np.all(np.isfinite(array)):
            raise ValueError(f"{key} must be finite (no NaN or inf)")
        per_point[key] = array
    per_strand = {}
    for key, value, width in (("strand_uv", strand_uv, 2), ("thickness", thickness, 1)):
        if value is None:
            continue
        array = np.asarray(value, dtype=np.float64)
        shape = (n_strands,) if width == 1 else (n_strands, width)
        if array.shape != shape:
            raise ValueError(f"{key} must have shape {shape}, got {array.shape}")
        if not np.all(np.isfinite(array)):
            raise ValueError(f"{key} must be finite (no NaN or inf)")
        per_strand[key] = array
    if n_strands:
        resampled, others = resample_strands(points, counts, n, list(per_point.values()))
    else:
        resampled, others = np.empty((0, n, 3)), [np.empty((0, n, v.shape[1]))
                                                  for v in per_point.values()]
    arrays = dict(zip(per_point, others), **per_strand)
    positions = np.empty((n_strands, n, 4), dtype="<f4")
    positions[..., :3] = resampled
    positions[..., 3] = 1.0
    positions[:, :2, 3] = 0.0  # the two root vertices are held (inverse mass 0)
    blocks, offsets, at = [positions.tobytes()], {}, TFX_HEADER.size + positions.nbytes
    for key, _, _ in TFX_ARRAYS:
        if key not in arrays:
            offsets[key] = 0
            continue
        data = np.ascontiguousarray(arrays[key], dtype="<f4").tobytes()
        data += bytes(-len(data) % 8)  # the next array on an 8-byte boundary
        offsets[key] = at
        blocks.append(data)
        at += len(data)
    if at > 0xFFFFFFFF:
        raise ValueError(f"too much data for a .tfx file's 32-bit offsets: {at} bytes")
    header = TFX_HEADER.pack(TFX_VERSION, n_strands, n, TFX_HEADER.size,
                             *(offsets[key] for key, _, _ in TFX_ARRAYS), *([0] * 32))
    return write_bytes_atomic(path, header + b"".join(blocks))


# ---------------------------------------------------------------- reading


def read_tfx_arrays(path, *, max_memory: float | None = None) -> tuple[dict, dict]:
    """The strands and arrays of a TressFX ``.tfx`` file, validated.

    Parameters
    ----------
    path : str or Path
    max_memory : float, optional
        Bytes the read may allocate; by default the loading memory guard's
        limit. Checked from the header, before any array is allocated.

    Returns
    -------
    arrays : dict
        ``points (n_strands * n_vertices, 3) float32``, ``counts (n_strands,)
        int64`` (all ``n_vertices``), ``inverse_mass (n_points,) float32``, and
        ``strand_uv (n_strands, 2)``, ``vertex_uv (n_points, 2)``, ``thickness
        (n_strands,)``, ``vertex_color (n_points, 4)`` float32, each ``None``
        when the file has none.
    header : dict
        ``version``, ``n_strands``, ``vertices_per_strand``, ``offsets`` (the five
        array offsets by name, ``positions`` first) and ``trailing_bytes``.

    Raises
    ------
    HairFormatError
        Naming the file and the fault: shorter than its header or its arrays,
        a version below 4, a vertex count that is not a power of two from 4 to
        64, an array that starts inside the header or past the end of the
        file, NaN or infinite values.
    hairvtk.groom.MemoryLimitError
        If the header asks for more memory than ``max_memory``.
    """
    with BinaryReader(path, ".tfx") as reader:
        where, bad, size = reader.where, reader.bad, reader.size
        head = reader.read_header(TFX_HEADER.size)
        version, n_strands, n, *rest = TFX_HEADER.unpack(head)
        offsets = dict(zip(["positions"] + [key for key, _, _ in TFX_ARRAYS], rest[:5]))
        if not np.isfinite(version) or version < 4:
            raise bad(f"version {version:g}: hairvtk reads TressFX 4 files (version 4 or more, "
                      f"as TressFX's own loader)")
        if n not in TFX_VERTICES:
            raise bad(f"{n} vertices per strand: TressFX needs a power of two from 4 to 64")
        n_points = n_strands * n
        sizes = {"positions": 16 * n_points}
        sizes.update({key: 4 * width * (n_strands if strand else n_points)
                      for key, strand, width in TFX_ARRAYS})
        if offsets["positions"] == 0 and n_strands:
            raise bad("its offset of vertex positions is 0: it has no positions")
        end = TFX_HEADER.size
        for key, offset in offsets.items():
            if offset == 0 and key != "positions":
                continue
            if offset < TFX_HEADER.size and n_strands:
                raise bad(f"its {key.replace('_', ' ')} start at byte {offset}, inside the "
                          f"{TFX_HEADER.size}-byte header")
            if offset + sizes[key] > size:
                raise bad(f"truncated: its {key.replace('_', ' ')} for {n_strands} strands of {n} "
                          f"vertices need bytes {offset} to {offset + sizes[key]}, the file has "
                          f"{size}")
            end = max(end, offset + sizes[key])
        from .arrays import check_read_memory

        check_read_memory(path, 2 * sum(sizes[key] for key, offset in offsets.items()
                                        if offset or key == "positions") + 8 * n_strands,
                          max_memory=max_memory)
        arrays = {}
        for key, strand_or_point, width in [("positions", False, 4)] + list(TFX_ARRAYS):
            if offsets[key] == 0 and key != "positions":
                arrays[key] = None
                continue
            rows = n_strands if strand_or_point else n_points
            array = np.empty((rows, width) if width > 1 else rows, dtype="<f4")
            if not array.size:
                arrays[key] = array
                continue
            reader.handle.seek(offsets[key])
            got = reader.readinto(array)
            if got != array.nbytes:  # the file shrank while it was read
                raise bad(f"truncated: read {got} bytes of its {key.replace('_', ' ')}")
            arrays[key] = array
    trailing = size - end
    if trailing:
        warnings.warn(f"{where}: ignoring {trailing} bytes that no array of its header covers",
                      HairFormatWarning, stacklevel=2)
    for key, array in arrays.items():
        if array is None:
            continue
        finite = np.isfinite(array)
        if not finite.all():
            index = int(np.argmax(~finite.reshape(len(array), -1).all(axis=1)))
            what = "strand" if key in ("strand_uv", "thickness") else "vertex"
            raise bad(f"{key.replace('_', ' ')} of {what} {index} is not finite ({array[index]})")
    positions = arrays.pop("positions")
    result = {"points": np.ascontiguousarray(positions[:, :3]),
              "counts": np.full(n_strands, n, dtype=np.int64),
              "inverse_mass": np.ascontiguousarray(positions[:, 3]), **arrays}
    header = {"version": float(version), "n_strands": n_strands, "vertices_per_strand": n,
              "offsets": offsets, "trailing_bytes": trailing}
    return result, header


def read_tfx(path, *, max_memory: float | None = None):
    """A TressFX ``.tfx`` file as :class:`~hairvtk.io.arrays.HairArrays`.

    What :func:`hairvtk.load` reads.

    Parameters
    ----------
    path : str or Path
    max_memory : float, optional
        As :func:`read_tfx_arrays`.

    Returns
    -------
    HairArrays
        No radius (the file has none); point data ``inverse_mass`` and, when the
        file has them, ``uv`` and ``color`` (RGBA); curve data ``strand_uv`` and
        ``thickness``; metadata ``version`` and ``vertices_per_strand``.
    """
    from .arrays import HairArrays

    arrays, header = read_tfx_arrays(path, max_memory=max_memory)
    point_data = {"inverse_mass": arrays["inverse_mass"]}
    if arrays["vertex_uv"] is not None:
        point_data["uv"] = arrays["vertex_uv"]
    if arrays["vertex_color"] is not None:
        point_data["color"] = arrays["vertex_color"]
    curve_data = {}
    if arrays["strand_uv"] is not None:
        curve_data["strand_uv"] = arrays["strand_uv"]
    if arrays["thickness"] is not None:
        curve_data["thickness"] = arrays["thickness"]
    metadata = {"version": header["version"], "vertices_per_strand": header["vertices_per_strand"]}
    if header["trailing_bytes"]:
        metadata["trailing_bytes"] = header["trailing_bytes"]
    return HairArrays(arrays["points"], arrays["counts"], None, point_data, curve_data, metadata)
