"""The sweep specification: JSON in, validated, out as a list of tasks.

A spec is a JSON object::

    {
      "params": "fig13",                        # a preset, or {"preset": ..., field: value, ...}
      "grid": {"rest_angle_range": [0, 20, 40], "parts": [5, 10]},   # or "preset": [...]
      "random": {"n": 8, "ranges": {"length_range": [10, 60]}, "seed": 0},
      "seeds": 10,                              # or a list: [0, 1, 2]
      "render": {"window_size": [320, 240], "lod": "auto", "camera": "front"},
      "files": ["groom.hair", {"path": "scan.data", "base": "sphere", "scale": 10}],
      "reference": "fig13"                      # or {"params": ...} / {"file": ..., "scale": ...}
    }

Every key is optional, but a spec must ask for something (``params``,
``grid``, ``random`` or ``files``). The grid may sweep ``"preset"`` too
(``["fig11", "fig13", "fig15"]``: the paper's messy hair on the three bases);
each combination starts from its preset, then takes ``params``' own fields,
then the grid's other fields. The grid's combinations are crossed with
the random samples and the seeds; every combination of the grid is checked
here (a bad value is an error before any work), while random samples are
checked in their task, so one bad draw fails only its own row.

``reference`` names a groom every row is scored against with
:func:`hairvtk.stats.precision_recall` (the row's groom the candidate): a
preset, a parameters JSON file or a hair file by its suffix, or an object
``{"params": PRESET or {...}}`` or ``{"file": PATH, "scale": MM}``, with
optional ``"thresholds": [[mm, degrees], ...]``, ``"directed"`` and
``"spacing"`` (mm). Each row then gets the columns ``precision_2mm_20deg``,
``recall_...``, ``f1_...`` and ``strand_consistency_...`` per threshold. A
hair file without units (``.hair``, ``.data``, ...) takes ``"scale"``, its
millimetres per unit, as the reference or as an item of ``files``.
"""

from __future__ import annotations

import dataclasses
import hashlib
import inspect
import itertools
import json
import math
import numbers
import typing
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..groom.errors import ParamError
from ..groom.params import HairParams

#: Top-level keys a spec may have.
SPEC_KEYS = ("description", "params", "grid", "random", "seeds", "render", "files", "reference")
#: Keys of a ``reference`` object.
REFERENCE_KEYS = ("params", "file", "scale", "thresholds", "directed", "spacing")
#: Fields that cannot be swept by ``grid`` or ``random`` (``seeds`` sets the seed; the memory
#: limit is not a parameter of the groom).
UNSWEPT = ("seed", "max_memory")
#: Thumbnail options used unless the spec's ``render`` says otherwise.
RENDER_DEFAULTS = {"window_size": (320, 240), "lod": "auto"}
#: Most rows one spec may ask for.
MAX_ROWS = 1_000_000
#: ``hairvtk.view.render`` arguments that are not options.
_RENDER_POSITIONAL = ("groom", "filename")


class SpecError(ParamError):
    """A bad sweep spec; the message names the key and the value."""


@dataclass(frozen=True)
class Task:
    """One row of a sweep: a groom to grow (or a file to load), measured and maybe pictured.

    Parameters
    ----------
    key : str
        Hash of the groom's parameters and seed (or of the file's path and bytes).
    kind : {"groom", "file"}
    params : dict
        Every :class:`~hairvtk.HairParams` field (``kind="groom"``; random draws
        are not validated until the task runs), or the ``hairvtk.load``
        options (``kind="file"``).
    swept : dict
        The swept fields' values in this row.
    seed : int or None
    file : str or None
    index : int
        Position in the sweep's order (grid order, then random samples, then seeds).
    """

    key: str
    kind: str
    params: dict
    swept: dict
    seed: int | None
    file: str | None
    index: int


