"""The modifier framework: parameters as plain dicts, texture maps, the strands' working state.

A modifier is a plain dict ``{"type": "curl", "radius": 2.0, ...}`` in
:attr:`hairvtk.HairParams.modifiers` (what presets and outputs store), or an
instance of one of the classes (:class:`~hairvtk.groom.modifiers.Curl`, ...)
that converts to and from that dict. Every numeric parameter may instead be
a texture map over the base, ``{"map": "image.png", "min": a, "max": b}``:
each strand takes ``a + (b - a) * grey`` from the grey image at its root's
texture coordinate (nearest pixel, as density maps are read).
"""

from __future__ import annotations

import dataclasses
import functools
import numbers
import os
from pathlib import Path

import numpy as np

from ..._checks import _show, check_choice, check_float, check_int
from ...nurbs.exact import dot3

#: ``{type: class}`` of every modifier, filled by :func:`register`.
MODIFIERS: dict = {}
#: Spawn key that separates the modifiers' generators from grow's own.
SEED_KEY = 13


def register(cls):
    """Class decorator: make ``cls`` a modifier type named ``cls.kind``."""
    MODIFIERS[cls.kind] = cls
    return cls


class Param:
    """One parameter of a modifier: its kind, default and range.

    Parameters
    ----------
    kind : {"float", "int", "bool", "choice", "vector", "text"}
    default
    minimum, maximum : float, optional
    strict_minimum, strict_maximum : bool, default: False
    choices : tuple of str, optional
    mappable : bool, default: True for numbers
        Whether a texture map may stand for the value.
    length : int, default: 0
        The parameter is a length (1) or an inverse length (-1): scaled by
        the base size under ``length_scale="base"``.
    doc : str
    """

    def __init__(self, kind, default, *, minimum=None, maximum=None, strict_minimum=False,
                 strict_maximum=False, choices=None, mappable=None, length=0, doc=""):
        self.kind, self.default = kind, default
        self.minimum, self.maximum = minimum, maximum
        self.strict_minimum, self.strict_maximum = strict_minimum, strict_maximum
        self.choices = choices
        self.mappable = kind in ("float", "int") if mappable is None else mappable
        self.length = length
        self.doc = doc

    def check(self, value, name):
        """``value`` validated (a map as a dict with ``map``, ``min``, ``max``), or raise naming ``name``."""
        if isinstance(value, dict):
            if not self.mappable:
                raise TypeError(f"{name} cannot be a map, got {_show(value)}")
            return check_map(value, name, self)
        if self.kind == "float":
            return check_float(value, name, minimum=self.minimum, maximum=self.maximum,
                               strict_minimum=self.strict_minimum, strict_maximum=self.strict_maximum)
        if self.kind == "int":
            return check_int(value, name, minimum=self.minimum, maximum=self.maximum)
        if self.kind == "bool":
            if not isinstance(value, (bool, np.bool_)):
                raise TypeError(f"{name} must be true or false, got {_show(value)}")
            return bool(value)
        if self.kind == "choice":
            return check_choice(value, name, self.choices)
        if self.kind == "vector":
            if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 3:
                raise ValueError(f"{name} must be 3 numbers, got {_show(value)}")
            vector = [check_float(v, f"{name}[{i}]") for i, v in enumerate(value)]
            if np.linalg.norm(vector) == 0:
                raise ValueError(f"{name} must not be zero, got {_show(value)}")
            return vector
        if value is None:
            return None
        if not isinstance(value, str) or not value:
            raise TypeError(f"{name} must be a name, got {_show(value)}")
        return value


