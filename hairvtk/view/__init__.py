"""Pictures of a groom: off-screen figures, the interactive window, the paper's figures.

Every one draws a :class:`~hairvtk.view.scene.Scene` (``hairvtk.view.Scene``).

The only layer that opens plotters. Names load their module on first use
(``hairvtk.view.options`` needs no VTK; the rest loads pyvista's plotting side).
"""

from .._lazy import lazy_exports

_EXPORTS = {
    "HairPlotter": "figure", "default_camera": "camera", "frame_view": "camera",
    "plotter": "figure", "render": "figure",
    "interactive": "window", "show": "window", "Scene": "scene",
    "has_display": "options", "off_screen_plotter": "options",
    "play": "animation", "write_video": "animation", "Player": "player", "play_window": "player",
}

__all__ = sorted(_EXPORTS)


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
