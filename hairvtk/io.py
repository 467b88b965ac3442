"""Files: atomic writes, PNG with metadata, mesh export, Cem Yuksel's ``.hair`` format.

Every write goes to a temporary file in the destination folder and is then
renamed over the target (``os.replace``), so a failed or killed write leaves
the old file or nothing, never a truncated one.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

from .params import ParamError


class OutputError(ParamError):
    """An output path cannot be written; the message names the path."""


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


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path``; on success rename it over ``path``.

    On any error (or interruption) the temporary file is removed and
    ``path`` is left as it was.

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
    fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp" + path.suffix,
                                    dir=path.parent if str(path.parent) else ".")
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        yield tmp
        with open(tmp, "rb+") as handle:
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise


def write_bytes_atomic(path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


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
    import numpy as np
    from PIL import Image, PngImagePlugin

    image = np.asarray(image)
    if image.ndim != 3 or image.shape[-1] not in (3, 4) or image.dtype != np.uint8:
        raise ValueError(f"image must be (h, w, 3|4) uint8, got {image.shape} {image.dtype}")
    info = PngImagePlugin.PngInfo()
    for key, value in (metadata or {}).items():
        info.add_text(str(key), str(value))
    with atomic_path(path) as tmp:
        Image.fromarray(image).save(tmp, format="PNG", pnginfo=info)
    return Path(path)


def read_png_metadata(path) -> dict:
    """Text chunks of a PNG file."""
    from PIL import Image

    with Image.open(path) as image:
        return dict(getattr(image, "text", {}))
