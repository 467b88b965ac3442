"""The one VTK edge: strand tubes, level-of-detail meshes and bases as ``pyvista.PolyData``.

Arrays are handed to VTK as views, not copied (:func:`polydata`).
"""

from .density import density_mesh
from .polydata import centerlines_mesh, polydata, shape_mesh, strands_mesh, tessellate

__all__ = ["centerlines_mesh", "density_mesh", "polydata", "shape_mesh", "strands_mesh", "tessellate"]
