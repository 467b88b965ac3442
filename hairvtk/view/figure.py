"""Pictures of a groom: off-screen figures (and, from :mod:`hairvtk.view.window`, the paper's
interactive window, Figure 17).

Off-screen plotters are made with ``VTK_DEFAULT_OPENGL_WINDOW=vtkEGLRenderWindow``
set while the render window is created (Mesa's EGL, no X connection, no
warning); the interactive window is made without it and needs a display.

Defaults: warm brown hair with some specular highlight under pyvista's light
kit, a lighter skin/wood base drawn under the hair, a camera that frames the
whole groom (the plane from a three-quarter view above, the torus from 55
degrees up, the sphere isometric), and super-sampling anti-aliasing (FXAA is
not available with EGL). Measured here on the 5,000-strand figure at 1024x768:
SSAA takes 1.9x the time of no anti-aliasing at ``lod="full"`` (1.6x at
``"auto"``), MSAA x8 (pyvista's default) 3.9x (2.1x).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pyvista as pv

from .._checks import check_choice
from ..mesh.lod import LODS, View, as_view, check_window_size, level_of_detail
from .camera import resolve_camera
from .look import Look, as_look, groom_look, make_look
from .options import COLOR_BY, BlankPictureError, render_window_env

#: Colormaps for ``color_by``: ids cycle through 10 distinct hues; ``s`` is continuous.
COLORMAPS = {"strand_id": "tab10", "cluster_id": "tab10", "s": "viridis"}
#: vtkSSAAPass draws at this many times the window's width and height, so line widths
#: (in its pixels) are scaled by it (measured: a 12 px line comes out 5.35 px wide).
SSAA_SCALE = math.sqrt(5.0)
#: How much of the hair's root colour the base takes where the hair shades it.
SCALP_TINT = 0.55
#: pyvista's ``enable_ssao`` settings for ``occlusion="ssao"``: radius and bias as fractions
#: of the groom's size, kernel size, blur.
SSAO = {"radius": 0.08, "bias": 0.002, "kernel_size": 64, "blur": True}
#: Pixels a tile draws beyond its share of the picture on every side that lies inside the
#: picture, dropped when the tiles are stitched: SSAA's down-sampling reads 1.5 pixels
#: around each pixel, and this keeps it from seeing the tile's edge (:func:`screenshot`).
TILE_MARGIN = 8
# ------------------------------------------------------------------ environment


class HairPlotter(pv.Plotter):
    """A ``pyvista.Plotter`` that also holds the groom it shows and how."""

    #: The groom shown.
    groom = None
    #: Current parameters (the interactive window regrows from them).
    hair_params = None
    #: The hair and base actors, and the hair mesh drawn (at the chosen level of detail).
    hair_actor = None
    base_actor = None
    hair_mesh = None
    #: The :class:`hairvtk.mesh.lod.View` the scene was framed (and its LOD made) for.
    hair_view = None
    #: ``color_by``, ``wireframe``, ``show_base``, ``lod`` as given.
    hair_style = None
    #: The :class:`hairvtk.view.look.Look` of the hair, base and background.
    hair_look = None
    #: Interactive window only: its state, and checkbox widgets by name.
    hair_window = None
    hair_checkboxes = None
    #: The :class:`hairvtk.view.scene.Scene` drawn, and what it keeps here: the fractions
    #: of the width kept for controls (left, right), the line-width factor, what the still
    #: mesh was made for (groom, wireframe, look, color_by), the still mesh, the camera its
    #: LOD was made for, the moving mesh an actor was made for, and that actor's look.
    hair_scene = None
    hair_margins = (0.0, 0.0)
    hair_line_scale = 1.0
    hair_drawn = None
    hair_still = None
    hair_lod_camera = None
    hair_moving_for = None
    hair_moving_look = None

    @property
    def slider_widgets(self):
        """The slider widgets, in the order they were added (``widgets.slider_widgets``)."""
        return self.widgets.slider_widgets


def _new_plotter(*, off_screen: bool, window_size, serial: bool = False) -> HairPlotter:
    """A plotter; off-screen with ``serial``, its EGL window started at once with Mesa's
    rasterizing in this thread (:func:`~hairvtk.view.options.render_window_env`)."""
    with render_window_env(off_screen, serial=serial):
        pl = HairPlotter(off_screen=off_screen, window_size=list(window_size))
        if serial and off_screen:
            pl.render_window.Initialize()
    if not off_screen:
        # The window anti-aliases with FXAA; the multisampled framebuffer pyvista asks for
        # by default would multiply every frame's fragment work in software rendering.
        pl.render_window.SetMultiSamples(0)
    return pl


# ------------------------------------------------------------------ pictures: one frame or tiles


def supersampled(pl) -> bool:
    """Whether ``pl`` draws through VTK's SSAA pass (a frame :data:`SSAA_SCALE` times as wide
    and tall as its window), as pyvista's ``enable_anti_aliasing("ssaa")`` sets it up."""
    passes = getattr(pl.renderer, "_render_passes", None)  # pyvista's record of its passes
    return getattr(passes, "_ssaa_pass", None) is not None


