"""``hairvtk serve``: the interactive window's controls in a web page, rendered on the server.

A trame application (``pip install hairvtk[web]``: trame, trame-vtk,
trame-vuetify). The scene is the off-screen plotter of
:func:`hairvtk.view.figure.plotter`, made through Mesa's EGL
(:func:`hairvtk.view.options.render_window_env`), so it needs no display and
no GPU; trame-vtk's remote view streams its frames to the page as images and
sends the mouse back to the render window's interactor. While the camera
moves the page gets the centrelines (:func:`hairvtk.view.window.moving_mesh`),
and the full level of detail when the mouse is released.

The page's controls are the window's: the paper's five sliders, messy or
combed, the base (plane, sphere, torus), wireframe, a slider for every number
of the modifiers the groom started with, and the hair colour. The hair
regrows when a slider is released.

A client can send anything. Every value goes through :meth:`HairApp.apply`,
which reads it with the command line's own reader, :mod:`hairvtk.values`
(:func:`~hairvtk.values.param_changes`, :func:`~hairvtk.values.parse_color`,
``HairParams`` and :func:`~hairvtk.values.check_memory`), and
answers a bad one with one line shown in the page, leaving the hair as it
was; controls other than these do not exist, the base is one of the built-in
shapes, and no value names a file (the server never reads or writes a file a
client names). The server binds to 127.0.0.1 unless told otherwise. The
command ``hairvtk serve`` is :mod:`hairvtk.cli.serve`.
"""

from __future__ import annotations

import math
import signal
import sys

import numpy as np

from .._checks import check_choice
from ..groom.params import BASES, HairParams
from ..mesh.lod import LODS, as_view, check_window_size
from ..values import COLOR_FORMS, TextError, option_message, param_changes, parse_color

#: What a missing trame says.
MISSING = "hairvtk serve needs trame: pip install hairvtk[web]"
DEFAULT_HOST = "127.0.0.1"
DEFAULT_PORT = 8080
#: Size of the rendered view in the page, in pixels (fixed, so the picture is framed for it).
VIEW_SIZE = (800, 600)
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


def _sliders():
    from .window import SLIDERS

    return SLIDERS


def modifier_controls(params) -> list:
    """``(name, label, low, high, integer)`` for each number of ``params.modifiers``.

    Only parameters holding plain numbers (not texture maps) get a slider;
    the name is ``modifier_<index>_<parameter>``.
    """
    from ..groom.modifiers import MODIFIERS

    controls = []
    for index, modifier in enumerate(params.modifiers if params is not None else ()):
        kind = modifier.get("type")
        cls = MODIFIERS.get(kind)
        if cls is None:
            continue
        for key, param in cls.PARAMS.items():
            value = modifier.get(key, param.default)
            if param.kind not in ("float", "int") or isinstance(value, (dict, bool)) or value is None:
                continue
            low = param.minimum if param.minimum is not None else min(0.0, float(value))
            high = param.maximum if param.maximum is not None else max(1.0, 2.0 * abs(float(value)))
            controls.append((f"modifier_{index}_{key}", f"{kind}: {key}", float(low), float(high),
                             param.kind == "int"))
    return controls


def _number_text(value, option: str) -> str:
    """A client's number as the text the command line would have read (bool and others refused)."""
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise RejectedValue(f"{option} must be a number, got {_show(value)}")
    if isinstance(value, str):
        if len(value) > MAX_TEXT:
            raise RejectedValue(f"{option} must be a number, got {_show(value)}")
        return value
    return repr(value)


