"""``simulate``: a groom's guides stepped in time, children following; the :class:`Animation`."""

from __future__ import annotations

import math

import numpy as np

from ..._checks import check_float, check_int
from ..curves import Curves
from ..errors import MemoryLimitError
from ..memory import available_memory
from .colliders import collider_for
from .rig import Rig
from .solver import Chains, dot
from .wind import Wind

#: Metres per length unit when a groom does not say (the USD export's ``metersPerUnit``):
#: a unit is a centimetre.
METERS_PER_UNIT = 0.01
#: Standard gravity, m / s^2.
STANDARD_GRAVITY = 9.80665
#: The "up" of every base and of the USD export: +y.
UP = np.array([0.0, 1.0, 0.0])
#: Default relative stiffness (see :func:`rigidity_of`) and damping (1/s).
STIFFNESS, DAMPING = 0.2, 2.0
#: Substeps a simulated second, and the fewest and most a frame chooses by itself.
SUBSTEPS_PER_SECOND, MIN_SUBSTEPS, MAX_SUBSTEPS = 120, 2, 64
#: Largest frame rate and duration accepted.
MAX_FPS, MAX_SECONDS = 1000.0, 3600.0


def meters_per_unit(groom) -> float:
    """The groom's ``metadata["meters_per_unit"]``, else :data:`METERS_PER_UNIT`.

    Parameters
    ----------
    groom : hairvtk.Groom or Rig
        Anything with a ``metadata`` dict (none: the default).

    Returns
    -------
    float
        Metres per length unit.
    """
    value = getattr(groom, "metadata", {}).get("meters_per_unit", METERS_PER_UNIT)
    return float(value)


def up_axis(groom) -> np.ndarray:
    """The groom's up: ``+z`` for a Z-up file, else :data:`UP`.

    ``+z`` for a file whose ``metadata["up_axis"]`` is ``"Z"`` (a Z-up USD stage), else :data:`UP`
    (``+y``: the bases and the USD export).

    Parameters
    ----------
    groom : hairvtk.Groom or Rig
        Anything with a ``metadata`` dict (none: ``+y``).

    Returns
    -------
    (3,) float ndarray
        The unit up vector, ``(0, 0, 1)`` or ``(0, 1, 0)``.
    """
    axis = str(getattr(groom, "metadata", {}).get("up_axis", "Y")).upper()
    return np.array([0.0, 0.0, 1.0]) if axis == "Z" else UP


def default_gravity(groom=None) -> np.ndarray:
    """``-9.80665 / meters_per_unit`` along ``-up``: 980.665 units / s^2 for hair in centimetres.

    Parameters
    ----------
    groom : hairvtk.Groom or Rig, optional
        Its ``metadata``'s ``meters_per_unit`` and ``up_axis`` (default: centimetres, +y up).

    Returns
    -------
    (3,) float ndarray
        Length units / s^2.
    """
    up = UP if groom is None else up_axis(groom)
    meters = METERS_PER_UNIT if groom is None else meters_per_unit(groom)
    return up * (-STANDARD_GRAVITY / meters) + 0.0


def rigidity_of(stiffness, lengths, g0):
    """Bending rigidity per unit mass ``B = EI / mu = stiffness * g0 * L^3`` (length^4 / s^2).

    ``stiffness`` is relative: a straight horizontal strand of length ``L``
    with clamped root would droop ``L / (8 stiffness)`` at its tip under the
    default gravity ``g0`` by linear (Euler-Bernoulli) theory, ``g L^4 / (8 B)``,
    whatever its length or the units.

    Parameters
    ----------
    stiffness : float
        Relative bending stiffness.
    lengths : float or (n,) array_like
        Strand lengths ``L``.
    g0 : float
        The default gravity's magnitude, length units / s^2.

    Returns
    -------
    float or (n,) float ndarray
        ``B`` per strand, length^4 / s^2.
    """
    return float(stiffness) * float(g0) * np.asarray(lengths, float) ** 3


def _vector(value, name):
    if value is None:
        return None
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 3:
        raise ValueError(f"{name} must be 3 numbers X,Y,Z, got {value!r}")
    return np.array([check_float(v, name) for v in value])


