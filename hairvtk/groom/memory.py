"""The memory guard: what a groom will take, refused before it is grown, and page policy."""

from __future__ import annotations

import contextlib
import functools

from .params import HairParams, ParamError

#: Strands grown per batch (see :mod:`hairvtk.groom`); sets the working space.
SPAN = 1024


class MemoryLimitError(ParamError):
    """The groom would take more memory than allowed (``need`` and ``limit`` in bytes)."""

    def __init__(self, message, *, need: int = 0, limit: float = 0.0):
        super().__init__(message)
        self.need, self.limit = need, limit


def bytes_per_strand(params: HairParams) -> int:
    """Bytes one strand takes in the final mesh and its arrays (and its share while growing)."""
    m = params.samples_along * params.samples_around
    strips = (params.samples_along - 1) * 2 * params.samples_around
    # float32 points, normals, (s, around) tcoords, s; int32 strand and cluster ids; int32 strips
    mesh = m * (12 + 12 + 8 + 4 + 4 + 4) + strips * 4
    k = params.parts + 1
    # float64 ring centres and offsets, spines, draws, roots, normals, uv; float32 ring frames
    arrays = k * 3 * 8 * 2 + params.samples_along * 3 * 8 + params.parts * 3 * 8 + 8 * 8 + k * 9 * 4
    return mesh + arrays


#: Strands per block of the per-strand geometry (see :mod:`hairvtk.strands`).
STRAND_BLOCK = 8192


def estimate_bytes(params: HairParams) -> int:
    """Estimated bytes of the groom before it is grown (mesh, arrays, working space)."""
    n = params.n_strands
    k = params.parts + 1
    span = min(n, SPAN) * (9 * k + 36 * params.samples_along) * 4  # one span's evaluation
    block = min(n, STRAND_BLOCK) * k * 3 * 8 * 12  # one block's frames and offsets
    return n * bytes_per_strand(params) + span + block


def available_memory() -> int:
    """Bytes of memory available now (``MemAvailable``), or 8 GiB if unknown."""
    try:
        with open("/proc/meminfo") as handle:
            for line in handle:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return 8 * 2**30


def memory_limit(params: HairParams) -> float:
    """Bytes a groom may take: ``params.max_memory``, else half the available memory."""
    return params.max_memory if params.max_memory is not None else available_memory() / 2


def check_memory(params: HairParams) -> int:
    """Refuse a groom whose estimate is over :func:`memory_limit`; returns the estimate."""
    need = estimate_bytes(params)
    limit = memory_limit(params)
    if need > limit:
        raise MemoryLimitError(
            f"the groom needs about {need / 2**30:.3g} GiB ({params.n_strands} strands x "
            f"{params.samples_along}x{params.samples_around} samples), over the limit of "
            f"{limit / 2**30:.3g} GiB; lower clusters, strands_per_cluster or samples, "
            f"or raise max_memory (--max-memory BYTES)", need=need, limit=limit)
    return need


#: Grooms estimated above this many bytes are built on ordinary 4 KiB pages.
SMALL_PAGES_ABOVE = 32 * 2**20


@contextlib.contextmanager
def page_policy(n_bytes: int):
    """Build grooms over :data:`SMALL_PAGES_ABOVE` bytes on ordinary pages.

    numpy asks Linux for transparent huge pages (``madvise``) for large arrays;
    on these machines a fresh process rarely finds free huge pages, and each
    allocation then stalls in compaction. Measured here, growing and meshing
    in a fresh process: 10,000 strands took 0.11-0.35 s (mostly 0.35) with
    huge pages and 0.14-0.17 s without; 100,000 strands 5.8 s against 1.9 s.
    The 5,000-strand figure is no faster with them (0.07-0.09 s either way,
    and 45-51 against 57 ms when regrown in one process), since a side
    thread maps the pages ahead of the evaluation (:func:`prefault`). The
    setting is numpy's and process-wide, so it is restored on exit."""
    try:
        from numpy._core import multiarray  # numpy >= 2
    except ImportError:  # pragma: no cover - numpy 1.x
        from numpy.core import multiarray

    setter = getattr(multiarray, "_set_madvise_hugepage", None)
    if setter is None or n_bytes <= SMALL_PAGES_ABOVE:
        yield
        return
    previous = setter(False)
    try:
        yield
    finally:
        setter(previous)


#: ``madvise`` advice that populates pages as if written (Linux 5.14 and later).
MADV_POPULATE_WRITE = 23
#: Bytes populated per ``madvise`` call (see :func:`prefault`).
PREFAULT_PIECE = 1 << 20


def prefault(array) -> bool:
    """Map the pages of ``array``'s memory now, as a first write would (zero-filled).

    The first write to fresh memory costs a page fault per 4 KiB page, a
    good part of building a large groom; doing it here, on a side thread,
    takes that work off the thread that then computes into the array. Uses
    ``madvise(MADV_POPULATE_WRITE)`` (one system call, the GIL released);
    returns ``False``, leaving the array as it was, where that is not
    available (other systems, older kernels).
    """
    import ctypes
    import mmap
    import sys

    if not sys.platform.startswith("linux") or array.nbytes == 0:
        return False
    libc = _libc()
    if libc is None:
        return False
    start = array.__array_interface__["data"][0]
    first = -(-start // mmap.PAGESIZE) * mmap.PAGESIZE  # whole pages inside the buffer only
    last = (start + array.nbytes) // mmap.PAGESIZE * mmap.PAGESIZE
    if last <= first:
        return False
    # In pieces: the kernel holds the address space's lock for each call, and a long
    # hold would stall the other threads' allocations (mmap, munmap) behind it.
    for piece in range(first, last, PREFAULT_PIECE):
        size = min(PREFAULT_PIECE, last - piece)
        if libc.madvise(ctypes.c_void_p(piece), ctypes.c_size_t(size),
                        ctypes.c_int(MADV_POPULATE_WRITE)) != 0:
            return False
    return True


@functools.lru_cache(maxsize=1)
def _libc():
    import ctypes

    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.madvise.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.c_int]
        libc.madvise.restype = ctypes.c_int
        return libc
    except (OSError, AttributeError):  # pragma: no cover - no libc
        return None


#: Grooms estimated above this many bytes get a second side thread for their memory ...
PARALLEL_TOUCH_ABOVE = 1024 * 2**20
#: ... when they are larger than any groom this process has grown before (bytes).
_largest_grown = [0]


def side_threads(n_bytes: int) -> int:
    """Threads beside the evaluating one that map a groom's pages and fill its topology.

    One, or two for a groom over :data:`PARALLEL_TOUCH_ABOVE` that is the largest
    this process has grown (on machines with two cores or more). These virtual
    machines hand freed memory back to their host, and the first touch of
    memory the host has not backed is slow and runs better in parallel:
    100,000 strands in a fresh process took 1.11-1.36 s with two side threads
    and 1.24-1.61 s with one. Regrown in one process, the memory the last
    groom freed is still backed, and a second side thread only competes with
    the evaluation for the cores: 10k -> 100k strands took 8.5-9.2x the time
    with one and 10.0-10.4x with two (best of 5 rounds each).
    """
    largest, _largest_grown[0] = _largest_grown[0], max(_largest_grown[0], n_bytes)
    cold = n_bytes > largest
    return 2 if n_bytes > PARALLEL_TOUCH_ABOVE and cold and threads() >= 2 else 1


def threads() -> int:
    """Threads that grow batches side by side (numpy and BLAS release the GIL)."""
    import os

    count = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return max(1, min(4, count or 1))
