"""The paper's interactive window (Figure 17): sliders, toggles, regrow on release.

``hairvtk.view.interactive`` and ``hairvtk.view.show`` are these functions;
the window is made without ``VTK_DEFAULT_OPENGL_WINDOW`` and needs a display
(Xvfb in the tests).
"""

from __future__ import annotations

import contextlib
import time
from pathlib import Path

import numpy as np

from .._checks import check_choice
from ..mesh.lod import LODS, as_view, check_window_size
from ..groom.params import BASES
from .figure import (HAIR_COLOR, _apply_camera, _build_scene, _metadata, _new_plotter,
                     default_camera)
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
#: Samples kept along each strand in the mesh drawn while the camera moves (ends included).
MOVING_SAMPLES = 8
#: Milliseconds of stillness after a camera move before the full level of detail is drawn
#: again (a scroll of the mouse wheel is many short moves: they stay coarse until it stops).
SETTLE_MS = 150
#: Name of the actor drawn while moving.
MOVING_ACTOR = "hair_moving"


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


@contextlib.contextmanager
def _quiet(pl):
    """No render while actors are added (pyvista renders on every ``add_mesh``/``add_text``)."""
    saved = pl.suppress_rendering
    pl.suppress_rendering = True
    try:
        yield
    finally:
        pl.suppress_rendering = saved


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
        #: Draw :func:`moving_mesh` while the camera moves or a slider is dragged, and after a
        #: regrow until the full level of detail is ready (``False``: the old window, always the
        #: full one; ``scripts/bench_window.py`` measures both).
        self.coarse_while_moving = True
        self.interacting = False
        #: The still mesh (``lod``) is out of date: for another groom, or ``auto`` for another camera.
        self.stale = False
        self.refine_seconds = None
        self.detail_seconds = None
        self.fxaa = True
        self._moving = (None, None)  # (groom, mesh): the moving mesh is made once per groom
        self._timer = None
        self._grown_at = None
        self._still = None

    # -- growing

    def regrow(self, params, *, reframe=False):
        """Grow ``params`` and show it; on a bad value keep the old hair and say why.

        The new hair is drawn at once as :func:`moving_mesh` (its centrelines), and
        at the window's level of detail right after (:meth:`refine`, from the event
        loop), so a slider's release shows the new groom without waiting for its
        full tessellation.
        """
        from ..groom import grow
        from ..groom.params import ParamError

        pl = self.pl
        start = time.perf_counter()
        try:
            groom = grow(params, tessellate=self.lod == "full" and not self.coarse_while_moving)
        except ParamError as error:
            self.message = f"not regrown: {error}"
            self.update_text()
            return False
        if reframe or pl.hair_view is None:
            pl.hair_view = default_camera(groom, self.window_size, left_margin=PANEL)
            _apply_camera(pl, pl.hair_view)
        pl.hair_params = params
        self._grown_at = start
        if self.coarse_while_moving and pl.groom is not None:
            base_changed = pl.groom.shape is not groom.shape
            pl.groom = groom
            if base_changed:
                self._show_base(groom)
            self.stale = True
            self._show_moving()
            pl.renderer.ResetCameraClippingRange()
            self.message = ""
            self.update_text()
            self.pl.render()
            self.regrow_seconds = time.perf_counter() - start
            self.schedule_refine(1)
            return True
        self._build(groom)
        pl.renderer.ResetCameraClippingRange()
        self.regrow_seconds = time.perf_counter() - start
        self.message = ""
        self.update_text()
        return True

    def _build(self, groom):
        """The still scene: hair at the window's level of detail, and the base."""
        pl = self.pl
        with _quiet(pl):
            _build_scene(pl, groom, window_size=self.window_size, color_by=None,
                         wireframe=self.wireframe, show_base=True, lod=self.lod,
                         view=as_view(pl.camera))
        self._lod_camera = _camera_key(pl.camera)
        self._still = pl.hair_mesh
        self.stale = False
        actor = pl.actors.get(MOVING_ACTOR)
        if actor is not None:
            actor.SetVisibility(False)

    def _show_base(self, groom):
        from .figure import _base_actor

        if groom.base is not None:
            with _quiet(self.pl):
                self.pl.base_actor = _base_actor(self.pl, groom)
        else:
            self.pl.remove_actor("base")
            self.pl.base_actor = None

    # -- level of detail while moving

    def moving_actor(self):
        """The actor of :func:`moving_mesh` for the current groom (made once per groom)."""
        pl = self.pl
        groom, mesh = self._moving
        actor = pl.actors.get(MOVING_ACTOR)
        if groom is not pl.groom or actor is None:
            mesh = moving_mesh(pl.groom)
            actor = add_moving_actor(pl, mesh)
            self._moving = (pl.groom, mesh)
        return actor

    def _show_moving(self):
        pl = self.pl
        actor = self.moving_actor()
        actor.SetVisibility(True)
        if pl.hair_actor is not None:
            pl.hair_actor.SetVisibility(False)
        pl.hair_mesh = self._moving[1]
        pl.renderer.SetUseFXAA(False)

    def start_interaction(self, *_):
        """The camera starts moving (or a slider is grabbed): draw the moving mesh."""
        self.interacting = True
        self._cancel_timer()
        if self.coarse_while_moving and self.pl.groom is not None:
            self._show_moving()

    def end_interaction(self, *_):
        """The camera stopped: the full level of detail once it has been still a moment."""
        self.interacting = False
        if self.coarse_while_moving:
            self.schedule_refine(SETTLE_MS)
        else:
            self.refine()

    def end_slider(self, *_):
        """A slider was released (and the hair regrown, if its value changed): refine at once."""
        self.interacting = False
        self.schedule_refine(1)

    def schedule_refine(self, milliseconds):
        """Call :meth:`refine` from the event loop after ``milliseconds`` (at once without one)."""
        iren = self.pl.iren.interactor if self.pl.iren is not None else None
        if iren is None or not iren.GetInitialized():  # no event loop yet (not shown)
            self.refine()
            return
        self._cancel_timer()
        self._timer = iren.CreateOneShotTimer(int(milliseconds))

    def _cancel_timer(self):
        if self._timer is not None and self.pl.iren is not None:
            self.pl.iren.interactor.DestroyTimer(self._timer)
        self._timer = None

    def on_timer(self, timer_id):
        if self._timer is not None and timer_id == self._timer:
            self._timer = None
            self.refine()

    @property
    def refining(self) -> bool:
        """Whether the full level of detail is still to be drawn."""
        return self._timer is not None or self.pl.hair_mesh is self._moving[1]

    def refine(self):
        """Draw the still level of detail: rebuilt for a new groom, or ``auto`` for a new camera."""
        pl = self.pl
        self._cancel_timer()
        if self.interacting or pl.groom is None:
            return
        start = time.perf_counter()
        rebuilt = self.stale or (self.lod == "auto" and _camera_key(pl.camera) != self._lod_camera)
        if rebuilt:
            self._build(pl.groom)
        else:
            pl.hair_mesh = self._still
            actor = pl.actors.get(MOVING_ACTOR)
            if actor is not None:
                actor.SetVisibility(False)
            pl.hair_actor.SetVisibility(True)
        pl.renderer.SetUseFXAA(self.fxaa)
        pl.renderer.ResetCameraClippingRange()
        if rebuilt:
            self.refine_seconds = time.perf_counter() - start
            self.message = f"level of detail redone in {self.refine_seconds:.2f} s"
        self.update_text()
        pl.render()
        if self._grown_at is not None:
            self.detail_seconds = time.perf_counter() - self._grown_at
            self._grown_at = None
            self.update_text()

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

    def modifier_slider(self, index, key, integer):
        """A slider's callback for parameter ``key`` of modifier ``index`` of the stack."""
        def callback(value):
            if self.updating:
                return
            value = int(round(value)) if integer else round(float(value), 3)
            stack = [dict(m) for m in self.pl.hair_params.modifiers]
            stack[index][key] = value
            self.change(modifiers=tuple(stack))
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
        if self.lod == "auto" or self.stale:  # auto's wireframe shows quads, not strips: rebuild
            self._build(self.pl.groom)
        else:
            prop = self.pl.hair_actor.prop
            prop.style = "wireframe" if self.wireframe else "surface"
            prop.interpolation = "flat" if self.wireframe else "phong"
        self.update_text()
        self.pl.render()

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
                 + (f" (full detail {self.detail_seconds:.2f} s)" if self.detail_seconds else "")
                 + (f", last frame {self.frame_seconds:.2f} s" if self.frame_seconds else ""),
                 f"press s to save {self.screenshot_path.name}"]
        if self.message:
            lines.append(self.message)
        return "\n".join(lines)

    def update_text(self):
        with _quiet(self.pl):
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
        from .camera import save_camera

        camera_file = save_camera(self.pl.camera, path.with_suffix(".json"))  # for --camera FILE
        self.message = f"saved {path} and {camera_file.name}"
        self.screenshot_path = _next_free(self.screenshot_base)
        self.update_text()
        return path

    def on_char(self, interactor, _event):
        # VTK's own 'w'/'s' keys switch every actor's representation: keep the toggle's.
        if interactor.GetKeySym() in ("w", "s") and self.lod != "lines":
            self.pl.hair_actor.prop.style = "wireframe" if self.wireframe else "surface"

    def on_interaction_end(self, *_):
        """The camera stopped moving (kept for callers of the old name)."""
        self.end_interaction()

    def on_render_start(self, *_):
        self._frame_start = time.perf_counter()

    def on_render_end(self, *_):
        if self._frame_start is not None:
            self.frame_seconds = time.perf_counter() - self._frame_start
            self._frame_start = None


