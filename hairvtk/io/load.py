"""``hairvtk.load(path)``: any hair file as a :class:`~hairvtk.Groom`.

Every reader gives the same neutral result, :class:`HairArrays` (points,
counts, optional radius, named per-point and per-curve attributes, metadata),
and :func:`load` turns it into a groom through :meth:`hairvtk.Groom.from_curves`.
:func:`save_curves` writes the same arrays to any of the formats, so
``hairvtk convert`` is :func:`read_curves` then :func:`save_curves`.

=================== ==============================================================
suffix              reader
=================== ==============================================================
``.hair``           :func:`hairvtk.io.hair.read_hair_arrays` (Cem Yuksel's format)
``.data``           :func:`hairvtk.io.salon.read_salon_arrays` (USC-HairSalon)
``.vtp``, ``.vtk``  VTK polylines (line cells), through VTK's readers
``.usd[a|c]``       every ``BasisCurves`` prim (:mod:`hairvtk.io.usd`, needs usd-core)
``.npz``            ``points``, ``counts`` and optional ``radius``
``.bin``            :func:`hairvtk.io.ct2hair.read_ct2hair_arrays` (CT2Hair; read only)
``.tfx``            :func:`hairvtk.io.tressfx.read_tfx_arrays` (AMD TressFX 4)
=================== ==============================================================

The memory guard (:func:`check_read_memory`) refuses a file whose header asks
for more than the limit before anything is allocated.
"""

from __future__ import annotations

import dataclasses
import os
import re
import warnings
from pathlib import Path

import numpy as np

from ..groom.curves import COLOR, OPACITY
from ..groom.params import BASES
from .hair import HairFormatError, HairFormatWarning

#: Suffixes :func:`load` reads, and the name of each format.
LOAD_SUFFIXES = {".hair": "Cem Yuksel's .hair", ".data": "USC-HairSalon .data",
                 ".vtp": "VTK XML polylines", ".vtk": "legacy VTK polylines",
                 ".usd": "USD", ".usda": "USD (text)", ".usdc": "USD (crate)",
                 ".npz": "numpy .npz", ".bin": "CT2Hair .bin", ".tfx": "TressFX .tfx"}
#: Suffixes :func:`save_curves` writes (CT2Hair's ``.bin`` is read only).
SAVE_SUFFIXES = tuple(suffix for suffix in LOAD_SUFFIXES if suffix != ".bin")
#: Without a radius in the file or from the caller: this fraction of the bounding box's diagonal.
DEFAULT_RADIUS_FRACTION = 1e-3


@dataclasses.dataclass
class HairArrays:
    """Strands as a reader gives them, before they become a groom.

    Attributes
    ----------
    points : (n_points, 3) float32 ndarray
    counts : (n_strands,) int64 ndarray
    radius : float, (n_strands,) or (n_points,) ndarray, or None
        The file's radius (``None``: the file says none).
    point_data : dict of str to (n_points, ...) ndarray
    curve_data : dict of str to (n_strands, ...) ndarray
    metadata : dict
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
    """``values[0]`` when every row is the same (a broadcast view is seen at once), else ``values``."""
    values = np.asarray(values)
    if len(values) == 0:
        return values
    if values.strides[0] == 0 or np.all(values == values[0]):
        return values[0].astype(np.float64)
    return values


# ---------------------------------------------------------------- the memory guard


def read_limit(max_memory: float | None = None) -> float:
    """Bytes a read may allocate: ``max_memory``, else half the available memory."""
    from ..groom.memory import available_memory

    return available_memory() / 2 if max_memory is None else float(max_memory)


def check_read_memory(path, need: float, *, max_memory: float | None = None) -> float:
    """Refuse to read ``path`` when its header asks for ``need`` bytes, over the limit.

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


# ---------------------------------------------------------------- reading in a child process