def check_map(value, name, param):
    """A texture-map value ``{"map": path, "min": a, "max": b}``, checked (the file must exist)."""
    unknown = sorted(set(value) - {"map", "min", "max"})
    if unknown or "map" not in value:
        raise ValueError(f"{name} must be a number or {{'map': image, 'min': a, 'max': b}}, "
                         f"got {_show(value)}")
    path = value["map"]
    if not isinstance(path, (str, os.PathLike)) or not Path(path).is_file():
        raise ValueError(f"{name}: map must be an existing image file, got {_show(path)}")
    low = value.get("min", 0.0 if param.minimum is None else param.minimum)
    high = value.get("max", 1.0)
    scalar = Param("float" if param.kind == "int" else param.kind, None, minimum=param.minimum,
                   maximum=param.maximum, strict_minimum=param.strict_minimum,
                   strict_maximum=param.strict_maximum, mappable=False)
    low, high = scalar.check(low, f"{name}.min"), scalar.check(high, f"{name}.max")
    return {"map": str(path), "min": low, "max": high}


@functools.lru_cache(maxsize=16)
def _map_image(path, mtime):
    from ..density_map import read_density_map

    image = read_density_map(path)
    image.setflags(write=False)
    return image


def map_values(value, root_uv, n, name):
    """A parameter for every strand: ``(n,)`` from a map at ``root_uv``, or the number itself.

    Parameters
    ----------
    value : float or dict
    root_uv : (n, 2) ndarray or None
    n : int
    name : str
        For the error without texture coordinates.

    Returns
    -------
    float or (n,) ndarray
    """
    if not isinstance(value, dict):
        return value
    if root_uv is None:
        raise ValueError(f"{name}: a map needs the strands' root texture coordinates (a base), "
                         f"got strands without root_uv")
    from ..density_map import sample_density

    path = value["map"]
    grey = sample_density(_map_image(path, os.stat(path).st_mtime_ns), root_uv)
    return value["min"] + (value["max"] - value["min"]) * grey


def value_max(value) -> float:
    """The largest value a parameter takes (a map's larger end)."""
    if isinstance(value, dict):
        return max(value["min"], value["max"])
    return float(value)