def _timer_callback(state):
    """A TimerEvent observer that is given the timer's id (VTK passes it as call data)."""
    from ..mesh._vtk import VTK_INT

    def callback(_interactor, _event, timer_id):
        state.on_timer(timer_id)

    callback.CallDataType = VTK_INT
    return callback


def moving_mesh(groom):
    """What the window draws while the camera moves: each strand's centreline, coarsely.

    At most :data:`MOVING_SAMPLES` of the strand's own spine samples, evenly
    spaced, ends included (7 of 20), as one polyline drawn one pixel wide:
    30,000 line segments for the
    paper's 5,000 strands, which software rendering draws well over 10 times a
    second (``scripts/bench_window.py``).

    Parameters
    ----------
    groom : hairvtk.Groom

    Returns
    -------
    pyvista.PolyData
        Polylines, point data ``strand_id`` and ``s``; field data ``lod`` = ``"moving"``.

    Examples
    --------
    >>> from hairvtk import HairParams, grow
    >>> mesh = moving_mesh(grow(HairParams(clusters=2, strands_per_cluster=3, parts=4)))
    >>> mesh.n_cells, mesh.n_points
    (6, 42)
    """
    from ..mesh.lod import along_candidates
    from ..mesh.polydata import polydata

    spines = groom.spines
    n, m, _ = spines.shape
    keep = next((c for c in along_candidates(m) if len(c) <= MOVING_SAMPLES), np.arange(m))
    k = len(keep)
    points = np.ascontiguousarray(spines[:, keep], dtype=np.float32).reshape(-1, 3)
    s_values = (keep / max(1, m - 1)).astype(np.float32)
    return polydata(points, lines=np.arange(n * k, dtype=np.int32).reshape(n, k),
                    point_data={"strand_id": np.repeat(np.arange(n, dtype=np.int32), k),
                                "s": np.tile(s_values, n)},
                    field_data={"lod": ["moving"]})