@dataclass(frozen=True)
class Spec:
    """A validated sweep spec (see :func:`validate_spec`).

    Parameters
    ----------
    base : hairvtk.HairParams or None
        The starting parameters, or None for a spec of files only.
    preset : str or None
        The preset ``params`` starts from.
    overrides : dict
        The fields ``params`` gives.
    grid : dict
        Field (or ``"preset"``) -> list of values.
    random : tuple or None
        ``(n, {field: (low, high, kind)}, seed)``, or None.
    seeds : tuple of int
        The seeds every combination is grown with.
    render : dict or None
        The thumbnail options, or None.
    files : tuple
        ``(path, load options)`` pairs.
    data : dict
        The spec as plain JSON.
    reference : dict or None, default: None
        The groom every row is scored against, and the scoring's options.
    """

    base: HairParams | None
    preset: str | None
    overrides: dict
    grid: dict
    random: tuple | None
    seeds: tuple
    render: dict | None
    files: tuple
    data: dict = field(repr=False)
    # the groom every row is scored against (see _reference), or None: in the docstring
    reference: dict | None = None

    @property
    def swept_fields(self) -> list[str]:
        """The grid's fields, then the random ranges' fields."""
        names = list(self.grid)
        if self.random is not None:
            names += [name for name in self.random[1] if name not in names]
        return names

    def tasks(self) -> list[Task]:
        """Every row, in the grid's order (the last field fastest), then samples, then seeds.

        Returns
        -------
        list of Task
        """
        tasks = []
        if self.base is not None:
            for combination, start in self._combinations():
                for seed in self.seeds:
                    params = {**start, **combination, "seed": seed}
                    params.pop("preset", None)
                    tasks.append(Task(key=_groom_key(params), kind="groom", params=params,
                                      swept=dict(combination), seed=seed, file=None,
                                      index=len(tasks)))
        for path, options in self.files:
            tasks.append(Task(key=_file_key(path, options), kind="file", params=dict(options),
                              swept={}, seed=None, file=str(path), index=len(tasks)))
        return tasks

    def params_for(self, combination: dict) -> HairParams:
        """The parameters of one grid combination (its preset, ``params``' fields, the grid's).

        Parameters
        ----------
        combination : dict
            One grid combination: field -> value.

        Returns
        -------
        hairvtk.HairParams
            Its parameters.
        """
        fields = {k: v for k, v in combination.items() if k != "preset"}
        if "preset" not in combination:
            return self.base.replace(**fields)
        return _start(combination["preset"], self.overrides).replace(**fields)

    def _combinations(self):
        """``(combination, starting parameters as a dict)`` per grid point and random sample."""
        names = list(self.grid)
        grid = []
        for values in itertools.product(*self.grid.values()):
            combination = dict(zip(names, values))
            params = self.params_for(combination).to_dict()
            # validated values (20 -> 20.0, modifiers with their defaults), so equal
            # parameters hash alike
            grid.append(({k: (v if k == "preset" else params[k])
                          for k, v in combination.items()}, params))
        if self.random is None:
            return grid
        n, ranges, seed = self.random
        rng = np.random.default_rng(seed)
        samples = []
        for _ in range(n):
            sample = {}
            for name, (low, high, kind) in ranges.items():
                if kind == "int":
                    sample[name] = int(rng.integers(low, high, endpoint=True))
                else:
                    sample[name] = float(rng.uniform(low, high))
            samples.append(sample)
        return [({**c, **s}, start) for c, start in grid for s in samples]


def _groom_key(params: dict) -> str:
    """Hash of a groom's parameters and seed (the memory limit left out: it changes no geometry).

    Examples
    --------
    >>> a = _groom_key({"parts": 5, "seed": 0, "max_memory": None})
    >>> a == _groom_key({"seed": 0, "parts": 5, "max_memory": 2e9}), len(a)
    (True, 16)
    """
    data = {k: v for k, v in params.items() if k != "max_memory"}
    text = json.dumps(data, sort_keys=True, default=str)
    return hashlib.sha256(("groom:" + text).encode()).hexdigest()[:16]


def _file_key(path, options=None) -> str:
    """Hash of a hair file's path, bytes and ``hairvtk.load`` options."""
    digest = hashlib.sha256(b"file:" + str(Path(path).resolve()).encode()
                            + json.dumps(options or {}, sort_keys=True, default=str).encode())
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()[:16]


# ---------------------------------------------------------------- validation


def load_spec(spec, *, name: str | None = None) -> Spec:
    """A :class:`Spec` from a path to a JSON file, a dictionary, or a :class:`Spec`.

    Relative paths in the spec (``files``, a preset file, a base mesh, a
    density map) are read relative to the spec file's folder.

    Parameters
    ----------
    spec : str, Path, dict or Spec
        The spec.
    name : str, optional
        How error messages name a dictionary spec (default: ``"spec"``; a file is named by
        its path).

    Returns
    -------
    Spec
    """
    if isinstance(spec, Spec):
        return spec
    if isinstance(spec, dict):
        return validate_spec(spec, name=name or "spec")
    if not isinstance(spec, (str, Path)):
        raise SpecError(f"spec must be a JSON file path or a dict, got {type(spec).__name__}")
    path = Path(spec)
    where = f"spec {str(path)!r}"
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        reason = getattr(error, "strerror", None) or type(error).__name__
        raise SpecError(f"{where} cannot be read ({reason})") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise SpecError(f"{where} is not valid JSON: {error.msg} at line {error.lineno} "
                        f"column {error.colno}") from None
    return validate_spec(data, name=where, folder=path.parent)


