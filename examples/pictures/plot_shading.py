"""
Hair shading and occlusion
==========================

``shading="hair"`` (the default) lights each strand along its tangent (Kajiya and Kay), so
the sheen runs across the strands as a band; ``"phong"`` is VTK's lighting in one colour.
``occlusion="groom"`` darkens the inside of the mass from the hair's own density; ``"ssao"``
is pyvista's screen-space occlusion; ``"none"`` turns it off.
"""

import matplotlib.pyplot as plt

from hairvtk import grow, load_preset
from hairvtk.view import render

groom = grow(load_preset("fig13"))
looks = [dict(shading="phong"), dict(shading="hair", occlusion="none"),
         dict(shading="hair", occlusion="groom")]
fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
for ax, look in zip(axes, looks):
    ax.imshow(render(groom, window_size=(480, 360), lod="auto", camera=(0, 0, 2.2), **look))
    ax.set_title(", ".join(f"{k}={v!r}" for k, v in look.items()), fontsize=9)
    ax.axis("off")
fig.tight_layout()
plt.show()
