"""Reading a file in a child process, for readers whose library can crash on a damaged file.

:func:`read_isolated` runs a reader (usd-core's crate reader, VTK's legacy
reader) in a child, this module run as a program::

    python -m hairvtk.io.sandbox MODULE FUNCTION PATH OUT LIMIT [INT ...]

The child limits its address space to the memory guard's ``LIMIT`` plus the
interpreter's own mappings, calls ``MODULE.FUNCTION(PATH, LIMIT, *INTS)``
and writes the :class:`~hairvtk.io.arrays.HairArrays` it returns to ``OUT``
(an ``.npz``, :func:`~hairvtk.io.arrays.save_arrays`). A reader's error
comes back as one JSON line on its standard output and exit status 3; a
crash, or memory exhausted past the limit, is the parent's one
:class:`~hairvtk.io.HairFormatError` line naming the file, instead of
taking the caller down.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from .errors import HairFormatError

__all__ = ["read_isolated"]

#: The child's exit status when the reader raised (its error is the last line of its output).
READER_FAILED = 3
#: Address space the child may map beyond the guard's limit: the interpreter's and the
#: reader library's own mappings.
OWN_MAPPINGS = 4 * 2**30


def read_isolated(module: str, function: str, path, limit: float, *args, library: str):
    """Run the reader ``module.function(path, limit, *args)`` in a child process.

    Parameters
    ----------
    module, function : str
        The reader, by name (the child imports it).
    path : str or Path
        The file.
    limit : float
        The memory guard's limit in bytes (:func:`hairvtk.io.arrays.read_limit`).
    *args : int
        More arguments of the reader.
    library : str
        What reads the file, for the message (``"VTK"``, ``"usd-core"``).

    Returns
    -------
    HairArrays
        What the reader returned, through a temporary ``.npz`` file.

    Raises
    ------
    HairFormatError
        The reader's error, or the child crashed or failed (naming the file and the library).
    MemoryLimitError
        The reader's memory guard refused the file.
    """
    import signal
    import subprocess
    import tempfile

    from ..groom.errors import MemoryLimitError
    from .arrays import load_arrays

    with tempfile.TemporaryDirectory(prefix="hairvtk-read-") as folder:
        out = Path(folder) / "curves.npz"
        done = subprocess.run([sys.executable, "-m", __name__, module, function, str(path),
                               str(out), repr(float(limit)), *map(str, args)],
                              capture_output=True, text=True, errors="replace")
        if done.returncode == 0:
            return load_arrays(out)
    where, suffix = repr(str(path)), Path(path).suffix.lower()
    if done.returncode == READER_FAILED:
        report = json.loads(done.stdout.strip().splitlines()[-1])
        if report["kind"] == "MemoryLimitError":
            raise MemoryLimitError(report["message"], need=report["need"], limit=report["limit"])
        raise HairFormatError(report["message"])
    if done.returncode < 0:
        name = signal.Signals(-done.returncode).name
        raise HairFormatError(f"{where} is not a valid hair {suffix} file: {library} "
                              f"crashed reading it ({name}): the file is damaged")
    lines = [line for line in done.stderr.splitlines() if line.strip()]
    raise HairFormatError(f"{where} is not a valid hair {suffix} file: {library} failed "
                          f"reading it (exit status {done.returncode}"
                          f"{': ' + lines[-1][:200] if lines else ''})")


def main(argv=None) -> int:
    """The child: ``MODULE FUNCTION PATH OUT LIMIT [INT ...]`` (see the module's notes).

    Parameters
    ----------
    argv : list of str, optional
        Default ``sys.argv[1:]``.

    Returns
    -------
    int
        0 with the arrays written to ``OUT``; :data:`READER_FAILED` with the
        reader's error as a JSON line on the standard output.
    """
    import importlib
    import resource

    from .arrays import save_arrays

    module, function, path, out, limit, *args = sys.argv[1:] if argv is None else argv
    limit = float(limit)
    address_space = int(limit) + OWN_MAPPINGS
    resource.setrlimit(resource.RLIMIT_AS, (address_space, address_space))
    try:
        read = getattr(importlib.import_module(module), function)
        save_arrays(read(path, limit, *map(int, args)), out)
    except Exception as error:  # noqa: BLE001 - every error goes back to the parent
        print(json.dumps({"kind": type(error).__name__, "message": str(error),
                          "need": getattr(error, "need", 0), "limit": getattr(error, "limit", 0)}))
        return READER_FAILED
    return 0


if __name__ == "__main__":
    sys.exit(main())
