"""One scene, many ways to show it: the groom, its base, the look, the camera, the level of
detail and the controls that apply.

A :class:`Scene` is made from a :class:`~hairvtk.Groom`, a
:class:`~hairvtk.HairParams` (grown) or a hair file's path (read with
:func:`hairvtk.load`). The interactive window (:mod:`hairvtk.view.window`),
the web page (:mod:`hairvtk.view.web`), off-screen renders
(:func:`hairvtk.view.render`), :meth:`hairvtk.Groom.plot` and the notebooks
all draw through one: the same still level of detail (``lod``), the same
:func:`moving_mesh` while the camera moves, the same refinement when it
stops, the same look and camera options.

A grown groom and a loaded one differ only in the controls they offer
(:meth:`Scene.controls`): the paper's sliders, messy/combed and the base
regrow a grown groom (its ``HairParams``); the modifier sliders (clump, curl,
cut, and any modifier of a grown groom's own stack) apply to every groom,
a loaded one too (:func:`hairvtk.groom.modifiers.modify` on its curves).
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import os
import time
from pathlib import Path

import numpy as np

from .._checks import check_choice
from ..mesh.lod import LODS, as_view, check_window_size
from .options import DEFAULT_WINDOW, SERIAL_RASTER_TRIANGLES

#: The paper's sliders (its Figure 17), in its order: name, range, integer?
PARAM_SLIDERS = (
    ("rest_angle_range", (0.0, 120.0), False),
    ("parts", (1, 30), True),
    ("length_range", (1.0, 120.0), False),
    ("strands_per_cluster", (1, 200), True),
    ("clusters", (1, 400), True),
)
#: Modifiers every groom gets a slider for (their main parameter, as in
#: :data:`hairvtk.groom.modifiers.SLIDERS`), at the value that changes nothing.
VIEW_STACK = (("clump", "tightness", 0.0), ("curl", "radius", 0.0), ("cut", "fraction", 1.0))
#: Turns per strand of a curl the scene adds (its frequency: this over the median length).
CURL_TURNS = 5.0
#: Length the modifier sliders' ranges of lengths are made for (the paper's hair, about 200
#: long): a loaded groom's ranges are scaled by its median strand length over this.
REFERENCE_LENGTH = 200.0
#: Strands a cluster has, about, when a loaded groom without clusters is clumped.
STRANDS_PER_CLUMP = 20
#: Samples kept along each strand in the mesh drawn while the camera moves (ends included).
MOVING_SAMPLES = 8
#: Most line the moving mesh draws, in sizes of the groom (the largest side of its box): a
#: one-pixel line costs llvmpipe about its length in pixels whatever its segments, and the
#: framing camera shows the groom about a window high. Figure 13's 5,000 strands come to
#: 1,050 (all drawn, 34 frames/s); a groom of more draws an even subset of its strands.
MOVING_LENGTH = 1200.0
#: Name of the actor drawn while moving.
MOVING_ACTOR = "hair_moving"


@dataclasses.dataclass(frozen=True)
class Control:
    """One control a scene offers.

    ``kind`` is ``"slider"`` (``low``, ``high``, ``integer``), ``"toggle"`` or
    ``"choice"`` (``choices``); ``group`` is ``"params"`` (regrows the paper's
    hair), ``"modifier"`` (the modifier stack) or ``"view"``; ``main`` marks a
    modifier's main parameter (the window shows those only).
    """

    name: str
    label: str
    kind: str = "slider"
    low: float = 0.0
    high: float = 1.0
    integer: bool = False
    choices: tuple = ()
    group: str = "view"
    main: bool = True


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


def as_source(source):
    """``(params, groom)`` of a ``Groom``, a ``HairParams`` or a hair file's path.

    A grown ``Groom`` (one with ``params``) gives both: it is regrown from them.
    """
    from ..groom.model import Groom
    from ..groom.params import HairParams

    if isinstance(source, HairParams):
        return source, None
    if isinstance(source, Groom):
        return (source.params if isinstance(source.params, HairParams) else None), source
    if isinstance(source, (str, os.PathLike)):
        from ..io.load import load

        return None, load(source)
    raise TypeError(f"groom must be a hairvtk.Groom, a HairParams or a hair file's path, "
                    f"got {type(source).__name__}")


def median_length(groom) -> float:
    """The median length of the strands' control polygons (1 without strands)."""
    strands = groom.strands
    if not strands.n_curves:
        return 1.0
    points = np.asarray(strands.points, dtype=float)
    edges = np.linalg.norm(np.diff(points, axis=0), axis=1)
    offsets = np.asarray(strands.offsets)
    cumulative = np.concatenate([[0.0], np.cumsum(edges)])
    lengths = cumulative[offsets[1:] - 1] - cumulative[offsets[:-1]]
    value = float(np.median(lengths))
    return value if value > 0 and math.isfinite(value) else 1.0