def validate_spec(data, *, name: str = "spec", folder=None) -> Spec:
    """Check a spec dictionary and return it as a :class:`Spec`.

    Parameters
    ----------
    data : dict
        The spec (see :mod:`hairvtk.sweep.spec`).
    name : str, default: "spec"
        How error messages name the spec.
    folder : str or Path, optional
        Folder that relative paths are read from (default: the current folder).

    Returns
    -------
    Spec

    Raises
    ------
    SpecError
        One line naming the key and the value.

    Examples
    --------
    >>> spec = validate_spec({"params": {"clusters": 2, "strands_per_cluster": 3},
    ...                       "grid": {"parts": [2, 4]}, "seeds": 3})
    >>> len(spec.tasks()), spec.swept_fields, spec.seeds
    (6, ['parts'], (0, 1, 2))
    >>> validate_spec({"grid": {"parts": [0]}})
    Traceback (most recent call last):
    ...
    hairvtk.sweep.spec.SpecError: spec: grid: parts=0: parts must be an integer >= 1, got 0
    """
    def fail(message):
        raise SpecError(f"{name}: {message}")

    if not isinstance(data, dict):
        fail(f"must be a JSON object, got {type(data).__name__}")
    unknown = [key for key in data if key not in SPEC_KEYS]
    if unknown:
        fail(f"unknown key {unknown[0]!r} (known: {', '.join(SPEC_KEYS)})")
    folder = Path(folder) if folder is not None else None
    if not any(key in data for key in ("params", "grid", "random", "files")):
        fail("asks for nothing: give 'params', 'grid', 'random' or 'files'")

    grooms = any(key in data for key in ("params", "grid", "random"))
    preset, overrides, base = _base(data.get("params", {}), folder, fail) if grooms else (
        None, {}, None)
    grid = _grid(data.get("grid", {}), base, overrides, folder, fail) if grooms else {}
    random = _random(data["random"], grid, fail) if "random" in data else None
    seeds = _seeds(data.get("seeds"), base, fail)
    render = _render(data["render"], fail) if "render" in data else None
    reference = _reference(data["reference"], folder, fail) if "reference" in data else None
    files = _files(data.get("files", []), folder, fail, scales=reference is not None)
    n_rows = (math.prod(len(v) for v in grid.values()) * (random[0] if random else 1)
              * len(seeds)) if grooms else 0
    if n_rows + len(files) > MAX_ROWS:
        fail(f"asks for {n_rows + len(files)} rows, over the limit of {MAX_ROWS}")
    if "description" in data and not isinstance(data["description"], str):
        fail(f"description must be a string, got {data['description']!r}")
    return Spec(base=base, preset=preset, overrides=overrides, grid=grid, random=random,
                seeds=seeds, render=render, files=files,
                data=json.loads(json.dumps(data)), reference=reference)


def _resolve(path, folder):
    path = Path(path)
    return path if folder is None or path.is_absolute() else folder / path


def _start(preset, overrides) -> HairParams:
    from ..groom.presets import load_preset

    return HairParams(**overrides) if preset is None else load_preset(preset, **overrides)


def _preset_path(preset, folder, where, fail) -> str:
    """A preset name as given, or a preset file resolved next to the spec."""
    from ..groom.presets import preset_names

    if not isinstance(preset, str) or not preset:
        fail(f"{where} must be a preset name or a JSON file, got {preset!r}")
    if preset not in preset_names():
        candidate = _resolve(preset, folder)
        if candidate.suffix == ".json" or candidate.is_file():
            return str(candidate)
    return preset


