"""What every picture shares, without loading VTK: names, limits, the display and EGL.

``hairvtk.view.options`` is imported by the command line before any
plotting module, so it holds only constants and small checks.
"""

from __future__ import annotations

import contextlib
import os

#: Point arrays the hair can be coloured by.
COLOR_BY = ("strand_id", "cluster_id", "s")
#: Default picture size in pixels.
DEFAULT_WINDOW = (1024, 768)
#: The VTK render window class for off-screen pictures (Mesa's EGL: no X, no warning).
EGL_WINDOW = "vtkEGLRenderWindow"
#: What :func:`check_display` says when there is none.
NO_DISPLAY = ("show needs a display: DISPLAY is not set; render off-screen with "
              "'hairvtk render -o FILE.png', or run under xvfb-run")


def has_display() -> bool:
    """Whether an X (or Wayland) display is named in the environment."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def check_display() -> None:
    """Raise ``RuntimeError`` (:data:`NO_DISPLAY`) when there is no display."""
    if not has_display():
        raise RuntimeError(NO_DISPLAY)


@contextlib.contextmanager
def render_window_env(off_screen: bool = True):
    """While a render window is made: EGL off-screen, or the platform's window.

    Sets ``VTK_DEFAULT_OPENGL_WINDOW`` to :data:`EGL_WINDOW` for off-screen
    windows (so VTK goes straight to EGL and prints nothing on a machine
    without a display) and clears it for a real window; restores it after.
    """
    name = "VTK_DEFAULT_OPENGL_WINDOW"
    saved = os.environ.get(name)
    if off_screen:
        os.environ[name] = EGL_WINDOW
    else:
        os.environ.pop(name, None)
    try:
        yield
    finally:
        if saved is None:
            os.environ.pop(name, None)
        else:
            os.environ[name] = saved


def off_screen_plotter(**kwargs):
    """A ``pyvista.Plotter(off_screen=True, **kwargs)`` made through EGL: no X-server warning.

    The one-liner for your own pyvista scripts and notebooks on a machine
    without a display::

        from hairvtk.view import off_screen_plotter
        pl = off_screen_plotter(window_size=(800, 600))
        pl.add_mesh(groom.surface, color="saddlebrown")
        pl.screenshot("hair.png")
    """
    import pyvista as pv

    with render_window_env(True):
        return pv.Plotter(off_screen=True, **kwargs)
