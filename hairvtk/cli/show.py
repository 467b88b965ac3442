"""``hairvtk show``: the interactive window (the paper's Figure 17)."""

from __future__ import annotations

from ..view.options import NO_DISPLAY, has_display
from . import source as groom_source
from .options import (CommandError, add_command, add_lod, add_view_options, add_window, output_path,
                      view_options, window_size)

#: What ``show FILE`` says without a display.
NO_DISPLAY_FILE = ("show needs a display and DISPLAY is not set; render off-screen with "
                   "'hairvtk render FILE -o FILE.png'")


def add_parser(commands):
    parser = add_command(commands, "show", "open the interactive window (the paper's Figure 17)",
                         "Open the interactive window: sliders for the rest angle range, parts, "
                         "length range, strands per cluster and clusters; toggles for "
                         "messy/combed and wireframe/smooth, the base; 's' saves a screenshot. "
                         "A hair file is shown as it is (no sliders). Needs a display.")
    parser.add_argument("--screenshot", metavar="FILE.png", default=None,
                        help="render the window once with its widgets, save it to FILE.png and "
                             "exit")
    add_window(parser)
    add_lod(parser, default="auto")  # the window redraws on every move: auto by default
    add_view_options(parser)
    groom_source.add_groom_options(parser)
    return parser


def run(args) -> int:
    """Open the window on the groom (grown: with its sliders; a file: as it is)."""
    source = groom_source.source(args)
    screenshot = output_path(args.screenshot, {".png"}, "--screenshot") if args.screenshot else None
    size = window_size(args.window_size)
    view = view_options(args)
    if source.params is not None:
        if not has_display():
            raise CommandError(NO_DISPLAY)
        source.check_memory()
        from ..view import show

        status = show(source.params, screenshot=screenshot, window_size=size, lod=args.lod, **view)
        return int(status or 0)
    if not has_display():
        raise CommandError(NO_DISPLAY_FILE)
    groom = source.groom(lod=args.lod)
    from ..view.figure import plotter

    pl = plotter(groom, off_screen=False, window_size=size, lod=args.lod, **view)
    try:
        if screenshot is not None:
            from ..io.atomic import save_png

            pl.show(interactive=False, auto_close=False)
            save_png(screenshot, pl.screenshot(return_img=True))
        else:
            pl.show(title=f"hairvtk {source.path}", auto_close=False)
    finally:
        pl.close()
    return 0
