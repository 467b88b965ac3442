"""The groom as numpy arrays: curves, parameters, bases as NURBS data, roots, growth.

Nothing here imports VTK or pyvista, nor any layer above this one (not even
inside a function): a mesh file as base is read above
(:mod:`hairvtk.mesh.grooms`) and handed in as arrays, and the meshes, files
and pictures of a groom (``Groom.surface``, ``Groom.save``, ``Groom.plot``)
are attached from above (:mod:`hairvtk._conveniences`).
"""

from .attach import mesh_through_roots, project_roots
from .chunks import chunk_globals, grow_chunks
from .curves import Curves
from .errors import MemoryLimitError, ParamError
from .growing import estimate_bytes, grow
from .model import Groom
from .params import HairParams
from .presets import load_preset

__all__ = ["Curves", "Groom", "HairParams", "MemoryLimitError", "ParamError", "chunk_globals",
           "estimate_bytes", "grow", "grow_chunks", "load_preset", "mesh_through_roots",
           "project_roots"]