def _supersampled_limit(limit: int) -> int:
    """The largest window side whose SSAA frame (``int(side * sqrt(5))``, VTK's
    ``vtkSSAAPass``) is at most ``limit`` pixels."""
    side = int(limit / SSAA_SCALE)
    while int((side + 1) * SSAA_SCALE) <= limit:
        side += 1
    while side > 1 and int(side * SSAA_SCALE) > limit:
        side -= 1
    return side


def drawable_size(pl):
    """The largest ``(width, height)`` that ``pl`` draws in one frame.

    The OpenGL context's own limit (:func:`hairvtk.mesh._vtk.framebuffer_limit`:
    its largest renderbuffer, texture and viewport), divided by :data:`SSAA_SCALE`
    when the picture is super-sampled. ``None`` when the context does not say.
    """
    from ..mesh._vtk import framebuffer_limit

    limit = framebuffer_limit(pl.render_window)
    if limit is None or not supersampled(pl):
        return limit
    return tuple(_supersampled_limit(side) for side in limit)


def _axis_tiles(size: int, limit: int, margin: int):
    """One axis of :func:`tile_layout`: the frame's side and ``(start, stop, origin)`` per tile."""
    if size <= limit:
        return size, [(0, size, 0)]
    margin = max(0, min(margin, (limit - 2) // 4))
    count = -(-size // (limit - 2 * margin))
    edges = [i * size // count for i in range(count + 1)]  # shares within a pixel of each other
    side = min(max(b - a for a, b in zip(edges, edges[1:])) + 2 * margin, size)
    return side, [(start, stop, min(max(start - margin, 0), size - side))
                  for start, stop in zip(edges, edges[1:])]


def tile_layout(size, limit, *, margin: int = TILE_MARGIN):
    """Frames no larger than ``limit`` that cover a picture of ``size`` between them.

    Each frame draws its share of the picture and ``margin`` pixels more on every
    side that lies inside the picture (dropped when the shares are stitched).

    Parameters
    ----------
    size, limit : (int, int)
        The picture's and the largest frame's ``(width, height)``.
    margin : int, default: :data:`TILE_MARGIN`

    Returns
    -------
    frame : (int, int)
        Every frame's ``(width, height)``.
    tiles : list of ((int, int, int, int), (int, int))
        Each tile's share of the picture ``(left, top, right, bottom)`` in pixels
        (rows from the top, right and bottom excluded) and the picture pixel
        ``(x, y)`` at its frame's top-left corner.

    Examples
    --------
    >>> frame, tiles = tile_layout((1000, 300), (600, 600), margin=8)
    >>> frame, [share for share, _ in tiles]
    ((516, 300), [(0, 0, 500, 300), (500, 0, 1000, 300)])
    >>> [corner for _, corner in tiles]
    [(0, 0), (484, 0)]
    """
    (width, columns), (height, rows) = (_axis_tiles(int(n), int(m), int(margin))
                                        for n, m in zip(size, limit))
    tiles = [((left, top, right, bottom), (x, y))
             for top, bottom, y in rows for left, right, x in columns]
    return (width, height), tiles


def _frame_tile(camera, saved, size, corner, frame) -> None:
    """Set ``camera`` to draw the part of the whole picture (``size``, seen through the camera
    state ``saved``) that a ``frame`` with its top-left corner at picture pixel ``corner``
    covers: the same projection, a smaller window onto it (vtkCamera's view angle or
    parallel scale and its window centre)."""
    view_angle, (center_x, center_y), parallel_scale, horizontal = saved
    width, height = size
    (x, y), (frame_width, frame_height) = corner, frame
    if camera.GetParallelProjection():
        half_height = parallel_scale
    elif horizontal:
        half_height = math.tan(math.radians(view_angle) / 2.0) * height / width
    else:
        half_height = math.tan(math.radians(view_angle) / 2.0)
    half_width = half_height * width / height
    # the window onto the projection plane: left, top of the frame, and its half sizes
    left = (center_x - 1.0) * half_width + 2.0 * half_width * x / width
    top = (center_y + 1.0) * half_height - 2.0 * half_height * y / height
    frame_half_width = half_width * frame_width / width
    frame_half_height = half_height * frame_height / height
    camera.SetWindowCenter((left + frame_half_width) / frame_half_width,
                           (top - frame_half_height) / frame_half_height)
    if camera.GetParallelProjection():
        camera.SetParallelScale(frame_half_height)
    elif horizontal:
        camera.SetViewAngle(math.degrees(2.0 * math.atan(frame_half_width)))
    else:
        camera.SetViewAngle(math.degrees(2.0 * math.atan(frame_half_height)))


#: vtkCoordinate systems of 2-D actors that :func:`_place_2d` moves with the tiles
#: (VTK_DISPLAY, VTK_NORMALIZED_DISPLAY, VTK_VIEWPORT, VTK_NORMALIZED_VIEWPORT).
_PIXELS, _NORMALIZED = (0, 2), (1, 3)


def _actors_2d(renderer):
    """Every 2-D actor's position coordinates (vtkCoordinate) and their values, to move and
    restore (a scalar bar: its place in the whole picture, not in every tile)."""
    kept = []
    props = renderer.GetViewProps()
    props.InitTraversal()
    for _ in range(props.GetNumberOfItems()):
        prop = props.GetNextProp()
        if prop is None or not prop.IsA("vtkActor2D"):
            continue
        for coordinate in (prop.GetPositionCoordinate(), prop.GetPosition2Coordinate()):
            relative = coordinate.GetReferenceCoordinate() is not None
            kept.append((coordinate, coordinate.GetValue(), relative))
    return kept


def _place_2d(kept, size, corner, frame) -> None:
    """Move 2-D actors so that each frame shows its part of them as the whole picture would."""
    width, height = size
    (x, y), (frame_width, frame_height) = corner, frame
    bottom = height - y - frame_height  # the frame's lowest row, counted from the bottom
    for coordinate, (a, b, c), relative in kept:
        system = coordinate.GetCoordinateSystem()
        if system in _NORMALIZED:
            if relative:  # a width and height: the same pixels in a smaller frame
                coordinate.SetValue(a * width / frame_width, b * height / frame_height, c)
            else:
                coordinate.SetValue((a * width - x) / frame_width,
                                    (b * height - bottom) / frame_height, c)
        elif system in _PIXELS and not relative:
            coordinate.SetValue(a - x, b - bottom, c)


def _tiles(pl, size, limit) -> np.ndarray:
    """``pl``'s picture at ``size`` drawn in frames of at most ``limit`` and stitched."""
    frame, tiles = tile_layout(size, limit)
    camera = pl.camera
    saved = (camera.GetViewAngle(), tuple(camera.GetWindowCenter()), camera.GetParallelScale(),
             bool(camera.GetUseHorizontalViewAngle()))
    kept = _actors_2d(pl.renderer)
    image = np.empty((size[1], size[0], 3), dtype=np.uint8)
    window = pl.render_window
    window.SetSize(*frame)  # (not pyvista's window_size, which draws a frame at once)
    try:
        for (left, top, right, bottom), (x, y) in tiles:  # over the tiles: a handful
            _frame_tile(camera, saved, size, (x, y), frame)
            _place_2d(kept, size, (x, y), frame)
            pl.render()  # (before pyvista's first picture a no-op: screenshot draws it)
            shot = np.asarray(pl.screenshot(return_img=True))
            image[top:bottom, left:right] = shot[top - y:bottom - y, left - x:right - x, :3]
    finally:
        camera.SetViewAngle(saved[0])
        camera.SetWindowCenter(*saved[1])
        camera.SetParallelScale(saved[2])
        for coordinate, value, _ in kept:
            coordinate.SetValue(*value)
        window.SetSize(*size)
    return image


def screenshot(pl, *, engine: str = "VTK") -> np.ndarray:
    """``pl``'s picture at its window size, ``(height, width, 3)`` uint8, checked.

    In one frame where the OpenGL context can draw it (:func:`drawable_size`),
    else in tiles of that size, each drawn through the same projection (a
    window onto it: :func:`tile_layout`) and stitched: a picture of any size
    within :data:`hairvtk.mesh.lod.WINDOW_LIMITS`, never a black one. Then
    :func:`check_picture` on ``pl.groom`` (when it holds one).

    Raises
    ------
    BlankPictureError
        The picture is of one colour where the groom's hair should show.
    """
    import logging

    size = tuple(int(n) for n in pl.window_size)
    view = as_view(pl.camera)
    messages = []

    def keep(record):  # VTK's errors, as pyvista forwards them: the first says why
        messages.append(record.getMessage().strip().split("\n")[0])
        return True

    root = logging.getLogger()
    root.addFilter(keep)
    try:
        limit = drawable_size(pl)
        if limit is None or (size[0] <= limit[0] and size[1] <= limit[1]):
            pl.render()  # (before pyvista's first picture a no-op: screenshot draws it)
            image = np.asarray(pl.screenshot(return_img=True))[..., :3].copy()
        else:
            image = _tiles(pl, size, limit)
    finally:
        root.removeFilter(keep)
    groom = getattr(pl, "groom", None)
    if groom is not None:
        check_picture(image, groom, view, size, engine=engine,
                      reason=messages[0] if messages else None)
    return image


def _one_colour(image) -> bool:
    """Whether every pixel of ``image`` has the first pixel's colour (or there is none)."""
    image = np.asarray(image)
    if image.size == 0:
        return True
    first = image.reshape(-1, image.shape[-1])[0]
    for start in range(0, image.shape[0], 256):  # rows in blocks: no picture-sized mask
        if (image[start:start + 256] != first).any():
            return False
    return True


def hair_in_view(groom, view, window_size) -> bool:
    """Whether any point of the groom's centrelines lies in front of ``view`` and inside a
    picture of ``window_size`` (:meth:`hairvtk.mesh.lod.View.project`)."""
    if not groom.n_strands:
        return False
    points = np.asarray(groom.spines, dtype=float).reshape(-1, 3)
    pixels = view.project(points, window_size)
    inside = (np.abs(pixels[:, 0]) <= window_size[0] / 2.0) & \
        (np.abs(pixels[:, 1]) <= window_size[1] / 2.0)
    if view.parallel_scale is None:
        inside &= view.depth(points) > 0
    return bool(inside.any())


def check_picture(image, groom, view, window_size, *, engine: str, reason=None) -> np.ndarray:
    """``image``, unless it is empty or of one colour where the groom's hair should show.

    Parameters
    ----------
    image : (height, width, 3) uint8 ndarray
    groom : hairvtk.Groom
    view : hairvtk.mesh.lod.View
        The camera the picture was drawn through.
    window_size : (int, int)
    engine : str
        The renderer, for the message.
    reason : str, optional
        What the renderer said (its first error), for the message.

    Returns
    -------
    (height, width, 3) uint8 ndarray
        ``image``.

    Raises
    ------
    BlankPictureError
        One line: the engine, the size, the colour; nothing is to be written.
    """
    if not _one_colour(image) or not hair_in_view(groom, view, window_size):
        return image
    image = np.asarray(image)
    if image.size == 0:
        what = "an empty picture"
    else:
        rgb = tuple(int(c) for c in image.reshape(-1, image.shape[-1])[0][:3])
        what = f"a picture all of one colour, rgb{rgb},"
    said = f" ({engine}: {str(reason).strip().rstrip('.')})" if reason else ""
    raise BlankPictureError(f"{engine} gave back {what} at {window_size[0]} x {window_size[1]} "
                            f"where {groom.n_strands:,} strands should show{said}; "
                            f"nothing was written")


# ------------------------------------------------------------------ the camera


def _camera(groom, camera, window_size) -> View:
    return resolve_camera(groom, camera, window_size)


def _apply_camera(pl, view: View):
    pl.camera_position = view.camera_position()
    pl.camera.view_angle = view.view_angle
    pl.camera.SetWindowCenter(*view.window_center)
    if view.parallel_scale is not None:
        pl.camera.enable_parallel_projection()
        pl.camera.parallel_scale = view.parallel_scale
    pl.renderer.ResetCameraClippingRange()


# ------------------------------------------------------------------ validation


def _check_groom(groom):
    from ..groom.model import Groom

    if not isinstance(groom, Groom):
        raise TypeError(f"groom must be a hairvtk.Groom (from hairvtk.grow), got {type(groom).__name__}")
    return groom


def _check_bool(value, name):
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def _check_options(window_size, color_by, wireframe, show_base, lod):
    window_size = check_window_size(window_size)
    if color_by is not None:
        check_choice(color_by, "color_by", COLOR_BY)
    return (window_size, color_by, _check_bool(wireframe, "wireframe"),
            _check_bool(show_base, "show_base"), check_choice(lod, "lod", LODS))


def _look(look, color, tip_color, color_spread, base_color, background, shading, occlusion):
    """A :class:`Look` from ``look=`` or the separate options (not both)."""
    options = {"color": color, "tip_color": tip_color, "color_spread": color_spread,
               "base_color": base_color, "background": background, "occlusion": occlusion}
    if look is not None:
        given = [name for name, value in options.items() if value is not None]
        if given or shading != "hair":
            raise TypeError(f"look= and {given[0] if given else 'shading'}= cannot both be given")
        return as_look(look)
    return as_look(None, shading=shading, **options)


# ------------------------------------------------------------------ the scene


def _density(pl, groom):
    """The groom's hair density for occlusion (kept on the plotter for this groom)."""
    from .look import hair_density

    cached = getattr(pl, "_hair_density", None)
    if cached is None or cached[0] is not groom:
        cached = (groom, hair_density(groom))
        pl._hair_density = cached
    return cached[1]


def hair_mesh(mesh, groom, look: Look, *, density=None):
    """A shallow copy of a strand mesh with what :mod:`hairvtk.view.shading` reads.

    Point data added: ``HairColor`` (RGB uint8: the gradient and per-strand
    variation, around the groom's own colours where the look takes them; RGBA
    with the groom's opacity, :func:`hairvtk.view.look.groom_sample_colors`),
    and for hair shading ``HairOcclusion`` (float32, the light kept) and
    ``Tangents`` when the mesh has none.
    """
    from . import look as looks
    from .shading import COLORS, OCCLUSION, TANGENTS

    mesh = mesh.copy(deep=False)
    strand_id = np.asarray(mesh.point_data["strand_id"])
    s = np.asarray(mesh.point_data["s"])
    n, m = groom.n_strands, groom.samples_along
    # points on the spine samples: values per sample reach them by one gather each
    on_samples = looks.on_samples(s, m)
    tables, names = [], []  # per spine sample, gathered together below
    look = looks.groom_look(look, groom)  # the groom's own colour, unless one was given
    if look.graded or look.shading == "hair" or looks.has_own_values(groom, look):
        # the full level of detail's closed tubes cover a pixel twice (front and back)
        layers = 1 if "lod" in mesh.field_data else 2
        if on_samples:
            tables.append(looks.groom_sample_colors(groom, look, layers=layers))
            names.append(COLORS)
        else:
            mesh.point_data[COLORS] = looks.groom_point_colors(groom, look, strand_id, s,
                                                               layers=layers)
    if look.shading == "hair":
        if look.occlusion == "groom" and groom.n_strands:
            samples = looks.occlusion_samples(groom, density)
            if on_samples:
                tables.append(samples.reshape(-1))
                names.append(OCCLUSION)
            else:
                mesh.point_data[OCCLUSION] = looks.point_values(samples, strand_id,
                                                                s).astype(np.float32)
        else:
            mesh.point_data[OCCLUSION] = np.ones(mesh.n_points, dtype=np.float32)
        if TANGENTS not in mesh.point_data:  # the full mesh (or one made elsewhere)
            tangents = np.asarray(groom.tangents, dtype=np.float32)
            if on_samples:
                tables.append(tangents.reshape(-1, 3))
                names.append(TANGENTS)
            else:
                t = np.stack([looks.point_values(tangents[..., i], strand_id, s)
                              for i in range(3)], 1)
                t /= np.maximum(np.linalg.norm(t, axis=1, keepdims=True), 1e-12)
                mesh.point_data[TANGENTS] = t.astype(np.float32, copy=False)
    for name, values in zip(names, looks.gather_samples(tables, strand_id, s, m)):
        mesh.point_data[name] = values
    mesh.set_active_scalars(None)
    return mesh


def _hair_actor(pl, mesh, *, lod, color_by, wireframe, line_scale=1.0, look=None, groom=None):
    """Add (or replace) the hair actor named ``"hair"``."""
    look = look if look is not None else make_look()
    if color_by is not None:
        return _colormap_actor(pl, mesh, lod=lod, color_by=color_by, wireframe=wireframe,
                               line_scale=line_scale)
    from .shading import apply_hair_shader, hair_mapper

    shaded = look.shading == "hair"
    if groom is not None:
        look = groom_look(look, groom)  # the groom's own colour, unless one was given
        mesh = hair_mesh(mesh, groom, look, density=_density(pl, groom) if shaded else None)
    elif shaded:  # a mesh without its groom: hair shading needs its tangents, else Phong
        shaded = "Tangents" in mesh.point_data
        if shaded and "HairOcclusion" not in mesh.point_data:
            mesh = mesh.copy(deep=False)
            mesh.point_data["HairOcclusion"] = np.ones(mesh.n_points, dtype=np.float32)
    colors = "HairColor" in mesh.point_data
    actor = pv.Actor(mapper=hair_mapper(mesh, colors=colors))
    prop = actor.prop
    prop.color = look.color
    if shaded:
        prop.ambient, prop.diffuse, prop.specular = 0.0, 1.0, 0.0
    else:
        prop.ambient, prop.diffuse, prop.specular, prop.specular_power = 0.12, 0.85, 0.35, 24.0
    if lod == "lines" and mesh.n_lines:  # (the lines level is ribbons: mesh.lod.lines_mesh)
        width = float(mesh.field_data["line_width"][0]) if "line_width" in mesh.field_data else 1.0
        prop.line_width = width * line_scale
        prop.render_lines_as_tubes = True
    elif wireframe:
        prop.style = "wireframe"
        prop.line_width = line_scale
    else:
        prop.interpolation = "phong"
    if shaded:
        apply_hair_shader(actor)
    pl.add_actor(actor, name="hair", reset_camera=False, render=False)
    return actor


def _colormap_actor(pl, mesh, *, lod, color_by, wireframe, line_scale):
    """The hair coloured by a point array through a colormap, under Phong lighting."""
    kwargs = dict(name="hair", ambient=0.12, diffuse=0.85, specular=0.35, specular_power=24.0,
                  smooth_shading=False, show_scalar_bar=False, reset_camera=False)
    mesh = mesh.copy(deep=False)
    values = np.asarray(mesh.point_data[color_by])
    if color_by == "s":
        kwargs.update(scalars=values.astype(np.float32), cmap=COLORMAPS["s"], clim=(0.0, 1.0),
                      show_scalar_bar=True,
                      scalar_bar_args={"title": "s", "n_labels": 3, "fmt": "%.1f",
                                       "color": "black", "vertical": True,
                                       "position_x": 0.9, "position_y": 0.25,
                                       "height": 0.5, "width": 0.05})
    else:
        kwargs.update(scalars=(values % 10).astype(np.float32), cmap=COLORMAPS[color_by],
                      clim=(-0.5, 9.5), n_colors=10)
    if lod == "lines" and mesh.n_lines:
        width = float(mesh.field_data["line_width"][0]) if "line_width" in mesh.field_data else 1.0
        kwargs.update(line_width=width * line_scale, render_lines_as_tubes=True)
    elif wireframe:
        kwargs.update(style="wireframe", line_width=line_scale)
    actor = pl.add_mesh(mesh, **kwargs)
    if not mesh.n_lines and not wireframe:
        actor.prop.interpolation = "phong"
    return actor


def _base_actor(pl, groom, look=None):
    """The base, in the look's base colour, darkened under the hair for hair shading."""
    from .look import base_occlusion

    look = groom_look(look if look is not None else (pl.hair_look or make_look()), groom)
    mesh = groom.base
    kwargs = dict(name="base", color=look.base_color)
    if look.shading == "hair" and look.occlusion == "groom" and groom.n_strands:
        kept = base_occlusion(groom, _density(pl, groom))
        mesh = mesh.copy(deep=False)
        # in the hair's shadow the scalp takes the roots' colour: dense hair reads as hair, not skin
        shadow = (1.0 - kept)[:, None]
        rgb = (np.asarray(look.base_color, dtype=np.float32)[None, :] * kept[:, None]
               + np.asarray(look.color, dtype=np.float32)[None, :] * (SCALP_TINT * shadow))
        mesh.point_data["BaseColor"] = np.clip(np.rint(rgb * 255), 0, 255).astype(np.uint8)
        kwargs = dict(name="base", scalars="BaseColor", rgb=True)
    actor = pl.add_mesh(mesh, ambient=0.15, diffuse=0.8, specular=0.1, smooth_shading=False,
                        reset_camera=False, **kwargs)
    actor.prop.interpolation = "phong"
    return actor


def _build_scene(pl, groom, *, window_size, color_by, wireframe, show_base, lod, view,
                 line_scale=1.0, look=None):
    look = look if look is not None else (pl.hair_look or make_look())
    mesh = level_of_detail(groom, lod, window_size, view, cells="quads" if wireframe else "strips")
    pl.hair_mesh = mesh
    pl.hair_actor = _hair_actor(pl, mesh, lod=lod, color_by=color_by, wireframe=wireframe,
                                line_scale=line_scale, look=look, groom=groom)
    if show_base and groom.base is not None:
        pl.base_actor = _base_actor(pl, groom, look)
    else:
        pl.remove_actor("base")
        pl.base_actor = None
    pl.groom = groom


def _enable_ssao(pl, groom):
    """pyvista's screen-space ambient occlusion, scaled to the groom's size."""
    size = float(np.ptp(np.asarray(groom.spines).reshape(-1, 3), axis=0).max()) if groom.n_strands \
        else 1.0
    pl.enable_ssao(radius=SSAO["radius"] * size, bias=SSAO["bias"] * size,
                   kernel_size=SSAO["kernel_size"], blur=SSAO["blur"])


def plotter(groom, *, off_screen: bool = True, window_size=(1024, 768), color_by=None,
            wireframe: bool = False, show_base: bool = True, lod: str = "full", camera=None,
            background=None, anti_aliasing: bool = True, color=None, tip_color=None,
            color_spread=None, base_color=None, shading: str = "hair", occlusion=None,
            look=None):
    """A pyvista plotter holding the groom's scene (hair, base, lights, camera).

    Parameters
    ----------
    groom : hairvtk.Groom, HairParams, str or Path
        The groom; parameters to grow; or a hair file, read with :func:`hairvtk.load`
        (the scene is a :class:`hairvtk.view.scene.Scene`).
    off_screen : bool, default: True
        Off-screen through EGL; ``False`` opens a window (needs a display).
    window_size : (int, int), default: (1024, 768)
    color_by : {None, "strand_id", "cluster_id", "s"}, default: None
        Hair colour, or point data shown through a colormap (ids cycle through
        the 10 hues of ``tab10``; ``s`` from root to tip on ``viridis``), lit
        with Phong.
    wireframe : bool, default: False
        The tessellation's edges (the paper's Figure 2a) instead of smooth shading.
    show_base : bool, default: True
    lod : {"full", "auto", "lines"}, default: "full"
        See :mod:`hairvtk.mesh.lod`; ``"auto"`` is tessellated for this camera and size.
    camera : None, str, (azimuth, elevation, zoom), path, pyvista.Camera or [position, focal_point, view_up]
        ``None`` frames the groom; a name from :data:`hairvtk.view.camera.VIEWS`
        frames it from there; three numbers orbit the framing camera (degrees,
        degrees, zoom factor); a ``.json`` camera file (:mod:`hairvtk.view.camera`).
    background : colour, default: "white"
    anti_aliasing : bool, default: True
        Super-sampling (SSAA) off-screen, FXAA in a window.
    color, tip_color : colour or palette name, optional
        Hair colour at the root and at the tip (:func:`hairvtk.view.look.make_look`;
        ``color`` may name a palette of :data:`hairvtk.view.look.PALETTES`).
        ``color=None``: the groom's own colour where it has one (a file's,
        :attr:`hairvtk.Groom.color`; :func:`hairvtk.view.look.groom_look`), else
        the default brown. The groom's opacity is drawn whatever the colour.
    color_spread : float in [0, 1], optional
        Per-strand variation of value and hue (default 0.12 for hair shading, 0 for phong).
    base_color : colour, optional
    shading : {"hair", "phong"}, default: "hair"
        Kajiya-Kay along the strands' tangents (:mod:`hairvtk.view.shading`), or
        VTK's Phong lighting in one colour (the look before hair shading).
    occlusion : {"groom", "ssao", "none"}, optional
        Darkening inside the hair (default ``"groom"`` for hair shading).
    look : hairvtk.view.look.Look, optional
        All of the colour and shading options at once (instead of them).

    Returns
    -------
    pyvista.Plotter
        With attributes ``groom``, ``hair_actor``, ``base_actor``, ``hair_mesh``,
        ``hair_view`` (the :class:`hairvtk.mesh.lod.View` the LOD was made for),
        ``hair_look``.
    """
    off_screen = _check_bool(off_screen, "off_screen")
    anti_aliasing = _check_bool(anti_aliasing, "anti_aliasing")
    scene = _scene(groom, window_size, color_by, wireframe, show_base, lod, camera,
                   _look(look, color, tip_color, color_spread, base_color, background, shading,
                         occlusion))
    return scene.plotter(off_screen=off_screen, anti_aliasing=anti_aliasing)


def _scene(source, window_size, color_by, wireframe, show_base, lod, camera, look):
    """The :class:`~hairvtk.view.scene.Scene` of ``source`` (a Groom, HairParams or path)."""
    from .scene import Scene

    window_size, color_by, wireframe, show_base, lod = _check_options(
        window_size, color_by, wireframe, show_base, lod)
    return Scene(source, lod=lod, look=look, camera=camera, window_size=window_size,
                 wireframe=wireframe, show_base=show_base, color_by=color_by)


def render(groom, filename=None, *, window_size=(1024, 768), color_by=None, wireframe=False,
           show_base=True, lod="full", background=None, camera=None, color=None, tip_color=None,
           color_spread=None, base_color=None, shading="hair", occlusion=None,
           look=None, engine="vtk", spp=None, melanin=None, variant=None) -> np.ndarray:
    """An off-screen picture of a groom, drawn by VTK or path-traced by Mitsuba 3.

    Parameters
    ----------
    groom : hairvtk.Groom, HairParams, str or Path
        As for :func:`plotter`.
    filename : str or Path, optional
        Write the picture there as PNG (atomically), with the parameters as
        ``hairvtk:params`` text metadata (and the look and camera used).
    window_size, color_by, wireframe, show_base, lod, background, camera, color, tip_color, color_spread, base_color, shading, occlusion, look
        As for :func:`plotter`.
    engine : {"vtk", "mitsuba"}, default: "vtk"
        ``"mitsuba"``: the same scene path-traced with Chiang et al.'s hair BSDF
        (:mod:`hairvtk.view.pbr`; ``pip install hairvtk[pbr]``). ``shading`` and
        ``occlusion`` are VTK's; ``color_by`` and ``wireframe`` are VTK only.
    spp : int, default: 64
        Samples per pixel (``engine="mitsuba"``).
    melanin : float >= 0, optional
        Total melanin, overriding the one mapped from the colour (``engine="mitsuba"``).
    variant : {None, "scalar_rgb", "llvm_ad_rgb"}, default: None
        Mitsuba's variant; ``None`` the fastest that works here (``engine="mitsuba"``).

    Returns
    -------
    (height, width, 3) uint8 ndarray

    Examples
    --------
    >>> from hairvtk import HairParams, grow
    >>> image = render(grow(HairParams(clusters=2, strands_per_cluster=3, parts=4)),
    ...                window_size=(160, 120))
    >>> image.shape, image.dtype
    ((120, 160, 3), dtype('uint8'))
    """
    from ..io import check_output_path

    from .pbr import check_engine, check_melanin, check_spp, check_variant

    if filename is not None:  # before any work (a file is read after every check)
        filename = check_output_path(filename, suffixes={".png"}, name="filename")
    engine = check_engine(engine)
    pbr = {"spp": spp, "melanin": melanin, "variant": variant}
    if engine == "vtk":
        given = [name for name, value in pbr.items() if value is not None]
        if given:
            raise ValueError(f"{given[0]} applies to engine='mitsuba', not engine='vtk'")
    else:
        pbr = {"spp": check_spp(64 if spp is None else spp), "melanin": check_melanin(melanin),
               "variant": check_variant(variant)}
    look = _look(look, color, tip_color, color_spread, base_color, background, shading, occlusion)
    scene = _scene(groom, window_size, color_by, wireframe, show_base, lod, camera, look)
    if engine == "mitsuba":
        from .pbr import render_scene

        return render_scene(scene, filename, **pbr)
    return scene.render(filename)


def show_groom(groom, **kwargs):
    """:meth:`hairvtk.Groom.plot`: the groom's scene shown as pyvista datasets' ``plot`` does.

    Keyword arguments of :func:`plotter` (``window_size``, ``lod``, ``camera``,
    ``color``, ``shading``, ...) make the scene; the rest go to
    ``pyvista.Plotter.show`` (``screenshot``, ``jupyter_backend``,
    ``return_img``, ``return_cpos``, ...). ``off_screen`` defaults to
    ``pyvista.OFF_SCREEN``, and to ``True`` without a display.

    Returns
    -------
    What ``pyvista.Plotter.show`` returns.
    """
    import inspect

    from .options import has_display

    names = set(inspect.signature(plotter).parameters) - {"groom"}
    scene = {key: kwargs.pop(key) for key in list(kwargs) if key in names}
    if scene.get("off_screen") is None:
        scene["off_screen"] = bool(pv.OFF_SCREEN or not has_display())
    pl = plotter(groom, **scene)
    kwargs.setdefault("auto_close", True)
    try:
        return pl.show(**kwargs)
    finally:
        if kwargs["auto_close"]:
            pl.close()


def _metadata(params_json: str, window_size, **options) -> dict:
    from .._version import __version__

    data = {"hairvtk:params": params_json, "hairvtk:window_size": f"{window_size[0]}x{window_size[1]}",
            "Software": f"hairvtk {__version__}"}
    for key, value in options.items():
        data[f"hairvtk:{key}"] = str(value)
    return data


# ------------------------------------------------------------------ the interactive window
