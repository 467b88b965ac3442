"""Small validators shared by every public entry point.

Each raises a built-in error whose message names the parameter and the value,
for instance ``parts must be an integer >= 1, got 0``.
"""

from __future__ import annotations

import math
import numbers

import numpy as np


def _show(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def check_int(value, name: str, *, minimum: int | None = None, maximum: int | None = None) -> int:
    """Return ``value`` as an ``int`` or raise naming ``name``.

    Integral floats (``3.0``) are accepted; booleans are not.

    Examples
    --------
    >>> check_int(3.0, "parts", minimum=1)
    3
    >>> check_int(0, "parts", minimum=1)
    Traceback (most recent call last):
    ...
    ValueError: parts must be an integer >= 1, got 0
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        if isinstance(value, float) and value.is_integer() and math.isfinite(value):
            value = int(value)
        else:
            raise TypeError(f"{name} must be an integer, got {_show(value)}")
    value = int(value)
    if minimum is not None and value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value}")
    if maximum is not None and value > maximum:
        raise ValueError(f"{name} must be an integer <= {maximum}, got {value}")
    return value


def check_float(value, name: str, *, minimum: float | None = None, maximum: float | None = None,
                strict_minimum: bool = False, strict_maximum: bool = False) -> float:
    """Return ``value`` as a finite ``float`` or raise naming ``name``.

    Examples
    --------
    >>> check_float(2, "radius", minimum=0.0, strict_minimum=True)
    2.0
    >>> check_float(float("nan"), "radius")
    Traceback (most recent call last):
    ...
    ValueError: radius must be finite, got nan
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a number, got {_show(value)}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value}")
    if minimum is not None:
        if strict_minimum and value <= minimum:
            raise ValueError(f"{name} must be > {minimum}, got {value}")
        if not strict_minimum and value < minimum:
            raise ValueError(f"{name} must be >= {minimum}, got {value}")
    if maximum is not None:
        if strict_maximum and value >= maximum:
            raise ValueError(f"{name} must be < {maximum}, got {value}")
        if not strict_maximum and value > maximum:
            raise ValueError(f"{name} must be <= {maximum}, got {value}")
    return value


def check_bool(value, name: str) -> bool:
    """Return ``value`` as a ``bool`` if it is one (numpy's too) or raise naming ``name``.

    Examples
    --------
    >>> check_bool(True, "wireframe")
    True
    >>> check_bool(1, "wireframe")
    Traceback (most recent call last):
    ...
    TypeError: wireframe must be True or False, got 1
    """
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, got {_show(value)}")
    return bool(value)


def check_choice(value, name: str, choices) -> str:
    """Return ``value`` if it is one of ``choices`` or raise naming ``name``.

    Examples
    --------
    >>> check_choice("messy", "style", ("messy", "combed"))
    'messy'
    >>> check_choice("wavy", "style", ("messy", "combed"))
    Traceback (most recent call last):
    ...
    ValueError: style must be one of 'messy', 'combed', got 'wavy'
    """
    if not isinstance(value, str) or value not in choices:
        listed = ", ".join(repr(c) for c in choices)
        raise ValueError(f"{name} must be one of {listed}, got {_show(value)}")
    return value


def check_array(value, name: str, *, ndim: int | None = None, shape: tuple | None = None,
                dtype=float) -> np.ndarray:
    """Convert to a finite ndarray of ``dtype`` and check its shape.

    ``shape`` may hold ``None`` for axes of any length.

    Examples
    --------
    >>> check_array([[0, 1, 2]], "points", shape=(None, 3))
    array([[0., 1., 2.]])
    >>> check_array([0, float("inf")], "weights")
    Traceback (most recent call last):
    ...
    ValueError: weights must be finite (no NaN or inf), got inf
    """
    try:
        array = np.asarray(value, dtype=dtype)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be an array of numbers, got {_show(value)}") from None
    if ndim is not None and array.ndim != ndim:
        raise ValueError(f"{name} must have {ndim} dimension(s), got shape {array.shape}")
    if shape is not None:
        if array.ndim != len(shape) or any(
            want is not None and have != want for have, want in zip(array.shape, shape)
        ):
            want_text = "(" + ", ".join("any" if s is None else str(s) for s in shape) + ")"
            raise ValueError(f"{name} must have shape {want_text}, got {array.shape}")
    if array.dtype.kind == "f" and not np.all(np.isfinite(array)):
        bad = array[~np.isfinite(array)].flat[0]
        raise ValueError(f"{name} must be finite (no NaN or inf), got {bad}")
    return array