def _show(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _check_bool(value, name) -> bool:
    if not isinstance(value, bool):
        raise RejectedValue(f"{name} must be true or false, got {_show(value)}")
    return value


class HairApp:
    """The web view's state: current parameters and look, the plotter, and the checks.

    Parameters
    ----------
    params : HairParams, optional
        The groom to grow and regrow.
    groom : hairvtk.Groom, optional
        A loaded groom (``hairvtk.load``): shown, not regrown.
    lod : {"full", "auto", "lines"}, default: "auto"
    window_size : (int, int), default: :data:`VIEW_SIZE`
    """

    def __init__(self, params=None, groom=None, *, lod: str = "auto", window_size=VIEW_SIZE):
        from ..groom import grow
        from .figure import plotter
        from .window import _preset_sizes

        if (params is None) == (groom is None):
            raise TypeError("HairApp takes params (a HairParams) or groom (a loaded Groom)")
        if params is not None and not isinstance(params, HairParams):
            raise TypeError(f"params must be a HairParams, got {type(params).__name__}")
        self.lod = check_choice(lod, "lod", LODS)
        self.window_size = check_window_size(window_size)
        self.params = params
        self.wireframe = False
        self.color = None
        self.message = ""
        self.base_sizes = _preset_sizes()
        if params is not None:
            _check_memory(params)
            groom = grow(params, tessellate=self.lod == "full")
            if params.base in BASES:
                self.base_sizes[params.base] = {"base_size": params.base_size,
                                                "minor_radius": params.minor_radius,
                                                "thickness": params.thickness}
        self.modifiers = modifier_controls(params)
        self.pl = plotter(groom, off_screen=True, window_size=self.window_size, lod=self.lod)
        self._moving = (None, None)
        self._interacting = False
        style = self.pl.iren.interactor.GetInteractorStyle()
        style.AddObserver("StartInteractionEvent", self._start_interaction)
        style.AddObserver("EndInteractionEvent", self._end_interaction)
        self._camera = None

    @property
    def groom(self):
        return self.pl.groom

    # -- the checks

    def apply(self, name, value) -> bool:
        """Set control ``name`` to ``value`` from a client; ``False`` (and :attr:`message`) if refused.

        Never raises for a client's input: every refusal is one line in
        :attr:`message`, and the hair stays as it was.
        """
        try:
            changed = self._apply(name, value)
        except (RejectedValue, ValueError, TypeError) as error:
            self.message = " ".join(str(error).split())
            return False
        except MemoryError:
            self.message = "not regrown: out of memory"
            return False
        self.message = ""
        return changed

    def _apply(self, name, value) -> bool:
        from .look import make_look

        if not isinstance(name, str) or len(name) > MAX_TEXT:
            raise RejectedValue(f"unknown control {_show(name)}")
        if name == "wireframe":
            wireframe = _check_bool(value, "wireframe")
            if wireframe != self.wireframe:
                self.wireframe = wireframe
                self._rebuild()
            return True
        if name == "color":
            from .look import PALETTES

            if not isinstance(value, str) or len(value) > MAX_TEXT:
                raise RejectedValue(f"--color must be a colour ({COLOR_FORMS}), got {_show(value)}")
            if value.strip().lower() not in PALETTES:
                parse_color(value, "--color")  # as the command line reads --color
            # an empty colour: the groom's own (a file's), else the default brown
            look = make_look(color=value.strip() or None)
            self.color = value.strip() or None
            self.pl.hair_look = look
            self._moving = (None, None)  # its colours too
            self._rebuild()
            return True
        if self.params is None:
            raise RejectedValue(f"{name}: this groom was loaded from a file and is not regrown")
        from ..groom.params import ParamError

        changes = self._param_changes(name, value)
        try:
            params = self.params.replace(**changes)
        except ParamError as error:  # HairParams' own checks, in the command line's words
            raise RejectedValue(option_message(str(error))) from None
        return self._regrow(params, reframe="base" in changes)

    def _param_changes(self, name, value) -> dict:
        from ..values import option_name

        params = self.params
        if name == "combed":
            return {"style": "combed" if _check_bool(value, "combed") else "messy"}
        if name == "style":
            if not isinstance(value, str):
                raise RejectedValue(f"--style must be messy or combed, got {_show(value)}")
            return {"style": value}
        if name == "base":
            if not isinstance(value, str) or value not in BASES:
                raise RejectedValue(f"--base must be one of {', '.join(BASES)} here (no files), "
                                    f"got {_show(value)}")
            return {"base": value, **self.base_sizes.get(value, {"base_size": None,
                                                                 "minor_radius": None})}
        sliders = {slider_name for slider_name, _, _ in _sliders()}
        if name in sliders:
            return param_changes({name: _number_text(value, option_name(name))})
        for control, _, _, _, integer in self.modifiers:
            if name == control:
                return {"modifiers": self._modifier_change(name, value, integer)}
        raise RejectedValue(f"unknown control {_show(name)}")

    def _modifier_change(self, name, value, integer) -> tuple:
        index, key = name[len("modifier_"):].split("_", 1)
        index = int(index)
        text = _number_text(value, name)
        try:
            number = float(text)
        except ValueError:
            raise RejectedValue(f"{name} must be a number, got {_show(value)}") from None
        if integer:
            if not math.isfinite(number) or not number.is_integer():
                raise RejectedValue(f"{name} must be an integer, got {_show(value)}")
            number = int(number)
        modifiers = [dict(m) for m in self.params.modifiers]
        modifiers[index][key] = number
        return tuple(modifiers)

    # -- growing and drawing

    def _regrow(self, params, *, reframe=False) -> bool:
        from ..groom import grow
        from ..groom.params import ParamError
        from .figure import _apply_camera, default_camera

        if params == self.params:
            return False
        _check_memory(params)
        try:
            groom = grow(params, tessellate=self.lod == "full")
        except ParamError as error:
            raise RejectedValue(f"not regrown: {option_message(str(error))}") from None
        self.params = params
        if reframe:
            _apply_camera(self.pl, default_camera(groom, self.window_size))
        self._rebuild(groom)
        return True

    def _rebuild(self, groom=None):
        from .figure import _build_scene

        pl = self.pl
        saved = pl.suppress_rendering
        pl.suppress_rendering = True
        try:
            _build_scene(pl, groom if groom is not None else pl.groom, window_size=self.window_size,
                         color_by=None, wireframe=self.wireframe, show_base=True, lod=self.lod,
                         view=as_view(pl.camera))
            actor = pl.actors.get("hair_moving")
            if actor is not None:
                actor.SetVisibility(False)
        finally:
            pl.suppress_rendering = saved
        self._camera = _camera_key(pl.camera)
        pl.renderer.ResetCameraClippingRange()

    def _start_interaction(self, *_):
        from .window import add_moving_actor, moving_mesh

        pl = self.pl
        self._interacting = True
        groom, _ = self._moving
        actor = pl.actors.get("hair_moving")
        if groom is not pl.groom or actor is None:
            mesh = moving_mesh(pl.groom)
            actor = add_moving_actor(pl, mesh)
            self._moving = (pl.groom, mesh)
        actor.SetVisibility(True)
        pl.hair_actor.SetVisibility(False)

    def _end_interaction(self, *_):
        pl = self.pl
        self._interacting = False
        if self.lod == "auto" and _camera_key(pl.camera) != self._camera:
            self._rebuild()
        else:
            actor = pl.actors.get("hair_moving")
            if actor is not None:
                actor.SetVisibility(False)
            pl.hair_actor.SetVisibility(True)

    def values(self) -> dict:
        """The controls' current values (what the page shows)."""
        values = {"wireframe": self.wireframe, "color": self.color or "",
                  "error": self.message, "status": self.status()}
        params = self.params
        if params is not None:
            for name, _, _ in _sliders():
                values[name] = getattr(params, name)
            values["combed"] = params.style == "combed"
            values["base"] = params.base if params.base in BASES else None
            for control, _, _, _, _ in self.modifiers:
                index, key = control[len("modifier_"):].split("_", 1)
                values[control] = params.modifiers[int(index)][key]
        return values

    def status(self) -> str:
        groom = self.groom
        return f"{groom.n_strands:,} strands (lod {self.lod})"

    def image(self) -> np.ndarray:
        """The current picture, ``(height, width, 3)`` uint8 (for tests and thumbnails)."""
        return np.asarray(self.pl.screenshot(return_img=True))[..., :3].copy()

    def close(self):
        self.pl.close()


def _camera_key(camera) -> tuple:
    return (tuple(camera.position), tuple(camera.focal_point), tuple(camera.up))


def _check_memory(params):
    from ..values import check_memory

    try:
        check_memory(params)
    except TextError as error:
        raise RejectedValue(f"not regrown: {error}") from None


# ------------------------------------------------------------------ the page


def build_page(app: HairApp, server):
    """The trame page: controls in a drawer, the server-rendered view beside them."""
    from trame.ui.vuetify3 import SinglePageWithDrawerLayout
    from trame.widgets import html, vtk as vtk_widgets, vuetify3 as v3

    state, ctrl = server.state, server.controller
    state.update(app.values())

    def push():
        state.update(app.values())
        # the image is sent only for a render window newer than the last image: new actors
        # change the renderer, not the window, so say so
        app.pl.render_window.Modified()
        ctrl.view_update()

    def on_apply(name, value):
        app.apply(name, value)
        push()

    ctrl.hair_apply = on_apply
    regrowable = app.params is not None
    with SinglePageWithDrawerLayout(server, full_height=True) as layout:
        layout.title.set_text("hairvtk")
        layout.toolbar.density = "compact"
        with layout.drawer as drawer:
            drawer.width = 320
            with v3.VContainer(classes="pa-3"):
                v3.VAlert(v_show="error", text=("error",), type="error", density="compact",
                          classes="mb-2", id="hair-error")
                for name, (low, high), integer in _sliders():
                    if not regrowable:
                        continue
                    value = getattr(app.params, name)
                    v3.VSlider(v_model=(name,), label=(f"'{name.replace('_', ' ')} ' + {name}",),
                               min=min(low, value), max=max(high, value), step=1 if integer else 0.5,
                               thumb_label=True, hide_details=True, density="compact",
                               id=f"slider-{name}", classes="mb-1",
                               end=(ctrl.hair_apply, f"['{name}', $event]"))
                for control, label, low, high, integer in app.modifiers:
                    v3.VSlider(v_model=(control,), label=(f"'{label} ' + {control}",), min=low,
                               max=high,
                               step=1 if integer else (high - low) / 100.0, thumb_label=True,
                               hide_details=True, density="compact", id=f"slider-{control}",
                               end=(ctrl.hair_apply, f"['{control}', $event]"))
                if regrowable:
                    v3.VSwitch(v_model=("combed",), label="combed (off: messy)", hide_details=True,
                               density="compact", id="switch-combed",
                               update_modelValue=(ctrl.hair_apply, "['combed', $event]"))
                    with v3.VRadioGroup(v_model=("base",), inline=True, hide_details=True,
                                        label="base", id="radio-base",
                                        update_modelValue=(ctrl.hair_apply, "['base', $event]")):
                        for base in BASES:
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
            with html.Div(style=f"width: {app.window_size[0]}px; height: {app.window_size[1]}px; "
                                "position: relative;", id="hair-view"):
                view = vtk_widgets.VtkRemoteView(app.pl.render_window, interactive_ratio=1,
                                                 interactive_quality=70, still_quality=95)
                ctrl.view_update = view.update
    return layout


def serve(params=None, groom=None, *, host: str = DEFAULT_HOST, port: int = DEFAULT_PORT,
          lod: str = "auto", window_size=VIEW_SIZE, out=None) -> int:
    """Serve the web view until Ctrl-C or SIGTERM; returns 0.

    Parameters
    ----------
    params : HairParams, optional
    groom : hairvtk.Groom, optional
        A loaded groom instead of ``params`` (shown, not regrown).
    host : str, default: "127.0.0.1"
        ``"0.0.0.0"`` listens on every address (with a warning on stderr).
    port : int, default: 8080
    lod : {"full", "auto", "lines"}, default: "auto"
    window_size : (int, int), default: :data:`VIEW_SIZE`
    out : file, default: sys.stdout
        Where the URL is printed.
    """
    require_trame()
    host, port = check_address(host, port)
    out = sys.stdout if out is None else out
    warning = address_warning(host)
    if warning:
        print(f"hairvtk: warning: {warning}", file=sys.stderr)
    from trame.app import get_server

    app = HairApp(params, groom, lod=lod, window_size=window_size)
    server = get_server(f"hairvtk-{id(app)}", client_type="vue3")
    build_page(app, server)
    shown = f"[{host}]" if ":" in host else (host or "0.0.0.0")

    def ready(**_):
        print(f"hairvtk serve: http://{shown}:{port}/ (Ctrl-C to stop)", file=out, flush=True)

    def stop(*_):
        raise KeyboardInterrupt

    server.controller.on_server_ready.add(ready)
    previous = signal.signal(signal.SIGTERM, stop)
    argv, sys.argv = sys.argv, sys.argv[:1]  # trame reads its own options from sys.argv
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
        app.close()
    print("hairvtk serve: stopped", file=out, flush=True)
    return 0


def address_warning(host: str) -> str | None:
    """What ``serve`` warns about listening on ``host`` (None for one address).

    Examples
    --------
    >>> address_warning("127.0.0.1") is None
    True
    >>> address_warning("0.0.0.0")
    '--host 0.0.0.0 listens on every address: anyone who can reach this machine can use the server'
    """
    if host not in EVERY_ADDRESS:
        return None
    return (f"--host {host or repr(host)} listens on every address: anyone who can reach this "
            f"machine can use the server")


def check_address(host, port) -> tuple[str, int]:
    """``host`` and ``port`` checked: a host name or address, a port in 1-65535."""
    if not isinstance(host, str) or len(host) > 255 or any(c.isspace() for c in host):
        raise ValueError(f"--host must be a host name or address, got {host!r}")
    if isinstance(port, bool) or not isinstance(port, (int, np.integer)) or not 1 <= port <= 65535:
        raise ValueError(f"--port must be an integer between 1 and 65535, got {port!r}")
    return host, int(port)
