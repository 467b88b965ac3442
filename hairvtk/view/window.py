"""The paper's interactive window (Figure 17): sliders, toggles, regrow on release.

``hairvtk.view.interactive`` and ``hairvtk.view.show`` are these functions;
the window is made without ``VTK_DEFAULT_OPENGL_WINDOW`` and needs a display
(Xvfb in the tests).
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from .._checks import check_choice
from ..mesh.lod import LODS, as_view, check_window_size
from ..groom.params import BASES
from .figure import _apply_camera, _build_scene, _metadata, _new_plotter, default_camera
from .options import check_display

#: The interactive window's sliders, in the paper's order: name, range, integer?
SLIDERS = (
    ("rest_angle_range", (0.0, 120.0), False),
    ("parts", (1, 30), True),
    ("length_range", (1.0, 120.0), False),
    ("strands_per_cluster", (1, 200), True),
    ("clusters", (1, 400), True),
)
#: Fraction of the interactive window's width taken by the controls on the left.
PANEL = 0.3


def _preset_sizes() -> dict:
    """Base sizes per base (the paper's figures' presets), used when the base is switched."""
    from ..groom.presets import load_preset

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
        from ..groom import grow
        from ..groom.params import ParamError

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
        from ..io import check_output_path, save_png

        path = check_output_path(path if path is not None else self.screenshot_path,
                                 suffixes={".png"}, name="screenshot")
        image = np.asarray(self.pl.screenshot(return_img=True))[..., :3].copy()
        save_png(path, image, metadata=_metadata(self.pl.groom.describe(), image.shape[1::-1],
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
    from ..io import check_output_path
    from ..groom.params import HairParams

    if not isinstance(params, HairParams):
        raise TypeError(f"params must be a HairParams, got {type(params).__name__}")
    window_size = check_window_size(window_size)
    lod = check_choice(lod, "lod", LODS)
    check_display()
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
    from ..io import check_output_path

    if screenshot is not None:
        screenshot = check_output_path(screenshot, suffixes={".png"}, name="screenshot")
    window_size = check_window_size(window_size)
    lod = check_choice(lod, "lod", LODS)
    check_display()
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
