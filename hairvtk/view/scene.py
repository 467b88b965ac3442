"""What is shown (groom, look, camera, level of detail, controls): a model, no toolkit in it.

A :class:`Scene` is made from a :class:`~hairvtk.Groom`, a :class:`~hairvtk.HairParams`
(grown), a hair file's path (read with :func:`hairvtk.load`), an
:class:`~hairvtk.groom.dynamics.Animation` or a live :class:`~hairvtk.groom.dynamics.Simulation`.
It imports neither VTK nor pyvista: a presenter, :class:`hairvtk.view.scene_view.SceneView`,
draws it and owns the actors (napari's ``components/`` and ``_vispy/`` are the model). Every
front end changes a scene through one door, :meth:`Scene.set`: the window's sliders
(:mod:`hairvtk.view.window`), the web page (:mod:`hairvtk.view.web`, which reads a browser's
values with :mod:`hairvtk.values` first), the player of hair that moves and its page, and the
notebooks.

A grown groom and a loaded one differ only in the controls they offer (:meth:`Scene.controls`,
each a :class:`~hairvtk.view.controls.Control`):
the paper's sliders, messy/combed and the base regrow a grown groom (its ``HairParams``); the
modifier sliders (clump, curl, cut, and any modifier of a grown groom's own stack) apply to
every groom, a loaded one too (:func:`hairvtk.groom.modifiers.modify` on its curves). Hair that
moves offers its time (an animation) or its wind and gravity (a live simulation, whose time
only runs forward).
"""
from __future__ import annotations

import dataclasses
import os
import time

import numpy as np

from .._checks import check_bool, check_choice, check_float, check_int
from ..mesh.camera import check_window_size
from ..mesh.lod import LODS
from .controls import GRAVITY_RANGE, MAX_NAME, PARAM_SLIDERS, WIND_RANGE, Control, ControlError
from .options import COLOR_BY, DEFAULT_WINDOW

#: Modifiers every groom gets a slider for (their main parameter, as in
#: :data:`hairvtk.groom.modifiers.SLIDERS`), at the value that changes nothing.
VIEW_STACK = (("clump", "tightness", 0.0), ("curl", "radius", 0.0), ("cut", "fraction", 1.0))
#: Turns per strand of a curl the scene adds (its frequency: this over the median length).
CURL_TURNS = 5.0
#: Length the modifier sliders' ranges of lengths are made for (the paper's hair, about 200
#: long): a loaded groom's ranges are scaled by its median strand length over this.
REFERENCE_LENGTH = 200.0


def preset_sizes() -> dict:
    """Base sizes per base (the paper's figures' presets), used when the base is switched.

    Returns
    -------
    dict
        ``{base: {"base_size": ..., "minor_radius": ..., "thickness": ...}}`` for the
        plane, the sphere and the torus.
    """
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

    A grown ``Groom`` (one with ``params``) gives both: it is regrown from them. Anything
    else is a ``TypeError``.

    Parameters
    ----------
    source : hairvtk.Groom, hairvtk.HairParams, str or Path

    Returns
    -------
    params : hairvtk.HairParams or None
    groom : hairvtk.Groom or None
        None for ``HairParams`` (grown later); a file read with :func:`hairvtk.load`.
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


def framing_camera(groom, window_size, view=None, *, margins=(0.0, 0.0)):
    """:func:`~hairvtk.view.camera.default_camera` framing ``groom`` between ``margins``.

    Parameters
    ----------
    groom : hairvtk.Groom
    window_size : (int, int)
    view : str, optional
        A key of :data:`hairvtk.view.camera.VIEWS` (default: the base's own view).
    margins : (float, float), default: (0.0, 0.0)
        Fractions of the width kept free on the left and on the right.

    Returns
    -------
    hairvtk.mesh.camera.View
    """
    from .camera import default_camera

    left, right = (float(m) for m in margins)
    width, height = check_window_size(window_size)
    framed = default_camera(groom, (max(16, round(width * (1.0 - left - right))), height), view)
    if left or right:  # the free band's centre, in the view's normalized coordinates
        framed = dataclasses.replace(framed, window_center=(right - left, 0.0))
    return framed


