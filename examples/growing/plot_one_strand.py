"""
One strand, as the paper draws it
=================================

Figure 2 of the paper: one strand's NURBS surface of degree 2 x 2, tessellated 20 x 20, as a
wireframe and smooth. The surface is the rational circle of 9 control points swept through
``parts + 1`` ring centres.
"""

import matplotlib.pyplot as plt

from hairvtk import HairParams, grow
from hairvtk.view import render

params = HairParams(clusters=1, strands_per_cluster=1, parts=6, length_range=8.0,
                    rest_angle_range=6.0, base_size=12.0, thickness=1.0, seed=4)
strand = grow(params)
print(strand.ring_centers.shape, "ring centres;", strand.points.shape, "surface samples")

fig, axes = plt.subplots(1, 2, figsize=(8, 5))
for ax, wireframe in zip(axes, [True, False]):
    ax.imshow(render(strand, window_size=(320, 400), wireframe=wireframe, show_base=False,
                     camera="front"))
    ax.set_title("wireframe" if wireframe else "smooth")
    ax.axis("off")
fig.tight_layout()
plt.show()