#: The child process of :func:`read_isolated`.
_CHILD = r"""
import importlib, json, resource, sys
module, function, path, out, limit = sys.argv[1:6]
limit = float(limit)
address_space = int(limit) + 4 * 2**30  # the interpreter's and the library's own mappings too
resource.setrlimit(resource.RLIMIT_AS, (address_space, address_space))
from hairvtk.io.load import save_arrays
try:
    read = getattr(importlib.import_module(module), function)
    save_arrays(read(path, limit, *map(int, sys.argv[6:])), out)
except Exception as error:
    print(json.dumps({"kind": type(error).__name__, "message": str(error),
                      "need": getattr(error, "need", 0), "limit": getattr(error, "limit", 0)}))
    sys.exit(3)
"""


def read_isolated(module: str, function: str, path, limit: float, *args, library: str):
    """Run the reader ``module.function(path, limit, *args)`` in a child process.

    For readers whose library can crash on a damaged file (usd-core's crate
    reader, VTK's legacy reader): a crash, or memory exhausted past the
    child's address-space limit (the memory guard's limit plus the
    interpreter's own), becomes one :class:`HairFormatError` line naming the
    file, instead of taking the caller down. The arrays come back through a
    temporary ``.npz`` file.
    """
    import json
    import signal
    import subprocess
    import sys
    import tempfile

    from ..groom.errors import MemoryLimitError

    with tempfile.TemporaryDirectory(prefix="hairvtk-read-") as folder:
        out = Path(folder) / "curves.npz"
        done = subprocess.run([sys.executable, "-c", _CHILD, module, function, str(path),
                               str(out), repr(float(limit)), *map(str, args)],
                              capture_output=True, text=True, errors="replace")
        if done.returncode == 0:
            return load_arrays(out)
    where = repr(str(path))
    if done.returncode == 3:
        report = json.loads(done.stdout.strip().splitlines()[-1])
        if report["kind"] == "MemoryLimitError":
            raise MemoryLimitError(report["message"], need=report["need"], limit=report["limit"])
        raise HairFormatError(report["message"])
    if done.returncode < 0:
        name = signal.Signals(-done.returncode).name
        raise HairFormatError(f"{where} is not a valid hair {_suffix(path)} file: {library} "
                              f"crashed reading it ({name}): the file is damaged")
    lines = [line for line in done.stderr.splitlines() if line.strip()]
    raise HairFormatError(f"{where} is not a valid hair {_suffix(path)} file: {library} failed "
                          f"reading it (exit status {done.returncode}"
                          f"{': ' + lines[-1][:200] if lines else ''})")


def save_arrays(hair: "HairArrays", out) -> None:
    """:class:`HairArrays` to an uncompressed ``.npz`` (the child's answer)."""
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
    """The :class:`HairArrays` :func:`save_arrays` wrote."""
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
        hair = read_polylines(path, max_memory=max_memory)
    elif suffix == ".vtk":  # VTK's legacy reader can crash on a damaged file: in a child
        hair = read_isolated("hairvtk.io.load", "_read_polylines_child", path,
                             read_limit(max_memory), library="VTK")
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


def read_npz(path, *, max_memory: float | None = None) -> HairArrays:
    """``points (n_points, 3)``, ``counts (n_strands,)`` and optional ``radius`` from a ``.npz``.

    Other arrays of ``n_points`` or ``n_strands`` rows are kept as point or
    curve attributes (``cluster_id`` among them). Pickled objects are refused.
    """
    where = repr(str(path))

    def bad(what):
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
    _check_finite(points, "points", bad)
    radius = arrays.pop("radius", None)
    if radius is not None:
        radius = np.asarray(radius, dtype=np.float64)
        if radius.ndim == 0:
            radius = float(radius)
        elif radius.shape not in ((len(points),), (len(counts),)):
            raise bad(f"radius must be a number, one per strand ({len(counts)}) or one per point "
                      f"({len(points)}), got shape {radius.shape}")
        _check_radius(radius, bad)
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


def _check_finite(values, name, bad):
    finite = np.isfinite(values)
    if not finite.all():
        index = int(np.argmax(~finite.reshape(len(values), -1).all(axis=1)))
        raise bad(f"{name} of point {index} is not finite ({values[index]})")


def _check_radius(radius, bad):
    values = np.asarray(radius, dtype=np.float64)
    if not np.all(np.isfinite(values)):
        raise bad("radius has NaN or infinite values")
    if values.size and values.min() <= 0:
        raise bad(f"radius must be > 0, got {float(values.min())}")


