"""The modifiers' parameter schema: plain dicts, checked parameters, texture maps.

A modifier is a plain dict ``{"type": "curl", "radius": 2.0, ...}`` in
:attr:`hairvtk.HairParams.modifiers` (what presets and outputs store), or an
instance of one of the classes (:class:`~hairvtk.groom.modifiers.Curl`, ...)
that converts to and from that dict. Every numeric parameter may instead be
a texture map over the base, ``{"map": "image.png", "min": a, "max": b}``:
each strand takes ``a + (b - a) * grey`` from the grey image at its root's
texture coordinate (nearest pixel, as density maps are read).

This module holds what a modifier *is* (:class:`Param`, :class:`Modifier`,
:func:`check_modifiers`); the strands a modifier works on are in
:mod:`~hairvtk.groom.modifiers.state`, the threads that share its blocks in
:mod:`~hairvtk.groom.modifiers.pool`, the stack that runs them in
:mod:`~hairvtk.groom.modifiers.stack`.
"""

from __future__ import annotations

import functools
import os
from pathlib import Path

import numpy as np

from ..._checks import _show, check_choice, check_float, check_int
from ..density_map import read_density_map, sample_density

#: ``{type: class}`` of every modifier, filled by :func:`register`.
MODIFIERS: dict = {}
#: Spawn key that separates the modifiers' generators from grow's own.
SEED_KEY = 13


def register(modifier_class):
    """Class decorator: make ``modifier_class`` a modifier type named by its ``kind``.

    Parameters
    ----------
    modifier_class : type
        A :class:`Modifier` subclass.

    Returns
    -------
    type
        ``modifier_class`` itself, now in :data:`MODIFIERS`.
    """
    MODIFIERS[modifier_class.kind] = modifier_class
    return modifier_class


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
        """``value`` validated, or an error naming ``name``.

        A map is a dict with ``map``, ``min`` and ``max``.

        Parameters
        ----------
        value : object
            The value given: a number, a name, a flag, or a map.
        name : str
            The parameter as the user spelled it (``"modifiers[1].radius"``), for the error.

        Returns
        -------
        object
            The value, converted (a float, an int, a bool, a name, or the checked map).

        Raises
        ------
        ValueError, TypeError
            One line naming ``name`` and the value.
        """
        if isinstance(value, dict):
            if not self.mappable:
                raise TypeError(f"{name} cannot be a map, got {_show(value)}")
            return check_map(value, name, self)
        if self.kind == "float":
            return check_float(value, name, minimum=self.minimum, maximum=self.maximum,
                               strict_minimum=self.strict_minimum,
                               strict_maximum=self.strict_maximum)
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
    """A texture-map value ``{"map": path, "min": a, "max": b}``, checked (the file must exist).

    Parameters
    ----------
    value : dict
        The map as given.
    name : str
        The parameter, for the error.
    param : Param
        The parameter the map stands for: its kind and range check ``min`` and ``max``.

    Returns
    -------
    dict
        ``{"map": str, "min": float, "max": float}``.
    """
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
    path = value["map"]
    grey = sample_density(_map_image(path, os.stat(path).st_mtime_ns), root_uv)
    return value["min"] + (value["max"] - value["min"]) * grey


def value_max(value) -> float:
    """The largest value a parameter takes (a map's larger end).

    Parameters
    ----------
    value : float or dict
        A parameter's value, or its checked map.

    Returns
    -------
    float
    """
    if isinstance(value, dict):
        return max(value["min"], value["max"])
    return float(value)


#: Bytes a strand a modifier takes over all strands when it works in place, block by
#: block: its values a strand (maps, draws, frames), float64.
PER_STRAND = 256


class Modifier:
    """Base class of the modifiers: keyword parameters checked against :attr:`PARAMS`.

    Subclasses set ``kind`` (the dict's ``type``), ``PARAMS`` (``{name:
    Param}``) and implement :meth:`apply` (and :meth:`points_needed` when
    they need more points along a strand than it has).

    Parameters
    ----------
    **values
        The parameters by name, each checked by its :class:`Param`; the ones
        not given take their defaults.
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
            raise ValueError(f"{name}.type must be one of {', '.join(MODIFIERS)}, "
                             f"got {_show(kind)}")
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

    def memory(self, sizes) -> tuple:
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
        """How many of the parameters are texture maps (each a value a strand).

        Returns
        -------
        int
        """
        return sum(isinstance(value, dict) for value in self.values.values())

    def apply(self, state, rng: np.random.Generator):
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
