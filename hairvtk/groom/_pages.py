"""Memory tricks, in one place: large fresh arrays on ordinary pages, and work on the side.

numpy asks Linux for transparent huge pages (``madvise(MADV_HUGEPAGE)``) for
every large array; where the kernel then compacts memory on the spot (THP
``defrag`` set to ``madvise``, as on these machines), the first touch of a
large groom's arrays stalls. :func:`empty` gives the arrays of the
tessellation and the mesh ``MADV_NOHUGEPAGE`` right after they are made,
before any page is touched: the advice is the array's own, and nothing
process-wide changes. Elsewhere (other systems, small arrays) it is
``np.empty``.

:func:`alongside` runs a second job (the mesh's topology) on a side thread
while this thread tessellates, for grooms large enough that writing fresh
memory is much of the work: the side job is a few large numpy calls that
release the GIL. Below :data:`SIDE_THREAD_ABOVE` bytes it runs after the
first, on this thread. ``docs/benchmarks.md`` has what both measure.
"""

from __future__ import annotations

import ctypes
import functools
import mmap
import sys
from concurrent.futures import ThreadPoolExecutor

import numpy as np

#: Arrays larger than this (bytes) are advised onto ordinary pages.
SMALL_PAGES_ABOVE = 32 * 2**20
#: Linux's ``madvise`` advice for "no transparent huge pages here".
MADV_NOHUGEPAGE = 15
#: Side jobs for outputs larger than this (bytes) run on a side thread (see :func:`alongside`).
SIDE_THREAD_ABOVE = 256 * 2**20


def alongside(work, side, *, n_bytes: int):
    """``(work(), side())``: ``side`` on a side thread while ``work`` runs here, for large outputs.

    Both must be independent (no shared writes). Results are the same either
    way; only the time differs.
    """
    if n_bytes <= SIDE_THREAD_ABOVE:
        return work(), side()
    with ThreadPoolExecutor(1) as pool:
        future = pool.submit(side)
        return work(), future.result()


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