# ---------------------------------------------------------------- VTK polylines

#: Counts in a legacy ``.vtk`` header (``POINTS n``, ``LINES n size``, arrays' tuples).
_LEGACY_COUNTS = re.compile(rb"(?m)^(POINTS|LINES|POLYGONS|VERTICES|TRIANGLE_STRIPS|POINT_DATA|"
                            rb"CELL_DATA|OFFSETS|CONNECTIVITY)[ \t]+(\d+)(?:[ \t]+(\d+))?")
_XML_COUNTS = re.compile(rb"(NumberOf\w+|offset)=\"(\d+)\"")


def _check_vtk_header(path, size, max_memory, bad):
    """Counts a VTK file's header gives, against its size and the memory guard, before VTK reads it."""
    with open(path, "rb") as handle:
        head = handle.read(1 << 16) if _suffix(path) == ".vtp" else handle.read()
    pattern = _XML_COUNTS if _suffix(path) == ".vtp" else _LEGACY_COUNTS
    largest = 0
    for match in pattern.finditer(head):
        for group in match.groups()[1:]:
            if group is not None:
                value = int(group)
                largest = max(largest, value)
                if value > 64 * size + 1024:  # no compression packs a count this far
                    raise bad(f"its header gives a count of {value}, more than a "
                              f"{size}-byte file can hold")
    check_read_memory(path, 24 * largest + 4 * size, max_memory=max_memory)
    if _suffix(path) == ".vtp":
        _check_appended(path, head, size, bad)


#: An XML VTK file's settings in its first tag, and an array's ``offset`` attribute (any text).
_XML_FILE = re.compile(rb"<VTKFile\b[^>]*>")
_XML_OFFSET = re.compile(rb"\boffset=\"([^\"]*)\"")


def _check_appended(path, head, size, bad):
    """Each appended array's block header (``offset``) lies in the file and describes blocks that do.

    VTK trusts these headers: a damaged offset or header made it read a made-up block count
    (a 3 kB file took 22 s to refuse). Raw appended data only; base64 and inline arrays are
    checked by VTK as it parses them.
    """
    offsets = [match.group(1) for match in _XML_OFFSET.finditer(head)]
    for value in offsets:
        if not value.isdigit():
            raise bad(f"an array's offset is not a whole number: {value[:40].decode(errors='replace')!r}")
    marker = head.find(b"<AppendedData")
    if not offsets or marker < 0:
        return
    tag = _XML_FILE.search(head)
    settings = tag.group(0) if tag else b""
    if b'encoding="raw"' not in head[marker:marker + 200]:
        return
    start = head.find(b"_", marker)
    if start < 0:
        raise bad("its appended data has no '_' marker")
    start += 1
    word = 8 if b'header_type="UInt64"' in settings else 4
    compressed = b"compressor=" in settings
    order = ">" if b'byte_order="BigEndian"' in settings else "<"
    kind = np.dtype(f"{order}u{word}")
    with open(path, "rb") as handle:
        for offset in map(int, offsets):
            at = start + offset
            if at + word > size:
                raise bad(f"an array's offset {offset} is past the end of the file")
            handle.seek(at)
            first = int(np.frombuffer(handle.read(word), kind)[0])
            if not compressed:  # one header: the array's bytes
                if at + word + first > size:
                    raise bad(f"an array at offset {offset} says it holds {first} bytes, more "
                              f"than the file has after it")
                continue
            rest = at + (3 + first) * word  # the block count, two block sizes, each block's size
            if rest > size:
                raise bad(f"an array at offset {offset} says it has {first} compressed blocks, "
                          f"more than the {size}-byte file can hold")
            handle.seek(at + 3 * word)
            held = int(np.frombuffer(handle.read(first * word), kind).sum(dtype=np.uint64))
            if rest + held > size:
                raise bad(f"an array at offset {offset} says its compressed blocks hold {held} "
                          f"bytes, more than the file has after it")


