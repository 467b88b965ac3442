"""
The camera
==========

``camera=None`` frames the groom; a name (``"iso"``, ``"xy"``, ``"front"``, ...) frames it
from there; ``(azimuth, elevation, zoom)`` orbits the framing camera; a ``.json`` file (as
:func:`hairvtk.view.camera.save_camera` writes and ``s`` in the window saves) sets it exactly.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt

from hairvtk import grow, load_preset
from hairvtk.view import plotter, render
from hairvtk.view.camera import save_camera

groom = grow(load_preset("fig16", clusters=50, strands_per_cluster=30))
pl = plotter(groom, window_size=(300, 225), camera=(60, 10, 1.6))
saved = save_camera(pl.camera, Path(tempfile.mkdtemp()) / "close.json")
pl.close()

cameras = [None, "front", "xy", (90, 30, 1.0), (0, -20, 2.0), saved]
fig, axes = plt.subplots(2, 3, figsize=(11, 6))
for ax, camera in zip(axes.flat, cameras):
    ax.imshow(render(groom, window_size=(360, 270), lod="auto", camera=camera))
    ax.set_title(f"camera={camera.name if isinstance(camera, Path) else camera!r}", fontsize=9)
    ax.axis("off")
fig.tight_layout()
plt.show()
