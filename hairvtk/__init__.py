"""hairvtk: hair and fur as twisted NURBS cylinders on VTK and pyvista.

The maths (``hairvtk.nurbs``, strands, roots, parameters) is pure numpy;
meshes (``hairvtk.mesh``, ``hairvtk.bases``) and pictures (``hairvtk.view``)
load pyvista only when used.
"""

from .groom import Groom, MemoryLimitError, estimate_bytes, grow
from .params import HairParams, ParamError

__version__ = "0.1.0"

__all__ = ["Groom", "HairParams", "MemoryLimitError", "ParamError", "estimate_bytes", "grow",
           "__version__"]
