"""Pictures from a plotter: one frame or tiles, checked, with hairvtk's PNG metadata.

Every off-screen picture (a scene's, a video frame, the paper's figures) is
taken by :func:`screenshot`: in one frame where the OpenGL context can draw it
(:func:`drawable_size`), else in tiles of that size (:func:`tile_layout`), each
a window onto the same projection, stitched. Then :func:`check_picture` refuses
a picture of one colour where the groom's hair should show.

Off-screen plotters are made by :func:`new_plotter` with
``VTK_DEFAULT_OPENGL_WINDOW=vtkEGLRenderWindow`` set while the render window is
created (Mesa's EGL, no X connection, no warning); the interactive window is made
without it and needs a display.
"""

from __future__ import annotations

import math
import os

import numpy as np

from .options import BlankPictureError, NoWindowError, render_window_env

#: vtkSSAAPass draws at this many times the window's width and height, so line widths
#: (in its pixels) are scaled by it (measured: a 12 px line comes out 5.35 px wide).
SSAA_SCALE = math.sqrt(5.0)
#: Pixels a tile draws beyond its share of the picture on every side that lies inside the
#: picture, dropped when the tiles are stitched: SSAA's down-sampling reads 1.5 pixels
#: around each pixel, and this keeps it from seeing the tile's edge (:func:`screenshot`).
TILE_MARGIN = 8


def new_plotter(*, off_screen: bool, window_size, serial: bool = False):
    """A ``pyvista.Plotter`` of ``window_size``: off-screen through EGL, or a window.

    Off-screen with ``serial``, its EGL window is started at once with Mesa
    rasterizing in this thread (:func:`~hairvtk.view.options.render_window_env`).
    A window gets no multisampled framebuffer: it anti-aliases with FXAA, and
    multisampling would multiply every frame's fragment work in software rendering.

    Parameters
    ----------
    off_screen : bool
    window_size : (int, int)
    serial : bool, default: False

    Returns
    -------
    pyvista.Plotter
    """
    import pyvista as pv

    if not off_screen:
        return _window_plotter(window_size)
    with render_window_env(off_screen, serial=serial):
        pl = pv.Plotter(off_screen=off_screen, window_size=list(window_size))
        if serial:
            pl.render_window.Initialize()
    return pl


#: How many times a window is asked of VTK before its X connection is taken as failed.
WINDOW_ATTEMPTS = 5


def _window_plotter(window_size):
    """A plotter on a real window, or :class:`~hairvtk.view.options.NoWindowError`.

    VTK's first X connection in a process fails now and then on a loaded machine
    (measured here: about one start in three with four busy loops on the two cores),
    and VTK then falls back silently to an off-screen EGL window whose event loop
    returns at once: the window would never show and ``show`` would exit 0. A
    window that is not an X window is closed and asked for again.
    """
    import time

    import pyvista as pv

    for attempt in range(WINDOW_ATTEMPTS):
        with render_window_env(False), pv.vtk_verbosity("off"):
            pl = pv.Plotter(off_screen=False, window_size=list(window_size))
        made = pl.render_window.GetClassName()
        if os.environ.get("WAYLAND_DISPLAY") or "XOpenGL" in made:
            pl.render_window.SetMultiSamples(0)
            return pl
        pl.close()
        time.sleep(0.05 * 2 ** attempt)
    raise NoWindowError(f"show could not open a window on the display DISPLAY="
                       f"{os.environ.get('DISPLAY')!r} (VTK made a "
                       f"{made} instead, {WINDOW_ATTEMPTS} times); "
                       "is its X server running? Render off-screen with "
                       "'hairvtk render -o FILE.png'")


def supersampled(pl) -> bool:
    """Whether ``pl`` draws through VTK's SSAA pass.

    A frame :data:`SSAA_SCALE` times as wide and tall as its window, as pyvista's
    ``enable_anti_aliasing("ssaa")`` sets it up.

    Parameters
    ----------
    pl : pyvista.Plotter

    Returns
    -------
    bool
    """
    passes = getattr(pl.renderer, "_render_passes", None)  # pyvista's record of its passes
    return getattr(passes, "_ssaa_pass", None) is not None


def ssaa_size(window_size) -> tuple[int, int]:
    """The frame VTK's SSAA pass draws a ``window_size`` picture in.

    ``int(side * sqrt(5))`` each way, as ``vtkSSAAPass`` makes it.

    Parameters
    ----------
    window_size : (int, int)
        The picture's width and height.

    Returns
    -------
    (int, int)
        The frame's width and height.

    Examples
    --------
    >>> ssaa_size((640, 480))
    (1431, 1073)
    """
    return tuple(int(side * SSAA_SCALE) for side in window_size)


