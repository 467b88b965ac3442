"""
The first figure
================

The paper's Figure 13: 100 clusters of 50 messy strands on a NURBS sphere, every strand a
twisted NURBS cylinder. :func:`hairvtk.load_preset` gives the figure's parameters,
:func:`hairvtk.grow` grows them, and :func:`hairvtk.view.plotter` draws the groom's scene
on a ``pyvista.Plotter``.
"""

from hairvtk import grow, load_preset
from hairvtk.view import plotter

params = load_preset("fig13")
groom = grow(params)
print(groom.n_strands, "strands,", groom.surface.n_points, "surface points")

pl = plotter(groom, window_size=(800, 600), lod="auto")
pl.show()

# %%
# The same in one line of the command line::
#
#     hairvtk render --preset fig13 -o fig13.png
#
# and in one call of Python, :func:`hairvtk.view.render`, which writes the PNG (with the
# parameters in its metadata) and returns the picture as an array:
from hairvtk.view import render

image = render(params, window_size=(320, 240), lod="auto")
print(image.shape, image.dtype)
