"""The numpy layers' conveniences, written at the top and attached from above.

:attr:`Groom.surface <hairvtk.groom.model.Groom.surface>`, ``Groom.centerlines`` and
``Groom.base`` (meshes, :mod:`hairvtk.mesh`), :meth:`Groom.save
<hairvtk.groom.model.Groom.save>` (:mod:`hairvtk.io`), :meth:`Groom.plot
<hairvtk.groom.model.Groom.plot>` (:mod:`hairvtk.view`) and :meth:`Animation.save
<hairvtk.groom.dynamics.animation.Animation.save>` (files and videos) reach into the
layers above the groom. They are written here and bound to their classes when
``hairvtk`` is imported (:func:`attach`), as pyvista's package binds
``DataSet.plot`` from ``pyvista/_plot.py``: :mod:`hairvtk.groom` imports none of
those layers, not even inside a function. Each loads its layer on first use, so
``import hairvtk`` still loads neither VTK nor pyvista.
"""

from __future__ import annotations

from functools import cached_property
from pathlib import Path

from .groom.dynamics.animation import Animation
from .groom.model import Groom


def surface(self):
    """Every strand in one ``pyvista.PolyData`` (see :func:`hairvtk.mesh.strands_mesh`)."""
    from .mesh import strands_mesh

    return strands_mesh(self)


def centerlines(self):
    """One polyline per strand, point data ``strand_id``, ``cluster_id``, ``s``."""
    from .mesh import centerlines_mesh

    return centerlines_mesh(self)


def base(self):
    """The base as ``pyvista.PolyData`` with normals, texture coordinates and area.

    ``None`` without one.
    """
    if self.shape is None:
        return None
    from .mesh import shape_mesh

    return shape_mesh(self.shape)


def plot(self, **kwargs):
    """Show the groom as pyvista datasets' ``plot`` does (a window, or inline in a notebook).

    Keyword arguments of :func:`hairvtk.view.plotter` (``window_size``,
    ``lod``, ``camera``, ``color``, ``shading``, ...) make the scene; the
    rest go to ``pyvista.Plotter.show`` (``screenshot``, ``jupyter_backend``,
    ``return_img``, ``return_cpos``, ...). ``off_screen`` defaults to
    ``pyvista.OFF_SCREEN``, and to ``True`` without a display
    (:func:`hairvtk.view.figure.show_groom`).

    Parameters
    ----------
    **kwargs
        Keywords of :func:`hairvtk.view.plotter` and of ``pyvista.Plotter.show``.

    Returns
    -------
    What ``pyvista.Plotter.show`` returns.
    """
    from .view.figure import show_groom

    return show_groom(self, **kwargs)


def save(self, path, **kwargs):
    """Write the groom to a file as pyvista datasets' ``save`` does; the format follows the suffix.

    :func:`hairvtk.io.export`: ``.vtp`` ``.vtk`` ``.ply`` ``.obj`` ``.stl``
    ``.gltf`` ``.hair`` ``.usd*`` ``.abc`` ``.blend``; keywords ``centerlines`` and ``with_base``.
    Returns the path written.

    Parameters
    ----------
    path : str or Path
        The file; its suffix picks the format.
    **kwargs
        ``centerlines`` and ``with_base``, as for :func:`hairvtk.io.export`.

    Returns
    -------
    Path
        The path written.
    """
    from .io import export

    return export(self, path, **kwargs)


def save_animation(self, path, **options):
    """Write the animation to a file chosen by its suffix.

    ``.npz``, ``.usd``/``.usda``/``.usdc`` (time-sampled), ``.mp4``/``.gif``.

    Video options (``window_size``, ``look``, ``camera``, ``lod``, ``client``, ``workers``,
    ``progress``) go to :func:`hairvtk.view.animation.write_video`.

    Parameters
    ----------
    path : str or Path
        Its suffix picks the format.
    **options
        For a video only (others raise ``TypeError``).

    Returns
    -------
    Path
        The path written.
    """
    from .io.animation import VIDEO_SUFFIXES
    from .io.animation import save_animation as write

    if Path(path).suffix.lower() in VIDEO_SUFFIXES:  # pictures: the view layer draws them
        from .view.animation import write_video

        return write_video(self, path, **options)
    if options:
        raise TypeError(f"{', '.join(sorted(options))}: options of a video, not of "
                        f"{Path(path).suffix or path!r}")
    return write(self, path)


#: What :func:`attach` binds: ``(class, name, function, cached)``; cached ones become
#: ``functools.cached_property`` (made once per groom, on first access).
CONVENIENCES = (
    (Groom, "surface", surface, True),
    (Groom, "centerlines", centerlines, True),
    (Groom, "base", base, True),
    (Groom, "plot", plot, False),
    (Groom, "save", save, False),
    (Animation, "save", save_animation, False),
)


def attach() -> None:
    """Bind :data:`CONVENIENCES` to their classes (what ``import hairvtk`` does, once)."""
    for cls, name, function, cached in CONVENIENCES:
        function.__qualname__ = f"{cls.__name__}.{name}"
        if cached:
            member = cached_property(function)
            member.__set_name__(cls, name)
        else:
            member = function
        setattr(cls, name, member)