def _base(value, folder, fail) -> tuple:
    """``(preset, overrides, HairParams)`` from the spec's ``params``."""
    if isinstance(value, str):
        value = {"preset": value}
    if not isinstance(value, dict):
        fail(f"params must be a preset name or an object of HairParams fields, got {value!r}")
    fields = dict(value)
    preset = fields.pop("preset", None)
    from ..groom.params import BASES

    if isinstance(fields.get("base"), str) and fields["base"] not in BASES:
        fields["base"] = str(_resolve(fields["base"], folder))  # a mesh file next to the spec
    if isinstance(fields.get("density_map"), str):
        fields["density_map"] = str(_resolve(fields["density_map"], folder))
    known = [f.name for f in dataclasses.fields(HairParams)]
    unknown = [key for key in fields if key not in known]
    if unknown:
        fail(f"params: unknown field {unknown[0]!r} (known: preset, {', '.join(known)})")
    if preset is not None:
        preset = _preset_path(preset, folder, "params: preset", fail)
    try:
        return preset, fields, _start(preset, fields)
    except ParamError as error:
        fail(f"params: {error}")


def _field_kind(name) -> str:
    hint = typing.get_type_hints(HairParams)[name]
    args = set(typing.get_args(hint)) - {type(None)}
    hint = args.pop() if len(args) == 1 else hint
    return {int: "int", float: "float"}.get(hint, "str")


def _check_field(name, where, fail):
    known = [f.name for f in dataclasses.fields(HairParams)]
    if name in UNSWEPT:
        fail(f"{where}: {name!r} cannot be swept"
             + (" (use 'seeds')" if name == "seed" else ""))
    if name not in known:
        fail(f"{where}: unknown field {name!r} (known: "
             f"{', '.join(k for k in known if k not in UNSWEPT)})")


def _grid(value, base, overrides, folder, fail) -> dict:
    if not isinstance(value, dict):
        fail(f"grid must be an object of field -> list of values, got {value!r}")
    grid = {}
    for name, values in value.items():
        if name != "preset":
            _check_field(name, "grid", fail)
        if not isinstance(values, list) or not values:
            fail(f"grid: {name} must be a non-empty list of values, got {values!r}")
        if name == "preset":
            values = [_preset_path(v, folder, "grid: preset", fail) for v in values]
            for item in values:
                try:
                    _start(item, overrides)
                except ParamError as error:
                    fail(f"grid: preset={item!r}: {error}")
            if len(set(values)) != len(values):
                fail(f"grid: preset repeats a value, got {values!r}")
            grid[name] = values
            continue
        for item in values:
            try:
                base.replace(**{name: item})
            except ParamError as error:
                fail(f"grid: {name}={item!r}: {error}")
        normalized = [getattr(base.replace(**{name: item}), name) for item in values]
        if len(set(map(repr, normalized))) != len(normalized):
            fail(f"grid: {name} repeats a value, got {values!r}")
        grid[name] = list(values)
    for values in itertools.product(*grid.values()):
        combination = dict(zip(grid, values))
        fields = {k: v for k, v in combination.items() if k != "preset"}
        try:
            start = _start(combination["preset"], overrides) if "preset" in combination else base
            start.replace(**fields)
        except ParamError as error:
            text = ", ".join(f"{k}={v!r}" for k, v in combination.items())
            fail(f"grid: {text}: {error}")
    return grid


def _random(value, grid, fail) -> tuple:
    if not isinstance(value, dict):
        fail(f"random must be an object {{\"n\": N, \"ranges\": {{field: [lo, hi]}}}}, "
             f"got {value!r}")
    unknown = [key for key in value if key not in ("n", "ranges", "seed")]
    if unknown:
        fail(f"random: unknown key {unknown[0]!r} (known: n, ranges, seed)")
    n = value.get("n")
    if isinstance(n, bool) or not isinstance(n, numbers.Integral) or n < 1:
        fail(f"random: n must be an integer >= 1, got {n!r}")
    seed = value.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        fail(f"random: seed must be an integer >= 0, got {seed!r}")
    ranges = value.get("ranges")
    if not isinstance(ranges, dict) or not ranges:
        fail(f"random: ranges must be a non-empty object of field -> [lo, hi], got {ranges!r}")
    checked = {}
    for name, bounds in ranges.items():
        _check_field(name, "random.ranges", fail)
        if name in grid:
            fail(f"random.ranges: {name!r} is also in grid")
        kind = _field_kind(name)
        if kind == "str":
            fail(f"random.ranges: {name} is not numeric and cannot be drawn from a range")
        if (not isinstance(bounds, list) or len(bounds) != 2
                or not all(isinstance(b, numbers.Real) and not isinstance(b, bool)
                           and math.isfinite(b) for b in bounds) or bounds[0] > bounds[1]):
            fail(f"random.ranges: {name} must be [lo, hi] with finite lo <= hi, got {bounds!r}")
        if kind == "int" and not all(float(b).is_integer() for b in bounds):
            fail(f"random.ranges: {name} is an integer field, its bounds must be integers, "
                 f"got {bounds!r}")
        low, high = (int(b) for b in bounds) if kind == "int" else (float(b) for b in bounds)
        checked[name] = (low, high, kind)
    return int(n), checked, int(seed)


