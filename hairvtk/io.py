"""Files: atomic writes, PNG with metadata, mesh export, Cem Yuksel's ``.hair`` format.

Every write goes to a temporary file in the destination folder and is then
renamed over the target (``os.replace``), so a failed or killed write leaves
the old file or nothing, never a truncated one.

Where the writer can write to any file name (our own bytes, PNG, and the
VTK writers for ``.vtp``, ``.vtk``, ``.stl``, ``.obj``, ``.gltf``), the
temporary file is created *unnamed* (Linux ``O_TMPFILE``) and only given a
name once it is complete, so even ``kill -9`` in the middle of a write leaves
no temporary file behind. Elsewhere a hidden named temporary file
``.NAME.hairvtk-PID-XXXX.tmp.SUFFIX`` is used; one left behind by a killed process is
removed by the next atomic write into the same folder.
"""

from __future__ import annotations

import contextlib
import ctypes
import io as _pyio
import os
import re
import struct
import tempfile
from pathlib import Path

import numpy as np

from .params import ParamError


class OutputError(ParamError):
    """An output path cannot be written; the message names the path."""


class HairFormatError(ValueError):
    """A ``.hair`` file is malformed; the message names the file and what is wrong."""


#: Suffixes :func:`export` writes.
EXPORT_SUFFIXES = (".vtp", ".vtk", ".ply", ".obj", ".stl", ".gltf", ".hair")


def check_output_path(path, *, suffixes=None, name: str = "output") -> Path:
    """Validate an output path before any work: known suffix, existing writable folder."""
    if not isinstance(path, (str, os.PathLike)) or not str(path):
        raise OutputError(f"{name} must be a file path, got {path!r}")
    path = Path(path)
    if suffixes is not None and path.suffix.lower() not in suffixes:
        raise OutputError(
            f"{name} must end in one of {', '.join(sorted(suffixes))}, got {str(path)!r}"
        )
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise OutputError(f"{name} folder does not exist: {str(folder)!r}")
    if not os.access(folder, os.W_OK):
        raise OutputError(f"{name} folder is not writable: {str(folder)!r}")
    if path.is_dir():
        raise OutputError(f"{name} is a folder, not a file: {str(path)!r}")
    return path


# ---------------------------------------------------------------- atomic writes

_TEMP_NAME = re.compile(r"^\..+\.hairvtk-(?P<pid>\d+)-[^.]+\.tmp")


def _folder(path: Path) -> Path:
    return path.parent if str(path.parent) else Path(".")


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return True
    return True


def remove_stale_temporaries(folder) -> list[Path]:
    """Remove hidden temporary files left in ``folder`` by killed hairvtk processes.

    Only files named like our temporaries (``.NAME.hairvtk-PID-XXXX.tmp...``) whose
    process no longer exists are removed. Returns the removed paths.
    """
    removed = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    for entry in entries:
        match = _TEMP_NAME.match(entry.name)
        if match is None or not entry.is_file(follow_symlinks=False):
            continue
        pid = int(match["pid"])
        if pid != os.getpid() and not _pid_alive(pid):
            with contextlib.suppress(OSError):
                os.unlink(entry.path)
                removed.append(Path(entry.path))
    return removed


def _named_temp(path: Path, suffix: str = "") -> Path:
    fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.hairvtk-{os.getpid()}-",
                                    suffix=".tmp" + suffix, dir=_folder(path))
    os.close(fd)
    os.chmod(tmp_name, 0o666 & ~_umask())  # mkstemp makes 0600; give the file ordinary permissions
    return Path(tmp_name)


def _fsync_dir(folder: Path) -> None:
    with contextlib.suppress(OSError):
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path``; on success rename it over ``path``.

    The temporary path keeps ``path``'s suffix (writers that choose the format
    from the suffix work). On any error (or interruption) the temporary file
    is removed and ``path`` is left as it was.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> target = pathlib.Path(tempfile.mkdtemp()) / "a.txt"
    >>> with atomic_path(target) as tmp:
    ...     _ = tmp.write_text("hello")
    >>> target.read_text()
    'hello'
    """
    path = Path(path)
    remove_stale_temporaries(_folder(path))
    tmp = _named_temp(path, path.suffix)
    try:
        yield tmp
        with open(tmp, "rb+") as handle:
            os.fsync(handle.fileno())
        os.replace(tmp, path)
        _fsync_dir(_folder(path))
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise


_AT_FDCWD = -100
_AT_SYMLINK_FOLLOW = 0x400


def _linkat():
    """libc ``linkat`` (Python's ``os.link`` does not follow ``/proc/self/fd`` links)."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        function = libc.linkat
    except (OSError, AttributeError):
        return None
    function.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_int]
    function.restype = ctypes.c_int
    return function


