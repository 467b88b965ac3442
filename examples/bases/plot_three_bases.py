"""
Plane, sphere and torus
=======================

``base`` is ``"plane"``, ``"sphere"`` or ``"torus"`` (exact NURBS surfaces, tessellated 20 x 20
as in the paper), and ``base_size`` the plane's side, the sphere's radius or the torus's major
radius. The paper's Figures 12, 14 and 16: combed hair on each.
"""

import matplotlib.pyplot as plt

from hairvtk import load_preset
from hairvtk.view import render

fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
for ax, figure in zip(axes, ["fig12", "fig14", "fig16"]):
    params = load_preset(figure)
    ax.imshow(render(params, window_size=(400, 300), lod="auto"))
    ax.set_title(f'{figure}: base="{params.base}", base_size={params.base_size:g}', fontsize=9)
    ax.axis("off")
fig.tight_layout()
plt.show()
