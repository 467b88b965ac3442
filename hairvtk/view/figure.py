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
from .options import COLOR_BY, render_window_env

#: Warm brown hair.
HAIR_COLOR = "#7b4a2a"
#: Light skin / wood tone for the base.
BASE_COLOR = "#e6c9a2"
#: Colormaps for ``color_by``: ids cycle through 10 distinct hues; ``s`` is continuous.
COLORMAPS = {"strand_id": "tab10", "cluster_id": "tab10", "s": "viridis"}
#: Named view directions (towards the camera) and up vectors for ``camera=``.
VIEWS = {
    "iso": ((1.0, 1.0, 1.0), (0.0, 0.0, 1.0)),
    "xy": ((0.0, 0.0, 1.0), (0.0, 1.0, 0.0)),
    "xz": ((0.0, -1.0, 0.0), (0.0, 0.0, 1.0)),
    "yz": ((1.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
    "front": ((0.0, 0.0, 1.0), (0.0, 1.0, 0.0)),
    "three_quarter": ((1.0, 0.8, 1.0), (0.0, 1.0, 0.0)),
    "high": ((1.0, 1.0, 2.0), (0.0, 0.0, 1.0)),
}
#: Default view per base: the plane from a three-quarter view above, the torus from
#: higher up (55 degrees) so its hole shows through the hair, anything else isometric.
DEFAULT_VIEWS = {"plane": "three_quarter", "torus": "high"}
#: vtkSSAAPass draws at this many times the window's width and height, so line widths
#: (in its pixels) are scaled by it (measured: a 12 px line comes out 5.35 px wide).
SSAA_SCALE = math.sqrt(5.0)
#: Fraction of the window the framed groom fills.
FILL = 0.92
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
    #: Interactive window only: its state, and checkbox widgets by name.
    hair_window = None
    hair_checkboxes = None

    @property
    def slider_widgets(self):
        """The slider widgets, in the order they were added (``widgets.slider_widgets``)."""
        return self.widgets.slider_widgets


def _new_plotter(*, off_screen: bool, window_size) -> HairPlotter:
    with render_window_env(off_screen):
        return HairPlotter(off_screen=off_screen, window_size=list(window_size))


# ------------------------------------------------------------------ the camera


def frame_view(points, direction, up, window_size, *, view_angle: float = 30.0,
               fill: float = FILL) -> View:
    """A perspective camera looking along ``-direction`` that fits ``points`` in the window.

    The camera distance is the smallest at which every point is inside the
    ``fill`` fraction of the view in both width and height; the focal point is
    then moved sideways so the points' projected extent is centred.

    Parameters
    ----------
    points : (n, 3) ndarray
    direction : (3,) array_like
        From the focal point towards the camera.
    up : (3,) array_like
    window_size : (int, int)

    Examples
    --------
    >>> cube = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    >>> view = frame_view(cube, (0, 0, 1), (0, 1, 0), (400, 400))
    >>> np.round(view.focal_point, 6) + 0.0, round(float(view.position[2]), 2)
    (array([0., 0., 0.]), 5.06)
    """
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    width, height = check_window_size(window_size)
    back = np.asarray(direction, dtype=float)
    back = back / np.linalg.norm(back)
    right = np.cross(-back, up)
    right /= np.linalg.norm(right)
    true_up = np.cross(right, -back)
    tan_y = math.tan(math.radians(view_angle) / 2.0) * fill
    tan_x = tan_y * width / height
    center = 0.5 * (points.min(axis=0) + points.max(axis=0))
    for _ in range(4):
        relative = points - center
        x, y, z = relative @ right, relative @ true_up, relative @ back
        distance = max(np.max(np.abs(x) / tan_x + z), np.max(np.abs(y) / tan_y + z), 1e-9)
        sx, sy = x / (distance - z), y / (distance - z)
        shift_x, shift_y = 0.5 * (sx.max() + sx.min()), 0.5 * (sy.max() + sy.min())
        if abs(shift_x) < 1e-6 * tan_x and abs(shift_y) < 1e-6 * tan_y:
            break
        center = center + distance * (shift_x * right + shift_y * true_up)
    relative = points - center
    x, y, z = relative @ right, relative @ true_up, relative @ back
    distance = max(np.max(np.abs(x) / tan_x + z), np.max(np.abs(y) / tan_y + z), 1e-9)
    return View(center + distance * back, center, true_up, view_angle, None)


def default_camera(groom, window_size, view: str | None = None, *, left_margin: float = 0.0) -> View:
    """The camera that frames ``groom``, from ``view`` (default: :data:`DEFAULT_VIEWS`).

    ``left_margin`` is a fraction of the window's width kept free on the left
    (for the interactive window's controls): the groom is framed in the rest.
    """
    if view is None:
        view = DEFAULT_VIEWS.get(groom.base_kind, "iso")
    direction, up = VIEWS[view]
    step = max(1, groom.n_strands // 20000)
    points = [groom.spines[::step].reshape(-1, 3)]
    if groom.shape is not None:
        points.append(np.asarray(groom.shape.points, dtype=float).reshape(-1, 3))
    points = np.concatenate(points)
    width, height = check_window_size(window_size)
    framed = frame_view(points, direction, up, (max(16, round(width * (1.0 - left_margin))), height))
    if left_margin:
        framed = dataclasses.replace(framed, window_center=(-left_margin, 0.0))
    return framed


def _camera(groom, camera, window_size) -> View:
    if camera is None or isinstance(camera, str):
        if isinstance(camera, str) and camera not in VIEWS:
            raise ValueError(f"camera must be one of {', '.join(map(repr, VIEWS))}, a "
                             f"pyvista.Camera or [position, focal_point, up], got {camera!r}")
        return default_camera(groom, window_size, camera)
    return as_view(camera)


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


def _check_color(value, name):
    try:
        return pv.Color(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a colour (a name, '#rrggbb' or an RGB triple), "
                         f"got {value!r}") from None


def _check_options(window_size, color_by, wireframe, show_base, lod):
    window_size = check_window_size(window_size)
    if color_by is not None:
        check_choice(color_by, "color_by", COLOR_BY)
    return (window_size, color_by, _check_bool(wireframe, "wireframe"),
            _check_bool(show_base, "show_base"), check_choice(lod, "lod", LODS))


# ------------------------------------------------------------------ the scene


def _hair_actor(pl, mesh, *, lod, color_by, wireframe, line_scale=1.0):
    """Add (or replace) the hair actor named ``"hair"``."""
    kwargs = dict(name="hair", color=HAIR_COLOR, ambient=0.12, diffuse=0.85, specular=0.35,
                  specular_power=24.0, smooth_shading=False, show_scalar_bar=False, reset_camera=False)
    if color_by is not None:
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
        del kwargs["color"]
    if lod == "lines":
        width = float(mesh.field_data["line_width"][0]) if "line_width" in mesh.field_data else 1.0
        kwargs.update(line_width=width * line_scale, render_lines_as_tubes=True)
    elif wireframe:
        kwargs.update(style="wireframe", line_width=line_scale)
    actor = pl.add_mesh(mesh, **kwargs)
    if lod != "lines" and not wireframe:
        actor.prop.interpolation = "phong"
    return actor


def _base_actor(pl, groom):
    actor = pl.add_mesh(groom.base, name="base", color=BASE_COLOR, ambient=0.15, diffuse=0.8,
                        specular=0.1, smooth_shading=False, reset_camera=False)
    actor.prop.interpolation = "phong"
    return actor


def _build_scene(pl, groom, *, window_size, color_by, wireframe, show_base, lod, view,
                 line_scale=1.0):
    mesh = level_of_detail(groom, lod, window_size, view, cells="quads" if wireframe else "strips")
    pl.hair_mesh = mesh
    pl.hair_actor = _hair_actor(pl, mesh, lod=lod, color_by=color_by, wireframe=wireframe,
                                line_scale=line_scale)
    if show_base and groom.base is not None:
        pl.base_actor = _base_actor(pl, groom)
    else:
        pl.remove_actor("base")
        pl.base_actor = None
    pl.groom = groom


def plotter(groom, *, off_screen: bool = True, window_size=(1024, 768), color_by=None,
            wireframe: bool = False, show_base: bool = True, lod: str = "full", camera=None,
            background="white", anti_aliasing: bool = True):
    """A pyvista plotter holding the groom's scene (hair, base, lights, camera).

    Parameters
    ----------
    groom : hairvtk.Groom
    off_screen : bool, default: True
        Off-screen through EGL; ``False`` opens a window (needs a display).
    window_size : (int, int), default: (1024, 768)
    color_by : {None, "strand_id", "cluster_id", "s"}, default: None
        Hair colour, or point data shown through a colormap (ids cycle through
        the 10 hues of ``tab10``; ``s`` from root to tip on ``viridis``).
    wireframe : bool, default: False
        The tessellation's edges (the paper's Figure 2a) instead of smooth shading.
    show_base : bool, default: True
    lod : {"full", "auto", "lines"}, default: "full"
        See :mod:`hairvtk.mesh.lod`; ``"auto"`` is tessellated for this camera and size.
    camera : None, str, pyvista.Camera or [position, focal_point, up], default: None
        ``None`` frames the groom; a name from :data:`VIEWS` frames it from there.
    background : colour, default: "white"
    anti_aliasing : bool, default: True
        Super-sampling (SSAA) off-screen, FXAA in a window.

    Returns
    -------
    pyvista.Plotter
        With attributes ``groom``, ``hair_actor``, ``base_actor``, ``hair_mesh``,
        ``hair_view`` (the :class:`hairvtk.mesh.lod.View` the LOD was made for).
    """
    _check_groom(groom)
    window_size, color_by, wireframe, show_base, lod = _check_options(
        window_size, color_by, wireframe, show_base, lod)
    off_screen = _check_bool(off_screen, "off_screen")
    anti_aliasing = _check_bool(anti_aliasing, "anti_aliasing")
    background = _check_color(background, "background")
    view = _camera(groom, camera, window_size)
    pl = _new_plotter(off_screen=off_screen, window_size=window_size)
    try:
        pl.set_background(background)
        _build_scene(pl, groom, window_size=window_size, color_by=color_by, wireframe=wireframe,
                     show_base=show_base, lod=lod, view=view,
                     line_scale=SSAA_SCALE if off_screen and anti_aliasing else 1.0)
        _apply_camera(pl, view)
        pl.hair_view = view
        pl.hair_style = {"color_by": color_by, "wireframe": wireframe, "show_base": show_base,
                         "lod": lod}
        if anti_aliasing:
            pl.enable_anti_aliasing("ssaa" if off_screen else "fxaa")
        else:
            pl.disable_anti_aliasing()
    except BaseException:
        pl.close()
        raise
    return pl


def render(groom, filename=None, *, window_size=(1024, 768), color_by=None, wireframe=False,
           show_base=True, lod="full", background="white", camera=None) -> np.ndarray:
    """An off-screen picture of a groom.

    Parameters
    ----------
    groom : hairvtk.Groom
    filename : str or Path, optional
        Write the picture there as PNG (atomically), with the parameters as
        ``hairvtk:params`` text metadata.
    window_size, color_by, wireframe, show_base, lod, background, camera
        As for :func:`plotter`.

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
    from ..io import check_output_path, save_png

    _check_groom(groom)
    if filename is not None:
        filename = check_output_path(filename, suffixes={".png"}, name="filename")
    window_size, color_by, wireframe, show_base, lod = _check_options(
        window_size, color_by, wireframe, show_base, lod)
    pl = plotter(groom, off_screen=True, window_size=window_size, color_by=color_by,
                 wireframe=wireframe, show_base=show_base, lod=lod, camera=camera,
                 background=background)
    try:
        image = np.asarray(pl.screenshot(return_img=True))[..., :3].copy()
    finally:
        pl.close()
    if filename is not None:
        save_png(filename, image, metadata=_metadata(groom.describe(), window_size, lod=lod,
                                                     color_by=color_by, wireframe=wireframe))
    return image


def _metadata(params_json: str, window_size, **options) -> dict:
    from .. import __version__

    data = {"hairvtk:params": params_json, "hairvtk:window_size": f"{window_size[0]}x{window_size[1]}",
            "Software": f"hairvtk {__version__}"}
    for key, value in options.items():
        data[f"hairvtk:{key}"] = str(value)
    return data


# ------------------------------------------------------------------ the interactive window
