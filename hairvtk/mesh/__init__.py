"""The one VTK edge: strand tubes, level-of-detail meshes and bases as ``pyvista.PolyData``.

Arrays are handed to VTK as views, not copied (:func:`polydata`). Names load
their module on first use, so ``hairvtk.mesh.lod``'s constants need no VTK.
"""

from .._lazy import lazy_exports

_EXPORTS = {
    "centerlines_mesh": "polydata", "polydata": "polydata", "shape_mesh": "polydata",
    "strands_mesh": "polydata", "tessellate": "polydata", "polylines": "polydata",
    "density_mesh": "density",
    "level_of_detail": "lod",
}

__all__ = sorted(_EXPORTS)


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
