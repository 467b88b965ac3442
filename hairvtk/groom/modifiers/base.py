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

import functools
import numbers
import os
from pathlib import Path

import numpy as np

from ..._checks import _show, check_choice, check_float, check_int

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
        """The plain dict: ``{"type": kind, **parameters}`` (every parameter, defaults filled)."""
        return {"type": self.kind, **{k: (dict(v) if isinstance(v, dict) else
                                          list(v) if isinstance(v, list) else v)
                                      for k, v in self.values.items()}}

    @staticmethod
    def from_dict(data, *, name="modifier") -> "Modifier":
        """The modifier a dict describes; errors name ``name.key`` and the value."""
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
        """A copy with its length parameters in units of ``size`` (``length_scale="base"``)."""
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
        """Points along every strand this modifier needs (0: it works on any count)."""
        return 0

    #: Whether the modifier works on points on the curve (True) or on any control polygon.
    dense = False

    def apply(self, state: "State", rng: np.random.Generator) -> "State":
        raise NotImplementedError


def check_modifiers(modifiers) -> tuple:
    """``modifiers`` as a tuple of plain dicts (every parameter filled in), checked.

    Errors name ``modifiers[i].key`` and the value.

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


class State:
    """The strands while a stack runs: every strand ``m`` points (arrays ``(n, m, ...)``).

    Attributes
    ----------
    points : (n, m, 3) ndarray
        Centreline control points; ``dense`` says whether they are points
        on the curve at even arc length (what most modifiers need) or the
        original control polygon.
    radius : (n, m) ndarray
    curve_data : dict of (n, ...) ndarray
        ``root``, ``direction``, ``cluster_id``, ``root_uv`` (and any other).
    shape : Shape or None
        The base.
    dense : bool
    """

    def __init__(self, points, radius, curve_data, *, shape=None, dense=False, params=None):
        self.points, self.radius = points, radius
        self.curve_data = curve_data
        self.shape, self.dense, self.params = shape, dense, params

    @property
    def n(self) -> int:
        return len(self.points)

    @property
    def m(self) -> int:
        return self.points.shape[1]

    @property
    def root_uv(self):
        return self.curve_data.get("root_uv")

    @property
    def roots(self):
        return self.points[:, 0]

    @property
    def directions(self):
        direction = self.curve_data.get("direction")
        if direction is None:
            first = self.points[:, 1] - self.points[:, 0]
            direction = first / np.maximum(np.linalg.norm(first, axis=1, keepdims=True), 1e-300)
        return direction

    def arc_lengths(self) -> np.ndarray:
        """Cumulative arc length ``(n, m)`` of the polylines, 0 at the root."""
        edges = norm(np.diff(self.points, axis=1))
        out = np.zeros((self.n, self.m))
        np.cumsum(edges, axis=1, out=out[:, 1:])
        return out

    def values(self, modifier, key):
        """Parameter ``key`` of ``modifier`` per strand: a float or ``(n,)`` from its map."""
        return map_values(modifier.values[key], self.root_uv, self.n, f"{modifier.kind}.{key}")

    def replace(self, **changes) -> "State":
        data = dict(points=self.points, radius=self.radius, curve_data=self.curve_data)
        data.update({k: v for k, v in changes.items() if k in data})
        return State(data["points"], data["radius"], data["curve_data"], shape=self.shape,
                     dense=changes.get("dense", self.dense), params=self.params)


def per_strand(value, n):
    """A float or ``(n,)`` array as ``(n, 1)`` for broadcasting along the strands."""
    return np.broadcast_to(np.asarray(value, dtype=float), (n,))[:, None]


def resample(points, m, *, stop=None, extra=None):
    """Polylines resampled at ``m`` points of even arc length, vectorized over all of them.

    Parameters
    ----------
    points : (n, k, 3) ndarray
    m : int
    stop : (n,) ndarray, optional
        Fraction of each polyline's length to keep (default 1: all of it).
    extra : (n, k, d) ndarray, optional
        Values along the polylines (radius) resampled the same way.

    Returns
    -------
    points : (n, m, 3) ndarray
    extra : (n, m, d) ndarray or None

    Examples
    --------
    >>> import numpy as np
    >>> line = np.array([[[0, 0, 0], [1, 0, 0], [3, 0, 0.0]]])
    >>> resample(line, 4)[0][0, :, 0].tolist()
    [0.0, 1.0, 2.0, 3.0]
    """
    n, k, _ = points.shape
    edges = norm(np.diff(points, axis=1))
    cumulative = np.zeros((n, k))
    np.cumsum(edges, axis=1, out=cumulative[:, 1:])
    total = cumulative[:, -1:]
    fraction = np.ones((n, 1)) if stop is None else np.asarray(stop, dtype=float).reshape(n, 1)
    targets = np.linspace(0.0, 1.0, m)[None, :] * total * fraction  # (n, m)
    # one searchsorted for all strands: strand i's lengths shifted to [2 i L, 2 i L + L]
    shift = 2.0 * (np.arange(n)[:, None] + 1.0) * np.maximum(total.max(), 1e-300)
    index = np.searchsorted((cumulative + shift).ravel(), (targets + shift).ravel(), side="right")
    index = index.reshape(n, m) - np.arange(n)[:, None] * k - 1
    index = np.clip(index, 0, k - 2)
    low = np.take_along_axis(cumulative, index, axis=1)
    span = np.take_along_axis(edges, index, axis=1)
    t = np.divide(targets - low, span, out=np.zeros_like(targets), where=span > 0)
    t = np.clip(t, 0.0, 1.0)[..., None]

    flat = (index + (np.arange(n) * k)[:, None]).ravel()  # rows of the flat (n * k, d) values

    def lerp(values):
        rows = values.reshape(n * k, -1)
        a, b = rows[flat], rows[flat + 1]
        return (a + t.reshape(-1, 1) * (b - a)).reshape(n, m, -1)

    return lerp(points), None if extra is None else lerp(extra)


def keep_length(new_points, old_points):
    """``new_points`` with every edge scaled back to its length in ``old_points`` (same root).

    The edges keep their new directions, so the shape is the new one and
    the length the old one, exactly.
    """
    new_edges = np.diff(new_points, axis=1)
    old_length = norm(np.diff(old_points, axis=1))[..., None]
    length = norm(new_edges)[..., None]
    unit = np.divide(new_edges, length, out=np.zeros_like(new_edges), where=length > 0)
    out = np.empty_like(new_points)
    out[:, 0] = new_points[:, 0]
    np.cumsum(unit * old_length, axis=1, out=out[:, 1:])
    out[:, 1:] += new_points[:, :1]
    return out


def norm(vectors):
    """Lengths of vectors along the last axis (``sqrt`` of an ``einsum``: no temporaries of squares)."""
    return np.sqrt(np.einsum("...i,...i->...", vectors, vectors))


def smoothstep(x):
    """``3x^2 - 2x^3`` on ``[0, 1]``, 0 below and 1 above."""
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def is_number(value) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool)
