"""The ``hairvtk`` command line: ``render``, ``show``, ``export``, ``stats``, ``figures``.

Every :class:`~hairvtk.groom.params.HairParams` field is an option of the groom
commands, generated from the dataclass (``strands_per_cluster`` is
``--strands-per-cluster``) with the help text of its docstring. Options given
override the ``--preset`` (by default ``fig13``, the paper's Figure 13).

Bad input never gives a traceback: one line on stderr naming the option and
the value, exit status 2, and no output file (parameters, output paths and
the memory estimate are checked before any work; every file is written
atomically). Ctrl-C exits with status 130 and leaves no partial file.

Examples
--------
>>> main(["stats", "--preset", "none", "--clusters", "2", "--strands-per-cluster", "3",
...       "--parts", "2", "--json"])  # doctest: +ELLIPSIS
{
  "base": "plane",
...
0
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import re
import sys
import typing

from .groom.params import BASES, LENGTH_SCALES, RINGS, ROOTS, STYLES, TWISTS, HairParams, ParamError
from .mesh.lod import LODS, WINDOW_LIMITS
from .view.options import COLOR_BY, DEFAULT_WINDOW, NO_DISPLAY, has_display

PROG = "hairvtk"
DEFAULT_PRESET = "fig13"
CHOICES = {"style": STYLES, "twist": TWISTS, "rings": RINGS, "roots": ROOTS,
           "length_scale": LENGTH_SCALES}
METAVARS = {"base": "{" + ",".join(BASES) + ",FILE}", "density_map": "IMAGE", "max_memory": "BYTES",
            "seed": "N"}
_UNITS = {"": 1, "k": 2**10, "m": 2**20, "g": 2**30, "t": 2**40}


class CommandError(Exception):
    """Bad command-line input: printed as one line, exit status 2."""


def option_name(field: str) -> str:
    """``strands_per_cluster`` -> ``--strands-per-cluster``."""
    return "--" + field.replace("_", "-")


FIELDS = [f.name for f in dataclasses.fields(HairParams)]
_FIELD_PATTERN = re.compile(r"\b(" + "|".join(sorted((f for f in FIELDS if "_" in f), key=len,
                                                      reverse=True)) + r")\b")


def option_message(message: str) -> str:
    """A :class:`ParamError` message in the command line's words (``parts`` -> ``--parts``)."""
    head, sep, rest = message.partition(" ")
    if head in FIELDS:
        message = option_name(head) + sep + rest
    return _FIELD_PATTERN.sub(lambda m: option_name(m.group(1)), message)


# ---------------------------------------------------------------- HairParams as options


def _field_docs() -> dict:
    """``{field: (type text, description)}`` from HairParams' numpydoc ``Parameters``."""
    doc = HairParams.__doc__ or ""
    section = doc.split("----------", 1)[-1]
    docs, names, lines = {}, [], []

    def flush():
        for name in names:
            docs[name] = " ".join(lines)

    for line in section.splitlines():
        stripped = line.strip()
        if not stripped:
            continue
        indent = len(line) - len(line.lstrip())
        if indent <= 4 and " : " in stripped:
            flush()
            head, _ = stripped.split(" : ", 1)
            names, lines = [n.strip() for n in head.split(",")], []
        elif names:
            lines.append(stripped)
    flush()
    return docs


def _kind(field) -> str:
    hints = typing.get_type_hints(HairParams)
    hint = hints[field.name]
    args = set(typing.get_args(hint)) - {type(None)}
    base = args.pop() if args else hint
    return {int: "int", float: "float"}.get(base, "str")


def _optional(field) -> bool:
    return type(None) in typing.get_args(typing.get_type_hints(HairParams)[field.name])