def read_polylines(path, *, max_memory: float | None = None) -> HairArrays:
    """The line cells of a ``.vtp`` or legacy ``.vtk`` file as strands.

    Point data ``radius`` (or ``thickness``, taken as a radius) sets the
    radius; other point and cell arrays are kept as attributes (cell arrays
    are the strands' ``curve_data``). VTK's error messages become one
    :class:`HairFormatError`.
    """
    from ..mesh import _vtk as vtk
    from ..mesh._vtk import vtk_to_numpy

    where = repr(str(path))

    def bad(what):
        return HairFormatError(f"{where} is not a valid hair {_suffix(path)} file: {what}")

    size = Path(path).stat().st_size
    if size == 0:
        raise bad("it is empty")
    _check_vtk_header(path, size, max_memory, bad)
    if _suffix(path) == ".vtp":
        reader = vtk.vtkXMLPolyDataReader()
    else:
        reader = vtk.vtkPolyDataReader()
        reader.ReadAllScalarsOn()
        reader.ReadAllVectorsOn()
        reader.ReadAllFieldsOn()
    messages = []
    catcher = vtk.vtkStringOutputWindow()
    previous = vtk.vtkOutputWindow.GetInstance()
    vtk.vtkOutputWindow.SetInstance(catcher)
    verbosity = vtk.vtkLogger.GetCurrentVerbosityCutoff()
    vtk.vtkLogger.SetStderrVerbosity(vtk.vtkLogger.VERBOSITY_OFF)
    try:
        def note(caller, event):
            messages.append(event)

        for event in ("ErrorEvent", "WarningEvent"):
            reader.AddObserver(event, note)
        reader.SetFileName(str(path))
        reader.Update()
        text = catcher.GetOutput()
    finally:
        vtk.vtkOutputWindow.SetInstance(previous)
        vtk.vtkLogger.SetStderrVerbosity(verbosity)
    if text.strip() or messages:
        lines = [line.strip() for line in text.splitlines() if line.strip()]
        detail = next((line for line in lines if not line.startswith(("ERROR:", "Warning:", "Algo"))),
                      lines[-1] if lines else "")
        detail = re.sub(r"^vtk\w+ \(0x[0-9a-f]+\): ", "", detail)
        raise bad(f"VTK could not read it ({detail[:200] or 'error'})")
    mesh = reader.GetOutput()
    if mesh is None or mesh.GetNumberOfPoints() == 0:
        raise bad("it has no points")
    lines = mesh.GetLines()
    if lines is None or lines.GetNumberOfCells() == 0:
        raise bad(f"it has no line cells (polylines), so no strands: "
                  f"{mesh.GetNumberOfPolys()} polygons, {mesh.GetNumberOfStrips()} strips")
    offsets = vtk_to_numpy(lines.GetOffsetsArray()).astype(np.int64)
    connectivity = vtk_to_numpy(lines.GetConnectivityArray())
    all_points = vtk_to_numpy(mesh.GetPoints().GetData())
    n_points = len(all_points)
    if (offsets.size == 0 or offsets[0] != 0 or offsets[-1] != len(connectivity)
            or np.any(np.diff(offsets) < 0)):
        raise bad("its line cells' offsets do not rise from 0 to the connectivity's length")
    if _suffix(path) == ".vtk":
        _check_legacy_read(path, mesh, len(offsets) - 1, bad)
    if connectivity.size and (connectivity.min() < 0 or connectivity.max() >= n_points):
        raise bad(f"a line refers to point {int(connectivity.max())} of {n_points}")
    identity = (len(connectivity) == n_points
                and np.array_equal(connectivity, np.arange(n_points, dtype=connectivity.dtype)))
    rows = None if identity else connectivity
    points = (all_points if rows is None else all_points[rows]).astype(np.float32, copy=False)
    _check_finite(points, "points", bad)
    counts = np.diff(offsets)
    point_data, curve_data, radius = {}, {}, None
    pd = mesh.GetPointData()
    for i in range(pd.GetNumberOfArrays()):
        array = pd.GetArray(i)
        if array is None or array.GetName() is None:
            continue
        values = vtk_to_numpy(array)
        values = values if rows is None else values[rows]
        point_data[array.GetName()] = values
    n_verts = mesh.GetNumberOfVerts()
    cd = mesh.GetCellData()
    for i in range(cd.GetNumberOfArrays()):
        array = cd.GetArray(i)
        if array is None or array.GetName() is None:
            continue
        values = vtk_to_numpy(array)[n_verts:n_verts + len(counts)]  # lines follow the verts
        if len(values) == len(counts):
            curve_data[array.GetName()] = values
    for name in ("radius", "thickness"):
        if name in point_data and point_data[name].ndim == 1:
            radius = point_data.pop(name).astype(np.float64)
            _check_radius(radius, bad)
            break
    for name in ("strand_id", "s"):  # hairvtk's own, made again by the groom
        point_data.pop(name, None)
    if "cluster_id" in point_data and "cluster_id" not in curve_data and len(counts):
        ids = point_data.pop("cluster_id")
        curve_data["cluster_id"] = ids[offsets[:-1]] if len(ids) else ids
    metadata = {}  # the up axis and unit a USD file said (save_curves keeps them as field data)
    fields = mesh.GetFieldData()
    up, unit = fields.GetAbstractArray("up_axis"), fields.GetArray("meters_per_unit")
    if up is not None and up.GetNumberOfValues():
        if up.GetValue(0) not in ("Y", "Z"):
            raise bad(f"its up_axis must be 'Y' or 'Z', got {up.GetValue(0)!r}")
        metadata["up_axis"] = str(up.GetValue(0))
    if unit is not None and unit.GetNumberOfTuples():
        value = float(unit.GetValue(0))
        if not (np.isfinite(value) and value > 0):
            raise bad(f"its meters_per_unit must be a number > 0, got {value!r}")
        metadata["meters_per_unit"] = value
    return HairArrays(points, counts, radius, point_data, curve_data, metadata)


