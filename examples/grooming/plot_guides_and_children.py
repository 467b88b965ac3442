"""
Guides and children
===================

``interpolate`` makes the strands before it guides and grows ``count`` children between them,
rooted area-uniform on the base, each the inverse-distance-weighted mean of its nearest
guides' shapes. Modifiers after it (here a curl) work on every child.
"""

import matplotlib.pyplot as plt

from hairvtk import HairParams, grow
from hairvtk.groom.modifiers import Curl, Interpolate
from hairvtk.view import render

guides = dict(base="sphere", base_size=50.0, clusters=60, strands_per_cluster=1, parts=8,
              length_range=5.0, rest_angle_range=6.0, thickness=0.35, seed=2)
fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
for ax, stack in zip(axes, [[], [Interpolate(count=3000), Curl(radius=1.0, frequency=0.1)]]):
    groom = grow(HairParams(**guides, modifiers=stack))
    ax.imshow(render(groom, window_size=(420, 340), lod="auto"))
    ax.set_title(f"{groom.n_strands} strands" + (" (60 guides, interpolate, curl)" if stack
                                                 else " (the guides)"))
    ax.axis("off")
fig.tight_layout()
plt.show()
