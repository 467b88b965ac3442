"""Large fresh arrays on ordinary 4 KiB pages: hairvtk's one memory trick, in one place.

numpy asks Linux for transparent huge pages (``madvise(MADV_HUGEPAGE)``) for
every large array; where the kernel then compacts memory on the spot (THP
``defrag`` set to ``madvise``, as on these machines), the first touch of a
large groom's arrays stalls. :func:`empty` gives the arrays of the
tessellation and the mesh ``MADV_NOHUGEPAGE`` right after they are made,
before any page is touched: the advice is the array's own, and nothing
process-wide changes. Elsewhere (other systems, small arrays) it is
``np.empty``. ``docs/benchmarks.md`` has what it measures.
"""

from __future__ import annotations

import ctypes
import functools
import mmap
import sys

import numpy as np

#: Arrays larger than this (bytes) are advised onto ordinary pages.
SMALL_PAGES_ABOVE = 32 * 2**20
#: Linux's ``madvise`` advice for "no transparent huge pages here".
MADV_NOHUGEPAGE = 15


def empty(shape, dtype) -> np.ndarray:
    """``np.empty(shape, dtype)``, on ordinary pages when it is over :data:`SMALL_PAGES_ABOVE`."""
    array = np.empty(shape, dtype)
    if array.nbytes > SMALL_PAGES_ABOVE and sys.platform.startswith("linux"):
        libc = _libc()
        if libc is not None:
            start = array.__array_interface__["data"][0]
            first = start // mmap.PAGESIZE * mmap.PAGESIZE
            libc.madvise(ctypes.c_void_p(first), ctypes.c_size_t(start + array.nbytes - first),
                         ctypes.c_int(MADV_NOHUGEPAGE))  # advice only: a failure changes nothing
    return array


@functools.lru_cache(maxsize=1)
def _libc():
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.madvise.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.c_int]
        libc.madvise.restype = ctypes.c_int
        return libc
    except (OSError, AttributeError):  # pragma: no cover - no libc
        return None
