"""Atomic writes and PNG with metadata.

Every write goes to a temporary file in the destination folder and is then
renamed over the target (``os.replace``), so a failed or killed write leaves
the old file or nothing, never a truncated one.

Where the writer can write to any file name (our own bytes, PNG, and the
VTK writers for ``.vtp``, ``.vtk``, ``.stl``, ``.obj``, ``.gltf``), the
temporary file is created *unnamed* (Linux ``O_TMPFILE``) and only given a
name once it is complete, so even ``kill -9`` in the middle of a write leaves
no temporary file behind. Elsewhere a hidden named temporary file
``.NAME.hairvtk-PID-XXXX.tmp.SUFFIX`` is used. A process stopped by Ctrl-C or
SIGTERM removes its own (the command line takes SIGTERM as it takes Ctrl-C); one
left behind by a process killed outright (``kill -9``) is removed by the next
atomic write into the same folder, once its owner is gone: no process of that
PID, or only a newer one that started after the file was last written.
"""

from __future__ import annotations

import contextlib
import ctypes
import io as _pyio
import os
import re
import tempfile
from pathlib import Path

import numpy as np

from ..groom.errors import ParamError


class OutputError(ParamError):
    """An output path cannot be written; the message names the path."""


def check_output_path(path, *, suffixes=None, name: str = "output") -> Path:
    """Validate an output path before any work: known suffix, a folder that can hold it.

    The folder is tried for real: a temporary file is created in it and
    removed (permission bits say nothing on a kernel pseudo-filesystem such
    as ``/proc``, or a read-only mount).

    Parameters
    ----------
    path : str or Path
        The file to be written.
    suffixes : set of str, optional
        Lower-case suffixes allowed (with the dot, e.g. ``{".png"}``); default: any.
    name : str, default: "output"
        What the error messages call the path.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    OutputError
        For a suffix not in ``suffixes``, a missing, unwritable or full folder, or a
        folder at ``path``.
    """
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
    try:
        with tempfile.NamedTemporaryFile(dir=folder, suffix=".tmp",
                                         prefix=f".{path.name}.hairvtk-{os.getpid()}-probe-"):
            pass
    except OSError as error:
        raise OutputError(f"{name} folder cannot hold files: {str(folder)!r} "
                          f"({error.strerror or error})") from None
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


def _started(pid: int) -> float | None:
    """When process ``pid`` started (seconds since the epoch, to a second), from ``/proc``.

    ``None`` where that cannot be read.
    """
    try:
        with open(f"/proc/{pid}/stat", "rb") as handle:
            fields = handle.read().rsplit(b")", 1)[1].split()
        with open("/proc/stat", "rb") as handle:
            boot = next(int(line.split()[1]) for line in handle if line.startswith(b"btime "))
        return boot + int(fields[19]) / os.sysconf("SC_CLK_TCK")  # field 22: starttime
    except (OSError, ValueError, IndexError, StopIteration):
        return None


#: Seconds by which a process must have started after a temporary's last write for its PID
#: to count as reused (generous: the file's time may come from another clock, a file server's).
REUSED_PID_SLACK = 60.0


def _owner_alive(pid: int, written: float) -> bool:
    """Whether the process that wrote a temporary may still be writing it.

    ``pid`` wrote it, last at ``written``: a process of that PID exists and did not start after the
    write (if it did, the PID was given to a new process and the owner is gone).
    """
    if not _pid_alive(pid):
        return False
    started = _started(pid)
    return started is None or started <= written + REUSED_PID_SLACK


def remove_stale_temporaries(folder) -> list[Path]:
    """Remove hidden temporary files (and folders) left in ``folder`` by killed hairvtk processes.

    Only files and folders named like our temporaries (``.NAME.hairvtk-PID-XXXX.tmp...``)
    whose owner is gone are removed: no process of that PID exists, or the one that
    does started after the file was last written (the PID was reused). Returns the
    removed paths.

    Parameters
    ----------
    folder : str or Path
        The folder to clean (a missing or unreadable one: nothing is removed).

    Returns
    -------
    list of Path
        The files and folders removed.
    """
    removed = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    for entry in entries:
        match = _TEMP_NAME.match(entry.name)
        if match is None or entry.is_symlink():
            continue
        try:
            written = entry.stat(follow_symlinks=False).st_mtime
        except OSError:  # removed meanwhile
            continue
        if _owner_alive(int(match["pid"]), written):
            continue
        if entry.is_dir(follow_symlinks=False):  # an atomic_folder's
            import shutil

            shutil.rmtree(entry.path, ignore_errors=True)
            if not os.path.exists(entry.path):
                removed.append(Path(entry.path))
        else:
            with contextlib.suppress(OSError):
                os.unlink(entry.path)
                removed.append(Path(entry.path))
    return removed


@contextlib.contextmanager
def atomic_folder(path):
    """Yield a hidden temporary folder beside ``path``; on success it becomes ``path``.

    ``path`` must not exist, or be an empty folder (replaced). On any error or
    interruption the temporary folder and what was written into it are removed,
    so a folder of outputs appears whole or not at all (one left by a killed
    process is removed by the next atomic write into the same folder).

    Parameters
    ----------
    path : str or Path
        The folder to make.

    Yields
    ------
    Path
        The temporary folder to write into.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> target = pathlib.Path(tempfile.mkdtemp()) / "out"
    >>> with atomic_folder(target) as tmp:
    ...     _ = (tmp / "a.txt").write_text("hello")
    >>> sorted(p.name for p in target.iterdir())
    ['a.txt']
    """
    import shutil

    path = Path(path)
    folder = _folder(path)
    remove_stale_temporaries(folder)
    tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.hairvtk-{os.getpid()}-", suffix=".tmp",
                                dir=folder))
    try:
        os.chmod(tmp, 0o777 & ~_umask())
        yield tmp
        if path.is_dir() and not any(path.iterdir()):
            path.rmdir()
        os.rename(tmp, path)
        _fsync_dir(folder)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def _temp_name(path: Path, suffix: str = "") -> Path:
    """A fresh name for a temporary beside ``path``: ``.NAME.hairvtk-PID-XXXXXXXX.tmp SUFFIX``."""
    return _folder(path) / f".{path.name}.hairvtk-{os.getpid()}-{os.urandom(4).hex()}.tmp{suffix}"