def check_settings(*, seconds, fps, substeps, gravity, wind, turbulence, stiffness, damping, seed,
                   rigidity=None, thickness=None):
    """The settings of :func:`simulate`, checked: errors name the setting and the value.

    Parameters
    ----------
    seconds, fps, substeps, gravity, wind, turbulence, stiffness, damping, seed, rigidity, thickness
        As for :func:`simulate` (``substeps``, ``gravity``, ``wind``, ``seed``,
        ``rigidity``, ``thickness`` may be None). ``seconds`` in (0, 3600], ``fps``
        in (0, 1000], ``substeps`` in [1, 10000], ``turbulence`` in [0, 100],
        ``stiffness`` in [0, 1e6], ``damping`` in [0, 1e4].

    Returns
    -------
    dict
        The same keys: floats and ints, ``gravity`` and ``wind`` ``(3,)`` ndarrays (or
        None), ``seed`` 0 when None.

    Raises
    ------
    TypeError, ValueError
        For a value of the wrong kind or out of range.
    """
    seconds = check_float(seconds, "seconds", minimum=0.0, maximum=MAX_SECONDS, strict_minimum=True)
    fps = check_float(fps, "fps", minimum=0.0, maximum=MAX_FPS, strict_minimum=True)
    if substeps is not None:
        substeps = check_int(substeps, "substeps", minimum=1, maximum=10000)
    gravity, wind = _vector(gravity, "gravity"), _vector(wind, "wind")
    turbulence = check_float(turbulence, "turbulence", minimum=0.0, maximum=100.0)
    stiffness = check_float(stiffness, "stiffness", minimum=0.0, maximum=1e6)
    damping = check_float(damping, "damping", minimum=0.0, maximum=1e4)
    seed = 0 if seed is None else check_int(seed, "seed", minimum=0, maximum=2**63 - 1)
    if rigidity is not None:
        rigidity = check_float(rigidity, "rigidity", minimum=0.0)
    if thickness is not None:
        thickness = check_float(thickness, "thickness", minimum=0.0)
    return dict(seconds=seconds, fps=fps, substeps=substeps, gravity=gravity, wind=wind,
                turbulence=turbulence, stiffness=stiffness, damping=damping, seed=seed,
                rigidity=rigidity, thickness=thickness)


# ------------------------------------------------------------------ the simulation


def _padded(curves: Curves):
    """Strands as ``(n, m, 3)``, short ones padded with their tip; and the counts."""
    counts = curves.counts
    m = int(counts.max(initial=2))
    k = curves.uniform_count()
    if k is not None:
        return curves.as_array().astype(float), counts
    index = curves.offsets[:-1, None] + np.minimum(np.arange(m)[None, :], counts[:, None] - 1)
    return curves.points[index].astype(float), counts


def auto_substeps(fps: float) -> int:
    """Substeps a frame: :data:`SUBSTEPS_PER_SECOND` a second, at least :data:`MIN_SUBSTEPS`.

    The bending is implicit and the lengths projected, so any step is stable;
    the substeps keep a point's motion in one small against the collision
    thickness and the base's curvature.

    Parameters
    ----------
    fps : float
        Frames per second.

    Returns
    -------
    int
        ``ceil(SUBSTEPS_PER_SECOND / fps)``, within :data:`MIN_SUBSTEPS` and
        :data:`MAX_SUBSTEPS`.
    """
    return int(min(MAX_SUBSTEPS, max(MIN_SUBSTEPS, math.ceil(SUBSTEPS_PER_SECOND / fps))))


