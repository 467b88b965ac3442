"""``hairvtk serve``: the interactive window's controls in a web page, rendered on the server.

A trame application (``pip install hairvtk[web]``: trame, trame-vtk,
trame-vuetify). The scene is drawn off-screen by a
:class:`~hairvtk.view.scene_view.SceneView`, made through Mesa's EGL
(:func:`hairvtk.view.options.render_window_env`), so it needs no display and
no GPU; trame-vtk's remote view streams its frames to the page as images.
A drag on the view goes back to the render window's interactor through
``orbit.js`` (next to this module), as fast as the server draws: vtk.js's own
remote style sends at most 30 mouse moves a second and the page cannot change
that. While the camera moves the page gets the centrelines (the ``"moving"``
level of :func:`hairvtk.mesh.lod.level_of_detail`) at
:data:`~hairvtk.view.web_pictures.MOVING_RATIO` of the view's size, and the full level of
detail, full size, when the mouse is released. The view and its picture stream are
:mod:`hairvtk.view.web_pictures`: each picture drawn, made a JPEG and sent in one step
(trame-vtk's own delivery sent the picture drawn before).

The page draws a :class:`hairvtk.view.scene.Scene`, as the window does, and
offers its controls (:meth:`~hairvtk.view.scene.Scene.controls`): for grown
hair the paper's five sliders, messy or combed and the base (plane, sphere,
torus); for every groom, a loaded one too, a slider for every number of the
scene's modifier stack (the groom's own, then clump, curl and cut),
wireframe, and the hair colour. The hair changes when a slider is released.
:class:`HairApp` is the page's layout and its bindings: no logic of the
scene is written here.

A client can send anything. Every value goes through :meth:`HairApp.apply`,
which types it with the command line's own reader, :mod:`hairvtk.values`
(:func:`~hairvtk.values.control_value`), and sets it through
:meth:`~hairvtk.view.scene.Scene.set`, the door every front end uses; a bad
one is answered with one line shown in the page (in the command line's
words), leaving the hair as it was. Controls other than the scene's do not
exist, the base is one of the built-in shapes, and no value names a file (the
server never reads or writes a file a client names). The server binds to
127.0.0.1 unless told otherwise, and only a client holding the token printed
in the page's URL, from the page's own origin, may use it
(:mod:`hairvtk.view.web_access`). The command ``hairvtk
serve`` is :mod:`hairvtk.cli.serve`.
"""

from __future__ import annotations

import signal
import sys

import numpy as np

from ..groom.params import HairParams
from ..values import TextError, option_message
from .actors import quiet
from .web_pictures import remote_view

#: What a missing trame says.
MISSING = "hairvtk serve needs trame: pip install hairvtk[web]"
DEFAULT_HOST = "127.0.0.1"
DEFAULT_PORT = 8080
#: Size of the rendered view in the page, in pixels (fixed, so the picture is framed for it).
VIEW_SIZE = (800, 600)
#: trame's own command-line options for both pages: no permessage-deflate on the websocket.
#: Nearly every byte sent is a JPEG already, and deflating each picture cost the server
#: 2-3 ms of CPU and the browser as much again (``scripts/bench_web.py``).
TRAME_OPTIONS = ["--no-ws-compress"]
#: A page expression showing a number to three significant digits (``.format(expression)``).
_PRECISION = "Number(Number({}).toPrecision(3))"
#: Longest colour text accepted from a client.
MAX_TEXT = 64
#: Hosts that mean "every address".
EVERY_ADDRESS = ("0.0.0.0", "::", "")


class ListenError(RuntimeError):
    """The server cannot listen where it was told to."""


class RejectedValue(ValueError):
    """A value a client sent that the command line would refuse (the message is shown)."""


def require_trame():
    """Raise ``RuntimeError`` (:data:`MISSING`) without trame, trame-vtk and trame-vuetify."""
    try:
        import trame  # noqa: F401
        import trame_vtk  # noqa: F401
        import trame_vuetify  # noqa: F401
    except ImportError:
        raise RuntimeError(MISSING) from None


def modifier_controls(source) -> list:
    """``(name, label, low, high, integer)`` for each number of the scene's modifier stack.

    Only parameters holding plain numbers (not texture maps) get a slider; the name is
    ``modifier_<index>_<parameter>``.

    Parameters
    ----------
    source : hairvtk.view.scene.Scene, hairvtk.HairParams or hairvtk.Groom
        A scene, or what makes one.

    Returns
    -------
    list of tuple
        ``(str, str, float, float, bool)`` per slider, in the stack's order.
    """
    from .scene import Scene

    scene = source if isinstance(source, Scene) else Scene(source)
    return [(c.name, c.label, c.low, c.high, c.integer) for c in scene.modifier_controls()]


