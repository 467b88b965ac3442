"""
Hair colours
============

``color`` is the root colour: a name, ``#rrggbb``, an RGB triple, or a palette (``brown``,
``dark_brown``, ``black``, ``blonde``, ``auburn``, ``ginger``, ``grey``), which also sets the
tip. ``tip_color`` sets the tip, ``color_spread`` the per-strand variation (seeded by the
groom's seed), ``base_color`` and ``background`` the rest.
"""

import matplotlib.pyplot as plt

from hairvtk import grow, load_preset
from hairvtk.view import render
from hairvtk.view.look import PALETTES

groom = grow(load_preset("fig13", clusters=40, strands_per_cluster=30))
looks = [dict(color=name) for name in PALETTES] + [
    dict(color="#203060", tip_color="#e0c0ff", color_spread=0.3, background="black")]
fig, axes = plt.subplots(2, 4, figsize=(12, 5.4))
for ax, look in zip(axes.flat, looks):
    ax.imshow(render(groom, window_size=(300, 225), lod="auto", **look))
    ax.set_title(", ".join(f"{k}={v!r}" for k, v in look.items()), fontsize=7)
    ax.axis("off")
fig.tight_layout()
plt.show()