class Simulation:
    """A groom's guides, stepped frame by frame (what :func:`simulate` and the live window run).

    :meth:`advance` steps one frame and returns the chains' points
    ``(n_chain_points, 3)`` float32 (for :meth:`Rig.groom`); ``gravity`` and
    ``wind`` may be changed between frames (:meth:`set_forces`).

    Parameters
    ----------
    groom_or_params : Groom, HairParams or Rig
        What to simulate, as for :func:`simulate` (a :class:`Rig` already made is used as it is).
    fps : float, default: 30.0
        Frames per second: :meth:`advance` steps ``1 / fps`` seconds.
    substeps : int, optional
        XPBD substeps per frame (default: :func:`auto_substeps`).
    gravity : (3,) array_like, optional
        Length units / s^2 (default: :func:`default_gravity` of the groom).
    wind : (3,) array_like, optional
        A push across the strands, length units / s^2 (default none).
    turbulence : float, default: 0.0
        Gusts and sideways swirl, a fraction of the wind's strength.
    stiffness : float, default: 0.2
        Relative bending stiffness (:func:`rigidity_of`).
    damping : float, default: 2.0
        Velocity damping, 1 / s.
    seed : int, optional
        The turbulence's seed (default 0).
    rigidity : float, optional
        The bending rigidity ``EI / mu`` itself, in place of ``stiffness``.
    thickness : float, optional
        Collision thickness (default: the strand radius).
    sdf : (origin, spacing, values), optional
        A mesh base's signed-distance grid (as for :func:`simulate`).
    collide : bool, default: True
        Collide with the base.
    modifiers : sequence of dict, optional
        A stack to run on a groom's strands (as for :func:`simulate`).
    shape : Shape, optional
        The base of ``HairParams`` whose base is a mesh file (as for :func:`simulate`).

    Attributes
    ----------
    rig : Rig
        The guides and how the groom is made from them.
    chains : hairvtk.groom.dynamics.solver.Chains
        The solver's state.
    substeps : int
        Substeps a frame, as chosen.
    time : float
        Simulated seconds so far.

    Raises
    ------
    TypeError, ValueError
        For a setting of the wrong kind or out of range (:func:`check_settings`).
    """

    def __init__(self, groom_or_params, *, fps=30.0, substeps=None, gravity=None, wind=None,
                 turbulence=0.0, stiffness=STIFFNESS, damping=DAMPING, seed=None, rigidity=None,
                 thickness=None, sdf=None, collide=True, modifiers=None, shape=None):
        settings = check_settings(seconds=1.0, fps=fps, substeps=substeps, gravity=gravity,
                                  wind=wind, turbulence=turbulence, stiffness=stiffness,
                                  damping=damping, seed=seed, rigidity=rigidity,
                                  thickness=thickness)
        self.settings = settings
        self.rig = rig = (groom_or_params if isinstance(groom_or_params, Rig)
                          else Rig(groom_or_params, modifiers=modifiers, shape=shape))
        self.fps = settings["fps"]
        g0 = STANDARD_GRAVITY / meters_per_unit(rig)
        self.gravity = (up_axis(rig) * -g0 + 0.0 if settings["gravity"] is None
                        else settings["gravity"])
        self.wind_vector = np.zeros(3) if settings["wind"] is None else settings["wind"]
        rest, counts = _padded(rig.chains)
        self.counts = counts
        lengths = np.linalg.norm(np.diff(rest, axis=1), axis=-1).sum(axis=1)
        self.rigidity = (np.full(len(rest), settings["rigidity"])
                         if settings["rigidity"] is not None
                         else rigidity_of(settings["stiffness"], lengths, g0))
        self.chains = Chains(rest, self.rigidity, counts=counts)
        self.substeps = (settings["substeps"] if settings["substeps"] is not None
                         else auto_substeps(self.fps))
        radius = rig.chains.point_attribute_per_point("radius", 1.0)
        radius = radius[_flat_index(rig.chains, rest.shape[1])].reshape(rest.shape[:2]).T
        self.thickness = (radius if settings["thickness"] is None
                          else np.full_like(radius, settings["thickness"])).astype(float)
        shape = rig.shape
        self.collider = None
        if collide and shape is not None:
            self.collider = collider_for(shape, sdf=sdf)
            # a point the groom puts nearer the base than the thickness keeps its own distance:
            # the groom at rest is never pushed
            np.minimum(self.thickness, self.collider.distance(self.chains.x)[0],
                       out=self.thickness)
        size = float(np.ptp(rest.reshape(-1, 3), axis=0).max()) if rest.size else 1.0
        self.size = max(size, 1e-300)
        self.wind = Wind(self.wind_vector, settings["turbulence"], rest[:, 0], self.size,
                         settings["seed"])
        self.time = 0.0
        self._rows = _flat_index(rig.chains, rest.shape[1], inverse=True)

    def set_forces(self, *, gravity=None, wind=None):
        """Change gravity or wind (vectors, length units / s^2) from the next substep on.

        Parameters
        ----------
        gravity : (3,) array_like, optional
            The new gravity (default: unchanged).
        wind : (3,) array_like, optional
            The new wind (default: unchanged); the turbulence and seed are kept.
        """
        if gravity is not None:
            self.gravity = _vector(gravity, "gravity")
        if wind is not None:
            self.wind_vector = _vector(wind, "wind")
            self.wind = Wind(self.wind_vector, self.wind.turbulence, self.chains.x[:, 0].T,
                             self.size, self.settings["seed"])

    def advance(self) -> np.ndarray:
        """One frame: ``substeps`` XPBD substeps.

        The chains' points after them, ``(n_chain_points, 3)`` float32.

        Returns
        -------
        (n_chain_points, 3) float32 ndarray
            :meth:`chain_points` after the frame.
        """
        h = 1.0 / (self.fps * self.substeps)
        gravity = self.gravity.reshape(3, 1, 1)
        damping = self.settings["damping"]
        acceleration = gravity
        if self.wind.active:  # the gusts and the strands' tangents at the frame's start
            acceleration = gravity + _across(self.wind.at(self.time), self.chains.x)
        for _ in range(self.substeps):  # over the substeps of a frame
            self.chains.step(h, acceleration, damping=damping, collider=self.collider,
                             thickness=self.thickness)
        self.time += 1.0 / self.fps
        return self.chain_points()

    def chain_points(self) -> np.ndarray:
        """The chains' points now, laid out as ``rig.chains``, ``(n_chain_points, 3)`` float32.

        Returns
        -------
        (n_chain_points, 3) float32 ndarray
            For :meth:`Rig.groom` (the guides' own points follow them).
        """
        return self.chains.points().reshape(-1, 3)[self._rows]


