"""The paper's interactive window (Figure 17): sliders, toggles, regrow on release.

``hairvtk.view.interactive`` and ``hairvtk.view.show`` are these functions;
the window is made without ``VTK_DEFAULT_OPENGL_WINDOW`` and needs a display
(Xvfb in the tests). A :class:`Window` is the window's state and event loop: it
changes its :class:`~hairvtk.view.scene.Scene` only through
:meth:`~hairvtk.view.scene.Scene.set` and draws it through a
:class:`~hairvtk.view.scene_view.SceneView`.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np

from .._checks import check_choice
from ..groom.params import BASES
from ..mesh.camera import check_window_size
from ..mesh.lod import LODS
from .actors import quiet
from .options import check_display
from .pictures import png_metadata
from .scene import Scene
from .scene_view import SceneView

#: Fraction of the interactive window's width taken by the controls on the left (the paper's).
PANEL = 0.3
#: Fraction of the width taken by the modifier sliders on the right.
RIGHT_PANEL = 0.22
#: Milliseconds of stillness after a camera move before the full level of detail is drawn
#: again (a scroll of the mouse wheel is many short moves: they stay coarse until it stops).
SETTLE_MS = 150
#: Modifier sliders shown at most (top right), one per modifier's main parameter.
MODIFIER_ROWS = 6


def next_free(path: Path) -> Path:
    """``path`` itself if free, else the first free ``stem-001.png``, ``stem-002.png``, ...

    Parameters
    ----------
    path : Path

    Returns
    -------
    Path
    """
    if not path.exists():
        return path
    for number in range(1, 100000):
        candidate = path.with_name(f"{path.stem}-{number:03d}{path.suffix}")
        if not candidate.exists():
            return candidate
    raise ValueError(f"screenshot_path: no free name left beside {str(path)!r}")


class Window:
    """The interactive window: its scene, the presenter drawing it, its controls and event loop.

    What is drawn is the :class:`~hairvtk.view.scene.Scene`'s (:attr:`scene`),
    through :attr:`view` (a :class:`~hairvtk.view.scene_view.SceneView` on the
    window's plotter, :attr:`pl`); this adds the event loop: the moving mesh
    while the camera moves or a slider is dragged, the still level of detail
    :data:`SETTLE_MS` after it stops. Made by :func:`interactive`.

    Parameters
    ----------
    view : hairvtk.view.scene_view.SceneView
        The presenter on the window's plotter (``SceneView.open(scene, off_screen=False)``).
    screenshot_path : str or Path
        Where key ``s`` saves the window (numbered when it exists).

    Attributes
    ----------
    pl : pyvista.Plotter
        The window's plotter (``show``, ``close``, ``camera``, ``iren``, ...).
    view : hairvtk.view.scene_view.SceneView
    scene : hairvtk.view.scene.Scene
    checkboxes : dict
        Checkbox widgets by name (``combed``, ``wireframe``, the bases).
    """

    def __init__(self, view, screenshot_path):
        self.view = view
        self.pl = view.plotter
        self.scene = scene = view.scene
        self.checkboxes = {}
        self.window_size = scene.window_size
        self.lod = scene.lod
        self.screenshot_base = Path(screenshot_path)
        self.screenshot_path = next_free(self.screenshot_base)
        self.frame_seconds = None
        self.message = ""
        self.updating = False
        self._frame_start = None
        #: Draw the moving mesh while the camera moves or a slider is dragged, and after a
        #: regrow until the full level of detail is ready (``False``: the old window, always the
        #: full one; ``scripts/bench_window.py`` measures both).
        self.coarse_while_moving = True
        self.interacting = False
        self.refine_seconds = None
        self.detail_seconds = None
        self.fxaa = True
        self._timer = None
        self._grown_at = None

    @property
    def slider_widgets(self) -> list:
        """The slider widgets, in the order they were added."""
        return self.pl.widgets.slider_widgets

    def show(self, **kwargs):
        """``pyvista.Plotter.show`` of the window (``auto_close=False`` to keep it).

        Parameters
        ----------
        **kwargs
            As for ``pyvista.Plotter.show``.

        Returns
        -------
        object
            What ``pyvista.Plotter.show`` returns.
        """
        return self.pl.show(**kwargs)

    def close(self) -> None:
        """Stop the window's timer and close its plotter."""
        self._cancel_timer()
        self.pl.close()

    @property
    def wireframe(self) -> bool:
        """The scene's wireframe toggle."""
        return self.scene.wireframe

    @property
    def regrow_seconds(self) -> float:
        """Seconds the scene's last regrow (or modifier stack) took."""
        return self.scene.regrow_seconds

    # -- changing the groom

    def apply(self, name, value) -> bool:
        """Set a scene control and show the result; on a bad value keep the hair and say why.

        A new groom is drawn at once as its moving mesh (its centrelines), and
        at the window's level of detail right after (:meth:`refine`, from the event
        loop), so a slider's release shows the new groom without waiting for its
        full tessellation.

        Parameters
        ----------
        name : str
            A control of the scene (:meth:`hairvtk.view.scene.Scene.controls`).
        value
            Its new value, as :meth:`hairvtk.view.scene.Scene.set` takes it.

        Returns
        -------
        bool
            Whether the scene changed (``False`` too when refused: :attr:`message` says why).
        """
        start = time.perf_counter()
        groom = self.scene.groom
        try:
            changed = self.scene.set(name, value)
        except (ValueError, TypeError) as error:
            self.message = f"not regrown: {error}"
            self._update_text()
            return False
        if not changed:
            return False
        self.message = ""
        self._show_change(start, groom)
        return True

    def _show_change(self, start, groom):
        pl = self.pl
        if self.scene.groom is not groom:
            self._grown_at = start
            if self.coarse_while_moving:
                self.view.show_moving()
                self._update_text()
                pl.render()
                self._schedule_refine(1)
                return
        self.view.refine(fxaa=self.fxaa)
        self._update_text()
        pl.render()

    # -- level of detail while moving

    def _start_interaction(self, *_):
        """The camera starts moving (or a slider is grabbed): draw the moving mesh."""
        self.interacting = True
        self._cancel_timer()
        if self.coarse_while_moving and self.view.groom is not None:
            self.view.show_moving()

    def _end_interaction(self, *_):
        """The camera stopped: the full level of detail once it has been still a moment."""
        self.interacting = False
        if self.coarse_while_moving:
            self._schedule_refine(SETTLE_MS)
        else:
            self.refine()

    def _end_slider(self, *_):
        """A slider was released (and the hair regrown, if its value changed): refine at once."""
        self.interacting = False
        self._schedule_refine(1)

    def _schedule_refine(self, milliseconds):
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

    def _on_timer(self, timer_id):
        if self._timer is not None and timer_id == self._timer:
            self._timer = None
            self.refine()

    @property
    def refining(self) -> bool:
        """Whether the full level of detail is still to be drawn."""
        return self._timer is not None or self.view.moving

    @property
    def stale(self) -> bool:
        """Whether the still mesh is out of date.

        As :meth:`hairvtk.view.scene_view.SceneView.stale` tells.
        """
        return self.view.stale()

    def refine(self):
        """Draw the still level of detail: rebuilt for a new groom, or ``auto`` for a new camera."""
        pl = self.pl
        self._cancel_timer()
        if self.interacting or self.view.groom is None:
            return
        start = time.perf_counter()
        if self.view.refine(fxaa=self.fxaa):
            self.refine_seconds = time.perf_counter() - start
            self.message = f"level of detail redone in {self.refine_seconds:.2f} s"
        self._update_text()
        pl.render()
        if self._grown_at is not None:
            self.detail_seconds = time.perf_counter() - self._grown_at
            self._grown_at = None
            self._update_text()

    # -- controls

    def _slider(self, name, integer):
        def callback(value):
            if self.updating:
                return
            value = int(round(value)) if integer else round(float(value), 2)
            self.apply(name, value)
        return callback

    def _modifier_slider(self, name, integer):
        """A slider's callback for modifier control ``name`` (``modifier_<index>_<key>``)."""
        def callback(value):
            if self.updating:
                return
            value = int(round(value)) if integer else round(float(value), 3)
            self.apply(name, value)
        return callback

    def _style_toggle(self, state):
        if not self.updating:
            self.apply("combed", bool(state))

    def _wireframe_toggle(self, state):
        if self.updating:
            return
        if self.scene.set("wireframe", bool(state)) and self.lod != "lines":
            self.view.refine(fxaa=self.fxaa)
        self._update_text()
        self.pl.render()

    def _base_toggle(self, base):
        def callback(state):
            if self.updating:
                return
            params = self.scene.params
            if not state and params.base == base:  # a radio button stays on
                self._set_base_boxes(base)
                return
            if state:
                self._set_base_boxes(base)
                self.apply("base", base)  # the size (and thickness) this base had, or its preset's
        return callback

    def _set_base_boxes(self, base):
        self.updating = True
        try:
            for name in self.checkboxes:
                if name in BASES:
                    self.checkboxes[name].GetRepresentation().SetState(int(name == base))
        finally:
            self.updating = False

    # -- text, screenshots, level of detail

    def status(self) -> str:
        """The window's text: strands and triangles, the regrow's time, the screenshot's name.

        Returns
        -------
        str
        """
        groom = self.view.groom
        what = "regrown" if self.scene.regrowable else "modified"
        lines = [f"{groom.n_strands:,} strands, {_count(self.view.mesh)} (lod {self.lod})",
                 f"{what} in {self.regrow_seconds:.2f} s"
                 + (f" (full detail {self.detail_seconds:.2f} s)" if self.detail_seconds else "")
                 + (f", last frame {self.frame_seconds:.2f} s" if self.frame_seconds else ""),
                 f"press s to save {self.screenshot_path.name}"]
        if self.message:
            lines.append(self.message)
        return "\n".join(lines)

    def _update_text(self):
        with quiet(self.pl):
            self.pl.add_text(self.status(), position="lower_right", font_size=10, color="black",
                             name="status")

    def save_screenshot(self, path=None) -> Path:
        """Save the window (widgets included) as PNG, atomically, and its camera beside it.

        Parameters
        ----------
        path : str or Path, optional
            Default: :attr:`screenshot_path` (then the next free name).

        Returns
        -------
        Path
            The PNG written.
        """
        from ..io import check_output_path, save_png

        path = check_output_path(path if path is not None else self.screenshot_path,
                                 suffixes={".png"}, name="screenshot")
        image = np.asarray(self.pl.screenshot(return_img=True))[..., :3].copy()
        save_png(path, image, metadata=png_metadata(self.view.groom.describe(),
                                                    image.shape[1::-1], lod=self.lod,
                                                    wireframe=self.wireframe))
        from .camera import save_camera

        camera_file = save_camera(self.pl.camera, path.with_suffix(".json"))  # for --camera FILE
        self.message = f"saved {path} and {camera_file.name}"
        self.screenshot_path = next_free(self.screenshot_base)
        self._update_text()
        return path

    def _on_char(self, interactor, _event):
        # VTK's own 'w'/'s' keys switch every actor's representation: keep the toggle's.
        if interactor.GetKeySym() in ("w", "s") and self.lod != "lines":
            self.view.hair_actor.prop.style = "wireframe" if self.wireframe else "surface"

    def _on_render_start(self, *_):
        self._frame_start = time.perf_counter()

    def _on_render_end(self, *_):
        if self._frame_start is not None:
            self.frame_seconds = time.perf_counter() - self._frame_start
            self._frame_start = None


def _timer_callback(state):
    """A TimerEvent observer that is given the timer's id (VTK passes it as call data)."""
    from ..mesh._vtk import VTK_INT

    def callback(_interactor, _event, timer_id):
        state._on_timer(timer_id)

    callback.CallDataType = VTK_INT
    return callback


def _count(mesh) -> str:
    """``"1,234 triangles"`` (quads count twice, strips by their length) or line segments."""
    if mesh.GetNumberOfLines():
        return f"{mesh.n_points - mesh.GetNumberOfLines():,} line segments"
    strips = mesh.GetStrips()
    triangles = strips.GetNumberOfConnectivityIds() - 2 * strips.GetNumberOfCells()
    polys = mesh.GetPolys()
    triangles += polys.GetNumberOfConnectivityIds() - 2 * polys.GetNumberOfCells()
    return f"{triangles:,} triangles"


def interactive(groom, *, window_size=(1280, 900), lod: str = "auto", screenshot_path=None,
                look=None, camera=None):
    """The paper's Figure 17 window, built but not shown.

    Controls (the hair changes when a control is released):

    * for a grown groom (``HairParams``), the paper's sliders
      ``rest_angle_range``, ``parts``, ``length_range``,
      ``strands_per_cluster``, ``clusters`` (the first in
      ``plotter.slider_widgets``, in that order), and checkboxes (lower left)
      *combed* (off: messy) and the base as radio buttons *plane*, *sphere*,
      *torus*: they regrow it;
    * for every groom (a loaded one too), a slider (top right) for the main
      parameter of each modifier of the scene's stack: the groom's own, then
      clump, curl and cut (:class:`hairvtk.view.scene.Scene`), applied at once;
    * checkbox *wireframe* (off: smooth);
    * key ``s``: save the window as PNG (atomically) to the file named in the
      window's text (``screenshot_path``, default ``hairvtk-window.png`` in the
      current folder, numbered when it exists), and the camera beside it as
      ``.json`` (what ``--camera FILE.json`` and ``camera=`` read).

    Parameters
    ----------
    groom : hairvtk.Groom, HairParams, str or Path
        A groom, parameters to grow, or a hair file (read with :func:`hairvtk.load`).
    window_size : (int, int), default: (1280, 900)
    lod : {"full", "auto", "lines"}, default: "auto"
        The still level of detail; ``"auto"`` is rebuilt for the new camera when
        a rotation ends. While the camera moves (and a slider is dragged), and
        after a change until the still mesh is ready, the window draws
        the ``"moving"`` level of :func:`hairvtk.mesh.lod.level_of_detail` instead.
    screenshot_path : str or Path, optional
    look : hairvtk.view.look.Look, optional
        Colours and shading (:func:`hairvtk.view.look.make_look`; default: hair shading).
    camera : optional
        The first camera, as ``render``'s ``camera=`` (orbits are around the window's
        framing camera).

    Returns
    -------
    Window
        Its ``pl`` (the plotter: ``window.show()``, ``window.close()``), ``scene``
        (:class:`~hairvtk.view.scene.Scene`), ``view`` (the
        :class:`~hairvtk.view.scene_view.SceneView` drawing it), ``checkboxes``
        (name -> widget), ``save_screenshot()``.
    """
    from ..io import check_output_path
    from .camera import check_camera
    from .look import as_look

    look, camera = as_look(look), check_camera(camera)
    window_size = check_window_size(window_size)
    lod = check_choice(lod, "lod", LODS)
    check_display()
    screenshot_path = check_output_path(screenshot_path if screenshot_path is not None
                                        else Path.cwd() / "hairvtk-window.png",
                                        suffixes={".png"}, name="screenshot_path")
    scene = Scene(groom, lod=lod, look=look, camera=camera, window_size=window_size)
    return _window(scene, screenshot_path)


def _window(scene, screenshot_path):
    """The window of ``scene`` (see :func:`interactive`)."""
    right = RIGHT_PANEL if any(c.group == "modifier" and c.main for c in scene.controls()) else 0.0
    view = SceneView.open(scene, off_screen=False,
                          margins=(PANEL if scene.regrowable else 0.0, right))
    pl = view.plotter
    try:
        state = Window(view, screenshot_path)
        _add_controls(pl, state, scene)
        pl.add_key_event("s", state.save_screenshot)
        if pl.iren is not None:
            iren = pl.iren.interactor
            iren.AddObserver("CharEvent", state._on_char, -1.0)
            iren.AddObserver("TimerEvent", _timer_callback(state))
            for source in filter(None, [iren, iren.GetInteractorStyle()]):
                source.AddObserver("StartInteractionEvent", state._start_interaction)
                source.AddObserver("EndInteractionEvent", state._end_interaction, -1.0)
            for slider in state.slider_widgets:  # after the slider's own callback (the change)
                slider.AddObserver("StartInteractionEvent", state._start_interaction)
                slider.AddObserver("EndInteractionEvent", state._end_slider, -1.0)
        pl.render_window.AddObserver("StartEvent", state._on_render_start)
        pl.render_window.AddObserver("EndEvent", state._on_render_end)
        pl.renderer.SetUseFXAA(True)  # FXAA itself (pyvista may take this VTK for EGL and run SSAA)
        state._update_text()
    except BaseException:
        pl.close()
        raise
    return state


def _add_controls(pl, state, scene):
    controls = scene.controls()
    state.updating = True  # the sliders' callbacks fire once when made
    try:
        params = [c for c in controls if c.group == "params" and c.kind == "slider"]
        for row, control in enumerate(params):
            value = getattr(scene.params, control.name)
            y = 0.93 - 0.115 * row
            pl.add_slider_widget(state._slider(control.name, control.integer),
                                 [control.low, control.high], value=value, title=control.name,
                                 pointa=(0.02, y), pointb=(0.26, y), interaction_event="end",
                                 title_height=0.018, fmt="%.0f" if control.integer else "%.1f",
                                 color="black", style="modern")
        values = scene.values()
        modifiers = [c for c in controls if c.group == "modifier" and c.main][:MODIFIER_ROWS]
        for row, control in enumerate(modifiers):  # the stack's main parameters, top right
            y = 0.93 - 0.115 * row
            pl.add_slider_widget(state._modifier_slider(control.name, control.integer),
                                 [control.low, control.high], value=values[control.name],
                                 title=control.label, pointa=(1.0 - RIGHT_PANEL + 0.02, y),
                                 pointb=(0.98, y),
                                 interaction_event="end", title_height=0.018,
                                 fmt="%.0f" if control.integer else "%.2f",
                                 color="black", style="modern")
        size, gap, x = 24, 34, 12
        boxes = []
        if scene.regrowable:
            boxes.append(("combed", scene.params.style == "combed", state._style_toggle,
                          "combed (off: messy)"))
        boxes.append(("wireframe", scene.wireframe, state._wireframe_toggle,
                      "wireframe (off: smooth)"))
        if scene.regrowable:
            boxes += [(base, scene.params.base == base, state._base_toggle(base), f"base: {base}")
                      for base in BASES]
        for row, (name, value, callback, label) in enumerate(reversed(boxes)):
            y = 12 + gap * row
            widget = pl.add_checkbox_button_widget(callback, value=value, position=(x, y),
                                                   size=size, border_size=3,
                                                   color_on="#7b4a2a", color_off="#dddddd")
            state.checkboxes[name] = widget
            pl.add_text(label, position=(x + size + 10, y + 3), font_size=10, color="black",
                        name=f"label_{name}")
    finally:
        state.updating = False


def show(groom, *, screenshot=None, window_size=(1280, 900), lod: str = "auto", look=None,
         camera=None) -> int:
    """Open the interactive window (needs a display).

    Parameters
    ----------
    groom : hairvtk.Groom, HairParams, str or Path, Animation or Simulation
        As for :func:`interactive`; an :class:`~hairvtk.groom.dynamics.Animation`
        is played (play/pause, a time slider) and a
        :class:`~hairvtk.groom.dynamics.Simulation` run live (wind and gravity
        sliders) by :mod:`hairvtk.view.player`.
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
    from ..groom.dynamics import Animation, Simulation
    from ..io import check_output_path

    if screenshot is not None:
        screenshot = check_output_path(screenshot, suffixes={".png"}, name="screenshot")
    window_size = check_window_size(window_size)
    lod = check_choice(lod, "lod", LODS)
    check_display()
    if isinstance(groom, (Animation, Simulation)):  # hair that moves: play, pause, time, forces
        from .player import play_window

        return play_window(groom, screenshot=screenshot, window_size=window_size, lod=lod,
                           look=look, camera=camera)
    window = interactive(groom, window_size=window_size, lod=lod, look=look, camera=camera)
    try:
        if screenshot is not None:
            window.show(interactive=False, auto_close=False)
            window.save_screenshot(screenshot)
        else:
            named = isinstance(groom, (str, os.PathLike))
            window.show(title=f"hairvtk {groom}" if named else "hairvtk", auto_close=False)
    finally:
        window.close()
    return 0