class HairApp:
    """The web page's scene, the presenter drawing it, and the page's bindings to them.

    A client's values are typed by :func:`hairvtk.values.control_value` (as the
    command line reads its options) and go to the scene through
    :meth:`~hairvtk.view.scene.Scene.set`, as the window's sliders do; what is
    drawn is the :class:`~hairvtk.view.scene_view.SceneView`'s (:attr:`view`).

    Parameters
    ----------
    params : HairParams, optional
        The groom to grow and regrow.
    groom : hairvtk.Groom, str or Path, optional
        A loaded groom (``hairvtk.load``) or a hair file: shown, modified, not regrown.
    lod : {"full", "auto", "lines"}, default: "auto"
    window_size : (int, int), default: :data:`VIEW_SIZE`
    look, camera : optional
        As for :func:`hairvtk.view.render`.
    """

    def __init__(self, params=None, groom=None, *, lod: str = "auto", window_size=VIEW_SIZE,
                 look=None, camera=None):
        from .scene import Scene
        from .scene_view import SceneView

        if (params is None) == (groom is None):
            raise TypeError("HairApp takes params (a HairParams) or groom (a loaded Groom)")
        if params is not None and not isinstance(params, HairParams):
            raise TypeError(f"params must be a HairParams, got {type(params).__name__}")
        if params is not None:
            _check_memory(params)
        self.scene = Scene(params if params is not None else groom, lod=lod, look=look,
                           camera=camera, window_size=window_size)
        self.lod = self.scene.lod
        self.window_size = self.scene.window_size
        self.message = ""
        self.refine_pending = False
        # anti-aliased as the window is, by FXAA: SSAA made every frame of a drag 5x the
        # pixels (``docs/benchmarks.md``)
        self.view = SceneView.open(self.scene, off_screen=True, anti_aliasing=False)
        self.pl = self.view.plotter
        self.pl.renderer.SetUseFXAA(True)
        interactor = self.pl.iren.interactor
        # trame-vtk sends a picture after a mouse call that moved the render window's modified
        # time: the mouse's camera moves mark it so (InteractionEvent), and the interactor
        # renders nothing itself (each step of a drag was drawn twice, once unseen)
        interactor.SetEnableRender(False)
        style = interactor.GetInteractorStyle()
        style.AddObserver("StartInteractionEvent", self._start_interaction)
        style.AddObserver("InteractionEvent", self._interaction)
        style.AddObserver("EndInteractionEvent", self._end_interaction)

    @property
    def groom(self):  # numpydoc ignore=RT01
        """The scene's groom (:attr:`hairvtk.view.scene.Scene.groom`)."""
        return self.scene.groom

    @property
    def params(self):  # numpydoc ignore=RT01
        """The scene's parameters (:attr:`hairvtk.view.scene.Scene.params`)."""
        return self.scene.params

    @property
    def modifiers(self) -> list:  # numpydoc ignore=RT01
        """Modifier controls: ``(name, label, low, high, integer)`` (:func:`modifier_controls`)."""
        return modifier_controls(self.scene)

    # -- a client's values

    def apply(self, name, value, *, moving_first: bool = False) -> bool:
        """Set control ``name`` to a client's ``value``; ``False`` (and :attr:`message`) if refused.

        Never raises for a client's input: every refusal is one line in
        :attr:`message`, and the hair stays as it was. The new hair is drawn at
        the still level of detail; with ``moving_first`` (the page), as the
        window does, first as its centrelines (the moving mesh), and at the
        still level of detail by :meth:`finish`.

        Parameters
        ----------
        name : str
            A control of the scene (:meth:`hairvtk.view.scene.Scene.controls`).
        value : object
            As the browser sent it: typed by :func:`hairvtk.values.control_value`.
        moving_first : bool, default: False
            Draw the centrelines first, the still level of detail at :meth:`finish`.

        Returns
        -------
        bool
            Whether the hair or the picture changed.
        """
        try:
            changed = self._set(name, value)
        except (ValueError, TypeError) as error:
            self.message = " ".join(str(error).split())
            return False
        except MemoryError:
            self.message = "not regrown: out of memory"
            return False
        self.message = ""
        if changed and moving_first:
            with quiet(self.pl):
                self.view.show_moving()
            self.refine_pending = True
        elif changed:
            self._redraw()
        return changed

    def finish(self) -> bool:
        """Draw the still level of detail after :meth:`apply` drew centrelines; ``True`` if so.

        Returns
        -------
        bool
            ``False`` when nothing was pending.
        """
        if not self.refine_pending:
            return False
        self.refine_pending = False
        self._redraw()
        return True

    def _set(self, name, value) -> bool:
        """``scene.set(name, value)``, the value typed and refused in the command line's words."""
        from ..groom.memory import MemoryLimitError
        from ..groom.params import ParamError
        from ..values import control_value, option_name
        from .look import PALETTES

        scene = self.scene
        control = scene.control(name) if isinstance(name, str) and len(name) <= MAX_TEXT else None
        if control is None:  # the scene says why (no such control, or not for this groom)
            return scene.set(name, value)
        option = (option_name(name) if control.group == "params" and control.kind != "toggle"
                  else f"--{name}" if control.kind == "color" else name)
        value = control_value(value, control.kind, option, integer=control.integer,
                              choices=tuple(PALETTES) if control.kind == "color"
                              else control.choices)
        try:
            return scene.set(name, value)
        except MemoryLimitError:  # in the command line's words (--clusters ... too large)
            _check_memory(self.params.replace(**{name: value}))
            raise
        except ParamError as error:
            what = "not regrown: " if control.group == "params" else "not changed: "
            raise RejectedValue(what + option_message(str(error))) from None
        except (ValueError, TypeError) as error:
            raise RejectedValue(option_message(str(error))) from None

    # -- drawing

    def _redraw(self):
        """Draw the still level of detail now (the page has no event loop of its own to wait)."""
        with quiet(self.pl):
            self.view.refine()
        self.pl.renderer.SetUseFXAA(True)

    def _start_interaction(self, *_):
        with quiet(self.pl):
            self.view.show_moving()

    def _interaction(self, *_):
        self.pl.render_window.Modified()

    def _end_interaction(self, *_):
        self._redraw()
        self.pl.render_window.Modified()

    def values(self) -> dict:
        """The controls' current values (what the page shows).

        Returns
        -------
        dict
            :meth:`hairvtk.view.scene.Scene.values`, with ``color`` as text, ``error``
            (:attr:`message`) and ``status`` (:meth:`status`).
        """
        values = self.scene.values()
        values.update({"color": values["color"] or "", "error": self.message,
                       "status": self.status()})
        return values

    def status(self) -> str:
        """Strands and what is drawn: ``"(centrelines, lod auto next)"`` until :meth:`finish`.

        Returns
        -------
        str
            Such as ``"5,000 strands (lod auto)"``.
        """
        groom = self.groom
        if self.refine_pending:
            return f"{groom.n_strands:,} strands (centrelines, lod {self.lod} next)"
        return f"{groom.n_strands:,} strands (lod {self.lod})"

    def image(self) -> np.ndarray:
        """The current picture, ``(height, width, 3)`` uint8 (for tests and thumbnails).

        Returns
        -------
        (height, width, 3) uint8 ndarray
            Drawn now.
        """
        self.pl.render()  # the screenshot alone would give the last frame drawn
        return np.asarray(self.pl.screenshot(return_img=True))[..., :3].copy()

    def close(self):
        """Close the scene view and its plotter."""
        self.view.close()