class Modifier:
    """Base class of the modifiers: keyword parameters checked against :attr:`PARAMS`.

    Subclasses set ``kind`` (the dict's ``type``), ``PARAMS`` (``{name:
    Param}``) and implement :meth:`apply` (and :meth:`points_needed` when
    they need more points along a strand than it has).
    """

    kind = ""
    PARAMS: dict = {}

    def __init__(self, **values):
        unknown = sorted(set(values) - set(self.PARAMS))
        if unknown:
            raise ValueError(f"{self.kind}: unknown parameter {unknown[0]!r} "
                             f"(known: {', '.join(self.PARAMS)})")
        self.values = {}
        for key, param in self.PARAMS.items():
            self.values[key] = param.check(values.get(key, param.default), f"{self.kind}.{key}")
        self.validate()

    def validate(self):
        """Checks across parameters (raise ``ValueError`` naming them)."""

    def __getattr__(self, key):
        values = self.__dict__.get("values", {})
        if key in values:
            return values[key]
        raise AttributeError(key)

    def __repr__(self):
        inner = ", ".join(f"{k}={v!r}" for k, v in self.values.items())
        return f"{type(self).__name__}({inner})"

    def __eq__(self, other):
        return type(self) is type(other) and self.values == other.values

    def to_dict(self) -> dict:
        """The plain dict: ``{"type": kind, **parameters}`` (every parameter, defaults filled).

        Returns
        -------
        dict
            :meth:`from_dict` takes it back; maps and lists are copies.
        """
        return {"type": self.kind, **{k: (dict(v) if isinstance(v, dict) else
                                          list(v) if isinstance(v, list) else v)
                                      for k, v in self.values.items()}}

    @staticmethod
    def from_dict(data, *, name="modifier") -> "Modifier":
        """The modifier a dict describes; errors name ``name.key`` and the value.

        Parameters
        ----------
        data : dict or Modifier
            ``{"type": kind, **parameters}`` (parameters left out take their defaults);
            a modifier is returned as it is.
        name : str, default: "modifier"
            What the error messages call it (e.g. ``"modifiers[2]"``).

        Returns
        -------
        Modifier
            An instance of the registered class of ``data["type"]``.

        Raises
        ------
        TypeError, ValueError
            For a value that is not a dict, an unknown type or parameter, or a
            parameter that does not check.
        """
        if isinstance(data, Modifier):
            return data
        if not isinstance(data, dict):
            raise TypeError(f"{name} must be a dict with a 'type' or a modifier, got {_show(data)}")
        kind = data.get("type")
        if kind not in MODIFIERS:
            raise ValueError(f"{name}.type must be one of {', '.join(MODIFIERS)}, got {_show(kind)}")
        cls = MODIFIERS[kind]
        rest = {k: v for k, v in data.items() if k != "type"}
        unknown = sorted(set(rest) - set(cls.PARAMS))
        if unknown:
            raise ValueError(f"{name}.{unknown[0]} is not a parameter of {kind} "
                             f"(known: {', '.join(cls.PARAMS)}), got {_show(rest[unknown[0]])}")
        try:
            return cls(**rest)
        except (TypeError, ValueError) as error:
            text = str(error)
            prefix = f"{kind}."
            raise type(error)(f"{name}.{text[len(prefix):]}" if text.startswith(prefix)
                              else f"{name}: {text}") from None

    def scaled(self, size: float) -> "Modifier":
        """A copy with its length parameters in units of ``size`` (``length_scale="base"``).

        Parameters
        ----------
        size : float
            The base's size: a parameter of length power ``p`` (``Param.length``) is
            multiplied by ``size ** p`` (both ends of a map).

        Returns
        -------
        Modifier
            Of the same type, checked again.
        """
        values = {}
        for key, value in self.values.items():
            power = self.PARAMS[key].length
            if power and value is not None:
                factor = size ** power
                if isinstance(value, dict):
                    value = {**value, "min": value["min"] * factor, "max": value["max"] * factor}
                else:
                    value = value * factor
            values[key] = value
        return type(self)(**values)

    def points_needed(self, lengths) -> int:
        """Points along every strand this modifier needs (0: it works on any count).

        Parameters
        ----------
        lengths : (n,) ndarray
            Strand lengths.

        Returns
        -------
        int
            0 here; subclasses that need points on the curve say how many.
        """
        return 0

    #: Whether the modifier works on points on the curve (True) or on any control polygon.
    dense = False

    def memory(self, sizes: "Sizes") -> tuple:
        """What :meth:`apply` allocates, stated before it runs (the memory guard adds it up).

        Parameters
        ----------
        sizes : Sizes
            The strands it will be handed.

        Returns
        -------
        sizes : Sizes
            The strands it hands on.
        n_bytes : int
            Its peak beyond the state it is handed (:func:`state_bytes`): its
            arrays over all strands, and a new state when it makes one. The
            blocks' working space is the guard's (:func:`block_work`). Here,
            for a modifier that works in place, block by block:
            :data:`PER_STRAND` bytes a strand, and as many again for each
            parameter given as a map.
        """
        return sizes, sizes.n * PER_STRAND * (1 + self.n_maps)

    @property
    def n_maps(self) -> int:
        """How many of the parameters are texture maps (each a value a strand)."""
        return sum(isinstance(value, dict) for value in self.values.values())

    def apply(self, state: "State", rng: np.random.Generator) -> "State":
        """Change the strands (subclasses implement it).

        Parameters
        ----------
        state : State
            The strands, every strand ``m`` points (points on the curve when
            :attr:`dense`).
        rng : numpy.random.Generator
            This modifier's generator (:func:`~hairvtk.groom.modifiers.modifier_rng`).

        Returns
        -------
        State
            ``state`` changed in place, or a new one.
        """
        raise NotImplementedError


def check_modifiers(modifiers) -> tuple:
    """``modifiers`` as a tuple of plain dicts (every parameter filled in), checked.

    Errors name ``modifiers[i].key`` and the value.

    Parameters
    ----------
    modifiers : sequence of dict or Modifier, or None
        Dicts ``{"type": kind, ...}`` or modifier instances.

    Returns
    -------
    tuple of dict
        :meth:`Modifier.to_dict` of each; ``()`` for None.

    Raises
    ------
    TypeError, ValueError
        For a value that is not a list of modifiers, an unknown type or parameter,
        or a parameter out of range.

    Examples
    --------
    >>> from hairvtk.groom.modifiers import Curl
    >>> check_modifiers([Curl(radius=2, frequency=0.1)])[0]["radius"]
    2.0
    """
    if modifiers is None:
        return ()
    if isinstance(modifiers, (dict, Modifier, str, bytes)) or not hasattr(modifiers, "__iter__"):
        raise TypeError(f"modifiers must be a list of modifier dicts, got {_show(modifiers)}")
    return tuple(Modifier.from_dict(m, name=f"modifiers[{i}]").to_dict()
                 for i, m in enumerate(modifiers))


