"""The command line's hair files: ``render FILE``, ``show FILE``, ``export FILE``,
``stats FILE [FILE2]`` and ``convert IN OUT``.

:mod:`hairvtk.cli` registers the ``FILE`` arguments and the ``convert``
command from here and hands a command to :func:`run_file_command` when a file
is given. With a file, the options that describe the tubes apply
(``--base``, ``--thickness`` as the radius, ``--samples-along``,
``--samples-around``, ``--max-memory``) and the paper's generator options do
not (they are refused, naming the option). A file that is not hair gets the
usual one line and exit status 2.
"""

from __future__ import annotations

import json

#: HairParams fields that apply to a groom from a file, and the load() keyword each sets.
FILE_OPTIONS = {"base": "base", "thickness": "radius", "samples_along": "samples_along",
                "samples_around": "samples_around", "max_memory": "max_memory"}


def add_file_argument(parser, *, stats: bool = False) -> None:
    """The positional ``FILE`` (``FILE [FILE2]`` for ``stats``)."""
    from .load import LOAD_SUFFIXES

    kinds = " ".join(LOAD_SUFFIXES)
    if stats:
        parser.add_argument("file", nargs="*", metavar="FILE",
                            help=f"a hair file ({kinds}) instead of grown hair; a second FILE "
                                 f"(or a preset name) is shown side by side")
    else:
        parser.add_argument("file", nargs="?", default=None, metavar="FILE",
                            help=f"a hair file ({kinds}) instead of grown hair")


def add_convert_command(commands, formatter) -> None:
    """The ``convert IN OUT`` subcommand."""
    from .load import LOAD_SUFFIXES

    kinds = " ".join(LOAD_SUFFIXES)
    convert = commands.add_parser(
        "convert", help=f"convert a hair file to another format ({kinds})",
        description=f"Read a hair file and write its strands in the format of OUT's suffix "
                    f"({kinds}): the points as read, the radius in the format's own field.",
        formatter_class=formatter)
    convert.add_argument("input", metavar="IN", help="the hair file to read")
    convert.add_argument("output", metavar="OUT", help="the file to write")
    convert.add_argument("--max-memory", default=None, metavar="BYTES",
                         help="memory limit for the read (default: half the available memory); "
                              "suffixes K, M, G, T, e.g. 8G")


def file_groom(args, path, *, lod: str = "full", keep_points: bool = True):
    """The groom of hair file ``path`` with the command's tube options."""
    from ..cli import DEFAULT_PRESET, CommandError, option_name, param_changes
    from .load import load

    if getattr(args, "preset", DEFAULT_PRESET) != DEFAULT_PRESET:
        raise CommandError(f"--preset {args.preset} grows hair and does not apply to a hair file "
                           f"({str(path)!r}); give one or the other")
    changes = param_changes(args)
    refused = [name for name in changes if name not in FILE_OPTIONS]
    if refused:
        raise CommandError(f"{option_name(refused[0])} shapes grown hair and does not apply to "
                           f"a hair file ({str(path)!r}); the options for a file are "
                           f"{', '.join(option_name(n) for n in FILE_OPTIONS)}")
    options = {FILE_OPTIONS[name]: value for name, value in changes.items()}
    if "radius" in options and not options["radius"] > 0:
        raise CommandError(f"--thickness must be a number > 0, got {options['radius']}")
    groom = load(path, keep_points=keep_points, **options)
    if lod == "full":
        groom.tessellate()
    return groom


def _output(args, suffixes, option="--output"):
    from ..cli import output_path

    return output_path(args.output, suffixes, option)


def run_file_command(name: str, args) -> int:
    """Run ``render``, ``show``, ``export`` or ``stats`` on ``args.file``."""
    return {"render": _render, "show": _show, "export": _export, "stats": _stats}[name](args)


def _render(args) -> int:
    from ..cli import view_options, window_size

    output = _output(args, {".png"})
    size = window_size(args.window_size)
    view = view_options(args)
    groom = file_groom(args, args.file, lod=args.lod, keep_points=False)  # only drawn
    from ..view.figure import render

    render(groom, output, window_size=size, color_by=args.color_by, wireframe=args.wireframe,
           show_base=not args.no_base, lod=args.lod, **view)
    print(f"wrote {output} ({size[0]}x{size[1]}, {groom.n_strands} strands from {args.file})")
    return 0


def _show(args) -> int:
    import os

    from ..cli import CommandError, output_path, view_options, window_size

    screenshot = output_path(args.screenshot, {".png"}, "--screenshot") if args.screenshot else None
    size = window_size(args.window_size)
    view = view_options(args)
    if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
        raise CommandError("show needs a display and DISPLAY is not set; render off-screen "
                           "with 'hairvtk render FILE -o FILE.png'")
    groom = file_groom(args, args.file, lod=args.lod)
    from ..view.figure import plotter

    pl = plotter(groom, off_screen=False, window_size=size, lod=args.lod, **view)
    try:
        if screenshot is not None:
            from .atomic import save_png

            pl.show(interactive=False, auto_close=False)
            save_png(screenshot, pl.screenshot(return_img=True))
        else:
            pl.show(title=f"hairvtk {args.file}", auto_close=False)
    finally:
        pl.close()
    return 0


def _export(args) -> int:
    from ..cli import CommandError
    from .meshes import EXPORT_SUFFIXES, export

    output = _output(args, set(EXPORT_SUFFIXES))
    if args.centerlines and output.suffix.lower() in (".stl", ".ply"):
        raise CommandError(f"--centerlines cannot be written to {output.suffix} (it drops lines), "
                           f"got --output {str(output)!r}")
    groom = file_groom(args, args.file)
    export(groom, output, centerlines=args.centerlines, with_base=args.with_base)
    print(f"wrote {output} ({groom.n_strands} strands from {args.file}, "
          f"{output.stat().st_size} bytes)")
    return 0


def _stats(args) -> int:
    from ..cli import CommandError
    from ..stats import compare, format_summary, summarize
    from .load import is_hair_file

    files = list(args.file)
    if len(files) > 2:
        raise CommandError(f"stats takes one FILE, or two to compare, got {len(files)}: "
                           f"{' '.join(files)}")
    grooms = [file_groom(args, files[0])]
    if len(files) == 2:
        if is_hair_file(files[1]):
            grooms.append(file_groom(args, files[1]))
        else:
            from ..groom import ParamError
            from ..groom.model import grow
            from ..groom.presets import load_preset

            try:
                params = load_preset(files[1])
            except ParamError as error:
                raise CommandError(f"the second FILE is neither a hair file nor a preset: "
                                   f"{error}") from None
            grooms.append(grow(params))
    summaries = [summarize(groom) for groom in grooms]
    if len(summaries) == 2:
        if args.json:
            print(json.dumps({files[0]: summaries[0], files[1]: summaries[1]}, indent=2))
        else:
            print(compare(summaries[0], summaries[1], labels=(files[0], files[1])))
    elif args.json:
        print(json.dumps(summaries[0], indent=2))
    else:
        print(format_summary(summaries[0]))
    return 0


def run_convert(args) -> int:
    """``hairvtk convert IN OUT``."""
    from ..cli import _parse_bytes
    from .convert import convert
    from .load import SAVE_SUFFIXES

    output = _output(args, set(SAVE_SUFFIXES))
    limit = None if args.max_memory is None else _parse_bytes(args.max_memory, "--max-memory")
    convert(args.input, output, max_memory=limit)
    print(f"wrote {output} ({output.stat().st_size} bytes, from {args.input})")
    return 0
