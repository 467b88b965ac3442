"""hairvtk: hair and fur as twisted NURBS cylinders on VTK and pyvista.

Layers, each importing only the ones above it (``tests/test_layers.py`` holds
it for every import, function bodies included):

* :mod:`hairvtk.nurbs`: the NURBS evaluator (numpy);
* :mod:`hairvtk.groom`: curves, parameters, bases, roots and ``grow`` (numpy);
* :mod:`hairvtk.stats`: measures of a groom (numpy);
* :mod:`hairvtk.mesh`: the one VTK edge, arrays to ``pyvista.PolyData``;
* :mod:`hairvtk.io`: files;
* :mod:`hairvtk.view`: pictures, the window;
* :mod:`hairvtk.sweep`: parameter studies;
* :mod:`hairvtk.cli`: the command line.

This package is the top: :func:`grow`, :func:`simulate` and
:func:`estimate_bytes` take any base (a mesh file is read at the VTK edge,
:mod:`hairvtk.mesh.grooms`), and the groom's meshes, files and pictures
(``Groom.surface``, ``Groom.save``, ``Groom.plot``, ``Animation.save``) are
attached to it here (:mod:`hairvtk._conveniences`). ``import hairvtk`` loads
neither VTK nor pyvista.
"""

from . import _conveniences
from ._version import __version__
from .groom import Groom, HairParams, MemoryLimitError, ParamError, load_preset
from .groom.dynamics import Animation
from .io.load import load
from .mesh.grooms import estimate_bytes, grow, simulate

_conveniences.attach()

__all__ = ["Animation", "Groom", "HairParams", "MemoryLimitError", "ParamError", "estimate_bytes",
           "grow", "load", "load_preset", "simulate", "__version__"]
