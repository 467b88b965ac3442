"""
Fur on any mesh
===============

``base`` may name any mesh file pyvista reads. Hair grows along the mesh's normals, rooted
area-uniform over its triangles. With ``length_scale="base"`` lengths and thickness are
fractions of the base's size, so the same parameters read on a mesh of any size: here
pyvista's ant, 32 units across.
"""

import tempfile
from pathlib import Path

from pyvista import examples

from hairvtk import HairParams, grow
from hairvtk.view import plotter

ant = examples.load_ant()
path = Path(tempfile.mkdtemp()) / "ant.vtp"
ant.save(path)

params = HairParams(base=str(path), clusters=400, strands_per_cluster=8, parts=4,
                    length_range=0.012, rest_angle_range=0.01, thickness=0.0015,
                    length_scale="base", seed=2)
fur = grow(params)
print(fur.n_strands, "strands on", ant.n_cells, "triangles")
pl = plotter(fur, window_size=(800, 600), lod="auto", color="dark_brown", base_color="tan",
             camera=(40, 25, 1.0))
pl.show()
