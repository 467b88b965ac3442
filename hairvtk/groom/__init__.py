"""The groom as numpy arrays: curves, parameters, bases as NURBS data, roots, growth.

Nothing here imports VTK or pyvista; :mod:`hairvtk.mesh` turns a groom into
``pyvista.PolyData``.
"""

from .attach import mesh_through_roots, project_roots
from .curves import Curves
from .memory import MemoryLimitError, estimate_bytes
from .model import Groom, grow
from .params import HairParams, ParamError
from .presets import load_preset

__all__ = ["Curves", "Groom", "HairParams", "MemoryLimitError", "ParamError", "estimate_bytes", "grow",
           "load_preset", "mesh_through_roots", "project_roots"]