def _flat_index(curves, m, *, inverse=False):
    """Rows of the padded ``(n * m)`` layout for every point of ``curves`` (``inverse``).

    Or, with ``inverse`` false, the point of ``curves`` behind every padded row.
    """
    counts = curves.counts
    n = len(counts)
    if inverse:
        return (np.repeat(np.arange(n) * m, counts)
                + (np.arange(int(counts.sum())) - np.repeat(curves.offsets[:-1], counts)))
    return (curves.offsets[:-1, None]
            + np.minimum(np.arange(m)[None, :], counts[:, None] - 1)).ravel()


def _across(push, x):
    """The wind ``(3, 1, n)`` across every point's tangent (air pushes a cylinder sideways)."""
    t = np.empty_like(x)
    t[:, 1:-1] = x[:, 2:] - x[:, :-2]
    t[:, 0] = x[:, 1] - x[:, 0]
    t[:, -1] = x[:, -1] - x[:, -2]
    t /= np.maximum(np.sqrt(dot(t, t)), 1e-300)
    along = dot(t, push)
    t *= along
    return push - t


def simulate(groom_or_params, *, seconds, fps=30, substeps=None, gravity=None, wind=None,
             turbulence=0.0, stiffness=STIFFNESS, damping=DAMPING, seed=None, rigidity=None,
             thickness=None, sdf=None, collide=True, progress=None, max_memory=None,
             modifiers=None, shape=None):
    """Hair that moves: the groom's guides as inextensible XPBD chains, children following.

    Parameters
    ----------
    groom_or_params : Groom or HairParams
        The groom (its strands are the guides) or the parameters to grow it
        from. With ``interpolate`` in the stack, the guides are the strands
        before it; the children follow them by weights computed once and the
        modifiers after it (clump, curl, frizz, cut) run on every frame.
    seconds : float
        Simulated time.
    fps : float, default: 30
        Frames per second; frame 0 is the groom at rest at time 0.
    substeps : int, optional
        XPBD substeps per frame (default: as many as the stiffest bend
        needs, :func:`auto_substeps`).
    gravity : (3,) array_like, optional
        Length units / s^2; default ``(0, -9.80665 / meters_per_unit, 0)``,
        ``meters_per_unit`` the groom's (``metadata``, default 0.01: a unit
        is a centimetre, what the USD export writes).
    wind : (3,) array_like, optional
        A push across the strands, length units / s^2 (default none).
    turbulence : float, default: 0
        Gusts and sideways swirl, a fraction of the wind's strength, seeded by ``seed``.
    stiffness : float, default: 0.2
        Relative bending stiffness: ``EI / mu = stiffness * g0 * L^3`` per strand
        of length ``L``, ``g0`` the default gravity's magnitude (:func:`rigidity_of`).
    damping : float, default: 2
        Velocity damping, 1 / s.
    seed : int, optional
        The turbulence's seed (default 0).
    rigidity : float, optional
        The bending rigidity ``EI / mu`` itself (length^4 / s^2), in place of ``stiffness``.
    thickness : float, optional
        Collision thickness: how far points stay from the base (default: the strand radius).
    sdf : (origin, spacing, values), optional
        A mesh base's signed-distance grid, needed to collide with a mesh
        base: the groom layer does not build it (VTK does,
        :func:`hairvtk.mesh.sdf.signed_distance_grid`; :func:`hairvtk.simulate`
        builds it).
    collide : bool, default: True
        Collide with the base.
    progress : bool, optional
        A tqdm bar (default: for long runs on a terminal).
    max_memory : float, optional
        Bytes the frames may take (default: the groom's ``max_memory``, else
        half the available memory).
    modifiers : sequence of dict, optional
        A stack to run on a :class:`~hairvtk.Groom`'s strands (a loaded file's, as
        :func:`~hairvtk.groom.modifiers.modify` would): with ``interpolate``, the
        strands before it are simulated and its children follow them.
    shape : Shape, optional
        The base of ``HairParams`` whose base is a mesh file, read above the
        groom layer (:func:`~hairvtk.groom.growing.make_shape`; :func:`hairvtk.simulate`
        reads it).

    Returns
    -------
    Animation
        ``round(seconds * fps) + 1`` frames of the guides; :meth:`Animation.frame`
        makes the groom of any frame.

    Raises
    ------
    TypeError, ValueError
        For a setting of the wrong kind or out of range (:func:`check_settings`).
    MemoryLimitError
        When the frames would take more than ``max_memory``.

    Examples
    --------
    >>> from hairvtk import HairParams, simulate
    >>> animation = simulate(HairParams(clusters=2, strands_per_cluster=2, parts=4), seconds=0.2)
    >>> animation.n_frames, animation.points.shape
    (7, (7, 20, 3))
    """
    settings = check_settings(seconds=seconds, fps=fps, substeps=substeps, gravity=gravity,
                              wind=wind, turbulence=turbulence, stiffness=stiffness,
                              damping=damping, seed=seed, rigidity=rigidity, thickness=thickness)
    n_frames = int(round(settings["seconds"] * settings["fps"])) + 1
    rig = groom_or_params if isinstance(groom_or_params, Rig) else Rig(groom_or_params,
                                                                       modifiers=modifiers,
                                                                       shape=shape)
    limit = _limit(rig, max_memory)
    n_guide = rig.chains.n_points
    need = n_frames * n_guide * 12
    if need > limit:
        raise MemoryLimitError(f"the simulation's frames need about {need / 2**30:.3g} GiB "
                               f"({n_frames} frames of {n_guide} chain points), over the limit of "
                               f"{limit / 2**30:.3g} GiB: lower seconds or fps",
                               need=need, limit=limit)
    simulation = Simulation(rig, fps=settings["fps"], substeps=settings["substeps"],
                            gravity=gravity, wind=wind, turbulence=turbulence,
                            stiffness=stiffness, damping=damping, seed=seed, rigidity=rigidity,
                            thickness=thickness, sdf=sdf, collide=collide)
    frames = np.empty((n_frames, n_guide, 3), np.float32)
    energy = np.zeros(n_frames)
    frames[0] = simulation.chain_points()
    steps = range(1, n_frames)
    if progress is None:
        import sys

        progress = sys.stderr.isatty() and n_frames * n_guide * simulation.substeps > 5e7
    if progress:
        from tqdm import tqdm

        steps = tqdm(steps, desc="simulating", unit="frame")
    for f in steps:  # over the frames
        frames[f] = simulation.advance()
        energy[f] = simulation.chains.kinetic_energy()
    return Animation(rig, frames, settings["fps"], energy=energy, substeps=simulation.substeps,
                     settings={**settings, "gravity": simulation.gravity.tolist(),
                               "wind": simulation.wind_vector.tolist(),
                               "substeps": simulation.substeps,
                               "meters_per_unit": meters_per_unit(rig)}, max_memory=limit)


