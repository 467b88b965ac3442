"""
Where the roots go
==================

By default (``roots="area"``) clusters tile the base: each is the Voronoi cell of its
centre, with exactly ``strands_per_cluster`` roots area-uniform in it. ``roots="vertex"`` is
the paper's rule: every strand on a random vertex of the 20 x 20 tessellation. Colouring the
strands by ``cluster_id`` shows the cells.
"""

import matplotlib.pyplot as plt

from hairvtk import HairParams
from hairvtk.view import render

fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
for ax, roots in zip(axes, ["area", "vertex"]):
    params = HairParams(base="sphere", base_size=100.0, clusters=40, strands_per_cluster=40,
                        parts=3, length_range=4.0, rest_angle_range=2.0, thickness=0.6,
                        roots=roots, seed=0)
    ax.imshow(render(params, window_size=(420, 340), color_by="cluster_id", camera="front"))
    ax.set_title(f'roots="{roots}"')
    ax.axis("off")
fig.tight_layout()
plt.show()