def add_moving_actor(pl, mesh):
    """Add :func:`moving_mesh` ``mesh`` to ``pl`` (hidden), coloured as the hair is.

    With the plotter's look (``pl.hair_look``), every point gets the hair's own
    root-to-tip colour and per-strand variation; otherwise the hair actor's colour.
    """
    from .look import groom_point_colors

    look = getattr(pl, "hair_look", None)
    kwargs = dict(name=MOVING_ACTOR, line_width=1.0, ambient=0.4, diffuse=0.6, specular=0.0,
                  reset_camera=False, show_scalar_bar=False)
    if look is not None and pl.groom is not None:  # the groom's own colours too
        colors = groom_point_colors(pl.groom, look, np.asarray(mesh.point_data["strand_id"]),
                                    np.asarray(mesh.point_data["s"]))
        kwargs.update(scalars=colors, rgb=True)
    else:
        kwargs["color"] = pl.hair_actor.prop.color if pl.hair_actor is not None else HAIR_COLOR
    with _quiet(pl):
        actor = pl.add_mesh(mesh.copy(deep=False), **kwargs)
    actor.SetVisibility(False)
    return actor


def _count(mesh) -> str:
    """``"1,234 triangles"`` (quads count twice, strips by their length) or line segments."""
    if mesh.GetNumberOfLines():
        return f"{mesh.n_points - mesh.GetNumberOfLines():,} line segments"
    strips = mesh.GetStrips()
    triangles = strips.GetNumberOfConnectivityIds() - 2 * strips.GetNumberOfCells()
    polys = mesh.GetPolys()
    triangles += polys.GetNumberOfConnectivityIds() - 2 * polys.GetNumberOfCells()
    return f"{triangles:,} triangles"


