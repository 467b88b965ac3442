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
#: A dataset's image size by default (``hairvtk dataset``, :mod:`hairvtk.view.dataset`).
DATASET_WINDOW = (1000, 1000)
#: A dataset's depth map formats: float32 ``.npy``, or 16-bit PNG with a scale.
DEPTH_FORMATS = ("npy", "png")
#: The most views a dataset has.
MAX_VIEWS = 10_000
#: The largest side of a dataset's images, in pixels (its code render is twice as large).
MAX_DATASET_SIDE = 4096
#: The VTK render window class for off-screen pictures (Mesa's EGL: no X, no warning).
EGL_WINDOW = "vtkEGLRenderWindow"
#: What :func:`check_display` says when there is none.
NO_DISPLAY = ("show needs a display: DISPLAY is not set; render off-screen with "
              "'hairvtk render -o FILE.png', or run under xvfb-run")


class BlankPictureError(RuntimeError):
    """A renderer gave back an empty picture, or one of a single colour, where hair should show.

    Nothing is written; the command line makes it one line and exit status 2.
    """


class NoWindowError(RuntimeError):
    """VTK could not open a window on the display the environment names.

    Its X connection failed (no server there, or not yet answering), and VTK would
    have fallen back to an off-screen window that never shows. The command line
    makes it one line and exit status 2.
    """


def has_display() -> bool:
    """Whether an X (or Wayland) display is named in the environment.

    Returns
    -------
    bool
        True when ``DISPLAY`` or ``WAYLAND_DISPLAY`` is set and not empty.
    """
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def check_display() -> None:
    """Raise ``RuntimeError`` (:data:`NO_DISPLAY`) when there is no display."""
    if not has_display():
        raise RuntimeError(NO_DISPLAY)


#: Off-screen pictures whose hair has more triangles than this are rasterized by Mesa in the
#: calling thread (see :func:`render_window_env`): llvmpipe keeps every scene of binned
#: triangles queued for its threads (about 400 bytes a triangle with the hair's varyings,
#: more under SSAA), so a 50,000-strand file peaked at 1.46 GiB threaded and 0.76 GiB serial.
SERIAL_RASTER_TRIANGLES = 1_000_000


@contextlib.contextmanager
def render_window_env(off_screen: bool = True, *, serial: bool = False):
    """While a render window is made: EGL off-screen, or the platform's window.

    Sets ``VTK_DEFAULT_OPENGL_WINDOW`` to :data:`EGL_WINDOW` for off-screen
    windows (so VTK goes straight to EGL and prints nothing on a machine
    without a display) and clears it for a real window; with ``serial``,
    also ``LP_NUM_THREADS=0``, so that an off-screen window initialized
    inside (Mesa reads it when EGL starts) rasterizes in the calling thread,
    one scene of binned triangles at a time. Restores both after.

    Parameters
    ----------
    off_screen : bool, default: True
        Off-screen through EGL; ``False`` for a window on the display.
    serial : bool, default: False
        Off-screen, Mesa rasterizes in the calling thread (less memory).

    Yields
    ------
    None
        The environment is set inside the ``with`` block.
    """
    settings = {"VTK_DEFAULT_OPENGL_WINDOW": EGL_WINDOW if off_screen else None}
    if serial and off_screen:
        settings["LP_NUM_THREADS"] = "0"
    saved = {name: os.environ.get(name) for name in settings}
    for name, value in settings.items():
        if value is None:
            os.environ.pop(name, None)
        else:
            os.environ[name] = value
    try:
        yield
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


def off_screen_plotter(**kwargs):
    """A ``pyvista.Plotter(off_screen=True, **kwargs)`` made through EGL: no X-server warning.

    The one-liner for your own pyvista scripts and notebooks on a machine
    without a display::

        from hairvtk.view import off_screen_plotter
        pl = off_screen_plotter(window_size=(800, 600))
        pl.add_mesh(groom.surface, color="saddlebrown")
        pl.screenshot("hair.png")

    Parameters
    ----------
    **kwargs
        Passed to ``pyvista.Plotter`` (``window_size``, ``shape``, ...), besides
        ``off_screen``.

    Returns
    -------
    pyvista.Plotter
        Off-screen, its render window made through EGL.
    """
    import pyvista as pv

    with render_window_env(True):
        return pv.Plotter(off_screen=True, **kwargs)
