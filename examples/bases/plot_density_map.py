"""
Density maps
============

``density_map`` is a grayscale image over the base's texture coordinates: each strand is
kept with the probability of its root's grey level, and black keeps none. The maps in
``data/density/`` go from a crown to a bald patch.
"""

from pathlib import Path

import matplotlib.pyplot as plt

from hairvtk import load_preset
from hairvtk.view import render

maps = Path("../../data/density")  # the repository's, from this example's folder
fig, axes = plt.subplots(2, 3, figsize=(11, 6), gridspec_kw={"height_ratios": [1, 2.2]})
for col, name in enumerate(["gradient", "bald_patch", "crown"]):
    image = maps / f"{name}.png"
    axes[0, col].imshow(plt.imread(image), cmap="gray", vmin=0, vmax=1)
    axes[0, col].set_title(f"{name}.png", fontsize=9)
    params = load_preset("fig11", density_map=str(image))
    axes[1, col].imshow(render(params, window_size=(400, 300), lod="auto"))
for ax in axes.flat:
    ax.axis("off")
fig.tight_layout()
plt.show()
