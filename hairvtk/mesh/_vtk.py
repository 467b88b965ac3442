"""The one place hairvtk imports VTK (as pyvista's ``_vtk.py``): every VTK class it uses.

Modules outside :mod:`hairvtk.mesh` that need a VTK class import it from
here, inside the function that needs it (``from ..mesh._vtk import
vtkSTLWriter``), so that importing hairvtk, and the command line's
``--help``, load no VTK. ``pyvista`` itself is imported where it is used.
The classes come from their ``vtkmodules`` modules, not from ``import vtk``
(which loads every VTK module).
"""

# ruff: noqa: F401
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.util.vtkConstants import VTK_INT
from vtkmodules.vtkCommonCore import vtkLogger, vtkOutputWindow, vtkStringOutputWindow
from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet
from vtkmodules.vtkFiltersCore import vtkAppendPolyData
from vtkmodules.vtkIOGeometry import vtkGLTFWriter, vtkOBJWriter, vtkSTLWriter
from vtkmodules.vtkIOLegacy import vtkPolyDataReader, vtkPolyDataWriter
from vtkmodules.vtkIOPLY import vtkPLYWriter
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLPolyDataWriter
from vtkmodules.vtkRenderingCore import vtkPolyDataMapper, vtkWindowToImageFilter
import vtkmodules.vtkRenderingOpenGL2  # the OpenGL implementations of the rendering classes

__all__ = [
    "VTK_INT",
    "vtkAppendPolyData",
    "vtkGLTFWriter",
    "vtkLogger",
    "vtkMultiBlockDataSet",
    "vtkOBJWriter",
    "vtkOutputWindow",
    "vtkPLYWriter",
    "vtkPolyDataMapper",
    "vtkPolyDataReader",
    "vtkPolyDataWriter",
    "vtkSTLWriter",
    "vtkStringOutputWindow",
    "vtkWindowToImageFilter",
    "vtkXMLPolyDataReader",
    "vtkXMLPolyDataWriter",
    "vtk_to_numpy",
]
