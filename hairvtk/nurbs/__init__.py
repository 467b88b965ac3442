"""hairvtk's own NURBS evaluator: pure numpy, vectorized, no VTK.

References: L. Piegl and W. Tiller, *The NURBS Book*, 2nd ed., Springer 1997.
"""

from .basis import basis_matrix
from .batch import GridEvaluator, evaluate_surfaces
from .curve import NurbsCurve, circle
from .knots import clamped_uniform_knots, find_spans, validate_knots
from .revolution import RevolvedSurface
from .surface import NurbsSurface, unit_normals

__all__ = [
    "GridEvaluator",
    "NurbsCurve",
    "NurbsSurface",
    "RevolvedSurface",
    "basis_matrix",
    "circle",
    "clamped_uniform_knots",
    "evaluate_surfaces",
    "find_spans",
    "unit_normals",
    "validate_knots",
]
