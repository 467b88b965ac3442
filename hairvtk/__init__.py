"""hairvtk: hair and fur as twisted NURBS cylinders on VTK and pyvista.

Layers, each importing only the ones above it:

* :mod:`hairvtk.nurbs`: the NURBS evaluator (numpy);
* :mod:`hairvtk.groom`: curves, parameters, bases, roots and ``grow`` (numpy);
* :mod:`hairvtk.stats`: measures of a groom (numpy);
* :mod:`hairvtk.mesh`: the one VTK edge, arrays to ``pyvista.PolyData``;
* :mod:`hairvtk.io`: files;
* :mod:`hairvtk.view`: pictures, the window.

``import hairvtk`` loads neither VTK nor pyvista.
"""

from .groom import (Groom, HairParams, MemoryLimitError, ParamError, estimate_bytes, grow,
                    load_preset)

from .io.load import load
from .groom.dynamics import Animation, simulate

__version__ = "0.2.0"

__all__ = ["Animation", "Groom", "HairParams", "MemoryLimitError", "ParamError", "estimate_bytes", "grow",
           "load", "load_preset", "simulate", "__version__"]
