"""
The paper's parameters
======================

Two of the paper's sliders on one cluster of 20 strands: ``rest_angle_range`` (how far each
ring centre wanders sideways, ``random(rest_angle_range)`` symmetric about 0) across, and
``parts`` (rings per strand, ``parts + 1``) down. ``length_range`` sets how far each part
grows along the normal, ``random(length_range)`` never negative.
"""

import matplotlib.pyplot as plt

from hairvtk import HairParams, grow
from hairvtk.view import render

angles, parts = [5.0, 20.0, 40.0], [3, 10]
fig, axes = plt.subplots(len(parts), len(angles), figsize=(10, 6))
for row, n_parts in enumerate(parts):
    for col, angle in enumerate(angles):
        params = HairParams(clusters=1, strands_per_cluster=20, parts=n_parts,
                            length_range=80.0 / n_parts, rest_angle_range=angle, base_size=40.0,
                            thickness=0.3, seed=1)
        axes[row, col].imshow(render(grow(params), window_size=(320, 240), camera="front"))
        axes[row, col].set_title(f"rest_angle_range={angle:g}, parts={n_parts}", fontsize=9)
        axes[row, col].axis("off")
fig.tight_layout()
plt.show()