def _limit(rig, max_memory):
    if max_memory is not None:
        return float(max_memory)
    params = rig.params
    if params is not None and params.max_memory is not None:
        return float(params.max_memory)
    return available_memory() / 2


class Animation:
    """Frames of a simulated groom: its guides stepped in time, the groom made from them on demand.

    Made by :func:`simulate`.

    Parameters
    ----------
    rig : Rig
        The guides and how the groom is made from them.
    guides : (n_frames, n_chain_points, 3) float32 ndarray
        The chains' points of every frame, laid out as ``rig.chains``.
    fps : float
        Frames per second.
    energy : (n_frames,) ndarray, optional
        The guides' kinetic energy at every frame (default zeros).
    substeps : int, optional
        Substeps a frame the simulation took.
    settings : dict, optional
        What the simulation was given (kept as :attr:`settings`).
    max_memory : float, optional
        Bytes :attr:`points` may take (default: half the available memory).

    Attributes
    ----------
    n_frames : int
        Number of frames.
    times : (n_frames,) ndarray
        Seconds, ``i / fps``.
    fps : float
        Frames per second.
    guides : (n_frames, n_chain_points, 3) float32 ndarray
        The simulated strands: the solver's chains (the guides' centrelines at even arc
        length, laid out as ``rig.chains``); :meth:`frame` makes the guides' own points
        follow them.
    kinetic_energy : (n_frames,) ndarray
        Of the guides (mass 1 per unit length).
    settings : dict
        What :func:`simulate` was given (gravity and wind as used, the substeps chosen).
    """

    def __init__(self, rig, guides, fps, *, energy=None, substeps=None, settings=None,
                 max_memory=None):
        self.rig = rig
        self.guides = guides
        self.fps = float(fps)
        self.n_frames = len(guides)
        self.times = np.arange(self.n_frames) / self.fps
        self.kinetic_energy = np.zeros(self.n_frames) if energy is None else energy
        self.substeps = substeps
        self.settings = dict(settings or {})
        self.max_memory = max_memory
        self._points = None
        self._rest = None

    def __len__(self):
        return self.n_frames

    def __repr__(self):
        return (f"Animation({self.n_frames} frames at {self.fps:g} fps, {self.rig.guides.n_curves} "
                f"guides, {self.substeps} substeps a frame)")

    def frame(self, i: int):
        """Frame ``i`` as a :class:`~hairvtk.Groom` (the same topology on every frame).

        Parameters
        ----------
        i : int
            In ``[-n_frames, n_frames)``; negative counts from the end.

        Returns
        -------
        hairvtk.Groom
            Made afresh from the frame's chains (:meth:`Rig.groom`).
        """
        i = check_int(i, "frame", minimum=-self.n_frames, maximum=self.n_frames - 1) % self.n_frames
        return self.rig.groom(self.guides[i])

    @property
    def rest(self):
        """Frame 0's groom.

        Returns
        -------
        hairvtk.Groom
            Made once and kept.
        """
        if self._rest is None:
            self._rest = self.frame(0)
        return self._rest

    @property
    def points(self) -> np.ndarray:
        """Every frame's strand points ``(n_frames, n_points, 3)`` float32 (memory-guarded).

        Returns
        -------
        (n_frames, n_points, 3) float32 ndarray
            ``frame(i).strands.points`` for every frame, made once and kept.

        Raises
        ------
        MemoryLimitError
            When they would take more than ``max_memory``: use :meth:`frame`.
        """
        if self._points is None:
            n = self.rest.strands.n_points
            need = self.n_frames * n * 12
            limit = available_memory() / 2 if self.max_memory is None else self.max_memory
            if need > limit:
                raise MemoryLimitError(
                    f"Animation.points needs about {need / 2**30:.3g} GiB ({self.n_frames} frames "
                    f"of {n} points), over the limit of {limit / 2**30:.3g} GiB: use frame(i), or "
                    f"fewer frames", need=need, limit=limit)
            out = np.empty((self.n_frames, n, 3), np.float32)
            for i in range(self.n_frames):  # over the frames
                out[i] = self.frame(i).strands.points if i else self.rest.strands.points
            self._points = out
        return self._points
