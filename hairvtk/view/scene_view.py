"""The presenter of a :class:`~hairvtk.view.scene.Scene`: its actors in a pyvista plotter.

A :class:`SceneView` draws a scene (the model: what is shown) into a
``pyvista.Plotter`` and keeps what it drew: the hair, base and moving actors,
the still mesh and the camera its level of detail was made for, and whether
the hair is drawn still or moving. The plotter itself holds nothing of
hairvtk's besides its named actors (:mod:`hairvtk.view.actors`). Every way of
showing a scene draws through one: the window (:mod:`hairvtk.view.window`),
the page (:mod:`hairvtk.view.web`), the player of hair that moves, off-screen
pictures (:func:`still_picture`) and video frames. napari's ``_vispy/`` layers,
each owning its visual for a model of ``components/``, are the model.

The still level of detail is the scene's ``lod``; while the camera moves (and
a changed groom waits for its still mesh) the ``"moving"`` level of
:func:`hairvtk.mesh.lod.level_of_detail` is drawn instead, and :meth:`SceneView.refine`
brings the still one back (rebuilt when :meth:`SceneView.stale`).
"""

from __future__ import annotations

import json

import numpy as np

from ..mesh.camera import as_view
from ..mesh.lod import level_of_detail
from .actors import (
    BASE_ACTOR,
    apply_camera,
    base_actor,
    enable_ssao,
    hair_actor,
    moving_actor,
    quiet,
)
from .options import SERIAL_RASTER_TRIANGLES
from .pictures import SSAA_SCALE, new_plotter, png_metadata, screenshot
from .scene import framing_camera


def camera_key(camera) -> tuple:
    """What a level of detail depends on of a ``pyvista.Camera``.

    Its position, focal point, up and view angle.

    Parameters
    ----------
    camera : pyvista.Camera

    Returns
    -------
    tuple
    """
    return (tuple(camera.position), tuple(camera.focal_point), tuple(camera.up), camera.view_angle)


