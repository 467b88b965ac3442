"""Hair that moves in the web page: an Animation played, or a simulation run live (trame).

The page of ``hairvtk serve --simulate`` (and :func:`serve_animation` for any
:class:`~hairvtk.groom.dynamics.Animation`): the same :class:`~hairvtk.view.player.Player`
as the window, off-screen, streamed by trame-vtk's remote view; *play* (a
switch), for an animation a *time* slider, for a live simulation *wind x*,
*wind z* and *gravity* sliders. While playing, a task on the server's event
loop steps the player at the frame rate (as the window's timer does) and
pushes each frame. Every value a client sends goes through
:meth:`AnimationApp.apply` to the player's scene, through
:meth:`~hairvtk.view.scene.Scene.set` (its one number check): a bad one gets one
line in the page and changes nothing.
"""

from __future__ import annotations

import asyncio
import sys

from .web import (
    DEFAULT_HOST,
    DEFAULT_PORT,
    VIEW_SIZE,
    RejectedValue,
    check_address,
    require_trame,
    run,
)
from .web_pictures import remote_view


class AnimationApp:
    """The page's state: an off-screen :class:`~hairvtk.view.player.Player` and the checks.

    Parameters
    ----------
    source : hairvtk.groom.dynamics.Animation or hairvtk.groom.dynamics.Simulation
        Frames to play (a time slider), or a simulation to run live (wind and gravity).
    lod : {"full", "auto", "lines"}, default: "auto"
        The level of detail of a paused frame.
    window_size : (int, int), default: :data:`~hairvtk.view.web.VIEW_SIZE`
    look, camera : optional
        As for :func:`hairvtk.view.render`.
    """

    def __init__(self, source, *, lod="auto", window_size=VIEW_SIZE, look=None, camera=None):
        from .player import Player

        self.player = Player(source, window_size=window_size, look=look, camera=camera, lod=lod,
                             off_screen=True)
        self.pl = self.player.pl
        self.window_size = self.player.scene.window_size
        self.message = ""

    @property
    def live(self) -> bool:  # numpydoc ignore=RT01
        """Whether the hair is a live simulation, not an animation."""
        return self.player.simulation is not None

    def controls(self) -> dict:
        """``{name: (low, high)}`` of the sliders the page offers.

        The scene's sliders of hair that moves (an animation's ``time``; a live simulation's
        ``wind_x``, ``wind_z``, ``gravity``).

        Returns
        -------
        dict
            Control name -> ``(low, high)``, floats.
        """
        return {c.name: (c.low, c.high) for c in self.player.scene.motion_controls()
                if c.kind == "slider"}

    def apply(self, name, value) -> bool:
        """Set ``name`` (``playing``, a slider) from a client's value.

        A bad one is refused in one line (:attr:`message`) and changes nothing.

        Parameters
        ----------
        name : str
            ``"playing"`` or a name of :meth:`controls`.
        value : bool or float
            A bool for ``playing``, a number in the slider's range otherwise.

        Returns
        -------
        bool
            ``False`` if refused.
        """
        try:
            self._apply(name, value)
        except RejectedValue as error:
            self.message = str(error)
            return False
        self.message = ""
        return True

    def _apply(self, name, value):
        if name == "playing":
            if not isinstance(value, bool):
                raise RejectedValue(f"playing must be true or false, got {value!r}")
            self.player.play(value)
            return
        if not isinstance(name, str) or name not in self.controls():
            raise RejectedValue(f"there is no control {name!r}")
        try:
            self.player.set(name, value)
        except (ValueError, TypeError) as error:
            raise RejectedValue(" ".join(str(error).split())) from None
        if name == "time" and not self.player.playing:
            self.player.still()

    def values(self) -> dict:
        """The page's state: ``playing``, ``error``, ``status`` and the sliders' values.

        Returns
        -------
        dict
            Name -> value, the sliders' as the scene holds them.
        """
        player = self.player
        shown = player.scene.values()
        values = {"playing": player.playing, "error": self.message,
                  "status": f"{player.groom.n_strands:,} strands, frame {player.index}"}
        values.update({name: shown[name] for name in self.controls()})
        return values

    def close(self):
        """Close the player and its plotter."""
        self.player.close()