def _seeds(value, base, fail) -> tuple:
    if value is None:
        return (base.seed if base is not None else 0,)
    if isinstance(value, bool):
        fail(f"seeds must be a count >= 1 or a list of integers >= 0, got {value!r}")
    if isinstance(value, numbers.Integral):
        if value < 1:
            fail(f"seeds must be a count >= 1 or a list of integers >= 0, got {value!r}")
        return tuple(range(int(value)))
    if (not isinstance(value, list) or not value
            or not all(isinstance(s, numbers.Integral) and not isinstance(s, bool)
                       and 0 <= s < 2**63 for s in value)):
        fail(f"seeds must be a count >= 1 or a list of integers >= 0, got {value!r}")
    if len(set(value)) != len(value):
        fail(f"seeds repeats a seed, got {value!r}")
    return tuple(int(s) for s in value)


def default_render() -> dict:
    """The thumbnail options of a spec without ``render`` (:data:`RENDER_DEFAULTS`).

    Returns
    -------
    dict
    """
    return {**RENDER_DEFAULTS, "window_size": list(RENDER_DEFAULTS["window_size"])}


def render_options() -> list[str]:
    """The keyword options :func:`hairvtk.view.render` accepts (from its signature).

    Returns
    -------
    list of str
    """
    from ..view import render

    return [name for name, p in inspect.signature(render).parameters.items()
            if name not in _RENDER_POSITIONAL
            and p.kind in (p.KEYWORD_ONLY, p.POSITIONAL_OR_KEYWORD)]


def _render(value, fail) -> dict:
    if value is True:
        value = {}
    if not isinstance(value, dict):
        fail(f"render must be an object of hairvtk.view.render options, got {value!r}")
    known = render_options()
    unknown = [key for key in value if key not in known]
    if unknown:
        fail(f"render: unknown option {unknown[0]!r} (known: {', '.join(known)})")
    options = {**RENDER_DEFAULTS, **value}
    if options.get("engine", "vtk") != "vtk" or any(
            options.get(key) is not None for key in ("spp", "melanin", "variant")):
        from ..view import melanin, pbr  # numpy only until a picture is made

        try:
            pbr.check_engine(options.get("engine", "vtk"))
            if options.get("engine", "vtk") == "vtk":
                given = next(key for key in ("spp", "melanin", "variant") if options.get(key)
                             is not None)
                raise ValueError(f"{given} applies to engine 'mitsuba', not 'vtk'")
            pbr.check_spp(options.get("spp", pbr.DEFAULT_SPP))
            melanin.check_melanin(options.get("melanin"))
            pbr.check_variant(options.get("variant"))
            pbr.require()
        except ValueError as error:
            fail(f"render: {error}")
    from ..mesh.camera import WINDOW_LIMITS

    size = options["window_size"]
    low, high = WINDOW_LIMITS
    if (not isinstance(size, (list, tuple)) or len(size) != 2
            or not all(isinstance(v, numbers.Integral) and not isinstance(v, bool)
                       and low <= v <= high for v in size)):
        fail(f"render: window_size must be two integers [W, H] between {low} and {high}, "
             f"got {size!r}")
    options["window_size"] = [int(v) for v in size]
    from ..mesh.lod import LODS
    from ..view.camera import VIEWS

    if options["lod"] not in LODS:
        fail(f"render: lod must be one of {', '.join(LODS)}, got {options['lod']!r}")
    camera = options.get("camera")
    if isinstance(camera, str):
        if camera not in VIEWS:
            fail(f"render: camera must be one of {', '.join(VIEWS)} or [position, focal_point, "
                 f"up], got {camera!r}")
    elif camera is not None:
        try:
            ok = np.asarray(camera, dtype=float).shape == (3, 3)
        except (TypeError, ValueError):
            ok = False
        if not ok or not np.all(np.isfinite(np.asarray(camera, dtype=float))):
            fail(f"render: camera must be a view name or [position, focal_point, up] (three "
                 f"points), got {camera!r}")
    return options