class SceneView:
    """Draws ``scene`` into ``plotter`` and owns the actors it made.

    Parameters
    ----------
    scene : hairvtk.view.scene.Scene
    plotter : pyvista.Plotter
        Drawn into; nothing is kept on it but its actors.
    margins : (float, float), default: (0.0, 0.0)
        Fractions of the width kept free on the left and on the right (for controls)
        when the groom is framed again (a new base).
    line_scale : float, default: 1.0
        Line widths times this (:data:`~hairvtk.view.pictures.SSAA_SCALE` under SSAA).
    density : hairvtk.view.occlusion.Density, optional
        The hair density that groom occlusion darkens by, when it is not the scene's
        groom's own: a chunk of a larger groom drawn on a cluster is darkened by the whole
        groom's (:mod:`hairvtk.sweep.composite`). Default: made from the scene's groom.
    line_width : float, optional
        The ``"lines"`` level's width in pixels when it is not the scene's groom's own median:
        a chunk of a larger groom is drawn at the whole groom's
        (:func:`hairvtk.mesh.lod.lines_mesh`). Default: the groom's median.

    Attributes
    ----------
    groom : hairvtk.Groom or None
        The groom drawn (the scene's, once drawn).
    mesh : pyvista.PolyData or None
        The hair mesh shown: the still level of detail, or the moving one.
    camera : hairvtk.mesh.camera.View or None
        The camera the scene was framed for.
    hair_actor, base_actor, moving_actor : pyvista.Actor or None

    Examples
    --------
    >>> from hairvtk import HairParams
    >>> from hairvtk.view.scene import Scene
    >>> view = SceneView.open(Scene(HairParams(clusters=2, strands_per_cluster=3, parts=4),
    ...                             window_size=(64, 48)), anti_aliasing=False)
    >>> str(view.mesh.field_data["lod"][0]), view.moving
    ('auto', False)
    >>> view.show_moving(); view.moving, view.refine()
    (True, False)
    >>> view.close()
    """

    def __init__(self, scene, plotter, *, margins=(0.0, 0.0), line_scale: float = 1.0,
                 density=None, line_width: float | None = None):
        self.scene = scene
        self.plotter = plotter
        self.margins = tuple(float(m) for m in margins)
        self.line_scale = float(line_scale)
        self.line_width = line_width
        self.groom = self.mesh = self.camera = None
        self.hair_actor = self.base_actor = self.moving_actor = None
        self._still = None  # the still mesh
        self._drawn = None  # what it was made for: groom, wireframe, look, color_by
        self._lod_camera = None  # the camera (camera_key) its level of detail was made for
        self._moving = None  # (groom, the "moving" level of it)
        self._moving_for = None  # (mesh, look) the moving actor was made for
        # (groom, the hair density it is darkened by)
        self._density = None if density is None else (scene.groom, density)
        self._reframes = scene.reframes

    @classmethod
    def open(cls, scene, *, off_screen: bool = True, anti_aliasing: bool = True,
             margins=(0.0, 0.0), serial: bool = False) -> SceneView:
        """A new plotter holding ``scene``, framed by its camera and drawn.

        Parameters
        ----------
        scene : hairvtk.view.scene.Scene
        off_screen : bool, default: True
            Off-screen through EGL; ``False`` for a window.
        anti_aliasing : bool, default: True
            SSAA off-screen, VTK's FXAA in a window.
        margins : (float, float), default: (0.0, 0.0)
            As for :meth:`hairvtk.view.scene.Scene.view`.
        serial : bool, default: False
            Off-screen, Mesa rasterizes in the calling thread (less memory).

        Returns
        -------
        SceneView
        """
        pl = new_plotter(off_screen=off_screen, window_size=scene.window_size, serial=serial)
        try:
            view = cls(scene, pl, margins=margins,
                       line_scale=SSAA_SCALE if off_screen and anti_aliasing else 1.0)
            pl.set_background(scene.look.background)
            camera = scene.view(margins=margins)
            apply_camera(pl, camera)
            view.camera = camera
            view.draw(camera)
            if scene.look.occlusion == "ssao":
                enable_ssao(pl, scene.groom)
            if anti_aliasing and off_screen:
                pl.enable_anti_aliasing("ssaa")
            elif anti_aliasing:  # the window: VTK's FXAA pass, cheap enough to keep up
                # (pyvista refuses FXAA on EGL/OSMesa builds of VTK with a warning and
                # runs SSAA, 2-4x the cost of a frame; the renderer's own switch works)
                pl.renderer.SetUseFXAA(True)
            else:
                pl.disable_anti_aliasing()
        except BaseException:
            pl.close()
            raise
        return view

    # -- drawing

    def _density_of(self, groom):
        """The groom's hair density for occlusion (made once per groom)."""
        from .occlusion import hair_density

        if self._density is None or self._density[0] is not groom:
            self._density = (groom, hair_density(groom))
        return self._density[1]

    def _base(self, groom, look):
        pl = self.plotter
        if self.scene.show_base and groom.base is not None:
            shaded = look.shading == "hair" and look.occlusion == "groom" and groom.n_strands
            self.base_actor = base_actor(pl, groom, look,
                                         density=self._density_of(groom) if shaded else None)
        else:
            pl.remove_actor(BASE_ACTOR)
            self.base_actor = None

    def draw(self, view=None) -> None:
        """Draw the still scene; the moving hair hidden.

        The hair at the scene's ``lod`` for ``view`` (default: the plotter's camera) and the
        base.

        Parameters
        ----------
        view : hairvtk.mesh.camera.View, optional
            The camera the level of detail is made for.
        """
        scene, pl = self.scene, self.plotter
        if scene.reframes != self._reframes:
            self.frame()
        groom, look = scene.groom, scene.look
        view = view if view is not None else as_view(pl.camera)
        with quiet(pl):
            mesh = level_of_detail(groom, scene.lod, scene.window_size, view,
                                   cells="quads" if scene.wireframe else "strips",
                                   line_width=self.line_width)
            occluded = look.shading == "hair" and look.occlusion == "groom" and groom.n_strands
            self.hair_actor = hair_actor(pl, mesh, lod=scene.lod, color_by=scene.color_by,
                                         wireframe=scene.wireframe, line_scale=self.line_scale,
                                         look=look, groom=groom,
                                         density=self._density_of(groom) if occluded else None)
            self._base(groom, look)
        self.groom = groom
        self.mesh = self._still = mesh
        self._drawn = (groom, scene.wireframe, look, scene.color_by)
        self._lod_camera = camera_key(pl.camera)
        if self.moving_actor is not None:
            self.moving_actor.SetVisibility(False)
        pl.renderer.ResetCameraClippingRange()

    def frame(self) -> None:
        """Frame the scene's groom (after a change of base), between :attr:`margins`."""
        self._reframes = self.scene.reframes
        self.camera = framing_camera(self.scene.groom, self.scene.window_size,
                                     margins=self.margins)
        apply_camera(self.plotter, self.camera)

    def stale(self) -> bool:
        """Whether the still mesh is out of date.

        Another groom, look, wireframe or colouring; for ``lod="auto"``, another camera.

        Returns
        -------
        bool
        """
        scene, drawn = self.scene, self._drawn
        if drawn is None or drawn[0] is not scene.groom or drawn[1] != scene.wireframe \
                or drawn[2] is not scene.look or drawn[3] != scene.color_by:
            return True
        return scene.lod == "auto" and camera_key(self.plotter.camera) != self._lod_camera

    @property
    def moving(self) -> bool:
        """Whether the moving hair is shown (not the still level of detail)."""
        return self.mesh is not None and self._moving is not None and self.mesh is self._moving[1]

    def moving_mesh(self):
        """The ``"moving"`` level of detail of the scene's groom (made once per groom).

        Returns
        -------
        pyvista.PolyData
            Polylines, point data ``strand_id`` and ``s``.
        """
        groom = self.scene.groom
        if self._moving is None or self._moving[0] is not groom:
            self._moving = (groom, level_of_detail(groom, "moving", self.scene.window_size, None))
        return self._moving[1]

    def show_moving(self) -> None:
        """Draw the moving hair instead of the still.

        The camera moves, or a new groom waits for its still mesh.
        """
        scene, pl = self.scene, self.plotter
        if scene.reframes != self._reframes:
            self.frame()
        groom, look = scene.groom, scene.look
        if self._drawn is not None and self._drawn[0] is not groom and self.groom is not None \
                and self.groom.shape is not groom.shape:  # a new base: drawn at once
            with quiet(pl):
                self._base(groom, look)
        mesh = self.moving_mesh()
        made = self._moving_for
        if self.moving_actor is None or made is None or made[0] is not mesh \
                or made[1] is not look:
            self.moving_actor = moving_actor(pl, mesh, groom, look)
            self._moving_for = (mesh, look)
        self.groom = groom
        self.moving_actor.SetVisibility(True)
        if self.hair_actor is not None:
            self.hair_actor.SetVisibility(False)
        self.mesh = mesh
        pl.renderer.SetUseFXAA(False)
        pl.renderer.ResetCameraClippingRange()

    def refine(self, *, fxaa: bool = True) -> bool:
        """The still level of detail again: rebuilt if :meth:`stale`; ``True`` if so.

        Parameters
        ----------
        fxaa : bool, default: True
            In a window, turn VTK's FXAA back on (it is off while moving).

        Returns
        -------
        bool
            Whether the still mesh was rebuilt.
        """
        pl = self.plotter
        rebuilt = self.stale()
        if rebuilt:
            self.draw()
        else:
            self.mesh = self._still
            if self.moving_actor is not None:
                self.moving_actor.SetVisibility(False)
            self.hair_actor.SetVisibility(True)
        if not pl.off_screen:
            pl.renderer.SetUseFXAA(fxaa)
        pl.renderer.ResetCameraClippingRange()
        return rebuilt

    # -- pictures

    def screenshot(self) -> np.ndarray:
        """The plotter's picture, checked against the groom drawn.

        As :func:`hairvtk.view.pictures.screenshot` checks it.

        Returns
        -------
        (height, width, 3) uint8 ndarray
        """
        return screenshot(self.plotter, groom=self.groom)

    def close(self) -> None:
        """Close the plotter."""
        self.plotter.close()


