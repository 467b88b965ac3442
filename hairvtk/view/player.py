"""Hair that moves in the window.

An :class:`~hairvtk.groom.dynamics.Animation` played, or a simulation run live.

The window draws the scene (:class:`~hairvtk.view.scene.Scene` of the
animation or simulation: base, look, camera), through a
:class:`~hairvtk.view.scene_view.SceneView`, and, while the hair moves, every
strand's centreline (at most 8 of its spine samples, ends included, as the
window's moving mesh: on the curves the still picture draws, so nothing jumps
when play starts) as one polyline actor whose points are overwritten in place
each frame (one array copy and a ``Modified``, no new actors): 5,000 strands from 100 simulated
guides keep well over 10 frames a second in software rendering
(``scripts/bench_dynamics.py``). When paused, the current frame is drawn at
the scene's level of detail. Controls: *play* (a checkbox), for an animation
a *time* slider (drag to scrub), for a live simulation *wind x*, *wind z*
and *gravity* sliders (gravity as a multiple of the default), applied from
the next substep. Every control changes the scene through
:meth:`~hairvtk.view.scene.Scene.set` (``time``, ``wind_x``, ``wind_z``,
``gravity``), as the page of ``hairvtk serve --simulate`` does
(:mod:`hairvtk.view.web_player`).
"""

from __future__ import annotations

import time

import numpy as np

from .controls import GRAVITY_RANGE, WIND_RANGE

#: Name of the moving hair's actor.
PLAYER_ACTOR = "hair_playing"


def _along(groom):
    """Where the moving lines sample every strand's centreline.

    The samples of the ``"moving"`` level of detail (:func:`hairvtk.mesh.lod.moving_samples`),
    on the centrelines the still picture draws.
    """
    from ..groom.tubes import along_parameters
    from ..mesh.lod import moving_samples

    m = groom.samples_along
    return along_parameters(m)[moving_samples(m)]


def _moving_points(groom, along):
    """Every strand's centreline at ``along``, ``(n_strands * len(along), 3)``."""
    from ..groom.tubes import sample_centerlines

    return sample_centerlines(groom.strands, groom.control_points, along).reshape(-1, 3)


def _lines(groom, along):
    """Every strand's centreline at ``along`` as one polyline each, ``PolyData``."""
    import pyvista as pv

    n, k = groom.strands.n_curves, len(along)
    points = np.ascontiguousarray(_moving_points(groom, along), dtype=np.float32)
    cells = np.insert(np.arange(n * k), np.arange(n) * k, k)
    mesh = pv.PolyData(points, lines=cells.astype(np.int64))
    mesh.point_data["strand_id"] = np.repeat(np.arange(n, dtype=np.int32), k)
    mesh.point_data["s"] = np.tile(np.asarray(along, dtype=np.float32), n)
    return mesh


