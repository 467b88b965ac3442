"""``hairvtk render``: a groom rendered off-screen to a PNG file."""

from __future__ import annotations

import sys

from ..view.options import COLOR_BY
from . import source as groom_source
from .options import (
    CommandError,
    add_command,
    add_engine_options,
    add_lod,
    add_view_options,
    add_window,
    engine_options,
    output_path,
    view_options,
    window_size,
)


def add_parser(commands):
    """Add the ``hairvtk render`` command and its options to ``commands``.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The subcommands of the ``hairvtk`` parser (what ``add_subparsers`` returns).

    Returns
    -------
    argparse.ArgumentParser
        The ``render`` command's parser.
    """
    parser = add_command(commands, "render", "render a groom to a PNG file (off-screen)",
                         "Grow a groom, or read a hair file, and render it off-screen to a PNG "
                         "file, with the parameters in the PNG's text metadata (hairvtk:params). "
                         "A saved animation (hairvtk simulate's .npz, a time-sampled .usdc) is "
                         "rendered frame by frame on Dask, one task a frame, to OUT.mp4, OUT.gif "
                         "or DIR/. With --workers or --scheduler a groom is split into chunks of "
                         "strands drawn on the workers and composited by depth (VTK), or its "
                         "samples split between them (Mitsuba).")
    parser.add_argument("-o", "--output", required=True, metavar="FILE.png",
                        help="the PNG file to write (an animation: OUT.mp4, OUT.gif or DIR/)")
    add_window(parser)
    add_lod(parser)
    parser.add_argument("--color-by", choices=COLOR_BY, default=None,
                        help="colour the hair by a point array instead of a hair colour")
    parser.add_argument("--wireframe", action="store_true",
                        help="draw the strands as wireframe (the paper's Figure 2a)")
    parser.add_argument("--no-base", action="store_true", help="do not draw the base surface")
    add_view_options(parser)
    add_engine_options(parser)
    from .farm import add_cluster_options

    add_cluster_options(parser, "an animation's frames (one task a frame) or a groom's chunks")
    groom_source.add_groom_options(parser)
    return parser


def run(args) -> int:
    """Grow (or load) the groom and render it to a PNG file.

    A saved animation (``.npz`` or time-sampled USD, :mod:`hairvtk.io.frames`) is rendered
    frame by frame instead, and ``--workers`` or ``--scheduler`` render one groom in chunks
    on Dask.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed ``render`` command: ``output``, ``window_size``, ``color_by``,
        ``wireframe``, ``no_base``, ``lod``, ``workers``, ``scheduler``, the picture and
        engine options of :mod:`hairvtk.cli.options` and the groom options of
        :mod:`hairvtk.cli.source`.

    Returns
    -------
    int
        The exit status: 0, or for an animation 1 when frames failed twice. Bad input raises
        :class:`~hairvtk.cli.options.CommandError`, which :func:`hairvtk.cli.main` turns into
        one line and exit status 2.
    """
    from ..io.frames import is_animation_file

    if args.source is not None and is_animation_file(args.source):
        return _run_animation(args)
    if args.workers is not None or args.scheduler is not None:
        return _run_chunks(args)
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


def _run_animation(args) -> int:
    """A saved animation's frames, one Dask task a frame (:mod:`hairvtk.sweep.farm`)."""
    from ..io.frames import read_animation
    from ..sweep.farm import make_job
    from .farm import check_cluster, is_folder_output, parse_workers, render_frames

    if not is_folder_output(args.output):
        output_path(args.output, {".mp4", ".gif"})
    given = [name for name, value in (("--color-by", args.color_by),
                                      ("--wireframe", args.wireframe)) if value]
    if given:
        raise CommandError(f"{given[0]} applies to a still groom, not to an animation's frames")
    workers = parse_workers(args.workers)
    check_cluster(workers, args.scheduler)
    size = window_size(args.window_size, (640, 480))
    view = view_options(args)
    engine = engine_options(args)
    animation = read_animation(args.source)
    job = make_job(animation.frame(0), window_size=size, show_base=not args.no_base,
                   lod=args.lod,
                   **view, **engine)
    print(f"{args.source}: {animation.n_frames} frames at {animation.fps:g} fps")
    return render_frames(animation, args.output, job, workers=workers, scheduler=args.scheduler)



def _run_chunks(args) -> int:
    """One groom in chunks on Dask, composited by depth (:mod:`hairvtk.sweep.composite`)."""
    from ..io import save_png
    from ..sweep.composite import ChunksLostError, GroomRecipe, render_groom
    from ..sweep.samples import render_groom_samples
    from .farm import check_cluster, cluster, parse_workers

    source = groom_source.source(args)
    output = output_path(args.output, {".png"})
    size = window_size(args.window_size)
    view = view_options(args)
    engine = engine_options(args)
    if args.color_by is not None or args.wireframe:
        raise CommandError(f"--{'color-by' if args.color_by is not None else 'wireframe'} "
                           f"applies to a groom drawn in one process, not with --workers")
    workers = parse_workers(args.workers)
    check_cluster(workers, args.scheduler)
    source.check_memory(output="curves")
    recipe = (GroomRecipe(params=source.params.to_dict()) if source.params is not None else
              GroomRecipe(path=str(source.path), load=dict(source.load_options),
                          modifiers=tuple(source.modifiers)))
    with cluster(workers, args.scheduler) as client:
        if engine:
            from ..sweep.farm import cluster_threads

            n_tasks = min(cluster_threads(client), engine["spp"])
            image = render_groom_samples(recipe, client=client, spp=engine["spp"],
                                         n_tasks=n_tasks, window_size=size, lod=args.lod,
                                         melanin=engine["melanin"], variant=engine["variant"],
                                         show_base=not args.no_base, **view)
            how = f"mitsuba {engine['spp']} spp split between {n_tasks} tasks"
        else:
            try:
                report = render_groom(recipe, client=client, window_size=size, lod=args.lod,
                                      show_base=not args.no_base, **view)
            except ChunksLostError as error:
                print(f"hairvtk: {error}; nothing written", file=sys.stderr)
                return 1
            image = report.image
            how = f"{report.n_chunks} chunks composited by depth"
    save_png(output, image, metadata={"hairvtk:cluster": how})
    print(f"wrote {output} ({size[0]}x{size[1]}{source.from_file}, {how})")
    return 0
