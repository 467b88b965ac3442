"""Named parameter sets: the paper's Figures 11-16 and grooms made of modifiers.

The bundled presets are JSON files of the package (``hairvtk/groom/data/``,
package data in ``setup.cfg``), found through :mod:`importlib.resources`
wherever hairvtk is installed. A preset file is JSON, either
``{"description": ..., "params": {...}}`` or a bare object of
:class:`~hairvtk.groom.params.HairParams` fields.
"""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path

from .errors import ParamError
from .params import HairParams


def preset_dir():
    """The folder holding the bundled presets (an :mod:`importlib.resources` traversable).

    Returns
    -------
    importlib.resources.abc.Traversable
        ``hairvtk/groom/data``, in a source checkout or an installed package.
    """
    return resources.files(__package__) / "data"


def preset_names() -> list[str]:
    """Names of the bundled presets, e.g. ``["fig11", ..., "fig16"]``.

    Returns
    -------
    list of str
        The names, sorted, each usable in :func:`load_preset` and
        :func:`describe_preset`.

    Examples
    --------
    >>> names = preset_names()
    >>> [name for name in names if name.startswith("fig")], names == sorted(names)
    (['fig11', 'fig12', 'fig13', 'fig14', 'fig15', 'fig16'], True)
    """
    return sorted(p.name[:-len(".json")] for p in preset_dir().iterdir()
                  if p.name.endswith(".json"))


def read_preset_file(path) -> tuple[dict, str]:
    """``(fields, description)`` from a preset JSON file.

    Parameters
    ----------
    path : str, Path or importlib.resources.abc.Traversable
        A JSON file, or a bundled preset's traversable (``preset_dir() / "fig13.json"``).

    Returns
    -------
    fields : dict
        The :class:`~hairvtk.groom.params.HairParams` fields, as written (not validated).
    description : str
        The file's ``"description"``, or ``""`` for a bare object of fields.

    Raises
    ------
    ParamError
        If the file cannot be read, is not valid JSON, does not hold a JSON
        object, or its ``"params"`` is not an object.
    """
    path = path if hasattr(path, "read_text") else Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise ParamError(f"preset file cannot be read: {str(path)!r} "
                         f"({type(error).__name__})") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise ParamError(f"preset file {str(path)!r} is not valid JSON: {error.msg} "
                         f"at line {error.lineno}") from None
    if not isinstance(data, dict):
        raise ParamError(f"preset file {str(path)!r} must hold a JSON object, "
                         f"got {type(data).__name__}")
    if "params" in data:
        fields, description = data["params"], str(data.get("description", ""))
    else:
        fields, description = data, ""
    if not isinstance(fields, dict):
        raise ParamError(f"preset file {str(path)!r}: 'params' must be an object")
    return fields, description


def load_preset(name_or_path, **changes) -> HairParams:
    """A preset by name (``"fig13"``) or JSON file path, with optional field changes.

    Parameters
    ----------
    name_or_path : str or Path
        A bundled preset's name (:func:`preset_names`), or a JSON file: the fields,
        or ``{"params": fields, "description": text}``.
    **changes
        Fields to change from the preset's (e.g. ``clusters=10``).

    Returns
    -------
    HairParams
        The preset's fields with ``changes`` applied, validated.

    Raises
    ------
    ParamError
        For an unknown preset, a file that cannot be read or is not such JSON, or
        fields that do not validate.

    Examples
    --------
    >>> p = load_preset("fig13")
    >>> p.base, p.style, p.clusters, p.strands_per_cluster
    ('sphere', 'messy', 100, 50)
    """
    if not isinstance(name_or_path, (str, Path)):
        raise ParamError(f"preset must be a name or a JSON file path, got {name_or_path!r}")
    candidate = Path(name_or_path)
    if candidate.suffix.lower() == ".json" or candidate.is_file():
        path = candidate
        if not path.is_file():
            raise ParamError(f"preset file does not exist: {str(name_or_path)!r}")
    else:
        path = preset_dir() / f"{name_or_path}.json"
        if str(name_or_path) not in preset_names():
            raise ParamError(f"unknown preset {str(name_or_path)!r} "
                             f"(known: {', '.join(preset_names())})")
    fields, _ = read_preset_file(path)
    fields = {**fields, **changes}
    return HairParams.from_dict(fields)


def describe_preset(name: str) -> str:
    """The description stored with a bundled preset.

    Parameters
    ----------
    name : str
        A bundled preset's name (:func:`preset_names`).

    Returns
    -------
    str
        Its ``"description"`` (``""`` when it has none).

    Raises
    ------
    ParamError
        If there is no bundled preset of that name (its file cannot be read).

    Examples
    --------
    >>> describe_preset("fig13")[:40]
    'Figure 13: Messy hair on a sphere with 5'
    """
    return read_preset_file(preset_dir() / f"{name}.json")[1]