class Player:
    """The window's (or an off-screen plotter's) animation: frames, controls, the timer.

    Parameters
    ----------
    source : Animation or Simulation
        Frames to play (a time slider scrubs them), or a simulation to run live
        (wind and gravity sliders).
    window_size, look, camera, lod
        As for :func:`hairvtk.view.show`.
    off_screen : bool, default: False
    """

    def __init__(self, source, *, window_size=(1280, 900), look=None, camera=None, lod="auto",
                 off_screen=False):
        from ..groom.dynamics import Animation, Simulation
        from .actors import quiet
        from .groom_colors import groom_point_colors
        from .scene import Scene
        from .scene_view import SceneView

        if isinstance(source, Animation):
            self.animation, self.simulation = source, None
        elif isinstance(source, Simulation):
            self.animation, self.simulation = None, source
        else:
            raise TypeError(f"source must be an Animation or a Simulation, got "
                            f"{type(source).__name__}")
        self.fps = source.fps
        #: The scene (its groom is the frame shown) and the presenter drawing it.
        self.scene = Scene(source, lod=lod, look=look, camera=camera, window_size=window_size)
        self.view = SceneView.open(self.scene, off_screen=off_screen)
        self.pl = pl = self.view.plotter
        first = self.scene.groom
        self.playing = False
        self.frames_drawn = 0
        self.advance_seconds = []
        self.along = _along(first)
        self.mesh = _lines(first, self.along)
        colors = groom_point_colors(first, self.scene.look, np.asarray(self.mesh["strand_id"]),
                                    np.asarray(self.mesh["s"]))
        with quiet(pl):
            self.actor = pl.add_mesh(self.mesh, scalars=colors, rgb=True, name=PLAYER_ACTOR,
                                     line_width=1.0, ambient=0.4, diffuse=0.6, specular=0.0,
                                     reset_camera=False, show_scalar_bar=False)
        self.actor.SetVisibility(False)
        self._timer = None
        self.widgets = {}
        self._add_controls()

    @property
    def groom(self):  # numpydoc ignore=RT01
        """The frame shown (the scene's groom)."""
        return self.scene.groom

    @property
    def index(self) -> int:  # numpydoc ignore=RT01
        """The frame's number: the animation's, or the frames a simulation has run."""
        return self.scene.frame

    def set(self, name, value) -> bool:
        """Set the scene's control ``name`` and show the frame it makes.

        The controls of :meth:`hairvtk.view.scene.Scene.set`: ``time``, ``wind_x``,
        ``wind_z``, ``gravity``.

        Parameters
        ----------
        name : str
        value : float

        Returns
        -------
        bool
            Whether the scene changed.
        """
        changed = self.scene.set(name, value)
        if changed and name == "time":
            self.show_frame(self.scene.groom)
        return changed

    # -- frames

    def _points(self):
        return self.mesh.GetPoints()

    def show_frame(self, groom):
        """Draw ``groom`` (a frame) as the moving polylines.

        Parameters
        ----------
        groom : hairvtk.Groom
            A frame of the animation or simulation (the same strands as the first).
        """
        view = self.mesh.points  # a numpy view of the VTK points
        view[:] = _moving_points(groom, self.along)
        self._points().Modified()
        if self.view.hair_actor is not None:
            self.view.hair_actor.SetVisibility(False)
        self.actor.SetVisibility(True)
        self.frames_drawn += 1

    def step(self):
        """The next frame: the animation's next (looping), or the simulation advanced once."""
        start = time.perf_counter()
        if self.animation is not None:
            index = (self.index + 1) % self.animation.n_frames
            self.scene.set("time", float(self.animation.times[index]))
            self._set_time_slider()
        else:
            self.scene.set("time", self.scene.time + 1.0 / self.fps)
        self.advance_seconds.append(time.perf_counter() - start)
        self.show_frame(self.scene.groom)

    def seek(self, index):
        """Show frame ``index`` of the animation (the time slider).

        Parameters
        ----------
        index : int
            Frame number, clipped to ``[0, n_frames - 1]``; nothing happens when
            playing a live simulation.
        """
        if self.animation is None:
            return
        index = int(np.clip(index, 0, self.animation.n_frames - 1))
        self.scene.set("time", float(self.animation.times[index]))
        self.show_frame(self.scene.groom)
        if not self.playing:
            self.still()

    def still(self):
        """The current frame at the scene's level of detail (when paused)."""
        self.view.draw(self.view.camera)
        self.actor.SetVisibility(False)

    def play(self, on=True):
        """Start (or stop) playing; the window's timer steps it at the frame rate.

        Parameters
        ----------
        on : bool, default: True
            Play; ``False`` pauses and draws the current frame at the scene's level
            of detail.
        """
        self.playing = bool(on)
        if self.playing:
            if self.view.hair_actor is not None:
                self.view.hair_actor.SetVisibility(False)
            self.actor.SetVisibility(True)
            self.pl.renderer.SetUseFXAA(False)  # one-pixel lines: FXAA would take half a frame
            self._start_timer()
        else:
            self._stop_timer()
            self.still()
            if not self.pl.off_screen:
                self.pl.renderer.SetUseFXAA(True)
        box = self.widgets.get("play")
        if box is not None:
            box.GetRepresentation().SetState(int(self.playing))

    # -- the event loop

    def _start_timer(self):
        iren = self.pl.iren.interactor if self.pl.iren is not None else None
        if iren is None or self._timer is not None:
            return
        if not getattr(self, "_observing", False):
            iren.AddObserver("TimerEvent", self._on_timer)
            self._observing = True
        if iren.GetInitialized():
            self._timer = iren.CreateRepeatingTimer(max(1, int(1000 / self.fps)))

    def _stop_timer(self):
        if self._timer is not None and self.pl.iren is not None:
            self.pl.iren.interactor.DestroyTimer(self._timer)
        self._timer = None

    def _on_timer(self, *_):
        if not self.playing:
            return
        self.step()
        self.pl.render()

    # -- controls

    def _add_controls(self):
        pl = self.pl
        box = pl.add_checkbox_button_widget(lambda state: self.play(bool(state)), value=False,
                                            position=(12, 12), size=24, border_size=3,
                                            color_on="#7b4a2a", color_off="#dddddd")
        self.widgets["play"] = box
        pl.add_text("play", position=(46, 15), font_size=10, color="black", name="label_play")
        self._updating = False
        if self.animation is not None:
            seconds = float(self.animation.times[-1])
            self.widgets["time"] = pl.add_slider_widget(
                self._time_callback, [0.0, max(seconds, 1e-6)], value=0.0, title="time (s)",
                pointa=(0.30, 0.06), pointb=(0.95, 0.06), interaction_event="always",
                title_height=0.018, fmt="%.2f", color="black", style="modern")
            return
        sim = self.simulation
        rows = (("wind x", WIND_RANGE, float(sim.wind_vector[0]), self._control("wind_x")),
                ("wind z", WIND_RANGE, float(sim.wind_vector[2]), self._control("wind_z")),
                ("gravity", GRAVITY_RANGE, 1.0, self._control("gravity")))
        for row, (title, span, value, callback) in enumerate(rows):
            y = 0.93 - 0.115 * row
            self.widgets[title] = pl.add_slider_widget(
                callback, list(span), value=value, title=title, pointa=(0.76, y),
                pointb=(0.98, y), interaction_event="end", title_height=0.018, fmt="%.0f"
                if title != "gravity" else "%.2f", color="black", style="modern")

    def _time_callback(self, value):
        if self._updating or self.animation is None:
            return
        self.seek(int(round(float(value) * self.animation.fps)))

    def _set_time_slider(self):
        widget = self.widgets.get("time")
        if widget is None:
            return
        self._updating = True
        try:
            widget.GetRepresentation().SetValue(self.index / self.animation.fps)
        finally:
            self._updating = False

    def _control(self, name):
        """A slider's callback setting the scene's control ``name``."""
        def callback(value):
            self.set(name, float(value))
        return callback

    def close(self):
        """Stop playing and close the plotter."""
        self._stop_timer()
        self.pl.close()


