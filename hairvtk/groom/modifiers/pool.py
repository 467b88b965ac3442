"""The thread pool of the modifier stack: blocks of strands, shared by two threads.

Every modifier works through its strands in blocks that stay in the CPU
cache (:func:`blocks`), and :func:`each_block` shares the blocks between
this thread and one pooled thread (:func:`each_part`, which shares any
independent parts). The blocks are disjoint and every random draw is made
before them, so the result does not depend on the block size or the threads,
only the speed. This is the one place the stack uses threads (its measured
gain is in ``docs/benchmarks.md``).
"""

from __future__ import annotations

import os

#: Points in one block of strands: a block's working arrays stay in the CPU cache (2^14 and
#: 2^15 run alike on one thread; 2^15 halves the two threads' meetings).
BLOCK_POINTS = 1 << 15


def blocks(n: int, m: int):
    """Slices of strands, each about :data:`BLOCK_POINTS` points of ``m`` a strand.

    Every modifier runs over these blocks, each block vectorized over its
    strands and points; the loop runs over blocks, not over strands.

    Parameters
    ----------
    n : int
        Strands.
    m : int
        Points a strand.

    Returns
    -------
    list of slice
        Consecutive, disjoint slices covering ``range(n)``, each at least one strand.
    """
    step = max(1, BLOCK_POINTS // max(m, 1))
    return [slice(start, min(start + step, n)) for start in range(0, n, step)]


#: Most threads that share a modifier's blocks: numpy lets go of the interpreter inside each
#: block's operations, so a second core takes every other block, the output identical (the
#: gain is measured by ``scripts/bench_groom.py``; figures in ``docs/benchmarks.md``).
THREADS = 2
#: The environment variables that limit the threads (the first set one wins): hairvtk's own,
#: then the ones Dask's workers, OpenMP and OpenBLAS set for a process pinned to N threads.
THREAD_LIMITS = ("HAIRVTK_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS")


def modifier_threads() -> int:
    """Threads the stack may use now: :data:`THREADS`, within the process's limits.

    The limits are the first of :data:`THREAD_LIMITS` that is set (a Dask
    worker pinned to one thread sets ``OMP_NUM_THREADS=1``) and the CPUs the
    process may run on. The result does not depend on it (every draw is made
    before the blocks), only the speed.

    Returns
    -------
    int
        From 1 to :data:`THREADS`.

    Raises
    ------
    ValueError
        When the first limit set is not a whole number.
    """
    limit = THREADS
    for name in THREAD_LIMITS:
        value = os.environ.get(name, "").strip()
        if value:
            try:
                limit = min(limit, max(1, int(value)))
            except ValueError:
                raise ValueError(f"{name} must be a whole number of threads, "
                                 f"got {value!r}") from None
            break
    try:
        cpus = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # not on Linux
        cpus = os.cpu_count() or 1
    return max(1, min(limit, cpus))


_POOL = []
# a forked child has the pool but not its thread: it starts its own
os.register_at_fork(after_in_child=_POOL.clear)


def each_block(work, n: int, m: int):
    """``work(block)`` for every one of :func:`blocks`, shared among threads.

    :func:`modifier_threads` says how many (:func:`each_part` shares them).
    The blocks are disjoint slices of strands and every random draw is made
    before them, so the result is the same whatever the threads; the first
    error of a block is raised. The one place the stack uses threads.

    Parameters
    ----------
    work : callable
        ``work(block)`` for a slice ``block`` of strands; writes its results
        into arrays made before.
    n : int
        Strands.
    m : int
        Points a strand.
    """
    chunks = blocks(n, m)
    if len(chunks) < 2 * modifier_threads():  # too few blocks to share
        for block in chunks:  # over blocks of strands
            work(block)
        return
    each_part(work, chunks)


def each_part(work, parts):
    """``work(part)`` for every one of ``parts``, shared between this thread and a pooled one.

    This thread takes the even parts and one pooled thread the odd ones (two
    long tasks, not one a part: the threads then seldom wait for each other's
    interpreter), when :func:`modifier_threads` allows two. The parts must be
    independent (disjoint writes), so the result does not depend on how they
    are shared; the first error is raised.

    Parameters
    ----------
    work : callable
        ``work(part)`` for one of ``parts``.
    parts : sequence
        What ``work`` is called on, such as :func:`blocks` or slices of clusters.
    """
    if modifier_threads() < 2 or len(parts) < 2:
        for part in parts:  # over the (few) parts or blocks
            work(part)
        return
    from concurrent.futures import ThreadPoolExecutor, wait

    if not _POOL:
        _POOL.append(ThreadPoolExecutor(THREADS - 1, thread_name_prefix="hairvtk-modifiers"))

    def _share(own):
        for part in own:  # over this thread's parts or blocks of strands
            work(part)

    other = _POOL[0].submit(_share, parts[1::2])
    try:
        _share(parts[::2])
    except BaseException:
        wait([other])  # the pooled thread's writes end before the error
        raise
    other.result()


#: Bytes a point of a block the blocks' working space takes at most (every modifier's
#: temporaries of a block, and the fine samples of
#: :func:`~hairvtk.groom.modifiers.stack._dense_state`).
BLOCK_POINT_BYTES = 160


def block_work(n: int, m: int) -> int:
    """Bytes of the blocks' working space for ``n`` strands of ``m`` points (:func:`each_block`).

    One block a thread, each :data:`BLOCK_POINTS` points or one strand, at most all of them.

    Parameters
    ----------
    n : int
        Strands.
    m : int
        Points a strand.

    Returns
    -------
    int
        Bytes, at :data:`BLOCK_POINT_BYTES` a point of a block.
    """
    return min(THREADS, n) * min(n * m, max(BLOCK_POINTS, m)) * BLOCK_POINT_BYTES