def interactive(params, *, window_size=(1280, 900), lod: str = "auto", screenshot_path=None,
                look=None, camera=None):
    """The paper's Figure 17 window, built but not shown.

    Controls (the hair regrows when a control is released):

    * sliders ``rest_angle_range``, ``parts``, ``length_range``,
      ``strands_per_cluster``, ``clusters`` (in ``plotter.slider_widgets``, in
      that order);
    * checkboxes (lower left): *combed* (off: messy), *wireframe* (off: smooth),
      and the base as radio buttons *plane*, *sphere*, *torus*;
    * key ``s``: save the window as PNG (atomically) to the file named in the
      window's text (``screenshot_path``, default ``hairvtk-window.png`` in the
      current folder, numbered when it exists), and the camera beside it as
      ``.json`` (what ``--camera FILE.json`` and ``camera=`` read).

    Parameters
    ----------
    params : HairParams
    window_size : (int, int), default: (1280, 900)
    lod : {"full", "auto", "lines"}, default: "auto"
        The still level of detail; ``"auto"`` is rebuilt for the new camera when
        a rotation ends. While the camera moves (and a slider is dragged), and
        after a regrow until the still mesh is ready, the window draws
        :func:`moving_mesh` instead.
    screenshot_path : str or Path, optional
    look : hairvtk.view.look.Look, optional
        Colours and shading (:func:`hairvtk.view.look.make_look`; default: hair shading).
    camera : optional
        The first camera, as ``render``'s ``camera=`` (orbits are around the window's
        framing camera).

    Returns
    -------
    pyvista.Plotter
        With ``hair_params`` (current parameters), ``groom``, ``hair_checkboxes``
        (name -> widget), ``hair_window`` (state; ``hair_window.save_screenshot()``).
    """
    from ..io import check_output_path
    from ..groom.params import HairParams
    from .camera import check_camera
    from .look import as_look

    if not isinstance(params, HairParams):
        raise TypeError(f"params must be a HairParams, got {type(params).__name__}")
    look, camera = as_look(look), check_camera(camera)
    window_size = check_window_size(window_size)
    lod = check_choice(lod, "lod", LODS)
    check_display()
    screenshot_path = check_output_path(screenshot_path if screenshot_path is not None
                                        else Path.cwd() / "hairvtk-window.png",
                                        suffixes={".png"}, name="screenshot_path")
    pl = _new_plotter(off_screen=False, window_size=window_size)
    try:
        pl.hair_look = look
        pl.set_background(look.background)
        pl.hair_view = None
        state = _Window(pl, params, window_size, lod, screenshot_path)
        pl.hair_window = state
        if not state.regrow(params, reframe=True):
            raise ValueError(state.message)
        if camera is not None:
            from .camera import orbit

            pl.hair_view = (orbit(pl.hair_view, *camera) if isinstance(camera, tuple)
                            else as_view(camera))
            _apply_camera(pl, pl.hair_view)
            state.stale = True
            state.refine()
        pl.hair_checkboxes = {}
        _add_controls(pl, state, params, window_size)
        pl.add_key_event("s", state.save_screenshot)
        if pl.iren is not None:
            iren = pl.iren.interactor
            iren.AddObserver("CharEvent", state.on_char, -1.0)
            iren.AddObserver("TimerEvent", _timer_callback(state))
            for source in filter(None, [iren, iren.GetInteractorStyle()]):
                source.AddObserver("StartInteractionEvent", state.start_interaction)
                source.AddObserver("EndInteractionEvent", state.end_interaction, -1.0)
            for slider in pl.slider_widgets:  # after the slider's own callback (the regrow)
                slider.AddObserver("StartInteractionEvent", state.start_interaction)
                slider.AddObserver("EndInteractionEvent", state.end_slider, -1.0)
        pl.render_window.AddObserver("StartEvent", state.on_render_start)
        pl.render_window.AddObserver("EndEvent", state.on_render_end)
        pl.renderer.SetUseFXAA(True)  # FXAA itself (pyvista may take this VTK for EGL and run SSAA)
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
        from ..groom.modifiers import SLIDERS as MODIFIER_SLIDERS

        for row, (index, modifier) in enumerate(  # the stack's main parameters, top right
                [(i, m) for i, m in enumerate(params.modifiers)
                 if not isinstance(m.get(MODIFIER_SLIDERS[m["type"]][0]), dict)][:4]):
            key, (low, high), integer = MODIFIER_SLIDERS[modifier["type"]]
            value = modifier[key]
            low, high = min(low, value), max(high, value)
            y = 0.93 - 0.115 * row
            pl.add_slider_widget(state.modifier_slider(index, key, integer), [low, high],
                                 value=value, title=f"{index + 1}. {modifier['type']} {key}",
                                 pointa=(0.76, y), pointb=(0.98, y), interaction_event="end",
                                 title_height=0.018, fmt="%.0f" if integer else "%.2f",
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


def show(params, *, screenshot=None, window_size=(1280, 900), lod: str = "auto", look=None,
         camera=None) -> int:
    """Open the interactive window (needs a display).

    Parameters
    ----------
    params : HairParams
    screenshot : str or Path, optional
        Render the window once with its widgets, save it there as PNG
        (atomically) and close, instead of waiting for the user.
    window_size : (int, int), default: (1280, 900)
    lod : {"full", "auto", "lines"}, default: "auto"
    look, camera : optional
        As for :func:`interactive`.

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
    pl = interactive(params, window_size=window_size, lod=lod, look=look, camera=camera)
    try:
        if screenshot is not None:
            pl.show(interactive=False, auto_close=False)
            pl.hair_window.save_screenshot(screenshot)
        else:
            pl.show(title="hairvtk", auto_close=False)
    finally:
        pl.close()
    return 0