def build_animation_page(app: AnimationApp, server):
    """The trame page: play, the sliders, the server-rendered view.

    Parameters
    ----------
    app : AnimationApp
    server : trame_server.Server
        A trame server (``client_type="vue3"``) whose state and controller the page binds.

    Returns
    -------
    trame.ui.vuetify3.SinglePageWithDrawerLayout
        The page's layout.
    """
    from trame.ui.vuetify3 import SinglePageWithDrawerLayout
    from trame.widgets import html
    from trame.widgets import vuetify3 as v3

    state, ctrl = server.state, server.controller
    state.update(app.values())

    def push():  # numpydoc ignore=GL08
        pictures.send()
        state.update(app.values())

    # steps the player while it plays, as the window's timer does
    async def playing():  # numpydoc ignore=GL08
        while app.player.playing:
            app.player.step()
            with state:
                push()
            await asyncio.sleep(1.0 / app.player.fps)

    def on_apply(name, value):  # numpydoc ignore=GL08
        was = app.player.playing
        app.apply(name, value)
        push()
        if app.player.playing and not was:
            asyncio.ensure_future(playing())

    ctrl.hair_apply = on_apply
    with SinglePageWithDrawerLayout(server, full_height=True) as layout:
        layout.title.set_text("hairvtk: hair that moves")
        with layout.drawer as drawer:
            drawer.width = 320
            with v3.VContainer(classes="pa-3"):
                v3.VAlert(v_show="error", text=("error",), type="error", density="compact",
                          id="hair-error")
                v3.VSwitch(v_model=("playing",), label="play", hide_details=True, id="switch-play",
                           update_modelValue=(ctrl.hair_apply, "['playing', $event]"))
                for name, (low, high) in app.controls().items():
                    v3.VSlider(v_model=(name,), label=name.replace("_", " "), min=low, max=high,
                               step=(high - low) / 100.0, thumb_label=True, hide_details=True,
                               density="compact", id=f"slider-{name}",
                               end=(ctrl.hair_apply, f"['{name}', $event]"))
                html.Div("{{ status }}", classes="text-caption mt-2", id="hair-status")
        with layout.content:
            pictures = remote_view(server, app.pl.render_window, app.window_size)
    return layout


def serve_animation(source, *, host: str = DEFAULT_HOST, port: int = DEFAULT_PORT,
                    token: bool = True, lod="auto", window_size=VIEW_SIZE, out=None, look=None,
                    camera=None) -> int:
    """Serve an Animation (or a live Simulation) as a page until Ctrl-C or SIGTERM; returns 0.

    Parameters
    ----------
    source : hairvtk.groom.dynamics.Animation or hairvtk.groom.dynamics.Simulation
    host : str, default: "127.0.0.1"
    port : int, default: 8080
    token : bool, default: True
        ``host``, ``port`` and ``token`` as for :func:`hairvtk.view.web.serve` (the URL
        printed holds the page's token).
    lod : {"full", "auto", "lines"}, default: "auto"
    window_size : (int, int), default: :data:`~hairvtk.view.web.VIEW_SIZE`
    out : file, optional
        Where the URL is printed (default: ``sys.stdout``).
    look, camera : optional
        As for :func:`hairvtk.view.render`.

    Returns
    -------
    int
        0 once the server has stopped.

    Raises
    ------
    RuntimeError
        Without trame (:func:`~hairvtk.view.web.require_trame`'s one line).
    ValueError
        For a bad ``host`` or ``port``, or no token off a loopback address.
    """
    require_trame()
    from trame.app import get_server

    host, port = check_address(host, port, token=token)
    out = sys.stdout if out is None else out
    app = AnimationApp(source, lod=lod, window_size=window_size, look=look, camera=camera)
    server = get_server(f"hairvtk-motion-{id(app)}", client_type="vue3")
    build_animation_page(app, server)
    return run(server, host, port, out=out, close=app.close, token=token)