def _open_unnamed(folder: Path):
    """An ``O_TMPFILE`` descriptor in ``folder``, or ``None`` where unsupported."""
    flag = getattr(os, "O_TMPFILE", None)
    if flag is None or _linkat() is None or not Path("/proc/self/fd").is_dir():
        return None
    try:
        return os.open(folder, flag | os.O_RDWR, 0o666 & ~_umask())
    except OSError:
        return None


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _publish(fd: int, path: Path) -> None:
    """Give the complete unnamed file ``fd`` a temporary name, then rename it over ``path``."""
    os.fsync(fd)
    linkat = _linkat()
    for _ in range(100):
        tmp = _folder(path) / f".{path.name}.hairvtk-{os.getpid()}-{os.urandom(4).hex()}.tmp"
        source = f"/proc/self/fd/{fd}".encode()
        if linkat(_AT_FDCWD, source, _AT_FDCWD, os.fsencode(tmp), _AT_SYMLINK_FOLLOW) == 0:
            break
        error = ctypes.get_errno()
        if error != 17:  # EEXIST: try another name
            raise OSError(error, os.strerror(error), str(tmp))
    else:
        raise OSError(17, "no free temporary name", str(path))
    try:
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise
    _fsync_dir(_folder(path))


@contextlib.contextmanager
def _atomic_target(path):
    """Yield a file name to write ``path``'s new content to, for writers that ignore suffixes.

    On Linux the name is ``/proc/self/fd/N`` of an unnamed temporary file in
    the destination folder: nothing is visible in the folder until the file is
    complete. Elsewhere it is :func:`atomic_path`'s named temporary.
    """
    path = Path(path)
    remove_stale_temporaries(_folder(path))
    fd = _open_unnamed(_folder(path))
    if fd is None:
        with atomic_path(path) as tmp:
            yield str(tmp)
        return
    try:
        yield f"/proc/self/fd/{fd}"
        _publish(fd, path)
    finally:
        os.close(fd)


