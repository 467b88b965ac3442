"""
Levels of detail
================

Software rendering is bound by triangles. ``lod="full"`` draws the paper's 20 x 20
tessellation; ``"auto"`` samples the same NURBS surfaces for the picture's size and camera
(a camera-facing ribbon for each strand up to 16 pixels wide); ``"lines"`` draws the
centrelines as ribbons of the strands' median width. :func:`hairvtk.mesh.level_of_detail`
makes each mesh.
"""

import time

import matplotlib.pyplot as plt

from hairvtk import grow, load_preset
from hairvtk.view import render

groom = grow(load_preset("fig13"))
fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
for ax, lod in zip(axes, ["full", "auto", "lines"]):
    start = time.perf_counter()
    image = render(groom, window_size=(480, 360), lod=lod)
    seconds = time.perf_counter() - start
    from hairvtk.mesh import level_of_detail
    from hairvtk.view import default_camera

    mesh = level_of_detail(groom, lod, (480, 360), default_camera(groom, (480, 360)))
    ax.imshow(image)
    ax.set_title(f'lod="{lod}": {mesh.n_cells:,} cells, {seconds:.1f} s here', fontsize=9)
    ax.axis("off")
fig.tight_layout()
plt.show()
