"""What a user typed, as parameter values: the command line's and the web page's one reader.

Every function takes the text (or, from the web page, the value a browser
sent) and the name to show, and returns the value or raises
:class:`TextError`, whose message is one line naming the option and the
value: ``--parts must be an integer, got '2.5'``. The command line
(:mod:`hairvtk.cli`) reads its options through here and the web page
(:mod:`hairvtk.view.web`) checks a browser's values through here, so the two
accept and refuse the same things in the same words. Nothing here imports
VTK, pyvista or argparse; the names shown are the command line's
(``strands_per_cluster`` is ``--strands-per-cluster``).

Examples
--------
>>> param_changes({"parts": "1e1", "base_size": "none", "max_memory": "2G"})
{'parts': 10, 'base_size': None, 'max_memory': 2147483648.0}
>>> parse_color("#f80", "--color")
(1.0, 0.5333333333333333, 0.0)
>>> parse_color("#12345", "--color")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
hairvtk.values.TextError: --color must be a colour (a name, #rgb, #rrggbb, ...), got '#12345'
"""

from __future__ import annotations

import dataclasses
import math
import re
import typing

from .groom.params import HairParams

#: HairParams' field names, in order.
FIELDS = tuple(f.name for f in dataclasses.fields(HairParams))
#: Longest text read (a browser can send anything).
MAX_TEXT = 200
_UNITS = {"": 1, "k": 2**10, "m": 2**20, "g": 2**30, "t": 2**40}
_FIELD_PATTERN = re.compile(r"\b(" + "|".join(sorted((f for f in FIELDS if "_" in f), key=len,
                                                      reverse=True)) + r")\b")


class TextError(ValueError):
    """A value typed or sent that cannot be read; the message names the option and the value."""