def _read_polylines_child(path, limit):
    return read_polylines(path, max_memory=limit)


def _check_legacy_read(path, mesh, n_lines, bad):
    """What the legacy header declares (points, lines, named arrays) against what VTK read.

    VTK's legacy reader stops quietly at a truncated section and returns what
    it read before; this makes that an error rather than a groom missing
    strands or attributes.
    """
    data = Path(path).read_bytes()
    version = re.match(rb"# vtk DataFile Version (\d+)\.(\d+)\r?\n", data)
    if version is None:
        raise bad("its first line is not '# vtk DataFile Version X.Y'")
    new_cells = int(version.group(1)) >= 5
    points = re.search(rb"(?m)^POINTS[ \t]+(\d+)", data)
    if points is None or int(points.group(1)) != mesh.GetNumberOfPoints():
        raise bad(f"VTK read {mesh.GetNumberOfPoints()} points, the header declares "
                  f"{points.group(1).decode() if points else 'none'} (truncated?)")
    lines = re.search(rb"(?m)^LINES[ \t]+(\d+)", data)
    declared = None if lines is None else int(lines.group(1)) - (1 if new_cells else 0)
    if declared != n_lines:
        raise bad(f"VTK read {n_lines} lines, the header declares {declared} (truncated?)")
    if re.search(rb"(?m)^(POINT_DATA|CELL_DATA)[ \t]+\d+[ \t]*(\r?\n\s*)?\Z", data):
        raise bad("truncated: it ends after a POINT_DATA or CELL_DATA line, before its arrays")
    names = {m.group(2).decode("ascii", "replace") for m in re.finditer(
        rb"(?m)^(SCALARS|VECTORS|NORMALS|TEXTURE_COORDINATES|TENSORS)[ \t]+(\S+)", data)}
    have = {mesh.GetPointData().GetArrayName(i) for i in range(mesh.GetPointData().GetNumberOfArrays())}
    have |= {mesh.GetCellData().GetArrayName(i) for i in range(mesh.GetCellData().GetNumberOfArrays())}
    missing = sorted(names - have)
    if missing:
        raise bad(f"VTK did not read its array {missing[0]!r} (truncated or damaged)")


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
    """A groom from :class:`HairArrays` (see :func:`load`)."""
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
    if cluster_ids is not None and (np.ndim(cluster_ids) != 1 or cluster_ids.dtype.kind not in "iu"):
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
    """Whether ``text`` names a file by a suffix :func:`load` reads (the CLI's ``FILE``)."""
    return isinstance(text, (str, os.PathLike)) and _suffix(text) in LOAD_SUFFIXES