def ssaa_filter(image, window_size) -> np.ndarray:
    """``image``, drawn at :func:`ssaa_size` of ``window_size``, filtered down by VTK's SSAA pass.

    The picture is the background of an empty scene (one texel a pixel of the SSAA
    frame) drawn through ``vtkSSAAPass`` at ``window_size``: the very filter an
    anti-aliased picture of one process goes through, so a frame composited at the
    SSAA size (:mod:`hairvtk.sweep.composite`) comes out as one process draws it.

    Parameters
    ----------
    image : (h, w, 3) ndarray of uint8
        The frame, ``(w, h) == ssaa_size(window_size)``.
    window_size : (int, int)
        The picture's width and height.

    Returns
    -------
    (window_size[1], window_size[0], 3) ndarray of uint8
    """
    import pyvista as pv

    frame = ssaa_size(window_size)
    if image.shape[:2] != (frame[1], frame[0]):
        raise ValueError(f"image must be the SSAA frame of {tuple(window_size)}, "
                         f"{frame[0]} x {frame[1]} pixels (width x height), "
                         f"got {image.shape[1]} x {image.shape[0]}")
    pl = new_plotter(off_screen=True, window_size=window_size)
    try:
        texture = pv.Texture(np.ascontiguousarray(image[..., :3]))
        texture.interpolate = False  # one texel a pixel of the SSAA frame
        pl.renderer.SetBackgroundTexture(texture)
        pl.renderer.TexturedBackgroundOn()
        pl.enable_anti_aliasing("ssaa")
        return np.array(pl.screenshot(return_img=True)[..., :3])
    finally:
        pl.close()


def _supersampled_limit(limit: int) -> int:
    """The largest window side whose SSAA frame is at most ``limit`` pixels.

    The frame is ``int(side * sqrt(5))`` wide, as VTK's ``vtkSSAAPass`` makes it.
    """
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

    Parameters
    ----------
    pl : pyvista.Plotter

    Returns
    -------
    (int, int) or None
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
    """Set ``camera`` to draw one tile of the whole picture.

    The part of the whole picture (``size``, seen through the camera state ``saved``) that
    a ``frame`` with its top-left corner at picture pixel ``corner`` covers: the same
    projection, a smaller window onto it (vtkCamera's view angle or parallel scale and its
    window centre).
    """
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
    """Every 2-D actor's position coordinates (vtkCoordinate) and their values.

    To move and restore them (a scalar bar: its place in the whole picture, not in every
    tile).
    """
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


def screenshot(pl, *, groom=None, engine: str = "VTK") -> np.ndarray:
    """``pl``'s picture at its window size, ``(height, width, 3)`` uint8, checked.

    In one frame where the OpenGL context can draw it (:func:`drawable_size`),
    else in tiles of that size, each drawn through the same projection (a
    window onto it: :func:`tile_layout`) and stitched: a picture of any size
    within :data:`hairvtk.mesh.camera.WINDOW_LIMITS`, never a black one. Then
    :func:`check_picture` for ``groom`` (when given: the groom ``pl`` shows).

    Parameters
    ----------
    pl : pyvista.Plotter
    groom : hairvtk.Groom, optional
        The groom drawn, whose hair should show (:func:`check_picture`).
    engine : str, default: "VTK"
        The renderer, for the message.

    Returns
    -------
    (height, width, 3) uint8 ndarray

    Raises
    ------
    BlankPictureError
        The picture is of one colour where the groom's hair should show.
    """
    import logging

    from ..mesh.camera import as_view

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
    """Whether any point of the groom's centrelines is seen by ``view``.

    In front of it and inside a picture of ``window_size``
    (:meth:`hairvtk.mesh.camera.View.project`).

    Parameters
    ----------
    groom : hairvtk.Groom
    view : hairvtk.mesh.camera.View
    window_size : (int, int)

    Returns
    -------
    bool
    """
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
    view : hairvtk.mesh.camera.View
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


def png_metadata(params_json: str, window_size, **options) -> dict:
    """The PNG text metadata of a hairvtk picture.

    The groom's description, the size, the software, and ``options`` (each as
    ``hairvtk:<key>``, its ``str``).

    Parameters
    ----------
    params_json : str
        The groom's description (:meth:`hairvtk.Groom.describe`), as ``hairvtk:params``.
    window_size : (int, int)
    **options
        More keys: ``lod``, ``look`` (JSON), ``camera`` (JSON), ...

    Returns
    -------
    dict
        Text key -> value, for :func:`hairvtk.io.save_png`.

    Examples
    --------
    >>> png_metadata("{}", (320, 240), lod="auto")["hairvtk:window_size"]
    '320x240'
    """
    from .._version import __version__

    data = {"hairvtk:params": params_json,
            "hairvtk:window_size": f"{window_size[0]}x{window_size[1]}",
            "Software": f"hairvtk {__version__}"}
    for key, value in options.items():
        data[f"hairvtk:{key}"] = str(value)
    return data
