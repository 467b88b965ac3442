"""
Presets made of modifiers
=========================

``hairvtk/groom/data/`` holds, beside the paper's Figures 11-16, grooms made only of modifiers:
``curly`` (clump, curl, frizz), ``wet`` (a tight clump and gravity), ``windblown`` (sideways
gravity) and ``short_fur`` (12,000 children interpolated from guides, cut short).
:func:`hairvtk.load_preset` reads them; their stacks are plain dicts.
"""

import matplotlib.pyplot as plt

from hairvtk import load_preset
from hairvtk.view import render

fig, axes = plt.subplots(2, 2, figsize=(10, 7.5))
for ax, name in zip(axes.flat, ["curly", "wet", "windblown", "short_fur"]):
    params = load_preset(name)
    print(name, [m["type"] for m in params.modifiers])
    ax.imshow(render(params, window_size=(400, 300), lod="auto"))
    ax.set_title(name)
    ax.axis("off")
fig.tight_layout()
plt.show()
