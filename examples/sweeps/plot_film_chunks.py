"""
A groom written in chunks: memory by the chunk, the same hair
==============================================================

A film-scale groom is its guides' children (``interpolate`` first in the stack).
:func:`hairvtk.io.stream.write_chunked` (``hairvtk export ... --chunk N``) grows them a
chunk at a time and writes each chunk to the one ``.usdc`` before the next is made, so
what is held grows with the chunk, not with the groom. Here 10,000 children with a clump
and a curl are written in chunks of three sizes; numpy's peak (``tracemalloc``) follows the
chunk (above a floor: the guides, the clump's pass in blocks of 4,096), and every file
reads back as the groom grown whole and written in one piece.
"""

import tempfile
import tracemalloc
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import hairvtk
import hairvtk.io
from hairvtk.io.stream import write_chunked

params = hairvtk.HairParams(clusters=10, strands_per_cluster=10, parts=6, modifiers=[
    {"type": "interpolate", "count": 10_000},
    {"type": "clump", "tightness": 0.8},
    {"type": "curl", "radius": 0.5, "frequency": 0.05}])
folder = Path(tempfile.mkdtemp())
grown = hairvtk.grow(params, output="curves")  # the whole groom, in one piece
hairvtk.io.export(grown, folder / "whole.usdc")
whole = hairvtk.load(folder / "whole.usdc").strands.points

chunks, peaks = [1_000, 4_000, 10_000], []
for chunk in chunks:
    tracemalloc.start()
    path, n, n_chunks = write_chunked(params, folder / f"film-{chunk}.usdc", chunk=chunk)
    peaks.append(tracemalloc.get_traced_memory()[1] / 2**20)
    tracemalloc.stop()
    same = np.array_equal(hairvtk.load(path).strands.points, whole)
    print(f"chunks of {chunk:>6,}: {n_chunks:>2} prims, numpy's peak {peaks[-1]:6.1f} MiB, "
          f"the whole groom's points: {same}")

fig, ax = plt.subplots(figsize=(5, 3.2))
ax.plot(chunks, peaks, "o-")
ax.set_xlabel("strands a chunk (of 10,000)")
ax.set_ylabel("numpy's peak (MiB)")
ax.set_ylim(0, None)
ax.set_title("Written in chunks: memory grows with the chunk")
fig.tight_layout()
plt.show()

# %%
# Split between workers
# ---------------------
# ``hairvtk render GROOM --workers N`` splits the children into ``K`` spans, one a worker.
# What every span needs of the whole groom, the clump's sums of its clusters, is made once
# (:func:`hairvtk.groom.chunk_globals`, one task) and handed to every worker, which then grows
# its span alone: its own roots' draws, no child outside it. Its peak falls with ``K``.
from hairvtk.groom import chunk_globals, grow_chunks  # noqa: E402

shared = chunk_globals(params, chunk=2_500)
n_workers, worker_peaks = [1, 2, 4, 8], []
for k in n_workers:
    span = (0, 10_000 // k)
    tracemalloc.start()
    ((start, part),) = grow_chunks(params, chunk=span[1], span=span, shared=shared)
    worker_peaks.append(tracemalloc.get_traced_memory()[1] / 2**20)
    tracemalloc.stop()
    m = part.strands.uniform_count()
    same = np.array_equal(part.strands.points, grown.strands.points[:span[1] * m])
    print(f"{k} workers: a worker's span of {span[1]:>6,}, numpy's peak "
          f"{worker_peaks[-1]:6.1f} MiB, the whole groom's strands: {same}")

fig, ax = plt.subplots(figsize=(5, 3.2))
ax.plot(n_workers, worker_peaks, "o-")
ax.set_xlabel("workers (spans of 10,000)")
ax.set_ylabel("a worker's numpy peak (MiB)")
ax.set_ylim(0, None)
ax.set_title("Split between workers: a worker holds its span")
fig.tight_layout()
plt.show()
