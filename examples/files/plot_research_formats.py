"""
Research formats: TressFX and CT2Hair
=====================================

Strand-reconstruction papers publish their grooms as USC-HairSalon ``.data``, CT2Hair ``.bin``
and AMD TressFX ``.tfx``. :func:`hairvtk.load` reads all three. TressFX holds strands of one
power-of-two vertex count, so :func:`hairvtk.io.tressfx.write_tfx` (``hairvtk convert IN
OUT.tfx --vertices-per-strand N``) resamples every strand evenly along its length. CT2Hair's
``.bin`` is read only; here one is written from its published layout (an int32 strand count,
then per strand an int32 point count and rows of 7 float32: position, direction, label) to
show what the reader makes of it.
"""

import tempfile
import warnings
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import hairvtk
from hairvtk.io.tressfx import write_tfx
from hairvtk.view import render

grown = hairvtk.grow(hairvtk.load_preset("curly", clusters=6, strands_per_cluster=8))
folder = Path(tempfile.mkdtemp())
spines = grown.strands                                # the curves a file holds
coarse = hairvtk.load(write_tfx(folder / "curly8.tfx", spines.points, spines.counts,
                                vertices_per_strand=8))
fine = hairvtk.load(write_tfx(folder / "curly32.tfx", spines.points, spines.counts,
                              vertices_per_strand=32))
print(coarse.strands, "\n", fine.strands)

# A CT2Hair .bin, from the published layout: one NaN strand, which the reader skips.
rows = []
for i, (start, stop) in enumerate(zip(spines.offsets[:-1], spines.offsets[1:])):
    points = spines.points[start:stop]
    direction = np.gradient(points, axis=0)
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    rows.append(np.column_stack([points, direction, np.full(len(points), i % 3)]))
rows[5][2, 0] = np.nan
with open(folder / "curly.bin", "wb") as out:
    out.write(np.int32(len(rows)).tobytes())
    for strand in rows:
        out.write(np.int32(len(strand)).tobytes() + strand.astype("<f4").tobytes())
with warnings.catch_warnings():                       # the skipped strand is a warning
    warnings.simplefilter("ignore", hairvtk.io.HairFormatWarning)
    ct2hair = hairvtk.load(folder / "curly.bin", radius=0.3)
print("skipped:", ct2hair.metadata["skipped_nonfinite"], "| labels:",
      np.unique(ct2hair.strands.point_data["label"]))

fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
for ax, (title, groom) in zip(axes, [(".tfx, 8 vertices a strand", coarse),
                                     (".tfx, 32 vertices a strand", fine),
                                     ("CT2Hair .bin", ct2hair)]):
    ax.imshow(render(groom, window_size=(400, 300), lod="auto"))
    ax.set_title(title)
    ax.axis("off")
fig.tight_layout()
plt.show()
