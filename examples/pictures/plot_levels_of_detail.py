"""
Levels of detail
================

Software rendering is bound by triangles. ``lod="full"`` draws the paper's 20 x 20
tessellation; ``"auto"`` samples the same NURBS surfaces for the picture's size and camera
(a camera-facing ribbon for each strand up to 16 pixels wide); ``"lines"`` draws the
centrelines as ribbons of the strands' median width. :func:`hairvtk.mesh.level_of_detail`
makes each mesh.
"""

import matplotlib.pyplot as plt

from hairvtk import grow, load_preset
from hairvtk.mesh import level_of_detail
from hairvtk.view import default_camera, render


def triangles(mesh):
    """Triangles of a mesh of triangle strips and polygons (as VTK draws them)."""
    strips = mesh.GetStrips()
    return (strips.GetNumberOfConnectivityIds() - 2 * strips.GetNumberOfCells()
            + mesh.GetPolys().GetNumberOfCells())


groom = grow(load_preset("fig13"))
size = (480, 360)
fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
for ax, lod in zip(axes, ["full", "auto", "lines"]):
    mesh = level_of_detail(groom, lod, size, default_camera(groom, size))
    ax.imshow(render(groom, window_size=size, lod=lod))
    ax.set_title(f'lod="{lod}": {triangles(mesh):,} triangles')
    ax.axis("off")
fig.tight_layout()
plt.show()
