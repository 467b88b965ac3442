"""
A groom written in chunks: memory by the chunk, the same hair
==============================================================

A film-scale groom is its guides' children (``interpolate`` first in the stack).
:func:`hairvtk.io.stream.write_chunked` (``hairvtk export ... --chunk N``) grows them a
chunk at a time and writes each chunk to the one ``.usdc`` before the next is made, so
what is held grows with the chunk, not with the groom. Here 10,000 children with a clump
and a curl are written in chunks of three sizes; numpy's peak (``tracemalloc``) follows the
chunk (above a floor: the guides, every child's root draws, the clump's pass in blocks of
4,096), and every file reads back as the groom grown whole and written in one piece.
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
hairvtk.io.export(hairvtk.grow(params, output="curves"), folder / "whole.usdc")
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