def load_options() -> list[str]:
    """The keyword options ``hairvtk.load`` accepts (from its signature).

    Returns
    -------
    list of str
    """
    from ..io.load import load

    return [name for name, p in inspect.signature(load).parameters.items()
            if p.kind == p.KEYWORD_ONLY]


def _files(value, folder, fail, *, scales: bool = False) -> tuple:
    """``((path, load options), ...)`` from ``files``.

    ``files`` are paths, or ``{"path": ..., option: ...}`` (and ``"scale"``, kept with the options,
    when the spec has a reference).
    """
    if not isinstance(value, list):
        fail(f"files must be a list of hair file paths, got {value!r}")
    files = []
    for item in value:
        options = {}
        if isinstance(item, dict):
            options = dict(item)
            name = options.pop("path", None)
            known = load_options() + (["scale"] if scales else [])
            unknown = [key for key in options if key not in known]
            if unknown:
                fail(f"files: unknown option {unknown[0]!r} for {name!r} (known: path, "
                     f"{', '.join(known)}"
                     f"{'' if scales else '; scale, with a reference'})")
            if "scale" in options:
                options["scale"] = _scale(options["scale"], f"files: scale of {name!r}", fail)
            if isinstance(options.get("base"), str) and options["base"] not in (
                    "plane", "sphere", "torus"):
                options["base"] = str(_resolve(options["base"], folder))
        else:
            name = item
        if not isinstance(name, str) or not name:
            fail(f"files: each item must be a path or an object with 'path', got {item!r}")
        path = _resolve(name, folder)
        if not path.is_file():
            fail(f"files: no such file {name!r}")
        files.append((str(path), options))
    paths = [path for path, _ in files]
    if len(set(paths)) != len(paths):
        fail(f"files repeats a file, got {value!r}")
    return tuple(files)


def _scale(value, where, fail) -> float:
    if (isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value)
            or value <= 0):
        fail(f"{where} must be a number of millimetres per unit > 0, got {value!r}")
    return float(value)


def _reference(value, folder, fail) -> dict:
    """The ``reference`` as plain JSON.

    ``{"params": {every HairParams field}}`` or ``{"file": path, "scale": mm or None}``, with
    ``thresholds``, ``directed`` and ``spacing``.
    """
    from ..io.load import is_hair_file
    from ..stats.matching import DEFAULT_THRESHOLDS, SPACING, check_thresholds

    if isinstance(value, str):
        value = {"file": value} if is_hair_file(value) else {"params": value}
    if not isinstance(value, dict):
        fail(f"reference must be a preset, a parameters or hair file, or an object with "
             f"'params' or 'file', got {value!r}")
    unknown = [key for key in value if key not in REFERENCE_KEYS]
    if unknown:
        fail(f"reference: unknown key {unknown[0]!r} (known: {', '.join(REFERENCE_KEYS)})")
    if ("params" in value) == ("file" in value):
        fail(f"reference must have one of 'params' (a groom to grow) or 'file' (a hair file), "
             f"got {value!r}")
    result = {}
    if "params" in value:
        if "scale" in value:
            fail("reference: scale applies to a hair file; a grown groom is in centimetres")
        _, _, params = _base(value["params"], folder, lambda m: fail(f"reference: {m}"))
        result["params"] = params.to_dict()
    else:
        name = value["file"]
        if not isinstance(name, str) or not is_hair_file(name):
            fail(f"reference: file must be a hair file hairvtk reads, got {name!r}")
        path = _resolve(name, folder)
        if not path.is_file():
            fail(f"reference: no such file {name!r}")
        result["file"] = str(path)
        result["scale"] = (_scale(value["scale"], "reference: scale", fail)
                           if value.get("scale") is not None else None)
    try:
        thresholds = check_thresholds(value.get("thresholds", DEFAULT_THRESHOLDS),
                                      "reference: thresholds")
    except (TypeError, ValueError) as error:
        fail(str(error))
    directed = value.get("directed", False)
    if not isinstance(directed, bool):
        fail(f"reference: directed must be true or false, got {directed!r}")
    spacing = value.get("spacing", SPACING)
    if (isinstance(spacing, bool) or not isinstance(spacing, numbers.Real)
            or not math.isfinite(spacing) or spacing <= 0):
        fail(f"reference: spacing must be a number of millimetres > 0, got {spacing!r}")
    result.update(thresholds=[list(pair) for pair in thresholds], directed=directed,
                  spacing=float(spacing))
    return json.loads(json.dumps(result))