def add_param_options(parser: argparse.ArgumentParser) -> None:
    """One option per HairParams field, plus ``--preset``."""
    group = parser.add_argument_group(
        "hair parameters",
        f"The groom, in the paper's words. Options given override the preset's values "
        f"(--preset, default {DEFAULT_PRESET}: the paper's Figure 13).")
    group.add_argument("--preset", default=DEFAULT_PRESET, metavar="NAME|FILE.json",
                       help="start from a bundled preset (fig11 ... fig16), a preset JSON file, "
                            "or 'none' for HairParams' defaults (default: %(default)s)")
    docs = _field_docs()
    for field in dataclasses.fields(HairParams):
        if field.name == "modifiers":  # --modifier, below
            continue
        kind = _kind(field)
        description = docs.get(field.name, "")
        default = field.default
        text = f"{description} [default without a preset: {default!r}]"
        if _optional(field):
            text += "; 'none' unsets it"
        if field.name == "max_memory":
            text += "; suffixes K, M, G, T (powers of 1024), e.g. 8G"
        if field.name in CHOICES:
            metavar = "{" + ",".join(CHOICES[field.name]) + "}"
        else:
            metavar = METAVARS.get(field.name, {"int": "N", "float": "X"}.get(kind, "TEXT"))
        group.add_argument(option_name(field.name), dest=field.name, default=argparse.SUPPRESS,
                           metavar=metavar, help=text.replace("%", "%%"))
    group.add_argument("--modifier", "--modifiers", dest="modifier_specs", action="append",
                       default=argparse.SUPPRESS,
                       metavar="TYPE:KEY=VALUE,...",
                       help="a modifier of the stack, repeatable, applied in order (they replace "
                            "the preset's; 'none' for no stack): TYPE one of "
                            "interpolate, clump, curl, frizz, cut, gravity; a VALUE is a number, "
                            "true/false, a word, x/y/z for a direction, or map:IMAGE:MIN:MAX for a "
                            "texture map, e.g. curl:radius=2,frequency=0.1")


def _parse_int(text: str, option: str) -> int:
    try:
        return int(text.strip(), 10)
    except ValueError:
        pass
    try:  # "1e3" is an integer written as a float
        value = float(text)
    except ValueError:
        value = None
    if value is not None and value.is_integer():
        return int(value)
    raise CommandError(f"{option} must be an integer, got {text!r}")


