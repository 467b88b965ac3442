"""``hairvtk stats``: a groom's statistics, or two grooms' side by side."""

from __future__ import annotations

import argparse
import json

from . import source as groom_source
from .options import add_command, plain


def add_parser(commands):
    """Add the ``hairvtk stats`` command and its options to ``commands``.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The subcommands of the ``hairvtk`` parser (what ``add_subparsers`` returns).

    Returns
    -------
    argparse.ArgumentParser
        The ``stats`` command's parser.
    """
    from ..stats.summary import keys_help  # numpy and scipy only: no VTK for --help

    parser = add_command(
        commands, "stats",
        "print length, curl, alignment, density and twist statistics of a groom",
        "Grow a groom, or read a hair file, and print its statistics as a table, or as JSON "
        "with --json;\ntwo grooms (hair files, presets or parameters files) side by side.",
        epilog=plain(keys_help(width=100)),
        formatter_class=lambda prog: argparse.RawDescriptionHelpFormatter(
            prog, max_help_position=34, width=100))
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    groom_source.add_groom_options(parser, compare=True)
    return parser


def run(args) -> int:
    """Print the statistics of one groom, or of two side by side.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed ``stats`` command: ``json`` and the groom options of
        :mod:`hairvtk.cli.source` (one groom or two in ``source``).

    Returns
    -------
    int
        The exit status: 0 (bad input raises :class:`~hairvtk.cli.options.CommandError`, which
        :func:`hairvtk.cli.main` turns into one line and exit status 2).
    """
    from ..stats import compare, format_summary, summarize

    sources = groom_source.sources(args, at_most=2)
    for source in sources:
        source.check_memory()
    summaries = [summarize(source.groom()) for source in sources]
    if len(summaries) == 2:
        labels = tuple(source.text for source in sources)
        if args.json:
            print(json.dumps(dict(zip(labels, summaries)), indent=2))
        else:
            print(compare(summaries[0], summaries[1], labels=labels))
    elif args.json:
        print(json.dumps(summaries[0], indent=2))
    else:
        print(format_summary(summaries[0]))
    return 0
