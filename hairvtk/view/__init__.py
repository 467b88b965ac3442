"""Pictures of a groom: off-screen figures, the interactive window, the paper's figures.

This is the only layer that opens plotters; importing it loads pyvista's
plotting side.
"""

from .figure import HairPlotter, default_camera, frame_view, has_display, plotter, render
from .window import interactive, show

__all__ = ["HairPlotter", "default_camera", "frame_view", "has_display", "interactive", "plotter",
           "render", "show"]