def _parse_float(text: str, option: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise CommandError(f"{option} must be a number, got {text!r}") from None


def _parse_bytes(text: str, option: str) -> float:
    match = re.fullmatch(r"\s*([-+0-9.eEinfatyINFATY]+)\s*([kKmMgGtT]?)(?:i?[bB])?\s*", text)
    if match is None:
        raise CommandError(f"{option} must be a number of bytes (e.g. 8G, 512M), got {text!r}")
    return _parse_float(match.group(1), option) * _UNITS[match.group(2).lower()]


def parse_modifier(text: str) -> dict:
    """``TYPE:key=value,key=value`` as a modifier dict (checked); errors name ``--modifier`` and the text.

    Values: numbers, ``true``/``false``, ``x/y/z`` (three numbers: a
    direction), ``map:IMAGE:MIN:MAX`` (a texture map), else a word.

    Examples
    --------
    >>> parse_modifier("curl:radius=2,frequency=0.1")["radius"]
    2.0
    """
    from .groom.modifiers import Modifier

    kind, _, rest = text.strip().partition(":")
    data = {"type": kind.strip()}
    for item in filter(None, (part.strip() for part in rest.split(","))):
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise CommandError(f"--modifier {text!r}: expected key=value, got {item!r}")
        data[key.strip()] = _modifier_value(value.strip(), text)
    try:
        return Modifier.from_dict(data, name=data["type"] or "modifier").to_dict()
    except (TypeError, ValueError) as error:
        raise CommandError(f"--modifier {text!r}: {error}") from None


def _modifier_value(value: str, text: str):
    if value.startswith("map:"):
        parts = value[4:].rsplit(":", 2)
        if len(parts) != 3:
            raise CommandError(f"--modifier {text!r}: a map is map:IMAGE:MIN:MAX, got {value!r}")
        return {"map": parts[0], "min": _parse_float(parts[1], "--modifier map MIN"),
                "max": _parse_float(parts[2], "--modifier map MAX")}
    if value.lower() in ("true", "false"):
        return value.lower() == "true"
    if "/" in value:
        return [_parse_float(v, f"--modifier {text!r}: a direction") for v in value.split("/")]
    try:
        return float(value)
    except ValueError:
        return value


def param_changes(namespace) -> dict:
    """The HairParams fields given on the command line, converted from text."""
    changes = {}
    specs = getattr(namespace, "modifier_specs", None)
    if specs is not None:
        specs = [spec for spec in specs if spec.strip().lower() != "none"]
        changes["modifiers"] = tuple(parse_modifier(spec) for spec in specs)
    for field in dataclasses.fields(HairParams):
        if not hasattr(namespace, field.name):
            continue
        text = getattr(namespace, field.name)
        option = option_name(field.name)
        if _optional(field) and text.strip().lower() == "none":
            changes[field.name] = None
        elif field.name == "max_memory":
            changes[field.name] = _parse_bytes(text, option)
        elif _kind(field) == "int":
            changes[field.name] = _parse_int(text, option)
        elif _kind(field) == "float":
            changes[field.name] = _parse_float(text, option)
        else:
            changes[field.name] = text
    return changes


def build_params(namespace) -> HairParams:
    """HairParams from ``--preset`` and the field options; errors name the option."""
    changes = param_changes(namespace)
    preset = namespace.preset
    if preset.strip().lower() == "none":
        start = HairParams()
    else:
        from .groom.presets import load_preset

        try:
            start = load_preset(preset)
        except ParamError as error:
            text = str(error)
            where = "--preset" if repr(preset) in text or preset in text else f"--preset {preset!r}"
            raise CommandError(f"{where}: {text}") from None
    try:
        return start.replace(**changes)
    except ParamError as error:
        raise CommandError(option_message(str(error))) from None


def check_memory(params: HairParams) -> int:
    """The memory guard, before any work, with the options to change in the message."""
    from .groom.memory import MemoryLimitError, check_memory as guard, largest_field

    try:
        return guard(params)
    except MemoryLimitError as error:
        need, limit = error.need, error.limit
        field = largest_field(params)
        raise CommandError(
            f"{option_name(field)} {getattr(params, field)} makes the groom too large: "
            f"{params.n_strands} strands (--clusters {params.clusters} x --strands-per-cluster "
            f"{params.strands_per_cluster}) of {params.parts} parts and "
            f"{params.samples_along}x{params.samples_around} samples need about {_gib(need)}, over "
            f"the memory limit of {_gib(limit)}"
            f"{' (half the available memory)' if params.max_memory is None else ''}; lower "
            f"{option_name(field)}, or raise the limit with --max-memory BYTES "
            f"(e.g. --max-memory {max(1, int(need / 2**30) + 1)}G)") from None


def _gib(n_bytes: float) -> str:
    return f"{n_bytes / 2**30:.3g} GiB"


def window_size(values) -> tuple[int, int]:
    """``--window-size W H`` as two integers within :data:`WINDOW_LIMITS`."""
    if values is None:
        return DEFAULT_WINDOW
    low, high = WINDOW_LIMITS
    text = " ".join(values)
    try:
        size = tuple(int(v, 10) for v in values)
    except ValueError:
        size = None
    if size is None or len(size) != 2 or not all(low <= v <= high for v in size):
        raise CommandError(f"--window-size must be two integers W H between {low} and {high}, "
                           f"got {text!r}")
    return size


def output_path(path: str, suffixes, option: str = "--output"):
    """Check an output path before any work (suffix, existing writable folder)."""
    from .io import OutputError, check_output_path

    try:
        return check_output_path(path, suffixes=suffixes, name=option)
    except OutputError as error:
        raise CommandError(str(error)) from None


# ---------------------------------------------------------------- the parser


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors raised as :class:`CommandError`."""

    def error(self, message):
        raise CommandError(f"{message} (see '{self.prog} --help')")


def _formatter(prog):
    return argparse.HelpFormatter(prog, max_help_position=34, width=100)


def build_parser() -> argparse.ArgumentParser:
    """The ``hairvtk`` argument parser."""
    from . import __version__

    parser = _Parser(prog=PROG, formatter_class=_formatter,
                     description="Hair and fur as twisted NURBS cylinders (Sokol, 'Modeling Hair "
                                 "and Fur with NURBS'), on VTK and pyvista.",
                     epilog="Run 'hairvtk COMMAND --help' for a command's options. Quick start: "
                            "hairvtk render --preset fig13 -o fig13.png")
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    def command(name, help_text, description):
        return commands.add_parser(name, help=help_text, description=description,
                                   formatter_class=_formatter)

    render = command("render", "render a groom to a PNG file (off-screen)",
                     "Grow a groom and render it off-screen to a PNG file, with the parameters "
                     "in the PNG's text metadata (hairvtk:params).")
    render.add_argument("-o", "--output", required=True, metavar="FILE.png",
                        help="the PNG file to write")
    _add_window(render)
    _add_lod(render)
    render.add_argument("--color-by", choices=COLOR_BY, default=None,
                        help="colour the hair by a point array instead of a hair colour")
    render.add_argument("--wireframe", action="store_true",
                        help="draw the strands as wireframe (the paper's Figure 2a)")
    render.add_argument("--no-base", action="store_true", help="do not draw the base surface")
    add_view_options(render)
    add_param_options(render)
    add_file_argument(render)

    show = command("show", "open the interactive window (the paper's Figure 17)",
                   "Open the interactive window: sliders for the rest angle range, parts, length "
                   "range, strands per cluster and clusters; toggles for messy/combed and "
                   "wireframe/smooth, the base; 's' saves a screenshot. Needs a display.")
    show.add_argument("--screenshot", metavar="FILE.png", default=None,
                      help="render the window once with its widgets, save it to FILE.png and exit")
    _add_window(show)
    _add_lod(show, default="auto")  # the window redraws on every move: auto by default
    add_view_options(show)
    add_param_options(show)
    add_file_argument(show)

    export = command("export",
                     "write a groom to a mesh file (.vtp .vtk .ply .obj .stl .gltf .hair)",
                     "Grow a groom and write it to a mesh file; the format follows the suffix: "
                     ".vtp (every point array and the parameters kept), .vtk, .ply, .obj, .stl, "
                     ".gltf, or .hair (Cem Yuksel's HAIR format: the strands' centrelines).")
    export.add_argument("-o", "--output", required=True, metavar="FILE",
                        help="the file to write (.vtp, .vtk, .ply, .obj, .stl, .gltf or .hair)")
    export.add_argument("--centerlines", action="store_true",
                        help="write the strands' centre curves as polylines instead of their "
                             "surfaces (.vtp, .vtk, .obj, .gltf)")
    export.add_argument("--with-base", action="store_true",
                        help="add the base surface to the mesh (.vtp .vtk .ply .obj .stl .gltf)")
    add_param_options(export)
    add_file_argument(export)

    from .stats.summary import keys_help  # numpy and scipy only: no VTK for --help

    stats = commands.add_parser(
        "stats", help="print length, curl, alignment, density and twist statistics of a groom",
        description="Grow a groom, or read a hair FILE, and print its statistics as a table, or "
                    "as JSON with --json;\ntwo FILEs (or a FILE and a preset) side by side.",
        epilog=keys_help(width=100),
        formatter_class=lambda prog: argparse.RawDescriptionHelpFormatter(
            prog, max_help_position=34, width=100))
    stats.add_argument("--json", action="store_true", help="print JSON instead of a table")
    add_param_options(stats)
    add_file_argument(stats, stats=True)
    add_convert_command(commands, _formatter)

    figures = command("figures", "regenerate the paper's figures into a folder",
                      "Regenerate the paper's figures (fig01 ... fig16, and fig17 when a display "
                      "is available) with a manifest.json of their captions, parameters, seeds "
                      "and times. Figures whose inputs have not changed are skipped.")
    figures.add_argument("--outdir", required=True, metavar="DIR",
                         help="folder for the PNG files and manifest.json (made if missing)")
    figures.add_argument("--force", action="store_true", help="redo figures that are up to date")
    figures.add_argument("--only", nargs="+", metavar="NAME", default=None,
                         help="only these figures (e.g. --only fig01 fig13)")
    _add_window(figures)
    add_view_options(figures)
    add_sweep_command(command)
    add_serve_command(commands, _formatter)
    return parser


def _add_window(parser):
    parser.add_argument("--window-size", nargs=2, metavar=("W", "H"), default=None,
                        help=f"image size in pixels (default: {DEFAULT_WINDOW[0]} "
                             f"{DEFAULT_WINDOW[1]})")


def add_view_options(parser):
    """The picture options: colours, shading and the camera (:func:`view_options` reads them)."""
    group = parser.add_argument_group(
        "picture", "How the hair looks (see hairvtk.view.look) and where the camera is.")
    group.add_argument("--color", default=None, metavar="COLOR|PALETTE",
                       help="hair colour at the root: a name, #rrggbb, or a palette "
                            "(brown, dark_brown, black, blonde, auburn, ginger, grey) that also "
                            "sets the tip (default: #7b4a2a)")
    group.add_argument("--tip-color", default=None, metavar="COLOR",
                       help="hair colour at the tip (default: the palette's, or the root colour "
                            "lighter)")
    group.add_argument("--color-spread", default=None, metavar="X",
                       help="per-strand variation of value and hue, 0 to 1 (default: 0.12 for "
                            "hair shading, 0 for phong)")
    group.add_argument("--base-color", default=None, metavar="COLOR",
                       help="colour of the base (default: #e6c9a2)")
    group.add_argument("--background", default=None, metavar="COLOR",
                       help="background colour (default: white)")
    group.add_argument("--shading", default="hair", choices=("hair", "phong"),
                       help="hair: Kajiya-Kay along the strands with occlusion; phong: VTK's "
                            "Phong lighting in one colour (default: %(default)s)")
    group.add_argument("--occlusion", default=None, choices=("groom", "ssao", "none"),
                       help="darkening inside the hair: from the groom's density (default with "
                            "hair shading), pyvista's screen-space ambient occlusion, or none")
    group.add_argument("--camera", nargs="+", default=None, metavar="VALUE",
                       help="AZIMUTH ELEVATION ZOOM: orbit the framing camera (degrees, degrees, "
                            "zoom factor), or FILE.json: a camera file (keys position, "
                            "focal_point, view_up, view_angle; 's' in the window saves one)")


_LOOK_OPTIONS = ("color", "tip_color", "color_spread", "base_color", "background", "shading",
                 "occlusion")


def view_options(args) -> dict:
    """``{look, camera}`` from the picture options, validated; errors name the option."""
    from .view.camera import check_camera
    from .view.look import make_look

    options = {name: getattr(args, name, None) for name in _LOOK_OPTIONS}
    if options["color_spread"] is not None:
        options["color_spread"] = _parse_float(options["color_spread"], "--color-spread")
    options["shading"] = options["shading"] or "hair"
    try:
        look = make_look(**options)
    except (TypeError, ValueError) as error:
        raise CommandError(_option_words(str(error), _LOOK_OPTIONS)) from None
    camera = getattr(args, "camera", None)
    if camera is not None:
        text = " ".join(camera)
        if len(camera) == 1 and camera[0].lower().endswith(".json"):
            camera = camera[0]
        elif len(camera) == 3:
            camera = tuple(_parse_float(v, "--camera") for v in camera)
        else:
            raise CommandError(f"--camera must be AZIMUTH ELEVATION ZOOM (three numbers) or a "
                               f"FILE.json, got {text!r}")
        try:
            camera = check_camera(camera)
        except (TypeError, ValueError) as error:
            message = str(error)
            raise CommandError(("--" + message) if message.startswith("camera") else
                               f"--camera: {message}") from None
    return {"look": look, "camera": camera}


def _option_words(message: str, names) -> str:
    """``color_spread must ...`` -> ``--color-spread must ...``."""
    head, sep, rest = message.partition(" ")
    return (option_name(head) + sep + rest) if head in names else message


# ---------------------------------------------------------------- the commands


def _add_lod(parser, default="full"):
    parser.add_argument("--lod", default=default, choices=LODS,
                        help="level of detail: full (the 20 x 20 strand surfaces), auto "
                             "(samples from each strand's width in pixels: the same picture, "
                             "far fewer triangles) or lines (centrelines as tubes) "
                             "(default: %(default)s)")


def _grow(params, *, tessellate=True):
    from .groom.model import grow

    return grow(params, tessellate=tessellate)


def run_render(args) -> int:
    """`hairvtk render`: grow (or load) a groom and render it to a PNG file."""
    if args.file:
        return run_file_command("render", args)
    params = build_params(args)
    output = output_path(args.output, {".png"})
    size = window_size(args.window_size)
    view = view_options(args)
    check_memory(params)
    groom = _grow(params, tessellate=args.lod == "full")  # auto and lines sample their own
    from .view.figure import render

    render(groom, output, window_size=size, color_by=args.color_by, wireframe=args.wireframe,
           show_base=not args.no_base, lod=args.lod, **view)
    print(f"wrote {output} ({size[0]}x{size[1]}, {groom.n_strands} strands)")
    return 0


def run_show(args) -> int:
    """`hairvtk show`: the interactive window."""
    if args.file:
        return run_file_command("show", args)
    params = build_params(args)
    screenshot = output_path(args.screenshot, {".png"}, "--screenshot") if args.screenshot else None
    size = window_size(args.window_size)
    view = view_options(args)
    if not has_display():
        raise CommandError(NO_DISPLAY)
    check_memory(params)
    from .view import show

    status = show(params, screenshot=screenshot, window_size=size, lod=args.lod, **view)
    return int(status or 0)


def run_export(args) -> int:
    """`hairvtk export`: write a groom to a mesh or hair file."""
    if args.file:
        return run_file_command("export", args)
    from .io import EXPORT_SUFFIXES, export

    params = build_params(args)
    output = output_path(args.output, set(EXPORT_SUFFIXES))
    if args.centerlines and output.suffix.lower() in (".stl", ".ply"):
        raise CommandError(f"--centerlines cannot be written to {output.suffix} (it drops lines), "
                           f"got --output {str(output)!r}")
    check_memory(params)
    groom = _grow(params)
    export(groom, output, centerlines=args.centerlines, with_base=args.with_base)
    print(f"wrote {output} ({groom.n_strands} strands, {output.stat().st_size} bytes)")
    return 0


def run_stats(args) -> int:
    """`hairvtk stats`: print a groom's statistics (or two side by side)."""
    if args.file:
        return run_file_command("stats", args)
    params = build_params(args)
    check_memory(params)
    groom = _grow(params)
    from .stats import format_summary, summarize

    summary = summarize(groom)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(format_summary(summary))
    return 0


def run_figures(args) -> int:
    """`hairvtk figures`: regenerate the paper's figures into a folder."""
    from pathlib import Path

    from .view.paper import FIGURES, make_figures

    size = window_size(args.window_size)
    view = view_options(args)
    if args.only:
        unknown = [name for name in args.only if name not in FIGURES]
        if unknown:
            raise CommandError(f"--only must name figures among {', '.join(FIGURES)}, "
                               f"got {unknown[0]!r}")
    outdir = Path(args.outdir)
    if outdir.exists() and not outdir.is_dir():
        raise CommandError(f"--outdir is not a folder: {str(outdir)!r}")
    try:
        outdir.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise CommandError(f"--outdir cannot be made: {str(outdir)!r} "
                           f"({error.strerror or error})") from None
    if not os.access(outdir, os.W_OK):
        raise CommandError(f"--outdir is not writable: {str(outdir)!r}")
    manifest = make_figures(outdir, force=args.force, only=args.only, window_size=size, **view)
    counts = {}
    for entry in manifest["figures"].values():
        if args.only is None or entry["name"] in args.only:
            counts[entry["status"]] = counts.get(entry["status"], 0) + 1
    done = ", ".join(f"{n} {status}" for status, n in sorted(counts.items()))
    print(f"figures in {outdir}: {done}")
    return 0


_ARGPARSE_NEGATIVE = re.compile(r"^-\d+$|^-\d*\.\d+$")  # what argparse itself takes as a value
_MULTI_VALUE = {"--window-size", "--only", "--camera"}


def join_negative_values(argv):
    """``--thickness -inf`` -> ``--thickness=-inf``: argparse would read ``-inf`` as an option.

    Only for values argparse does not already take as negative numbers
    (``-inf``, ``-nan``, ``-1e5``) after a single-value option.
    """
    joined, i = [], 0
    while i < len(argv):
        token = argv[i]
        if (token.startswith("--") and "=" not in token and token not in _MULTI_VALUE
                and i + 1 < len(argv) and argv[i + 1].startswith("-")
                and not _ARGPARSE_NEGATIVE.match(argv[i + 1]) and _is_number(argv[i + 1])):
            joined.append(f"{token}={argv[i + 1]}")
            i += 2
            continue
        joined.append(token)
        i += 1
    return joined


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


from .sweep.cli import add_sweep_command, run_sweep  # noqa: E402 (it imports this module lazily)
from .io.filecli import (add_convert_command, add_file_argument, run_convert,  # noqa: E402
                         run_file_command)
from .view.web import add_serve_command, run_serve  # noqa: E402

RUNNERS = {"render": run_render, "show": run_show, "export": run_export, "stats": run_stats,
           "figures": run_figures, "sweep": run_sweep, "convert": run_convert, "serve": run_serve}


def main(argv=None) -> int:
    """Run the command line; returns the exit status.

    0 on success, 2 on bad input (one line on stderr), 1 when a file cannot
    be written, 130 on Ctrl-C.
    """
    from .io import HairFormatError

    parser = build_parser()
    try:
        try:
            args = parser.parse_args(join_negative_values(sys.argv[1:] if argv is None
                                                          else [str(a) for a in argv]))
        except SystemExit as done:  # --help, --version
            return int(done.code or 0)
        if args.command is None:
            raise CommandError(f"a command is required: {', '.join(RUNNERS)} "
                               f"(see '{PROG} --help')")
        return RUNNERS[args.command](args)
    except CommandError as error:
        return _fail(str(error), 2)
    except (ParamError, HairFormatError) as error:  # raised while growing (base mesh, density map)
        return _fail(option_message(str(error)), 2)
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
    except OSError as error:
        where = f" {error.filename!r}" if getattr(error, "filename", None) else ""
        return _fail(f"cannot write{where}: {error.strerror or error}", 1)


def _fail(message: str, status: int) -> int:
    message = " ".join(message.split())  # one line
    print(f"{PROG}: error: {message}", file=sys.stderr)
    return status


if __name__ == "__main__":
    sys.exit(main())
