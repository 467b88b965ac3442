"""The arrays of a groom's strand mesh, allocated at once and made ready on side threads.

Building a large groom is as much first touches of fresh memory as arithmetic
(a page fault per 4 KiB page: 2.3 GB at 100,000 strands). The thread that
evaluates the strands should only compute, so a side thread first maps the
points' and normals' pages, span by span ahead of it
(:func:`hairvtk.memory.prefault`), then writes the connectivity and point data
(:class:`hairvtk.topology.StrandTopology`). Both are a few large calls that
release the GIL, so they cost the evaluating thread nothing but memory
bandwidth.
"""

from __future__ import annotations

import numpy as np

from .memory import SPAN, bytes_per_strand, page_policy, prefault
from ..mesh.topology import StrandTopology


def spans(n: int) -> list[tuple[int, int]]:
    """Fixed spans of :data:`hairvtk.memory.SPAN` strands, whatever the number of threads."""
    return [(start, min(start + SPAN, n)) for start in range(0, n, SPAN)]


class MeshBuffers:
    """Points, normals and topology of ``len(cluster_ids)`` strands, prepared on ``executor``.

    Parameters
    ----------
    executor : concurrent.futures.Executor
        Runs the page population and the topology (it must outlive them:
        call :meth:`topology` before shutting it down, or let its shutdown wait).
    params : HairParams
    cluster_ids : (n,) int array
    with_topology : bool, default: True
        Also allocate and fill the topology (else :meth:`topology` returns ``None``).

    Attributes
    ----------
    points, normals : (n, samples_along, samples_around, 3) float32 ndarray
        Uninitialized; the caller evaluates into them.
    """

    def __init__(self, executor, params, cluster_ids, *, with_topology: bool = True):
        n = len(cluster_ids)
        along, around = params.samples_along, params.samples_around
        with page_policy(n * bytes_per_strand(params)):
            self.points = np.empty((n, along, around, 3), dtype=np.float32)
            self.normals = np.empty_like(self.points)
            self._topology = (StrandTopology(n, along, around, cluster_ids) if with_topology
                              else None)
        self._futures = [executor.submit(self._prefault, start, stop) for start, stop in spans(n)]
        if with_topology:
            self._futures += [executor.submit(self._topology.fill, start, stop)
                              for start, stop in spans(n)]

    def _prefault(self, start, stop):
        prefault(self.points[start:stop])
        prefault(self.normals[start:stop])

    def topology(self) -> dict | None:
        """The filled topology arrays (see :func:`hairvtk.topology.strand_topology`); waits for them."""
        for future in self._futures:
            future.result()
        return None if self._topology is None else self._topology.arrays
