"""
A file read in part
===================

What a render worker of ``hairvtk render FILE --workers N`` holds: its strands, not the file's.
:func:`hairvtk.io.load_chunk` reads a file's strand counts (:func:`hairvtk.io.strand_counts`),
then chunk ``k`` of ``n`` alone (:func:`hairvtk.load` with ``span=``): ``.hair`` and ``.npz``
by their bytes, USD and Alembic by the curves prims that hold the chunk. Every chunk is the
whole file's strands, bit for bit, drawn at the whole file's detail; here the three chunks of
a ``.hair`` file, each drawn alone at the same camera, and the file whole.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import hairvtk
from hairvtk.io import export, load_chunk, strand_counts
from hairvtk.sweep.chunk_tasks import subset
from hairvtk.view import render
from hairvtk.view.camera import resolve_camera

grown = hairvtk.grow(hairvtk.load_preset("fig13", clusters=40, strands_per_cluster=25))
path = export(grown, Path(tempfile.mkdtemp()) / "messy.hair")
whole = hairvtk.load(path)
print(f"{len(strand_counts(path))} strands; samples along: {whole.samples_along}")

chunks = [load_chunk(path, k, 3) for k in range(3)]
for groom, start, stop, n in chunks:  # the same strands as the whole file's
    same = np.array_equal(groom.control_points, subset(whole, start, stop).control_points)
    print(f"strands {start}..{stop - 1} of {n}: {groom.n_strands} read, the same: {same}")

camera = resolve_camera(whole, None, (320, 240))  # every chunk at the whole file's framing
fig, axes = plt.subplots(1, 4, figsize=(13, 3.2))
pictures = [(f"chunk {k}: {start}..{stop - 1}", groom) for k, (groom, start, stop, _) in
            enumerate(chunks)] + [("the file whole", whole)]
for ax, (title, groom) in zip(axes, pictures):
    ax.imshow(render(groom, window_size=(320, 240), lod="auto", camera=camera))
    ax.set_title(title)
    ax.axis("off")
fig.tight_layout()
plt.show()
