"""``hairvtk show``: the interactive window (the paper's Figure 17)."""

from __future__ import annotations

from ..view.options import NO_DISPLAY, has_display
from . import source as groom_source
from .options import (
    CommandError,
    add_command,
    add_lod,
    add_view_options,
    add_window,
    output_path,
    view_options,
    window_size,
)

#: What ``show FILE`` says without a display.
NO_DISPLAY_FILE = ("show needs a display and DISPLAY is not set; render off-screen with "
                   "'hairvtk render FILE -o FILE.png'")


def add_parser(commands):
    """Add the ``hairvtk show`` command and its options to ``commands``.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The subcommands of the ``hairvtk`` parser (what ``add_subparsers`` returns).

    Returns
    -------
    argparse.ArgumentParser
        The ``show`` command's parser.
    """
    parser = add_command(commands, "show", "open the interactive window (the paper's Figure 17)",
                         "Open the interactive window: sliders for the rest angle range, parts, "
                         "length range, strands per cluster and clusters; toggles for "
                         "messy/combed and wireframe/smooth, the base; sliders for the modifiers "
                         "(clump, curl, cut, and the groom's own); 's' saves a screenshot. A hair "
                         "file is shown with the modifier sliders and wireframe (it is not "
                         "regrown). Needs a display.")
    parser.add_argument("--screenshot", metavar="FILE.png", default=None,
                        help="render the window once with its widgets, save it to FILE.png and "
                             "exit")
    parser.add_argument("--simulate", action="store_true",
                        help="run the simulation live (hairvtk simulate's model): play/pause, and "
                             "sliders for the wind and gravity")
    add_window(parser)
    add_lod(parser, default="auto")  # the window redraws on every move: auto by default
    add_view_options(parser)
    groom_source.add_groom_options(parser)
    return parser


def run(args) -> int:
    """Open the window on the groom, grown or read from a file, through the same scene.

    A file offers the modifier sliders, grown hair the paper's too.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed ``show`` command: ``screenshot`` (a PNG path, or None for the window),
        ``window_size``, ``lod``, ``simulate``, the picture options of
        :mod:`hairvtk.cli.options` and the groom options of :mod:`hairvtk.cli.source`.

    Returns
    -------
    int
        The exit status: 0 when the window was closed or the screenshot written; no display is
        bad input too (bad input raises :class:`~hairvtk.cli.options.CommandError`, which
        :func:`hairvtk.cli.main` turns into one line and exit status 2).
    """
    source = groom_source.source(args)
    screenshot = output_path(args.screenshot, {".png"}, "--screenshot") if args.screenshot else None
    size = window_size(args.window_size)
    view = view_options(args)
    if not has_display():
        raise CommandError(NO_DISPLAY if source.params is not None else NO_DISPLAY_FILE)
    source.check_memory()
    if args.simulate:
        from ..mesh.grooms import simulation

        if source.params is not None:
            groom = simulation(source.params)
        else:  # a file's --modifier stack runs in the simulation: children follow their guides
            from ..io.load import load

            groom = simulation(load(source.path, **source.load_options),
                               modifiers=list(source.modifiers) or None)
    else:
        groom = source.params if source.params is not None else source.groom(lod="auto")
    from ..view import show

    status = show(groom, screenshot=screenshot, window_size=size, lod=args.lod, **view)
    return int(status or 0)
