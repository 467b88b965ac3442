"""Pictures of a groom: off-screen figures, the interactive window, the paper's figures.

The only layer that opens plotters. Names load their module on first use
(``hairvtk.view.options`` needs no VTK; the rest loads pyvista's plotting side).
"""

import importlib

_EXPORTS = {
    "HairPlotter": "figure", "default_camera": "figure", "frame_view": "figure",
    "plotter": "figure", "render": "figure",
    "interactive": "window", "show": "window",
    "has_display": "options", "off_screen_plotter": "options",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name):
    if name in _EXPORTS:
        return getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))