# ---------------------------------------------------------------- the strands while modified

#: Working precision of points on the curve (``State.dense``): float32, relative to the
#: root. Its rounding (6e-8 of a strand's length) is far below the dense samples' own
#: error (the chords of :data:`~hairvtk.groom.modifiers.FINE` samples a span, 1e-3 of a
#: span); the roots stay float64, exact. A control polygon (not dense) stays float64.
DENSE_DTYPE = np.float32
#: Points in one block of strands: a block's working arrays stay in the CPU cache (2^14 and
#: 2^15 run alike on one thread; 2^15 halves the two threads' meetings).
BLOCK_POINTS = 1 << 15


def blocks(n: int, m: int):
    """Slices of strands, each about :data:`BLOCK_POINTS` points of ``m`` a strand.

    Every modifier runs over these blocks, each block vectorized over its
    strands and points; the loop runs over blocks, not over strands.
    """
    step = max(1, BLOCK_POINTS // max(m, 1))
    return [slice(start, min(start + step, n)) for start in range(0, n, step)]


#: Most threads that share a modifier's blocks: numpy lets go of the interpreter inside each
#: block's operations, so a second core takes every other block (``scripts/bench_groom.py``:
#: the five-modifier stack 1.4x faster on this machine's two cores, the output identical).
THREADS = 2
#: The environment variables that limit the threads (the first set one wins): hairvtk's own,
#: then the ones Dask's workers, OpenMP and OpenBLAS set for a process pinned to N threads.
THREAD_LIMITS = ("HAIRVTK_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS")


def modifier_threads() -> int:
    """Threads the stack may use now: :data:`THREADS`, within the process's limits.

    The limits are the first of :data:`THREAD_LIMITS` that is set (a Dask
    worker pinned to one thread sets ``OMP_NUM_THREADS=1``) and the CPUs the
    process may run on. The result does not depend on it (every draw is made
    before the blocks), only the speed.
    """
    limit = THREADS
    for name in THREAD_LIMITS:
        value = os.environ.get(name, "").strip()
        if value:
            try:
                limit = min(limit, max(1, int(value)))
            except ValueError:
                raise ValueError(f"{name} must be a whole number of threads, got {value!r}") from None
            break
    try:
        cpus = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # not on Linux
        cpus = os.cpu_count() or 1
    return max(1, min(limit, cpus))
_POOL = []
# a forked child has the pool but not its thread: it starts its own
os.register_at_fork(after_in_child=_POOL.clear)


def each_block(work, n: int, m: int):
    """``work(block)`` for every one of :func:`blocks`, shared among :func:`modifier_threads` threads.

    This thread takes the even blocks and one pooled thread the odd ones
    (two long tasks, not one a block: the threads then seldom wait for each
    other's interpreter). The blocks are disjoint slices of strands and
    every random draw is made before them, so the result is the same
    whatever the threads; the first error of a block is raised. The one
    place the stack uses threads.
    """
    chunks = blocks(n, m)
    threads = modifier_threads()
    if threads < 2 or len(chunks) < 2 * threads:
        for block in chunks:  # over blocks of strands
            work(block)
        return
    if not _POOL:
        from concurrent.futures import ThreadPoolExecutor

        _POOL.append(ThreadPoolExecutor(THREADS - 1, thread_name_prefix="hairvtk-modifiers"))

    def share(part):
        for block in part:  # over this thread's blocks of strands
            work(block)

    other = _POOL[0].submit(share, chunks[1::2])
    share(chunks[::2])
    other.result()


@dataclasses.dataclass(frozen=True)
class Sizes:
    """The strands a modifier is handed, as the memory guard counts them.

    Attributes
    ----------
    n : int
        Strands.
    m : int
        Points along each.
    width : int
        Values carried along them besides the radius (:data:`CARRIED`: colour 3,
        opacity 1).
    itemsize : int
        Bytes of a coordinate: 4 for points on the curve (:data:`DENSE_DTYPE`),
        8 for a control polygon.
    clusters : int
        Most clusters among them (``cluster_id`` + 1; 0 without clusters).
    longest : float
        Length of the longest strand, or a bound on it (frizz's kinks follow it).
    extent : float
        Diagonal of the box around the roots and the base (how far clump moves a root).
    curve_bytes : int
        Bytes of the curve attributes of one strand (``direction``, ``cluster_id``, ...).
    """

    n: int
    m: int
    width: int = 0
    itemsize: int = 4
    clusters: int = 0
    longest: float = 0.0
    extent: float = 0.0
    curve_bytes: int = 0

    def replace(self, **changes) -> "Sizes":
        """A copy with some fields changed.

        Parameters
        ----------
        **changes
            Fields and their new values.

        Returns
        -------
        Sizes
        """
        return dataclasses.replace(self, **changes)


#: Bytes a strand a modifier takes over all strands when it works in place, block by
#: block: its values a strand (maps, draws, frames), float64.
PER_STRAND = 256
#: Bytes a point of a block the blocks' working space takes at most (every modifier's
#: temporaries of a block, and the fine samples of :func:`~hairvtk.groom.modifiers._dense_state`).
BLOCK_POINT_BYTES = 160


def state_bytes(sizes: Sizes) -> int:
    """Bytes of a :class:`State` of ``sizes``: the roots and curve attributes a strand,
    and points, radius and carried values a point."""
    points = sizes.n * sizes.m * sizes.itemsize * (4 + sizes.width)
    return sizes.n * (3 * 8 + sizes.curve_bytes) + points


def block_work(n: int, m: int) -> int:
    """Bytes of the blocks' working space for ``n`` strands of ``m`` points (:func:`each_block`):
    one block a thread, each :data:`BLOCK_POINTS` points or one strand, at most all of them."""
    return min(THREADS, n) * min(n * m, max(BLOCK_POINTS, m)) * BLOCK_POINT_BYTES


class State:
    """The strands while a stack runs: every strand ``m`` points.

    The modifiers change ``xyz`` and ``radius`` in place (the stack owns them).

    Attributes
    ----------
    roots : (n, 3) float64 ndarray
    xyz : (3, n, m) ndarray
        Centreline control points relative to the root, planar (one
        ``(n, m)`` array per coordinate): :data:`DENSE_DTYPE` when ``dense``
        (points on the curve at even arc length, what most modifiers need),
        float64 for the original control polygon.
    radius : (n, m) ndarray
    curve_data : dict of (n, ...) ndarray
        ``root``, ``direction``, ``cluster_id``, ``root_uv`` (and any other).
    shape : Shape or None
        The base.
    dense : bool
    point_data : dict of (w, n, m) ndarray
        The other values along the strands the stack carries (:data:`CARRIED`:
        colour, ``w = 3``, and opacity, ``w = 1``), planar as ``xyz``; every
        modifier that resamples or combines the radius does the same to them.
    """

    def __init__(self, roots, xyz, radius, curve_data, *, shape=None, dense=False, params=None,
                 point_data=None):
        self.roots, self.xyz, self.radius = roots, xyz, radius
        self.curve_data = curve_data
        self.shape, self.dense, self.params = shape, dense, params
        self.point_data = {} if point_data is None else point_data
        #: What a modifier may keep between frames of an animation (``{key: value}``), or None.
        self.memo, self.memo_key = None, 0

    @classmethod
    def from_points(cls, points, radius, curve_data, *, dtype=float, **options) -> "State":
        """A state from points ``(n, m, 3)`` (copied)."""
        points = np.asarray(points, dtype=float)
        roots = points[:, 0].copy()
        xyz = np.ascontiguousarray((points - roots[:, None]).transpose(2, 0, 1), dtype=dtype)
        return cls(roots, xyz, np.asarray(radius, dtype=dtype).copy(), curve_data, **options)

    @property
    def n(self) -> int:
        return self.xyz.shape[1]

    @property
    def m(self) -> int:
        return self.xyz.shape[2]

    @property
    def dtype(self):
        return self.xyz.dtype

    @property
    def root_uv(self):
        return self.curve_data.get("root_uv")

    @property
    def directions(self):
        direction = self.curve_data.get("direction")
        if direction is None:
            first = self.xyz[:, :, 1].T.astype(float)
            direction = first / np.maximum(np.linalg.norm(first, axis=1, keepdims=True), 1e-300)
        return direction

    def values(self, modifier, key):
        """Parameter ``key`` of ``modifier`` per strand: a float or ``(n,)`` from its map."""
        return map_values(modifier.values[key], self.root_uv, self.n, f"{modifier.kind}.{key}")

    def per_strand(self, modifier, key):
        """Parameter ``key`` per strand as ``(n, 1)`` in the working dtype."""
        return per_strand(self.values(modifier, key), self.n, self.dtype)


#: Point attributes the stack carries besides the radius: the strands' own colour and opacity.
CARRIED = ("color", "opacity")


def carried_rows(strands) -> dict:
    """The :data:`CARRIED` point attributes of ``strands`` (a Curves), ``{name: (n_points, w)}`` float."""
    out = {}
    for name in CARRIED:
        if name in strands.point_data or name in strands.curve_data:
            values = np.asarray(strands.point_attribute_per_point(name, 0.0), dtype=float)
            out[name] = values.reshape(len(values), -1)
    return out


def per_strand(value, n, dtype=float):
    """A float or ``(n,)`` array as ``(n, 1)`` for broadcasting along the strands."""
    return np.broadcast_to(np.asarray(value, dtype=dtype), (n,))[:, None]


def edge_lengths(edges):
    """Lengths ``(c, m - 1)`` of planar edge vectors ``(3, c, m - 1)`` (``xyz[..., 1:] - xyz[..., :-1]``)."""
    return np.sqrt(dot(edges, edges))


def arc_lengths(xyz, lengths=None):
    """Cumulative arc length ``(c, m)`` of planar polylines ``(3, c, m)``, 0 at the root."""
    if lengths is None:
        lengths = edge_lengths(xyz[..., 1:] - xyz[..., :-1])
    out = np.empty(xyz.shape[1:], xyz.dtype)
    out[:, 0] = 0.0
    np.cumsum(lengths, axis=1, out=out[:, 1:])
    return out


def dot(a, b):
    """Dot products of planar vectors, the coordinates first (``(3, c, m)``: ``(c, m)``)."""
    return dot3(a, b)


def normalize(vectors):
    """Planar vectors (coordinates first) scaled to unit length in place (zero ones stay zero)."""
    inverse = dot(vectors, vectors)
    np.sqrt(inverse, out=inverse)
    np.maximum(inverse, np.finfo(vectors.dtype).tiny, out=inverse)
    np.divide(1.0, inverse, out=inverse)
    vectors *= inverse
    return vectors


def tangents(xyz, edges=None):
    """Unit tangents ``(3, c, m)`` of planar polylines by central differences (one-sided at the ends).

    The same rule as :func:`hairvtk.groom.tubes.centerline_tangents`;
    ``edges`` are ``xyz[..., 1:] - xyz[..., :-1]`` when known.
    """
    out = np.empty_like(xyz)
    if edges is None:
        np.subtract(xyz[..., 2:], xyz[..., :-2], out=out[..., 1:-1])
        np.subtract(xyz[..., 1], xyz[..., 0], out=out[..., 0])
        np.subtract(xyz[..., -1], xyz[..., -2], out=out[..., -1])
    else:
        np.add(edges[..., 1:], edges[..., :-1], out=out[..., 1:-1])
        out[..., 0], out[..., -1] = edges[..., 0], edges[..., -1]
    return normalize(out)


def resample(xyz, m, *, stop=None, extra=None, lengths=None, out=None):
    """Planar polylines resampled at ``m`` points of even arc length, vectorized over all of them.

    Parameters
    ----------
    xyz : (d, c, k) ndarray
        The points (``d = 3``), or the points and more values (``d > 3``:
        resampled alike; the lengths are those of the first three).
    m : int
    stop : (c,) ndarray, optional
        Fraction of each polyline's length to keep (default 1: all of it).
    extra : (c, k) or (e, c, k) ndarray, optional
        Values along the polylines (radius; colour) resampled the same way.
    lengths : (c, k) ndarray, optional
        The polylines' :func:`arc_lengths`, when known.
    out : (d, c, m) ndarray, optional
        Where to write the points (it may be ``xyz`` itself when ``k == m``).

    Returns
    -------
    xyz : (d, c, m) ndarray
    extra : (c, m) or (e, c, m) ndarray or None

    Examples
    --------
    >>> import numpy as np
    >>> line = np.array([[[0, 0, 0], [1, 0, 0], [3, 0, 0.0]]]).transpose(2, 0, 1)  # planar
    >>> resample(line, 4)[0][0].tolist()
    [[0.0, 1.0, 2.0, 3.0]]
    """
    _, c, k = xyz.shape
    cumulative = arc_lengths(xyz[:3]) if lengths is None else lengths
    step = cumulative[:, -1] / (m - 1)
    if stop is not None:
        step = step * np.asarray(stop, dtype=xyz.dtype)
    step = np.maximum(step, np.finfo(xyz.dtype).tiny)[:, None]
    # target j (at j * step) lies on edge i when first[i] <= j < first[i + 1], first[i] the first
    # target at or after point i: each edge repeated for its targets (no search), the targets
    # past the last point on the last edge
    first = np.ceil(cumulative / step)
    np.minimum(first, m, out=first)
    first = first.astype(np.intp)
    counts = np.zeros((c, k), np.intp)
    np.subtract(first[:, 1:], first[:, :-1], out=counts[:, :-1])
    counts[:, -2] += m - first[:, -1]
    index = np.repeat(np.arange(c * k), counts.ravel()).reshape(c, m)  # into the flat (c * k) rows
    after = index + 1
    low = cumulative.take(index)
    span = cumulative.take(after)
    span -= low
    np.maximum(span, np.finfo(xyz.dtype).tiny, out=span)
    t = np.arange(m, dtype=xyz.dtype) * step
    t -= low
    t /= span
    np.clip(t, 0.0, 1.0, out=t)

    def lerp(values, out=None):
        flat = values.reshape(*values.shape[:-2], c * k)
        a = flat.take(index, axis=-1)
        b = flat.take(after, axis=-1)
        b -= a
        b *= t
        return np.add(b, a, out=b if out is None else out)

    if extra is None:
        return lerp(xyz, out), None
    if np.all(extra == extra[..., :1]):  # constant along every polyline: it stays so, exactly
        return lerp(xyz, out), np.repeat(extra[..., :1], m, axis=-1)
    return lerp(xyz, out), lerp(extra)


def keep_length(new, old):
    """Planar ``new`` polylines ``(3, c, m)`` with every edge scaled back to its length in ``old``.

    Both relative to the same root (``[..., 0]`` is 0). The edges keep their
    new directions, so the shape is the new one and the length the old one.
    """
    old_length = edge_lengths(old[..., 1:] - old[..., :-1])
    edges = new[..., 1:] - new[..., :-1]
    length = np.sqrt(dot(edges, edges))
    np.maximum(length, np.finfo(new.dtype).tiny, out=length)
    np.divide(old_length, length, out=length)
    edges *= length
    out = np.empty_like(new)
    out[..., 0] = new[..., 0]
    np.cumsum(edges, axis=-1, out=out[..., 1:])
    out[..., 1:] += new[..., :1]
    return out


def smoothstep(x):
    """``3x^2 - 2x^3`` on ``[0, 1]``, 0 below and 1 above."""
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def is_number(value) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool)