def with_clusters(groom):
    """``groom`` with a ``cluster_id`` per strand if it has none: the nearest of about
    ``n / STRANDS_PER_CLUMP`` roots drawn with a fixed seed (so clump gathers neighbours)."""
    from scipy.spatial import cKDTree

    from ..groom.model import Groom

    strands = groom.strands
    n = strands.n_curves
    if n == 0 or "cluster_id" in strands.curve_data:
        return groom
    roots = np.asarray(groom.roots, dtype=float)
    rng = np.random.default_rng(0)
    centres = roots[np.sort(rng.choice(n, max(1, n // STRANDS_PER_CLUMP), replace=False))]
    ids = cKDTree(centres).query(roots)[1].astype(np.int32)
    strands = strands.replace(curve_data={**strands.curve_data, "cluster_id": ids})
    return Groom(strands, through_points=groom.through_points, base=groom.shape,
                 samples_along=groom.samples_along, samples_around=groom.samples_around,
                 rings=groom.rings, metadata=dict(groom.metadata))


@contextlib.contextmanager
def quiet(pl):
    """No render while actors are added (pyvista renders on every ``add_mesh``/``add_text``)."""
    saved = pl.suppress_rendering
    pl.suppress_rendering = True
    try:
        yield
    finally:
        pl.suppress_rendering = saved


def camera_key(camera) -> tuple:
    return (tuple(camera.position), tuple(camera.focal_point), tuple(camera.up), camera.view_angle)


class Scene:
    """A groom and how it is shown, for every way of showing it.

    Parameters
    ----------
    source : hairvtk.Groom, HairParams, str or Path
        A groom; parameters to grow (and regrow with the paper's controls: so is
        a grown ``Groom``, one with ``params``); or a hair file, read with
        :func:`hairvtk.load`.
    lod : {"full", "auto", "lines"}, default: "auto"
        The still level of detail (``auto`` is redone when the camera stops).
    look : hairvtk.view.look.Look, optional
    camera : optional
        As ``render``'s ``camera=``.
    window_size : (int, int), default: (1024, 768)
    wireframe, show_base : bool
    color_by : {"strand_id", "cluster_id", "s"}, optional

    Examples
    --------
    >>> from hairvtk import HairParams
    >>> scene = Scene(HairParams(clusters=2, strands_per_cluster=3, parts=4))
    >>> [c.name for c in scene.controls() if c.group == "params"][:2]
    ['rest_angle_range', 'parts']
    >>> scene.set("modifier_2_fraction", 0.5), scene.groom.n_strands
    (True, 6)
    """

    def __init__(self, source, *, lod: str = "auto", look=None, camera=None,
                 window_size=DEFAULT_WINDOW, wireframe: bool = False, show_base: bool = True,
                 color_by=None):
        from .camera import check_camera
        from .figure import _check_bool
        from .look import as_look
        from .options import COLOR_BY

        params, groom = as_source(source)
        self.lod = check_choice(lod, "lod", LODS)
        self.look = as_look(look)
        self.camera = check_camera(camera)
        self.window_size = check_window_size(window_size)
        self.wireframe = _check_bool(wireframe, "wireframe")
        self.show_base = _check_bool(show_base, "show_base")
        if color_by is not None:
            check_choice(color_by, "color_by", COLOR_BY)
        self.color_by = color_by
        self.params = params
        self.base_sizes = {}
        start = time.perf_counter()
        if params is not None and groom is None:
            from ..mesh.grooms import grow

            groom = grow(params, tessellate=False)  # each level of detail samples its own
        #: The groom before the scene's modifiers (a loaded one; for a grown one, None).
        self.loaded = groom if params is None else None
        self.groom = groom
        self._clustered = None
        self._scale = 1.0 if params is not None else median_length(groom) / REFERENCE_LENGTH
        own = tuple(dict(m) for m in params.modifiers) if params is not None else ()
        self._n_own = len(own)
        frequency = CURL_TURNS / median_length(groom)
        present = {m["type"] for m in own}
        added = []
        for kind, key, value in VIEW_STACK:
            if kind not in present:
                added.append({"type": kind, key: value,
                              **({"frequency": frequency} if kind == "curl" else {})})
        from ..groom.modifiers import check_modifiers

        #: The modifier stack the modifier controls act on: a grown groom's own, then
        #: :data:`VIEW_STACK`'s modifiers it lacks (left out while they change nothing).
        self.modifiers = own + check_modifiers(added)
        self.reframe = False
        #: Seconds the last grow (or modifier stack) took.
        self.regrow_seconds = time.perf_counter() - start if params is not None else 0.0

    # -- what it offers

    @property
    def regrowable(self) -> bool:
        """Whether the paper's controls regrow it (a grown groom)."""
        return self.params is not None

    def controls(self) -> list[Control]:
        """The controls that apply: the paper's for grown grooms, the modifiers' for all.

        Returns
        -------
        list of Control
            For a grown groom, the paper's sliders (:data:`PARAM_SLIDERS`), ``combed``
            and ``base`` (group ``"params"``); then :meth:`modifier_controls`; then
            the ``wireframe`` toggle.
        """
        from ..groom.params import BASES

        controls = []
        if self.regrowable:
            for name, (low, high), integer in PARAM_SLIDERS:
                value = getattr(self.params, name)
                controls.append(Control(name, name, low=min(low, value), high=max(high, value),
                                        integer=integer, group="params"))
            controls.append(Control("combed", "combed (off: messy)", "toggle", group="params"))
            controls.append(Control("base", "base", "choice", choices=BASES, group="params"))
        controls += self.modifier_controls()
        controls.append(Control("wireframe", "wireframe (off: smooth)", "toggle"))
        return controls

    def modifier_controls(self) -> list[Control]:
        """A slider for each number of each modifier of :attr:`modifiers` (not texture maps).

        Returns
        -------
        list of Control
            Sliders named ``modifier_{index}_{key}`` (group ``"modifier"``); ``main``
            marks each modifier's main parameter, whose range is
            :data:`hairvtk.groom.modifiers.SLIDERS`' (lengths scaled to a loaded groom).
        """
        from ..groom.modifiers import MODIFIERS, SLIDERS

        controls = []
        for index, modifier in enumerate(self.modifiers):
            kind = modifier["type"]
            cls = MODIFIERS.get(kind)
            if cls is None:
                continue
            main = SLIDERS.get(kind, (None,))[0]
            for key, param in cls.PARAMS.items():
                value = modifier.get(key, param.default)
                if param.kind not in ("float", "int") or isinstance(value, (dict, bool)) \
                        or value is None:
                    continue
                if key == main:
                    low, high = SLIDERS[kind][1]
                    if getattr(param, "length", 0) == 1:
                        low, high = low * self._scale, high * self._scale
                else:
                    low = param.minimum if param.minimum is not None else min(0.0, float(value))
                    high = (param.maximum if param.maximum is not None
                            else max(1.0, 2.0 * abs(float(value))))
                low, high = min(float(low), float(value)), max(float(high), float(value))
                controls.append(Control(f"modifier_{index}_{key}", f"{index + 1}. {kind} {key}",
                                        low=low, high=high, integer=param.kind == "int",
                                        group="modifier", main=key == main))
        return controls

    def values(self) -> dict:
        """The controls' current values.

        Returns
        -------
        dict
            Control name (as in :meth:`controls`) -> current value.
        """
        values = {"wireframe": self.wireframe}
        if self.regrowable:
            from ..groom.params import BASES

            for name, _, _ in PARAM_SLIDERS:
                values[name] = getattr(self.params, name)
            values["combed"] = self.params.style == "combed"
            values["base"] = self.params.base if self.params.base in BASES else None
        for control in self.modifier_controls():
            index, key = _modifier_key(control.name)
            values[control.name] = self.modifiers[index][key]
        return values

    # -- changing it

    def set(self, name: str, value) -> bool:
        """Set control ``name``; ``True`` if the groom or the picture changed.

        Raises ``ValueError`` (``ParamError`` for the groom's own checks) or
        ``TypeError`` for a bad value, and keeps everything as it was.

        Parameters
        ----------
        name : str
            A control's name (:meth:`controls`): ``"wireframe"``, ``"modifier_{index}_{key}"``,
            or for a grown groom one of :data:`PARAM_SLIDERS`, ``"combed"``, ``"base"``
            (or ``"style"``).
        value
            Its new value: a number for a slider (rounded for an integer one), a bool
            for a toggle, a base name for ``"base"``.

        Returns
        -------
        bool
            Whether the groom or the picture changed.
        """
        from ..groom.params import BASES

        if name == "wireframe":
            from .figure import _check_bool

            wireframe = _check_bool(value, "wireframe")
            changed, self.wireframe = wireframe != self.wireframe, wireframe
            return changed
        if isinstance(name, str) and name.startswith("modifier_"):
            index, key = _modifier_key(name)
            control = next((c for c in self.modifier_controls() if c.name == name), None)
            if control is None:
                raise ValueError(f"unknown control {name!r}")
            value = _number(value, name, control.integer)
            stack = [dict(m) for m in self.modifiers]
            stack[index][key] = value
            return self.set_modifiers(stack)
        if not self.regrowable:
            raise ValueError(f"{name}: this groom was loaded from a file and is not regrown")
        if name == "combed":
            from .figure import _check_bool

            return self.set_params(self.params.replace(
                style="combed" if _check_bool(value, "combed") else "messy"))
        if name == "base":
            if value not in BASES:
                raise ValueError(f"base must be one of {', '.join(BASES)}, got {value!r}")
            sizes = self.base_sizes.get(value) or _preset_sizes().get(value) or {
                "base_size": None, "minor_radius": None}
            return self.set_params(self.params.replace(base=value, **sizes))
        sliders = {slider: integer for slider, _, integer in PARAM_SLIDERS}
        if name not in sliders and name not in ("style",):
            raise ValueError(f"unknown control {name!r}")
        if name != "style":
            value = _number(value, name, sliders[name])
        return self.set_params(self.params.replace(**{name: value}))

    def set_modifiers(self, stack) -> bool:
        """Apply a new modifier stack (as :attr:`modifiers`: the own ones, then the view's).

        Parameters
        ----------
        stack : sequence of dict
            Modifier dicts, as many as :attr:`modifiers` and in its order; checked with
            :func:`hairvtk.groom.modifiers.check_modifiers`. The view's own modifiers
            are applied only where they change something.

        Returns
        -------
        bool
            ``False`` if the stack is the current one (or not as long); ``True`` when the
            groom was regrown or modified.
        """
        from ..groom.modifiers import check_modifiers

        stack = check_modifiers(stack)
        if len(stack) != len(self.modifiers) or stack == self.modifiers:
            return False
        active = self._active(stack)
        if self.regrowable:
            changed = self.set_params(self.params.replace(modifiers=active), modifiers=stack)
            return changed
        from ..groom.modifiers import modify

        start = time.perf_counter()
        if active:
            if any(m["type"] == "clump" for m in active):
                if self._clustered is None:
                    self._clustered = with_clusters(self.loaded)
                source = self._clustered
            else:
                source = self.loaded
            groom = modify(source, active)
        else:
            groom = self.loaded
        self.modifiers = stack
        self.groom = groom
        self.regrow_seconds = time.perf_counter() - start
        return True

    def _active(self, stack) -> tuple:
        """The stack as applied: the view's own modifiers only where they change something."""
        own, added = stack[:self._n_own], stack[self._n_own:]
        identity = {kind: (key, value) for kind, key, value in VIEW_STACK}
        return tuple(own) + tuple(m for m in added
                                  if m[identity[m["type"]][0]] != identity[m["type"]][1])

    def set_params(self, params, *, modifiers=None) -> bool:
        """Regrow with ``params`` (a grown scene); ``False`` if they are the current ones.

        Parameters
        ----------
        params : HairParams
            The new parameters.
        modifiers : sequence of dict, optional
            The new :attr:`modifiers` (default: ``params``' own modifiers, then the view's).

        Returns
        -------
        bool
            Whether the groom was regrown.
        """
        from ..mesh.grooms import grow

        if not self.regrowable:
            raise ValueError("this groom was loaded from a file and is not regrown")
        if params == self.params:
            if modifiers is not None:
                self.modifiers = tuple(modifiers)
            return False
        start = time.perf_counter()
        groom = grow(params, tessellate=False)
        if modifiers is None:
            own = tuple(dict(m) for m in params.modifiers)
            if len(own) != self._n_own:  # another stack altogether: the view's after it
                present = {m["type"] for m in own}
                added = [m for m in self.modifiers[self._n_own:] if m["type"] not in present]
                self._n_own = len(own)
                modifiers = own + tuple(added)
            else:
                modifiers = own + self.modifiers[self._n_own:]
        self.reframe = self.reframe or params.base != self.params.base
        old = self.params
        self.params, self.groom, self.modifiers = params, groom, tuple(modifiers)
        if old.base in ("plane", "sphere", "torus"):
            self.base_sizes[old.base] = {"base_size": old.base_size,
                                         "minor_radius": old.minor_radius,
                                         "thickness": old.thickness}
        self.regrow_seconds = time.perf_counter() - start
        return True

    def set_look(self, look) -> None:
        """Change the look (:attr:`look`); drawn at the next :meth:`draw`.

        Parameters
        ----------
        look : hairvtk.view.look.Look, optional
            From :func:`hairvtk.view.look.make_look`; None for the default look.
        """
        from .look import as_look

        self.look = as_look(look)

    # -- meshes

    def moving_mesh(self):
        """:func:`moving_mesh` of the current groom (made once per groom).

        Returns
        -------
        pyvista.PolyData
            Polylines, point data ``strand_id`` and ``s``.
        """
        cached = getattr(self, "_moving", None)
        if cached is None or cached[0] is not self.groom:
            cached = (self.groom, moving_mesh(self.groom))
            self._moving = cached
        return cached[1]

    def view(self, window_size=None, *, margins=(0.0, 0.0)):
        """The :class:`~hairvtk.mesh.lod.View` of :attr:`camera` on the current groom; a framing
        camera (None, a name, an orbit) frames it between ``margins`` (fractions of the width
        kept free on the left and on the right, for controls).

        Parameters
        ----------
        window_size : (int, int), optional
            Default: :attr:`window_size`.
        margins : (float, float), default: (0.0, 0.0)
            Fractions of the width kept free on the left and on the right.

        Returns
        -------
        hairvtk.mesh.lod.View
        """
        from .camera import orbit, resolve_camera

        size = self.window_size if window_size is None else window_size
        camera = self.camera
        if any(margins) and (camera is None or isinstance(camera, (str, tuple))):
            framed = framing_camera(self.groom, size, camera if isinstance(camera, str) else None,
                                    margins=margins)
            return orbit(framed, *camera) if isinstance(camera, tuple) else framed
        return resolve_camera(self.groom, camera, size)

    # -- drawing into a plotter

    def plotter(self, *, off_screen: bool = True, anti_aliasing: bool = True,
                margins=(0.0, 0.0), serial: bool = False):
        """A :class:`~hairvtk.view.figure.HairPlotter` holding the scene, framed by its camera
        (off-screen with ``serial``: Mesa rasterizing in this thread, for memory).

        Parameters
        ----------
        off_screen : bool, default: True
            Off-screen through EGL; ``False`` for a window.
        anti_aliasing : bool, default: True
            SSAA off-screen, VTK's FXAA in a window.
        margins : (float, float), default: (0.0, 0.0)
            As for :meth:`view`.
        serial : bool, default: False
            Off-screen, Mesa rasterizes in the calling thread (less memory).

        Returns
        -------
        hairvtk.view.figure.HairPlotter
            With ``hair_scene`` (this scene), ``hair_look``, ``hair_view``, ``hair_params``
            and the scene drawn (:meth:`draw`).
        """
        from .figure import _apply_camera, _enable_ssao, _new_plotter

        pl = _new_plotter(off_screen=off_screen, window_size=self.window_size, serial=serial)
        try:
            pl.hair_scene = self
            pl.hair_look = self.look
            pl.hair_margins = tuple(margins)
            pl.hair_line_scale = _line_scale(off_screen, anti_aliasing)
            pl.set_background(self.look.background)
            view = self.view(margins=margins)
            _apply_camera(pl, view)
            pl.hair_view = view
            pl.hair_params = self.params
            self.draw(pl, view)
            pl.hair_style = {"color_by": self.color_by, "wireframe": self.wireframe,
                             "show_base": self.show_base, "lod": self.lod}
            if self.look.occlusion == "ssao":
                _enable_ssao(pl, self.groom)
            if anti_aliasing and off_screen:
                pl.enable_anti_aliasing("ssaa")
            elif anti_aliasing:  # the window: VTK's FXAA pass, cheap enough to keep up
                # (pyvista refuses FXAA on EGL/OSMesa builds of VTK with a warning and
                # runs SSAA, 2-4x the cost of a frame; the renderer's own switch works)
                pl.renderer.SetUseFXAA(True)
            else:
                pl.disable_anti_aliasing()
        except BaseException:
            pl.close()
            raise
        return pl

    def draw(self, pl, view=None):
        """The still scene in ``pl``: the hair at :attr:`lod` for ``view`` (default: ``pl``'s
        camera) and the base; the moving mesh hidden.

        Parameters
        ----------
        pl : hairvtk.view.figure.HairPlotter
            A plotter from :meth:`plotter`.
        view : hairvtk.mesh.lod.View, optional
            The camera the level of detail is made for (default: ``pl``'s).
        """
        from .figure import _build_scene

        if self.reframe:
            self.frame(pl)
        with quiet(pl):
            pl.hair_look = self.look
            _build_scene(pl, self.groom, window_size=self.window_size, color_by=self.color_by,
                         wireframe=self.wireframe, show_base=self.show_base, lod=self.lod,
                         view=view if view is not None else as_view(pl.camera),
                         line_scale=getattr(pl, "hair_line_scale", 1.0), look=self.look)
        pl.hair_params = self.params
        pl.hair_drawn = (self.groom, self.wireframe, self.look, self.color_by)
        pl.hair_still = pl.hair_mesh
        pl.hair_lod_camera = camera_key(pl.camera)
        actor = pl.actors.get(MOVING_ACTOR)
        if actor is not None:
            actor.SetVisibility(False)
        pl.renderer.ResetCameraClippingRange()

    def frame(self, pl):
        """Frame the current groom (after a change of base).

        Parameters
        ----------
        pl : hairvtk.view.figure.HairPlotter
            Its camera is set (and its ``hair_view``), between its ``hair_margins``.
        """
        from .figure import _apply_camera

        self.reframe = False
        pl.hair_view = framing_camera(self.groom, self.window_size,
                                      margins=getattr(pl, "hair_margins", (0.0, 0.0)))
        _apply_camera(pl, pl.hair_view)

    def stale(self, pl) -> bool:
        """Whether ``pl``'s still mesh is out of date (another groom, look or camera for auto).

        Parameters
        ----------
        pl : hairvtk.view.figure.HairPlotter

        Returns
        -------
        bool
        """
        drawn = getattr(pl, "hair_drawn", None)
        if drawn is None or drawn[0] is not self.groom or drawn[1] != self.wireframe \
                or drawn[2] is not self.look or drawn[3] != self.color_by:
            return True
        return self.lod == "auto" and camera_key(pl.camera) != pl.hair_lod_camera

    def moving(self, pl) -> bool:
        """Whether ``pl`` shows the moving mesh.

        Parameters
        ----------
        pl : hairvtk.view.figure.HairPlotter

        Returns
        -------
        bool
        """
        return pl.hair_mesh is not None and pl.hair_mesh is getattr(self, "_moving", (0, 0))[1]

    def show_moving(self, pl):
        """Draw :func:`moving_mesh` instead of the still hair (the camera moves, or a new groom
        waits for its still mesh).

        Parameters
        ----------
        pl : hairvtk.view.figure.HairPlotter
        """
        from .figure import _base_actor

        if self.reframe:
            self.frame(pl)
        drawn = getattr(pl, "hair_drawn", None)
        if drawn is not None and drawn[0] is not self.groom and pl.groom is not None \
                and pl.groom.shape is not self.groom.shape:
            with quiet(pl):
                if self.groom.base is not None and self.show_base:
                    pl.base_actor = _base_actor(pl, self.groom, self.look)
                else:
                    pl.remove_actor("base")
                    pl.base_actor = None
        mesh = self.moving_mesh()
        actor = pl.actors.get(MOVING_ACTOR)
        if getattr(pl, "hair_moving_for", None) is not mesh or actor is None \
                or getattr(pl, "hair_moving_look", None) is not self.look:
            pl.hair_look = self.look
            pl.groom = self.groom
            actor = add_moving_actor(pl, mesh)
            pl.hair_moving_for, pl.hair_moving_look = mesh, self.look
        pl.groom = self.groom
        pl.hair_params = self.params
        actor.SetVisibility(True)
        if pl.hair_actor is not None:
            pl.hair_actor.SetVisibility(False)
        pl.hair_mesh = mesh
        pl.renderer.SetUseFXAA(False)
        pl.renderer.ResetCameraClippingRange()

    def refine(self, pl, *, fxaa: bool = True) -> bool:
        """The still level of detail in ``pl`` again: rebuilt if :meth:`stale`; ``True`` if so.

        Parameters
        ----------
        pl : hairvtk.view.figure.HairPlotter
        fxaa : bool, default: True
            In a window, turn VTK's FXAA back on (it is off while moving).

        Returns
        -------
        bool
            Whether the still mesh was rebuilt.
        """
        rebuilt = self.stale(pl)
        if rebuilt:
            self.draw(pl)
        else:
            pl.hair_mesh = pl.hair_still
            actor = pl.actors.get(MOVING_ACTOR)
            if actor is not None:
                actor.SetVisibility(False)
            pl.hair_actor.SetVisibility(True)
        if not pl.off_screen:
            pl.renderer.SetUseFXAA(fxaa)
        pl.renderer.ResetCameraClippingRange()
        return rebuilt

    # -- pictures

    def render(self, filename=None, *, anti_aliasing: bool = True) -> np.ndarray:
        """An off-screen picture, ``(height, width, 3)`` uint8; written as PNG to ``filename``
        (atomically, with the groom's description, look and camera as text metadata).

        Parameters
        ----------
        filename : str or Path, optional
            A ``.png`` file to write (checked before drawing).
        anti_aliasing : bool, default: True
            SSAA.

        Returns
        -------
        (height, width, 3) uint8 ndarray
        """
        import json

        from ..io import check_output_path, save_png
        from .camera import camera_dict
        from .figure import _metadata, screenshot
        from .look import groom_look

        if filename is not None:
            filename = check_output_path(filename, suffixes={".png"}, name="filename")
        pl = self.plotter(off_screen=True, anti_aliasing=anti_aliasing,
                          serial=self.triangles() > SERIAL_RASTER_TRIANGLES)
        try:
            image = screenshot(pl)
            view = pl.hair_view
        finally:
            pl.close()
        if filename is not None:
            save_png(filename, image, metadata=_metadata(
                self.groom.describe(), self.window_size, lod=self.lod, color_by=self.color_by,
                wireframe=self.wireframe,
                look=json.dumps(groom_look(self.look, self.groom).to_dict()),
                camera=json.dumps(camera_dict(view))))
        return image

    def triangles(self) -> int:
        """About how many triangles the still hair has: tubes at ``full``, otherwise a
        ribbon (two triangles a segment along) per strand.

        Returns
        -------
        int
        """
        groom = self.groom
        along = max(int(groom.samples_along) - 1, 1)
        across = max(int(groom.samples_around) - 1, 1) if self.lod == "full" else 1
        return 2 * int(groom.n_strands) * along * across

    def __repr__(self) -> str:
        kind = "grown" if self.regrowable else "loaded"
        return (f"Scene({kind}, {self.groom.n_strands:,} strands, lod={self.lod!r}, "
                f"{len(self.controls())} controls)")


def framing_camera(groom, window_size, view=None, *, margins=(0.0, 0.0)):
    """:func:`~hairvtk.view.camera.default_camera` framing ``groom`` between ``margins``
    (fractions of the width kept free on the left and on the right)."""
    from .camera import default_camera

    left, right = (float(m) for m in margins)
    width, height = check_window_size(window_size)
    framed = default_camera(groom, (max(16, round(width * (1.0 - left - right))), height), view)
    if left or right:  # the free band's centre, in the view's normalized coordinates
        framed = dataclasses.replace(framed, window_center=(right - left, 0.0))
    return framed


def _line_scale(off_screen, anti_aliasing) -> float:
    from .figure import SSAA_SCALE

    return SSAA_SCALE if off_screen and anti_aliasing else 1.0


def _modifier_key(name: str) -> tuple[int, str]:
    index, key = name[len("modifier_"):].split("_", 1)
    return int(index), key


def _number(value, name, integer):
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    if integer:
        if not value.is_integer():
            raise ValueError(f"{name} must be an integer, got {value!r}")
        return int(value)
    return value


def moving_mesh(groom):
    """What a scene draws while the camera moves: the strands' centrelines, coarsely.

    At most :data:`MOVING_SAMPLES` of the strand's own spine samples, evenly
    spaced, ends included (7 of 20), as one polyline drawn one pixel wide:
    30,000 line segments for the paper's 5,000 strands, which software
    rendering draws well over 10 times a second (``scripts/bench_window.py``).
    A groom whose centrelines add up to more than :data:`MOVING_LENGTH` times
    its size gets an even subset of its strands (every strand's share of the
    length the same), so a frame costs about the same whatever the groom:
    a 50,000-strand file of curly strands draws about 2,000 while moving.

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
    lines = np.asarray(spines[:, keep], dtype=np.float32)
    strands = np.arange(n, dtype=np.int32)
    if n:
        size = float(np.ptp(lines.reshape(-1, 3), axis=0).max())
        length = float(np.linalg.norm(np.diff(lines, axis=1), axis=2).sum())
        if size > 0 and length > MOVING_LENGTH * size:  # an even subset of the strands
            shown = max(1, int(n * MOVING_LENGTH * size / length))
            strands = (np.arange(shown, dtype=np.int64) * n // shown).astype(np.int32)
            lines = lines[strands]
    count = len(strands)
    points = np.ascontiguousarray(lines).reshape(-1, 3)
    s_values = (keep / max(1, m - 1)).astype(np.float32)
    return polydata(points, lines=np.arange(count * k, dtype=np.int32).reshape(count, k),
                    point_data={"strand_id": np.repeat(strands, k), "s": np.tile(s_values, count)},
                    field_data={"lod": ["moving"]})


def add_moving_actor(pl, mesh):
    """Add :func:`moving_mesh` ``mesh`` to ``pl`` (hidden), coloured as the hair is.

    With the plotter's look (``pl.hair_look``), every point gets the hair's own
    root-to-tip colour and per-strand variation; otherwise the hair actor's colour.
    """
    from .look import HAIR_COLOR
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
    with quiet(pl):
        actor = pl.add_mesh(mesh.copy(deep=False), **kwargs)
    actor.SetVisibility(False)
    return actor


def next_free(path: Path) -> Path:
    """``path`` itself if free, else the first free ``stem-001.png``, ``stem-002.png``, ..."""
    if not path.exists():
        return path
    for number in range(1, 100000):
        candidate = path.with_name(f"{path.stem}-{number:03d}{path.suffix}")
        if not candidate.exists():
            return candidate
    raise ValueError(f"screenshot_path: no free name left beside {str(path)!r}")
