"""``hairvtk figures``: the paper's figures regenerated into a folder."""

from __future__ import annotations

import os

from .options import (
    CommandError,
    add_command,
    add_engine_options,
    add_view_options,
    add_window,
    engine_options,
    view_options,
    window_size,
)


def add_parser(commands):
    """Add the ``hairvtk figures`` command and its options to ``commands``.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The subcommands of the ``hairvtk`` parser (what ``add_subparsers`` returns).

    Returns
    -------
    argparse.ArgumentParser
        The ``figures`` command's parser.
    """
    parser = add_command(commands, "figures", "regenerate the paper's figures into a folder",
                         "Regenerate the paper's figures (fig01 ... fig16, and fig17 when a "
                         "display is available) with a manifest.json of their captions, "
                         "parameters, seeds and times. Figures whose inputs have not changed are "
                         "skipped.")
    parser.add_argument("--outdir", required=True, metavar="DIR",
                        help="folder for the PNG files and manifest.json (made if missing)")
    parser.add_argument("--force", action="store_true", help="redo figures that are up to date")
    parser.add_argument("--only", nargs="+", metavar="NAME", default=None,
                        help="only these figures (e.g. --only fig01 fig13)")
    add_window(parser)
    add_view_options(parser)
    add_engine_options(parser)
    return parser


def run(args) -> int:
    """Make the figures that are not up to date.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed ``figures`` command: ``outdir``, ``only`` (figure names or None for all),
        ``force``, ``window_size`` and the picture and engine options of
        :mod:`hairvtk.cli.options`.

    Returns
    -------
    int
        The exit status: 0 (bad input raises :class:`~hairvtk.cli.options.CommandError`, which
        :func:`hairvtk.cli.main` turns into one line and exit status 2).
    """
    from pathlib import Path

    from ..view.paper import FIGURES, make_figures

    size = window_size(args.window_size)
    view = view_options(args)
    view.update(engine_options(args))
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
    counts, skipped = {}, []
    for entry in manifest["figures"].values():
        if args.only is None or entry["name"] in args.only:
            counts[entry["status"]] = counts.get(entry["status"], 0) + 1
            if entry["status"] == "skipped":
                skipped.append(f"{entry['name']}: {entry.get('reason') or 'no reason given'}")
    done = ", ".join(f"{n} {status}" + (f" ({'; '.join(skipped)})" if status == "skipped" else "")
                     for status, n in sorted(counts.items()))
    print(f"figures in {outdir}: {done}")
    return 0