def _motion(source):
    """``source`` if it is hair that moves (an Animation or a Simulation), else None."""
    from ..groom.dynamics import Animation, Simulation

    return source if isinstance(source, (Animation, Simulation)) else None


class Scene:
    """A groom and how it is shown, for every way of showing it.

    Parameters
    ----------
    source : hairvtk.Groom, HairParams, str, Path, Animation or Simulation
        A groom; parameters to grow (and regrow with the paper's controls: so is
        a grown ``Groom``, one with ``params``); a hair file, read with
        :func:`hairvtk.load`; or hair that moves: an animation's frames (its
        ``time`` control) or a simulation run live (``wind_x``, ``wind_z``,
        ``gravity``, and its ``time`` set forward).
    lod : {"full", "auto", "lines"}, default: "auto"
        The still level of detail (``auto`` is redone when the camera stops); while
        the camera moves the presenter draws the ``"moving"`` level.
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
        from ..groom.curves import median_length
        from ..groom.modifiers import check_modifiers
        from .camera import check_camera
        from .look import as_look

        #: Hair that moves (an Animation or a Simulation), or None.
        self.motion = _motion(source)
        params, groom = (None, None) if self.motion is not None else as_source(source)
        self.lod = check_choice(lod, "lod", LODS)
        self.look = as_look(look)
        self.camera = check_camera(camera)
        self.window_size = check_window_size(window_size)
        self.wireframe = check_bool(wireframe, "wireframe")
        self.show_base = check_bool(show_base, "show_base")
        if color_by is not None:
            check_choice(color_by, "color_by", COLOR_BY)
        self.color_by = color_by
        self.params = params
        #: The colour last set through the ``color`` control (None: the look's).
        self.color = None
        self.base_sizes = {}
        #: How many times the base changed (a presenter frames the groom again when it does).
        self.reframes = 0
        #: The frame shown of an animation (a simulation: frames run).
        self.frame = 0
        start = time.perf_counter()
        if self.motion is not None:
            groom = self._first_frame()
        elif params is not None and groom is None:
            from ..mesh.grooms import grow

            groom = grow(params, tessellate=False)  # each level of detail samples its own
        #: The groom before the scene's modifiers (a loaded one; for a grown one, None).
        self.loaded = groom if params is None and self.motion is None else None
        self.groom = groom
        self._clustered = None
        self._scale = 1.0 if params is not None else median_length(groom.strands) / REFERENCE_LENGTH
        own = tuple(dict(m) for m in params.modifiers) if params is not None else ()
        self._n_own = len(own)
        added = []
        if self.motion is None:  # (hair that moves is its simulation's: no stack of the view's)
            frequency = CURL_TURNS / median_length(groom.strands)
            present = {m["type"] for m in own}
            for kind, key, value in VIEW_STACK:
                if kind not in present:
                    added.append({"type": kind, key: value,
                                  **({"frequency": frequency} if kind == "curl" else {})})
        #: The modifier stack the modifier controls act on: a grown groom's own, then
        #: :data:`VIEW_STACK`'s modifiers it lacks (left out while they change nothing).
        self.modifiers = own + check_modifiers(added)
        #: Seconds the last grow (or modifier stack, or frame) took.
        self.regrow_seconds = time.perf_counter() - start if params is not None else 0.0

    def _first_frame(self):
        from ..groom.dynamics import Animation

        motion = self.motion
        if isinstance(motion, Animation):
            return motion.rest
        self._gravity0 = np.array(motion.gravity, dtype=float)
        self._gravity = 1.0
        return motion.rig.groom(motion.chain_points())

    # -- what it offers

    @property
    def regrowable(self) -> bool:  # numpydoc ignore=RT01
        """Whether the paper's controls regrow it (a grown groom)."""
        return self.params is not None

    @property
    def time(self) -> float:  # numpydoc ignore=RT01
        """Seconds into hair that moves: the animation's frame, or the simulation's clock."""
        from ..groom.dynamics import Animation

        if self.motion is None:
            return 0.0
        if isinstance(self.motion, Animation):
            return float(self.motion.times[self.frame])
        return float(self.motion.time)

    def controls(self) -> list[Control]:
        """The controls that apply: the paper's for grown grooms, the modifiers' for all.

        Returns
        -------
        list of Control
            For a grown groom, the paper's sliders (:data:`PARAM_SLIDERS`), ``combed``
            and ``base`` (group ``"params"``); for hair that moves, its own (group
            ``"motion"``); then :meth:`modifier_controls`; then ``wireframe`` and ``color``.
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
        controls += self.motion_controls()
        controls += self.modifier_controls()
        controls.append(Control("wireframe", "wireframe (off: smooth)", "toggle"))
        controls.append(Control("color", "hair colour", "color"))
        return controls

    def control(self, name) -> Control | None:
        """The control named ``name`` (:meth:`controls`), or None.

        Parameters
        ----------
        name : str

        Returns
        -------
        Control or None
        """
        return next((c for c in self.controls() if c.name == name), None)

    def motion_controls(self) -> list[Control]:
        """The controls of hair that moves.

        An animation's ``time`` slider (seconds), or a live simulation's ``wind_x``,
        ``wind_z`` and ``gravity`` sliders and its ``time`` clock.

        Returns
        -------
        list of Control
            Group ``"motion"``, ``bounded`` (values outside the range are refused).
        """
        from ..groom.dynamics import Animation

        if self.motion is None:
            return []
        if isinstance(self.motion, Animation):
            return [Control("time", "time (s)", low=0.0, high=float(self.motion.times[-1]),
                            group="motion", bounded=True)]
        return [Control("wind_x", "wind x", low=WIND_RANGE[0], high=WIND_RANGE[1],
                        group="motion", bounded=True),
                Control("wind_z", "wind z", low=WIND_RANGE[0], high=WIND_RANGE[1],
                        group="motion", bounded=True),
                Control("gravity", "gravity", low=GRAVITY_RANGE[0], high=GRAVITY_RANGE[1],
                        group="motion", bounded=True),
                Control("time", "time (s)", "clock", group="motion")]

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
            Control name (as in :meth:`controls`) -> current value (``color``: the
            colour last set through it, or None).
        """
        values = {"wireframe": self.wireframe, "color": self.color}
        if self.regrowable:
            from ..groom.params import BASES

            for name, _, _ in PARAM_SLIDERS:
                values[name] = getattr(self.params, name)
            values["combed"] = self.params.style == "combed"
            values["base"] = self.params.base if self.params.base in BASES else None
        if self.motion is not None:
            values["time"] = self.time
            if "gravity" in (c.name for c in self.motion_controls()):
                wind = self.motion.wind_vector
                values.update(wind_x=float(wind[0]), wind_z=float(wind[2]),
                              gravity=self._gravity)
        for control in self.modifier_controls():
            index, key = _modifier_key(control.name)
            values[control.name] = self.modifiers[index][key]
        return values

    # -- changing it

    def set(self, name: str, value) -> bool:
        """Set control ``name``; ``True`` if the groom or the picture changed.

        The one door into a scene: every front end changes it through here. Raises
        :class:`ControlError` for a name that is no control, ``ValueError``
        (``ParamError`` for the groom's own checks, ``MemoryLimitError`` for a groom
        too large) or ``TypeError`` for a bad value, and keeps everything as it was.

        Parameters
        ----------
        name : str
            A control's name (:meth:`controls`): ``"wireframe"``, ``"color"``,
            ``"modifier_{index}_{key}"``; for a grown groom one of
            :data:`PARAM_SLIDERS`, ``"combed"``, ``"base"`` (or ``"style"``); for
            hair that moves ``"time"``, and for a live simulation ``"wind_x"``,
            ``"wind_z"``, ``"gravity"``.
        value
            Its new value: a number for a slider (an integer one takes integers:
            ``3.0`` is 3), a bool for a toggle, a base name for ``"base"``, a colour
            (text, a palette's name; ``None`` or ``""``: the groom's own) for
            ``"color"``, seconds for ``"time"``.

        Returns
        -------
        bool
            Whether the groom or the picture changed (the wind and gravity of a live
            simulation change the frames to come: ``True``).
        """
        from ..groom.params import BASES

        if not isinstance(name, str) or len(name) > MAX_NAME:
            raise ControlError(f"unknown control {_show(name)}")
        if name == "wireframe":
            wireframe = check_bool(value, "wireframe")
            changed, self.wireframe = wireframe != self.wireframe, wireframe
            return changed
        if name == "color":
            return self._set_color(value)
        if name.startswith("modifier_"):
            control = next((c for c in self.modifier_controls() if c.name == name), None)
            if control is None:
                raise ControlError(f"unknown control {name!r}")
            index, key = _modifier_key(name)
            stack = [dict(m) for m in self.modifiers]
            stack[index][key] = _number(value, control)
            return self.set_modifiers(stack)
        motion = {c.name: c for c in self.motion_controls()}
        if name in motion:
            return self._set_motion(motion[name], value)
        sliders = {slider: integer for slider, _, integer in PARAM_SLIDERS}
        if name not in sliders and name not in ("combed", "base", "style"):
            raise ControlError(f"unknown control {name!r}")
        if not self.regrowable:
            what = "moves (its frames are simulated)" if self.motion is not None else \
                "was loaded from a file"
            raise ValueError(f"{name}: this groom {what} and is not regrown")
        if name == "combed":
            return self.set_params(self.params.replace(
                style="combed" if check_bool(value, "combed") else "messy"))
        if name == "base":
            if value not in BASES:
                raise ValueError(f"base must be one of {', '.join(BASES)}, got {_show(value)}")
            sizes = self.base_sizes.get(value) or preset_sizes().get(value) or {
                "base_size": None, "minor_radius": None}
            return self.set_params(self.params.replace(base=value, **sizes))
        if name != "style":
            value = _number(value, self.control(name))
        return self.set_params(self.params.replace(**{name: value}))

    def _set_color(self, value) -> bool:
        """The ``color`` control: the look's root and tip colours from ``value``.

        As :func:`~hairvtk.view.look.make_look` reads ``color=``; the rest of the look kept.
        """
        from .look import make_look

        text = value.strip() if isinstance(value, str) else value
        text = text if text not in ("", None) else None
        fresh = make_look(color=text, shading=self.look.shading)
        look = dataclasses.replace(self.look, color=fresh.color, tip_color=fresh.tip_color,
                                   own_color=fresh.own_color, own_tip=fresh.own_tip)
        self.color = text if isinstance(text, str) else None
        changed, self.look = look != self.look, look
        return changed

    def _set_motion(self, control, value) -> bool:
        """Set a control of hair that moves.

        The animation's frame at ``time``, the simulation run on to ``time``, or its forces.
        """
        from ..groom.dynamics import Animation

        motion = self.motion
        value = _number(value, control)
        start = time.perf_counter()
        if isinstance(motion, Animation):  # "time": the frame nearest it
            frame = min(int(round(value * motion.fps)), motion.n_frames - 1)
            if frame == self.frame:
                return False
            self.groom, self.frame = motion.frame(frame), frame
        elif control.name == "time":
            steps = int(round((value - motion.time) * motion.fps))
            if steps < 0:
                raise ValueError(f"time: a live simulation runs forward only, from "
                                 f"{motion.time:g} s, got {value!r}")
            if steps == 0:
                return False
            for _ in range(steps):  # over the frames run
                points = motion.advance()
            self.groom = motion.rig.groom(points)
            self.frame += steps
        elif control.name == "gravity":
            motion.set_forces(gravity=self._gravity0 * value)
            self._gravity = value
            return True
        else:
            wind = np.array(motion.wind_vector, dtype=float)
            wind[0 if control.name == "wind_x" else 2] = value
            motion.set_forces(wind=wind)
            return True
        self.regrow_seconds = time.perf_counter() - start
        return True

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
        from ..groom.clusters import with_clusters
        from ..groom.modifiers import check_modifiers, modify

        stack = check_modifiers(stack)
        if len(stack) != len(self.modifiers) or stack == self.modifiers:
            return False
        active = self._active(stack)
        if self.regrowable:
            return self.set_params(self.params.replace(modifiers=active), modifiers=stack)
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
        old = self.params
        if params.base != old.base:
            self.reframes += 1
        self.params, self.groom, self.modifiers = params, groom, tuple(modifiers)
        if old.base in ("plane", "sphere", "torus"):
            self.base_sizes[old.base] = {"base_size": old.base_size,
                                         "minor_radius": old.minor_radius,
                                         "thickness": old.thickness}
        self.regrow_seconds = time.perf_counter() - start
        return True

    def set_look(self, look) -> None:
        """Change the look (:attr:`look`); drawn at the presenter's next draw.

        Parameters
        ----------
        look : hairvtk.view.look.Look, optional
            From :func:`hairvtk.view.look.make_look`; None for the default look.
        """
        from .look import as_look

        self.look = as_look(look)

    # -- what a presenter asks

    def view(self, window_size=None, *, margins=(0.0, 0.0)):
        """The :class:`~hairvtk.mesh.camera.View` of :attr:`camera` on the current groom.

        A framing camera (None, a name, an orbit) frames it between ``margins`` (kept free for
        controls).

        Parameters
        ----------
        window_size : (int, int), optional
            Default: :attr:`window_size`.
        margins : (float, float), default: (0.0, 0.0)
            Fractions of the width kept free on the left and on the right.

        Returns
        -------
        hairvtk.mesh.camera.View
        """
        from .camera import orbit, resolve_camera

        size = self.window_size if window_size is None else window_size
        camera = self.camera
        if any(margins) and (camera is None or isinstance(camera, (str, tuple))):
            framed = framing_camera(self.groom, size, camera if isinstance(camera, str) else None,
                                    margins=margins)
            return orbit(framed, *camera) if isinstance(camera, tuple) else framed
        return resolve_camera(self.groom, camera, size)

    def triangles(self) -> int:
        """About how many triangles the still hair has.

        Tubes at ``full``, otherwise a ribbon (two triangles a segment along) per strand.

        Returns
        -------
        int
        """
        groom = self.groom
        along = max(int(groom.samples_along) - 1, 1)
        across = max(int(groom.samples_around) - 1, 1) if self.lod == "full" else 1
        return 2 * int(groom.n_strands) * along * across

    def __repr__(self) -> str:
        kind = ("moving" if self.motion is not None else "grown" if self.regrowable
                else "loaded")
        return (f"Scene({kind}, {self.groom.n_strands:,} strands, lod={self.lod!r}, "
                f"{len(self.controls())} controls)")


def _modifier_key(name: str) -> tuple[int, str]:
    index, key = name[len("modifier_"):].split("_", 1)
    return int(index), key


def _number(value, control: Control):
    """The scene's one number check.

    ``value`` as an int (integer controls) or a finite float, in ``low``-``high`` if ``bounded``.
    """
    name = control.name
    value = check_int(value, name) if control.integer else check_float(value, name)
    if control.bounded and not control.low <= value <= control.high:
        raise ValueError(f"{control.label} must be a number from {control.low:g} to "
                         f"{control.high:g}, got {value!r}")
    return value


def _show(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."