def _show(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


# ---------------------------------------------------------------- names


def option_name(field: str) -> str:
    """``strands_per_cluster`` -> ``--strands-per-cluster``.

    Parameters
    ----------
    field : str
        A HairParams field.

    Returns
    -------
    str
        Its option.

    Examples
    --------
    >>> option_name("strands_per_cluster")
    '--strands-per-cluster'
    """
    return "--" + field.replace("_", "-")


def option_message(message: str, names=FIELDS) -> str:
    """A parameter's error message in the options' words (``parts`` -> ``--parts``).

    The first word is made an option if it is one of ``names``; every
    HairParams field with an underscore is renamed wherever it appears.

    Parameters
    ----------
    message : str
        An error message in the parameters' words.
    names : sequence of str, default: the HairParams fields
        The names made options when they start the message.

    Returns
    -------
    str
        The message in the options' words.

    Examples
    --------
    >>> option_message("minor_radius must be < base_size = 100.0, got 150.0")
    '--minor-radius must be < --base-size = 100.0, got 150.0'
    >>> option_message("color_spread must be <= 1.0, got 2.0", ("color_spread",))
    '--color-spread must be <= 1.0, got 2.0'
    """
    head, sep, rest = message.partition(" ")
    if head in names:
        message = option_name(head) + sep + rest
    return _FIELD_PATTERN.sub(lambda m: option_name(m.group(1)), message)


# ---------------------------------------------------------------- numbers


def _text(value, name: str, what: str) -> str:
    if not isinstance(value, str) or len(value) > MAX_TEXT:
        raise TextError(f"{name} must be {what}, got {_show(value)}")
    return value


def parse_int(text: str, name: str) -> int:
    """An integer from ``text`` (``"1e3"`` is an integer written as a float).

    Parameters
    ----------
    text : str
        What was typed.
    name : str
        The option's name, for the error.

    Returns
    -------
    int
        The integer.

    Raises
    ------
    TextError
        One line naming ``name`` and the text.

    Examples
    --------
    >>> parse_int("1e3", "--parts")
    1000
    >>> parse_int("2.5", "--parts")
    Traceback (most recent call last):
    ...
    hairvtk.values.TextError: --parts must be an integer, got '2.5'
    """
    text = _text(text, name, "an integer")
    try:
        return int(text.strip(), 10)
    except ValueError:
        pass
    try:
        value = float(text)
    except ValueError:
        value = None
    if value is not None and value.is_integer():
        return int(value)
    raise TextError(f"{name} must be an integer, got {text!r}")


def parse_float(text: str, name: str) -> float:
    """A number from ``text`` (``inf`` and ``nan`` are read: the parameter's check refuses them).

    Parameters
    ----------
    text : str
        What was typed.
    name : str
        The option's name, for the error.

    Returns
    -------
    float
        The number.

    Raises
    ------
    TextError
        One line naming ``name`` and the text.
    """
    text = _text(text, name, "a number")
    try:
        return float(text)
    except ValueError:
        raise TextError(f"{name} must be a number, got {text!r}") from None


def parse_vector(text: str, name: str) -> tuple:
    """Three finite numbers ``X,Y,Z`` from ``text`` (``--gravity 0,-981,0``).

    Parameters
    ----------
    text : str
        What was typed.
    name : str
        The option's name, for the error.

    Returns
    -------
    (float, float, float)
        The vector.

    Raises
    ------
    TextError
        One line naming ``name`` and the text.

    Examples
    --------
    >>> parse_vector("0,-9.8,0", "--gravity")
    (0.0, -9.8, 0.0)
    >>> parse_vector("1,2", "--wind")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    hairvtk.values.TextError: --wind must be three numbers X,Y,Z, got '1,2'
    """
    text = _text(text, name, "three numbers X,Y,Z")
    parts = text.split(",")
    try:
        values = tuple(float(part) for part in parts)
    except ValueError:
        values = ()
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise TextError(f"{name} must be three numbers X,Y,Z, got {text!r}")
    return values


def parse_bytes(text: str, name: str) -> float:
    """A number of bytes: ``8G``, ``512M``, ``1.5k``, ``2GiB`` (powers of 1024).

    Parameters
    ----------
    text : str
        What was typed.
    name : str
        The option's name, for the error.

    Returns
    -------
    float
        The bytes.

    Raises
    ------
    TextError
        One line naming ``name`` and the text.

    Examples
    --------
    >>> parse_bytes("512M", "--max-memory")
    536870912.0
    """
    text = _text(text, name, "a number of bytes (e.g. 8G, 512M)")
    match = re.fullmatch(r"\s*([-+0-9.eEinfatyINFATY]+)\s*([kKmMgGtT]?)(?:i?[bB])?\s*", text)
    if match is None:
        raise TextError(f"{name} must be a number of bytes (e.g. 8G, 512M), got {text!r}")
    return parse_float(match.group(1), name) * _UNITS[match.group(2).lower()]


# ---------------------------------------------------------------- HairParams fields


def field_kind(field: str) -> str:
    """``"int"``, ``"float"`` or ``"str"``: how a HairParams field is read from text.

    Parameters
    ----------
    field : str
        A HairParams field.

    Returns
    -------
    str
        ``"int"``, ``"float"`` or ``"str"``.
    """
    hint = typing.get_type_hints(HairParams)[field]
    args = set(typing.get_args(hint)) - {type(None)}
    base = args.pop() if args else hint
    return {int: "int", float: "float"}.get(base, "str")


def field_optional(field: str) -> bool:
    """Whether a HairParams field takes None (written ``none``).

    Parameters
    ----------
    field : str
        A HairParams field.

    Returns
    -------
    bool
        Whether ``none`` is one of its values.
    """
    return type(None) in typing.get_args(typing.get_type_hints(HairParams)[field])


def parse_field(field: str, text: str):
    """The value of HairParams field ``field`` written as ``text``; errors name its option.

    Parameters
    ----------
    field : str
        A HairParams field (not ``modifiers``: see :func:`parse_modifier`).
    text : str
        What was typed.

    Returns
    -------
    int, float, str or None
        The value, read as the field's kind (:func:`field_kind`).

    Raises
    ------
    TextError
        One line naming the field's option and the text.
    """
    if field not in FIELDS or field == "modifiers":
        raise TextError(f"unknown parameter {_show(field)}")
    name = option_name(field)
    if field_optional(field) and isinstance(text, str) and text.strip().lower() == "none":
        return None
    if field == "max_memory":
        return parse_bytes(text, name)
    kind = field_kind(field)
    if kind == "int":
        return parse_int(text, name)
    if kind == "float":
        return parse_float(text, name)
    return _text(text, name, "a word")


def param_changes(texts) -> dict:
    """HairParams field changes from ``{field: text}``; ``"modifiers"`` is a list of specs.

    The values are read, not checked against their ranges: that is
    ``HairParams``' own work (``params.replace(**changes)``).

    Parameters
    ----------
    texts : dict of str to str
        Field -> text; ``"modifiers"`` -> a list of ``TYPE:key=value,...`` texts (``none`` drops
        them).

    Returns
    -------
    dict
        Field -> value, for ``HairParams.replace``.
    """
    changes = {}
    for field, text in texts.items():
        if field == "modifiers":
            specs = [spec for spec in text if spec.strip().lower() != "none"]
            changes["modifiers"] = tuple(parse_modifier(spec) for spec in specs)
        else:
            changes[field] = parse_field(field, text)
    return changes


def parse_modifier(text: str) -> dict:
    """``TYPE:key=value,key=value`` as a checked modifier dict; errors name ``--modifier``.

    Values: numbers, ``true``/``false``, ``x/y/z`` (three numbers: a
    direction), ``map:IMAGE:MIN:MAX`` (a texture map), else a word.

    Parameters
    ----------
    text : str
        What was typed after ``--modifier``.

    Returns
    -------
    dict
        The modifier's spec: ``{"type": TYPE, key: value, ...}``, checked.

    Raises
    ------
    TextError
        One line naming ``--modifier``, the text and what is wrong.

    Examples
    --------
    >>> parse_modifier("curl:radius=2,frequency=0.1")["radius"]
    2.0
    """
    from .groom.modifiers import Modifier

    text = _text(text, "--modifier", "TYPE:KEY=VALUE,...")
    kind, _, rest = text.strip().partition(":")
    data = {"type": kind.strip()}
    for item in filter(None, (part.strip() for part in rest.split(","))):
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise TextError(f"--modifier {text!r}: expected key=value, got {item!r}")
        data[key.strip()] = _modifier_value(value.strip(), text)
    try:
        return Modifier.from_dict(data, name=data["type"] or "modifier").to_dict()
    except (TypeError, ValueError) as error:
        raise TextError(f"--modifier {text!r}: {error}") from None


def _modifier_value(value: str, text: str):
    if value.startswith("map:"):
        parts = value[4:].rsplit(":", 2)
        if len(parts) != 3:
            raise TextError(f"--modifier {text!r}: a map is map:IMAGE:MIN:MAX, got {value!r}")
        return {"map": parts[0], "min": parse_float(parts[1], "--modifier map MIN"),
                "max": parse_float(parts[2], "--modifier map MAX")}
    if value.lower() in ("true", "false"):
        return value.lower() == "true"
    if "/" in value:
        return [parse_float(v, f"--modifier {text!r}: a direction") for v in value.split("/")]
    try:
        return float(value)
    except ValueError:
        return value


# ---------------------------------------------------------------- pictures

#: What a colour may be written as (the message of a refused one).
COLOR_FORMS = "a name, #rgb, #rrggbb, or R,G,B with each from 0 to 1"


def parse_color(text, name: str) -> tuple:
    """RGB floats in [0, 1] from a colour written as text.

    A CSS or matplotlib colour name (``saddlebrown``, ``tab:brown``,
    ``xkcd:chestnut``; case, spaces and underscores do not matter), or one of
    pyvista's own names; ``#rgb`` or ``#rrggbb``; or an RGB triple
    ``R,G,B`` of numbers from 0 to 1. Values from 0 to 255 are not guessed
    (``1,1,1`` would be ambiguous): write them as ``#rrggbb``. Anything else,
    a five-digit hex among them, is refused naming ``name``.

    Parameters
    ----------
    text : str
        The colour as typed (anything else is refused).
    name : str
        The option's name, for the error.

    Returns
    -------
    (float, float, float)
        RGB, each in [0, 1].

    Raises
    ------
    TextError
        One line naming ``name`` and the text.

    Examples
    --------
    >>> parse_color("Saddle Brown", "--color")
    (0.5450980392156862, 0.27058823529411763, 0.07450980392156863)
    >>> parse_color("0.2, 0.3,0.4", "--color")
    (0.2, 0.3, 0.4)
    >>> parse_color("255,128,0", "--color")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    hairvtk.values.TextError: --color ... got '255,128,0'; 0-255 values are written '#ff8000'
    """
    refused = f"{name} must be a colour ({COLOR_FORMS}), got {_show(text)}"
    if not isinstance(text, str) or len(text) > MAX_TEXT:
        raise TextError(refused)
    value = text.strip()
    if value.startswith("#"):
        digits = value[1:]
        if len(digits) in (3, 6) and re.fullmatch(r"[0-9a-fA-F]+", digits):
            if len(digits) == 3:
                digits = "".join(2 * c for c in digits)
            return tuple(int(digits[i:i + 2], 16) / 255 for i in (0, 2, 4))
        raise TextError(refused)
    if "," in value:
        parts = [p.strip() for p in value.split(",")]
        try:
            rgb = tuple(float(p) for p in parts)
        except ValueError:
            raise TextError(refused) from None
        if len(rgb) != 3 or not all(math.isfinite(c) for c in rgb):
            raise TextError(refused)
        if not all(0.0 <= c <= 1.0 for c in rgb):
            if all(c.is_integer() and 0 <= c <= 255 for c in rgb):
                hint = "#" + "".join(f"{int(c):02x}" for c in rgb)
                raise TextError(f"{refused}; 0-255 values are written {hint!r}")
            raise TextError(refused)
        return rgb
    rgb = _named_color(value)
    if rgb is None:
        raise TextError(refused)
    return rgb


def _named_color(value: str):
    """A colour name's RGB (matplotlib's names, then pyvista's), or None."""
    from matplotlib.colors import get_named_colors_mapping, to_rgb

    names = get_named_colors_mapping()
    key = value.lower()
    squeezed = re.sub(r"[\s_-]", "", key)
    for candidate in (key, squeezed, " ".join(key.replace("_", " ").split())):
        if candidate in names:
            return tuple(float(c) for c in to_rgb(names[candidate]))
    if not squeezed.isalpha():
        return None
    from pyvista.plotting.colors import color_synonyms, hex_colors  # painters' names (brick, ...)

    table = {re.sub(r"[\s_-]", "", k.lower()): v for k, v in hex_colors.items()}
    synonyms = {re.sub(r"[\s_-]", "", k.lower()): re.sub(r"[\s_-]", "", v.lower())
                for k, v in color_synonyms.items()}
    squeezed = synonyms.get(squeezed, squeezed)
    if squeezed in table:
        return tuple(float(c) for c in to_rgb(table[squeezed]))
    return None


def parse_window_size(values, name: str = "--window-size") -> tuple[int, int]:
    """Two integers ``W H`` within :data:`hairvtk.mesh.camera.WINDOW_LIMITS`.

    Parameters
    ----------
    values : sequence of str
        ``W`` and ``H`` as typed.
    name : str, default: "--window-size"
        The option's name, for the error.

    Returns
    -------
    (int, int)
        The width and height.

    Raises
    ------
    TextError
        One line naming ``name`` and the values.

    Examples
    --------
    >>> parse_window_size(["320", "240"])
    (320, 240)
    """
    from .mesh.camera import WINDOW_LIMITS

    low, high = WINDOW_LIMITS
    values = [values] if isinstance(values, str) else list(values)
    text = " ".join(str(v) for v in values)
    try:
        size = tuple(int(v, 10) for v in values)
    except (TypeError, ValueError):
        size = None
    if size is None or len(size) != 2 or not all(low <= v <= high for v in size):
        raise TextError(f"{name} must be two integers W H between {low} and {high}, got {text!r}")
    return size


def parse_camera(values, name: str = "--camera"):
    """``AZIMUTH ELEVATION ZOOM`` as three floats, or one ``FILE.json`` (a camera file's path).

    Parameters
    ----------
    values : str or sequence of str
        Three numbers, or one path ending in ``.json``.
    name : str, default: "--camera"
        The option's name, for the error.

    Returns
    -------
    (float, float, float) or str
        The orbit ``(azimuth, elevation, zoom)``, or the camera file's path.

    Raises
    ------
    TextError
        One line naming ``name`` and the values.
    """
    values = [values] if isinstance(values, str) else list(values)
    text = " ".join(str(v) for v in values)
    if len(values) == 1 and str(values[0]).lower().endswith(".json"):
        return str(values[0])
    if len(values) == 3:
        return tuple(parse_float(v, name) for v in values)
    raise TextError(f"{name} must be AZIMUTH ELEVATION ZOOM (three numbers) or a FILE.json, "
                    f"got {text!r}")


def parse_choice(text, name: str, choices) -> str:
    """``text`` if it is one of ``choices``.

    Parameters
    ----------
    text : str
        What was typed.
    name : str
        The option's name, for the error.
    choices : sequence of str
        The values it may take.

    Returns
    -------
    str
        ``text``.

    Raises
    ------
    TextError
        One line naming ``name``, the choices and the text.
    """
    if not isinstance(text, str) or text not in choices:
        raise TextError(f"{name} must be one of {', '.join(choices)}, got {_show(text)}")
    return text


# ---------------------------------------------------------------- the memory guard


def check_memory(params: HairParams, *, output: str = "tubes") -> int:
    """The memory guard, in the options' words: the estimate, or :class:`TextError`.

    ``output`` is what the command makes of the groom (``"tubes"`` for a
    mesh or a picture, ``"curves"`` for a curve file), as for
    :func:`hairvtk.groom.memory.check_memory`. The message names the option
    that makes the groom large and how to raise the limit
    (``--max-memory``); the command line and the web page show it as it is.

    Parameters
    ----------
    params : hairvtk.HairParams
        The groom's parameters.
    output : str, default: "tubes"
        What the command makes of it (:data:`hairvtk.groom.memory.OUTPUTS`, or a curve file's
        suffix).

    Returns
    -------
    int
        The estimate, in bytes.

    Raises
    ------
    TextError
        The groom is over the limit: the option that makes it large, and how to raise the limit.
    """
    from .groom.errors import MemoryLimitError
    from .groom.memory import check_memory as guard
    from .groom.memory import largest_field

    try:
        return guard(params, output=output)
    except MemoryLimitError as error:
        need, limit = error.need, error.limit
        field = largest_field(params, output=output)
        made = (f" and {params.samples_along}x{params.samples_around} samples"
                if output == "tubes" and not params.modifiers else ", as curves,")
        raise TextError(
            f"{option_name(field)} {getattr(params, field)} makes the groom too large: "
            f"{params.n_strands} strands (--clusters {params.clusters} x --strands-per-cluster "
            f"{params.strands_per_cluster}) of {params.parts} parts{made} need about "
            f"{_gib(need)}, over the memory limit of {_gib(limit)}"
            f"{' (half the available memory)' if params.max_memory is None else ''}; lower "
            f"{option_name(field)}, or raise the limit with --max-memory BYTES "
            f"(e.g. --max-memory {max(1, int(need / 2**30) + 1)}G)") from None


def _gib(n_bytes: float) -> str:
    return f"{n_bytes / 2**30:.3g} GiB"



def control_value(value, kind: str, name: str, *, integer: bool = False, choices=()):
    """A page's value for a control of ``kind``, read as the command line reads its options.

    Parameters
    ----------
    value : object
    kind : {"slider", "toggle", "choice", "color"}
        A number or its text (``"1e1"``, as ``--parts 1e1``); ``True`` or ``False``; one
        of ``choices``; a colour :func:`parse_color` reads, a palette of ``choices`` or "".
    name : str
        What the messages call it (``--parts``, or the control's name).
    integer : bool, default: False
    choices : sequence of str, default: ()

    Returns
    -------
    int, float, bool, str or None
    """
    if kind == "slider":
        if isinstance(value, bool) or not isinstance(value, (int, float, str)) \
                or (isinstance(value, str) and len(value) > MAX_TEXT):
            raise TextError(f"{name} must be a number, got {_show(value)}")
        return (parse_int if integer else parse_float)(
            value if isinstance(value, str) else repr(value), name)
    if kind == "toggle":
        if not isinstance(value, bool):
            raise TextError(f"{name} must be true or false, got {_show(value)}")
        return value
    if kind == "choice":
        return parse_choice(value, name, choices)
    if isinstance(value, str) and (value.strip().lower() in choices or not value.strip()):
        return value.strip() or None  # a palette's name, or none: the groom's own colour
    parse_color(value, name)
    return value.strip()
