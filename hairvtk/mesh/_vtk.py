"""The one place hairvtk imports VTK (as pyvista's ``_vtk.py``): every VTK class it uses.

Modules outside :mod:`hairvtk.mesh` that need a VTK class import it from
here, inside the function that needs it (``from ..mesh._vtk import
vtkSTLWriter``), so that importing hairvtk, and the command line's
``--help``, load no VTK. ``pyvista`` itself is imported where it is used.
The classes come from their ``vtkmodules`` modules, not from ``import vtk``
(which loads every VTK module).

It also reads the one fact about the OpenGL context that hairvtk needs
(:func:`framebuffer_limit`).
"""

# ruff: noqa: F401
import vtkmodules.vtkRenderingOpenGL2  # the OpenGL implementations of the rendering classes
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.util.vtkConstants import VTK_INT
from vtkmodules.vtkCommonCore import (
    vtkFloatArray,
    vtkLogger,
    vtkOutputWindow,
    vtkStringOutputWindow,
)
from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet
from vtkmodules.vtkFiltersCore import vtkAppendPolyData
from vtkmodules.vtkIOGeometry import vtkGLTFWriter, vtkOBJWriter, vtkSTLWriter
from vtkmodules.vtkIOLegacy import vtkPolyDataReader, vtkPolyDataWriter
from vtkmodules.vtkIOPLY import vtkPLYWriter
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLPolyDataWriter
from vtkmodules.vtkRenderingCore import vtkPolyDataMapper, vtkWindowToImageFilter

__all__ = [
    "VTK_INT",
    "vtkAppendPolyData",
    "vtkFloatArray",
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
    "framebuffer_limit",
]

#: The OpenGL limits :func:`framebuffer_limit` reads (their ``GLenum`` values).
GL_MAX_TEXTURE_SIZE = 0x0D33
GL_MAX_VIEWPORT_DIMS = 0x0D3A
GL_MAX_RENDERBUFFER_SIZE = 0x84E8


def framebuffer_limit(render_window) -> tuple[int, int] | None:
    """The widest and the tallest framebuffer the OpenGL context of ``render_window`` draws.

    The least of ``GL_MAX_RENDERBUFFER_SIZE`` (the depth buffer of an off-screen
    frame), ``GL_MAX_TEXTURE_SIZE`` (the colour textures of render passes such as
    SSAA) and ``GL_MAX_VIEWPORT_DIMS`` (per axis), read from the context itself
    through VTK's ``vtkOpenGLState``. The window is initialized first (its
    context made; nothing is drawn, and its size is not allocated until it is).

    Parameters
    ----------
    render_window : vtkOpenGLRenderWindow

    Returns
    -------
    (int, int) or None
        ``(width, height)`` in pixels; ``None`` where the context reports nothing.
    """
    render_window.Initialize()
    state = render_window.GetState()
    values = {}
    for name in (GL_MAX_RENDERBUFFER_SIZE, GL_MAX_TEXTURE_SIZE, GL_MAX_VIEWPORT_DIMS):
        read = [0, 0]
        state.vtkglGetIntegerv(name, read)
        values[name] = read
    width = min(values[GL_MAX_RENDERBUFFER_SIZE][0], values[GL_MAX_TEXTURE_SIZE][0],
                values[GL_MAX_VIEWPORT_DIMS][0])
    height = min(values[GL_MAX_RENDERBUFFER_SIZE][0], values[GL_MAX_TEXTURE_SIZE][0],
                 values[GL_MAX_VIEWPORT_DIMS][1])
    if width <= 0 or height <= 0:
        return None
    return int(width), int(height)
