"""
Messy and combed
================

The paper's two styles, from the same parameters and seed: *messy* draws a random twist for
every strand, *combed* one for each cluster, which its strands share. On the plane, the
paper's Figures 11 and 12.
"""

import matplotlib.pyplot as plt

from hairvtk import load_preset
from hairvtk.view import render

fig, axes = plt.subplots(1, 2, figsize=(10, 4))
for ax, style in zip(axes, ["messy", "combed"]):
    params = load_preset("fig11", style=style)
    ax.imshow(render(params, window_size=(480, 360), lod="auto"))
    ax.set_title(f'style="{style}"')
    ax.axis("off")
fig.tight_layout()
plt.show()