def _create(name: Path) -> bool:
    """Create the empty file ``name`` with ordinary permissions; ``False`` if it exists."""
    try:
        fd = os.open(name, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)  # (less the umask)
    except FileExistsError:
        return False
    os.close(fd)
    return True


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

    Parameters
    ----------
    path : str or Path
        The file to write.

    Yields
    ------
    Path
        A hidden temporary file in ``path``'s folder, with ``path``'s suffix; write it
        inside the ``with`` block.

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
    with scratch_path(path, path.suffix) as tmp:
        yield tmp
        with open(tmp, "rb+") as handle:
            os.fsync(handle.fileno())
        os.replace(tmp, path)
        _fsync_dir(_folder(path))


@contextlib.contextmanager
def scratch_path(path, suffix: str = ""):
    """Yield a fresh, empty temporary file beside ``path``, removed when the block ends.

    Its name is that of :func:`atomic_path`'s temporaries (``.NAME.hairvtk-PID-XXXXXXXX.tmp``
    and ``suffix``), so one left by a killed process is swept like theirs. A file the block
    renamed away is not there to remove.

    Parameters
    ----------
    path : str or Path
        The file the scratch file is for (it is made in the same folder).
    suffix : str, default: ""
        The scratch file's suffix (writers that choose the format from it).

    Yields
    ------
    Path
        The scratch file.
    """
    path = Path(path)
    tmp = None
    try:
        for _ in range(100):
            # the name is kept before the file is made: Ctrl-C or SIGTERM between the two
            # still finds it to remove
            tmp = _temp_name(path, suffix)
            if _create(tmp):
                break
            tmp = None
        else:
            raise OSError(17, "no free temporary name", str(path))
        yield tmp
    finally:  # an error, Ctrl-C, SIGTERM (the command line's Terminated), or done
        if tmp is not None:
            with contextlib.suppress(OSError):
                tmp.unlink()


_AT_FDCWD = -100
_AT_SYMLINK_FOLLOW = 0x400


def _linkat():
    """Libc ``linkat`` (Python's ``os.link`` does not follow ``/proc/self/fd`` links)."""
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
    named = None
    try:
        source = f"/proc/self/fd/{fd}".encode()
        for _ in range(100):
            # kept before the link is made, as in atomic_path (a name taken already has this
            # process's PID in it: a dead namesake's leftover)
            named = _temp_name(path)
            if linkat(_AT_FDCWD, source, _AT_FDCWD, os.fsencode(named), _AT_SYMLINK_FOLLOW) == 0:
                break
            named = None
            error = ctypes.get_errno()
            if error != 17:  # EEXIST: try another name
                raise OSError(error, os.strerror(error), str(path))
        else:
            raise OSError(17, "no free temporary name", str(path))
        os.replace(named, path)
    except BaseException:
        if named is not None:
            with contextlib.suppress(OSError):
                named.unlink()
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
    """Write ``data`` to ``path`` atomically.

    Parameters
    ----------
    path : str or Path
    data : bytes or bytes-like

    Returns
    -------
    Path
        ``path``.
    """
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
    """Write ``text`` (UTF-8) to ``path`` atomically.

    Parameters
    ----------
    path : str or Path
    text : str

    Returns
    -------
    Path
        ``path``.
    """
    return write_bytes_atomic(path, text.encode("utf-8"))


def save_png(path, image, *, metadata: dict | None = None) -> Path:
    """Write an image as PNG atomically, with text ``metadata`` chunks.

    An RGB(A) ``uint8`` image, or a grey one of 8 or 16 bits.

    Parameters
    ----------
    path : str or Path
        Destination ``.png`` file.
    image : (h, w, 3) or (h, w, 4) uint8, or (h, w) uint8 or uint16 ndarray
    metadata : dict, optional
        Text chunks (for instance ``{"hairvtk:params": params.to_json()}``).

    Returns
    -------
    Path
        ``path``.
    """
    from PIL import Image, PngImagePlugin

    image = np.asarray(image)
    grey = image.ndim == 2 and image.dtype in (np.uint8, np.uint16)
    if not grey and (image.ndim != 3 or image.shape[-1] not in (3, 4) or image.dtype != np.uint8):
        raise ValueError(f"image must be (h, w, 3|4) uint8 or (h, w) uint8|uint16, got "
                         f"{image.shape} {image.dtype}")
    info = PngImagePlugin.PngInfo()
    for key, value in (metadata or {}).items():
        info.add_text(str(key), str(value))
    buffer = _pyio.BytesIO()
    Image.fromarray(image).save(buffer, format="PNG", pnginfo=info)
    return write_bytes_atomic(path, buffer.getvalue())


def read_png_metadata(path) -> dict:
    """Text chunks of a PNG file.

    Parameters
    ----------
    path : str or Path
        A PNG file (as written by :func:`save_png`).

    Returns
    -------
    dict of str to str
        Its text chunks (empty when it has none).
    """
    from PIL import Image

    with Image.open(path) as image:
        return dict(getattr(image, "text", {}))
