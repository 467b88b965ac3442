"""Pictures of a groom: off-screen figures and the paper's interactive window (Figure 17).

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

import contextlib
import dataclasses
import math
import os
import time
from pathlib import Path

import numpy as np
import pyvista as pv

from ._checks import check_choice
from .lod import LODS, View, as_view, check_window_size, level_of_detail

#: Warm brown hair.
HAIR_COLOR = "#7b4a2a"
#: Light skin / wood tone for the base.
BASE_COLOR = "#e6c9a2"
COLOR_BY = (None, "strand_id", "cluster_id", "s")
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
#: The interactive window's sliders, in the paper's order: name, range, integer?
SLIDERS = (
    ("rest_angle_range", (0.0, 120.0), False),
    ("parts", (1, 30), True),
    ("length_range", (1.0, 120.0), False),
    ("strands_per_cluster", (1, 200), True),
    ("clusters", (1, 400), True),
)
BASES = ("plane", "sphere", "torus")
NO_DISPLAY = ("show needs a display: DISPLAY is not set; use hairvtk render -o FILE.png "
              "or run under xvfb-run")
#: Fraction of the interactive window's width taken by the controls on the left.
PANEL = 0.3


# ------------------------------------------------------------------ environment


@contextlib.contextmanager
def _render_window_env(off_screen: bool):
    """Set (off-screen) or clear (window) ``VTK_DEFAULT_OPENGL_WINDOW`` while a window is made."""
    name = "VTK_DEFAULT_OPENGL_WINDOW"
    saved = os.environ.get(name)
    if off_screen:
        os.environ[name] = "vtkEGLRenderWindow"
    else:
        os.environ.pop(name, None)
    try:
        yield
    finally:
        if saved is None:
            os.environ.pop(name, None)
        else:
            os.environ[name] = saved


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
    #: The :class:`hairvtk.lod.View` the scene was framed (and its LOD made) for.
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
    with _render_window_env(off_screen):
        return HairPlotter(off_screen=off_screen, window_size=list(window_size))


def has_display() -> bool:
    """Whether an X (or Wayland) display is named in the environment."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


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
        view = DEFAULT_VIEWS.get(groom.params.base, "iso")
    direction, up = VIEWS[view]
    step = max(1, groom.n_strands // 20000)
    spines = groom.spines[::step].reshape(-1, 3)
    points = np.concatenate([spines, np.asarray(groom.shape.points, dtype=float).reshape(-1, 3)])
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
    from .groom import Groom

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
        check_choice(color_by, "color_by", COLOR_BY[1:])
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
    if show_base:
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
        See :mod:`hairvtk.lod`; ``"auto"`` is tessellated for this camera and size.
    camera : None, str, pyvista.Camera or [position, focal_point, up], default: None
        ``None`` frames the groom; a name from :data:`VIEWS` frames it from there.
    background : colour, default: "white"
    anti_aliasing : bool, default: True
        Super-sampling (SSAA) off-screen, FXAA in a window.

    Returns
    -------
    pyvista.Plotter
        With attributes ``groom``, ``hair_actor``, ``base_actor``, ``hair_mesh``,
        ``hair_view`` (the :class:`hairvtk.lod.View` the LOD was made for).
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
    from .io import check_output_path, save_png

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
        save_png(filename, image, metadata=_metadata(groom.params, window_size, lod=lod,
                                                     color_by=color_by, wireframe=wireframe))
    return image


def _metadata(params, window_size, **options) -> dict:
    from . import __version__

    data = {"hairvtk:params": params.to_json(), "hairvtk:window_size": f"{window_size[0]}x{window_size[1]}",
            "Software": f"hairvtk {__version__}"}
    for key, value in options.items():
        data[f"hairvtk:{key}"] = str(value)
    return data


# ------------------------------------------------------------------ the interactive window


def _preset_sizes() -> dict:
    """Base sizes per base (the paper's figures' presets), used when the base is switched."""
    from .presets import load_preset

    sizes = {}
    for base, name in (("plane", "fig11"), ("sphere", "fig13"), ("torus", "fig15")):
        try:
            preset = load_preset(name)
        except (ValueError, OSError):
            continue
        sizes[base] = {"base_size": preset.base_size, "minor_radius": preset.minor_radius,
                       "thickness": preset.thickness}
    return sizes


def _camera_key(camera) -> tuple:
    return (tuple(camera.position), tuple(camera.focal_point), tuple(camera.up), camera.view_angle)


def _next_free(path: Path) -> Path:
    """``path`` itself if free, else the first free ``stem-001.png``, ``stem-002.png``, ..."""
    if not path.exists():
        return path
    for number in range(1, 100000):
        candidate = path.with_name(f"{path.stem}-{number:03d}{path.suffix}")
        if not candidate.exists():
            return candidate
    raise ValueError(f"screenshot_path: no free name left beside {str(path)!r}")


class _Window:
    """State and callbacks of the interactive window (kept on the plotter as ``hair_window``)."""

    def __init__(self, pl, params, window_size, lod, screenshot_path):
        self.pl = pl
        self.window_size = window_size
        self.lod = lod
        self.wireframe = False
        self.screenshot_base = Path(screenshot_path)
        self.screenshot_path = _next_free(self.screenshot_base)
        self.base_sizes = _preset_sizes()
        if params.base in BASES:
            self.base_sizes[params.base] = {"base_size": params.base_size,
                                            "minor_radius": params.minor_radius,
                                            "thickness": params.thickness}
        self.regrow_seconds = 0.0
        self.frame_seconds = None
        self.message = ""
        self.updating = False
        self._frame_start = None
        self._lod_camera = None

    # -- growing

    def regrow(self, params, *, reframe=False):
        """Grow ``params`` and show it; on a bad value keep the old hair and say why."""
        from .groom import grow
        from .params import ParamError

        pl = self.pl
        start = time.perf_counter()
        try:
            groom = grow(params, tessellate=self.lod == "full")
        except ParamError as error:
            self.message = f"not regrown: {error}"
            self.update_text()
            return False
        if reframe or pl.hair_view is None:
            pl.hair_view = default_camera(groom, self.window_size, left_margin=PANEL)
            _apply_camera(pl, pl.hair_view)
        _build_scene(pl, groom, window_size=self.window_size, color_by=None,
                     wireframe=self.wireframe, show_base=True, lod=self.lod, view=as_view(pl.camera))
        self._lod_camera = _camera_key(pl.camera)
        pl.renderer.ResetCameraClippingRange()
        pl.hair_params = params
        self.regrow_seconds = time.perf_counter() - start
        self.message = ""
        self.update_text()
        return True

    def change(self, **changes):
        """Regrow with some fields changed, unless they are already the current values."""
        params = self.pl.hair_params
        if all(getattr(params, key) == value for key, value in changes.items()):
            return False
        try:
            new = params.replace(**changes)
        except ValueError as error:
            self.message = f"not regrown: {error}"
            self.update_text()
            return False
        return self.regrow(new, reframe="base" in changes)

    # -- controls

    def slider(self, name, integer):
        def callback(value):
            if self.updating:
                return
            value = int(round(value)) if integer else round(float(value), 2)
            self.change(**{name: value})
        return callback

    def style_toggle(self, state):
        if not self.updating:
            self.change(style="combed" if state else "messy")

    def wireframe_toggle(self, state):
        if self.updating:
            return
        self.wireframe = bool(state)
        if self.lod == "lines":
            return
        if self.lod == "auto":  # its wireframe shows quads, not strips: rebuild
            _build_scene(self.pl, self.pl.groom, window_size=self.window_size, color_by=None,
                         wireframe=self.wireframe, show_base=True, lod="auto",
                         view=as_view(self.pl.camera))
            self.update_text()
            return
        prop = self.pl.hair_actor.prop
        prop.style = "wireframe" if self.wireframe else "surface"
        prop.interpolation = "flat" if self.wireframe else "phong"
        self.update_text()

    def base_toggle(self, base):
        def callback(state):
            if self.updating:
                return
            if not state and self.pl.hair_params.base == base:  # a radio button stays on
                self._set_base_boxes(base)
                return
            if state:
                self._set_base_boxes(base)
                # the size (and strand thickness) this base had, or its preset's
                self.change(base=base, **self.base_sizes.get(base, {"base_size": None,
                                                                   "minor_radius": None}))
        return callback

    def _set_base_boxes(self, base):
        self.updating = True
        try:
            for name in BASES:
                self.pl.hair_checkboxes[name].GetRepresentation().SetState(int(name == base))
        finally:
            self.updating = False

    # -- text, screenshots, level of detail

    def status(self) -> str:
        groom = self.pl.groom
        lines = [f"{groom.n_strands:,} strands, {_count(self.pl.hair_mesh)} (lod {self.lod})",
                 f"regrown in {self.regrow_seconds:.2f} s"
                 + (f", last frame {self.frame_seconds:.2f} s" if self.frame_seconds else ""),
                 f"press s to save {self.screenshot_path.name}"]
        if self.message:
            lines.append(self.message)
        return "\n".join(lines)

    def update_text(self):
        self.pl.add_text(self.status(), position="lower_right", font_size=10, color="black",
                         name="status")

    def save_screenshot(self, path=None) -> Path:
        """Save the window (widgets included) as PNG, atomically; returns the path."""
        from .io import check_output_path, save_png

        path = check_output_path(path if path is not None else self.screenshot_path,
                                 suffixes={".png"}, name="screenshot")
        image = np.asarray(self.pl.screenshot(return_img=True))[..., :3].copy()
        save_png(path, image, metadata=_metadata(self.pl.hair_params, image.shape[1::-1],
                                                 lod=self.lod, wireframe=self.wireframe))
        self.message = f"saved {path}"
        self.screenshot_path = _next_free(self.screenshot_base)
        self.update_text()
        return path

    def on_char(self, interactor, _event):
        # VTK's own 'w'/'s' keys switch every actor's representation: keep the toggle's.
        if interactor.GetKeySym() in ("w", "s") and self.lod != "lines":
            self.pl.hair_actor.prop.style = "wireframe" if self.wireframe else "surface"

    def on_interaction_end(self, *_):
        """Rebuild the ``auto`` mesh for the camera the user left."""
        if self.lod != "auto" or _camera_key(self.pl.camera) == self._lod_camera:
            return
        start = time.perf_counter()
        _build_scene(self.pl, self.pl.groom, window_size=self.window_size, color_by=None,
                     wireframe=self.wireframe, show_base=True, lod="auto", view=as_view(self.pl.camera))
        self._lod_camera = _camera_key(self.pl.camera)
        self.message = f"level of detail redone in {time.perf_counter() - start:.2f} s"
        self.update_text()
        self.pl.render()

    def on_render_start(self, *_):
        self._frame_start = time.perf_counter()

    def on_render_end(self, *_):
        if self._frame_start is not None:
            self.frame_seconds = time.perf_counter() - self._frame_start
            self._frame_start = None


def _count(mesh) -> str:
    """``"1,234 triangles"`` (quads count twice, strips by their length) or line segments."""
    if mesh.GetNumberOfLines():
        return f"{mesh.n_points - mesh.GetNumberOfLines():,} line segments"
    strips = mesh.GetStrips()
    triangles = strips.GetNumberOfConnectivityIds() - 2 * strips.GetNumberOfCells()
    polys = mesh.GetPolys()
    triangles += polys.GetNumberOfConnectivityIds() - 2 * polys.GetNumberOfCells()
    return f"{triangles:,} triangles"


def interactive(params, *, window_size=(1280, 900), lod: str = "full", screenshot_path=None):
    """The paper's Figure 17 window, built but not shown.

    Controls (the hair regrows when a control is released):

    * sliders ``rest_angle_range``, ``parts``, ``length_range``,
      ``strands_per_cluster``, ``clusters`` (in ``plotter.slider_widgets``, in
      that order);
    * checkboxes (lower left): *combed* (off: messy), *wireframe* (off: smooth),
      and the base as radio buttons *plane*, *sphere*, *torus*;
    * key ``s``: save the window as PNG (atomically) to the file named in the
      window's text (``screenshot_path``, default ``hairvtk-window.png`` in the
      current folder, numbered when it exists).

    Parameters
    ----------
    params : HairParams
    window_size : (int, int), default: (1280, 900)
    lod : {"full", "auto", "lines"}, default: "full"
        ``"auto"`` is rebuilt for the new camera when a rotation ends.
    screenshot_path : str or Path, optional

    Returns
    -------
    pyvista.Plotter
        With ``hair_params`` (current parameters), ``groom``, ``hair_checkboxes``
        (name -> widget), ``hair_window`` (state; ``hair_window.save_screenshot()``).
    """
    from .io import check_output_path
    from .params import HairParams

    if not isinstance(params, HairParams):
        raise TypeError(f"params must be a HairParams, got {type(params).__name__}")
    window_size = check_window_size(window_size)
    lod = check_choice(lod, "lod", LODS)
    if not has_display():
        raise RuntimeError(NO_DISPLAY)
    screenshot_path = check_output_path(screenshot_path if screenshot_path is not None
                                        else Path.cwd() / "hairvtk-window.png",
                                        suffixes={".png"}, name="screenshot_path")
    pl = _new_plotter(off_screen=False, window_size=window_size)
    try:
        pl.set_background("white")
        pl.hair_view = None
        state = _Window(pl, params, window_size, lod, screenshot_path)
        pl.hair_window = state
        if not state.regrow(params, reframe=True):
            raise ValueError(state.message)
        pl.hair_checkboxes = {}
        _add_controls(pl, state, params, window_size)
        pl.add_key_event("s", state.save_screenshot)
        if pl.iren is not None:
            pl.iren.interactor.AddObserver("CharEvent", state.on_char, -1.0)
            pl.iren.interactor.AddObserver("EndInteractionEvent", state.on_interaction_end)
            style = pl.iren.interactor.GetInteractorStyle()
            if style is not None:
                style.AddObserver("EndInteractionEvent", state.on_interaction_end)
        pl.render_window.AddObserver("StartEvent", state.on_render_start)
        pl.render_window.AddObserver("EndEvent", state.on_render_end)
        pl.enable_anti_aliasing("fxaa")
        state.update_text()
    except BaseException:
        pl.close()
        raise
    return pl


def _add_controls(pl, state, params, window_size):
    width, height = window_size
    state.updating = True  # the sliders' callbacks fire once when made
    try:
        for row, (name, (low, high), integer) in enumerate(SLIDERS):
            value = getattr(params, name)
            low, high = min(low, value), max(high, value)
            y = 0.93 - 0.115 * row
            pl.add_slider_widget(state.slider(name, integer), [low, high], value=value, title=name,
                                 pointa=(0.02, y), pointb=(0.26, y), interaction_event="end",
                                 title_height=0.018, fmt="%.0f" if integer else "%.1f",
                                 color="black", style="modern")
        size, gap, x = 24, 34, 12
        boxes = [("combed", params.style == "combed", state.style_toggle, "combed (off: messy)"),
                 ("wireframe", False, state.wireframe_toggle, "wireframe (off: smooth)")]
        boxes += [(base, params.base == base, state.base_toggle(base), f"base: {base}")
                  for base in BASES]
        for row, (name, value, callback, label) in enumerate(reversed(boxes)):
            y = 12 + gap * row
            widget = pl.add_checkbox_button_widget(callback, value=value, position=(x, y), size=size,
                                                   border_size=3, color_on="#7b4a2a",
                                                   color_off="#dddddd")
            pl.hair_checkboxes[name] = widget
            pl.add_text(label, position=(x + size + 10, y + 3), font_size=10, color="black",
                        name=f"label_{name}")
    finally:
        state.updating = False


def show(params, *, screenshot=None, window_size=(1280, 900), lod: str = "full") -> int:
    """Open the interactive window (needs a display).

    Parameters
    ----------
    params : HairParams
    screenshot : str or Path, optional
        Render the window once with its widgets, save it there as PNG
        (atomically) and close, instead of waiting for the user.
    window_size : (int, int), default: (1280, 900)
    lod : {"full", "auto", "lines"}, default: "full"

    Returns
    -------
    int
        0 when the window was closed (or the screenshot written).
    """
    from .io import check_output_path

    if screenshot is not None:
        screenshot = check_output_path(screenshot, suffixes={".png"}, name="screenshot")
    window_size = check_window_size(window_size)
    lod = check_choice(lod, "lod", LODS)
    if not has_display():
        raise RuntimeError(NO_DISPLAY)
    pl = interactive(params, window_size=window_size, lod=lod)
    try:
        if screenshot is not None:
            pl.show(interactive=False, auto_close=False)
            pl.hair_window.save_screenshot(screenshot)
        else:
            pl.show(title="hairvtk", auto_close=False)
    finally:
        pl.close()
    return 0
