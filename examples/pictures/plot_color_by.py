"""
Colouring by strand, cluster or length
======================================

``color_by`` shows a point array of the surface through a colormap, under Phong lighting:
``"cluster_id"`` and ``"strand_id"`` cycle through ``tab10``, ``"s"`` runs from root (0) to
tip (1) on ``viridis``.
"""

import matplotlib.pyplot as plt

from hairvtk import grow, load_preset
from hairvtk.view import render

groom = grow(load_preset("fig14", clusters=60, strands_per_cluster=30))
fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
for ax, color_by in zip(axes, ["cluster_id", "strand_id", "s"]):
    ax.imshow(render(groom, window_size=(400, 300), lod="auto", color_by=color_by))
    ax.set_title(f'color_by="{color_by}"')
    ax.axis("off")
fig.tight_layout()
plt.show()