def player(source, **options) -> Player:
    """A :class:`Player` (its plotter is ``.pl``), built but not shown.

    Parameters
    ----------
    source : hairvtk.groom.dynamics.Animation or hairvtk.groom.dynamics.Simulation
        As for :class:`Player`.
    **options
        ``window_size``, ``look``, ``camera``, ``lod``, ``off_screen``: as for :class:`Player`.

    Returns
    -------
    Player
    """
    return Player(source, **options)


def play_window(source, *, seconds=None, screenshot=None, **options) -> int:
    """Open the window on an Animation or a live Simulation, playing (needs a display).

    ``seconds`` closes it after that long (the benchmarks); ``screenshot`` saves
    the window after a second of playing and closes it.

    Parameters
    ----------
    source : Animation or Simulation
        As for :class:`Player`.
    seconds : float, optional
        Play for that many seconds, then close the window (default: until it is closed).
    screenshot : str or Path, optional
        Play for a second (or ``seconds``), write the window as PNG there and close it.
    **options
        ``window_size``, ``look``, ``camera``, ``lod``: as for :class:`Player`.

    Returns
    -------
    int
        0 when the window was closed (or the screenshot written).
    """
    from .options import check_display

    check_display()
    p = Player(source, **options)
    pl = p.pl
    try:
        pl.show(interactive_update=True, auto_close=False)
        p.play(True)
        if seconds is not None or screenshot is not None:
            end = time.perf_counter() + (1.0 if seconds is None else float(seconds))
            while time.perf_counter() < end:
                pl.iren.process_events()
                p.step()
                pl.render()
            if screenshot is not None:
                from ..io import save_png

                save_png(screenshot, np.asarray(pl.screenshot(return_img=True))[..., :3].copy())
            return 0
        pl.iren.interactor.Start()
    finally:
        p.close()
    return 0
