"""
Plotting your own way
=====================

A groom's surface is one ``pyvista.PolyData``: every strand's triangle strips, with point
data ``strand_id``, ``cluster_id``, ``s`` (0 at the root, 1 at the tip), exact ``Normals``
from the NURBS derivatives and texture coordinates. Draw it with pyvista as any other mesh.
:func:`hairvtk.view.off_screen_plotter` makes a plotter through EGL, so that a machine
without a display prints no X-server warning.
"""

from hairvtk import HairParams, grow
from hairvtk.view import off_screen_plotter

groom = grow(HairParams(base="sphere", style="combed", clusters=30, strands_per_cluster=20,
                        parts=8, length_range=25.0, rest_angle_range=30.0, seed=3))
surface = groom.surface
print(surface.array_names)

pl = off_screen_plotter(window_size=(800, 600))
pl.add_mesh(groom.base, color="wheat")
pl.add_mesh(surface, scalars="s", cmap="copper", smooth_shading=True, show_scalar_bar=False)
pl.camera_position = "xy"
pl.camera.azimuth = 30
pl.camera.elevation = 20
pl.show()
