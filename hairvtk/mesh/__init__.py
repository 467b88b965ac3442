"""The one VTK edge: strand tubes, level-of-detail meshes and bases as ``pyvista.PolyData``.

Arrays are handed to VTK as views, not copied (:func:`polydata`). Names load
their module on first use, so ``hairvtk.mesh.lod``'s constants need no VTK.
"""

import importlib

_EXPORTS = {
    "centerlines_mesh": "polydata", "polydata": "polydata", "shape_mesh": "polydata",
    "strands_mesh": "polydata", "tessellate": "polydata", "density_mesh": "density",
    "level_of_detail": "lod",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name):
    if name in _EXPORTS:
        return getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))
