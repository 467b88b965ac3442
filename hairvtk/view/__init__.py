"""Pictures of a groom: off-screen figures, the interactive window, the paper's figures.

Every one draws a :class:`~hairvtk.view.scene.Scene` (``hairvtk.view.Scene``, the model:
no VTK in it) through a :class:`~hairvtk.view.scene_view.SceneView` (the presenter, which
owns the actors).

The only layer that opens plotters. Names load their module on first use
(``hairvtk.view.options`` needs no VTK; the rest loads pyvista's plotting side).
"""

from .._lazy import lazy_exports

_EXPORTS = {
    "default_camera": "camera", "frame_view": "camera",
    "plotter": "figure", "render": "figure", "show_groom": "figure",
    "interactive": "window", "show": "window", "Window": "window", "Scene": "scene",
    "SceneView": "scene_view",
    "has_display": "options", "off_screen_plotter": "options",
    "play": "animation", "write_video": "animation", "Player": "player", "play_window": "player",
}

__all__ = sorted(_EXPORTS)


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