def write_bytes_atomic(path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically."""
    path = Path(path)
    remove_stale_temporaries(_folder(path))
    fd = _open_unnamed(_folder(path))
    if fd is None:
        with atomic_path(path) as tmp:
            tmp.write_bytes(data)
        return path
    try:
        view = memoryview(data)
        while view:
            written = os.write(fd, view[: 1 << 26])
            view = view[written:]
        _publish(fd, path)
    finally:
        os.close(fd)
    return path


def write_text_atomic(path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    return write_bytes_atomic(path, text.encode("utf-8"))


def save_png(path, image, *, metadata: dict | None = None) -> Path:
    """Write an RGB(A) ``uint8`` image as PNG atomically, with text ``metadata`` chunks.

    Parameters
    ----------
    path : str or Path
        Destination ``.png`` file.
    image : (h, w, 3) or (h, w, 4) uint8 ndarray
    metadata : dict, optional
        Text chunks (for instance ``{"hairvtk:params": params.to_json()}``).
    """
    from PIL import Image, PngImagePlugin

    image = np.asarray(image)
    if image.ndim != 3 or image.shape[-1] not in (3, 4) or image.dtype != np.uint8:
        raise ValueError(f"image must be (h, w, 3|4) uint8, got {image.shape} {image.dtype}")
    info = PngImagePlugin.PngInfo()
    for key, value in (metadata or {}).items():
        info.add_text(str(key), str(value))
    buffer = _pyio.BytesIO()
    Image.fromarray(image).save(buffer, format="PNG", pnginfo=info)
    return write_bytes_atomic(path, buffer.getvalue())


def read_png_metadata(path) -> dict:
    """Text chunks of a PNG file."""
    from PIL import Image

    with Image.open(path) as image:
        return dict(getattr(image, "text", {}))


# ---------------------------------------------------------------- mesh export


def export(groom, path, *, centerlines: bool = False) -> Path:
    """Write a groom to a mesh file, atomically; the format follows the suffix.

    Parameters
    ----------
    groom : hairvtk.Groom
    path : str or Path
        ``.vtp`` (every point array and the parameters JSON in field data
        ``params`` kept), ``.vtk`` (legacy, binary), ``.ply``, ``.obj``,
        ``.stl`` (triangles), ``.gltf`` (buffers inlined), or ``.hair`` (Cem
        Yuksel's format: the strands' centrelines, see :func:`write_hair`).
    centerlines : bool, default: False
        Write the strands' centre curves as polylines instead of their
        surfaces (not for ``.stl`` and ``.ply``, which drop lines).

    Returns
    -------
    Path

    Examples
    --------
    >>> import tempfile, pathlib, pyvista
    >>> from hairvtk import grow
    >>> groom = grow(clusters=2, strands_per_cluster=2, parts=3)
    >>> path = export(groom, pathlib.Path(tempfile.mkdtemp()) / "hair.vtp")
    >>> pyvista.read(path).n_points == groom.points.size // 3
    True
    """
    path = check_output_path(path, suffixes=EXPORT_SUFFIXES)
    suffix = path.suffix.lower()
    if suffix == ".hair":
        return write_groom_hair(groom, path)
    if centerlines and suffix in (".stl", ".ply"):
        raise OutputError(f"output {suffix} cannot hold centerlines (polylines), use .vtp, .vtk, "
                          f".obj, .gltf or .hair: {str(path)!r}")
    mesh = groom.centerlines if centerlines else groom.surface
    write_mesh(mesh, path)
    return path


def _polygons(mesh):
    """``mesh`` with its triangle strips as triangles (for writers that ignore strips)."""
    return mesh.triangulate() if mesh.n_cells and mesh.GetNumberOfStrips() else mesh


def write_mesh(mesh, path) -> Path:
    """Write ``pyvista.PolyData`` atomically in the format of ``path``'s suffix."""
    import vtk

    path = check_output_path(path, suffixes=EXPORT_SUFFIXES[:-1])
    suffix = path.suffix.lower()
    if suffix == ".ply":  # vtkPLYWriter appends ".ply" to other names: use a named temporary
        writer = vtk.vtkPLYWriter()
        writer.SetFileTypeToBinary()
        writer.SetInputData(_polygons(mesh))  # it writes polygons only, not strips
        with atomic_path(path) as tmp:
            _run_writer(writer, str(tmp), path)
        return path
    if suffix == ".vtp":
        writer = vtk.vtkXMLPolyDataWriter()
        writer.SetDataModeToAppended()
        writer.SetEncodeAppendedData(False)
        writer.SetCompressorTypeToZLib()
        writer.SetInputData(mesh)
    elif suffix == ".vtk":
        writer = vtk.vtkPolyDataWriter()
        writer.SetFileTypeToBinary()
        writer.SetInputData(mesh)
    elif suffix == ".stl":
        writer = vtk.vtkSTLWriter()
        writer.SetFileTypeToBinary()
        writer.SetInputData(mesh.triangulate() if mesh.n_cells else mesh)  # triangles only
    elif suffix == ".obj":
        writer = vtk.vtkOBJWriter()
        writer.SetInputData(mesh)
    else:  # .gltf: the writer wants a scene (blocks) of actors (blocks) of meshes
        actor = vtk.vtkMultiBlockDataSet()
        actor.SetNumberOfBlocks(1)
        actor.SetBlock(0, mesh)
        scene = vtk.vtkMultiBlockDataSet()
        scene.SetNumberOfBlocks(1)
        scene.SetBlock(0, actor)
        writer = vtk.vtkGLTFWriter()
        writer.SetInlineData(True)
        writer.SetInputData(scene)
    with _atomic_target(path) as target:
        _run_writer(writer, target, path)
    return path


def _run_writer(writer, target: str, path: Path) -> None:
    writer.SetFileName(target)
    if writer.Write() != 1:
        raise OSError(f"VTK could not write {str(path)!r} ({writer.GetClassName()})")


# ---------------------------------------------------------------- the .hair format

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
    from .strands import StrandEvaluator

    basis = StrandEvaluator(p.parts, p.samples_along, 3).grid.basis_u  # (samples_along, parts + 1)
    scale = p.thickness * (1.0 - p.taper * np.linspace(0.0, 1.0, p.parts + 1))
    return np.tile(np.asarray(basis) @ scale, groom.n_strands)


def write_groom_hair(groom, path) -> Path:
    """A groom's centrelines as a ``.hair`` file; thickness is the strand radius
    (``params.thickness``, per point when ``params.taper > 0``)."""
    from . import __version__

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