def still_picture(scene, filename=None, *, anti_aliasing: bool = True) -> np.ndarray:
    """An off-screen picture of ``scene``, written as PNG to ``filename``.

    Written atomically, with the groom's description, look and camera as text metadata.

    Parameters
    ----------
    scene : hairvtk.view.scene.Scene
    filename : str or Path, optional
        A ``.png`` file to write (checked before drawing).
    anti_aliasing : bool, default: True
        SSAA.

    Returns
    -------
    (height, width, 3) uint8 ndarray
    """
    from ..io import check_output_path, save_png
    from .camera import camera_dict
    from .look import groom_look

    if filename is not None:
        filename = check_output_path(filename, suffixes={".png"}, name="filename")
    view = SceneView.open(scene, off_screen=True, anti_aliasing=anti_aliasing,
                          serial=scene.triangles() > SERIAL_RASTER_TRIANGLES)
    try:
        image = view.screenshot()
        camera = view.camera
    finally:
        view.close()
    if filename is not None:
        save_png(filename, image, metadata=png_metadata(
            scene.groom.describe(), scene.window_size, lod=scene.lod, color_by=scene.color_by,
            wireframe=scene.wireframe,
            look=json.dumps(groom_look(scene.look, scene.groom).to_dict()),
            camera=json.dumps(camera_dict(camera))))
    return image