def _check_memory(params):
    from ..values import check_memory

    try:
        check_memory(params)
    except TextError as error:
        raise RejectedValue(f"not regrown: {error}") from None


# ------------------------------------------------------------------ the page


def build_page(app: HairApp, server):
    """The trame page: controls in a drawer, the server-rendered view beside them.

    Parameters
    ----------
    app : HairApp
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
        # a change's centrelines as the camera's moving pictures are (smaller, sooner)
        pictures.moving(app.refine_pending)
        pictures.send()  # before the state: the browser shows it before redrawing the drawer
        state.update(app.values())

    # on the event loop, outside a client's call: flush the state by hand
    def refine():  # numpydoc ignore=GL08
        if app.finish():
            with state:
                push()

    def on_apply(name, value):  # numpydoc ignore=GL08
        app.apply(name, value, moving_first=True)
        push()
        if app.refine_pending:  # it holds the event loop: after the centrelines' picture
            pictures.after_sent(refine)

    ctrl.hair_apply = on_apply
    controls = {c.name: c for c in app.scene.controls()}
    sliders = [c for c in controls.values() if c.group == "params" and c.kind == "slider"]
    with SinglePageWithDrawerLayout(server, full_height=True) as layout:
        layout.title.set_text("hairvtk")
        layout.toolbar.density = "compact"
        with layout.drawer as drawer:
            drawer.width = 320
            with v3.VContainer(classes="pa-3"):
                v3.VAlert(v_show="error", text=("error",), type="error", density="compact",
                          classes="mb-2", id="hair-error")
                for slider in sliders:  # the paper's, for grown hair
                    name = slider.name
                    v3.VSlider(v_model=(name,), label=(f"'{name.replace('_', ' ')} ' + {name}",),
                               min=slider.low, max=slider.high,
                               step=1 if slider.integer else 0.5,
                               thumb_label=True, hide_details=True, density="compact",
                               id=f"slider-{name}", classes="mb-1",
                               end=(ctrl.hair_apply, f"['{name}', $event]"))
                for control, label, low, high, integer in app.modifiers:
                    # (three significant digits, the thumb's too: a groom's own value may be
                    # any float, and a step of a hundredth of the range lands on 0.8005)
                    with v3.VSlider(v_model=(control,),
                                    label=(f"'{label} ' + {_PRECISION.format(control)}",),
                                    min=low, max=high,
                                    step=1 if integer else (high - low) / 100.0, thumb_label=True,
                                    hide_details=True, density="compact", id=f"slider-{control}",
                                    end=(ctrl.hair_apply, f"['{control}', $event]")):
                        with v3.Template(v_slot_thumb_label="{ modelValue }"):
                            html.Span(f"{{{{ {_PRECISION.format('modelValue')} }}}}")
                if "base" in controls:
                    v3.VSwitch(v_model=("combed",), label="combed (off: messy)", hide_details=True,
                               density="compact", id="switch-combed",
                               update_modelValue=(ctrl.hair_apply, "['combed', $event]"))
                    with v3.VRadioGroup(v_model=("base",), inline=True, hide_details=True,
                                        label="base", id="radio-base",
                                        update_modelValue=(ctrl.hair_apply, "['base', $event]")):
                        for base in controls["base"].choices:
                            v3.VRadio(label=base, value=base, id=f"radio-{base}")
                v3.VSwitch(v_model=("wireframe",), label="wireframe (off: smooth)",
                           hide_details=True, density="compact", id="switch-wireframe",
                           update_modelValue=(ctrl.hair_apply, "['wireframe', $event]"))
                v3.VTextField(v_model=("color",),
                              label="hair colour (name, #rgb, #rrggbb or R,G,B)",
                              density="compact", hide_details=True, id="text-color",
                              change=(ctrl.hair_apply, "['color', $event.target.value]"))
                html.Div("{{ status }}", classes="text-caption mt-2", id="hair-status")
        with layout.content:
            pictures = remote_view(server, app.pl.render_window, app.window_size)
    return layout


def serve(params=None, groom=None, *, host: str = DEFAULT_HOST, port: int = DEFAULT_PORT,
          token: bool = True, lod: str = "auto", window_size=VIEW_SIZE, out=None, look=None,
          camera=None) -> int:
    """Serve the web view until Ctrl-C or SIGTERM; returns 0.

    Parameters
    ----------
    params : HairParams, optional
    groom : hairvtk.Groom, str or Path, optional
        A loaded groom (or a hair file) instead of ``params``: shown and modified, not regrown.
    host : str, default: "127.0.0.1"
        ``"0.0.0.0"`` listens on every address (with a warning on stderr).
    port : int, default: 8080
    token : bool, default: True
        Ask for a random token, printed in the URL (:func:`run`); ``False``
        (``--no-token``) only with a loopback ``host``.
    lod : {"full", "auto", "lines"}, default: "auto"
    window_size : (int, int), default: :data:`VIEW_SIZE`
    out : file, default: sys.stdout
        Where the URL is printed.
    look, camera : optional
        As for :func:`hairvtk.view.render`.

    Returns
    -------
    int
        0 once the server has stopped.

    Raises
    ------
    RuntimeError
        Without trame (:data:`MISSING`).
    ValueError
        For a bad ``host`` or ``port``, or no token off a loopback address.
    ListenError
        When the port is taken, or the address is not this machine's.
    """
    require_trame()
    host, port = check_address(host, port, token=token)
    out = sys.stdout if out is None else out
    warning = address_warning(host)
    if warning:
        print(f"hairvtk: warning: {warning}", file=sys.stderr)
    from trame.app import get_server

    app = HairApp(params, groom, lod=lod, window_size=window_size, look=look, camera=camera)
    server = get_server(f"hairvtk-{id(app)}", client_type="vue3")
    build_page(app, server)
    return run(server, host, port, out=out, close=app.close, token=token)


def run(server, host: str, port: int, *, out, close, token: bool = True) -> int:
    """Run a page's trame ``server`` until Ctrl-C or SIGTERM, then ``close()``; returns 0.

    Prints the URL to ``out`` once listening, with this run's random token
    (``http://127.0.0.1:8080/?token=...``). Every request, the page's and the
    websocket's, goes through :func:`hairvtk.view.web_access.guard`, put on
    wslink's aiohttp application before it starts: a foreign ``Origin``, and a
    missing or wrong token, are refused with 403 (the first visit keeps the
    token in a cookie). The websocket is not compressed (:data:`TRAME_OPTIONS`).
    Both pages, the groom's and the moving hair's, are served through this.

    Parameters
    ----------
    server : trame_server.Server
        With its page built.
    host : str
    port : int
    out : file
        Where the URL (and ``stopped``) is printed.
    close : callable
        Called with no arguments once the server stops (the page's plotter closed).
    token : bool, default: True
        ``False`` (``--no-token``) asks for no token: on a loopback ``host`` only
        (``ValueError`` otherwise); the Origin and Host checks stay.

    Returns
    -------
    int
        0.

    Raises
    ------
    ListenError
        When the port is taken, or the address is not this machine's.
    """
    from .web_access import check_token, guard, make_token

    check_token(host, token)
    secret = make_token() if token else None
    shown = f"[{host}]" if ":" in host else (host or "0.0.0.0")
    url = f"http://{shown}:{port}/" + (f"?token={secret}" if secret else "")

    # wslink's server, its aiohttp application not started yet
    def bind(web_server):  # numpydoc ignore=GL08
        web_server.app.middlewares.insert(0, guard(token=secret, host=host, port=port))

    def ready(**_):  # numpydoc ignore=GL08
        print(f"hairvtk serve: {url} (Ctrl-C to stop)", file=out, flush=True)

    def stop(*_):  # numpydoc ignore=GL08
        raise KeyboardInterrupt

    server.controller.on_server_bind.add(bind)
    server.controller.on_server_ready.add(ready)
    previous = signal.signal(signal.SIGTERM, stop)
    argv, sys.argv = sys.argv, sys.argv[:1] + TRAME_OPTIONS  # trame reads its options there
    try:
        server.start(host=host, port=port, open_browser=False, show_connection_info=False,
                     timeout=0, disable_logging=True)
    except KeyboardInterrupt:
        pass
    except OSError as error:  # the port is taken, or the address is not this machine's
        raise ListenError(f"--port {port}: cannot listen on {host}: "
                          f"{str(error).split(': ')[-1]}") from None
    finally:
        sys.argv = argv
        signal.signal(signal.SIGTERM, previous)
        close()
    print("hairvtk serve: stopped", file=out, flush=True)
    return 0


def address_warning(host: str) -> str | None:
    """What ``serve`` warns about listening on ``host`` (None for one address).

    Parameters
    ----------
    host : str

    Returns
    -------
    str or None
        The warning for a host of :data:`EVERY_ADDRESS`.

    Examples
    --------
    >>> address_warning("127.0.0.1") is None
    True
    >>> address_warning("0.0.0.0").split(": ")[0]
    '--host 0.0.0.0 listens on every address'
    """
    if host not in EVERY_ADDRESS:
        return None
    return (f"--host {host or repr(host)} listens on every address: anyone who can reach this "
            f"machine and has the URL's token can use the server (plain http: the token "
            f"crosses the network unencrypted)")


def check_address(host, port, *, token: bool = True) -> tuple[str, int]:
    """``host`` and ``port`` checked: a host name or address, a port in 1-65535.

    Without a ``token`` (``--no-token``), a loopback host
    (:func:`~hairvtk.view.web_access.check_token`).

    Parameters
    ----------
    host : str
    port : int
    token : bool, default: True

    Returns
    -------
    (str, int)
        ``host`` and ``port``.

    Raises
    ------
    ValueError
        Naming ``--host`` or ``--port`` and the value.
    """
    from .web_access import check_token

    if not isinstance(host, str) or len(host) > 255 or any(c.isspace() for c in host):
        raise ValueError(f"--host must be a host name or address, got {host!r}")
    if isinstance(port, bool) or not isinstance(port, (int, np.integer)) or not 1 <= port <= 65535:
        raise ValueError(f"--port must be an integer between 1 and 65535, got {port!r}")
    check_token(host, token)
    return host, int(port)
