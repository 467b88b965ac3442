"""
Hair files in and out
=====================

:func:`hairvtk.load` reads ``.hair`` (Cem Yuksel's format), USC-HairSalon's ``.data``, USD
``BasisCurves``, VTK polylines and ``.npz``, and every strand becomes a twisted NURBS
cylinder. Here a grown groom goes out as a ``.hair`` file (each centreline at its 20 samples)
and on to ``.data``, and both come back. Lengths, alignments and curls measure as before;
what needs a base or clusters is absent (``-``), since the files hold neither, and the
twist of the ring centres now measures 20 points a strand instead of the paper's 11.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt

import hairvtk
from hairvtk.io import export, read_curves, save_curves
from hairvtk.stats import compare
from hairvtk.view import render

grown = hairvtk.grow(hairvtk.load_preset("fig13", clusters=40, strands_per_cluster=25))
folder = Path(tempfile.mkdtemp())
hair = export(grown, folder / "messy.hair")                 # the centrelines, as .hair
data = save_curves(read_curves(hair), folder / "messy.data")  # converted, as .data

from_hair = hairvtk.load(hair)                      # radius from the file's thickness
from_data = hairvtk.load(data, base="sphere")       # .data has no radius; a sphere fitted
print(from_hair.metadata["radius_source"], "/", from_data.metadata["radius_source"])
print(compare(grown, from_hair, labels=("grown", ".hair")))

fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
for ax, (title, groom) in zip(axes, [("grown", grown), (".hair", from_hair),
                                     (".data, base='sphere'", from_data)]):
    ax.imshow(render(groom, window_size=(400, 300), lod="auto"))
    ax.set_title(title)
    ax.axis("off")
fig.tight_layout()
plt.show()
