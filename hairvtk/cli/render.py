"""``hairvtk render``: a groom rendered off-screen to a PNG file."""

from __future__ import annotations

from ..view.options import COLOR_BY
from . import source as groom_source
from .options import (CommandError, add_command, add_engine_options, add_lod, add_view_options,
                      add_window, engine_options, output_path, view_options, window_size)


def add_parser(commands):
    parser = add_command(commands, "render", "render a groom to a PNG file (off-screen)",
                         "Grow a groom, or read a hair file, and render it off-screen to a PNG "
                         "file, with the parameters in the PNG's text metadata (hairvtk:params).")
    parser.add_argument("-o", "--output", required=True, metavar="FILE.png",
                        help="the PNG file to write")
    add_window(parser)
    add_lod(parser)
    parser.add_argument("--color-by", choices=COLOR_BY, default=None,
                        help="colour the hair by a point array instead of a hair colour")
    parser.add_argument("--wireframe", action="store_true",
                        help="draw the strands as wireframe (the paper's Figure 2a)")
    parser.add_argument("--no-base", action="store_true", help="do not draw the base surface")
    add_view_options(parser)
    add_engine_options(parser)
    groom_source.add_groom_options(parser)
    return parser


def run(args) -> int:
    """Grow (or load) the groom and render it to a PNG file."""
    source = groom_source.source(args)
    output = output_path(args.output, {".png"})
    size = window_size(args.window_size)
    view = view_options(args)
    engine = engine_options(args)
    if engine and (args.color_by is not None or args.wireframe):
        raise CommandError(f"--{'color-by' if args.color_by is not None else 'wireframe'} "
                           f"applies to --engine vtk, not --engine mitsuba")
    groom = source.groom(lod=args.lod, keep_points=False)  # a file's points: only drawn
    from ..view.figure import render

    render(groom, output, window_size=size, color_by=args.color_by, wireframe=args.wireframe,
           show_base=not args.no_base, lod=args.lod, **view, **engine)
    how = f", mitsuba {engine['spp']} spp" if engine else ""
    print(f"wrote {output} ({size[0]}x{size[1]}, {groom.n_strands} strands{source.from_file}{how})")
    return 0
